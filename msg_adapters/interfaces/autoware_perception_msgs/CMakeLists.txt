cmake_minimum_required(VERSION 3.16)
project(autoware_perception_msgs)
set(DRS_INTERFACE_DEPENDENCIES builtin_interfaces geometry_msgs std_msgs unique_identifier_msgs)
include(${CMAKE_CURRENT_SOURCE_DIR}/../interface_package.cmake)

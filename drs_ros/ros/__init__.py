"""The ROS layer: every module of drs_ros that imports rclpy lives here, and nowhere else (a test checks it).

- :mod:`drs_ros.ros.node`: ``risk_node`` and ``risk_lifecycle_node``, the rclpy shell around
  :class:`drs_ros.assessment.RiskAssessment`;
- :mod:`drs_ros.ros.v2x_bridge`: ``v2x_bridge``, the rclpy shell of the CAM receiver and the DENM service;
- :mod:`drs_ros.ros.play` and :mod:`drs_ros.ros.record`: the live side of ``drs_bag play`` and ``record``;
- :mod:`drs_ros.ros.util`: what they share (the ROS session, QoS, message classes, parameter refusal);
- :mod:`drs_ros.ros.errors`: their errors, importable without rclpy (the commands catch them).

Importing this package imports no rclpy; its modules do.
"""

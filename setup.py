"""ament_python package drs_ros (colcon build, or pip install .)."""

from glob import glob

from setuptools import find_packages, setup

PACKAGE = "drs_ros"

setup(
    name=PACKAGE,
    version="0.1.0",
    packages=find_packages(include=["drs_ros", "drs_ros.*", "msg_adapters", "msg_adapters.*"]),
    data_files=[
        ("share/ament_index/resource_index/packages", [f"resource/{PACKAGE}"]),
        (f"share/{PACKAGE}", ["package.xml"]),
        (f"share/{PACKAGE}/config", sorted(glob("config/*.yaml") + glob("config/*.xml"))),
        *[(f"share/{PACKAGE}/{bag.rstrip('/')}", sorted(glob(f"{bag}*"))) for bag in sorted(glob("bags/*/"))],
    ],
    install_requires=["setuptools", "numpy", "pyyaml"],
    zip_safe=True,
    maintainer="drs_ros maintainers",
    maintainer_email="drs-ros@example.org",
    description="Driving Risk Surrogate (DRS) risk assessment for ROS 2 roadside units",
    license="Apache-2.0",
    python_requires=">=3.10",
    entry_points={
        "console_scripts": [
            "drs_assess = drs_ros.cli.assess:cli",
            "drs_simulate = drs_ros.cli.simulate:cli",
            "drs_pairs = drs_ros.cli.pairs:cli",
            "drs_bag = drs_ros.cli.bag:cli",
            "risk_node = drs_ros.node:cli",
            "drs_demo = drs_ros.cli.demo:cli",
            "drs_calibrate = drs_ros.cli.calibrate:cli",
        ],
    },
)

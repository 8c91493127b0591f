"""ament_python package drs_ros (colcon build, or pip install .)."""

from glob import glob

from setuptools import find_packages, setup

PACKAGE = "drs_ros"
# Runtime dependencies as ranges; requirements.txt pins a version inside each (test/test_packaging.py checks).
# What the node and the bag tools need: scipy for the KD-tree of the neighbour search and the detection
# association (and the calibration's optimisers), pandas/pyarrow for the tables.
RUNTIME = [
    "numpy>=2.2.6,<3", "pyyaml>=6.0.3,<7", "pandas>=2.3.3,<3", "pyarrow>=22.0.0,<23",
    "tqdm>=4.70.1,<5", "rosbags>=0.11.9,<0.12", "mcap>=1.6.0,<2", "mcap-ros2-support>=0.6.0,<0.7",
    "scipy>=1.15.3,<2",
]
# The extras (drs_ros/extras.py): figures; batch work on Dask (many-bag replay, per-pair and joint fits).
SCIENCE = ["matplotlib>=3.10.7,<4"]
BATCH = ["dask[distributed]>=2026.8.0,<2027", "distributed>=2026.8.0,<2027"]
# ROS 2 Jazzy from the PyPI wheels (risk_node, drs_bag play/record); a system ROS installation provides them too.
ROS = ["ros-jazzy-rclpy>=7.1.6,<8", "ros-jazzy-rmw-fastrtps-cpp>=8.4.3,<9", "ros-jazzy-common-interfaces>=5.3.6,<6",
       "ros-jazzy-ament-index-python>=1.8.1,<2"]
TEST = ["pytest>=9.2.0,<10", "pytest-xdist>=3.8.0,<4", "hypothesis>=6.170.15,<7", "ruff==0.17.5", "mypy==2.4.1"]
# V2X: ETSI CAM/DENM in unaligned PER (drs_ros.v2x, v2x_bridge) and the site frame's geodesy.
V2X = ["asn1tools>=0.169.0,<0.170", "pymap3d>=3.2.0,<4"]
# Lane maps (drs_ros.maps): Lanelet2 maps through the Lanelet2 project's wheel, SUMO networks through sumolib.
MAPS = ["lanelet2>=1.2.3,<1.3", "sumolib>=1.28.0,<1.29"]
# Compiled kernels (drs_ros.kernels): numba, with its cache; without it every kernel takes its numpy path.
FAST = ["numba>=0.68.1,<0.69"]
# Real SUMO for bench/vs_sumo.py and its test.
SUMO = ["libsumo>=1.28.0,<1.29", "eclipse-sumo>=1.28.0,<1.29"]

setup(
    name=PACKAGE,
    version="0.1.0",
    packages=find_packages(include=["drs_ros", "drs_ros.*", "msg_adapters", "msg_adapters.*"]),
    # The interface packages' sources: rosbags reads the .msg files, msg_adapters.interfaces.build builds them.
    package_data={"msg_adapters.interfaces": ["*.cmake", "*/package.xml", "*/CMakeLists.txt", "*/msg/*.msg"],
                  "drs_ros.v2x": ["asn1/*.asn", "asn1/cpm/*.asn"]},
    data_files=[
        ("share/ament_index/resource_index/packages", [f"resource/{PACKAGE}"]),
        (f"share/{PACKAGE}", ["package.xml"]),
        (f"share/{PACKAGE}/config", sorted(glob("config/*.yaml") + glob("config/*.xml"))),
        (f"share/{PACKAGE}/config/mappings", sorted(glob("config/mappings/*.yaml"))),
        (f"share/{PACKAGE}/launch", sorted(glob("launch/*.launch.xml"))),
        *[(f"share/{PACKAGE}/{bag.rstrip('/')}", sorted(glob(f"{bag}*"))) for bag in sorted(glob("bags/*/"))],
    ],
    install_requires=["setuptools", *RUNTIME],
    extras_require={"ros": ROS, "test": TEST, "sumo": SUMO, "v2x": V2X,
                    "science": SCIENCE, "batch": BATCH, "maps": MAPS, "fast": FAST},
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
            "risk_node = drs_ros.ros.node:cli",
            "risk_lifecycle_node = drs_ros.ros.node:lifecycle_cli",
            "v2x_bridge = drs_ros.ros.v2x_bridge:cli",
            "drs_demo = drs_ros.cli.demo:cli",
            "drs_calibrate = drs_ros.cli.calibrate:cli",
        ],
    },
)

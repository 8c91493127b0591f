"""drs_ros: the Driving Risk Surrogate (DRS) for ROS 2 roadside units.

Subpackages, by concern:

- :mod:`drs_ros.maps`: the road model, lane maps (Lanelet2, SUMO networks) compiled into arrays, matching and
  path prediction (pure numpy once loaded).
- :mod:`drs_ros.model`: pure numpy model core (DRS, IDM, DRPFM, TTC, simulator).
- :mod:`drs_ros.conflicts`: conflict events, SSAM / SUMO SSM style, with or without a map.
- :mod:`drs_ros.data`: dataset readers and car-following pair extraction.
- :mod:`drs_ros.bag`: datasets <-> rosbag2 bags, offline replay.
- :mod:`drs_ros.calibrate`, :mod:`drs_ros.batch`: calibration and batch work on Dask.
- :mod:`drs_ros.v2x`: ETSI CAM in, DENM out.
- :mod:`drs_ros.cli`: the researcher-facing commands.
"""

__version__ = "0.1.0"

"""drs_ros: the Driving Risk Surrogate (DRS) for ROS 2 roadside units.

Subpackages and modules, in the order of :data:`LAYERS`, lowest first:

- base modules: :mod:`~drs_ros.errors` (:class:`~drs_ros.errors.DrsRosError`, the base of every error),
  :mod:`~drs_ros.defaults`, :mod:`~drs_ros.paths`, :mod:`~drs_ros.extras`, :mod:`~drs_ros.heap`,
  :mod:`~drs_ros.files` (outputs written whole or not at all), :mod:`~drs_ros.plotting`,
  :mod:`~drs_ros.node_parameters` (what a node parameter is, for both nodes' tables),
  :mod:`~drs_ros.precision` (how values are written where a person reads them),
  :mod:`~drs_ros.security` (keystore and TLS profiles), :mod:`~drs_ros.workers` (worker processes that end with
  their parent);
- :mod:`drs_ros.kernels`: compiled kernels (numba) beside the numpy functions they equal, chosen in one place;
- :mod:`drs_ros.batch`: batch work on Dask, or in process;
- :mod:`drs_ros.model`: the pure-numpy model core (DRS, IDM, DRPFM, TTC, the simulator);
- :mod:`drs_ros.maps`: the road model, lane maps (Lanelet2, SUMO networks) compiled into arrays, matching and
  path prediction;
- :mod:`drs_ros.conflicts`: conflict events, SSAM / SUMO SSM style, with or without a map;
- ``msg_adapters`` (a top-level package beside this one): ROS messages <-> the model's frames;
- :mod:`drs_ros.v2x`: ETSI CAM in, DENM out;
- :mod:`drs_ros.data`: dataset readers and car-following pair extraction;
- :mod:`drs_ros.calibrate`: fitting and evaluating the models;
- :mod:`drs_ros.assessment`: ``risk_node``'s pipeline without rclpy;
- :mod:`drs_ros.bag`: datasets <-> rosbag2 bags, offline replay;
- :mod:`drs_ros.ros`: every module that imports rclpy (the nodes, the live side of ``drs_bag play`` and
  ``record``);
- :mod:`drs_ros.cli`: the commands.

A module imports only from its own layer and those below it (``test/test_layout.py`` checks every import, also
those inside functions).
"""

__version__ = "0.1.0"

# The one rule of the layout: a module of a layer imports nothing of a later layer.
LAYERS: tuple[tuple[str, ...], ...] = (
    ("errors", "defaults", "paths", "extras", "heap", "files", "plotting", "node_parameters", "precision", "security",
     "workers"),
    ("kernels",),
    ("batch",),
    ("model",),
    ("maps",),
    ("conflicts",),
    ("msg_adapters",),
    ("v2x",),
    ("data",),
    ("calibrate",),
    ("assessment",),
    ("bag",),
    ("ros",),
    ("cli",),
)

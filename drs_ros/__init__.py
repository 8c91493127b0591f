"""drs_ros: the Driving Risk Surrogate (DRS) for ROS 2 roadside units.

Subpackages, by concern (nothing imports upward):

- :mod:`drs_ros.model`: pure numpy model core (DRS, IDM, DRPFM, TTC, simulator).
- :mod:`drs_ros.data`: dataset readers and car-following pair extraction.
- :mod:`drs_ros.cli`: the researcher-facing commands.
"""

__version__ = "0.1.0"

"""V2X at the roadside: ETSI CAMs in, DENM collision-risk warnings out (docs/v2x.md).

Needs the ``v2x`` extra (asn1tools, pymap3d). ``v2x_bridge`` (:mod:`drs_ros.ros.v2x_bridge`) is the live node;
``drs_bag convert --format cam`` and ``drs_bag replay --v2x-origin`` are the offline paths.
"""

from drs_ros.v2x.cam import CamReceiver, VehicleState, cam_value, encode_cam, state_from_cam
from drs_ros.v2x.denm import Denm, DenmService, DenmSettings
from drs_ros.v2x.errors import V2XError
from drs_ros.v2x.site import SiteFrame

__all__ = ["CamReceiver", "Denm", "DenmService", "DenmSettings", "SiteFrame", "V2XError", "VehicleState",
           "cam_value", "encode_cam", "state_from_cam"]

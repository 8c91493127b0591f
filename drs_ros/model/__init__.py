"""The model core: pure numpy, vectorised over vehicles, pairs and parameter sets.

Public API:

- frames: :class:`VehicleFrame`;
- parameters: :func:`load_parameters`, :class:`ParameterFile`, the dataclasses;
- roads: :func:`load_road`, :class:`Road`, :class:`RoadLine`;
- DRS assessment: :func:`assess` (one frame), :func:`assess_frames` (many at once) -> :class:`RiskFrame`;
- car following: :data:`MODELS`, :func:`register_model`, :func:`create_model` (the one factory, from a result label),
  :func:`model_from_parameters`, :func:`result_labels`, :func:`simulate`;
- errors: :class:`ModelError` and its subclasses.
"""

from drs_ros.model.carfollowing import (
    IDM,
    MODELS,
    CarFollowingModel,
    DRPFMParameters,
    DRPFMReconstructed,
    DRSFollowing,
    DRSParameters,
    FollowerState,
    IDMParameters,
    LeaderState,
    create_model,
    model_class,
    model_from_parameters,
    register_model,
    result_labels,
)
from drs_ros.model.errors import FrameError, ModelError, ParameterError, RoadError
from drs_ros.model.frame import VehicleFrame
from drs_ros.model.parameters import (
    Guards,
    ParameterFile,
    Restrictions,
    load_parameters,
    parse_parameters,
    save_parameters,
)
from drs_ros.model.risk import RiskFrame, risk_level
from drs_ros.model.risk_field import assess, assess_frames
from drs_ros.model.road import Road, RoadLine, load_road, parse_road, save_road
from drs_ros.model.simulate import Pair, PairBatch, Simulation, simulate
from drs_ros.model.ttc import time_to_collision

__all__ = [
    "IDM",
    "MODELS",
    "CarFollowingModel",
    "DRPFMParameters",
    "DRPFMReconstructed",
    "DRSFollowing",
    "DRSParameters",
    "FollowerState",
    "FrameError",
    "Guards",
    "IDMParameters",
    "LeaderState",
    "ModelError",
    "Pair",
    "PairBatch",
    "ParameterError",
    "ParameterFile",
    "Restrictions",
    "RiskFrame",
    "Road",
    "RoadError",
    "RoadLine",
    "Simulation",
    "VehicleFrame",
    "assess",
    "assess_frames",
    "create_model",
    "load_parameters",
    "load_road",
    "model_class",
    "model_from_parameters",
    "parse_parameters",
    "parse_road",
    "register_model",
    "result_labels",
    "risk_level",
    "save_parameters",
    "save_road",
    "simulate",
    "time_to_collision",
]

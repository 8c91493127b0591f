"""Car-following models behind one interface: a new model is one new file in this package.

The models of this package are registered below, the one place (``drs_ros.model.registry``); parameter
files, the commands' model choices, calibration bounds and figures all come from the registry through the
functions of this module.
"""

from __future__ import annotations

from drs_ros.model.carfollowing.base import Budget, CarFollowingModel, FollowerState, LeaderState, bumper_gap
from drs_ros.model.carfollowing.drpfm import DRPFMParameters, DRPFMReconstructed, virtual_mass
from drs_ros.model.carfollowing.drs import DRSFollowing
from drs_ros.model.carfollowing.idm import IDM, IDMParameters
from drs_ros.model.errors import ModelError
from drs_ros.model.field import DRSParameters
from drs_ros.model.parameters import Guards, ParameterFile, ParameterSet, ParameterValue, parameter
from drs_ros.model.registry import MODELS, model_class, models, register_model

for _model in (DRSFollowing, IDM, DRPFMReconstructed):
    register_model(_model)


def result_labels() -> tuple[str, ...]:
    """Every result label (``drs-centroid``, ..., ``idm``, ``drpfm``, and those of any other registered model)."""
    return tuple(label for cls in models() for label in cls.labels())


def create_model(label: str, guards: Guards | None = None) -> CarFollowingModel:
    """The one factory: the model of a result label (``drs-clearance-safe``, ``idm``, ...).

    Raises:
        ModelError: On an unknown label, naming the known ones.
    """
    for cls in models():
        if label in cls.labels():
            return cls.for_label(label, guards)
    raise ModelError(f"model must be one of {', '.join(result_labels())}, got {label!r}")


def model_from_parameters(pfile: ParameterFile) -> tuple[CarFollowingModel, dict[str, float]]:
    """The car-following model of a parameter file (its guards included) and its ``{symbol: value}`` parameters."""
    return model_class(pfile.model).from_parameter_file(pfile), pfile.parameters.to_mapping()


__all__ = [
    "IDM",
    "MODELS",
    "Budget",
    "CarFollowingModel",
    "DRPFMParameters",
    "DRPFMReconstructed",
    "DRSFollowing",
    "DRSParameters",
    "FollowerState",
    "IDMParameters",
    "LeaderState",
    "ParameterSet",
    "ParameterValue",
    "bumper_gap",
    "create_model",
    "model_class",
    "model_from_parameters",
    "models",
    "parameter",
    "register_model",
    "result_labels",
    "virtual_mass",
]

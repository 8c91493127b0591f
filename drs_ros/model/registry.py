"""The registry of car-following models, below both the models and the parameter files.

The models are registered in one place, ``drs_ros/model/carfollowing/__init__.py`` (:func:`register_model` over
the built-in ones); a model defined elsewhere registers with the same function (``@register_model`` on its
class). A parameter file (``drs_ros.model.parameters``) looks its model up here, so the file schema and the
models each import only downwards, and neither needs the other at run time.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, TypeVar

from drs_ros.model.errors import ModelError

if TYPE_CHECKING:
    from drs_ros.model.carfollowing.base import CarFollowingModel

MODELS: dict[str, type[CarFollowingModel]] = {}
ModelT = TypeVar("ModelT", bound="type[CarFollowingModel]")


def register_model(cls: ModelT) -> ModelT:
    """Make a car-following model class known by its ``name`` (usable as a class decorator)."""
    MODELS[cls.name] = cls
    return cls


def models() -> list[type[CarFollowingModel]]:
    """The registered models by ``rank`` (the paper's DRS, IDM, DRPFM, then any other by name)."""
    return sorted(MODELS.values(), key=lambda cls: (cls.rank, cls.name))


def model_class(name: str) -> type[CarFollowingModel]:
    """The registered model of a parameter file's ``model:``.

    Raises:
        ModelError: naming the registered models.
    """
    if name not in MODELS:
        raise ModelError(f"unknown model {name!r} (registered: {', '.join(cls.name for cls in models())})")
    return MODELS[name]

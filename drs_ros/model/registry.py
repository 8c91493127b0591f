"""The registry of car-following models, below both the models and the parameter files.

Every model class registers itself here by ``name`` when its module is imported (``drs_ros.model.carfollowing``
imports them all); a parameter file (``drs_ros.model.parameters``) looks its model up here. So the file schema
and the models each import only downwards, and neither needs the other at run time.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from drs_ros.model.errors import ModelError

if TYPE_CHECKING:
    from drs_ros.model.carfollowing.base import CarFollowingModel

REGISTRY: dict[str, type[CarFollowingModel]] = {}


def models() -> list[type[CarFollowingModel]]:
    """The registered models by ``rank`` (the paper's DRS, IDM, DRPFM, then any other by name)."""
    return sorted(REGISTRY.values(), key=lambda cls: (cls.rank, cls.name))


def model_class(name: str) -> type[CarFollowingModel]:
    """The registered model of a parameter file's ``model:``.

    Raises:
        ModelError: naming the registered models.
    """
    if name not in REGISTRY:
        raise ModelError(f"unknown model {name!r} (registered: {', '.join(cls.name for cls in models())})")
    return REGISTRY[name]

"""Parameter files, loaded from YAML with validation; the guards and the other model-independent parts.

A parameter file is::

    model: drs | idm | drpfm | ...      # a model of the registry (drs_ros.model.carfollowing)
    distance: centroid | clearance      # DRS only (docs/design.md, The assessment)
    safety: {term: stopping_point, ...} # DRS only, optional (the safe variant)
    interaction: {variant: NAME, ...}   # DRS only, optional: the interactive field's variant (default paper)
    danger: {...}                       # DRS only, optional: the probability of danger (drs_ros.model.danger)
    parameters: {...}                   # keyed by the paper's Table 1 symbols (the model's parameter set)
    restrictions: {edge: .., solid: .., dashed: ..}   # DRS only, optional
    guards: {...}                       # optional numeric guards and physical limits
    description: free text              # optional
    fit: {...}                          # optional record written by drs_calibrate

Every unknown key, missing key or value of the wrong sign (where the paper
requires a sign) raises :class:`ParameterError` naming the key. The parameter
sets themselves live with their models, one file each.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import asdict, dataclass, field, fields, replace
from pathlib import Path
from typing import TYPE_CHECKING, Any, ClassVar, TypeVar, cast

import numpy as np
import yaml

from drs_ros.model.errors import ParameterError
from drs_ros.model.registry import MODELS, model_class, models
from drs_ros.model.yamlio import load_yaml

if TYPE_CHECKING:
    from drs_ros.model.danger import DangerModel
    from drs_ros.model.interaction.base import InteractionVariant


def number(value: Any, key: str) -> float:
    """A finite number from YAML (not a bool).

    Raises:
        ParameterError: naming ``key``.
    """
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ParameterError(f"'{key}' must be a number, got {value!r}", key)
    value = float(value)
    if not math.isfinite(value):
        raise ParameterError(f"'{key}' must be finite, got {value!r}", key)
    return value


def require(condition: bool, key: str, message: str) -> None:
    """Raise ``ParameterError("'key' message")`` unless ``condition``."""
    if not condition:
        raise ParameterError(f"'{key}' {message}", key)


# A parameter's value: one number, or one per parameter set / pair, broadcasting with the states.
ParameterValue = np.ndarray | float
SetT = TypeVar("SetT", bound="ParameterSet")


def parameter(unit: str, symbol: str, meaning: str) -> Any:
    """A parameter-set field: its unit, the paper's symbol and what it means (``dataclasses.field`` metadata)."""
    return field(metadata={"unit": unit, "symbol": symbol, "meaning": meaning})


class ParameterSet:
    """A model's parameters, keyed in files by the paper's symbols (subclasses are frozen dataclasses)."""

    # Field names that are not the YAML key (a Python keyword).
    YAML_KEYS: ClassVar[dict[str, str]] = {"lambda_": "lambda"}

    @classmethod
    def names(cls) -> tuple[str, ...]:
        """The YAML keys (the paper's symbols), in Table 1 order."""
        return tuple(cls.YAML_KEYS.get(f.name, f.name) for f in fields(cast(Any, cls)))

    @classmethod
    def units(cls) -> dict[str, str]:
        """``{symbol: unit}``."""
        return {cls.YAML_KEYS.get(f.name, f.name): f.metadata.get("unit", "") for f in fields(cast(Any, cls))}

    @classmethod
    def from_mapping(cls, values: Mapping[str, Any], where: str = "parameters", model: str = "") -> Any:
        """Build and validate a parameter set (an instance of the subclass).

        Args:
            values: Mapping of the paper's symbols to numbers.
            where: Dotted prefix used to name keys in error messages.
            model: The model's name, for messages.

        Raises:
            ParameterError: On an unknown, missing, non-numeric or wrongly signed key.
        """
        if not isinstance(values, Mapping):
            raise ParameterError(f"'{where}' must be a mapping of symbol: value", where)
        names = cls.names()
        for key in values:
            if key not in names:
                raise ParameterError(f"unknown key '{where}.{key}' for model '{model}' (expected: {', '.join(names)})",
                                     f"{where}.{key}")
        missing = [key for key in names if key not in values]
        if missing:
            raise ParameterError(f"missing key '{where}.{missing[0]}'", f"{where}.{missing[0]}")
        by_field = {f.name: cls.YAML_KEYS.get(f.name, f.name) for f in fields(cast(Any, cls))}
        obj = cls(**{name: number(values[key], f"{where}.{key}") for name, key in by_field.items()})
        obj.validate(where)
        return obj

    @classmethod
    def view(cls: type[SetT], values: Mapping[str, ParameterValue]) -> SetT:
        """The typed parameters of values by symbol, unvalidated: each value is a number or one per parameter set
        (arrays that broadcast with the states, as the simulator passes them), read by field name."""
        return cls(**{f.name: values[cls.YAML_KEYS.get(f.name, f.name)] for f in fields(cast(Any, cls))})

    def to_mapping(self) -> dict[str, float]:
        """The parameter set as ``{symbol: value}``."""
        return {self.YAML_KEYS.get(k, k): float(v) for k, v in asdict(cast(Any, self)).items()}

    def validate(self, where: str = "parameters") -> None:
        """Check the model's sign conditions (each parameter set defines them).

        Raises:
            ParameterError: naming the key that violates a condition.
        """
        raise NotImplementedError


T = TypeVar("T")


def dataclass_from_mapping(cls: type[T], values: Any, where: str, skip: tuple[str, ...] = (),
                           convert: Mapping[str, Callable[[Any, str], Any]] | None = None) -> T:
    """One dataclass from a YAML mapping of its field names: the one loader of every part of a file.

    Args:
        cls: The dataclass; missing keys take its defaults.
        values: The YAML mapping.
        where: Dotted prefix of the keys in error messages.
        skip: Keys that are read elsewhere (not fields).
        convert: Per-field converters ``(value, key) -> field value``; the default is :func:`number`.

    Raises:
        ParameterError: On a value that is not a mapping, an unknown key or a value that does not convert.
    """
    if not isinstance(values, Mapping):
        raise ParameterError(f"'{where}' must be a mapping", where)
    known = [f.name for f in fields(cast(Any, cls))]
    kwargs = {}
    for key, value in values.items():
        if key in skip:
            continue
        if key not in known:
            raise ParameterError(f"unknown key '{where}.{key}' (expected: {', '.join([*skip, *known])})",
                                 f"{where}.{key}")
        kwargs[key] = (convert or {}).get(key, number)(value, f"{where}.{key}")
    return cls(**kwargs)


@dataclass(frozen=True)
class Restrictions:
    """Field strength T per road-line kind (m^3/s^2); the paper gives no values."""

    edge: float = 1.0
    solid: float = 0.5
    dashed: float = 0.1

    KINDS: ClassVar[tuple[str, ...]] = ("edge", "solid", "dashed")

    def strength(self, kind: str) -> float:
        """T of one line kind."""
        return float(getattr(self, kind))


@dataclass(frozen=True)
class Guards:
    """Numeric guards, ranges and physical limits of the assessment (docs/design.md: The assessment; Safety
    properties and guards).

    Lengths in m, speeds in m/s, accelerations in m/s^2, angles in degrees.
    ``accel_min``/``accel_max`` are the physical limits of the advice (the braking and the
    acceleration a road vehicle can achieve), not numerical saturations: about 0.9 g is the
    emergency braking of a passenger car on dry asphalt, 4 m/s^2 (0-100 km/h in 7 s) the
    acceleration of a brisk one.
    """

    interaction_range: float = 150.0          # m: field pairs within this centroid distance
    # The nearest vehicles within the interaction range whose fields act on a vehicle: bounds the work of a
    # dense frame (a jam, a car park, a hostile publisher) to N x this; never binds in the shipped bags.
    max_field_sources: int = 48
    max_heading_difference: float = 90.0      # degrees: field pairs (opposite traffic excluded)
    leader_heading_tolerance: float = 30.0    # degrees: a leader travels the same way (docs/design.md)
    k_min: float = 0.5                        # m: floor of the virtual distance k' (Eq. 4)
    c_min: float = 0.05                       # m: floor of a restriction's clearance (Eq. 9)
    restriction_range: float = 10.0           # m: road lines acting on a vehicle
    lane_change_lateral_speed: float = 0.5    # m/s toward a dashed line: a lane change (Eq. 9's T = 0)
    leader_lateral_tolerance: float = 1.8     # m: same lane where lanes are unknown
    v_cap: float = 50.0                       # m/s: clamp of the desired speed (Eq. 12)
    field_max: float = 1e300                  # field-strength cap (the field's own units)
    accel_min: float = -9.0                   # m/s^2: braking limit of the advice
    accel_max: float = 4.0                    # m/s^2: acceleration limit of the advice
    exponent_clip: float = 700.0              # bound of every exponent (float64 exp overflows near 709.8)
    level_thresholds: tuple[float, float, float] = (-1.5, -3.0, -6.0)   # m/s^2: caution, warning, critical
    # Pedestrians (drs_ros.model.vulnerable): how fast a walking person's velocity can turn toward a vehicle's path
    # (m/s^2: the reach set's growth), over how long (s), and the speed above which a "pedestrian" is a
    # misclassified track, modelled by its motion as a vehicle (m/s).
    pedestrian_reach: float = 0.5
    pedestrian_horizon: float = 4.0
    pedestrian_max_speed: float = 7.0

    SIGNED: ClassVar[tuple[str, ...]] = ("accel_min", "level_thresholds")

    def validate(self, where: str = "guards") -> None:
        """Raises: ParameterError naming a key out of range."""
        for f in fields(self):
            if f.name not in self.SIGNED:
                require(getattr(self, f.name) > 0, f"{where}.{f.name}", "must be > 0")
        for name in ("max_heading_difference", "leader_heading_tolerance"):
            require(getattr(self, name) <= 180, f"{where}.{name}", "must be <= 180 degrees")
        require(self.exponent_clip <= 700, f"{where}.exponent_clip",
                 "must be <= 700 (float64 exp overflows near 709.8)")
        require(self.accel_min < 0, f"{where}.accel_min", "must be < 0 (the braking limit)")
        caution, warning, critical = self.level_thresholds
        require(0 > caution > warning > critical, f"{where}.level_thresholds",
                 "must be three negative accelerations in decreasing order (caution, warning, critical)")
        require(critical >= self.accel_min, f"{where}.level_thresholds",
                 f"critical ({critical:g}) must not be below accel_min ({self.accel_min:g}): "
                 "the advice never reaches it")

    def clip_accel(self, accel: np.ndarray) -> np.ndarray:
        """The advice within the physical limits [accel_min, accel_max]."""
        return np.clip(accel, self.accel_min, self.accel_max)

    def with_overrides(self, interaction_range: float | None = None,
                       level_thresholds: Sequence[float | None] = (None, None, None)) -> Guards:
        """These guards with the values that are given replaced (``None`` keeps this file's): how
        risk_node's explicitly set parameters win over the parameter file's."""
        caution, warning, critical = (float(v) if v is not None else own
                                      for v, own in zip(level_thresholds, self.level_thresholds))
        return replace(self, level_thresholds=(caution, warning, critical),
                       interaction_range=float(interaction_range) if interaction_range is not None
                       else self.interaction_range)


# Keys of older parameter files, refused with the replacement named.
_RETIRED_GUARDS = {"accel_saturation": "it was replaced by the physical limits 'accel_min' and 'accel_max' "
                                       "(docs/design.md, Safety properties and guards)"}


@dataclass(frozen=True)
class StoppingPoint:
    """The stopping-point term of the ``safe`` DRS variant (ours, not the paper's).

    The advice never exceeds what keeps the follower able to stop ``margin`` behind the
    leader's stopping point at ``deceleration`` (see :func:`drs_ros.model.field.stopping_point_acceleration`).

    Attributes:
        deceleration: Planning deceleration b (m/s^2); 3.4 m/s^2 is the design deceleration of
            AASHTO's stopping sight distance (A Policy on Geometric Design, 2011, section 3.2.2).
        margin: Bumper gap kept behind the leader's stopping point (m); 2 m is Treiber and
            Kesting's typical IDM standstill gap s0 (Traffic Flow Dynamics, 2013, Table 11.2).
        relaxation_time: Time (s) over which the follower's speed returns to the highest speed
            from which that stop is still possible.
    """

    TERM: ClassVar[str] = "stopping_point"     # its name in a file's ``safety.term``

    deceleration: float = 3.4
    margin: float = 2.0
    relaxation_time: float = 0.5

    def validate(self, where: str = "safety") -> None:
        """Raises: ParameterError naming a key that is not > 0."""
        for f in fields(self):
            require(getattr(self, f.name) > 0, f"{where}.{f.name}", "must be > 0")


def _three_numbers(value: Any, key: str) -> tuple[float, float, float]:
    if not isinstance(value, (list, tuple)) or len(value) != 3:
        raise ParameterError(f"'{key}' must be a list of three numbers", key)
    first, second, third = (number(v, key) for v in value)
    return first, second, third


def _count(value: Any, key: str) -> int:
    as_number = number(value, key)
    require(as_number == int(as_number), key, f"must be a whole number, got {value!r}")
    return int(as_number)


def guards_from_mapping(values: Any, where: str = "guards") -> Guards:
    """The ``guards`` of a file (defaults for absent keys).

    Raises:
        ParameterError: naming the key (a retired key with its replacement).
    """
    for key in values if isinstance(values, Mapping) else ():
        if key in _RETIRED_GUARDS:
            raise ParameterError(f"'{where}.{key}' is no longer a parameter: {_RETIRED_GUARDS[key]}", f"{where}.{key}")
    guards = dataclass_from_mapping(Guards, values, where, convert={"level_thresholds": _three_numbers,
                                                                       "max_field_sources": _count})
    guards.validate(where)
    return guards


def strengths_from_mapping(values: Any, where: str = "restrictions") -> Restrictions:
    """The ``restrictions`` of a DRS file: T per line kind, each > 0 (Eq. w2).

    Raises:
        ParameterError: naming the key.
    """
    restrictions = dataclass_from_mapping(Restrictions, values, where)
    for kind in Restrictions.KINDS:
        require(restrictions.strength(kind) > 0, f"{where}.{kind}", "must be > 0 (Eq. w2)")
    return restrictions


SAFETY_TERMS = (StoppingPoint.TERM,)


def safety_from_mapping(values: Any, where: str = "safety") -> StoppingPoint | None:
    """``safety: {term: stopping_point, deceleration: .., margin: .., relaxation_time: ..}``, or ``None`` if absent.

    Raises:
        ParameterError: naming the key.
    """
    if values is None:
        return None
    if not isinstance(values, Mapping) or values.get("term") not in SAFETY_TERMS:
        term = values.get("term") if isinstance(values, Mapping) else values
        raise ParameterError(f"'{where}.term' must be one of {', '.join(SAFETY_TERMS)}, got {term!r}",
                             f"{where}.term")
    term_ = dataclass_from_mapping(StoppingPoint, values, where, skip=("term",))
    term_.validate(where)
    return term_


COMMON_KEYS = ("model", "parameters", "guards", "description", "fit")


@dataclass(frozen=True)
class ParameterFile:
    """A validated parameter file.

    Attributes:
        model: ``drs``, ``idm`` or ``drpfm``.
        parameters: The model's parameter set (its dataclass, e.g. ``DRSParameters``).
        distance: DRS distance variant, ``centroid`` (the paper) or ``clearance``.
        safety: DRS only: the stopping-point term of the ``safe`` variant, or ``None`` (the paper).
        interaction: DRS only: the variant of the interactive-vehicle field (``None``: the paper's).
        danger: DRS only: the probability of danger and its levels (``None``: none, levels from the advice).
        restrictions: Road-line field strengths (DRS).
        guards: Numeric guards.
        description: Free text.
        fit: Calibration record (free-form mapping) or empty.
    """

    model: str
    parameters: ParameterSet
    distance: str = "centroid"
    restrictions: Restrictions = field(default_factory=Restrictions)
    guards: Guards = field(default_factory=Guards)
    description: str = ""
    fit: Mapping[str, Any] = field(default_factory=dict)
    safety: StoppingPoint | None = None
    interaction: InteractionVariant | None = None
    danger: DangerModel | None = None

    @property
    def uses_map(self) -> bool:
        """Whether the file's interaction variant reads a lane map (then the map's relations are worth computing)."""
        return self.interaction is not None and self.interaction.uses_map

    @property
    def label(self) -> str:
        """Model name as used in result tables: ``drs-centroid``, ``drs-clearance[-safe]``, ``idm``, ``drpfm``;
        a DRS file with an interaction variant of ours adds it (``drs-clearance-safe+path_overlap``)."""
        return model_class(self.model).file_label({"distance": self.distance, "safety": self.safety,
                                                    "interaction": self.interaction})

    def to_mapping(self) -> dict[str, Any]:
        """The file's content as plain YAML-ready data."""
        keys = model_class(self.model).file_keys
        out: dict[str, Any] = {"model": self.model}
        if self.description:
            out["description"] = self.description
        if "distance" in keys:
            out["distance"] = self.distance
        if "safety" in keys and self.safety is not None:
            out["safety"] = {"term": self.safety.TERM, **asdict(self.safety)}
        if "interaction" in keys and self.interaction is not None and self.interaction.name != "paper":
            out["interaction"] = self.interaction.to_mapping()
        if "danger" in keys and self.danger is not None:
            out["danger"] = self.danger.to_mapping()
        out["parameters"] = self.parameters.to_mapping()
        if "restrictions" in keys:
            out["restrictions"] = asdict(self.restrictions)
        guards = asdict(self.guards)
        guards["level_thresholds"] = list(guards["level_thresholds"])
        out["guards"] = guards
        if self.fit:
            out["fit"] = dict(self.fit)
        return out


def parse_parameters(data: Any, source: str = "<parameters>") -> ParameterFile:
    """Validate already-parsed YAML data as a parameter file.

    Args:
        data: The YAML document.
        source: Name used in error messages.

    Raises:
        ParameterError: On any invalid content, naming the key.
    """
    if not isinstance(data, Mapping):
        raise ParameterError(f"{source}: a parameter file must be a YAML mapping")
    try:
        model = data.get("model")
        if model not in MODELS:
            raise ParameterError(f"'model' must be one of {', '.join(m.name for m in models())}, got {model!r}",
                                 "model")
        cls = MODELS[model]
        every = {*COMMON_KEYS, *(k for m in MODELS.values() for k in m.file_keys)}
        for key in data:
            if key not in every:
                raise ParameterError(f"unknown key '{key}' (expected: {', '.join(sorted(every))})", key)
            if key not in COMMON_KEYS and key not in cls.file_keys:
                owners = ", ".join(m.name for m in MODELS.values() if key in m.file_keys)
                raise ParameterError(f"'{key}' applies to model {owners} only", key)
        if "parameters" not in data:
            raise ParameterError("missing key 'parameters'", "parameters")
        params = cls.Parameters.from_mapping(data["parameters"], model=model)
        options = cls.parse_options(data)
        guards = guards_from_mapping(data.get("guards") or {})
        fit = data.get("fit") or {}
        if not isinstance(fit, Mapping):
            raise ParameterError("'fit' must be a mapping", "fit")
        description = data.get("description", "")
        if not isinstance(description, str):
            raise ParameterError("'description' must be text", "description")
    except ParameterError as exc:
        raise ParameterError(f"{source}: {exc}", exc.key) from None
    return ParameterFile(model=model, parameters=params, guards=guards, description=description, fit=fit, **options)


def load_parameters(path: str | Path) -> ParameterFile:
    """Load and validate a parameter file.

    Args:
        path: YAML file.

    Raises:
        ParameterError: If the file is missing, not YAML, or invalid (the message names the key).
    """
    return parse_parameters(load_yaml(path, ParameterError, "parameter file"), str(path))


def save_parameters(pfile: ParameterFile, path: str | Path, overwrite: bool = False) -> None:
    """Write a parameter file.

    Raises:
        FileExistsError: If ``path`` exists and ``overwrite`` is false.
    """
    path = Path(path)
    if path.exists() and not overwrite:
        raise FileExistsError(f"{path} exists; refusing to overwrite")
    path.write_text(yaml.safe_dump(pfile.to_mapping(), sort_keys=False), encoding="utf-8")

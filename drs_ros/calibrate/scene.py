"""Scene calibration (beyond the paper): DRS fitted to what every vehicle of a multi-lane recording did.

Car-following pairs never show the calibration a vehicle in the next lane, a road edge or a
lane change. Here the multi-vehicle assessment (:func:`drs_ros.model.assess`, with each
recording's road) is fitted to the observed longitudinal and lateral accelerations of every
vehicle in sampled frames of one or more recordings: per recording, the RMSE of the acceleration
vector, sqrt(mean((advice - a_lon)^2 + (advice_lat - a_lat)^2)), and the objective is their mean
over the recordings. The parameters are the twelve of Table 1, the restriction strengths T_edge,
T_solid, T_dashed (the paper gives none) and those of the interactive field's variant
(``drs_ros/model/interaction/``), within their models' bounds; a kind of line no recording's road
has stays at its default. The model is ``drs-clearance`` or ``drs-clearance-safe`` with that
variant (for a variant whose weights decide which sources act, every heading is a source:
``max_heading_difference`` 180), and a set that collides in the car-following safety scenarios
is infeasible, as in :func:`drs_ros.calibrate.fit`.

Validation is on held-out time windows: each recording is cut into windows of ``window_s``; a
seeded share of them is held out, and the frames of the others are used for fitting. Each
recording's frames are prepared once (pairs, leaders, road geometry) and every candidate is
evaluated on them.

Joint calibration: with car-following pairs as well, the objective is the sum of both errors,
each relative to a reference (the single-objective optimum, e.g.): J = RMSE_pairs / R_pairs +
mean RMSE_scene / R_scene, so that one percent worse car following costs as much as one percent
worse scene accelerations. The pairs are split as in :func:`drs_ros.calibrate.fit` (seeded 80 %),
and only their training split is used.

Observed accelerations: longitudinal, the recording's own ``a``; lateral, the second difference
of each track's positions over +-``LATERAL_STEP_S`` projected on the left normal of its heading.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace

import numpy as np

from drs_ros.calibrate.bounds import load_bounds
from drs_ros.calibrate.errors import CalibrationError
from drs_ros.calibrate.fit import on_bounds, split_pairs
from drs_ros.calibrate.objective import INFEASIBLE, Objective, infeasible_or, property_violation
from drs_ros.calibrate.pso import OptimizationResult, pso
from drs_ros.data.tracks import Recording
from drs_ros.maps.lanemap import LaneMap
from drs_ros.maps.relations import recording_relations
from drs_ros.model import (
    DRSParameters,
    Guards,
    Pair,
    ParameterError,
    ParameterFile,
    Restrictions,
    Road,
    VehicleFrame,
    safety,
)
from drs_ros.model.carfollowing import DRSFollowing
from drs_ros.model.interaction import INTERACTION_VARIANTS as INTERACTIONS
from drs_ros.model.interaction import InteractionVariant
from drs_ros.model.interaction.base import RoadRelations
from drs_ros.model.parameters import StoppingPoint
from drs_ros.model.risk_field import AssessmentGeometry, assess_prepared, prepare_frames

LATERAL_STEP_S = 0.5


@dataclass(frozen=True)
class SceneSamples:
    """Frames with the observed accelerations of their vehicles (NaN where unknown)."""

    times: np.ndarray
    frames: tuple[VehicleFrame, ...]
    a_lon: tuple[np.ndarray, ...]
    a_lat: tuple[np.ndarray, ...]
    road: Road | None
    source: str = ""
    relations: tuple[RoadRelations, ...] | None = None     # each frame's, where the scene has a lane map

    def __len__(self) -> int:
        return len(self.frames)

    def take(self, index: Sequence[int] | np.ndarray) -> SceneSamples:
        """The frames at ``index``."""
        rows = [int(k) for k in index]
        return SceneSamples(self.times[rows], tuple(self.frames[k] for k in rows),
                            tuple(self.a_lon[k] for k in rows), tuple(self.a_lat[k] for k in rows), self.road,
                            self.source, None if self.relations is None else tuple(self.relations[k] for k in rows))


def lateral_accelerations(recording: Recording, step_s: float = LATERAL_STEP_S) -> list[np.ndarray]:
    """Per frame, each vehicle's lateral acceleration (left positive) from its positions (NaN near a track's ends)."""
    tracks = recording.to_tracks()
    n = len(tracks)
    ids, t = tracks["id"], tracks["t"]
    order = np.lexsort((t, ids))
    dt = float(np.median(np.diff(recording.times)))
    k = max(1, round(step_s / dt))
    h = k * dt
    a_lat = np.full(n, np.nan)
    same = np.zeros(order.shape[0], bool)
    if order.shape[0] > 2 * k:
        o_ids, o_t = ids[order], t[order]
        mid = order[k:-k]
        same[k:-k] = ((o_ids[2 * k:] == o_ids[k:-k]) & (o_ids[:-2 * k] == o_ids[k:-k])
                      & (np.abs(o_t[2 * k:] - o_t[:-2 * k] - 2 * h) < 1e-6))
        ax = (tracks["x"][order[2 * k:]] - 2 * tracks["x"][mid] + tracks["x"][order[:-2 * k]]) / h ** 2
        ay = (tracks["y"][order[2 * k:]] - 2 * tracks["y"][mid] + tracks["y"][order[:-2 * k]]) / h ** 2
        yaw = tracks["yaw"][mid]
        a_lat[mid] = np.where(same[k:-k], -ax * np.sin(yaw) + ay * np.cos(yaw), np.nan)
    counts = [len(f) for f in recording.frames]
    return list(np.split(a_lat, np.cumsum(counts)[:-1]))


def scene_samples(recording: Recording, lane_map: LaneMap | None = None) -> SceneSamples:
    """The recording's frames with observed longitudinal and lateral accelerations (and what ``lane_map`` says of
    each frame, where given)."""
    if len(recording) < 3:
        raise CalibrationError(f"{recording.source or 'recording'}: too few frames for a scene calibration")
    relations = None if lane_map is None else tuple(recording_relations(lane_map, recording.frames))
    return SceneSamples(np.asarray(recording.times), recording.frames, tuple(f.a for f in recording.frames),
                        tuple(lateral_accelerations(recording)), recording.road, recording.source, relations)


def split_windows(times: np.ndarray, window_s: float, test_fraction: float, seed: int) -> tuple[np.ndarray, np.ndarray]:
    """Boolean (train, test) masks over frames: whole windows of ``window_s`` are held out (seeded)."""
    if not 0 < test_fraction < 1:
        raise CalibrationError(f"--test-fraction must be in (0, 1), got {test_fraction:g}")
    window = np.floor((times - times[0]) / window_s).astype(np.int64)
    ids = np.unique(window)
    if ids.size < 2:
        raise CalibrationError(f"the recording ({times[-1] - times[0]:.1f} s) is shorter than two {window_s:g} s "
                               "windows; use a shorter --window")
    n_test = max(1, round(test_fraction * ids.size))
    test_ids = np.random.default_rng(seed).permutation(ids)[:n_test]
    test = np.isin(window, test_ids)
    return ~test, test


def window_frames(samples: SceneSamples, window_s: float, test_fraction: float, split_seed: int,
                  frame_step_s: float) -> tuple[np.ndarray, np.ndarray]:
    """Indices of the (training, held-out) frames a scene calibration uses: those of the windows of
    :func:`split_windows`, one every ``frame_step_s``."""
    train, test = split_windows(samples.times, window_s, test_fraction, split_seed)
    stride = max(1, round(frame_step_s / float(np.median(np.diff(samples.times)))))
    return np.flatnonzero(train)[::stride], np.flatnonzero(test)[::stride]


@dataclass(frozen=True)
class SceneErrors:
    """Advice against observed accelerations over a set of frames."""

    rmse: float
    rmse_lon: float
    rmse_lat: float
    corr_lon: float
    corr_lat: float
    samples: int


def _errors(adv_lon: np.ndarray, adv_lat: np.ndarray, obs_lon: np.ndarray, obs_lat: np.ndarray) -> SceneErrors:
    if adv_lon.size == 0:
        raise CalibrationError("no vehicle-frame with observed accelerations")
    e_lon, e_lat = np.mean((adv_lon - obs_lon) ** 2), np.mean((adv_lat - obs_lat) ** 2)

    def corr(a: np.ndarray, b: np.ndarray) -> float:
        return float(np.corrcoef(a, b)[0, 1]) if a.std() > 0 and b.std() > 0 else float("nan")

    return SceneErrors(float(np.sqrt(e_lon + e_lat)), float(np.sqrt(e_lon)), float(np.sqrt(e_lat)),
                       corr(adv_lon, obs_lon), corr(adv_lat, obs_lat), int(adv_lon.size))


def scene_errors(pfile: ParameterFile, samples: SceneSamples) -> SceneErrors:
    """RMSE of the acceleration vector, per component, and the Pearson correlation of the advice with the
    observed accelerations (longitudinal, lateral) over every vehicle-frame with both known."""
    return PreparedScene.of(samples, pfile.guards, pfile.distance).errors(pfile)


@dataclass(frozen=True)
class PreparedScene:
    """A scene's frames prepared once (:func:`drs_ros.model.risk_field.prepare_frames`: pairs, leaders, road
    geometry), with the observed accelerations of the vehicle-frames where both are known; every candidate set
    of a fit is evaluated on it (:func:`drs_ros.model.risk_field.assess_prepared`)."""

    geometry: AssessmentGeometry | None
    known: np.ndarray
    a_lon: np.ndarray
    a_lat: np.ndarray

    @classmethod
    def of(cls, samples: SceneSamples, guards: Guards, distance: str) -> PreparedScene:
        frames = [f for f in samples.frames if len(f)]
        if not frames:
            return cls(None, np.zeros(0, bool), np.zeros(0), np.zeros(0))
        a_lon = np.concatenate([a for f, a in zip(samples.frames, samples.a_lon) if len(f)])
        a_lat = np.concatenate([a for f, a in zip(samples.frames, samples.a_lat) if len(f)])
        known = np.isfinite(a_lon) & np.isfinite(a_lat)
        relations = (None if samples.relations is None
                     else [r for f, r in zip(samples.frames, samples.relations) if len(f)])
        return cls(prepare_frames(frames, guards, distance, samples.road, relations), known, a_lon[known],
                   a_lat[known])

    def errors(self, pfile: ParameterFile) -> SceneErrors:
        if self.geometry is None:
            raise CalibrationError("no vehicle-frame with observed accelerations")
        risk = assess_prepared(self.geometry, pfile)
        return _errors(risk.accel[self.known], risk.accel_lat[self.known], self.a_lon, self.a_lat)


def scene_guards(variant: type[InteractionVariant]) -> Guards:
    """The guards of a scene fit: the defaults, with every heading a source for a variant whose weights decide
    which sources act (crossing traffic included)."""
    return Guards(max_heading_difference=180.0) if variant.all_headings else Guards()


@dataclass(frozen=True)
class SceneSpace:
    """The parameter vector of a scene fit: Table 1's twelve, the three restriction strengths, the variant's."""

    variant: type[InteractionVariant]
    guards: Guards
    safety: StoppingPoint | None
    names: tuple[str, ...]
    lower: np.ndarray
    upper: np.ndarray

    @classmethod
    def of(cls, variant: type[InteractionVariant], roads: Sequence[Road | None], safe: bool = True) -> SceneSpace:
        """The box: the DRS bounds, the restriction bounds (``DRSFollowing.restriction_bounds``) and the variant's.

        A kind of line no recording's road has cannot be identified: its strength is fixed at the parameter
        file's default (lower = upper).
        """
        bounds = load_bounds("drs")
        extra = DRSFollowing.restriction_bounds
        present = {line.kind for road in roads if road is not None for line in road.lines}
        default = Restrictions()
        lo = [float(extra[k][0]) if k in present else default.strength(k) for k in Restrictions.KINDS]
        hi = [float(extra[k][1]) if k in present else default.strength(k) for k in Restrictions.KINDS]
        v_names = variant.Parameters.names()
        names = (*bounds.names, *(f"restrictions.{k}" for k in Restrictions.KINDS),
                 *(f"interaction.{n}" for n in v_names))
        return cls(variant, scene_guards(variant), StoppingPoint() if safe else None, names,
                   np.r_[bounds.lower, lo, [variant.bounds[n][0] for n in v_names]],
                   np.r_[bounds.upper, hi, [variant.bounds[n][1] for n in v_names]])

    @property
    def n_drs(self) -> int:
        return len(DRSParameters.names())

    def parameter_file(self, x: np.ndarray) -> ParameterFile:
        """The clearance DRS (safe or not) of one vector."""
        n = self.n_drs
        k = n + len(Restrictions.KINDS)
        values = dict(zip(DRSParameters.names(), (float(v) for v in x[:n])))
        variant = self.variant.from_values(dict(zip(self.variant.Parameters.names(), (float(v) for v in x[k:]))))
        return ParameterFile(model="drs", parameters=DRSParameters.from_mapping(values), distance="clearance",
                             safety=self.safety, restrictions=Restrictions(*(float(v) for v in x[n:k])),
                             guards=self.guards, interaction=variant)


@dataclass
class SceneFit:
    """A scene-calibrated parameter file and the optimiser's record."""

    parameters: ParameterFile
    optimization: OptimizationResult
    train: SceneErrors
    test: SceneErrors


def pooled_errors(pfile: ParameterFile, scenes: Sequence[SceneSamples]) -> SceneErrors:
    """:func:`scene_errors` over the vehicle-frames of several scenes together."""
    return _pooled([PreparedScene.of(s, pfile.guards, pfile.distance) for s in scenes], pfile)


def _pooled(prepared: Sequence[PreparedScene], pfile: ParameterFile) -> SceneErrors:
    """The errors over the vehicle-frames of several prepared scenes together."""
    parts = [(assess_prepared(p.geometry, pfile), p) for p in prepared if p.geometry is not None]
    return _errors(*(np.concatenate(v) for v in zip(*((r.accel[p.known], r.accel_lat[p.known], p.a_lon, p.a_lat)
                                                         for r, p in parts))))


def _joint_objective(space: SceneSpace, train: Sequence[PreparedScene], model: DRSFollowing,
                     car_following: Objective | None, references: tuple[float, float]
                     ) -> Callable[[np.ndarray], np.ndarray]:
    """The objective of :func:`fit_scene` over (P, D) candidates: the car-following part (the training pairs'
    RMSE relative to ``references[0]``, or the safety scenarios alone without pairs) plus the training scenes'
    mean acceleration RMSE relative to ``references[1]``; infeasible candidates keep their violation."""
    drs_names = DRSParameters.names()
    cases = safety.calibration_cases()
    r_pairs, r_scene = references

    def objective(x: np.ndarray) -> np.ndarray:
        x = np.atleast_2d(x)
        if car_following is not None:
            following = car_following(x[:, :len(drs_names)])      # INFEASIBLE + violation where colliding
            base = np.where(following < INFEASIBLE, following / r_pairs, following)
        else:
            base = infeasible_or(property_violation(model, {n: x[:, k] for k, n in enumerate(drs_names)}, cases),
                                 np.zeros(x.shape[0]))
        out = base.copy()
        for p in range(x.shape[0]):
            if base[p] >= INFEASIBLE:
                continue
            try:
                pfile = space.parameter_file(x[p])
                scene_part = np.mean([scene.errors(pfile).rmse for scene in train])
                out[p] = base[p] + scene_part / r_scene
            except (CalibrationError, ValueError, FloatingPointError, ParameterError):
                out[p] = np.inf
        return out

    return objective


def _fit_record(pfile: ParameterFile, result: OptimizationResult, space: SceneSpace, scenes: Sequence[SceneSamples],
                splits: Sequence[tuple[np.ndarray, np.ndarray]],
                prepared: tuple[Sequence[PreparedScene], Sequence[PreparedScene]],
                pooled: tuple[SceneErrors, SceneErrors], settings: dict, split: dict, seconds: float,
                joint: dict) -> dict:
    """The fit record of :func:`fit_scene` (in the parameter file's ``fit``)."""
    (train, tests), (train_err, test_err) = prepared, pooled
    return {
        "label": pfile.label, "kind": "scene+pairs" if joint else "scene", **settings,
        # Alone, the objective is the scenes' mean acceleration RMSE; jointly, the dimensionless sum of each
        # error relative to its reference.
        ("objective_relative" if joint else "objective_m_s2"): float(result.fun),
        "converged": result.converged, "seconds": seconds, **split,
        "scenes": [{"source": s.source, "train_frames": int(tr.size), "test_frames": int(te.size),
                    "train": p.errors(pfile).__dict__, "test": q.errors(pfile).__dict__}
                   for s, (tr, te), p, q in zip(scenes, splits, train, tests)],
        "train_frames": int(sum(tr.size for tr, _ in splits)), "test_frames": int(sum(te.size for _, te in splits)),
        "train": train_err.__dict__, "test": test_err.__dict__,
        "on_bounds": on_bounds(result.x, space.names, space.lower, space.upper),
        "restrictions_fixed": [k for k, lo, hi in zip(Restrictions.KINDS, space.lower[space.n_drs:],
                                                      space.upper[space.n_drs:]) if lo == hi],
        **joint, "trace": [float(v) for v in result.trace],
    }


def fit_scene(scenes: SceneSamples | Sequence[SceneSamples], window_s: float = 15.0, test_fraction: float = 0.2,
              split_seed: int = 0, frame_step_s: float = 1.0, particles: int = 20, iterations: int = 60,
              seed: int = 0, pairs: Sequence[Pair] = (), references: tuple[float, float] = (1.0, 1.0),
              variant: str = "paper", safe: bool = True,
              callback: Callable[[int, float], None] | None = None) -> SceneFit:
    """Fit the clearance DRS (with the stopping-point term where ``safe``), with the interaction ``variant``'s
    parameters free, to the training windows' frames (sampled every ``frame_step_s``) of one or more scenes, and
    jointly to the training split of ``pairs`` when given (module docstring; ``references`` = (R_pairs in m,
    R_scene in m/s^2)).

    Raises:
        CalibrationError: On a bad split, an unknown variant, or when no collision-free set was found.
    """
    scenes = [scenes] if isinstance(scenes, SceneSamples) else list(scenes)
    if not scenes:
        raise CalibrationError("no scene to fit")
    if variant not in INTERACTIONS:
        raise CalibrationError(f"unknown interaction variant {variant!r} (choose from {', '.join(INTERACTIONS)})")
    space = SceneSpace.of(INTERACTIONS[variant], [s.road for s in scenes], safe)
    splits = [window_frames(s, window_s, test_fraction, split_seed, frame_step_s) for s in scenes]
    train = [PreparedScene.of(s.take(tr), space.guards, "clearance") for s, (tr, _) in zip(scenes, splits)]
    model = DRSFollowing(guards=space.guards, distance="clearance", safety=space.safety)
    cases = safety.calibration_cases()
    drs_names = DRSParameters.names()
    train_pairs: list[str] = []
    car_following = None
    if pairs:
        train_pairs, _ = split_pairs([p.name for p in pairs])
        by_name = {p.name: p for p in pairs}
        car_following = Objective(model, drs_names, [by_name[n] for n in train_pairs], properties=cases)
    r_pairs, r_scene = references
    objective = _joint_objective(space, train, model, car_following, references if pairs else (1.0, 1.0))
    started = time.perf_counter()
    try:
        result = pso(objective, space.lower, space.upper, n_particles=particles, iterations=iterations, seed=seed,
                     infeasible_at=INFEASIBLE, callback=callback)
    finally:
        if car_following is not None:
            car_following.close()
    if not result.fun < INFEASIBLE:
        raise CalibrationError("scene: no collision-free parameter set found within the budget")
    pfile = space.parameter_file(result.x)
    tests = [PreparedScene.of(s.take(te), space.guards, "clearance") for s, (_, te) in zip(scenes, splits)]
    train_err, test_err = _pooled(train, pfile), _pooled(tests, pfile)
    joint = {}
    if car_following is not None:
        errors = car_following.errors(result.x[None, :len(drs_names)])
        joint = {"train_pairs": train_pairs, "pairs_train_rmse_mean_m": float(errors.rmse_position.mean()),
                 "references": {"pairs_m": r_pairs, "scene_m_s2": r_scene}}
    settings = {"optimizer": "pso", "seed": seed, "particles": particles, "iterations": iterations}
    split = {"window_s": window_s, "test_fraction": test_fraction, "split_seed": split_seed,
             "frame_step_s": frame_step_s}
    record = _fit_record(pfile, result, space, scenes, splits, (train, tests), (train_err, test_err), settings,
                         split, round(time.perf_counter() - started, 1), joint)
    what = (f"{len(scenes)} multi-lane scene{'s' if len(scenes) > 1 else ''}"
            + (" and car-following pairs" if pairs else ""))
    pfile = replace(pfile, description=f"{pfile.label} fitted to {what} by pso (seed {seed})", fit=record)
    return SceneFit(pfile, result, train_err, test_err)

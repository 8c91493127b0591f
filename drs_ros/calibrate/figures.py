"""The paper's figures (sections 2.5 and 4) from parameter files and pairs, as PNG (matplotlib, Agg).

- ``risk_reflection.png`` (paper Fig. "Visualization of risk reflection"): leader at
  20 m/s constant, follower speed 0-40 m/s x gap 0-100 m; TTC and the IDM, DRPFM
  and DRS accelerations.
- ``speed_surrogate.png`` (paper Fig. "speed risk surrogate"): field strength and
  acceleration of the speed surrogate over follower x leader speed, with the
  cuts at a 17 m/s interaction vehicle.
- ``trajectory_<pair>.png``: observed and simulated follower positions and spacing.
- ``case_<pair>.png`` (paper Figs. "1vha", "2vha"): velocity, spacing, spacing error
  and acceleration, with the leader's acceleration onsets and each model's response.
- ``response_times.csv``: response times of the observed and simulated followers
  over all pairs.
- ``rmse_boxplot.png`` (paper Fig. "Boxplot"): per-pair position RMSE per model.

Response time (ours; the paper shows it without defining it): a leader
acceleration onset is a time where |a_L| rises above ``ONSET_ACCEL`` after at
least ``ONSET_QUIET`` s below it; a follower responds at the first time within
``RESPONSE_WINDOW`` s after the onset where its acceleration has the same sign
and at least ``ONSET_ACCEL`` in magnitude.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import cast

import numpy as np

from drs_ros.calibrate.errors import CalibrationError
from drs_ros.data.scene import write_table
from drs_ros.defaults import CAR_LENGTH_M, CAR_WIDTH_M
from drs_ros.files import atomic_path
from drs_ros.model import (
    DRSParameters,
    FollowerState,
    LeaderState,
    Pair,
    PairBatch,
    ParameterFile,
    model_class,
    model_from_parameters,
    result_labels,
    simulate,
    time_to_collision,
)
from drs_ros.model import field as drs_core
from drs_ros.plotting import pyplot

ONSET_ACCEL = 0.5       # m/s^2
ONSET_QUIET = 1.0       # s
RESPONSE_WINDOW = 5.0   # s
LEADER_SPEED = 20.0     # m/s, the risk-reflection maps
CUT_SPEED = 17.0        # m/s, the speed-surrogate cuts
CAR_LENGTH, CAR_WIDTH = CAR_LENGTH_M, CAR_WIDTH_M
# One colour per result label, in the registry's order.
PALETTE = ("#d62728", "#9467bd", "#8c564b", "#1f77b4", "#e6a800", "#2a9d3c", "#17becf", "#7f7f7f", "#bcbd22")


def _label(pfile: ParameterFile) -> str:
    return model_from_parameters(pfile)[0].display_label


def color(label: str) -> str:
    """The colour of a result label in every figure."""
    labels = result_labels()
    return PALETTE[labels.index(label) % len(PALETTE)] if label in labels else PALETTE[-1]


def map_acceleration(pfile: ParameterFile, follower_speed: np.ndarray, gap: np.ndarray,
                     leader_speed: float = LEADER_SPEED) -> np.ndarray:
    """Follower acceleration of a car-following model over a (gap, speed) grid, leader at constant speed."""
    model, params = model_from_parameters(pfile)
    vf, g = np.meshgrid(follower_speed, gap)
    follower = FollowerState(np.zeros_like(vf), vf, np.full_like(vf, CAR_LENGTH), np.full_like(vf, CAR_WIDTH),
                             np.ones(vf.shape, np.int64))
    leader = LeaderState(g + CAR_LENGTH, np.full_like(vf, leader_speed), np.zeros_like(vf),
                         np.full_like(vf, CAR_LENGTH), np.full_like(vf, CAR_WIDTH), np.ones(vf.shape, np.int64))
    with np.errstate(all="ignore"):
        return model.guards.clip_accel(model.acceleration(follower, leader, params))


def risk_reflection_maps(pfiles: Sequence[ParameterFile], path: Path) -> None:
    """TTC and model accelerations over follower speed x gap, leader at 20 m/s."""
    plt = pyplot()
    speed = np.linspace(0, 40, 161)
    gap = np.linspace(0.5, 100, 200)
    vf, g = np.meshgrid(speed, gap)
    panels = [("TTC (s)", np.minimum(time_to_collision(g, vf - LEADER_SPEED), 20.0), "viridis", (0, 20))]
    for pf in pfiles:
        panels.append((f"{_label(pf)} acceleration (m/s$^2$)", map_acceleration(pf, speed, gap), "RdYlBu_r",
                       (-10, 3)))
    fig, axes = plt.subplots(1, len(panels), figsize=(4.2 * len(panels), 3.8), constrained_layout=True)
    for ax, (title, values, cmap, (lo, hi)) in zip(np.atleast_1d(axes), panels):
        mesh = ax.pcolormesh(speed, gap, np.clip(values, lo, hi), cmap=cmap, vmin=lo, vmax=hi, shading="auto")
        ax.set_title(title, fontsize=9)
        ax.set_xlabel("follower speed (m/s)")
        ax.set_ylabel("gap (m)")
        ax.axvline(LEADER_SPEED, color="k", lw=0.6, ls="--")
        fig.colorbar(mesh, ax=ax)
    fig.suptitle(f"Risk reflection, leader at {LEADER_SPEED:g} m/s constant (blue: strong deceleration)", fontsize=10)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def speed_surrogate_maps(pfile: ParameterFile, path: Path) -> None:
    """Speed-surrogate field strength (Eq. 13) and acceleration (Eq. 17) over follower x leader speed."""
    plt = pyplot()
    if pfile.model != "drs":
        raise CalibrationError("speed-surrogate maps need a DRS parameter file")
    p, g = cast(DRSParameters, pfile.parameters), pfile.guards
    speed = np.linspace(0, 40, 161)
    vf, vl = np.meshgrid(speed, speed)
    v_d = drs_core.desired_speed(p.v0, p.gamma, vl, g.v_cap)
    size = drs_core.size_log(CAR_LENGTH, CAR_WIDTH, p.s_l, p.s_w)
    field = drs_core.speed_field(size, vf, v_d, p.a_max, p.sigma, g.exponent_clip, g.field_max)
    accel = np.clip(drs_core.speed_acceleration(vf, v_d, p.a_max, p.sigma, g.exponent_clip), -10, 10)
    cut_vd = drs_core.desired_speed(p.v0, p.gamma, CUT_SPEED, g.v_cap)
    cut_field = drs_core.speed_field(size, speed, cut_vd, p.a_max, p.sigma, g.exponent_clip, g.field_max)
    cut_accel = drs_core.speed_acceleration(speed, cut_vd, p.a_max, p.sigma, g.exponent_clip)
    fig, axes = plt.subplots(2, 2, figsize=(10, 8), constrained_layout=True)
    for ax, values, title, cmap in ((axes[0, 0], field, "(a) speed risk field strength |E_s|", "viridis"),
                                    (axes[1, 0], accel, "(c) acceleration a_s (m/s$^2$)", "RdYlBu_r")):
        mesh = ax.pcolormesh(speed, speed, values, cmap=cmap, shading="auto")
        ax.set_xlabel("follower speed (m/s)")
        ax.set_ylabel("leader (interaction vehicle) speed (m/s)")
        ax.set_title(title, fontsize=9)
        ax.axhline(CUT_SPEED, color="w", lw=0.8, ls="--")
        fig.colorbar(mesh, ax=ax)
    axes[0, 1].plot(speed, cut_field)
    axes[0, 1].set_title(f"(b) field strength, interaction vehicle at {CUT_SPEED:g} m/s", fontsize=9)
    axes[1, 1].plot(speed, cut_accel)
    axes[1, 1].axhline(0, color="k", lw=0.5)
    axes[1, 1].set_title(f"(d) acceleration, interaction vehicle at {CUT_SPEED:g} m/s", fontsize=9)
    for ax in axes[:, 1]:
        ax.axvline(float(cut_vd), color="r", lw=0.8, ls=":", label=f"v_d = {float(cut_vd):.1f} m/s")
        ax.axvline(CUT_SPEED, color="k", lw=0.6, ls="--", label=f"{CUT_SPEED:g} m/s")
        ax.set_xlabel("follower speed (m/s)")
        ax.legend(fontsize=8)
    fig.suptitle(f"Speed risk surrogate ({_label(pfile)}, v0 = {p.v0:.2f}, gamma = {p.gamma:.3f})", fontsize=10)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def leader_onsets(t: np.ndarray, a_leader: np.ndarray) -> np.ndarray:
    """Times where |a_L| rises above ONSET_ACCEL after at least ONSET_QUIET s below it."""
    active = np.abs(a_leader) >= ONSET_ACCEL
    onsets, quiet_since = [], t[0]
    for k in range(1, t.shape[0]):
        if not active[k - 1]:
            if active[k] and t[k] - quiet_since >= ONSET_QUIET:
                onsets.append(k)
        else:
            quiet_since = t[k]
        if active[k - 1] and not active[k]:
            quiet_since = t[k]
    return np.array(onsets, dtype=np.int64)


def response_times(t: np.ndarray, a_leader: np.ndarray, a_follower: np.ndarray) -> np.ndarray:
    """Response time (s) to each leader onset (NaN where the follower does not respond in the window)."""
    out = []
    for k in leader_onsets(t, a_leader):
        sign = np.sign(a_leader[k])
        window = (t > t[k]) & (t <= t[k] + RESPONSE_WINDOW)
        hits = np.flatnonzero(window & (np.sign(a_follower) == sign) & (np.abs(a_follower) >= ONSET_ACCEL))
        out.append(t[hits[0]] - t[k] if hits.size else np.nan)
    return np.array(out)


def _simulate_all(pfiles: Sequence[ParameterFile], pairs: Sequence[Pair]):
    batch = PairBatch.from_pairs(pairs)
    sims = {}
    for pf in pfiles:
        model, params = model_from_parameters(pf)
        sims[pf.label] = simulate(model, params, batch, record=True)
    return sims


def trajectory_plot(pair: Pair, sims: dict, k: int, pfiles: Sequence[ParameterFile], path: Path) -> None:
    plt = pyplot()
    n = len(pair)
    fig, axes = plt.subplots(1, 2, figsize=(11, 3.8), constrained_layout=True)
    axes[0].plot(pair.t, pair.leader_x, "k", lw=1.2, label="leader (data)")
    axes[0].plot(pair.t, pair.follower_x, "b", lw=1.2, label="follower (data)")
    axes[1].plot(pair.t, pair.gap, "b", lw=1.2, label="data")
    for pf in pfiles:
        sim = sims[pf.label]
        axes[0].plot(pair.t, sim.x[0, k, :n], color=color(pf.label), lw=1, label=_label(pf))
        axes[1].plot(pair.t, sim.gap[0, k, :n], color=color(pf.label), lw=1, label=_label(pf))
    axes[0].set_ylabel("position (m)")
    axes[1].set_ylabel("bumper gap (m)")
    for ax in axes:
        ax.set_xlabel("t (s)")
        ax.legend(fontsize=7)
    fig.suptitle(f"Trajectory estimation, pair {pair.name}", fontsize=10)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def case_plot(pair: Pair, sims: dict, k: int, pfiles: Sequence[ParameterFile], path: Path) -> None:
    """Four panels like the paper's case figures, with leader onsets and model responses marked."""
    plt = pyplot()
    n = len(pair)
    onsets = leader_onsets(pair.t, pair.leader_a)
    fig, axes = plt.subplots(2, 2, figsize=(11, 7), constrained_layout=True, sharex=True)
    (av, ag), (ae, aa) = axes
    av.plot(pair.t, pair.leader_v, "k", label="leader")
    av.plot(pair.t, pair.follower_v, "b", label="follower")
    ag.plot(pair.t, pair.gap, "b", label="data")
    aa.plot(pair.t, pair.leader_a, "k", lw=0.8, label="leader")
    aa.plot(pair.t, pair.follower_a, "b", lw=0.8, label="follower")
    for pf in pfiles:
        sim, c = sims[pf.label], color(pf.label)
        av.plot(pair.t, sim.v[0, k, :n], color=c, lw=1, label=_label(pf))
        ag.plot(pair.t, sim.gap[0, k, :n], color=c, lw=1, label=_label(pf))
        ae.plot(pair.t, sim.gap[0, k, :n] - pair.gap, color=c, lw=1, label=_label(pf))
        aa.plot(pair.t, sim.a[0, k, :n], color=c, lw=1, label=_label(pf))
        for j, rt in zip(onsets, response_times(pair.t, pair.leader_a, sim.a[0, k, :n])):
            if np.isfinite(rt):
                aa.plot(pair.t[j] + rt, 0, marker="v", color=c, ms=7)
    for ax in (av, ag, ae, aa):
        for j in onsets:
            ax.axvline(pair.t[j], color="grey", lw=0.6, ls="--")
    av.set_ylabel("velocity (m/s)")
    ag.set_ylabel("spacing: bumper gap (m)")
    ae.set_ylabel("spacing error (m)")
    aa.set_ylabel("acceleration (m/s$^2$)")
    for ax in (ae, aa):
        ax.set_xlabel("t (s)")
    for ax in (av, ag, ae, aa):
        ax.legend(fontsize=7)
    fig.suptitle(f"Pair {pair.name}: dashed lines = leader acceleration onsets, triangles = model responses",
                 fontsize=10)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def response_time_table(pfiles: Sequence[ParameterFile], pairs: Sequence[Pair], sims: dict) -> dict[str, np.ndarray]:
    """Mean/median response time and response rate per follower source over all pairs' onsets."""
    rows: dict[str, list] = {"source": [], "onsets": [], "responses": [], "mean_s": [], "median_s": []}
    sources = [("observed", None)] + [(pf.label, pf) for pf in pfiles]
    for name, pf in sources:
        times = []
        for k, pair in enumerate(pairs):
            a_f = pair.follower_a if pf is None else sims[pf.label].a[0, k, : len(pair)]
            times.append(response_times(pair.t, pair.leader_a, a_f))
        all_times = np.concatenate(times) if times else np.empty(0)
        ok = all_times[np.isfinite(all_times)]
        rows["source"].append(name)
        rows["onsets"].append(all_times.size)
        rows["responses"].append(ok.size)
        rows["mean_s"].append(float(ok.mean()) if ok.size else np.nan)
        rows["median_s"].append(float(np.median(ok)) if ok.size else np.nan)
    return {k: np.array(v) for k, v in rows.items()}


def rmse_boxplot(evaluations, path: Path) -> None:
    """Boxplot of per-pair position RMSE per model (held-out pairs where there are any, else all)."""
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(1.8 + 1.6 * len(evaluations), 4.2), constrained_layout=True)
    data, labels = [], []
    for ev in evaluations:
        split = np.array(ev.split)
        sel = split == "test" if np.any(split == "test") else np.ones(split.size, bool)
        data.append(ev.rmse_position[sel])
        labels.append(f"{ev.label}\n(n={int(sel.sum())}, {'test' if np.any(split == 'test') else 'all'})")
    ax.boxplot(data, whis=1.5, showmeans=True)
    ax.set_xticks(range(1, len(labels) + 1), labels, fontsize=8)
    ax.set_ylabel("follower position RMSE per pair (m)")
    ax.set_title("Trajectory estimation RMSE (paper Eq. 18)", fontsize=10)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def default_case_pairs(pairs: Sequence[Pair], n: int = 2) -> list[str]:
    """The pairs with the most leader acceleration onsets (ties: longest)."""
    scored = sorted(pairs, key=lambda p: (-leader_onsets(p.t, p.leader_a).size, -len(p), p.name))
    return [p.name for p in scored[:n]]


def make_figures(pfiles: Sequence[ParameterFile], pairs: Sequence[Pair], out: str | Path,
                 case_pairs: Sequence[str] | None = None, overwrite: bool = False) -> list[Path]:
    """Write every figure and the response-time table into a new folder ``out``.

    Raises:
        CalibrationError: Without a DRS parameter file, or with an unknown case pair.
    """
    drs_files = [pf for pf in pfiles if pf.model == "drs"]
    if not drs_files:
        raise CalibrationError("figures need at least one DRS parameter file")
    by_name = {p.name: p for p in pairs}
    chosen = list(case_pairs) if case_pairs else default_case_pairs(pairs)
    unknown = [c for c in chosen if c not in by_name]
    if unknown:
        raise CalibrationError(f"case pair {unknown[0]!r} is not among the pairs")
    ordered = sorted(pfiles, key=lambda pf: (model_class(pf.model).plot_order, result_labels().index(pf.label)))
    written = []
    with atomic_path(out, directory=True, overwrite=overwrite) as tmp:
        tmp.mkdir()
        risk_reflection_maps(ordered, tmp / "risk_reflection.png")
        speed_surrogate_maps(drs_files[0], tmp / "speed_surrogate.png")
        sims = _simulate_all(ordered, pairs)
        index = {p.name: k for k, p in enumerate(pairs)}
        for name in chosen:
            safe = name.replace("/", "_").replace("#", "_")
            trajectory_plot(by_name[name], sims, index[name], ordered, tmp / f"trajectory_{safe}.png")
            case_plot(by_name[name], sims, index[name], ordered, tmp / f"case_{safe}.png")
        write_table(response_time_table(ordered, pairs, sims), tmp / "response_times.csv")
        written = sorted(p.name for p in tmp.iterdir())
    return [Path(out) / name for name in written]

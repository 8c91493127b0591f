"""Pair validation before calibration and evaluation: every exclusion or split has a reason."""

from __future__ import annotations

import itertools
from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass, replace

import numpy as np

from drs_ros.calibrate.errors import CalibrationError
from drs_ros.model import Pair

MIN_STEPS = 50            # 5 s at 10 Hz: shorter pieces carry too little car following
MAX_SPEED = 70.0          # m/s implied by successive positions
MAX_ACCEL = 15.0          # m/s^2 implied by successive positions
GAP_FACTOR = 1.5          # a time step longer than this times the median is a missing step

REASONS = {
    "non_finite": "a NaN or infinite value",
    "leader_behind": "the leader is behind its follower",
    "non_positive_initial_gap": "the first bumper gap is <= 0",
    "observed_overlap": "the observed bumper gap reaches <= 0 (sizes or positions wrong)",
    "missing_steps": "time steps are missing (split there)",
    "position_jump": "positions jump by more than a physical speed or acceleration allows (split there)",
    "too_short": f"fewer than {MIN_STEPS} steps (after any split)",
}


@dataclass(frozen=True)
class PairIssue:
    """One finding about one pair."""

    pair: str
    reason: str
    action: str          # excluded | split | dropped_piece
    detail: str = ""

    def describe(self) -> str:
        return f"{self.pair}: {REASONS[self.reason]} ({self.action}{', ' + self.detail if self.detail else ''})"


def _slice(pair: Pair, lo: int, hi: int, k: int) -> Pair:
    return replace(pair, name=f"{pair.name}#{k}", t=pair.t[lo:hi] - pair.t[lo], leader_x=pair.leader_x[lo:hi],
                   leader_v=pair.leader_v[lo:hi], leader_a=pair.leader_a[lo:hi], follower_x=pair.follower_x[lo:hi],
                   follower_v=pair.follower_v[lo:hi], follower_a=pair.follower_a[lo:hi])


def _breaks(x: np.ndarray, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Indices i where the step i -> i+1 is missing, or where position i+1 is a jump."""
    dt = np.diff(t)
    step = np.median(dt)
    missing = np.flatnonzero(dt > GAP_FACTOR * step)
    speed = np.diff(x) / dt
    accel = np.diff(speed) / dt[1:]
    jump = np.flatnonzero(np.abs(speed) > MAX_SPEED)
    jump = np.union1d(jump, np.flatnonzero(np.abs(accel) > MAX_ACCEL) + 1)
    return missing, jump


def validate_pairs(pairs: Sequence[Pair], min_steps: int = MIN_STEPS) -> tuple[list[Pair], list[PairIssue]]:
    """Check pairs; split at missing steps and position jumps; exclude the rest with a reason.

    Returns:
        The usable pairs (split pieces are named ``<pair>#<k>``) and every issue found.
    """
    good: list[Pair] = []
    issues: list[PairIssue] = []
    for pair in pairs:
        arrays = (pair.t, pair.leader_x, pair.leader_v, pair.leader_a, pair.follower_x, pair.follower_v,
                  pair.follower_a)
        if not all(np.all(np.isfinite(a)) for a in arrays) or not np.isfinite(
                [pair.leader_length, pair.leader_width, pair.follower_length, pair.follower_width]).all():
            issues.append(PairIssue(pair.name, "non_finite", "excluded"))
            continue
        if np.any(pair.leader_x <= pair.follower_x):
            k = int(np.flatnonzero(pair.leader_x <= pair.follower_x)[0])
            issues.append(PairIssue(pair.name, "leader_behind", "excluded", f"first at t = {pair.t[k]:g} s"))
            continue
        if len(pair) and pair.gap[0] <= 0:
            issues.append(PairIssue(pair.name, "non_positive_initial_gap", "excluded", f"gap {pair.gap[0]:.2f} m"))
            continue
        if np.any(pair.gap <= 0):
            k = int(np.flatnonzero(pair.gap <= 0)[0])
            issues.append(PairIssue(pair.name, "observed_overlap", "excluded",
                                    f"gap {pair.gap[k]:.2f} m at t = {pair.t[k]:g} s"))
            continue
        if len(pair) < 3:
            issues.append(PairIssue(pair.name, "too_short", "excluded", f"{len(pair)} steps"))
            continue
        cuts = set()
        for x in (pair.leader_x, pair.follower_x):
            missing, jump = _breaks(x, pair.t)
            for i in missing:
                cuts.add(int(i) + 1)
            for i in jump:
                cuts.add(int(i) + 1)
        missing_any = any(_breaks(x, pair.t)[0].size for x in (pair.leader_x, pair.follower_x))
        jump_any = any(_breaks(x, pair.t)[1].size for x in (pair.leader_x, pair.follower_x))
        if cuts:
            if missing_any:
                issues.append(PairIssue(pair.name, "missing_steps", "split", f"{len(cuts)} cut(s)"))
            if jump_any:
                issues.append(PairIssue(pair.name, "position_jump", "split", f"{len(cuts)} cut(s)"))
            bounds = [0, *sorted(cuts), len(pair)]
            pieces = [(lo, hi) for lo, hi in itertools.pairwise(bounds) if hi > lo]
            for k, (lo, hi) in enumerate(pieces):
                if hi - lo < min_steps:
                    issues.append(PairIssue(f"{pair.name}#{k}", "too_short", "dropped_piece", f"{hi - lo} steps"))
                else:
                    good.append(_slice(pair, lo, hi, k))
            continue
        if len(pair) < min_steps:
            issues.append(PairIssue(pair.name, "too_short", "excluded", f"{len(pair)} steps"))
            continue
        good.append(pair)
    return good, issues


def require_usable(good: Sequence[Pair], issues: Sequence[PairIssue], drop_invalid: bool) -> None:
    """Whether a command may go on with :func:`validate_pairs`' result.

    Raises:
        CalibrationError: If a pair is invalid and ``drop_invalid`` is not set (naming the first three), or
            no usable pair is left.
    """
    if issues and not drop_invalid:
        listed = "; ".join(i.describe() for i in issues[:3])
        more = f" (and {len(issues) - 3} more)" if len(issues) > 3 else ""
        raise CalibrationError(f"invalid pairs: {listed}{more}; use --drop-invalid to exclude or split them")
    if not good:
        raise CalibrationError("no usable pair left after validation")


def issue_counts(issues: Sequence[PairIssue]) -> dict[str, int]:
    """Number of issues by reason."""
    return dict(Counter(i.reason for i in issues))

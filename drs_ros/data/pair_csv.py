"""The project's own pair CSV: one car-following pair per file."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from drs_ros.data.errors import DataError
from drs_ros.data.tables import check_increasing, read_numeric_csv
from drs_ros.data.tracks import check_time_step
from drs_ros.model import Pair

PAIR_COLUMNS = ("t", "leader_x", "leader_v", "leader_a", "leader_length", "leader_width",
                "follower_x", "follower_v", "follower_a", "follower_length", "follower_width")
_SIZES = ("leader_length", "leader_width", "follower_length", "follower_width")


def read_pair_csv(path: str | Path, name: str | None = None) -> Pair:
    """Read one pair CSV.

    Args:
        path: The file.
        name: Pair name; default the file stem.

    Raises:
        DataError: Missing column, non-numeric cell, size <= 0, negative speed,
            non-increasing ``t``, fewer than two rows, or sizes that change within the pair.
    """
    path = Path(path)
    cols = read_numeric_csv(path, PAIR_COLUMNS, positive=_SIZES, non_negative=("leader_v", "follower_v"))
    check_increasing(path, cols["t"])
    if cols["t"].shape[0] < 2:
        raise DataError(f"{path}: a pair needs at least two rows")
    check_time_step(cols["t"], np.zeros(cols["t"].shape[0], np.int64), str(path), "the pair CSV's t is in s")
    for col in _SIZES:
        changed = np.flatnonzero(cols[col] != cols[col][0])
        if changed.size:
            raise DataError(f"{path}: line {int(changed[0]) + 2}, column '{col}': size changes within the pair")
    return Pair(
        name=name or path.stem, t=cols["t"],
        leader_x=cols["leader_x"], leader_v=cols["leader_v"], leader_a=cols["leader_a"],
        leader_length=float(cols["leader_length"][0]), leader_width=float(cols["leader_width"][0]),
        follower_x=cols["follower_x"], follower_v=cols["follower_v"], follower_a=cols["follower_a"],
        follower_length=float(cols["follower_length"][0]), follower_width=float(cols["follower_width"][0]),
    )


def write_pair_csv(pair: Pair, path: str | Path) -> None:
    """Write a pair in the project's pair CSV layout."""
    import pandas as pd

    n = len(pair)
    pd.DataFrame({
        "t": pair.t, "leader_x": pair.leader_x, "leader_v": pair.leader_v, "leader_a": pair.leader_a,
        "leader_length": np.full(n, pair.leader_length), "leader_width": np.full(n, pair.leader_width),
        "follower_x": pair.follower_x, "follower_v": pair.follower_v, "follower_a": pair.follower_a,
        "follower_length": np.full(n, pair.follower_length),
        "follower_width": np.full(n, pair.follower_width),
    }).to_csv(path, index=False)

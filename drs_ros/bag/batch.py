"""``drs_bag replay`` over many bags, on Dask (:mod:`drs_ros.batch`): one replay per bag in ``<out>/<bag name>/``,
``<out>/replays.csv``, a row per bag (frames, vehicles, rows, levels, minimum TTC, conflicts: no timings, so
that the table is the same whatever ran it), and ``<out>/conflicts.csv``, every bag's conflict events with a
``bag`` column (built from the bags' own ``conflicts.csv`` once all are done). Rerunning the same command
resumes a killed batch."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from drs_ros.bag.errors import BagError
from drs_ros.bag.replay import CONFLICTS_NAME, SUMMARY_NAME, replay_bag
from drs_ros.batch import BatchReport, Item, item_key, run_items
from drs_ros.data import replace_table
from drs_ros.maps import MapSource
from drs_ros.model import load_parameters, load_road
from drs_ros.model.risk import LEVEL_NAMES

TABLE_NAME = "replays.csv"


def replay_item(bag: str, target: str, params: str | None, road: str | None, markers: bool,
                input_format: str | None, frame_id: str, lane_map: MapSource | None = None,
                use_bag_map: bool = True) -> dict[str, Any]:
    """One bag's replay (on a worker); a replay already complete in ``target`` is read, not redone."""
    done = Path(target) / SUMMARY_NAME
    if done.is_file():
        return dict(yaml.safe_load(done.read_text()))
    config = load_parameters(params) if params else None        # None: the default for the map in use
    summary = replay_bag(bag, target, config, road=load_road(road) if road else None, markers=markers,
                         input_format=input_format, frame_id=frame_id,
                         lane_map=lane_map.load() if lane_map is not None else None, use_bag_map=use_bag_map)
    return summary.to_mapping()


def replay_many(bags: Sequence[Path], out: Path, params: Path | None = None, road: Path | None = None,
                markers: bool = False, input_format: str | None = None, frame_id: str = "map",
                workers: int | None = None, scheduler: str | None = None,
                progress: Callable[..., Any] | None = None, lane_map: MapSource | None = None,
                use_bag_map: bool = True) -> BatchReport:
    """Replay every bag on Dask into ``out`` and write ``replays.csv`` (with ``lane_map``, every bag on that map;
    else each on the map kept with it, unless ``use_bag_map`` is false).

    Raises:
        BagError: If two bags share a folder name.
    """
    names = [Path(b).resolve().name for b in bags]
    if len(set(names)) != len(names):
        raise BagError("bags to replay together need distinct folder names (their outputs are <out>/<name>)")
    name_of = {item_key(name): name for name in names}
    items = [Item(item_key(name), replay_item, (str(bag), str(out / name), str(params) if params else None,
                                                str(road) if road else None, markers, input_format, frame_id,
                                                lane_map, use_bag_map))
             for name, bag in zip(names, bags, strict=True)]
    report = run_items(items, out, workers, scheduler, desc="replaying bags", progress=progress)
    rows = list(report.results.values())
    columns: dict[str, np.ndarray] = {
        "bag": np.array([name_of[key] for key in report.results], dtype=object),
        **{key: np.array([r[key] for r in rows]) for key in ("frames", "frames_skipped", "vehicles", "rows",
                                                              "withheld_estimating")},
        **{f"level_{name}": np.array([r["levels"].get(name, 0) for r in rows]) for name in LEVEL_NAMES},
        **{key: np.array([np.nan if r[key] is None else r[key] for r in rows])
           for key in ("min_leader_ttc_s", "min_conflict_ttc_s")},
        "conflicts": np.array([r["conflicts"]["events"] for r in rows]),
    }
    replace_table(columns, out / TABLE_NAME)
    _merge_conflicts(out, [name_of[key] for key in report.results])
    return report


def _merge_conflicts(out: Path, names: Sequence[str]) -> None:
    """``<out>/conflicts.csv``: the bags' conflict tables one after another, in the order of ``names``."""
    import pandas as pd

    parts = [pd.read_csv(out / name / CONFLICTS_NAME, keep_default_na=False, dtype=str).assign(bag=name)
             for name in names]
    table = pd.concat(parts, ignore_index=True) if parts else pd.DataFrame()
    columns = ["bag", *[c for c in table.columns if c != "bag"]]
    replace_table({c: table[c].to_numpy(dtype=object) for c in columns}, out / CONFLICTS_NAME)

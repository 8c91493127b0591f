"""Where the shipped files (config/, bags/) are: source tree, pip prefix or ament share folder."""

from __future__ import annotations

import sys
from collections.abc import Iterator
from pathlib import Path

SOURCE_ROOT = Path(__file__).resolve().parents[1]
# The project-wide default DRS parameter set (risk_node, drs_bag replay, drs_assess): the safe variant with
# the conflict-point interaction (drs_ros/model/interaction/conflict_point.py), calibrated jointly on NGSIM
# car following and five multi-lane and crossing scenes, chosen by the rule of docs/risk_validation.md
# ("Multi-lane field variants") from held-out results.
DEFAULT_DRS_PARAMETERS = "config/drs_clearance_safe_conflict_point_joint.yaml"
# The default where a lane map is in use (risk_node's map_file, a bag's kept map or drs_bag replay --map): the
# safe variant with the lane-map interaction (drs_ros/model/interaction/lane_map.py), calibrated as the default
# was, with the scenes' networks as maps, chosen by the rule of docs/maps.md ("The field on a map").
DEFAULT_MAP_DRS_PARAMETERS = "config/drs_clearance_safe_lane_map_joint.yaml"
# The parameter sets the project recommends for use, the default first (the second for car-following
# simulation, where it has the lower trajectory error): each has the safety properties of
# drs_ros.model.safety (test/test_safety_properties.py, docs/results.md).
RECOMMENDED_PARAMETERS = (DEFAULT_DRS_PARAMETERS, "config/drs_clearance_safe_ngsim.yaml", DEFAULT_MAP_DRS_PARAMETERS)


def default_parameters_for(with_map: bool) -> str:
    """The shipped default parameter file, with a lane map in use or without."""
    return DEFAULT_MAP_DRS_PARAMETERS if with_map else DEFAULT_DRS_PARAMETERS


def share_candidates() -> Iterator[Path]:
    """Folders that may hold ``config/`` and ``bags/``, most specific first."""
    yield SOURCE_ROOT
    yield Path(sys.prefix) / "share" / "drs_ros"
    try:
        from ament_index_python.packages import get_package_share_directory

        yield Path(get_package_share_directory("drs_ros"))
    except (ImportError, LookupError, OSError, ValueError):
        # Not installed through ament (or no AMENT_PREFIX_PATH): nothing more to try.
        return


def shipped(relative: str) -> Path:
    """Path of a shipped file such as ``config/drs_paper.yaml``.

    Raises:
        FileNotFoundError: If no installation layout has it.
    """
    tried = []
    for root in share_candidates():
        candidate = root / relative
        if candidate.exists():
            return candidate
        tried.append(str(root))
    raise FileNotFoundError(f"shipped file {relative} not found (looked in {', '.join(tried)})")

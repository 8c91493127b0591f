"""Shared fixtures and hypothesis settings (constants and builders are in test/helpers.py)."""

from __future__ import annotations

import os

import pytest
from hypothesis import HealthCheck, settings

from test.helpers import ROOT

settings.register_profile("default", deadline=None, suppress_health_check=[HealthCheck.too_slow])
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "default"))


# The tests that took longest in a clean-clone CI run (over 15 s each, two suites side by side, 2026-12-24): marked
# ``slow`` so that ``pytest -m "not slow"`` answers in a few minutes while working; ``make test`` runs all.
SLOW = (
    "test_packaging.py::test_the_wheel_installs_into_a_fresh_venv_and_every_command_runs",
    "test_kernels.py::test_both_shipped_bags_replay_the_same_on_the_compiled_and_the_numpy_path",
    "test_batch.py::", "test_lint.py::test_type_check_clean", "test_bench_smoke.py::",
    "test_node.py::test_live_conflicts_equal_the_offline_conflict_log", "test_node.py::test_live_replay_equals",
    "test_node.py::test_bad_input_is_dropped_counted_and_never_published",
    "test_node.py::test_field_map_is_the_field_grid_of_the_assessed_frame",
    "test_map_conflicts.py::test_map_conflict_log_of_a_held_out_intersection_against_sumos_ssm",
    "test_drs_assessment.py::test_no_nan_or_inf_for_any_physical_scene", "test_refine_select.py::test_fit_records",
    "test_refine_select.py::test_swarm_then_refinement", "test_bags.py::test_batched_replay_is_identical",
    "test_v2x.py::test_live_bridge_cams_in_denm_out", "test_play_record.py::test_killed_recording_is_recovered",
    "test_play_record.py::test_play_record_preserves_count_order_payload",
)


def pytest_configure(config):
    config.addinivalue_line("markers", "dds: starts real ROS processes (test/netns.py: a private network namespace, "
                                       "or the loopback profile)")
    config.addinivalue_line("markers", "slow: over 15 s in CI (SLOW in test/conftest.py); make test runs them too")


# The longest tests (a clean-clone CI run, 2026-12-24: 26-148 s each), longest first. Each pytest-xdist worker
# starts with its share of them: worksteal gives the workers equal stretches of the collection and steals from the
# end of a stretch, so a long test in the middle of one can start late and hold the end of the suite.
LONGEST = (
    "test_packaging.py::test_the_wheel_installs_into_a_fresh_venv_and_every_command_runs",
    "test_batch.py::test_a_killed_replay_batch_resumes", "test_batch.py::test_a_killed_per_pair_batch_resumes",
    "test_node.py::test_live_conflicts_equal_the_offline_conflict_log", "test_batch.py::test_seeded_fits_on_dask",
    "test_node.py::test_live_replay_equals_offline_replay[sumo-5x]", "test_lint.py::test_type_check_clean",
    "test_bench_smoke.py::test_bench_smoke[bench/scale.py", "test_batch.py::test_per_pair_fits_do_not_depend",
)


def pytest_collection_modifyitems(config, items):
    for item in items:
        if any(key in item.nodeid for key in SLOW):
            item.add_marker(pytest.mark.slow)
    items[:] = _longest_first_in_each_stretch(items, int(os.environ.get("PYTEST_XDIST_WORKER_COUNT", "1")))


def _longest_first_in_each_stretch(items: list, workers: int) -> list:
    """The collection laid out so that each of ``workers`` equal stretches (as worksteal deals them: the first
    gets n // workers, the next the rest's share, ...) begins with every workers-th of :data:`LONGEST`; the
    other tests keep their order."""
    longest = list(dict.fromkeys(item for key in LONGEST for item in items if key in item.nodeid))
    rest = [item for item in items if item not in longest]
    out, left = [], len(items)
    for k in range(workers):
        size = left // (workers - k)
        share = longest[k::workers]
        out += share + rest[:max(0, size - len(share))]
        rest = rest[max(0, size - len(share)):]
        left -= size
    return out + rest
@pytest.fixture
def paper_drs():
    from drs_ros.model import load_parameters

    return load_parameters(ROOT / "config" / "drs_paper.yaml")

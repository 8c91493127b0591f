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
    if not hasattr(config, "workerinput"):
        # In the controller, before any xdist worker starts: the compiled kernels are compiled into numba's cache
        # once (about 5 s of CPU), so that no worker and no node or replay a test starts compiles them too, as
        # each would in a fresh clone until one of them has written the cache.
        from drs_ros import kernels

        kernels.warm_up()


# The longest test (the installed wheel, 101-171 s in clean-clone CI runs) runs first: pytest-xdist's worksteal
# gives each worker a stretch of the collection, and a test that long started in the middle of one can hold the
# end of the suite.
FIRST = "test_packaging.py::test_the_wheel_installs_into_a_fresh_venv_and_every_command_runs"


def pytest_collection_modifyitems(config, items):
    for item in items:
        if any(key in item.nodeid for key in SLOW):
            item.add_marker(pytest.mark.slow)
    items.sort(key=lambda item: FIRST not in item.nodeid)       # stable: the others keep their order


@pytest.fixture
def paper_drs():
    from drs_ros.model import load_parameters

    return load_parameters(ROOT / "config" / "drs_paper.yaml")

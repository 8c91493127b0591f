"""The safety properties of every recommended parameter set (issue 10, docs/design.md, Safety properties and guards).

Each hypothesis example is a batch of scenarios drawn over the properties' whole ranges and run
in one vectorised simulation. The same checks fail on the project's previous default set and on
the paper's Table 1 set, so they are not vacuous.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from drs_ros.model import assess, load_parameters, model_from_parameters, safety
from drs_ros.model.parameters import StoppingPoint
from drs_ros.paths import DEFAULT_DRS_PARAMETERS, RECOMMENDED_PARAMETERS
from test.helpers import FIXTURES, ROOT, frame, random_scene

RECOMMENDED = [ROOT / p for p in RECOMMENDED_PARAMETERS]

braking = st.builds(safety.Case, st.just("braking"), st.floats(0.0, safety.SPEED_MAX),
                    st.floats(*safety.LEADER_DECEL), st.floats(0.0, 200.0))
standing = st.builds(safety.Case, st.just("standing"), st.floats(0.0, safety.SPEED_MAX), st.just(0.0),
                     st.floats(0.0, 300.0))


def _failures(path, cases) -> list[str]:
    model, params = model_from_parameters(load_parameters(path))
    result = safety.check(model, params, cases)
    return [f"{c.name}: start gap {result.start_gap[0, k]:.1f} m, min gap {result.min_gap[0, k]:.2f} m, "
            f"final speed {result.final_speed[0, k]:.2f} m/s"
            for k, c in enumerate(cases) if result.failed[0, k]]


def test_default_is_recommended_first():
    assert RECOMMENDED_PARAMETERS[0] == DEFAULT_DRS_PARAMETERS


@pytest.mark.parametrize("path", RECOMMENDED, ids=lambda p: p.name)
@settings(max_examples=3)
@given(cases=st.lists(braking, min_size=100, max_size=100))
def test_stops_behind_a_leader_braking_to_a_stop(path, cases):
    assert not _failures(path, cases)


@pytest.mark.parametrize("path", RECOMMENDED, ids=lambda p: p.name)
@settings(max_examples=3)
@given(cases=st.lists(standing, min_size=100, max_size=100))
def test_stops_behind_a_standing_vehicle(path, cases):
    assert not _failures(path, cases)


@pytest.mark.parametrize("path", RECOMMENDED, ids=lambda p: p.name)
def test_the_report_grid_corners(path):
    # The range's corners and edges, which random draws rarely hit.
    corners = [safety.Case("braking", 40.0, 8.0), safety.Case("braking", 40.0, 0.5), safety.Case("standing", 40.0),
               safety.Case("braking", 0.0, 8.0)]
    assert not _failures(path, [*safety.report_cases(), *corners])


@pytest.mark.parametrize("path", RECOMMENDED, ids=lambda p: p.name)
@settings(max_examples=30)
@given(seed=st.integers(0, 2**32 - 1))
def test_advice_within_the_named_physical_limits(path, seed):
    pfile = load_parameters(path)
    g = pfile.guards
    # The limits are physical, not numerical: no advice beyond 1 g braking or 0.5 g acceleration.
    assert -10.0 <= g.accel_min < 0 < g.accel_max <= 5.0
    scene = random_scene(np.random.default_rng(seed), 60, length=400.0)
    risk = assess(frame(scene), pfile)
    for name in ("accel", "accel_lat"):
        values = getattr(risk, name)
        assert np.all((values >= g.accel_min) & (values <= g.accel_max)), name


@pytest.mark.parametrize("path", [FIXTURES / "previous_default_drs.yaml", ROOT / "config" / "drs_paper.yaml"],
                         ids=["previous-default", "paper-table1"])
def test_the_properties_fail_on_the_sets_they_were_written_against(path):
    # The previous default (fitted on trajectory error alone) drives into braking leaders; the
    # paper's Table 1 set too (docs/results.md has the counts).
    failures = _failures(path, safety.report_cases())
    assert len(failures) >= 10, failures


def test_the_stopping_point_term_makes_even_the_previous_default_collision_free():
    # The safe variant's guarantee is structural: the same parameters with the term do not collide.
    from dataclasses import replace

    pfile = replace(load_parameters(FIXTURES / "previous_default_drs.yaml"), safety=StoppingPoint())
    model, params = model_from_parameters(pfile)
    result = safety.check(model, params, safety.report_cases())
    assert not result.collided.any()
    assert result.min_gap.min() >= StoppingPoint().margin - 0.05


def test_stopping_point_bound_hand_values():
    from drs_ros.model.field import stopping_point_acceleration

    term = StoppingPoint(deceleration=3.4, margin=2.0, relaxation_time=0.5)
    # Standing leader 52 m ahead at 20 m/s: D = 50 m, v_adm = sqrt(2 * 3.4 * 50) = 18.44 m/s.
    expected = -20.0 ** 2 / (2 * 50.0) - (20.0 - math.sqrt(340.0)) / 0.5
    assert stopping_point_acceleration(52.0, 20.0, 0.0, 0.0, term) == pytest.approx(expected, rel=1e-12)
    # On the profile v = v_adm the bound is exactly -b.
    v = math.sqrt(2 * 3.4 * 50.0)
    assert stopping_point_acceleration(52.0, v, 0.0, 0.0, term) == pytest.approx(-3.4, rel=1e-12)
    # A leader braking at 6 m/s^2 from 20 m/s stops after 400 / 12 m; with b = 3.4 it would be 400 / 6.8.
    d_hard = 10.0 + 400.0 / 12.0 - 2.0
    assert stopping_point_acceleration(10.0, 0.0, 20.0, -6.0, term) == pytest.approx(
        math.sqrt(2 * 3.4 * d_hard) / 0.5, rel=1e-12)
    # No leader: no bound.
    assert stopping_point_acceleration(np.inf, 30.0, 0.0, 0.0, term) == np.inf


def test_equilibrium_gap_of_idm_matches_its_closed_form():
    from drs_ros.model import IDM

    params = {"v0": 30.0, "a_max": 1.2, "b": 1.8, "s0": 2.0, "T": 1.3, "delta": 4.0}
    v = np.array([5.0, 15.0, 25.0])
    s_e = safety.equilibrium_gap(IDM(), {k: np.array([[x]]) for k, x in params.items()}, v)
    np.testing.assert_allclose(s_e[0], IDM.equilibrium_gap(v, params), rtol=1e-6)
    # Above v0 the IDM brakes at every gap: no equilibrium.
    assert np.isinf(safety.equilibrium_gap(IDM(), {k: np.array([[x]]) for k, x in params.items()},
                                           np.array([35.0]))[0, 0])

"""Values a person reads are written at their precision (drs_ros/precision.py): every float column of the tables
has a kind, rounding moves a value by at most half its last place and leaves no float tails or -0.0, and a
replay's risk.csv is its risk.parquet (every bit) at that precision."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest
from hypothesis import given
from hypothesis import strategies as st

from drs_ros.bag import replay_bag
from drs_ros.conflicts import CONFLICT_COLUMNS, SSAM_COLUMNS
from drs_ros.data.scene import RISK_COLUMNS
from drs_ros.precision import DECIMALS, KINDS, SIGNIFICANT_DIGITS, rounded, significant, tidy_value
from test.helpers import ROOT, default_drs_parameters

TEXT_COLUMNS = {"type", "end_reason", "trjFile", "ConflictType", "lane", "class", "ego_class", "foe_class"}


def test_every_column_of_the_person_read_tables_has_a_kind():
    for column in (*RISK_COLUMNS, *CONFLICT_COLUMNS, *SSAM_COLUMNS):
        assert column in KINDS or column in TEXT_COLUMNS, column


def _places(text: str) -> int:
    """Decimal places of a number's text (``12.0`` has none)."""
    if "." not in text or "e" in text or text.endswith(".0"):
        return 0
    return len(text.split(".")[1])


@given(st.floats(-1e12, 1e12), st.sampled_from(sorted(DECIMALS.values())))
def test_rounding_moves_a_value_by_at_most_half_its_last_place(x, decimals):
    out = float(rounded(np.array([x]), decimals)[0])
    assert abs(out - x) <= 0.5 * 10.0 ** -decimals * (1 + 1e-9) + 1e-9 * abs(x) * 1e-6
    assert _places(repr(out)) <= decimals and math.copysign(1.0, out) == math.copysign(1.0, out + 0.0)
    assert tidy_value(x, "length") == float(rounded(np.array([x]), DECIMALS["length"])[0])


@given(st.floats(-1e9, 1e9).filter(lambda v: v == 0 or abs(v) > 1e-300))
def test_significant_digits_keep_six(x):
    out = float(significant(np.array([x]))[0])
    assert out == float(f"{x:.{SIGNIFICANT_DIGITS}g}") + 0.0


def test_no_negative_zero_and_no_float_tails():
    assert repr(float(rounded(np.array([-0.0, -1e-9]), 3)[0])) == "0.0"
    assert [repr(float(v)) for v in rounded(np.array([688.8900000000001, 1.3999999999999986]), 3)] == ["688.89",
                                                                                                       "1.4"]
    assert repr(tidy_value(1735603195.1000001, "time")) == "1735603195.1"


@pytest.fixture(scope="module")
def replay(tmp_path_factory):
    out = tmp_path_factory.mktemp("precision") / "out"
    replay_bag(ROOT / "bags" / "sumo_highway", out, default_drs_parameters(), ssam=True)
    return out


def test_a_replays_csv_is_its_parquet_at_the_written_precision(replay):
    text = pd.read_csv(replay / "risk.csv", dtype=str, keep_default_na=False)
    csv, full = pd.read_csv(replay / "risk.csv"), pd.read_parquet(replay / "risk.parquet")
    assert list(csv.columns) == list(full.columns) and len(csv) == len(full) > 50_000
    assert csv["class"].equals(full["class"]) and set(csv["class"]) <= {"car", "truck", "motorcycle", "unknown"}
    for column in csv.columns.drop("class"):
        kind = KINDS[column]
        if kind == "field":
            np.testing.assert_allclose(csv[column], full[column], rtol=0.5 * 10.0 ** (1 - SIGNIFICANT_DIGITS),
                                       err_msg=column)
            continue
        a, b = csv[column].to_numpy(float), full[column].to_numpy(float)
        finite = np.isfinite(b)
        assert np.array_equal(np.isfinite(a), finite), column
        # Within half a unit of the last written place, up to float64 parsing the text back (its spacing).
        bound = 0.5 * 10.0 ** -DECIMALS[kind] + 2 * np.spacing(np.abs(b[finite]))
        assert np.all(np.abs(a[finite] - b[finite]) <= bound), column
        assert max(_places(v) for v in text[column]) <= DECIMALS[kind], column
    assert not any(v == "-0.0" for column in text.columns for v in text[column])


def test_the_conflict_tables_have_no_float_tails(replay):
    for name in ("conflicts.csv", "conflicts_ssam.csv"):
        text = pd.read_csv(replay / name, dtype=str, keep_default_na=False)
        assert len(text) > 10
        for column in text.columns:
            if column in KINDS and KINDS[column] != "field":
                assert max(_places(v) for v in text[column]) <= DECIMALS[KINDS[column]], (name, column)
        assert not any(v == "-0.0" for column in text.columns for v in text[column]), name

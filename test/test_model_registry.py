"""A new car-following model is one new file: a constant-time-gap model defined here, and nowhere else, registered
with @register_model, works through drs_simulate, drs_calibrate fit and drs_calibrate evaluate."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import ClassVar

import numpy as np
import pandas as pd
import pytest
import yaml

from drs_ros.cli import calibrate as calibrate_cli
from drs_ros.cli import simulate as simulate_cli
from drs_ros.model import MODELS, load_parameters, register_model, result_labels
from drs_ros.model.carfollowing import (
    Budget,
    CarFollowingModel,
    FollowerState,
    LeaderState,
    ParameterSet,
    ParameterValue,
    bumper_gap,
    parameter,
)
from drs_ros.model.parameters import require
from test.helpers import FIXTURES, ROOT


@dataclass(frozen=True)
class ConstantTimeGapParameters(ParameterSet):
    """Gains of a constant-time-gap controller."""

    s0: float = parameter("m", "s_0", "standstill gap")
    T: float = parameter("s", "T", "time gap")
    k1: float = parameter("1/s^2", "k_1", "gap gain")
    k2: float = parameter("1/s", "k_2", "speed-difference gain")

    def validate(self, where: str = "parameters") -> None:
        for name in ("s0", "T", "k1", "k2"):
            require(getattr(self, name) > 0, f"{where}.{name}", "must be > 0")


@register_model
class ConstantTimeGap(CarFollowingModel):
    """a = k1 (s - s0 - T v) + k2 (v_L - v)."""

    name = "ctg"
    label = "constant time gap (test)"
    Parameters = ConstantTimeGapParameters
    bounds: ClassVar[Mapping[str, tuple[float, float]]] = {
        "s0": (2.0, 4.0), "T": (1.0, 2.0), "k1": (0.1, 0.5), "k2": (0.5, 1.5)}
    budget = Budget(particles=10, iterations=5, refine=0)

    def acceleration(self, follower: FollowerState, leader: LeaderState,
                     params: Mapping[str, ParameterValue]) -> np.ndarray:
        gap = bumper_gap(follower, leader)
        return (params["k1"] * (gap - params["s0"] - params["T"] * follower.v)
                + params["k2"] * (leader.v - follower.v))


PAIR = FIXTURES / "pairs" / "fhwa_HV_run-1-veh-68-pair-32.csv"


def test_the_model_is_registered():
    assert MODELS["ctg"] is ConstantTimeGap and "ctg" in result_labels()
    assert ConstantTimeGap.parameter_names == ("s0", "T", "k1", "k2")
    assert ConstantTimeGapParameters.units()["k1"] == "1/s^2"


def test_simulate_fit_and_evaluate_a_model_of_one_file(tmp_path, capsys):
    params = tmp_path / "ctg.yaml"
    params.write_text(yaml.safe_dump({"model": "ctg", "parameters": {"s0": 2.5, "T": 1.4, "k1": 0.2, "k2": 0.8}}))
    assert simulate_cli.main(["--model", "ctg", "--params", str(params), str(PAIR)]) == 0
    assert "model: ctg" in capsys.readouterr().out
    fitted = tmp_path / "fitted.yaml"
    assert calibrate_cli.main(["fit", "--model", "ctg", "--pairs", str(FIXTURES / "pairs"), "--train-fraction",
                               "0.67", "--out", str(fitted)]) == 0
    pfile = load_parameters(fitted)
    assert pfile.model == "ctg" and pfile.fit["iterations"] == 5 and pfile.fit["safety_scenarios"]["collisions"] == 0
    for name, (lo, hi) in ConstantTimeGap.bounds.items():
        assert lo <= pfile.parameters.to_mapping()[name] <= hi
    assert calibrate_cli.main(["evaluate", "--pairs", str(FIXTURES / "pairs"), "--params", str(fitted),
                               "--out", str(tmp_path / "eval")]) == 0
    summary = pd.read_csv(tmp_path / "eval" / "summary.csv")
    assert set(summary.model) == {"ctg"} and set(summary.split) == {"train", "test", "all"}


def test_a_parameter_file_of_the_model_is_checked_by_its_own_rules():
    from drs_ros.model import ParameterError, parse_parameters

    with pytest.raises(ParameterError, match=r"parameters\.k2"):
        parse_parameters({"model": "ctg", "parameters": {"s0": 2.0, "T": 1.0, "k1": 0.2, "k2": -1.0}})
    with pytest.raises(ParameterError, match="'distance' applies to model drs only"):
        parse_parameters({"model": "ctg", "distance": "clearance",
                          "parameters": {"s0": 2.0, "T": 1.0, "k1": 0.2, "k2": 1.0}})


def test_registry_order_is_the_papers_whatever_the_import_order():
    # Tables and command choices list DRS, IDM, DRPFM, then other models (by rank, not by import order).
    from drs_ros.model import result_labels
    from drs_ros.model.carfollowing import models

    names = [m.name for m in models()]
    assert names[:3] == ["drs", "idm", "drpfm"] and "ctg" in names[3:]
    assert result_labels()[:6] == ("drs-centroid", "drs-clearance", "drs-centroid-safe", "drs-clearance-safe",
                                   "idm", "drpfm")


def test_the_parameter_files_and_the_models_import_only_downwards():
    # parameters.py (the file schema) and registry.py never import the models at run time (only for types);
    # the models import them. An import inside a function would hide a cycle: none is allowed either.
    import ast

    for name in ("parameters", "registry"):
        tree = ast.parse((ROOT / "drs_ros" / "model" / f"{name}.py").read_text())
        type_only = {id(n) for node in ast.walk(tree) if isinstance(node, ast.If)
                     and ast.unparse(node.test) == "TYPE_CHECKING" for n in ast.walk(node)}
        runtime = [n for n in ast.walk(tree) if isinstance(n, ast.ImportFrom) and id(n) not in type_only]
        upward = [n.module for n in runtime
                  if any(part in (n.module or "") for part in ("carfollowing", "interaction"))]
        assert not upward, (name, upward)

"""Shared fixtures and hypothesis settings."""

from __future__ import annotations

import os
from pathlib import Path

import pytest
from hypothesis import HealthCheck, settings

ROOT = Path(__file__).resolve().parents[1]
FIXTURES = Path(__file__).resolve().parent / "fixtures"
SHARED_DATA = ROOT.parent / "shared" / "data"

settings.register_profile("default", deadline=None, suppress_health_check=[HealthCheck.too_slow])
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "default"))


def default_drs_parameters():
    """The project's default DRS set, as risk_node, drs_bag replay and drs_assess load it."""
    from drs_ros.model import load_parameters
    from drs_ros.paths import DEFAULT_DRS_PARAMETERS

    return load_parameters(ROOT / DEFAULT_DRS_PARAMETERS)


@pytest.fixture
def paper_drs():
    from drs_ros.model import load_parameters

    return load_parameters(ROOT / "config" / "drs_paper.yaml")

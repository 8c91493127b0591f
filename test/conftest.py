"""Shared fixtures and hypothesis settings (constants and builders are in test/helpers.py)."""

from __future__ import annotations

import os

import pytest
from hypothesis import HealthCheck, settings

from test.helpers import ROOT

settings.register_profile("default", deadline=None, suppress_health_check=[HealthCheck.too_slow])
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "default"))


def pytest_configure(config):
    config.addinivalue_line("markers", "dds: starts real ROS processes (test/netns.py: a private network namespace, "
                                       "or the loopback profile)")


@pytest.fixture
def paper_drs():
    from drs_ros.model import load_parameters

    return load_parameters(ROOT / "config" / "drs_paper.yaml")

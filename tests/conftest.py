"""Shared fixtures: the shipped CRH3 parameter set and common speeds."""

from __future__ import annotations

import pytest

from wheelmaint.parameters import load_vehicle


@pytest.fixture(scope="session")
def crh3():
    """The shipped, calibrated CRH3 parameter set (configs/crh3.yaml)."""
    return load_vehicle("crh3")


@pytest.fixture(scope="session")
def crh3_round(crh3):
    """CRH3 with a round wheel and no eccentricity: the linearisation's reference state."""
    return crh3.replace(a0=0.0, ew=0.0)

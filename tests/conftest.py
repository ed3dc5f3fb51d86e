"""Shared fixtures: the shipped CRH3 parameter set and common speeds."""

from __future__ import annotations

import os
import tempfile

import pytest

# Model results (growth measurements) are cached on disk; tests use a fresh cache of their own so
# that they measure rather than read a developer's cache. Compiled numba code keeps its own cache.
# setdefault: pytest-xdist workers inherit the directory the main process made, and share it.
os.environ.setdefault("WHEELMAINT_CACHE_DIR", tempfile.mkdtemp(prefix="wheelmaint-test-cache-"))

from wheelmaint.parameters import load_vehicle


@pytest.fixture(scope="session")
def crh3():
    """The shipped, calibrated CRH3 parameter set (configs/crh3.yaml)."""
    return load_vehicle("crh3")


@pytest.fixture(scope="session")
def crh3_round(crh3):
    """CRH3 with a round wheel and no eccentricity: the linearisation's reference state."""
    return crh3.replace(a0=0.0, ew=0.0)

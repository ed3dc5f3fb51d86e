"""Fixtures of the wear tests: a CRH3 wheelset spun up to its limit cycle at 300 km/h."""

from __future__ import annotations

import numpy as np
import pytest

from wheelmaint.wear.evolution import WearSettings, spin_up

SPEED_MS = 300.0 / 3.6


@pytest.fixture(scope="session")
def spun_up_at_300_kmh(crh3):
    """``(wheel, settings, state)``: CRH3 on a round wheel (no initial polygon), wear settings with a short
    spin-up, and the state it reaches at 300 km/h (the start of side-by-side and held-mode wear runs)."""
    wheel = crh3.replace(a0=0.0)
    settings = WearSettings(acceleration=2e4, spinup_s=0.2)
    return wheel, settings, spin_up(wheel, SPEED_MS, np.zeros(settings.profile_points), settings)

"""The profile interpolation without modulo (issue 26, round 7): the same values, bit for bit, as the
periodic Catmull-Rom written with Python's float and integer modulo, at any wheel angle."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from wheelmaint.model.profile import profile_value_and_slope

_PROFILE = np.random.default_rng(26).standard_normal(720) * 1e-6


def _with_modulo(profile: np.ndarray, theta: float) -> tuple[float, float]:
    """The interpolation as it was written before round 7 (Python's % on floats and ints)."""
    n = profile.shape[0]
    u = (theta / (2.0 * math.pi)) % 1.0 * n
    j = int(u)
    if j >= n:
        j = n - 1
    t = u - j
    p0, p1, p2, p3 = profile[(j - 1) % n], profile[j], profile[(j + 1) % n], profile[(j + 2) % n]
    t2 = t * t
    t3 = t2 * t
    value = 0.5 * (
        2.0 * p1 + (-p0 + p2) * t + (2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3) * t2 + (-p0 + 3.0 * p1 - 3.0 * p2 + p3) * t3
    )
    slope = 0.5 * (
        (-p0 + p2) + 2.0 * (2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3) * t + 3.0 * (-p0 + 3.0 * p1 - 3.0 * p2 + p3) * t2
    )
    return float(value), float(slope * n / (2.0 * math.pi))


@settings(max_examples=300, deadline=None)
@given(st.floats(min_value=-1e6, max_value=1e6, allow_nan=False))
def test_any_angle_interpolates_as_with_modulo(theta):
    assert profile_value_and_slope(_PROFILE, theta) == _with_modulo(_PROFILE, theta)


def test_the_grid_ends_and_whole_turns_interpolate_as_with_modulo():
    n = _PROFILE.size
    cells = 2.0 * math.pi / n
    for theta in (0.0, -0.0, cells * (n - 1), cells * (n - 1) + 0.5 * cells, 2.0 * math.pi, -cells, -2.0 * math.pi,
                  2.0 * math.pi * (1.0 - 1e-17), -1e-300, 123.0 * 2.0 * math.pi):  # fmt: skip
        assert profile_value_and_slope(_PROFILE, theta) == _with_modulo(_PROFILE, theta), theta

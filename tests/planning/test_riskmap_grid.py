"""The risk map's axes (planning.riskmap.risk_map_grid): speeds and diameters as the risk-map options give them."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from wheelmaint.errors import InputError
from wheelmaint.planning.riskmap import risk_map_grid


def test_the_default_map_is_4_speeds_by_901_diameters():
    speeds, diameters = risk_map_grid(200.0, 350.0, 4, 830.0, 920.0, 0.1)
    np.testing.assert_allclose(speeds, [200.0, 250.0, 300.0, 350.0])
    assert diameters.size == 901
    assert diameters[0] == 830.0 and diameters[-1] == pytest.approx(920.0)


@given(st.floats(100.0, 300.0), st.floats(0.0, 100.0), st.integers(2, 20), st.floats(0.05, 5.0))
def test_axes_span_the_bounds(low_kmh, span_kmh, speeds, step_mm):
    speed_axis, diameters = risk_map_grid(low_kmh, low_kmh + span_kmh, speeds, 830.0, 920.0, step_mm)
    assert speed_axis.size == speeds
    assert speed_axis[0] == pytest.approx(low_kmh) and speed_axis[-1] == pytest.approx(low_kmh + span_kmh)
    np.testing.assert_allclose(np.diff(diameters), step_mm, rtol=1e-9, atol=1e-9)
    assert diameters[-1] <= 920.0 + 0.5 * step_mm + 1e-9


def test_one_speed_is_the_lowest():
    speeds, _ = risk_map_grid(250.0, 300.0, 1, 830.0, 920.0, 1.0)
    np.testing.assert_allclose(speeds, [250.0])


@pytest.mark.parametrize(
    ("args", "message"),
    [
        ((0.0, 350.0, 4, 830.0, 920.0, 0.1), "--from-kmh must be a positive number, got 0"),
        ((200.0, 350.0, 4, 830.0, 920.0, float("nan")), "--step-mm must be a positive number, got nan"),
        ((300.0, 200.0, 4, 830.0, 920.0, 0.1), "need --from-kmh <= --to-kmh"),
        ((200.0, 350.0, 4, 920.0, 920.0, 0.1), "need --from-kmh <= --to-kmh, --from-mm < --to-mm"),
        ((200.0, 350.0, 0, 830.0, 920.0, 0.1), "and --speeds >= 1"),
    ],
)
def test_bad_axes_are_refused_naming_the_option(args, message):
    with pytest.raises(InputError, match=message):
        risk_map_grid(*args)

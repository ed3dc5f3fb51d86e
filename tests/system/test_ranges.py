"""Range: a plausible closed range with its reason, and its one check (scalar and column)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from wheelmaint.errors import InputError
from wheelmaint.ranges import Range

SPREAD = Range(0.0, 30.0, "a speed spread of 0-30 km/h about the level")


@given(st.floats(allow_nan=True, allow_infinity=True))
def test_check_passes_exactly_the_values_in_the_closed_range(value):
    inside = 0.0 <= value <= 30.0  # False for NaN
    assert SPREAD.contains(value) is inside
    if inside:
        assert SPREAD.check("f.yaml:3", "sd_kmh", value) == value
    else:
        with pytest.raises(InputError) as info:
            SPREAD.check("f.yaml:3", "sd_kmh", value)
        assert str(info.value) == f"f.yaml:3: sd_kmh = {value:g} is not plausible ({SPREAD.why})"


def test_the_bounds_are_inside():
    assert SPREAD.check("w", "x", 0.0) == 0.0 and SPREAD.check("w", "x", 30.0) == 30.0


@given(st.lists(st.floats(-10.0, 40.0) | st.just(math.nan), min_size=1, max_size=20))
def test_check_column_refuses_the_first_value_outside_naming_its_row(values):
    column = np.asarray(values)
    outside = [i for i, v in enumerate(values) if not SPREAD.contains(v)]
    if not outside:
        SPREAD.check_column(column, "sd_kmh", lambda i: f"c.csv:{i + 2}")
        return
    with pytest.raises(InputError) as info:
        SPREAD.check_column(column, "sd_kmh", lambda i: f"c.csv:{i + 2}")
    first = outside[0]
    assert str(info.value).startswith(f"c.csv:{first + 2}: sd_kmh = {values[first]:g} is not plausible")


@given(st.floats(0.5, 2.0), st.floats(100.0, 1000.0))
def test_a_scaled_range_is_the_range_in_the_unit_of_its_reference(ratio, model_hz):
    relative = Range(0.8, 1.2, "within +-20 % of the model's")
    scaled = relative.scaled(model_hz)
    assert (scaled.low, scaled.high, scaled.why) == (0.8 * model_hz, 1.2 * model_hz, relative.why)
    assert scaled.contains(ratio * model_hz) is (0.8 * model_hz <= ratio * model_hz <= 1.2 * model_hz)

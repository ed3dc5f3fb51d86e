"""The cumulative e-folds along the diameter (the trapezoid rule over radius, dr = dD / 2) computed in one
buffer: bit for bit the formula it replaces, and the analytic integral of a constant growth."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from wheelmaint.fleet.diameter_growth import _cumulative_efolds


def _formula(growth: np.ndarray, d: np.ndarray) -> np.ndarray:
    g0 = np.nan_to_num(growth)
    steps = np.cumsum(0.5 * (g0[..., 1:] + g0[..., :-1]) * np.diff(d) / 2.0, axis=-1)
    return np.concatenate((np.zeros(growth.shape[:-1] + (1,)), steps), axis=-1)


_GROWTH = st.one_of(st.floats(-50.0, 50.0), st.just(np.nan))


@settings(max_examples=100, deadline=None)
@given(
    values=arrays(np.float64, st.tuples(st.integers(1, 4), st.integers(2, 60)), elements=_GROWTH),
    dtype=st.sampled_from([np.float64, np.float32]),
    start_mm=st.floats(800.0, 930.0),
    step_mm=st.floats(0.001, 1.0),
)
def test_equals_the_trapezoid_formula_bit_for_bit(values, dtype, start_mm, step_mm):
    growth = values.astype(dtype)
    d = start_mm + step_mm * np.arange(growth.shape[-1])
    got = _cumulative_efolds(growth, d)
    expected = _formula(growth, d)
    assert got.dtype == expected.dtype
    np.testing.assert_array_equal(got, expected)


def test_a_constant_growth_gains_growth_times_the_radius_worn():
    d = np.linspace(830.0, 920.0, 901)
    got = _cumulative_efolds(np.full(d.size, 2.0), d)  # 2 e-folds per mm of radius
    np.testing.assert_allclose(got, 2.0 * (d - d[0]) / 2.0, rtol=1e-12, atol=1e-12)
    assert _cumulative_efolds(np.full(d.size, np.nan), d).max() == 0.0  # nothing grows: NaN counts as 0

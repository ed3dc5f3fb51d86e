"""weighted_quantiles' path for equal weights (f2's nodes under one law) against the sort it replaces:
the same value, bit for bit, ties and -inf (nothing grows) included."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from wheelmaint.planning.evaluation import weighted_quantiles


def _by_sorting(values: np.ndarray, weights: np.ndarray, qs) -> list[np.ndarray]:
    """The general path: sort each column, accumulate the weights, take the first value reaching q."""
    order = np.argsort(values, axis=0)
    sorted_values = np.take_along_axis(values, order, axis=0)
    cumulative = np.cumsum(weights[order], axis=0)
    columns = np.arange(values.shape[1])
    return [sorted_values[np.argmax(cumulative >= q - 1e-12, axis=0), columns] for q in qs]


_VALUES = st.one_of(st.floats(-5.0, 5.0, width=32), st.sampled_from([-np.inf, 0.0, 1.0]))


@settings(max_examples=200, deadline=None)
@given(
    values=st.integers(1, 41).flatmap(
        lambda s: arrays(np.float32, st.tuples(st.just(s), st.integers(1, 30)), elements=_VALUES)
    ),
    qs=st.lists(st.floats(0.0, 1.0), min_size=1, max_size=3),
)
def test_equal_weights_give_the_sorted_quantile_bit_for_bit(values, qs):
    weights = np.full(values.shape[0], 1.0 / values.shape[0])
    got = weighted_quantiles(values, weights, qs)
    expected = _by_sorting(values, weights, qs)
    for a, b in zip(got, expected, strict=True):
        assert a.dtype == b.dtype
        np.testing.assert_array_equal(a, b)


def test_unequal_weights_take_the_general_path():
    values = np.array([[0.0, 3.0], [1.0, 2.0], [2.0, 1.0]])
    weights = np.array([0.7, 0.2, 0.1])
    (median,) = weighted_quantiles(values, weights, [0.5])
    # 0.7 of the weight on the first row: its value in each column, whatever the order
    np.testing.assert_array_equal(median, [0.0, 3.0])

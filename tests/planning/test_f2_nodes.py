"""The f2 scenarios' nodes: the normal quantiles at the midpoints of F2_NODES equal-probability bins,
computed with the standard library (no scipy.special import when a plan runs)."""

from __future__ import annotations

import numpy as np
from scipy.special import ndtri

from wheelmaint.planning.evaluation import F2_NODES, FrequencyBelief


def test_nodes_are_the_normal_quantiles_of_equal_probability_bins():
    offsets, weights = FrequencyBelief(None, 0.25, "test").nodes()
    q = (np.arange(F2_NODES) + 0.5) / F2_NODES
    np.testing.assert_allclose(offsets, 0.25 * ndtri(q), rtol=0, atol=1e-15)  # scipy's quantile, to rounding
    np.testing.assert_allclose(offsets, -offsets[::-1], rtol=0, atol=1e-15)  # symmetric about the nominal f2
    assert offsets[F2_NODES // 2] == 0.0 and np.all(np.diff(offsets) > 0)
    assert np.isclose(weights.sum(), 1.0) and np.all(weights == weights[0])


def test_a_known_f2_has_one_node():
    offsets, weights = FrequencyBelief(600.0, 0.0, "measured").nodes()
    assert offsets.tolist() == [0.0] and weights.tolist() == [1.0]

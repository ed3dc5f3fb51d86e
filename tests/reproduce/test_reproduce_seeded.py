"""Reproduce's "grown" is the seeded (+-a) growth of the order, with its sign and a stated threshold, and the
non-integer claims are tested at the paper's own n (issue 28, item 5)."""

from __future__ import annotations

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from wheelmaint.reproduce.findings import seeded_grew, seeded_rate, seeded_text
from wheelmaint.reproduce.measure import candidate_orders, seeded_key
from wheelmaint.reproduce.plan import (
    MODEL_ORDERS,
    PAPER_NON_INTEGER,
    SEEDED_GROWTH_THRESHOLD,
    THRESHOLDS,
    paper_detuned_order,
    plan_for,
)
from wheelmaint.wear.growth import GrowthPoint


def _point(efolds: float, order: int = 45, n: float = 22.472, family: int = 2, excited: bool = True) -> GrowthPoint:
    return GrowthPoint(80.0, 0.92, order, n, excited, efolds, 0.0, 0.0, 43.0, 300, family)


def test_the_non_integer_n_are_the_papers_speed_ratios():
    # Section 5: 299.9 beside 308.7 (n = 18), 247.0 beside 252.3 (n = 22), 194.0 beside 197.6 (n = 28)
    assert PAPER_NON_INTEGER == ((18.0, 308.7, 299.9), (22.0, 252.3, 247.0), (28.0, 197.6, 194.0))
    others = [n for n in MODEL_ORDERS if not float(n).is_integer()]
    assert others == pytest.approx([18.5282, 22.4721, 28.5196], abs=1e-4)
    assert [paper_detuned_order(*row) for row in PAPER_NON_INTEGER] == pytest.approx(others, abs=1e-4)
    # 2n is not an integer there: the paper's own detunings of order 2n are about +-0.05
    assert [round(2 * n - round(2 * n), 3) for n in others] == [0.056, -0.056, 0.039]
    for quick in (True, False):
        plan = plan_for(quick)
        assert plan.model_orders == MODEL_ORDERS
        assert plan.stage_second_orders == (MODEL_ORDERS[3], 22.0)
    assert plan_for(True).seeded_max_revolutions < plan_for(False).seeded_max_revolutions == 6000


def test_the_candidate_orders_are_those_the_wear_can_excite():
    assert candidate_orders(22.4721) == [(22, 1), (23, 1), (45, 2), (67, 3)]
    assert candidate_orders(18.0) == [(18, 1), (36, 2), (54, 3)]
    assert candidate_orders(40.2) == [(40, 1), (41, 1), (80, 2)]  # 3n = 120.6: above order 100
    assert candidate_orders(2.6) == [(5, 2), (8, 3)]  # orders below 4 are not polygons


@given(st.floats(-60.0, 60.0))
def test_grown_is_a_seeded_growth_above_the_threshold_with_its_sign(efolds):
    point = _point(efolds)
    assert seeded_grew(point) == (efolds > SEEDED_GROWTH_THRESHOLD)
    assert seeded_rate(point) == efolds
    text = seeded_text(point)
    assert f"{efolds:+.1f} e-folds/mm" in text and "delta = " in text
    assert ("did not grow" in text) != seeded_grew(point)


def test_no_vibration_is_no_growth_and_the_threshold_is_stated():
    quiet = _point(math.nan, excited=False)
    assert not seeded_grew(quiet) and seeded_rate(quiet) == -math.inf and "no vibration" in seeded_text(quiet)
    assert THRESHOLDS["SEEDED_GROWTH_THRESHOLD"] == SEEDED_GROWTH_THRESHOLD == 1.0
    assert seeded_key(299.90000000001, 18, 1) == seeded_key(299.9, 18, 1)

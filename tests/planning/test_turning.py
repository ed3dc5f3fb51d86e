"""The turning solver: targets below the routine cut, out of forbidden targets, within bogie and car limits."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.testing import assert_allclose

from wheelmaint.planning.turning import best_targets, forbidden_targets, solve_turning

LIMIT = 830.0


def test_forbidden_targets_cover_every_start_whose_interval_touches_a_window():
    high = np.array([[905.0, 912.0], [860.0, 867.0]])
    forbidden = forbidden_targets(high, interval_drop_mm=2.0, margin_mm=0.2)
    assert_allclose(forbidden, [[859.8, 869.2], [904.8, 914.2]])
    # a target at the upper edge runs clear below it only after W + margin
    for target, bad in ((914.3, False), (914.1, True), (904.7, False), (904.9, True), (869.3, False)):
        hit = any(lo < target and hi > target - 2.0 for lo, hi in high)
        inside = any(lo < target < hi for lo, hi in forbidden)
        assert inside == bad and (not hit or inside)


def test_best_targets_step_down_below_a_forbidden_interval():
    forbidden = np.array([[859.8, 869.2], [904.8, 914.2]])
    assert_allclose(best_targets(np.array([915.0, 910.0, 900.0, 865.0]), forbidden), [915.0, 904.8, 900.0, 859.8])


@st.composite
def events(draw):
    n = draw(st.integers(1, 24))
    pre = np.array(draw(st.lists(st.floats(825.0, 925.0), min_size=n, max_size=n)))
    bogie = np.array([f"b{i // 2}" for i in range(n)])
    car = np.array([f"c{i // 4}" for i in range(n)])
    windows = draw(st.lists(st.tuples(st.floats(830.0, 920.0), st.floats(0.1, 8.0)), max_size=4))
    high = np.array([[lo, lo + w] for lo, w in windows]) if windows else np.empty((0, 2))
    return pre, bogie, car, high, draw(st.floats(1.0, 5.0)), draw(st.floats(0.0, 3.0))


@settings(max_examples=150, deadline=None)
@given(events(), st.floats(0.5, 4.0), st.floats(1.0, 8.0))
def test_a_scheduled_turning_respects_every_rule(event, bogie_limit, car_limit):
    pre, bogie, car, high, drop, margin = event
    cut = 3.0
    forbidden = forbidden_targets(high, drop, margin)
    solution = solve_turning(
        pre,
        np.ones(pre.size, dtype=bool),
        cut,
        forbidden,
        bogie,
        car,
        bogie_limit_mm=bogie_limit,
        car_limit_mm=car_limit,
        limit_mm=LIMIT,
    )
    live = ~solution.replace
    target = solution.target_mm
    # at least the routine cut, and never below the limit
    assert np.all(target[live] <= pre[live] - cut + 1e-9)
    assert np.all(target[live] >= LIMIT - 1e-9)
    # replaced exactly where the routine cut already crosses the limit (a deeper cut for a mate stops at the
    # group cap, which lies above the limit, so it never forces a replacement)
    assert np.array_equal(solution.replace, pre - cut < LIMIT)
    if not high.size:
        assert not solution.in_window.any()  # no window, nothing to flag
    # out of the forbidden targets unless flagged
    for t, flagged in zip(target[live], solution.in_window[live], strict=True):
        if any(lo < t < hi for lo, hi in forbidden):
            assert flagged
    # within the group limits
    for labels, limit in ((bogie, bogie_limit), (car, car_limit)):
        for name in np.unique(labels[live]):
            values = target[live & (labels == name)]
            assert values.max() - values.min() <= limit + 1e-6


def test_an_unscheduled_turning_pulls_in_a_mate_only_when_the_limit_needs_it():
    pre = np.array([906.0, 905.5, 905.0, 904.8])
    bogie = np.array(["b1", "b1", "b2", "b2"])
    car = np.array(["c", "c", "c", "c"])
    turned = np.array([True, False, False, False])
    forbidden = forbidden_targets(np.array([[895.0, 905.0]]), 2.0, 0.2)
    solution = solve_turning(
        pre, turned, 3.0, forbidden, bogie, car, bogie_limit_mm=2.0, car_limit_mm=20.0, limit_mm=LIMIT
    )
    # the turned wheel must go below 894.8 to clear the window: its bogie mate (905.5) joins it
    assert solution.target_mm[0] <= 894.8 + 1e-9
    assert solution.turned[1] and not solution.turned[2]
    assert abs(solution.target_mm[0] - solution.target_mm[1]) <= 2.0 + 1e-9


def test_group_minimum_treats_a_missing_label_as_its_own_group():
    from wheelmaint.planning.turning import _group_min, group_codes

    codes = group_codes(np.array(["B1", "B1", None, "B2", None], dtype=object))
    got = _group_min(codes, np.array([3.0, 1.0, 2.0, 5.0, np.inf]))
    np.testing.assert_array_equal(got, [1.0, 1.0, 2.0, 5.0, np.inf])


@settings(max_examples=50, deadline=None)
@given(labels=st.lists(st.integers(0, 6), min_size=1, max_size=30), seed=st.integers(0, 1000))
def test_integer_codes_are_their_own_groups(labels, seed):
    """Labels that are non-negative integers already give the groups their text labels give: the group
    minimum is the same whether the labels are the codes or their names."""
    from wheelmaint.planning.turning import _group_min, group_codes

    values = np.random.default_rng(seed).uniform(800.0, 900.0, len(labels))
    codes = np.asarray(labels)
    assert group_codes(codes) is codes
    named = group_codes(np.array([f"B{x}" for x in labels], dtype=object))
    np.testing.assert_array_equal(_group_min(codes, values), _group_min(named, values))


def test_a_callers_own_large_integer_ids_group_like_their_text():
    from wheelmaint.planning.turning import group_codes

    ids = np.array([10**12, 7, 10**12, 3 * 10**11, 7])
    codes = group_codes(ids)
    assert codes.max() < ids.size  # dense: the group tables have one entry per code
    same_group = codes[:, None] == codes[None, :]
    np.testing.assert_array_equal(same_group, ids[:, None] == ids[None, :])  # equal ids, one group; only they
    np.testing.assert_array_equal(group_codes(np.array([2, 0, 2])), [2, 0, 2])  # a fleet's codes as they are

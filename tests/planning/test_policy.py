"""The plan's turning policy (issue 25): the optimal policy's guarded targets against the programme's own
choice, and the three policies' windows."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from wheelmaint.fleet.costs import Costs
from wheelmaint.planning.optimal import IntervalCosts, LifeRules, solve_life_policy, target_grid
from wheelmaint.planning.policy import guarded_forbidden
from wheelmaint.planning.turning import best_targets

DROP, CUT, KM, LIMIT = 2.0, 3.0, 200_000.0, 830.0
RULES = LifeRules(interval_drop_mm=DROP, interval_km=KM, cut_mm=CUT, limit_mm=LIMIT)


def _life(eur: np.ndarray):
    target = target_grid(880.0, LIMIT, DROP, CUT)
    zeros = np.zeros(target.size)
    eur_of_target = np.interp(np.arange(target.size), np.linspace(0, target.size - 1, eur.size), eur)
    polygon = IntervalCosts(target, zeros, zeros, eur_of_target)
    return solve_life_policy(polygon, RULES, Costs())


@settings(max_examples=30, deadline=None)
@given(st.lists(st.floats(0.0, 3000.0), min_size=6, max_size=6))
def test_without_a_guard_the_targets_are_the_programmes_own(eur):
    """With guard 0, the largest allowed target at or below each routine target is the programme's
    ``next_target_mm`` (to the grid's rounding: the routine target off the grid lies between two points)."""
    life = _life(np.asarray(eur))
    forbidden = guarded_forbidden(life, 0.0)
    pre = life.target_mm[:-2] - DROP  # wheels at the end of an interval from each grid target
    wanted = life.next_target_mm(pre)
    keep = np.isfinite(wanted)
    got = best_targets(pre[keep] - CUT, forbidden)
    step = life.target_mm[0] - life.target_mm[1]
    assert np.all(got <= pre[keep] - CUT + 1e-9)  # never less than the routine cut
    turn = lambda t: np.interp(-t, -life.target_mm, life.value_eur) - Costs().diameter_eur_per_mm * t  # noqa: E731
    # the guarded choice is as good as the programme's own within one grid step of rounding
    assert np.all(turn(got) <= turn(wanted[keep]) + Costs().diameter_eur_per_mm * step + 1e-6)


@settings(max_examples=30, deadline=None)
@given(st.lists(st.floats(0.0, 3000.0), min_size=6, max_size=6), st.floats(0.0, 500.0))
def test_a_guarded_target_is_never_worse_than_the_guard(eur, guard):
    """Every target the guard allows is within ``guard`` of the best of the lower ones, and a wheel is
    cut deeper than its routine target only where some lower target saves more than the guard."""
    life = _life(np.asarray(eur))
    forbidden = guarded_forbidden(life, guard)
    turn = life.value_eur - Costs().diameter_eur_per_mm * life.target_mm
    routine = life.target_mm[:-1]  # routine targets on the grid
    got = best_targets(routine, forbidden)
    for r, g in zip(routine, got, strict=True):
        lower = life.target_mm <= r + 1e-9
        j = int(np.argmin(np.abs(life.target_mm - g)))
        assert turn[j] <= turn[lower].min() + guard + 1e-6
        if g < r - 1e-9:  # went deeper: the routine target was worse by more than the guard
            k = int(np.argmin(np.abs(life.target_mm - r)))
            assert turn[k] > turn[life.target_mm < r - 1e-9].min() + guard - 1e-6


def test_a_guard_larger_than_any_saving_leaves_the_routine_cut():
    life = _life(np.array([3000.0, 0.0, 3000.0, 0.0, 3000.0, 0.0]))
    assert guarded_forbidden(life, 0.0).size > 0  # the programme does move targets here
    assert guarded_forbidden(life, 1e9).size == 0


@pytest.mark.parametrize("policy", ["rule", "routine", "optimal"])
def test_each_policy_sets_its_windows(policy):
    from types import SimpleNamespace

    from wheelmaint.planning.policy import level_policy

    high = np.array([[850.0, 860.0]])
    target = target_grid(920.0, LIMIT, DROP, CUT)
    grid = np.linspace(820.0, 925.0, 211)
    growth = np.where((grid > 850.0) & (grid < 860.0), 3.0, -0.5)  # e-folds per mm of radius inside the window
    cumulative = np.cumsum(growth)[None, None, :] * (grid[1] - grid[0]) / 2.0
    evaluation = SimpleNamespace(
        speed_kmh=300.0,
        high_intervals=lambda: high,
        grid_mm=grid,
        cumulative=cumulative,
        weights=np.ones(1),
    )
    fleet = SimpleNamespace(
        policy=policy,
        costs=Costs(),
        turning=SimpleNamespace(interval_km=KM, cut_mm=CUT),
        new_diameter_mm=920.0,
        limit_diameter_mm=LIMIT,
        reprofile_margin_mm=0.2,
        diameter_drop_per_km=lambda: DROP / KM,
    )
    lp = level_policy(fleet, evaluation)
    assert target.size > 0
    if policy == "rule":
        assert lp.forbidden_mm is None and np.array_equal(lp.visit_high_mm, high)
    else:
        assert lp.visit_high_mm.size == 0
    if policy == "routine":
        assert lp.forbidden_mm.size == 0
    if policy == "optimal":
        from wheelmaint.planning.optimal import fixed_policy_life, routine_life
        from wheelmaint.planning.policy import life_problem

        polygon, rules = life_problem(fleet, evaluation, fleet.costs)
        guarded = fixed_policy_life(
            polygon, rules, fleet.costs, lambda d: float(best_targets(np.array([d - CUT]), lp.forbidden_mm)[0])
        )
        optimum = lp.lives["optimum"]
        assert optimum.rate_eur_per_km <= guarded.rate_eur_per_km + 1e-15
        assert guarded.rate_eur_per_km <= routine_life(polygon, rules, fleet.costs).rate_eur_per_km + 1e-12
        assert lp.guard_eur == pytest.approx(0.005 * optimum.cost_eur[0])

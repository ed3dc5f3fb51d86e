"""The life-optimal turning programme: exact against brute force, analytic limits, the interval cost."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from wheelmaint.fleet.costs import Costs
from wheelmaint.planning.optimal import (
    IntervalCosts,
    LifeRules,
    interval_costs,
    routine_life,
    solve_life_policy,
    target_grid,
)

DROP, CUT, KM, LIMIT = 2.0, 3.0, 200_000.0, 830.0
RULES = LifeRules(interval_drop_mm=DROP, interval_km=KM, cut_mm=CUT, limit_mm=LIMIT)


def _polygon(target: np.ndarray, eur: np.ndarray) -> IntervalCosts:
    zeros = np.zeros(target.size)
    return IntervalCosts(target, zeros, zeros, np.asarray(eur, dtype=float))


def _brute_force_rate(polygon: IntervalCosts, costs: Costs, stride: int) -> float:
    """Smallest cost per km over every feasible sequence of targets from the new wheel."""
    t = polygon.target_mm
    stage = polygon.polygon_eur + costs.diameter_eur_per_mm * DROP
    p = costs.diameter_eur_per_mm
    best = math.inf

    def walk(j: int, cost: float, intervals: int) -> None:
        nonlocal best
        cost += stage[j]
        intervals += 1
        end = t[j] - DROP
        best = min(best, (cost + costs.replacement_eur + p * (end - LIMIT)) / (intervals * KM))
        for k in range(j + stride, t.size):
            walk(k, cost + costs.wheelset_turning_eur + p * (end - t[k]), intervals)

    walk(0, 0.0, 0)
    return best


@settings(max_examples=40, deadline=None)
@given(
    eur=st.lists(st.floats(0.0, 5000.0), min_size=40, max_size=40),
    turning=st.floats(0.0, 2000.0),
    replacement=st.floats(0.0, 20000.0),
)
def test_programme_rate_is_the_brute_force_minimum(eur, turning, replacement):
    # a coarse grid (1 mm) keeps the enumeration small: new 850 mm, limit 830, stride 5
    costs = Costs(wheelset_turning_eur=turning, replacement_eur=replacement)
    target = 850.0 - np.arange(19.0)  # down to limit + drop = 832
    polygon = _polygon(target, np.asarray(eur[: target.size]))
    policy = solve_life_policy(polygon, RULES, costs)
    expected = _brute_force_rate(polygon, costs, stride=5)
    assert policy.rate_eur_per_km == pytest.approx(expected, rel=1e-9, abs=1e-12)
    assert policy.value_eur[0] == pytest.approx(0.0, abs=1e-6 * (1.0 + abs(policy.cost_eur).max()))
    path = policy.nominal_path()
    assert all(b <= a - DROP - CUT + 1e-9 for a, b in zip(path, path[1:], strict=False))
    assert path[-1] - DROP >= LIMIT - 1e-9


def test_without_polygon_cost_the_optimum_is_the_routine_policy():
    costs = Costs(polygon_eur_per_km=0.0)
    target = target_grid(920.0, LIMIT, DROP, CUT)
    polygon = _polygon(target, np.zeros(target.size))
    optimal, routine = solve_life_policy(polygon, RULES, costs), routine_life(polygon, RULES, costs)
    assert optimal.rate_eur_per_km == pytest.approx(routine.rate_eur_per_km, rel=1e-12)
    # 920 mm down by 5 mm an interval while the interval ends at or above 830: 18 intervals
    assert optimal.nominal_path() == routine.nominal_path() == [920.0 - 5.0 * k for k in range(18)]


def test_a_costly_band_of_targets_is_stepped_over_when_it_pays():
    costs = Costs()
    target = target_grid(920.0, LIMIT, DROP, CUT)
    eur = np.where((target < 895.2) & (target > 893.0), 1e6, 0.0)  # the routine path hits 895.0
    polygon = _polygon(target, eur)
    optimal, routine = solve_life_policy(polygon, RULES, costs), routine_life(polygon, RULES, costs)
    path = np.array(optimal.nominal_path())
    assert not np.any((path < 895.2) & (path > 893.0))
    assert optimal.rate_eur_per_km < routine.rate_eur_per_km


def test_grid_steps_divide_the_routine_stride():
    grid = target_grid(920.0, 830.0, 2.0 / 3.0, 3.1)
    stride = (2.0 / 3.0 + 3.1) / (grid[0] - grid[1])
    assert stride == pytest.approx(round(stride), abs=1e-9)
    assert grid[-1] - 2.0 / 3.0 >= 830.0 - 1e-9 and grid[-1] - 2.0 / 3.0 - (grid[0] - grid[1]) < 830.0


def test_next_target_of_a_group_and_replacement():
    costs = Costs()
    target = target_grid(920.0, LIMIT, DROP, CUT)
    policy = solve_life_policy(_polygon(target, np.zeros(target.size)), RULES, costs)
    out = policy.next_target_mm(np.array([900.0, 833.0]))
    assert out[0] == pytest.approx(897.0)  # routine cut, on the grid
    assert math.isnan(out[1])  # 830 would be the target: the next interval ends below the limit


def test_interval_cost_of_a_constant_growth_is_the_analytic_exposure():
    # one family growing g e-folds per mm of radius everywhere: amplitude a0 * exp(g * (T - x) / 2)
    g, a0 = 4.0, 0.5
    grid = np.linspace(800.0, 940.0, 2801)
    cumulative = (g * (grid - grid[0]) / 2.0)[None, None, :]
    costs = Costs(polygon_exposure_um=10.0, polygon_hard_limit_um=1e6)
    out = interval_costs(np.array([900.0]), grid, cumulative, np.ones(1), interval_drop_mm=DROP, interval_km=KM,
                         cut_mm=CUT, roughness_um=a0, costs=costs)  # fmt: skip
    onset_mm = 2.0 * math.log(10.0 / a0) / g  # diameter worn before the polygon passes 10 um: 1.50 mm
    expected_km = KM * (1.0 - onset_mm / DROP)
    assert out.exposure_km[0] == pytest.approx(expected_km, abs=KM / 40)  # one sample of 41
    assert out.p_forced[0] == 0.0
    hard = interval_costs(np.array([900.0]), grid, cumulative, np.ones(1), interval_drop_mm=DROP, interval_km=KM,
                          cut_mm=CUT, roughness_um=a0, costs=Costs(polygon_exposure_um=10.0,
                                                                  polygon_hard_limit_um=20.0))  # fmt: skip
    assert hard.p_forced[0] == 1.0
    assert hard.exposure_km[0] < out.exposure_km[0]


def test_wear_spread_keeps_slack_for_fast_wheels_and_its_rate_is_the_simulated_one():
    costs = Costs()
    sd = 0.15
    target = target_grid(920.0, LIMIT, DROP, CUT, wear_rate_sd=sd)
    assert target[-1] < LIMIT + DROP  # a slow-wearing wheel can run an interval from below limit + drop
    zeros = _polygon(target, np.zeros(target.size))
    rules = LifeRules(DROP, KM, CUT, LIMIT, wear_rate_sd=sd, wear_rate_persists=False)
    optimal, routine = solve_life_policy(zeros, rules, costs), routine_life(zeros, rules, costs)
    assert optimal.rate_eur_per_km <= routine.rate_eur_per_km + 1e-15
    # the expected rate is what a Monte Carlo of the same three-node wear process gives
    nodes = optimal.wear_nodes
    rng = np.random.default_rng(3)
    costs_total = km_total = 0.0
    for _ in range(3000):
        j, cost, km = 0, 0.0, 0.0
        while True:
            q = rng.choice(len(nodes), p=[w for _, w in nodes])
            drop = DROP * nodes[q][0]
            t = target[j]
            if t - drop < LIMIT:
                cost += costs.replacement_eur + costs.diameter_eur_per_mm * (t - LIMIT)
                km += KM * (t - LIMIT) / drop
                break
            cost += costs.diameter_eur_per_mm * drop
            km += KM
            nxt = int(optimal.choice[j, q])
            if nxt < 0:
                cost += costs.replacement_eur + costs.diameter_eur_per_mm * (t - drop - LIMIT)
                break
            cost += costs.wheelset_turning_eur + costs.diameter_eur_per_mm * (t - drop - target[nxt])
            j = nxt
        costs_total += cost
        km_total += km
    assert costs_total / km_total == pytest.approx(optimal.rate_eur_per_km, rel=0.01)


def test_persistent_and_independent_wear_rates_both_beat_the_routine_under_their_own_dynamics():
    # with a window to avoid, the independent-interval model spends end-of-life slack that a persistent
    # rate needs; both stay no worse than the routine policy under their own dynamics
    costs = Costs()
    target = target_grid(920.0, LIMIT, DROP, CUT, wear_rate_sd=0.15)
    eur = np.where((target < 880.2) & (target > 878.0), 300.0, 0.0)
    polygon = _polygon(target, eur)
    for persists in (False, True):
        rules = LifeRules(DROP, KM, CUT, LIMIT, wear_rate_sd=0.15, wear_rate_persists=persists)
        optimal, routine = solve_life_policy(polygon, rules, costs), routine_life(polygon, rules, costs)
        assert optimal.rate_eur_per_km <= routine.rate_eur_per_km + 1e-15
    independent = solve_life_policy(polygon, LifeRules(DROP, KM, CUT, LIMIT, 0.15, wear_rate_persists=False), costs)
    persistent = solve_life_policy(polygon, LifeRules(DROP, KM, CUT, LIMIT, 0.15, wear_rate_persists=True), costs)
    assert persistent.km[0] != independent.km[0]  # the dynamics differ

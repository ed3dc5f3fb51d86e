"""What the planning speed-ups of issue 23 (rounds 5 and 7) must keep: a price shared between calls is
the price computed alone, the interval kernel is the reference formula, an interval left unsampled is
priced as its samples price it, the action text is Action.text, and the urgency order on the planner's
kinds is the one read back from plan.csv's text."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pandas as pd
from hypothesis import given, settings
from hypothesis import strategies as st

from wheelmaint.fleet.costs import Costs
from wheelmaint.fleet.wheelsets import structure_label
from wheelmaint.planning.actions import Action
from wheelmaint.planning.optimal import GrowthTable, interval_costs
from wheelmaint.planning.plan_table import _action_texts, _labels
from wheelmaint.planning.planner import urgency_order
from wheelmaint.planning.value import IntervalPrices, polygon_of_intervals


def _growth(seed: int, scenarios: int = 5, families: int = 3):
    """A random growth table on a 0.05 mm grid: (S, K, G) cumulative e-folds, float32 as the planner has it."""
    rng = np.random.default_rng(seed)
    grid = np.linspace(830.0, 920.0, 1801)
    cumulative = np.cumsum(rng.normal(0.0, 0.05, (scenarios, families, grid.size)), axis=-1).astype(np.float32)
    return grid, cumulative, rng.random(scenarios) + 0.1


def _reference_costs(targets, grid, cumulative, weights, drop, km, costs, roughness_um):
    """interval_costs as written before the row-gather kernel: the (S, K, T, N) interpolation and a
    strided maximum over families (no roughness or wear spread)."""
    w = weights / weights.sum()
    diameters = targets[:, None] - drop[:, None] * np.linspace(0.0, 1.0, 41)[None, :]
    step = grid[1] - grid[0]
    u = np.clip((diameters.ravel() - grid[0]) / step, 0.0, grid.size - 1.000001)
    i = u.astype(int)
    t = u - i
    at = (cumulative[..., i] * (1.0 - t) + cumulative[..., i + 1] * t).reshape(*cumulative.shape[:2], *diameters.shape)
    gained = (at[..., :1] - at).max(axis=1)
    log_amplitude = np.log(roughness_um) + gained
    hard = log_amplitude >= np.log(costs.polygon_hard_limit_um)
    before = np.cumsum(hard, axis=-1) == 0
    exposure = w @ (((log_amplitude > np.log(costs.polygon_exposure_um)) & before).mean(axis=-1) * km)
    return exposure, w @ hard.any(axis=-1)


@settings(max_examples=20, deadline=None)
@given(seed=st.integers(0, 10_000), n=st.integers(1, 60))
def test_the_interval_kernel_is_the_reference_formula(seed, n):
    """To the last bits of a sum taken in another order: 1 ulp at seed 1481, n 30 (9883.508537400916
    against ...918), not bit for bit as first claimed."""
    grid, cumulative, weights = _growth(seed)
    rng = np.random.default_rng(seed + 1)
    targets = rng.uniform(835.0, 919.0, n)
    drop = rng.uniform(0.0, 4.0, n)
    km = drop * 1e5
    costs = Costs(polygon_exposure_um=3.0, polygon_hard_limit_um=20.0)
    priced = interval_costs(
        targets, grid, cumulative, weights, interval_drop_mm=drop, interval_km=km, cut_mm=2.0,
        roughness_um=1.0, costs=costs,
    )  # fmt: skip
    exposure, forced = _reference_costs(targets, grid, cumulative, weights, drop, km, costs, 1.0)
    np.testing.assert_allclose(priced.exposure_km, exposure, rtol=1e-13, atol=0.0)
    np.testing.assert_array_equal(priced.p_forced, forced)


def _windowed_growth(seed: int, scenarios: int = 5, families: int = 3):
    """Growth in narrow windows (0.5-4 e-folds/mm of radius at their peaks, moving with the scenario) and
    slow decay between them, as the planner's tables have it: (S, K, G) cumulative e-folds, float32."""
    rng = np.random.default_rng(seed)
    grid = np.linspace(830.0, 920.0, 18001)
    centres = rng.uniform(835.0, 915.0, (1, families, 6)) + rng.normal(0.0, 0.3, (scenarios, families, 1))
    peaks = rng.uniform(0.5, 4.0, (1, families, 6))
    bumps = peaks[..., None] * np.exp(-(((grid - centres[..., None]) / 0.4) ** 2))
    growth = bumps.sum(axis=2) - 0.05
    cumulative = np.cumsum(growth * 0.5 * (grid[1] - grid[0]), axis=-1).astype(np.float32)
    return grid, cumulative, rng.random(scenarios) + 0.1


def _priced_both_ways(seed: int, n: int, roughness_sd_db: float, wear_rate_sd: float):
    """One block of random intervals priced as the planner prices it, and with every interval sampled
    (a table whose minima are -inf bounds no gain: none is left out); and how many were left out."""
    grid, cumulative, weights = _windowed_growth(seed)
    rng = np.random.default_rng(seed + 2)
    targets = rng.uniform(835.0, 919.0, n)
    drop = rng.uniform(0.0, 4.0, n)
    costs = Costs(polygon_exposure_um=3.0, polygon_hard_limit_um=20.0)
    table = GrowthTable.of(cumulative)
    every = GrowthTable(table.rows, np.full_like(table.minima, -np.inf))
    kwargs = dict(interval_drop_mm=drop, interval_km=drop * 1e5, cut_mm=2.0, roughness_um=1.0, costs=costs,
                  roughness_sd_db=roughness_sd_db, wear_rate_sd=wear_rate_sd)  # fmt: skip
    fast = interval_costs(targets, grid, cumulative, weights, table=table, **kwargs)
    full = interval_costs(targets, grid, cumulative, weights, table=every, **kwargs)
    diameters = targets[:, None] - drop[:, None] * np.linspace(0.0, 1.0, 41)[None, :]
    headroom = np.log(3.0) - np.log(1.0) - (np.sqrt(3.0) * roughness_sd_db * np.log(10.0) / 20.0)
    left_out = int(table.quiet(grid, diameters, headroom).sum()) if wear_rate_sd == 0 else -1
    return fast, full, left_out


@settings(max_examples=20, deadline=None)
@given(
    seed=st.integers(0, 10_000),
    n=st.integers(1, 80),
    roughness_sd_db=st.sampled_from([0.0, 5.0]),
    wear_rate_sd=st.sampled_from([0.0, 0.15]),
)
def test_an_interval_left_unsampled_is_priced_as_its_samples_price_it(seed, n, roughness_sd_db, wear_rate_sd):
    """Bit for bit: an interval whose bound keeps it below both amplitudes is given the zeros its
    samples give, and the rest are priced exactly as before."""
    fast, full, _ = _priced_both_ways(seed, n, roughness_sd_db, wear_rate_sd)
    np.testing.assert_array_equal(fast.exposure_km, full.exposure_km)
    np.testing.assert_array_equal(fast.p_forced, full.p_forced)
    np.testing.assert_array_equal(fast.polygon_eur, full.polygon_eur)


def test_the_bound_leaves_out_quiet_intervals_and_keeps_loud_ones():
    """The examples above are not vacuous: on these tables some intervals are left out, and some that
    are not reach an amplitude."""
    fast, full, left_out = _priced_both_ways(6, 400, 5.0, 0.0)
    loud = (full.exposure_km > 0) | (full.p_forced > 0)
    assert 100 < left_out <= 400 - int(loud.sum())  # none left out that its samples price
    assert (full.p_forced > 0).any() and loud.sum() > 100


@settings(max_examples=15, deadline=None)
@given(seed=st.integers(0, 10_000), split=st.floats(0.0, 1.0))
def test_prices_shared_between_calls_are_the_prices_computed_alone(seed, split):
    """Intervals priced in two calls on one book (the value comparison's two policies) get exactly the
    prices a fresh book gives each call alone, in any order."""
    grid, cumulative, weights = _growth(seed)
    evaluation = SimpleNamespace(grid_mm=grid, cumulative=cumulative, weights=weights)
    rules = SimpleNamespace(drop_per_km=1e-5, cut_mm=2.0)
    costs = Costs(polygon_exposure_um=3.0, polygon_hard_limit_um=20.0)
    rng = np.random.default_rng(seed)
    upper = np.round(rng.uniform(840.0, 915.0, 300), 2)
    lower = upper - np.round(rng.uniform(0.0, 3.0, 300), 2)
    upper[::3], lower[::3] = upper[0], lower[0]  # repeated intervals
    cut = int(split * upper.size)
    book = IntervalPrices(evaluation, rules, costs)
    for part in (slice(cut, None), slice(None, cut)):
        shared = book.price(upper[part], lower[part])
        alone = polygon_of_intervals(evaluation, upper[part], lower[part], rules, costs)
        for a, b in zip(shared, alone, strict=True):
            np.testing.assert_array_equal(a, b)


def test_the_action_text_is_action_text_per_row():
    kinds = np.array([Action.KEEP, Action.DEEPER, Action.REPLACE, Action.DEEPER, Action.LEVEL], dtype=object)
    targets = np.array([np.nan, 912.755, np.nan, 900.0, 1.0])
    texts = _action_texts(kinds, targets)
    assert list(texts) == [k.text(t) for k, t in zip(kinds, targets, strict=True)]
    assert all(type(t) is str for t in texts)


@settings(max_examples=30, deadline=None)
@given(
    rows=st.lists(
        st.tuples(
            st.sampled_from(list(Action)),
            st.floats(0.0, 5e4) | st.just(float("nan")),
            st.sampled_from(["low", "medium", "high"]),
            st.booleans(),
        ),
        min_size=1,
        max_size=40,
    )
)
def test_the_urgency_order_on_the_planners_kinds_is_the_one_read_from_the_text(rows):
    kinds = [r[0] for r in rows]
    plan = pd.DataFrame(
        {
            "wheelset_id": [f"W{i:03d}" for i in range(len(rows))],
            "recommended_action": [k.text(905.5) for k in kinds],
            "action_km": [r[1] for r in rows],
            "current_risk": [r[2] for r in rows],
            "visit": [1.0 if r[3] else np.nan for r in rows],
        }
    )
    actions = pd.Series(kinds, dtype=object)
    np.testing.assert_array_equal(urgency_order(plan, actions), urgency_order(plan))


@settings(max_examples=50, deadline=None)
@given(keys=st.lists(st.lists(st.text(alphabet="ab/\\", max_size=4), min_size=1, max_size=3).map(tuple), max_size=20))
def test_the_structure_labels_are_structure_label_of_each_key(keys):
    """The plain join where no name holds a separator or an escape, the escaped label elsewhere."""
    assert _labels(keys) == [structure_label(k) for k in keys]

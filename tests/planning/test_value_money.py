"""value.csv in money (issue 25): the cost breakdown adds up, the prices enter as stated, and the
polygon exposure of intervals of different lengths matches its closed form."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from wheelmaint.fleet.costs import Costs
from wheelmaint.planning.optimal import interval_costs

ROOT = Path(__file__).resolve().parents[2]


def test_exposure_of_intervals_of_different_lengths_has_its_closed_form():
    """Growth g e-folds per mm of diameter everywhere: from the roughness r0 the polygon passes E after
    ln(E / r0) / g mm of wear, so an interval of D mm spends (D - that) / D of its km above E (to the
    41 samples' resolution: 1/40 of an interval)."""
    g, r0 = 0.5, 0.5
    grid = np.linspace(800.0, 930.0, 1301)
    cumulative = (g * (grid - grid[0]))[None, None, :]  # (S=1, K=1, G): e-folds gained wearing from a diameter down
    costs = Costs(polygon_exposure_um=10.0, polygon_hard_limit_um=1e9)
    upper = np.array([900.0, 900.0, 880.0, 860.0])
    drop = np.array([2.0, 8.0, 12.0, 4.0])
    km = drop * 1e5
    priced = interval_costs(
        upper, grid, cumulative, np.ones(1), interval_drop_mm=drop, interval_km=km, cut_mm=3.0,
        roughness_um=r0, costs=costs,
    )  # fmt: skip
    onset_mm = math.log(10.0 / r0) / g  # 5.99 mm
    expected = np.maximum(drop - onset_mm, 0.0) / drop * km
    assert priced.exposure_km == pytest.approx(expected, abs=float(km.max()) / 40.0 + 1e-6)
    assert np.all(priced.p_forced == 0.0)
    # one drop for every target gives the same as the array of equal drops
    one = interval_costs(upper, grid, cumulative, np.ones(1), interval_drop_mm=8.0, interval_km=8e5, cut_mm=3.0,
                         roughness_um=r0, costs=costs)  # fmt: skip
    same = interval_costs(upper, grid, cumulative, np.ones(1), interval_drop_mm=np.full(4, 8.0),
                          interval_km=np.full(4, 8e5), cut_mm=3.0, roughness_um=r0, costs=costs)  # fmt: skip
    assert np.array_equal(one.exposure_km, same.exposure_km)


@pytest.mark.slow
def test_the_money_columns_add_up_and_follow_the_prices():
    import dataclasses

    from wheelmaint.fleet.loader import load_fleet
    from wheelmaint.planning.planner import plan_fleet
    from wheelmaint.planning.value import saving_sentence

    fleet = load_fleet(ROOT / "configs" / "fleet-example.yaml")
    fleet = dataclasses.replace(fleet, costs=Costs(lathe_visit_eur=1234.0, replacement_eur=777.0))
    value = plan_fleet(fleet).value.set_index("policy")
    c = fleet.costs
    parts = ["cost_diameter_eur", "cost_turnings_eur", "cost_visits_eur", "cost_replacements_eur", "cost_polygon_eur"]
    d0 = fleet.wheelsets["diameter_mm"].to_numpy(dtype=float)
    for policy in ("plan", "routine"):
        row = value.loc[policy]
        assert row["cost_total_eur"] == pytest.approx(sum(row[p] for p in parts), rel=1e-12)
        assert row["cost_turnings_eur"] == pytest.approx(row["turnings"] * c.wheelset_turning_eur)
        assert row["cost_visits_eur"] == pytest.approx(row["lathe_visits_off_schedule"] * 1234.0)
        assert row["cost_replacements_eur"] == pytest.approx(row["replacements"] * 777.0)
        # every wheel is used down to the limit within the life horizon: the same diameter under both
        assert row["cost_diameter_eur"] == pytest.approx(
            c.diameter_eur_per_mm * np.sum(np.maximum(d0 - fleet.limit_diameter_mm, 0.0))
        )
        assert row["cost_polygon_eur"] >= c.polygon_eur_per_km * row["polygon_exposure_km"] - 1e-9
        assert row["cost_per_1000_wheelset_km_eur"] == pytest.approx(row["cost_total_eur"] / row["km_run_total"] * 1e3)
    sentence = saving_sentence(value.reset_index(), fleet)
    plan, routine = value.loc["plan"], value.loc["routine"]
    verb = "saves" if plan["cost_per_1000_wheelset_km_eur"] <= routine["cost_per_1000_wheelset_km_eur"] else "costs"
    assert f"({fleet.policy}) {verb} EUR" in sentence and "a year" in sentence

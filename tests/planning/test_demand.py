"""Route demand in the plan (issue 25): the assignment meets each level's demand at the least expected
cost, charges a roster change, names the swaps, and leaves a fleet without demand alone."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pandas as pd
import pytest

from wheelmaint.fleet.costs import Costs
from wheelmaint.planning import demand


def _case(monkeypatch, cost, level_change_eur=0.0, level_demand=None):
    names = ["A", "B", "C"]
    frame = pd.DataFrame(cost, index=pd.Index(names, name="trainset"), columns=[300.0, 250.0])
    monkeypatch.setattr(demand, "level_costs", lambda fleet, per_level, trainsets: frame)
    wheelsets = pd.DataFrame({"trainset": ["A", "A", "B", "C", "C"]})
    fleet = SimpleNamespace(
        wheelsets=wheelsets,
        costs=Costs(level_change_eur=level_change_eur),
        level_demand={300.0: 2, 250.0: 1} if level_demand is None else level_demand,
    )
    scores = pd.DataFrame(
        {"trainset": names, "current_speed_kmh": [300.0, 300.0, 250.0], "recommended_speed_kmh": [300.0] * 3}
    )
    per_level = {300.0: None, 250.0: None}
    return demand.route_demand(fleet, per_level, np.full(5, 300.0), scores)


def test_the_cheapest_assignment_that_meets_the_demand_names_its_swap(monkeypatch):
    # A is far cheaper at 250, C at 300: they trade levels
    level_of, scores, changes = _case(monkeypatch, [[100.0, 0.0], [0.0, 50.0], [0.0, 80.0]])
    assert scores["recommended_speed_kmh"].tolist() == [250.0, 300.0, 300.0]
    assert level_of.tolist() == [250.0, 250.0, 300.0, 300.0, 300.0]
    assert changes == ["A <-> C: A to 250 km/h, C to 300 km/h"]
    assert scores[demand.ROSTER_COLUMN].tolist() == [changes[0], "", changes[0]]


@pytest.mark.parametrize(("change_eur", "swapped"), [(0.0, True), (40.0, True), (100.0, False)])
def test_a_roster_change_is_made_only_where_it_pays_its_price(monkeypatch, change_eur, swapped):
    # the swap saves 100 + 80 - 0 = 180 EUR less two changes
    _, scores, changes = _case(monkeypatch, [[100.0, 0.0], [0.0, 50.0], [0.0, 80.0]], level_change_eur=change_eur)
    assert bool(changes) is swapped
    counts = scores["recommended_speed_kmh"].value_counts().to_dict()
    assert counts == {300.0: 2, 250.0: 1}  # the demand holds either way


def test_without_demand_the_free_choice_stays(monkeypatch):
    names = ["A"]
    fleet = SimpleNamespace(level_demand=None)
    scores = pd.DataFrame({"trainset": names, "current_speed_kmh": [300.0], "recommended_speed_kmh": [250.0]})
    level_of = np.array([250.0])
    got_levels, got_scores, changes = demand.route_demand(fleet, {}, level_of, scores)
    assert got_levels is level_of and got_scores is scores and changes == []

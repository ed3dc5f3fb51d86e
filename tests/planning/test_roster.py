"""Route demand: the assignment is the brute-force minimum, and roster changes are named."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from wheelmaint.planning.roster import assign_levels, roster_changes


@settings(max_examples=60, deadline=None)
@given(data=st.data(), n=st.integers(1, 6))
def test_assignment_is_the_brute_force_minimum(data, n):
    levels = [250.0, 300.0, 350.0]
    cost = np.array(data.draw(st.lists(st.lists(st.floats(0, 1e5), min_size=3, max_size=3), min_size=n, max_size=n)))
    counts = data.draw(st.lists(st.integers(0, n), min_size=3, max_size=3).filter(lambda c: sum(c) == n))
    demand = dict(zip(levels, counts, strict=True))
    names = [f"T{i:02d}" for i in range(n)]
    out = assign_levels(names, levels, cost, demand)
    slots = [lvl for lvl, c in zip(levels, counts, strict=True) for _ in range(c)]
    best = min(sum(cost[i, levels.index(s)] for i, s in enumerate(p)) for p in set(itertools.permutations(slots)))
    assert out.cost_eur == pytest.approx(best, rel=1e-12, abs=1e-9)
    assert sorted(out.level_kmh) == sorted(slots)


def test_demand_must_add_up_and_be_feasible():
    cost = np.zeros((2, 2))
    with pytest.raises(ValueError, match="adds up to 1 trainsets, the fleet has 2"):
        assign_levels(["A", "B"], [250.0, 300.0], cost, {300.0: 1})
    with pytest.raises(ValueError, match="no assignment"):
        assign_levels(["A", "B"], [250.0, 300.0], np.array([[np.inf, 0.0], [np.inf, 0.0]]), {250.0: 1, 300.0: 1})


def test_swaps_rotations_and_moves_are_named():
    planned, assigned = [300, 250, 300, 250, 350, 300], [250, 300, 250, 350, 300, 300]
    lines = roster_changes(["A", "B", "C", "D", "E", "F"], planned, assigned)
    assert lines[0] == "A <-> B: A to 250 km/h, B to 300 km/h"
    assert lines[1].startswith("rotation: C 300 -> 250 km/h, D 250 -> 350 km/h, E 350 -> 300 km/h")
    assert roster_changes(["A"], [300], [250]) == ["move: A 300 -> 250 km/h"]
    assert roster_changes(["A"], [300], [300]) == []

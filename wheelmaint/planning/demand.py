"""Route demand in the plan: with ``speed_levels_kmh: {300: {trainsets: 4}, 250: {trainsets: 2}}`` every
level gets the trainsets its routes need, at the least expected cost (``planning/roster.py``).

A trainset's expected cost at a level [EUR] is what its wheels' remaining life costs there, run by the
plan's turning path (``plan_paths``, under the fleet's ``policy``) until every wheel is replaced, at the
fleet's prices (``costs:``), as ``value.csv`` prices a life:

- each turning (``wheelset_turning_eur``), each off-schedule lathe visit (``lathe_visit_eur``), each
  replacement (``replacement_eur``);
- its risk: the expected km with a polygon above ``polygon_exposure_um`` and the expected turnings
  forced by one at ``polygon_hard_limit_um``, over the f2 scenarios of the level, along its path there
  (``value.polygon_of_intervals``);
- less the km the life runs, each at the fleet's cost per km (the same for every level): a level whose
  turnings cut deeper ends the life sooner, and those km are bought with the next wheel;
- ``level_change_eur`` where the level is not the trainset's level now.

A measured polygon's turning (the plan's due-now turnings) is left out here: it is the same at every
level. Without demand the rule's free choice of levels stays (``planning/levels.py``).
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import pandas as pd

from ..fleet.loader import Fleet
from .path import plan_paths
from .policy import level_policy
from .roster import assign_levels, roster_changes
from .value import intervals_of, life_rules, polygon_of_intervals

__all__ = ["level_costs", "route_demand", "ROSTER_COLUMN"]

#: The trainsets.csv column naming each trainset's roster change under route demand ("" none).
ROSTER_COLUMN = "roster_change"


def level_costs(fleet: Fleet, per_level: Mapping, trainsets: pd.Index) -> pd.DataFrame:
    """The expected cost [EUR] of each trainset's remaining wheel life at each level (module docstring):
    one row per trainset (``trainsets``), one column per level [km/h]."""
    ws = fleet.wheelsets
    costs = fleet.costs
    d0 = ws["diameter_mm"].to_numpy(dtype=float)
    n = d0.size
    labels = ws["trainset"].to_numpy(), ws["bogie"].to_numpy(), ws["car"].to_numpy()
    names = pd.Index(trainsets)
    codes = names.get_indexer(labels[0])
    rules = life_rules(fleet, d0)
    forced_eur = costs.forced_turning_eur(rules.cut_mm)
    spent: dict[float, np.ndarray] = {}
    run: dict[float, np.ndarray] = {}
    for level, outcome in per_level.items():
        turning = level_policy(fleet, outcome.evaluation)
        paths = plan_paths(
            d0, *labels, outcome.next_turning_km, turning.visit_high_mm, rules, forbidden_mm=turning.forbidden_mm
        )
        per_wheel = costs.replacement_eur * np.isfinite(paths.replaced_km)
        turned = paths.events.row[~paths.events.replace]
        np.add.at(per_wheel, turned, costs.wheelset_turning_eur)  # one by one, as the sum always ran
        upper, lower, rows = intervals_of(paths)
        exposed, forced = polygon_of_intervals(outcome.evaluation, upper, lower, rules, costs)
        per_wheel += np.bincount(rows, costs.polygon_eur_per_km * exposed + forced_eur * forced, minlength=n)
        km = np.where(np.isfinite(paths.replaced_km), paths.replaced_km, rules.horizon_km)
        km = np.where(d0 > rules.limit_mm, km, 0.0)
        total = np.bincount(codes, per_wheel, minlength=len(names))
        for visit in paths.visits:
            total[names.get_loc(visit.trainset)] += costs.lathe_visit_eur
        spent[float(level)] = total
        run[float(level)] = np.bincount(codes, km, minlength=len(names))
    # a km a level's life lacks is bought later at the fleet's cost per km (the wheel's diameter is
    # used up whatever the level, so it is priced here through the km it buys)
    wheel_eur = costs.diameter_eur_per_mm * float(np.sum(np.maximum(d0 - rules.limit_mm, 0.0)))
    total_km = sum(float(k.sum()) for k in run.values())
    rate = (sum(float(c.sum()) for c in spent.values()) + wheel_eur * len(run)) / total_km if total_km > 0 else 0.0
    out = {lv: spent[lv] - rate * run[lv] for lv in spent}
    return pd.DataFrame(out, index=pd.Index(names, name="trainset"))


def route_demand(
    fleet: Fleet, per_level: Mapping, level_of: np.ndarray, scores: pd.DataFrame
) -> tuple[np.ndarray, pd.DataFrame, list[str]]:
    """The levels under the fleet's route demand (unchanged without one).

    Returns each wheelset's level [km/h], the trainsets' scores with ``recommended_speed_kmh`` the
    assigned level and :data:`ROSTER_COLUMN`, and the roster changes in words ("CR3-001 <-> CR3-005:
    ...") against the levels the trainsets run at now.
    """
    if fleet.level_demand is None:
        return level_of, scores, []
    names = pd.Index(scores["trainset"])
    current = scores["current_speed_kmh"].to_numpy(dtype=float)
    levels = [float(lv) for lv in per_level]
    cost = level_costs(fleet, per_level, names)[levels].to_numpy(dtype=float)
    cost = cost + fleet.costs.level_change_eur * (current[:, None] != np.asarray(levels)[None, :])
    assignment = assign_levels(list(names), levels, cost, fleet.level_demand)
    assigned = np.asarray(assignment.level_kmh, dtype=float)
    changes = roster_changes(list(names), current.tolist(), assigned.tolist())
    named: dict[str, str] = {}
    for line in changes:
        for name in names:
            if line.startswith(f"{name} ") or f" {name} " in f" {line} ".replace(",", " "):
                named.setdefault(name, line)
    scores = scores.assign(recommended_speed_kmh=assigned)
    scores[ROSTER_COLUMN] = [named.get(name, "") for name in names]
    mapping = dict(zip(names, assigned.tolist(), strict=True))
    level_of = fleet.wheelsets["trainset"].map(mapping).to_numpy(dtype=float)
    return level_of, scores, changes

"""Route demand: which trainset runs at which speed level when each level needs a number of trainsets.

A trainset cannot change level on its own: each level is a set of routes that needs a fixed number of
trainsets (``speed_levels: {300: {trainsets: 4}, 250: {trainsets: 2}}``). Given each trainset's
expected cost at each level (its plan there, priced by :class:`~wheelmaint.fleet.costs.Costs`), the
levels are filled by a minimum-cost assignment: every level's demand becomes that many slots, and
:func:`scipy.optimize.linear_sum_assignment` (the Hungarian method, exact) gives each trainset one
slot. The demand must add up to the trainsets planned: a spare trainset is a level of its own in a
depot's roster, so the fleet file names it.

The changes against the planned levels are named as a depot reads them (:func:`roster_changes`): two
trainsets that trade levels are a swap ("CR3-001 <-> CR3-005"); a longer cycle of moves is a rotation;
a move that fills a level whose demand changed is a move.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

__all__ = ["Assignment", "assign_levels", "roster_changes"]


@dataclass(frozen=True)
class Assignment:
    """Each trainset's level under the demand, with the total expected cost [EUR]."""

    trainsets: tuple[str, ...]
    level_kmh: tuple[float, ...]
    cost_eur: float


def assign_levels(
    trainsets: Sequence[str],
    levels_kmh: Sequence[float],
    cost_eur: np.ndarray,
    demand: Mapping[float, int],
) -> Assignment:
    """The minimum-cost assignment of trainsets to levels with ``demand[level]`` trainsets at each.

    ``cost_eur`` is (trainsets, levels): the expected cost of each trainset's plan at each level (inf
    where it may not run there). Raises ValueError when the demand does not add up to the trainsets or
    no assignment is feasible.
    """
    from scipy.optimize import linear_sum_assignment  # here: a plan without route demand never loads it

    cost = np.asarray(cost_eur, dtype=float)
    if cost.shape != (len(trainsets), len(levels_kmh)):
        raise ValueError(f"cost is {cost.shape}, expected ({len(trainsets)}, {len(levels_kmh)})")
    missing = [lvl for lvl in demand if lvl not in levels_kmh]
    if missing:
        raise ValueError(f"demand names levels that are not planned: {missing}")
    total = sum(int(demand.get(lvl, 0)) for lvl in levels_kmh)
    if total != len(trainsets):
        raise ValueError(f"the levels' demand adds up to {total} trainsets, the fleet has {len(trainsets)}")
    slots = np.repeat(np.arange(len(levels_kmh)), [int(demand.get(lvl, 0)) for lvl in levels_kmh])
    matrix = cost[:, slots]
    finite = np.isfinite(matrix)
    big = (np.abs(matrix[finite]).sum() + 1.0) * 10.0 if finite.any() else 1.0
    rows, cols = linear_sum_assignment(np.where(finite, matrix, big))
    if not finite[rows, cols].all():
        raise ValueError("no assignment meets the demand: some trainset may run at none of its levels")
    level_of = np.empty(len(trainsets), dtype=int)
    level_of[rows] = slots[cols]
    chosen = tuple(float(levels_kmh[i]) for i in level_of)
    return Assignment(tuple(trainsets), chosen, float(cost[np.arange(len(trainsets)), level_of].sum()))


def roster_changes(trainsets: Sequence[str], planned_kmh: Sequence[float], assigned_kmh: Sequence[float]) -> list[str]:
    """The changes from the planned to the assigned levels, as swaps, rotations and moves (one line each).

    Trainsets that move are paired level by level: a trainset moving a -> b with one moving b -> a is a
    swap; what is left forms cycles through three or more levels (a rotation) or ends at a level with
    more demand than before (a move).
    """
    moves = [(t, float(a), float(b)) for t, a, b in zip(trainsets, planned_kmh, assigned_kmh, strict=True) if a != b]
    lines: list[str] = []
    pending = list(moves)
    while pending:
        name, a, b = pending.pop(0)
        partner = next((m for m in pending if m[1] == b and m[2] == a), None)
        if partner is not None:
            pending.remove(partner)
            lines.append(f"{name} <-> {partner[0]}: {name} to {b:g} km/h, {partner[0]} to {a:g} km/h")
            continue
        chain, level = [(name, a, b)], b
        while (step := next((m for m in pending if m[1] == level), None)) is not None and step[2] != chain[0][1]:
            pending.remove(step)
            chain.append(step)
            level = step[2]
        closing = next((m for m in pending if m[1] == level and m[2] == chain[0][1]), None)
        if closing is not None:
            pending.remove(closing)
            chain.append(closing)
            lines.append("rotation: " + ", ".join(f"{n} {x:g} -> {y:g} km/h" for n, x, y in chain))
        else:
            lines += [f"move: {n} {x:g} -> {y:g} km/h" for n, x, y in chain]
    return lines

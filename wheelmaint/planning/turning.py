"""The turning decision: what diameter to turn each wheelset to, so that the next interval runs outside
the high-risk windows of its level, with the least diameter spent and the bogie and car limits held.

A turning removes at least the routine cut. After it the wheel wears by natural wear until the next
routine turning, one interval later: it runs from the target T down to T - W (W the diameter that
natural wear removes in an interval). The next interval stays out of a high-risk window [lo, hi]
when T - W >= hi + margin or T <= lo - margin, so the targets to avoid are the open intervals
(lo - margin, hi + W + margin), merged (:func:`forbidden_targets`). The best target of a wheel is
the largest allowed one at or below its routine target (:func:`best_targets`).

Within a bogie and within a car the diameters after a turning may differ by at most the given
limits. :func:`solve_turning` takes the wheels turned at one event (all of a trainset at its
scheduled turning, or one wheel at an unscheduled turning) and the mates that are not turned:

1. each turned wheel takes its best target;
2. in every bogie and car, a turned wheel more than the limit above the lowest one goes deeper, to
   its best target under that cap; a mate that is not turned but stands more than the limit above
   the lowest turned wheel has to be turned as well, and a turned wheel more than the limit above a
   mate that is not turned goes deeper;
3. repeat until nothing moves (targets only go down, so this ends).

A wheel whose best target lies below the worn-out limit takes its routine target when that is above
the limit (the window cannot be avoided; the reason says so), and is replaced otherwise.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd

__all__ = ["forbidden_targets", "best_targets", "TurningSolution", "solve_turning", "group_codes"]

_TOLERANCE_MM = 1e-6
_MAX_ROUNDS = 50


def forbidden_targets(high: np.ndarray, interval_drop_mm: float, margin_mm: float) -> np.ndarray:
    """Merged open intervals (N, 2) [mm] of targets whose next interval would touch a high window."""
    if high.size == 0:
        return np.empty((0, 2))
    spans = np.column_stack((high[:, 0] - margin_mm, high[:, 1] + interval_drop_mm + margin_mm))
    spans = spans[np.argsort(spans[:, 0])]
    merged = [spans[0].copy()]
    for lo, hi in spans[1:]:
        if lo <= merged[-1][1]:
            merged[-1][1] = max(merged[-1][1], hi)
        else:
            merged.append(np.array([lo, hi]))
    return np.array(merged)


def best_targets(ceiling_mm: np.ndarray, forbidden: np.ndarray) -> np.ndarray:
    """The largest allowed target at or below each ceiling [mm]."""
    ceiling = np.asarray(ceiling_mm, dtype=float)
    if forbidden.size == 0:
        return ceiling.copy()
    index = np.searchsorted(forbidden[:, 0], ceiling, side="left") - 1  # last interval starting below
    inside = (index >= 0) & (ceiling < forbidden[np.clip(index, 0, None), 1])
    return np.where(inside, forbidden[np.clip(index, 0, None), 0], ceiling)


@dataclass
class TurningSolution:
    """Targets of one turning event [mm] and what happened to each wheel.

    ``turned``: the wheel is turned at this event (mates may have been added); ``target_mm``: its
    diameter after the event (a wheel not turned keeps its diameter); ``replace``: no target above
    the limit; ``in_window``: the next interval cannot avoid a high window above the limit;
    ``held_by_group``: the target is lower than the wheel's own best because of a bogie or car mate.
    """

    turned: np.ndarray
    target_mm: np.ndarray
    own_best_mm: np.ndarray
    replace: np.ndarray
    in_window: np.ndarray
    held_by_group: np.ndarray


def solve_turning(
    pre_mm: np.ndarray,
    turned: np.ndarray,
    cut_mm: float,
    forbidden: np.ndarray,
    bogie: np.ndarray,
    car: np.ndarray,
    *,
    bogie_limit_mm: float,
    car_limit_mm: float,
    limit_mm: float,
) -> TurningSolution:
    """Solve one turning event (see the module docstring).

    ``pre_mm``: each wheel's diameter when the event comes; ``turned``: the wheels the event turns to
    begin with; ``forbidden``: the forbidden target intervals (:func:`forbidden_targets`);
    ``bogie``/``car``: group labels.
    """
    pre = np.asarray(pre_mm, dtype=float)
    turned = np.asarray(turned, dtype=bool).copy()
    routine = pre - cut_mm
    own = best_targets(routine, forbidden)
    target = np.where(turned, own, pre)
    replace = turned & (routine < limit_mm)
    in_window = turned & ~replace & (own < limit_mm)
    target = np.where(in_window, routine, target)
    own = np.where(in_window, routine, own)
    groups = {"bogie": group_codes(bogie), "car": group_codes(car)}
    for _ in range(_MAX_ROUNDS):
        moved = False
        for column, limit in (("bogie", bogie_limit_mm), ("car", car_limit_mm)):
            active = ~replace
            lowest_turned = _group_min(groups[column], np.where(turned & active, target, np.inf))
            lowest_fixed = _group_min(groups[column], np.where(~turned & active, target, np.inf))
            # a mate that is not turned but stands too far above the turned ones is turned too
            join = ~turned & active & (target > lowest_turned + limit + _TOLERANCE_MM)
            if join.any():
                turned |= join
                replace |= join & (routine < limit_mm)
                own_join = best_targets(routine[join], forbidden)
                own[join] = np.where(own_join < limit_mm, routine[join], own_join)
                target[join] = np.where(replace[join], target[join], own[join])
                moved = True
                continue
            cap = np.minimum(lowest_turned, lowest_fixed) + limit
            deeper = turned & active & (target > cap + _TOLERANCE_MM)
            if deeper.any():
                capped = best_targets(cap[deeper], forbidden)
                fallback = capped < limit_mm
                new = np.where(fallback, cap[deeper], capped)
                in_window[np.flatnonzero(deeper)[fallback]] = True
                replace[np.flatnonzero(deeper)[new < limit_mm]] = True
                target[deeper] = np.where(new < limit_mm, target[deeper], new)
                moved = True
        if not moved:
            break
    held = turned & ~replace & (target < own - _TOLERANCE_MM)
    return TurningSolution(turned, target, own, replace, in_window & ~replace, held)


#: Integer labels below this are used as codes as they are (a fleet's own codes: one per wheelset at most).
_DENSE_CODES = 10_000_000


def group_codes(labels) -> np.ndarray:
    """Integer group codes of ``labels``; a missing label is a group of its own. Labels that are
    non-negative integers already (the codes :func:`~wheelmaint.planning.path.plan_paths` makes once)
    are their own codes: equal labels, one group, without hashing them again at every event. Integer
    labels too large to index a table by (a caller's own ids) are made dense first: the group tables
    below have one entry per code up to the largest."""
    labels = np.asarray(labels)
    if labels.dtype.kind in "iu" and (labels.size == 0 or labels.min() >= 0):
        if labels.size == 0 or labels.max() < _DENSE_CODES:
            return labels
        return np.unique(labels, return_inverse=True)[1].reshape(labels.shape)
    codes = pd.factorize(labels, use_na_sentinel=True)[0]
    missing = codes < 0
    codes[missing] = codes.max(initial=-1) + 1 + np.arange(missing.sum())
    return codes


def _group_min(codes: np.ndarray, values: np.ndarray) -> np.ndarray:
    """Per element, the minimum of ``values`` over its group (``codes`` from :func:`group_codes`)."""
    lowest = np.full(codes.max(initial=-1) + 1, np.inf)
    np.minimum.at(lowest, codes, values)
    return lowest[codes]

"""The turning path's invariants (:func:`check_invariants`), checked on arrays over all events at once
(:func:`~wheelmaint.planning.path.plan_paths` checks its paths by them with ``checked=True``)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd

from .path_types import PathRules, TurningEvents, WheelPaths
from .turning import group_codes as _codes

__all__ = ["check_invariants"]


def check_invariants(
    paths: WheelPaths,
    diameter_mm: np.ndarray,
    trainset: np.ndarray,
    bogie: np.ndarray,
    car: np.ndarray,
    rules: PathRules,
    codes: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None,
) -> list[str]:
    """What the paths break, in words (empty: nothing). Rows are the fleet's row numbers. ``codes``:
    the (trainset, bogie, car) labels' group codes where the caller has them (:func:`fleet_codes`).

    - one history per wheelset: every event starts from the diameter the path before it leaves;
    - no wheelset is below the limit at any km before its replacement (nor at the horizon's end);
    - no turning removes less than the routine cut;
    - after every turning event, the wheels in service of every bogie and car that holds a turned
      wheel are within the bogie and car limits;
    - a visit's range is not empty and lies in every member's own range.

    Every check runs on arrays over all events at once (no loop per trainset or event): a wheel's
    events in order of km, then as listed, are its history.
    """
    d0 = np.asarray(diameter_mm, dtype=float)
    ev = _EventArrays.of(paths.events)
    problems = _history_problems(ev, d0, rules)
    ts, bogies, cars = fleet_codes(trainset, bogie, car) if codes is None else codes
    for what, labels, lab, limit in (
        ("bogie", bogie, bogies, rules.bogie_limit_mm),
        ("car", car, cars, rules.car_limit_mm),
    ):
        problems += _group_problems(ev, d0, ts, np.asarray(labels), lab, what, limit, rules)
    problems += _final_problems(ev, d0, rules)
    problems += _visit_problems(paths, ev, rules)
    return problems


@dataclass(frozen=True)
class _EventArrays:
    """The events as arrays, sorted by wheel, then km, then as listed."""

    row: np.ndarray
    km: np.ndarray
    from_mm: np.ndarray
    to_mm: np.ndarray
    replace: np.ndarray
    kind: np.ndarray
    after_out: np.ndarray  # an event of a wheel already replaced
    first: np.ndarray  # index of the wheel's first event

    @classmethod
    def of(cls, events: TurningEvents) -> _EventArrays:
        n = len(events)
        order = np.lexsort((np.arange(n), events.km, events.row))
        e = events.take(order)
        rep = e.replace
        first = np.searchsorted(e.row, e.row, side="left")
        done = np.cumsum(rep) - rep  # replacements before each event, fleet-wide
        after_out = (done - done[first]) > 0
        return cls(e.row, e.km, e.from_mm, e.to_mm, rep, e.kind_text(), after_out, first)


def _history_problems(ev: _EventArrays, d0: np.ndarray, rules: PathRules) -> list[str]:
    """One history per wheel, no event below the limit, no cut below the routine one."""
    problems = [f"row {r}: {k} at {km:,.0f} km after its replacement" for r, k, km in _rows(ev, ev.after_out)]
    i = np.arange(ev.row.size)
    has_prev = i > ev.first
    prev = np.maximum(i - 1, 0)
    last_mm = np.where(has_prev, ev.to_mm[prev], d0[ev.row])
    last_km = np.where(has_prev, ev.km[prev], 0.0)
    expected = last_mm - (ev.km - last_km) * rules.drop_per_km
    ok = ~ev.after_out
    for j in np.flatnonzero(ok & (np.abs(expected - ev.from_mm) > 1e-6)):
        problems.append(
            f"row {ev.row[j]}: {ev.kind[j]} at {ev.km[j]:,.0f} km starts from {ev.from_mm[j]:.3f} mm; its path is "
            f"at {expected[j]:.3f} mm"
        )
    for j in np.flatnonzero(ok & (ev.from_mm < rules.limit_mm - 1e-6) & (ev.km > 0)):
        problems.append(f"row {ev.row[j]}: at {ev.from_mm[j]:.3f} mm, below the limit, at {ev.km[j]:,.0f} km")
    short = ok & ~ev.replace & (ev.from_mm - ev.to_mm < rules.cut_mm - 1e-6)
    for j in np.flatnonzero(short):
        cut = ev.from_mm[j] - ev.to_mm[j]
        problems.append(f"row {ev.row[j]}: cut {cut:.3f} mm, less than the routine {rules.cut_mm:g} mm")
    return problems


def _rows(ev: _EventArrays, mask: np.ndarray):
    return zip(ev.row[mask].tolist(), ev.kind[mask].tolist(), ev.km[mask].tolist(), strict=True)


def fleet_codes(trainset, bogie, car) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The group codes of the trainset, bogie and car labels
    (:func:`~wheelmaint.planning.turning.group_codes`): made once for a fleet, they serve every path
    run on it and on its rows (a run factorizes the codes of its rows again, which gives the codes
    its labels would: the same groups in the same order)."""
    return _codes(np.asarray(trainset)), _codes(np.asarray(bogie)), _codes(np.asarray(car))


def _group_problems(
    ev: _EventArrays,
    d0: np.ndarray,
    ts: np.ndarray,
    labels: np.ndarray,
    lab: np.ndarray,
    what: str,
    limit: float,
    rules,
) -> list[str]:
    """After each km at which a trainset's wheels are turned, every bogie (or car) holding a turned
    wheel: its wheels in service within ``limit`` of each other."""
    turned = ~ev.replace & ~ev.after_out
    if not turned.any():
        return []
    group = pd.factorize(ts.astype(np.int64) * (int(lab.max(initial=0)) + 1) + lab)[0]
    # the (group, km) pairs to check, and every member of each
    pairs = np.unique(np.stack([group[ev.row[turned]], ev.km[turned]]), axis=1)
    g, at_km = pairs[0].astype(np.int64), pairs[1]
    members_of = np.argsort(group, kind="stable")
    size = np.bincount(group, minlength=int(group.max()) + 1)
    start = np.cumsum(size) - size
    per_pair = size[g]
    pair = np.repeat(np.arange(g.size), per_pair)
    offset = np.arange(pair.size) - np.repeat(np.cumsum(per_pair) - per_pair, per_pair)
    wheel = members_of[start[g][pair] + offset]
    km = at_km[pair]
    # each member's last event at or before that km (its events are sorted by km)
    kms = np.unique(ev.km)
    key_events = ev.row * kms.size + np.searchsorted(kms, ev.km)
    key_query = wheel * kms.size + np.searchsorted(kms, km)
    j = np.searchsorted(key_events, key_query, side="right") - 1
    valid = j >= 0
    jj = np.maximum(j, 0)
    valid &= ev.row[jj] == wheel
    done = np.cumsum(ev.replace)
    replaced = valid & ((done[jj] - (done[ev.first[jj]] - ev.replace[ev.first[jj]])) > 0)
    last_mm = np.where(valid, ev.to_mm[jj], d0[wheel])
    last_km = np.where(valid, ev.km[jj], 0.0)
    now = last_mm - (km - last_km) * rules.drop_per_km
    live = ~replaced
    high = np.maximum.reduceat(np.where(live, now, -np.inf), np.cumsum(per_pair) - per_pair)
    low = np.minimum.reduceat(np.where(live, now, np.inf), np.cumsum(per_pair) - per_pair)
    spread = np.where(np.isfinite(high) & np.isfinite(low), high - low, 0.0)
    problems = []
    for p in np.flatnonzero(spread > limit + 1e-6):
        label = labels[members_of[start[g[p]]]]
        problems.append(
            f"{what} {label}: {spread[p]:.2f} mm apart after the turning at {at_km[p]:,.0f} km (limit {limit:g} mm)"
        )
    return problems


def _final_problems(ev: _EventArrays, d0: np.ndarray, rules: PathRules) -> list[str]:
    """No wheel in service below the limit at the horizon's end."""
    last_mm, last_km = d0.copy(), np.zeros(d0.size)
    out = np.zeros(d0.size, dtype=bool)
    out[ev.row[ev.replace]] = True
    turns = np.flatnonzero(~ev.replace & ~ev.after_out)  # each wheel's turnings in order
    last = turns[np.r_[ev.row[turns][1:] != ev.row[turns][:-1], True]] if turns.size else turns
    last_mm[ev.row[last]] = ev.to_mm[last]
    last_km[ev.row[last]] = ev.km[last]
    final = last_mm - (rules.horizon_km - last_km) * rules.drop_per_km
    return [
        f"row {row}: below the limit ({final[row]:.3f} mm) by the end of the horizon, not replaced"
        for row in np.flatnonzero(~out & (final < rules.limit_mm - 1e-6))
    ]


def _visit_problems(paths: WheelPaths, ev: _EventArrays, rules: PathRules) -> list[str]:
    """Every visit's range is not empty and lies in each of its own members' ranges."""
    problems = [
        f"visit of {v.trainset} at {v.to_km:,.0f} km: range {v.from_km:,.0f}-{v.to_km:,.0f} km is empty"
        for v in paths.visits
        if v.from_km > v.to_km + 1e-9
    ]
    if not len(paths.events) or not paths.visits:
        return problems
    number, due_km = paths.events.visit, paths.events.due_km
    own = (number >= 0) & np.isfinite(due_km)
    from_km = np.array([v.from_km for v in paths.visits])
    to_km = np.array([v.to_km for v in paths.visits])
    k = np.where(own, number, 0)
    inside = (due_km - rules.unscheduled_window_km - 1e-6 <= from_km[k]) & (to_km[k] <= due_km + 1e-6)
    rows = paths.events.row
    for i in np.flatnonzero(own & ~inside):
        problems.append(
            f"row {rows[i]}: visit {from_km[k[i]]:,.0f}-{to_km[k[i]]:,.0f} km outside its own range "
            f"(due {due_km[i]:,.0f} km)"
        )
    return problems

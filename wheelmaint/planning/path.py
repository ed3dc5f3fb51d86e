"""The turning path: every wheelset's diameter history over the planning horizon at one speed level,
as a list of turning events, with the trainsets' lathe visits.

The path is the plan's one reading of what happens to a wheel (``turnings.csv``, ``visits.csv``,
and the columns of ``plan.csv`` are read from it; ``p_high`` is computed along it):

1. A wheel wears by natural wear (``drop_per_km`` of diameter per km) from its diameter now.
2. Before each scheduled turning of its trainset (the next one, then every ``interval_km``), a wheel
   is **due** off the schedule where its path would

   - reach the worn-out limit before that turning (due at the km it reaches it),
   - enter a high-risk window (due ``margin_mm`` of diameter above its upper edge),
   - carry a measured polygon (due within ``unscheduled_window_km``, at the start only).

3. **Lathe visits.** A trainset's due wheels are turned at one visit: the visit comes at the earliest
   due km ``k`` of the trainset, and every wheel due by ``k + unscheduled_window_km`` is turned then
   (so ``k`` lies in every member's own range ``[due - unscheduled_window_km, due]``). Wheels due
   later come to a later visit. A visit with more wheelsets than ``lathe_wheelsets_per_visit`` (one
   lathe shift's work) keeps the trainset at the depot over consecutive shifts (``Visit.shifts``):
   it runs no km between them, so every wheel is still turned within its own range, and the trainset
   comes to the lathe once.
4. **Every turning event** (a visit, or a scheduled turning) is solved by
   :func:`~wheelmaint.planning.turning.solve_turning`: each turned wheel to its window-avoiding target
   at least the routine cut below its diameter then; bogie and car mates are turned as well where the
   limits require it, until every bogie and car that holds a turned wheel is within its limits. A
   wheel is **replaced** instead where a turning would leave it below the limit, where it would reach
   the limit before its next scheduled turning, or where it is due because of the limit. A replaced
   wheelset leaves the plan: its replacement is fitted to match its bogie and car (not planned here).

Everything here is plain numpy on arrays of the fleet's rows, so that another policy (a cost-optimal
one, say) can call :func:`plan_paths` with its own targets' rules.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from .path_check import check_invariants, fleet_codes
from .path_types import _TOLERANCE_MM, EVENT_KINDS, TRIGGERS, PathRules, TurningEvent, TurningEvents, Visit, WheelPaths
from .turning import TurningSolution, forbidden_targets, solve_turning
from .turning import group_codes as _codes

__all__ = [
    "PathRules",
    "TurningEvent",
    "TurningEvents",
    "Visit",
    "WheelPaths",
    "plan_paths",
    "EVENT_KINDS",
]

_MAX_EVENTS_PER_TRAINSET = 200
_REPLACE, _UNSCHEDULED, _SCHEDULED = (
    EVENT_KINDS.index(k) for k in ("replace", "unscheduled turning", "scheduled turning")
)
_T = {text: code for code, text in enumerate(TRIGGERS)}  # trigger codes


def first_entry(high: np.ndarray, upper: np.ndarray, lower: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Where a path from ``upper`` down to ``lower`` first meets a high window, and which (NaN/-1: none)."""
    upper, lower = np.asarray(upper, dtype=float), np.asarray(lower, dtype=float)
    if high.size == 0:
        return np.full(upper.shape, np.nan), np.full(upper.shape, -1)
    lo, hi = high[None, :, 0], high[None, :, 1]
    met = np.where((lo < upper[:, None]) & (hi > lower[:, None]), np.minimum(hi, upper[:, None]), -np.inf)
    pick = np.argmax(met, axis=1)
    value = met[np.arange(upper.size), pick]
    found = np.isfinite(value)
    return np.where(found, value, np.nan), np.where(found, pick, -1)


def solve_event(
    pre_mm: np.ndarray,
    turned: np.ndarray,
    active: np.ndarray,
    forbidden: np.ndarray,
    bogie: np.ndarray,
    car: np.ndarray,
    rules: PathRules,
) -> TurningSolution:
    """One turning event, with every bogie and car that holds a turned wheel brought within its
    limits: a group still outside them after :func:`~wheelmaint.planning.turning.solve_turning` (its
    mates that are not turned already differ by more than the limit) is turned whole. ``active``: the
    wheels still in service (a replaced one is out of its groups)."""
    pre_mm = np.asarray(pre_mm, dtype=float)
    sel = np.flatnonzero(active)
    want = (np.asarray(turned, dtype=bool) & active)[sel]
    codes = {"bogie": _codes(bogie[sel]), "car": _codes(car[sel])}
    limits = {"bogie": rules.bogie_limit_mm, "car": rules.car_limit_mm}
    for _ in range(4):
        solution = solve_turning(
            pre_mm[sel],
            want,
            rules.cut_mm,
            forbidden,
            bogie[sel],
            car[sel],
            bogie_limit_mm=rules.bogie_limit_mm,
            car_limit_mm=rules.car_limit_mm,
            limit_mm=rules.limit_mm,
        )
        live = ~solution.replace
        grow = np.zeros(sel.size, dtype=bool)
        for key, code in codes.items():
            wide = _group_spread(code, solution.target_mm, live) > limits[key] + _TOLERANCE_MM
            grow |= wide & _group_any(code, solution.turned & live) & live
        grow &= ~solution.turned
        if not grow.any():
            break
        want = solution.turned | grow
    n = pre_mm.size

    def spread(values, fill):
        out = np.full(n, fill, dtype=np.asarray(values).dtype)
        out[sel] = values
        return out

    target = pre_mm.copy()
    target[sel] = solution.target_mm
    return TurningSolution(
        spread(solution.turned, False),
        target,
        spread(solution.own_best_mm, np.nan),
        spread(solution.replace, False),
        spread(solution.in_window, False),
        spread(solution.held_by_group, False),
    )


def _group_spread(codes: np.ndarray, values: np.ndarray, mask: np.ndarray) -> np.ndarray:
    """Per element, max - min of ``values`` over the masked members of its group (0: none)."""
    size = codes.max(initial=-1) + 1
    high = np.full(size, -np.inf)
    low = np.full(size, np.inf)
    np.maximum.at(high, codes[mask], values[mask])
    np.minimum.at(low, codes[mask], values[mask])
    width = np.where(np.isfinite(high) & np.isfinite(low), high - low, 0.0)
    return width[codes]


def _group_any(codes: np.ndarray, mask: np.ndarray) -> np.ndarray:
    """Per element, whether any member of its group is in ``mask``."""
    hit = np.zeros(codes.max(initial=-1) + 1, dtype=bool)
    hit[codes[mask]] = True
    return hit[codes]


def plan_paths(
    diameter_mm: np.ndarray,
    trainset: np.ndarray,
    bogie: np.ndarray,
    car: np.ndarray,
    next_turning_km: np.ndarray,
    high_mm: np.ndarray,
    rules: PathRules,
    *,
    due_now_km: np.ndarray | None = None,
    forbidden_mm: np.ndarray | None = None,
    checked: bool = False,
    codes: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None,
) -> WheelPaths:
    """Every wheelset's path over the horizon at one level (the module docstring gives the rules).

    Parameters
    ----------
    diameter_mm : array
        Each wheelset's diameter now [mm].
    trainset, bogie, car : array
        Group labels (bogies and cars lie within one trainset).
    next_turning_km : array
        Km from now to each wheelset's trainset's next scheduled turning [km].
    high_mm : (N, 2) array
        The level's high-risk windows [mm].
    rules : PathRules
    due_now_km : array, optional
        Km by which a wheelset must be turned whatever the model says (a measured polygon; inf: none).
    forbidden_mm : (M, 2) array, optional
        The targets to avoid (open intervals, :func:`~wheelmaint.planning.turning.best_targets`) when a
        turning policy other than the windows' sets them (``planning/policy.py``); default: the
        targets whose next interval would touch a window of ``high_mm``.
    checked : bool
        Check the paths' invariants (:func:`~wheelmaint.planning.path_check.check_invariants`): a path
        that breaks one is a bug, never a plan (RuntimeError).
    codes : (trainset, bogie, car) integer arrays, optional
        The labels' group codes (:func:`~wheelmaint.planning.path_check.fleet_codes`, of these rows),
        where the caller runs many paths on one fleet; made here by default.

    Returns
    -------
    WheelPaths
    """
    d0 = np.asarray(diameter_mm, dtype=float)
    n = d0.size
    trainset = np.asarray(trainset)
    # the groups as integer codes once: every event groups by them (hashing tuple keys is slow)
    labels = (bogie, car)  # as given, for the invariants' words
    codes = fleet_codes(trainset, bogie, car) if codes is None else codes
    groups, bogie, car = codes
    next_km = np.asarray(next_turning_km, dtype=float)
    urgent = np.full(n, np.inf) if due_now_km is None else np.asarray(due_now_km, dtype=float)
    forbidden = forbidden_targets(
        np.asarray(high_mm, dtype=float).reshape(-1, 2), rules.interval_drop_mm, rules.margin_mm
    )
    if forbidden_mm is not None:
        forbidden = np.asarray(forbidden_mm, dtype=float).reshape(-1, 2)
    high = np.asarray(high_mm, dtype=float).reshape(-1, 2)
    entry0, which0 = first_entry(high, d0, d0 - next_km * rules.drop_per_km)
    state = _State(n, d0)
    simple = _simple_rows(d0, next_km, entry0, urgent, groups, bogie, car, high, forbidden, rules)
    named = (trainset, groups)  # the names (for the visits) and their codes
    if simple.any():  # every trainset with nothing due off its schedule: all at once
        _simulate(np.flatnonzero(simple), d0, named, bogie, car, next_km, urgent, high, forbidden, rules, state)
    rest = np.flatnonzero(~simple & ~np.isfinite(urgent))
    if rest.size:  # the others together, until one of them is due off its schedule: it leaves the batch
        left = _simulate(rest, d0, named, bogie, car, next_km, urgent, high, forbidden, rules, state, batch=True)
        rest = rest[left]
    rest = np.union1d(rest, np.flatnonzero(~simple & np.isfinite(urgent)))
    if rest.size:  # the trainsets due off their schedule: together, each at its own visits
        _simulate(rest, d0, named, bogie, car, next_km, urgent, high, forbidden, rules, state, one_by_one=True)
    paths = state.result(rules, entry0, which0, next_km)
    problems = check_invariants(paths, d0, trainset, *labels, rules, codes=codes) if checked else []
    if problems:
        raise RuntimeError(
            f"the planned paths break {len(problems)} invariant(s), first: {problems[0]} (please report this)"
        )
    return paths


class _State:
    """What the simulation accumulates over the fleet."""

    def __init__(self, n: int, d0: np.ndarray) -> None:
        self.events: list[TurningEvents] = []  # chunks, in the order recorded
        self.visits: list[Visit] = []
        self.chunks: list[tuple[np.ndarray, np.ndarray, np.ndarray]] = []  # (rows, upper_mm, lower_mm)
        self.replaced_km = np.full(n, np.nan)
        self.end_mm = d0.copy()

    def result(self, rules: PathRules, entry0, which0, next_km) -> WheelPaths:
        # by km, then as they happened: a wheel turned at a visit and replaced at a scheduled turning the
        # same km keeps that order (a trainset's events are recorded in the order they happen)
        recorded = TurningEvents.concat(self.events)
        events = recorded.take(np.argsort(recorded.km, kind="stable"))
        n = self.end_mm.size
        # each row's segments in the order they were run: the j-th of every row side by side
        rows = np.concatenate([c[0] for c in self.chunks]) if self.chunks else np.empty(0, dtype=int)
        upper = np.concatenate([c[1] for c in self.chunks]) if self.chunks else np.empty(0)
        lower = np.concatenate([c[2] for c in self.chunks]) if self.chunks else np.empty(0)
        by_row = np.argsort(rows, kind="stable")
        first = np.searchsorted(rows[by_row], rows[by_row], side="left")
        ordinal = np.empty(rows.size, dtype=int)
        ordinal[by_row] = np.arange(rows.size) - first
        segments = []
        for j in range(int(ordinal.max(initial=0)) + 1):
            at = ordinal == j
            up, low = self.end_mm.copy(), self.end_mm.copy()
            up[rows[at]], low[rows[at]] = upper[at], lower[at]
            segments.append((up, low))
        replacement = _first_of_kind(events, _REPLACE, n)
        replaced = events.replace
        # a wheel's last replacement (a wheel is replaced once: it leaves the path)
        last = np.flatnonzero(replaced)[::-1]
        wheel, once = np.unique(events.row[last], return_index=True)
        self.replaced_km[wheel] = events.km[last[once]]
        return WheelPaths(
            events,
            tuple(self.visits),
            segments,
            self.replaced_km,
            self.end_mm,
            entry0,
            which0,
            next_km,
            _first_of_kind(events, _UNSCHEDULED, n),
            _first_of_kind(events, _SCHEDULED, n),
            replacement,
        )


def _first_of_kind(events: TurningEvents, kind: int, n: int) -> np.ndarray:
    """Per row of ``n``, the position of its first event of ``kind`` in ``events`` (-1: none)."""
    at = np.flatnonzero(events.kind == kind)
    wheel, first = np.unique(events.row[at], return_index=True)
    out = np.full(n, -1, dtype=np.int64)
    out[wheel] = at[first]
    return out


def _scheduled_solution(pre, turning, alive, sched, forbidden, b, c, rules: PathRules):
    """A scheduled turning of the wheels ``turning`` at their ``sched`` km: the solution, and the wheels
    replaced (a turning would leave them below the limit, or below it before their next turning
    within the horizon)."""
    solution = solve_event(pre, turning, alive, forbidden, b, c, rules)
    next_end = np.minimum(sched + rules.interval_km, rules.horizon_km)
    short = solution.target_mm - (next_end - sched) * rules.drop_per_km < rules.limit_mm - _TOLERANCE_MM
    replace = turning & (solution.replace | short)
    if (replace & ~solution.replace).any():  # the remaining wheels matched again without them
        solution = solve_event(pre, turning & ~replace, alive & ~replace, forbidden, b, c, rules)
    return solution, replace


def _simple_rows(d0, next_km, entry0, urgent, trainset, bogie, car, high, forbidden, rules: PathRules) -> np.ndarray:
    """Rows of the trainsets with nothing due off their schedule over the horizon (one scheduled
    turning at most, nothing to meet before or after it): their paths can be run together."""
    pre = d0 - np.minimum(next_km, rules.horizon_km) * rules.drop_per_km
    due = (pre < rules.limit_mm) | np.isfinite(entry0) | np.isfinite(urgent)
    due |= (next_km < rules.horizon_km) & (next_km + rules.interval_km < rules.horizon_km)
    turning = (next_km < rules.horizon_km) & ~due
    if turning.any():
        solution, replace = _scheduled_solution(pre, turning, ~due, next_km, forbidden, bogie, car, rules)
        after = solution.target_mm - np.maximum(rules.horizon_km - next_km, 0.0) * rules.drop_per_km
        entry, _ = first_entry(high, solution.target_mm, after)
        due |= turning & ~replace & ((after < rules.limit_mm) | (np.isfinite(entry) & ~solution.in_window))
    return ~pd.Series(due).groupby(trainset, sort=False).transform("any").to_numpy()


def _simulate(
    idx,
    d0,
    trainset,
    bogie,
    car,
    next_km,
    urgent,
    high,
    forbidden,
    rules: PathRules,
    state: _State,
    batch=False,
    one_by_one=False,
) -> np.ndarray:
    """Run the wheels ``idx`` (in row order) over the horizon, every trainset among them at once: each
    step, every trainset with a wheel due off its schedule comes to its lathe visit; when none has, all
    wear to their next scheduled turnings and are turned (bogies and cars lie within a trainset, so this
    is the same as one trainset after another, and the events and visits are recorded in that order).
    ``trainset``: (the fleet's trainset labels, their group codes). With ``batch`` (trainsets with
    nothing due off their schedule so far), a trainset of ``idx`` that comes due off its schedule leaves
    the batch instead, and its events so far are taken back: returns which of ``idx`` left (to be run
    without ``batch``). With ``one_by_one``, events and visits are recorded as one trainset after another."""
    events_before, chunks_before, visits_before = len(state.events), len(state.chunks), len(state.visits)
    (trainset, groups), left = trainset, np.zeros(idx.size, dtype=bool)
    codes = pd.factorize(groups[idx])[0]  # the trainsets of idx in order of first appearance
    n_ts = int(codes.max(initial=-1)) + 1
    d, m = d0[idx].copy(), idx.size
    rate = rules.drop_per_km
    alive = np.ones(m, dtype=bool)
    running = np.ones(m, dtype=bool)  # its trainset has events to come
    steps = np.zeros(n_ts, dtype=int)  # events per trainset so far (at most _MAX_EVENTS_PER_TRAINSET + 1)
    skip_window = np.zeros(m, dtype=bool)  # its last turning could not avoid a window
    t = np.zeros(m)  # km each wheel has run to
    sched = next_km[idx].copy()  # its trainset's next scheduled turning
    urgent_left = urgent[idx].copy()
    b, c = bogie[idx], car[idx]
    bogies = _codes(b)
    visit_codes: list[int] = []  # the trainset of each visit recorded here
    for _ in range(_MAX_EVENTS_PER_TRAINSET + n_ts if batch else np.iinfo(np.int64).max):
        act = alive & running
        if not act.any():
            break
        seg_end = np.minimum(sched, rules.horizon_km)
        lower = d - (seg_end - t) * rate
        due, why = _due(act, d, t, lower, seg_end, first_entry(high, d, lower)[0], skip_window, urgent_left, rules)
        if batch and np.isfinite(due).any():
            out = np.isin(codes, codes[np.isfinite(due)])
            left |= out & alive
            alive &= ~out
            continue
        if np.isfinite(due).any():
            visit_codes += _visit_step(idx, codes, bogies, d, t, due, why, act, alive, skip_window, sched, b, c,
                                       urgent_left, steps, forbidden, rules, trainset, state)  # fmt: skip
        else:
            _wear(idx, d, t, seg_end, act, rate, state)
            turning = act & (sched < rules.horizon_km)
            turns = np.zeros(n_ts, dtype=bool)
            turns[codes[turning]] = True
            running &= turns[codes]  # a trainset with no turning left is done
            if not (alive & running).any() and not turning.any():
                break
            if turning.any():
                _scheduled(idx, d, sched, turning, alive, skip_window, b, c, forbidden, rules, state)
            urgent_left[turns[codes]] = np.inf
            sched = np.where(turning, sched + rules.interval_km, sched)
            steps[np.unique(codes[act])] += 1
        if not batch:
            running &= steps[codes] <= _MAX_EVENTS_PER_TRAINSET
    else:
        left |= alive & batch  # the batch did not end: run its last trainsets one by one
        alive &= ~left
    state.end_mm[idx] = np.where(alive, d, state.end_mm[idx])
    if left.any():  # take back what the batch did to the trainsets that left it
        _take_back(state, idx[left], events_before, chunks_before)
    if one_by_one:
        _in_trainset_order(state, events_before, visits_before, idx, codes, visit_codes)
    return left


def _due(act, d, t, lower, seg_end, entry, skip_window, urgent_left, rules: PathRules):
    """Each wheel's km due off its schedule before ``seg_end`` (inf: not due) and why: the earliest of a
    window's entry (``entry``, less the margin), a measured polygon's km and the limit."""
    rate = rules.drop_per_km
    due = np.full(d.size, np.inf)
    why = np.full(d.size, -1, dtype=np.int8)  # a trigger code (-1: not due)
    due_win = t + np.maximum(d - (np.nan_to_num(entry) + rules.margin_mm), 0.0) / rate
    due_lim = t + np.maximum(d - rules.limit_mm, 0.0) / rate
    for mask, value, text in (
        (act & ~skip_window & np.isfinite(entry), due_win, _T["window"]),
        (act & np.isfinite(urgent_left), urgent_left, _T["measured polygon"]),
        (act & (lower < rules.limit_mm - _TOLERANCE_MM), due_lim, _T["limit"]),
    ):
        earlier = mask & (value <= due)
        due = np.where(earlier, value, due)
        why = np.where(earlier, text, why).astype(np.int8)
    return np.where(due < seg_end, np.maximum(due, t), np.inf), why


def _visit_step(idx, codes, bogies, d, t, due, why, act, alive, skip_window, sched, b, c, urgent_left, steps,
                forbidden, rules: PathRules, trainset, state: _State) -> list[int]:  # fmt: skip
    """Every trainset with a wheel due comes to its lathe visit at its earliest due km; returns the
    trainset code of each visit recorded."""
    n_ts = steps.size
    first_due = np.full(n_ts, np.inf)
    np.minimum.at(first_due, codes, due)
    k = first_due[codes]  # each trainset's visit (inf: none now)
    visiting = act & np.isfinite(k)
    members = np.isfinite(due) & (due <= k + rules.unscheduled_window_km)
    since = np.full(n_ts, -np.inf)
    np.maximum.at(since, codes[act], t[act])
    _wear(idx, d, t, np.where(visiting, k, t), visiting, rules.drop_per_km, state)
    visited = _visits(idx, codes, bogies, d, first_due, since, members, due, why, visiting, alive,
                      skip_window, sched, b, c, forbidden, rules, trainset, state)  # fmt: skip
    urgent_left[members] = np.inf
    steps[np.unique(codes[visiting])] += 1
    return visited


def _take_back(state: _State, rows_gone: np.ndarray, events_before: int, chunks_before: int) -> None:
    """Remove the events and wear segments recorded since ``events_before``/``chunks_before`` of the
    wheels ``rows_gone`` (trainsets that left a batch)."""
    gone = np.zeros(state.end_mm.size, dtype=bool)
    gone[rows_gone] = True
    state.events[events_before:] = [e.take(~gone[e.row]) for e in state.events[events_before:]]
    for i in range(chunks_before, len(state.chunks)):
        rows, upper, lower = state.chunks[i]
        keep = ~gone[rows]
        state.chunks[i] = (rows[keep], upper[keep], lower[keep])


def _in_trainset_order(state: _State, events_before: int, visits_before: int, idx, codes, visit_codes) -> None:
    """The events and visits recorded since ``events_before``/``visits_before`` in the order one
    trainset after another would have recorded them (by trainset, first appearance in ``idx``, then
    as they came), the events' visit numbers with them."""
    code_of = np.zeros(state.end_mm.size, dtype=np.int64)
    code_of[idx] = codes
    events = TurningEvents.concat(state.events[events_before:])
    events = events.take(np.argsort(code_of[events.row], kind="stable"))
    visits = state.visits[visits_before:]
    if len(visits) > 1:
        order = np.argsort(np.asarray(visit_codes), kind="stable")
        state.visits[visits_before:] = [visits[i] for i in order]
        number = np.empty(order.size, dtype=np.int64)
        number[order] = np.arange(order.size) + visits_before
        later = events.visit >= visits_before
        events.visit[later] = number[events.visit[later] - visits_before]
    state.events[events_before:] = [events]


def _wear(idx, d, t, until, alive, rate, state: _State) -> None:
    run = np.where(alive, np.maximum(until - t, 0.0), 0.0)
    moving = alive & (run > 0)
    if moving.any():
        state.chunks.append((idx[moving], d[moving].copy(), d[moving] - run[moving] * rate))
    d -= run * rate
    t[:] = np.where(alive, np.maximum(until, t), t)


def _visits(idx, codes, bogies, d, first_due, since, members, due, why, visiting, alive, skip_window, sched, b, c,
            forbidden, rules, trainset, state) -> list[int]:  # fmt: skip
    """Off-schedule visits, each visiting trainset's at its ``first_due`` km: replace or turn its
    ``members``; mates join where the limits need. ``alive`` loses the replaced wheels. Returns the
    trainset code of each visit recorded."""
    pre = d.copy()
    k = first_due[codes]
    solution, replace, turn = _solve_visit(pre, k, members, why, visiting, sched, b, c, forbidden, rules)
    turned = solution.turned & visiting & ~replace
    # a bogie mate of a wheel turned from the start, or else a car mate
    start = np.zeros(int(bogies.max(initial=-1)) + 1, dtype=bool)
    start[bogies[turn]] = True
    mate = np.where(start[bogies], _T["bogie mate"], _T["car mate"])
    # a mate replaced because turning it would leave it below the limit joined for its mates, not by
    # its own due km (as a turned mate, its due_km is NaN)
    trigger = np.where(members, why, np.where(replace, _T["below limit after turning"], mate))
    own_due = np.where(members, due, np.nan)
    last_due = np.full(first_due.size, -np.inf)
    np.maximum.at(last_due, codes[members], due[members])
    row_of = np.zeros(first_due.size, dtype=np.int64)
    row_of[codes] = idx  # a row of each trainset, for its name
    j = np.concatenate([np.flatnonzero(replace), np.flatnonzero(turned)])
    j = j[np.lexsort((np.arange(j.size), codes[j]))]  # by trainset: its replacements, then its turnings
    visiting_codes = np.unique(codes[visiting])
    # the visits in trainset order, numbered on from those recorded; each event at its trainset's
    visit = np.searchsorted(visiting_codes, codes[j])
    gone = replace[j]
    at = first_due[visiting_codes]
    state.events.append(
        TurningEvents.build(
            idx[j],
            np.where(gone, _REPLACE, _UNSCHEDULED),
            at[visit],
            pre[j],
            np.where(gone, np.nan, solution.target_mm[j]),
            visit + len(state.visits),
            trigger[j],
            own_due[j],
        )
    )
    count = visiting_codes.size
    cut_total = np.bincount(visit[~gone], (pre[j] - solution.target_mm[j])[~gone], minlength=count)
    replaced = np.bincount(visit[gone], minlength=count)
    size = np.bincount(visit, minlength=count)
    # the visit may come from the latest member's earliest km (and not before the last event) to k
    earliest = np.maximum(
        np.maximum(last_due[visiting_codes] - rules.unscheduled_window_km, since[visiting_codes]), 0.0
    )
    shifts = -(-size // max(rules.lathe_wheelsets_per_visit, 1))
    rows = np.split(idx[j], np.cumsum(size)[:-1]) if count else []
    names = trainset[row_of[visiting_codes]].tolist()
    state.visits += [
        Visit(str(name), lo, hi, tuple(r.tolist()), cut, int(out), int(sh))
        for name, lo, hi, r, cut, out, sh in zip(
            names, np.minimum(earliest, at).tolist(), at.tolist(), rows, cut_total.tolist(), replaced, shifts,
            strict=True,
        )
    ]  # fmt: skip
    d[turned] = solution.target_mm[turned]
    skip_window[turned] = solution.in_window[turned]
    alive &= ~replace
    return visiting_codes.tolist()


def _solve_visit(pre, k, members, why, alive, sched, b, c, forbidden, rules: PathRules):
    """The turnings and replacements of a visit of ``members`` at ``k`` km."""
    replace = np.zeros(pre.size, dtype=bool)
    replace[members] = (why[members] == _T["limit"]) | (pre[members] - rules.cut_mm < rules.limit_mm)
    turn = np.zeros(pre.size, dtype=bool)
    turn[members] = ~replace[members]
    next_end = np.minimum(sched, rules.horizon_km)
    for _ in range(4):
        solution = solve_event(pre, turn, alive & ~replace, forbidden, b, c, rules)
        # a wheel that would wear below the limit before its next scheduled turning is replaced now
        short = solution.target_mm - (next_end - k) * rules.drop_per_km < rules.limit_mm - _TOLERANCE_MM
        new = alive & ~replace & (solution.replace | (solution.turned & short))
        if not new.any():
            break
        replace |= new
        turn &= ~replace
    return solution, replace & alive, turn


def _scheduled(idx, d, sched, turning, alive, skip_window, b, c, forbidden, rules: PathRules, state: _State) -> None:
    pre = d.copy()
    solution, replace = _scheduled_solution(pre, turning, alive, sched, forbidden, b, c, rules)
    routine = pre - rules.cut_mm
    gone = turning & replace
    state.events.append(TurningEvents.build(idx[gone], _REPLACE, sched[gone], pre[gone], np.nan, -1, _T["limit"]))
    alive &= ~gone
    done = turning & ~replace
    target = solution.target_mm
    deeper = np.where(solution.held_by_group, _T["deeper: bogie or car"], _T["deeper: window"])
    trigger = np.where(solution.in_window, _T["in window"], np.where(target < routine - 0.005, deeper, _T["routine"]))
    state.events.append(
        TurningEvents.build(idx[done], _SCHEDULED, sched[done], pre[done], target[done], -1, trigger[done])
    )
    d[done] = target[done]
    skip_window[done] = solution.in_window[done]

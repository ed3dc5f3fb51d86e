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

from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np
import pandas as pd

from .turning import TurningSolution, forbidden_targets, solve_turning

__all__ = [
    "PathRules",
    "TurningEvent",
    "Visit",
    "WheelPaths",
    "plan_paths",
    "checked_paths",
    "check_invariants",
    "EVENT_KINDS",
]

#: Kinds of turning event, in the order a day's work is done.
EVENT_KINDS = ("replace", "unscheduled turning", "scheduled turning")
_TOLERANCE_MM = 1e-6
_MAX_EVENTS_PER_TRAINSET = 200


@dataclass(frozen=True)
class PathRules:
    """What a path follows [SI-free engineering units: mm and km, as the fleet file states them].

    ``drop_per_km``: diameter natural wear removes per km [mm/km]; ``interval_km``: the routine
    turning interval; ``cut_mm``: the routine cut; ``bogie_limit_mm``/``car_limit_mm``: the largest
    diameter differences within a bogie and a car after a turning; ``limit_mm``: the worn-out
    diameter; ``margin_mm``: how far above a high window's upper edge a wheel is turned at the latest;
    ``horizon_km``: how far the path runs; ``unscheduled_window_km``: how early before its due km a
    wheel may be turned; ``lathe_wheelsets_per_visit``: the most wheelsets one visit turns or replaces.
    """

    drop_per_km: float
    interval_km: float
    cut_mm: float
    bogie_limit_mm: float
    car_limit_mm: float
    limit_mm: float
    margin_mm: float
    horizon_km: float
    unscheduled_window_km: float
    lathe_wheelsets_per_visit: int

    @property
    def interval_drop_mm(self) -> float:
        """Diameter natural wear removes over one routine interval [mm]."""
        return self.interval_km * self.drop_per_km

    @classmethod
    def from_fleet(cls, fleet) -> PathRules:
        """The rules of a :class:`~wheelmaint.fleet.loader.Fleet`."""
        t = fleet.turning
        return cls(
            fleet.diameter_drop_per_km(),
            t.interval_km,
            t.cut_mm,
            t.bogie_difference_mm,
            t.car_difference_mm,
            fleet.limit_diameter_mm,
            fleet.reprofile_margin_mm,
            fleet.horizon_km,
            t.unscheduled_window_km,
            t.lathe_wheelsets_per_visit,
        )


class TurningEvent(NamedTuple):
    """One wheelset at one turning event.

    ``row``: the wheelset's row in the fleet; ``kind``: one of :data:`EVENT_KINDS`; ``km``: km from
    now; ``from_mm``/``to_mm``: its diameter before and after (``to_mm`` NaN for a replacement);
    ``visit``: the visit's number in :attr:`WheelPaths.visits` (-1: a scheduled turning); ``trigger``:
    why it is turned or replaced (``"window"``, ``"limit"``, ``"measured polygon"``, ``"bogie mate"``,
    ``"car mate"``, ``"routine"``, ``"deeper: window"``, ``"deeper: bogie or car"``, ``"in window"``,
    ``"below limit after turning"``); ``due_km``: the km by which its own trigger required it (NaN
    where it has none of its own: a mate or a scheduled turning).
    """

    row: int
    kind: str
    km: float
    from_mm: float
    to_mm: float
    visit: int
    trigger: str
    due_km: float = float("nan")

    @property
    def cut_mm(self) -> float:
        """Diameter the turning removes [mm] (NaN for a replacement)."""
        return self.from_mm - self.to_mm


@dataclass(frozen=True)
class Visit:
    """One lathe visit of a trainset off its schedule: it may come between ``from_km`` and ``to_km``
    (every wheel's own range holds it); ``rows``: the wheelsets turned or replaced then; ``shifts``:
    the consecutive lathe shifts it takes (``lathe_wheelsets_per_visit`` wheelsets a shift; the
    trainset stays at the depot between them and runs no km)."""

    trainset: str
    from_km: float
    to_km: float
    rows: tuple[int, ...]
    total_cut_mm: float
    replacements: int
    shifts: int = 1


@dataclass(frozen=True)
class WheelPaths:
    """The paths of every wheelset at one level.

    ``events``: every turning event over the horizon, in order of km; ``visits``: the off-schedule
    lathe visits; ``segments``: the wear segments [(upper_mm, lower_mm), ...], each an array over the
    fleet's rows (a zero-length segment where a wheel has fewer), for
    :meth:`~wheelmaint.planning.evaluation.LevelEvaluation.path_efolds`; ``replaced_km``: km at
    which each wheelset is replaced (NaN: not within the horizon); ``end_mm``: diameter at the end of
    the horizon (or at replacement); ``scheduled``: the first scheduled turning's solution, fleet-wide
    (the planner's column of the next turning); ``unturned_entry_mm``/``unturned_window``: where the
    path without any off-schedule turning first meets a high window before the next scheduled
    turning, and which (NaN / -1: it does not).
    """

    events: tuple[TurningEvent, ...]
    visits: tuple[Visit, ...]
    segments: list[tuple[np.ndarray, np.ndarray]]
    replaced_km: np.ndarray
    end_mm: np.ndarray
    unturned_entry_mm: np.ndarray
    unturned_window: np.ndarray
    scheduled_km: np.ndarray
    first_unscheduled: dict[int, TurningEvent] = field(default_factory=dict)
    first_scheduled: dict[int, TurningEvent] = field(default_factory=dict)
    replacement: dict[int, TurningEvent] = field(default_factory=dict)

    def frame(self, ids, trainsets) -> pd.DataFrame:
        """The events as a table (``turnings.csv``): one row per wheelset and event."""
        ids, trainsets = np.asarray(ids), np.asarray(trainsets)
        rows = [
            {
                "wheelset_id": ids[e.row],
                "trainset": trainsets[e.row],
                "kind": e.kind,
                "at_km": e.km,
                "from_diameter_mm": e.from_mm,
                "to_diameter_mm": e.to_mm,
                "cut_mm": e.cut_mm,
                "visit": e.visit + 1 if e.visit >= 0 else np.nan,
                "trigger": e.trigger,
                "due_km": e.due_km,
            }
            for e in self.events
        ]
        columns = [
            "wheelset_id",
            "trainset",
            "kind",
            "at_km",
            "from_diameter_mm",
            "to_diameter_mm",
            "cut_mm",
            "visit",
            "trigger",
            "due_km",
        ]
        return pd.DataFrame(rows, columns=columns)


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


def _codes(labels) -> np.ndarray:
    """Integer group codes; a missing label is a group of its own."""
    codes = pd.factorize(np.asarray(labels), use_na_sentinel=True)[0]
    missing = codes < 0
    codes[missing] = codes.max(initial=-1) + 1 + np.arange(missing.sum())
    return codes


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

    Returns
    -------
    WheelPaths
    """
    d0 = np.asarray(diameter_mm, dtype=float)
    n = d0.size
    trainset = np.asarray(trainset)
    # the groups as integer codes once: every event groups by them (hashing tuple keys is slow)
    bogie, car = _codes(np.asarray(bogie)), _codes(np.asarray(car))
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
    simple = _simple_rows(d0, next_km, entry0, urgent, trainset, bogie, car, high, forbidden, rules)
    if simple.any():  # every trainset with nothing due off its schedule: all at once
        _simulate(np.flatnonzero(simple), d0, trainset, bogie, car, next_km, urgent, high, forbidden, rules, state)
    rest = np.flatnonzero(~simple & ~np.isfinite(urgent))
    if rest.size:  # the others together, until one of them is due off its schedule: it leaves the batch
        left = _simulate(rest, d0, trainset, bogie, car, next_km, urgent, high, forbidden, rules, state, batch=True)
        rest = rest[left]
    rest = np.union1d(rest, np.flatnonzero(~simple & np.isfinite(urgent)))
    if rest.size:  # the trainsets due off their schedule: together, each at its own visits
        _simulate(rest, d0, trainset, bogie, car, next_km, urgent, high, forbidden, rules, state, one_by_one=True)
    return state.result(rules, entry0, which0, next_km)


def checked_paths(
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
) -> WheelPaths:
    """:func:`plan_paths`, checked by :func:`check_invariants`: a path that breaks an invariant is a
    bug, never a plan (RuntimeError). The parameters are :func:`plan_paths`'s."""
    paths = plan_paths(
        diameter_mm, trainset, bogie, car, next_turning_km, high_mm, rules, due_now_km=due_now_km,
        forbidden_mm=forbidden_mm,
    )  # fmt: skip
    problems = check_invariants(paths, diameter_mm, trainset, bogie, car, rules)
    if problems:
        raise RuntimeError(
            f"the planned paths break {len(problems)} invariant(s), first: {problems[0]} (please report this)"
        )
    return paths


class _State:
    """What the simulation accumulates over the fleet."""

    def __init__(self, n: int, d0: np.ndarray) -> None:
        self.events: list[TurningEvent] = []
        self.visits: list[Visit] = []
        self.chunks: list[tuple[np.ndarray, np.ndarray, np.ndarray]] = []  # (rows, upper_mm, lower_mm)
        self.replaced_km = np.full(n, np.nan)
        self.end_mm = d0.copy()

    def result(self, rules: PathRules, entry0, which0, next_km) -> WheelPaths:
        # by km, then as they happened: a wheel turned at a visit and replaced at a scheduled turning the
        # same km keeps that order (a trainset's events are recorded in the order they happen)
        km = np.array([e.km for e in self.events], dtype=float)
        events = [self.events[i] for i in np.argsort(km, kind="stable")]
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
        first_u: dict[int, TurningEvent] = {}
        first_s: dict[int, TurningEvent] = {}
        replacement: dict[int, TurningEvent] = {}
        for e in events:
            if e.kind == "unscheduled turning":
                first_u.setdefault(e.row, e)
            elif e.kind == "scheduled turning":
                first_s.setdefault(e.row, e)
            else:
                replacement.setdefault(e.row, e)
                self.replaced_km[e.row] = e.km
        return WheelPaths(
            tuple(events),
            tuple(self.visits),
            segments,
            self.replaced_km,
            self.end_mm,
            entry0,
            which0,
            next_km,
            first_u,
            first_s,
            replacement,
        )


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

    With ``batch`` (trainsets with nothing due off their schedule so far), a trainset of ``idx`` that
    comes due off its schedule leaves the batch instead, and its events so far are taken back: returns
    which of ``idx`` left (to be run without ``batch``). With ``one_by_one``, the events and visits are
    recorded in the order that running one trainset after another would record them."""
    events_before, chunks_before, visits_before = len(state.events), len(state.chunks), len(state.visits)
    left = np.zeros(idx.size, dtype=bool)
    codes = pd.factorize(trainset[idx])[0]
    n_ts = int(codes.max(initial=-1)) + 1
    d = d0[idx].copy()
    m = idx.size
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
        entry, _ = first_entry(high, d, lower)
        due = np.full(m, np.inf)
        why = np.full(m, "", dtype=object)
        due_win = t + np.maximum(d - (np.nan_to_num(entry) + rules.margin_mm), 0.0) / rate
        due_lim = t + np.maximum(d - rules.limit_mm, 0.0) / rate
        for mask, value, text in (
            (act & ~skip_window & np.isfinite(entry), due_win, "window"),
            (act & np.isfinite(urgent_left), urgent_left, "measured polygon"),
            (act & (lower < rules.limit_mm - _TOLERANCE_MM), due_lim, "limit"),
        ):
            earlier = mask & (value <= due)
            due = np.where(earlier, value, due)
            why = np.where(earlier, text, why)
        due = np.where(due < seg_end, np.maximum(due, t), np.inf)
        if batch and np.isfinite(due).any():
            out = np.isin(codes, codes[np.isfinite(due)])
            left |= out & alive
            alive &= ~out
            continue
        if np.isfinite(due).any():
            first_due = np.full(n_ts, np.inf)
            np.minimum.at(first_due, codes, due)
            k = first_due[codes]  # each trainset's visit (inf: none now)
            visiting = act & np.isfinite(k)
            members = np.isfinite(due) & (due <= k + rules.unscheduled_window_km)
            since = np.full(n_ts, -np.inf)
            np.maximum.at(since, codes[act], t[act])
            _wear(idx, d, t, np.where(visiting, k, t), visiting, rate, state)
            visit_codes += _visits(idx, codes, bogies, d, first_due, since, members, due, why, visiting, alive,
                                   skip_window, sched, b, c, forbidden, rules, trainset, state)  # fmt: skip
            urgent_left[members] = np.inf
            steps[np.unique(codes[visiting])] += 1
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
        gone = np.zeros(state.end_mm.size, dtype=bool)
        gone[idx[left]] = True
        state.events[events_before:] = [e for e in state.events[events_before:] if not gone[e.row]]
        for i in range(chunks_before, len(state.chunks)):
            rows, upper, lower = state.chunks[i]
            keep = ~gone[rows]
            state.chunks[i] = (rows[keep], upper[keep], lower[keep])
    if one_by_one:
        _in_trainset_order(state, events_before, visits_before, idx, codes, visit_codes)
    return left


def _in_trainset_order(state: _State, events_before: int, visits_before: int, idx, codes, visit_codes) -> None:
    """The events and visits recorded since ``events_before``/``visits_before`` in the order one
    trainset after another would have recorded them (by trainset, first appearance in ``idx``, then
    as they came), the events' visit numbers with them."""
    code_of = np.zeros(state.end_mm.size, dtype=np.int64)
    code_of[idx] = codes
    events = state.events[events_before:]
    if len(events) > 1:
        rows = np.fromiter((e.row for e in events), dtype=np.int64, count=len(events))
        state.events[events_before:] = [events[i] for i in np.argsort(code_of[rows], kind="stable")]
    visits = state.visits[visits_before:]
    if len(visits) > 1:
        order = np.argsort(np.asarray(visit_codes), kind="stable")
        state.visits[visits_before:] = [visits[i] for i in order]
        number = np.empty(order.size, dtype=np.int64)
        number[order] = np.arange(order.size) + visits_before
        state.events[events_before:] = [
            e._replace(visit=int(number[e.visit - visits_before])) if e.visit >= visits_before else e
            for e in state.events[events_before:]
        ]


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
    mate = np.where(start[bogies], "bogie mate", "car mate")
    # a mate replaced because turning it would leave it below the limit joined for its mates, not by
    # its own due km (as a turned mate, its due_km is NaN)
    trigger = np.where(members, why, np.where(replace, "below limit after turning", mate))
    own_due = np.where(members, due, np.nan)
    last_due = np.full(first_due.size, -np.inf)
    np.maximum.at(last_due, codes[members], due[members])
    row_of = np.zeros(first_due.size, dtype=np.int64)
    row_of[codes] = idx  # a row of each trainset, for its name
    j = np.concatenate([np.flatnonzero(replace), np.flatnonzero(turned)])
    j = j[np.lexsort((np.arange(j.size), codes[j]))]  # by trainset: its replacements, then its turnings
    visiting_codes = np.unique(codes[visiting])
    bounds = np.searchsorted(codes[j], visiting_codes, side="left").tolist() + [j.size]
    for n, code in enumerate(visiting_codes.tolist()):
        at = float(first_due[code])
        number = len(state.visits)
        rows: list[int] = []
        cut_total, replaced = 0.0, 0
        for i in j[bounds[n] : bounds[n + 1]].tolist():
            to_mm = float("nan") if replace[i] else float(solution.target_mm[i])
            kind = "replace" if replace[i] else "unscheduled turning"
            state.events.append(
                TurningEvent(int(idx[i]), kind, at, float(pre[i]), to_mm, number, str(trigger[i]), float(own_due[i]))
            )
            if replace[i]:
                replaced += 1
            else:
                cut_total += float(pre[i] - solution.target_mm[i])
            rows.append(int(idx[i]))
        # the visit may come from the latest member's earliest km (and not before the last event) to k
        earliest = max(float(last_due[code]) - rules.unscheduled_window_km, float(since[code]), 0.0)
        shifts = -(-len(rows) // max(rules.lathe_wheelsets_per_visit, 1))
        name = str(trainset[row_of[code]])
        state.visits.append(Visit(name, min(earliest, at), at, tuple(rows), cut_total, replaced, shifts))
    d[turned] = solution.target_mm[turned]
    skip_window[turned] = solution.in_window[turned]
    alive &= ~replace
    return visiting_codes.tolist()


def _solve_visit(pre, k, members, why, alive, sched, b, c, forbidden, rules: PathRules):
    """The turnings and replacements of a visit of ``members`` at ``k`` km."""
    replace = np.zeros(pre.size, dtype=bool)
    replace[members] = (why[members] == "limit") | (pre[members] - rules.cut_mm < rules.limit_mm)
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
    nan = float("nan")
    state.events.extend(
        TurningEvent(row, "replace", km, mm, nan, -1, "limit")
        for row, km, mm in zip(idx[gone].tolist(), sched[gone].tolist(), pre[gone].tolist(), strict=True)
    )
    alive &= ~gone
    done = turning & ~replace
    target = solution.target_mm
    deeper = np.where(solution.held_by_group, "deeper: bogie or car", "deeper: window")
    trigger = np.where(solution.in_window, "in window", np.where(target < routine - 0.005, deeper, "routine"))
    columns = (idx[done], sched[done], pre[done], target[done], trigger[done])
    state.events.extend(
        TurningEvent(row, "scheduled turning", km, mm, to, -1, why)
        for row, km, mm, to, why in zip(*(c.tolist() for c in columns), strict=True)
    )
    d[done] = target[done]
    skip_window[done] = solution.in_window[done]


def check_invariants(
    paths: WheelPaths,
    diameter_mm: np.ndarray,
    trainset: np.ndarray,
    bogie: np.ndarray,
    car: np.ndarray,
    rules: PathRules,
) -> list[str]:
    """What the paths break, in words (empty: nothing). Rows are the fleet's row numbers.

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
    for what, labels, limit in (("bogie", bogie, rules.bogie_limit_mm), ("car", car, rules.car_limit_mm)):
        problems += _group_problems(ev, d0, np.asarray(trainset), np.asarray(labels), what, limit, rules)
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
    def of(cls, events) -> _EventArrays:
        n = len(events)
        if n:
            row, kind, km, from_mm, to_mm, *_ = zip(*events, strict=True)
        else:
            row = kind = km = from_mm = to_mm = ()
        r = np.fromiter(row, dtype=np.int64, count=n)
        k = np.fromiter(km, dtype=float, count=n)
        order = np.lexsort((np.arange(n), k, r))
        r, k = r[order], k[order]
        kinds = np.array(kind, dtype=object)[order] if n else np.empty(0, dtype=object)
        rep = kinds == "replace"
        first = np.searchsorted(r, r, side="left")
        done = np.cumsum(rep) - rep  # replacements before each event, fleet-wide
        after_out = (done - done[first]) > 0
        return cls(
            r,
            k,
            np.fromiter(from_mm, dtype=float, count=n)[order],
            np.fromiter(to_mm, dtype=float, count=n)[order],
            rep,
            kinds,
            after_out,
            first,
        )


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


def _group_problems(
    ev: _EventArrays, d0: np.ndarray, trainset: np.ndarray, labels: np.ndarray, what: str, limit: float, rules
) -> list[str]:
    """After each km at which a trainset's wheels are turned, every bogie (or car) holding a turned
    wheel: its wheels in service within ``limit`` of each other."""
    turned = ~ev.replace & ~ev.after_out
    if not turned.any():
        return []
    ts = pd.factorize(trainset)[0]
    lab = _codes(labels)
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
    n = len(paths.events)
    if not n or not paths.visits:
        return problems
    _, _, _, _, _, visit, _, due = zip(*paths.events, strict=True)
    number = np.fromiter(visit, dtype=np.int64, count=n)
    due_km = np.fromiter(due, dtype=float, count=n)
    own = (number >= 0) & np.isfinite(due_km)
    from_km = np.array([v.from_km for v in paths.visits])
    to_km = np.array([v.to_km for v in paths.visits])
    k = np.where(own, number, 0)
    inside = (due_km - rules.unscheduled_window_km - 1e-6 <= from_km[k]) & (to_km[k] <= due_km + 1e-6)
    rows = [e.row for e in paths.events]
    for i in np.flatnonzero(own & ~inside):
        problems.append(
            f"row {rows[i]}: visit {from_km[k[i]]:,.0f}-{to_km[k[i]]:,.0f} km outside its own range "
            f"(due {due_km[i]:,.0f} km)"
        )
    return problems

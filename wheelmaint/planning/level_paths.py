"""One speed level's paths: the turning cycle every level shares, each wheelset's checked path over the
horizon at a level (:mod:`wheelmaint.planning.path`) and what the model says along it (``p_high``,
``p_growth``, the e-folds and their 90 % range, the extra cut against the routine path)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..fleet.loader import Fleet
from .evaluation import FrequencyBelief, LevelEvaluation, evaluate_level, weighted_quantiles
from .path import PathRules, WheelPaths, plan_paths
from .path_check import fleet_codes
from .policy import level_policy
from .vehicle_scenarios import scenario_vehicles


def _evaluate_levels(fleet: Fleet, curve_sets: dict, laws: dict, belief: FrequencyBelief, grid: np.ndarray) -> dict:
    """The model at each of the fleet's levels under ``belief`` (level -> :class:`LevelEvaluation`)."""
    return {
        lv: evaluate_level(
            fleet.vehicle,
            lv,
            {law: cs.at(lv) for law, cs in curve_sets.items()},
            laws,
            belief,
            fleet.profile_for(lv),
            fleet.risk,
            grid,
            scenario_vehicles(fleet, curve_sets),  # issue 26, item 4: each vehicle scenario's f2 and kinematics
        )
        for lv in fleet.speed_levels_kmh
    }


@dataclass(frozen=True)
class _Cycle:
    """What the turning cycle gives every wheelset whatever the level: the km to its next scheduled
    turning, its diameter then, and the window-blind routine path (limits, bogie and car matching
    only: what a depot does without the model)."""

    next_km: np.ndarray
    pre_mm: np.ndarray
    at_limit: np.ndarray
    rules: PathRules
    due_now_km: np.ndarray  # a measured polygon: turned within the unscheduled range (inf: none)
    routine: WheelPaths
    codes: tuple[np.ndarray, np.ndarray, np.ndarray]  # the trainset, bogie and car codes (fleet_codes)
    #: the paths run on this cycle by their inputs (:func:`_cycle_paths`): (paths, checked)
    memo: dict = field(default_factory=dict, repr=False, compare=False)


def _turning_cycle(fleet: Fleet, due_now_km: np.ndarray | None = None) -> _Cycle:
    d = fleet.wheelsets["diameter_mm"].to_numpy(dtype=float)
    next_km = _next_turning_km(fleet)
    pre = d - next_km * fleet.diameter_drop_per_km()
    at_limit = d <= fleet.limit_diameter_mm
    rules = PathRules.from_fleet(fleet)
    due = np.full(d.shape, np.inf) if due_now_km is None else due_now_km
    blind, never = np.empty((0, 2)), np.full(d.shape, np.inf)
    codes = fleet_codes(*_labels(fleet))
    routine = _paths(fleet, next_km, blind, rules, never, codes)
    cycle = _Cycle(next_km, pre, at_limit, rules, due, routine, codes)
    cycle.memo[_paths_key(blind, None, never)] = (routine, True)
    return cycle


def _paths_key(high: np.ndarray, forbidden: np.ndarray | None, due_now_km: np.ndarray) -> tuple:
    """What a cycle's paths depend on beyond the cycle (its wheelsets, next turnings and rules)."""
    arrays = (high, np.empty(0) if forbidden is None else forbidden, due_now_km)
    return (forbidden is None,) + tuple((np.shape(a), np.asarray(a, dtype=float).tobytes()) for a in arrays)


def _cycle_paths(
    context: _Context, high: np.ndarray, forbidden: np.ndarray | None, due_now_km: np.ndarray, checked: bool
) -> WheelPaths:
    """The fleet's paths on the context's cycle, run once for each set of inputs: a level whose policy
    sets no window to visit for and no target to avoid has the routine path (the same inputs, the
    same simulation), and a checked run serves an unchecked request."""
    cycle = context.cycle
    key = _paths_key(high, forbidden, due_now_km)
    known = cycle.memo.get(key)
    if known is not None and (known[1] or not checked):
        return known[0]
    paths = _paths(context.fleet, cycle.next_km, high, cycle.rules, due_now_km, cycle.codes, forbidden, checked)
    cycle.memo[key] = (paths, checked)
    return paths


def _paths(
    fleet: Fleet,
    next_km: np.ndarray,
    high: np.ndarray,
    rules: PathRules,
    due_now_km: np.ndarray,
    codes: tuple[np.ndarray, np.ndarray, np.ndarray],
    forbidden=None,
    checked: bool = True,
) -> WheelPaths:
    """Every wheelset's path (:func:`~wheelmaint.planning.path.plan_paths`, its invariants checked;
    unchecked where only a count is wanted: the campaign note)."""
    d = fleet.wheelsets["diameter_mm"].to_numpy(dtype=float)
    return plan_paths(
        d, *_labels(fleet), next_km, high, rules, due_now_km=due_now_km, forbidden_mm=forbidden, checked=checked,
        codes=codes,
    )  # fmt: skip


def _labels(fleet: Fleet) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The fleet's trainset, bogie and car labels."""
    ws = fleet.wheelsets
    return ws["trainset"].to_numpy(), ws["bogie"].to_numpy(), ws["car"].to_numpy()


@dataclass(frozen=True, eq=False)
class _Context:
    fleet: Fleet
    evaluations: dict[float, LevelEvaluation]
    belief: FrequencyBelief
    cycle: _Cycle

    @property
    def diameter_drop_per_km(self) -> float:
        """Diameter natural wear removes per km [mm/km]."""
        return self.fleet.diameter_drop_per_km()

    def km_for_drop(self, drop_mm) -> np.ndarray:
        return np.maximum(np.asarray(drop_mm, dtype=float), 0.0) / self.diameter_drop_per_km

    @property
    def interval_drop_mm(self) -> float:
        return self.fleet.turning.interval_km * self.diameter_drop_per_km


@dataclass(frozen=True, eq=False)
class _LevelPaths:
    """One level: each wheelset's path over the horizon and what the model says along it."""

    level: float
    evaluation: LevelEvaluation
    next_turning_km: np.ndarray
    paths: WheelPaths
    efolds: np.ndarray  # (scenarios, wheelsets) over the horizon, along the planned path
    p_high: np.ndarray
    p_growth: np.ndarray
    expected: np.ndarray
    low90: np.ndarray
    high90: np.ndarray
    extra_cut_mm: np.ndarray  # diameter the path's turnings remove beyond the routine path's [mm]
    high: np.ndarray  # the level's high-risk windows (N, 2)
    trigger_p_high: np.ndarray  # the largest probability of high growth on the unturned path to the turning


def _next_turning_km(fleet: Fleet) -> np.ndarray:
    """Km from now to each wheelset's trainset's next scheduled turning (0: due now)."""
    ws = fleet.wheelsets
    turning = fleet.turning
    most_run = ws.groupby("trainset")["km_since_reprofile"].transform("max").to_numpy(dtype=float)
    km = np.maximum(turning.interval_km - most_run, 0.0)
    given = ws["trainset"].map(turning.next_km).to_numpy(dtype=float)
    km = np.where(np.isfinite(given), given, km)
    if turning.next_date and fleet.start_date and fleet.km_per_day:
        days = (
            ws["trainset"]
            .map(lambda t: (turning.next_date[t] - fleet.start_date).days if t in turning.next_date else np.nan)
            .to_numpy(dtype=float)
        )
        km = np.where(np.isfinite(days), np.maximum(days, 0.0) * fleet.km_per_day, km)
    return km


def _planned_efolds(context: _Context, level: float, checked: bool = True) -> tuple[WheelPaths, np.ndarray]:
    """Each wheelset's path at ``level`` under the fleet's policy (rule, optimal or routine:
    policy.py) and its e-folds over the horizon (scenarios, wheelsets)."""
    evaluation = context.evaluations[level]
    turning = level_policy(context.fleet, evaluation)
    paths = _cycle_paths(context, turning.visit_high_mm, turning.forbidden_mm, context.cycle.due_now_km, checked)
    return paths, evaluation.path_efolds(paths.segments)


def _high_probability(context: _Context, level: float, efolds: np.ndarray) -> np.ndarray:
    """p_high of each wheelset along its path (NaN at the limit)."""
    high = efolds >= context.fleet.horizon_high_efolds()
    return np.where(context.cycle.at_limit, np.nan, context.evaluations[level].weights @ high)


def _level_p_high(context: _Context, level: float) -> np.ndarray:
    """p_high along the unchecked paths: all the campaign note counts (the plan's own are checked)."""
    _, efolds = _planned_efolds(context, level, checked=False)
    return _high_probability(context, level, efolds)


def _level_paths(context: _Context, level: float) -> _LevelPaths:
    fleet, evaluation, cycle = context.fleet, context.evaluations[level], context.cycle
    d = fleet.wheelsets["diameter_mm"].to_numpy(dtype=float)
    high = evaluation.high_intervals()
    paths, efolds = _planned_efolds(context, level)
    radial_mm = fleet.horizon_radial_wear_mm()
    weights = evaluation.weights
    p_high = _high_probability(context, level, efolds)
    p_growth = weights @ (efolds > fleet.risk.medium_efolds_per_mm * radial_mm)
    expected = weights @ efolds
    low90, high90 = weighted_quantiles(efolds, weights, (0.05, 0.95))
    extra = _cuts(paths, d.size) - _cuts(cycle.routine, d.size)
    return _LevelPaths(
        level,
        evaluation,
        cycle.next_km,
        paths,
        efolds,
        p_high,
        p_growth,
        expected,
        low90,
        high90,
        np.maximum(extra, 0.0),
        high,
        _peak_p_high(evaluation, d, cycle.pre_mm, np.isfinite(paths.unturned_entry_mm)),
    )


def _cuts(paths: WheelPaths, n: int) -> np.ndarray:
    """Diameter every wheelset's turnings remove over the horizon [mm]."""
    e = paths.events
    turned = ~e.replace
    return np.bincount(e.row[turned], e.cut_mm[turned], minlength=n)


def _peak_p_high(evaluation: LevelEvaluation, upper: np.ndarray, lower: np.ndarray, rows: np.ndarray) -> np.ndarray:
    """The largest probability of high-risk growth at any diameter a wheel passes from ``upper`` down to
    ``lower`` (the unturned path to its next turning): what makes a window high, so an unscheduled
    turning's trigger and its probability come from the same path."""
    grid = evaluation.grid_mm
    p_now, _ = evaluation.probabilities_at(grid)
    lo = np.searchsorted(grid, np.minimum(lower, upper), side="left")
    hi = np.searchsorted(grid, upper, side="right")
    csum = np.asarray(p_now, dtype=float)
    out = np.zeros(upper.shape)
    for i in np.flatnonzero(rows):
        a, b = lo[i], hi[i]
        if b > a:
            out[i] = float(csum[a:b].max())
    return out

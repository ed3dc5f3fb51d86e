"""The value of a plan: the fleet's remaining life under the plan's policy and under a window-blind
routine, with the same natural wear, turning interval and model growth.

Both policies are run by the plan's own turning path (:func:`~wheelmaint.planning.path.plan_paths`,
the one home of the turning simulation), over a horizon long enough for every wheelset to be
replaced (natural wear alone takes it to the worn-out limit within it):

- **plan**: every trainset at its recommended level, the paths avoiding that level's high-risk
  windows (window-avoiding targets, unscheduled visits where a path would run into a window, a
  measured polygon turned within the unscheduled range), exactly as ``turnings.csv`` does over the
  planning horizon;
- **routine**: levels unchanged, the paths blind to the windows (the routine cut, deeper only
  where a bogie or car mate needs it; a visit only where a wheel would reach the limit before its
  turning): what a depot does without the model.

A wheelset's life ends at its replacement. Growth is the nominal model's (f2 at its nominal value,
the main wear law): e-folds gained in windows over each interval between two turnings (growth > 0
only), and the amplitude a polygon starting at ``risk.reference_polygon_um`` reaches by the
turning that ends the interval (a turning removes it).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import pandas as pd

from .optimal import GrowthTable, interval_costs
from .path import EVENT_KINDS, PathRules, WheelPaths, plan_paths
from .path_check import fleet_codes
from .policy import ROUGHNESS_SD_DB, ROUGHNESS_UM, level_policy

if TYPE_CHECKING:
    from ..fleet.costs import Costs
    from ..fleet.loader import Fleet
    from .evaluation import LevelEvaluation
    from .planner import FleetPlan


__all__ = ["value_comparison", "saving_sentence", "intervals_of", "polygon_of_intervals", "life_rules", "VALUE_COLUMNS"]

VALUE_COLUMNS = (
    "policy",
    "wheelsets",
    "km_run_total",
    "km_run_per_wheelset",
    "diameter_turned_off_mm",
    "km_per_mm_of_diameter",
    "turnings",
    "unscheduled_turnings",
    "lathe_visits_off_schedule",
    "efolds_in_windows",
    "efolds_in_windows_per_interval",
    "mean_amplitude_at_turning_um",
    "max_amplitude_at_turning_um",
    "intervals_growing_over_1_efold",
    "replacements",
    "polygon_exposure_km",
    "forced_turnings_expected",
    "cost_diameter_eur",
    "cost_turnings_eur",
    "cost_visits_eur",
    "cost_replacements_eur",
    "cost_polygon_eur",
    "cost_total_eur",
    "cost_per_1000_wheelset_km_eur",
)
_TOLERANCE_MM = 1e-6
_INTERVALS_PER_BLOCK = 400  # intervals priced at once (memory: scenarios x families x block x samples)
#: Intervals are priced once per (start, wear) pair on this grid [mm] and shared by every wheel that has
#: it, so the cost grows with a fleet's distinct intervals, not its wheelsets: the spacing of the 41
#: samples of a routine 2 mm interval. On the calibrated example it moves the routine's exposure km by
#: 0.3 % and its cost per km by 0.006 % against exact starts (docs/decisions.md, issue 25).
_PRICE_STEP_MM = 0.05


def value_comparison(result: FleetPlan, due_now_km: np.ndarray | None = None) -> pd.DataFrame:
    """One row per policy (plan, routine) with the figures of :data:`VALUE_COLUMNS`.

    Parameters
    ----------
    result : PlanResult
        The plan (its fleet, per-wheelset table and level evaluations).
    due_now_km : array, optional
        Km by which a wheelset must be turned whatever the model says (a measured polygon; inf: none),
        as the plan had it; the plan's policy turns it, the routine does not know of it.

    Returns
    -------
    DataFrame
        Rows ``plan`` and ``routine``; km, mm and um in the column names.
    """
    books: dict[float, IntervalPrices] = {}  # one per level, shared by both policies
    rows = [{"policy": policy, **_simulate(result, policy, due_now_km, books)} for policy in ("plan", "routine")]
    return pd.DataFrame(rows, columns=list(VALUE_COLUMNS))


def saving_sentence(value: pd.DataFrame, fleet: Fleet) -> str:
    """What the plan's policy saves against the routine, in EUR per wheelset-life and per year, in words.

    The saving is the difference of the two costs per km (the policies run different km: a life's
    cost per km is what a depot pays for each km it runs), times the plan's km per wheelset-life, and
    times the fleet's km in a year where ``wear.km_per_day`` is given.
    """
    if len(value) < 2:
        return ""
    plan, routine = value.iloc[0], value.iloc[1]
    rate = (routine["cost_per_1000_wheelset_km_eur"] - plan["cost_per_1000_wheelset_km_eur"]) / 1e3
    per_life = rate * plan["km_run_per_wheelset"]
    verb = "saves" if per_life >= 0 else "costs"
    text = (
        f"At the fleet's prices the plan's policy ({fleet.policy}) {verb} EUR {abs(per_life):,.0f} per wheelset-life "
        f"against the routine (EUR {plan['cost_per_1000_wheelset_km_eur']:.3f} against "
        f"{routine['cost_per_1000_wheelset_km_eur']:.3f} per 1,000 wheelset-km"
    )
    if fleet.km_per_day:
        per_year = rate * fleet.km_per_day * 365.0 * int(plan["wheelsets"])
        verb = "saved" if per_year >= 0 else "spent"
        text += f"; EUR {abs(per_year):,.0f} a year {verb} at {fleet.km_per_day:,.0f} km a day"
    return text + ")."


def life_rules(fleet: Fleet, d0: np.ndarray) -> PathRules:
    """The fleet's path rules over a horizon by which natural wear alone takes every wheel to the limit."""
    rules = PathRules.from_fleet(fleet)
    life_km = float(np.max(d0 - rules.limit_mm, initial=0.0)) / rules.drop_per_km
    return dataclasses.replace(rules, horizon_km=max(life_km, 0.0) + rules.interval_km)


def _simulate(result, policy: str, due_now_km: np.ndarray | None, books: dict[float, IntervalPrices]) -> dict:
    fleet, plan = result.fleet, result.plan
    ws = fleet.wheelsets
    d0 = ws["diameter_mm"].to_numpy(dtype=float)
    n = d0.size
    if policy == "plan":
        level = plan["recommended_speed_kmh"].fillna(plan["current_speed_kmh"]).to_numpy(dtype=float)
    else:
        level = ws["speed_kmh"].to_numpy(dtype=float)
    rules = life_rules(fleet, d0)
    next_km = plan["next_turning_km"].fillna(0.0).to_numpy(dtype=float)
    urgent = np.full(n, np.inf) if due_now_km is None or policy != "plan" else np.asarray(due_now_km, dtype=float)
    names = ws["trainset"].to_numpy(), ws["bogie"].to_numpy(), ws["car"].to_numpy()
    labels = names + fleet_codes(*names)
    km_run = np.zeros(n)
    end_mm = d0.copy()
    t = {"turned_off": 0.0, "turnings": 0, "unscheduled": 0, "visits": 0}  # totals over the levels
    t |= {"replacements": 0, "exposure_km": 0.0, "forced_turnings": 0.0}
    efolds: list[np.ndarray] = []
    for lv, evaluation in result.evaluations.items():
        rows = np.flatnonzero(level == lv)
        if rows.size == 0:
            continue
        if policy == "plan":  # the fleet's policy (rule, optimal or routine), as the plan's paths have it
            turning = level_policy(fleet, evaluation)
            high, forbidden = turning.visit_high_mm, turning.forbidden_mm
        else:
            high, forbidden = np.empty((0, 2)), None
        book = books.setdefault(lv, IntervalPrices(evaluation, rules, fleet.costs))
        run = book.life(rows, high, forbidden, urgent[rows], _life_paths(d0, labels, next_km, rules, rows))
        km_run[rows] = np.where(np.isfinite(run.paths.replaced_km), run.paths.replaced_km, rules.horizon_km)
        end_mm[rows] = run.end_mm
        for name, value in run.totals.items():
            t[name] += value
        efolds.append(run.efolds)
    gained = np.concatenate(efolds) if efolds else np.empty(0)
    return _figures(fleet, rules, d0, km_run, end_mm, gained, t)


@dataclass(frozen=True)
class _LifeRun:
    """One level's wheelsets over their remaining life under one policy: the paths, each wheelset's
    diameter at the end of its life, the e-folds in windows of every interval and the level's totals."""

    paths: WheelPaths
    end_mm: np.ndarray
    efolds: np.ndarray
    totals: dict


def _life_paths(d0, labels, next_km, rules: PathRules, rows: np.ndarray) -> Callable[..., WheelPaths]:
    """``run(high, forbidden, urgent)``: the paths of the wheelsets ``rows`` over their life."""

    def run(high, forbidden, urgent) -> WheelPaths:
        # the planner checks its paths' invariants over the planning horizon; over the life they are
        # the same rules (tests/test_path.py checks them over long horizons), unchecked here for time
        trainset, bogie, car, *codes = (x[rows] for x in labels)
        return plan_paths(
            d0[rows], trainset, bogie, car, next_km[rows], high, rules, due_now_km=urgent, forbidden_mm=forbidden,
            codes=tuple(codes),
        )  # fmt: skip

    return run


def _life_run(book: IntervalPrices, paths: WheelPaths) -> _LifeRun:
    """What the value comparison reads from one level's life paths (see :class:`_LifeRun`)."""
    end_mm = paths.end_mm.copy()
    events, at = paths.events, paths.replacement_at
    gone = at >= 0  # a replaced wheel's life ends at the diameter it left at
    end_mm[gone] = events.from_mm[at[gone]]
    turned = events.take(~events.replace)
    upper, lower, _ = intervals_of(paths)
    exposed, forced = book.price(upper, lower)
    totals = {
        "turned_off": float(sum(turned.cut_mm.tolist())),  # Python's sum, as the totals always were
        "turnings": len(turned),
        "unscheduled": int(np.count_nonzero(turned.kind == EVENT_KINDS.index("unscheduled turning"))),
        "visits": len(paths.visits),
        "replacements": int(np.isfinite(paths.replaced_km).sum()),
        "exposure_km": float(exposed.sum()),
        "forced_turnings": float(forced.sum()),
    }
    return _LifeRun(paths, end_mm, book.evaluation.exposure(upper, lower), totals)


def _figures(fleet, rules: PathRules, d0, km_run, end_mm, gained: np.ndarray, t: dict) -> dict:
    """The row of :data:`VALUE_COLUMNS` (but the policy) from a policy's life simulation: km run and
    end diameter per wheelset, e-folds gained per interval, and the totals ``t`` over the levels."""
    n = d0.size
    amplitude = fleet.risk.reference_polygon_um * np.exp(gained)
    km_run = np.where(d0 > rules.limit_mm, km_run, 0.0)  # a wheel at the limit now runs no km
    spent = float(np.sum(d0 - np.maximum(end_mm, rules.limit_mm)))
    costs = fleet.costs
    forced_eur = costs.forced_turning_eur(rules.cut_mm)
    money = {
        # every wheel is used down to the limit within the horizon (turned, worn or scrapped): its
        # diameter is spent whatever the policy; what differs is the km it buys
        "cost_diameter_eur": costs.diameter_eur_per_mm * float(np.sum(np.maximum(d0 - rules.limit_mm, 0.0))),
        "cost_turnings_eur": costs.wheelset_turning_eur * t["turnings"],
        "cost_visits_eur": costs.lathe_visit_eur * t["visits"],
        "cost_replacements_eur": costs.replacement_eur * t["replacements"],
        "cost_polygon_eur": costs.polygon_eur_per_km * t["exposure_km"] + forced_eur * t["forced_turnings"],
    }
    total = float(sum(money.values()))
    return {
        "wheelsets": int(n),
        "km_run_total": float(km_run.sum()),
        "km_run_per_wheelset": float(km_run.mean()) if n else 0.0,
        "diameter_turned_off_mm": t["turned_off"],
        "km_per_mm_of_diameter": float(km_run.sum() / spent) if spent > 0 else 0.0,  # no life left: no km
        "turnings": t["turnings"],
        "unscheduled_turnings": int(t["unscheduled"]),
        "lathe_visits_off_schedule": t["visits"],
        "efolds_in_windows": float(gained.sum()),
        "efolds_in_windows_per_interval": float(gained.mean()) if gained.size else 0.0,
        "mean_amplitude_at_turning_um": float(amplitude.mean()) if amplitude.size else 0.0,
        "max_amplitude_at_turning_um": float(amplitude.max()) if amplitude.size else 0.0,
        "intervals_growing_over_1_efold": int((gained > 1.0).sum()),
        "replacements": t["replacements"],
        "polygon_exposure_km": t["exposure_km"],
        "forced_turnings_expected": t["forced_turnings"],
        **money,
        "cost_total_eur": total,
        "cost_per_1000_wheelset_km_eur": total / float(km_run.sum()) * 1e3 if km_run.sum() > 0 else 0.0,
    }


def polygon_of_intervals(
    evaluation: LevelEvaluation,
    upper: np.ndarray,
    lower: np.ndarray,
    rules: PathRules,
    costs: Costs,
    book: IntervalPrices | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Expected km with a polygon above ``costs.polygon_exposure_um``, and expected turnings forced by
    one at ``costs.polygon_hard_limit_um``, over the intervals (upper, lower) [mm] of the paths, as
    the life programme prices them (:func:`~wheelmaint.planning.optimal.interval_costs`: the
    turning leaves the lathe roughness, spread as the programme has it; f2 over the level's
    scenarios). ``book``: the prices already known for this evaluation (both policies of the value
    comparison share theirs); a new one by default."""
    book = IntervalPrices(evaluation, rules, costs) if book is None else book
    return book.price(upper, lower)


class IntervalPrices:
    """Each distinct interval of one level's evaluation priced once, however many wheels or policies
    have it: intervals are keyed by (start, wear) on the grid of ``_PRICE_STEP_MM``.

    Parameters
    ----------
    evaluation : LevelEvaluation
        The level's growth over its f2 scenarios.
    rules : PathRules
        The path rules (the wear per km and the routine cut).
    costs : Costs
        The prices.
    """

    def __init__(self, evaluation, rules: PathRules, costs) -> None:
        self.evaluation, self.rules, self.costs = evaluation, rules, costs
        self._codes = np.empty(0, dtype=np.int64)  # sorted keys of the intervals priced so far
        self._exposed = np.empty(0)
        self._forced = np.empty(0)
        self._table: GrowthTable | None = None  # the growth table laid out for pricing, made once
        self._lives: dict[tuple, _LifeRun] = {}  # life runs by their inputs (:meth:`life`)

    def life(
        self, rows: np.ndarray, high: np.ndarray, forbidden, urgent: np.ndarray, run: Callable[..., WheelPaths]
    ) -> _LifeRun:
        """The life of the level's wheelsets ``rows`` under the windows ``high`` and the targets
        ``forbidden`` to avoid, with the km ``urgent`` by which each must be turned, its paths run by
        ``run(high, forbidden, urgent)``: once for each set of these inputs, so the two policies share
        a level where they are the same (no window at the level, and the same wheelsets)."""
        key: tuple = (rows.tobytes(), high.shape, np.asarray(high, dtype=float).tobytes(), urgent.tobytes())
        key += (None,) if forbidden is None else (np.shape(forbidden), np.asarray(forbidden, dtype=float).tobytes())
        if key not in self._lives:
            self._lives[key] = _life_run(self, run(high, forbidden, urgent))
        return self._lives[key]

    def price(self, upper: np.ndarray, lower: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Expected exposure km and forced turnings of each interval (upper, lower) [mm]."""
        start = np.rint(upper / _PRICE_STEP_MM).astype(np.int64)
        drop = np.rint(np.maximum(upper - lower, 0.0) / _PRICE_STEP_MM).astype(np.int64)
        codes = (start << 32) | drop
        new = np.setdiff1d(codes, self._codes)  # sorted, distinct
        if new.size:
            if self._table is None:
                self._table = GrowthTable.of(self.evaluation.cumulative)
            exposed, forced = _price_intervals(
                self.evaluation,
                self._table,
                (new >> 32) * _PRICE_STEP_MM,
                (new & 0xFFFFFFFF) * _PRICE_STEP_MM,
                self.rules,
                self.costs,
            )
            merged = np.concatenate([self._codes, new])
            order = np.argsort(merged, kind="stable")
            self._codes = merged[order]
            self._exposed = np.concatenate([self._exposed, exposed])[order]
            self._forced = np.concatenate([self._forced, forced])[order]
        at = np.searchsorted(self._codes, codes)
        return self._exposed[at], self._forced[at]


def _price_intervals(evaluation, table: GrowthTable, upper: np.ndarray, drop_mm: np.ndarray, rules: PathRules, costs):
    exposed, forced = np.zeros(upper.size), np.zeros(upper.size)
    for start in range(0, upper.size, _INTERVALS_PER_BLOCK):
        u, drop = upper[start : start + _INTERVALS_PER_BLOCK], drop_mm[start : start + _INTERVALS_PER_BLOCK]
        priced = interval_costs(
            u,
            evaluation.grid_mm,
            evaluation.cumulative,
            evaluation.weights,
            interval_drop_mm=drop,
            interval_km=drop / rules.drop_per_km,
            cut_mm=rules.cut_mm,
            roughness_um=ROUGHNESS_UM,
            costs=costs,
            roughness_sd_db=ROUGHNESS_SD_DB,
            table=table,
        )
        exposed[start : start + u.size] = priced.exposure_km
        forced[start : start + u.size] = priced.p_forced
    return exposed, forced


def intervals_of(paths: WheelPaths) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The (upper, lower) diameters [mm] of every wheel's intervals between two turnings, and each
    interval's wheel (its row): the path's wear segments, joined where one begins at the diameter the
    one before it ends (no turning between)."""
    uppers: list[np.ndarray] = []
    lowers: list[np.ndarray] = []
    rows: list[np.ndarray] = []
    start = np.full(paths.end_mm.size, np.nan)
    end = np.full(paths.end_mm.size, np.nan)
    for upper, lower in paths.segments:
        real = upper > lower + _TOLERANCE_MM * 1e-3
        broken = real & np.isfinite(end) & (np.abs(upper - end) > _TOLERANCE_MM)
        uppers.append(start[broken])
        lowers.append(end[broken])
        rows.append(np.flatnonzero(broken))
        start = np.where(real & ~np.isfinite(end) | broken, upper, start)
        end = np.where(real, lower, end)
    done = np.isfinite(end)
    uppers.append(start[done])
    lowers.append(end[done])
    rows.append(np.flatnonzero(done))
    return np.concatenate(uppers), np.concatenate(lowers), np.concatenate(rows)

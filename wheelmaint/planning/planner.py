"""Fleet planning: risk per wheelset and level, one speed level per trainset, and the turning decision
of every wheelset at its next turning.

Decision logic (also in the README, "How the plan decides"):

1. **Model.** At each allowed speed level the growth curves of every order family (n, 2n, 3n) come
   from the growth atlas or are measured; with the level's speed profile they give the effective
   growth at every diameter, in every scenario of what is unknown: f2 (its value and standard
   deviation: measured, fitted from a roundness campaign, or the model's with the stated model
   uncertainty) and, optionally, the wear law (:mod:`wheelmaint.planning.evaluation`).
2. **Risk now** at a wheelset's diameter: *high* where the probability of growth at or above
   ``risk.high_efolds_per_mm`` reaches ``risk.high_probability``, *medium* where the probability
   of growth at all does, *low* otherwise. The windows are the runs of one risk: the same
   evaluation.
3. **The diameter path** (:mod:`wheelmaint.planning.path`, one history per wheelset): natural wear
   until the trainset's next scheduled turning (given, or the routine interval after its most-run
   wheelset's last turning), the turned diameter, natural wear again, with every off-schedule turning
   and replacement in it. A wheel is **due** off the schedule where it would reach the worn-out limit
   or enter a high-risk window before its turning, or carries a measured polygon. A trainset's due
   wheels come to one **lathe visit** (every wheel due within ``turning.unscheduled_window_km`` of the
   first, over as many lathe shifts of ``turning.lathe_wheelsets_per_visit`` as it needs), whose km
   range fits every wheel in it. Every
   turning event (visit or scheduled) turns the bogie and car mates the limits require, and replaces
   a wheel that a turning would leave below the limit. The invariants (no wheel below the limit
   before its replacement; bogies and cars within their limits after every event; one history) are
   checked on every plan. Over ``planning.horizon_km`` the path gives each wheelset's e-folds in
   every scenario, hence ``p_high``: the probability of growing faster than the high threshold over
   the horizon, and ``p_growth``.
4. **Speed level per trainset.** A trainset runs at one level. The plan prefers the level with the
   fewest wheelsets at ``p_high >= risk.high_probability``; then the lowest cost in mm of diameter:
   the extra diameter its turnings remove beyond the window-blind routine path, plus
   ``turning.visit_equivalent_mm`` for each off-routine lathe visit. It keeps the current level
   unless another is better on the first, or costs at least 0.5 mm less; two options equal on both
   are equal (the level is not changed for fewer expected e-folds alone). The wheelsets that drive
   the choice are named.
5. **Turning.** At each turning each wheelset is turned to the largest diameter at least the routine
   cut below its diameter then, such that the following interval runs outside the high-risk windows
   of its trainset's level, and the bogie and car limits hold
   (:mod:`wheelmaint.planning.turning`).
6. **Actions**, one per wheelset, the first that applies: replace (now, at a lathe visit, or at the
   next turning), unscheduled turning (at a lathe visit), turn at next scheduled turning to D (deeper
   than the routine path), change speed level (the trainset's), keep. Every action states its
   trigger and its km and date; ``turnings.csv`` and ``visits.csv`` list every event and visit.
"""

from __future__ import annotations

import functools
import gc
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field, replace
from typing import Any, TypeVar

import numpy as np
import pandas as pd

from ..analysis.stability import HopfBand
from ..atlas.linear import cached_hopf_band
from ..atlas.reader import CurveSet, curves_for
from ..fleet.defaults import mid_life_diameter_mm
from ..fleet.loader import Fleet
from ..laws.names import DEFAULT_WEAR_LAW
from ..wear.curves import GrowthCurve
from ..wear.growth import GrowthSettings
from .actions import ACTIONS, Action, action_kind
from .campaign import _campaign_note, _fit_from_campaign
from .demand import route_demand
from .evaluation import FrequencyBelief, LevelEvaluation, ScenarioKey, planning_grid, scenario_parts
from .level_paths import _Context, _evaluate_levels, _level_paths, _turning_cycle
from .levels import choose_levels, trainset_table
from .measured import _measured_flags, _measured_polygons
from .plan_table import _plan_table
from .reasons import plan_notes
from .risk_table import _risk_table
from .vehicle_scenarios import vehicle_note, vehicle_share_columns, with_vehicle_scenarios
from .windows_table import WINDOWS_COLUMNS, compute_windows, windows_frame

__all__ = [
    "Action",
    "FleetPlan",
    "plan_fleet",
    "ACTIONS",
    "action_kind",
    "urgency_order",
    "frequency_belief",
    "windows_frame",
    "compute_windows",
    "WINDOWS_COLUMNS",
]


@dataclass(frozen=True, kw_only=True, eq=False)
class FleetPlan:
    """The outcome of :func:`plan_fleet`: DataFrames a planner script can filter and write.

    ``plan``: one row per wheelset; ``actions``: the :class:`Action` of each (indexed as ``plan``);
    ``risk``: one per wheelset and level; ``windows``: the risk
    windows of every level; ``trainsets``: one row per trainset; ``value``: the plan's policy against
    a window-blind routine over the remaining life. ``evaluations`` holds the model per level.

    Frozen and built by keyword: :func:`plan_fleet` computes every part first, and a changed plan is a
    new one (:func:`dataclasses.replace`).
    """

    fleet: Fleet
    risk: pd.DataFrame
    plan: pd.DataFrame
    windows: pd.DataFrame
    curves: list[GrowthCurve]
    frequency_hz: dict[float, float]
    frequency_source: str
    band: HopfBand | None
    wear_law: str = DEFAULT_WEAR_LAW
    growth_source: str = ""
    trainsets: pd.DataFrame = field(default_factory=pd.DataFrame)
    value: pd.DataFrame = field(default_factory=pd.DataFrame)
    belief: FrequencyBelief | None = None
    evaluations: dict[float, LevelEvaluation] = field(default_factory=dict, repr=False)
    notes: tuple[str, ...] = ()
    turnings: pd.DataFrame = field(default_factory=pd.DataFrame)
    visits: pd.DataFrame = field(default_factory=pd.DataFrame)
    actions: pd.Series = field(default_factory=lambda: pd.Series(dtype=object))

    def attention(self, n: int = 10) -> pd.DataFrame:
        """The wheelsets that need action first (replace, unscheduled, deeper turning, level; soonest first)."""
        ordered = self.plan.iloc[self.urgency_order()]
        return ordered[ordered["recommended_action"] != Action.KEEP].head(n)

    def urgency_order(self) -> np.ndarray:
        """Row positions of :attr:`plan`, most urgent first (:func:`urgency_order`, on the planner's
        own action kinds)."""
        return urgency_order(self.plan, self.actions if len(self.actions) == len(self.plan) else None)

    def to_frame(self) -> pd.DataFrame:
        """The plan: one row per wheelset (:attr:`plan`)."""
        return self.plan

    def work_list(self) -> pd.DataFrame:
        """The depot's work: wheelsets to replace, to turn off the schedule, or to turn deeper than routine,
        soonest first (a speed-level change is the operator's, not the depot's)."""
        ordered = self.plan.iloc[self.urgency_order()]
        return ordered[~ordered["recommended_action"].isin([Action.KEEP.value, Action.LEVEL.value])]

    def action_counts(self) -> dict[str, int]:
        """How many wheelsets get each action (every action listed, zero included)."""
        return {a.value: int((self.actions == a).sum()) for a in Action}


def urgency_order(plan: pd.DataFrame, actions: pd.Series | None = None) -> np.ndarray:
    """Row positions of ``plan`` in the order a planner works through them: first the wheelsets at or
    below the limit and those in a high-risk window now that need action, then the lathe visits'
    wheelsets by the date of their visit, then the rest by the date of their action
    (``action_km``: never infinite; a wheelset with no next turning is due now), then by action and
    wheelset id. The wheelsets needing action come first (:meth:`FleetPlan.attention`).

    ``actions``: each row's :class:`Action` as the planner decided it (:attr:`FleetPlan.actions`,
    :meth:`FleetPlan.urgency_order`); without it, the kind is read back from the action text
    (:func:`action_kind`), for a table read from ``plan.csv``."""
    kind = plan["recommended_action"].map(action_kind) if actions is None else pd.Series(actions, dtype=object)
    key = kind.map({a: i for i, a in enumerate(Action)}).to_numpy()  # a member equals its text
    acting = (kind != Action.KEEP).to_numpy()
    soon = np.nan_to_num(plan["action_km"].to_numpy(dtype=float), nan=0.0)
    replace_now = (kind == Action.REPLACE).to_numpy() & (soon <= 0)
    now = replace_now | (acting & (plan["current_risk"] == "high").to_numpy())
    at_visit = plan["visit"].notna().to_numpy()
    group = np.where(now, 0, np.where(at_visit, 1, np.where(acting, 2, 3)))
    ids = plan["wheelset_id"].astype(str).to_numpy()
    return np.lexsort((ids, key, soon, group))


# --- the fixed frequency --------------------------------------------------------------------------


def frequency_belief(fleet: Fleet, model_hz: float, fitted: tuple[float, float, str] | None = None) -> FrequencyBelief:
    """What the plan assumes about f2: fitted (value, sd, source), the fleet file's measured value, or
    the model's with the stated model uncertainty (:meth:`FrequencyBelief.from_inputs`)."""
    if fitted is not None:
        value, sd, source = fitted
        return FrequencyBelief(value, sd, source)
    return FrequencyBelief.from_inputs(fleet.frequency.value_hz, fleet.frequency.sd_hz, model_hz)


# --- the plan ------------------------------------------------------------------------------------


#: The young generation's threshold of Python's cyclic collector while a plan runs (default 700
#: allocations): a plan allocates millions of small objects (a turning event each, the reason texts)
#: that live until it ends, and the collector's passes over them cost about a tenth of a plan's CPU
#: time at 10,000 wheelsets. Garbage is still collected, less often; the results are the same.
_PLAN_GC_THRESHOLD = 50_000

_F = TypeVar("_F", bound=Callable[..., Any])


@contextmanager
def _fewer_collections() -> Iterator[None]:
    before = gc.get_threshold()
    gc.set_threshold(max(before[0], _PLAN_GC_THRESHOLD), *before[1:])
    try:
        yield
    finally:
        gc.set_threshold(*before)


def _with_fewer_collections(func: _F) -> _F:
    """``func`` run under :func:`_fewer_collections`."""

    @functools.wraps(func)
    def run(*args: Any, **kwargs: Any) -> Any:
        with _fewer_collections():
            return func(*args, **kwargs)

    return run  # type: ignore[return-value]


@_with_fewer_collections
def plan_fleet(
    fleet: Fleet,
    *,
    settings: GrowthSettings | None = None,
    workers: int | None = None,
    progress: Callable[[int, int], None] | None = None,
    fitted_frequency: tuple[float, float, str] | None = None,
    value: bool = True,
) -> FleetPlan:
    """Risk, windows, trainset levels, turning decisions and the plan's value for ``fleet``.

    The decision logic is in the module docstring (and the README, "How the plan decides").

    Parameters
    ----------
    fleet : Fleet
        From :func:`~wheelmaint.fleet.loader.load_fleet`.
    settings : GrowthSettings, optional
        How growth is measured where the atlas lacks a curve; default: the package's settings
        under the fleet's wear law.
    workers : int, optional
        Worker processes for growth measurements (default: all cores).
    progress : callable, optional
        ``progress(done, total)`` while growth points are measured.
    fitted_frequency : (float, float, str), optional
        f2 value [Hz], its sd [Hz] and where it comes from; overrides the fleet file's f2 (the
        fit of a roundness campaign).
    value : bool
        Run the comparison with a window-blind routine over the remaining life (``.value``).

    Returns
    -------
    FleetPlan
        ``.plan`` (one row per wheelset), ``.risk`` (wheelset x level), ``.trainsets``,
        ``.windows``, ``.value`` (pandas DataFrames, units in the column names), ``.notes``.
    """
    settings = GrowthSettings(wear_law=fleet.wear_law) if settings is None else settings
    laws = _scenario_weights(fleet, settings.wear_law)
    curve_sets = _curve_sets(fleet, laws, settings, workers, progress)
    laws, curve_sets = with_vehicle_scenarios(fleet, laws, curve_sets, settings, workers, progress)  # issue 26.4
    main = curve_sets[settings.wear_law]
    belief = _belief(fleet, main, fitted_frequency, settings.wear_law, workers)
    measured = _measured_polygons(fleet)
    evaluations = _evaluate_levels(fleet, curve_sets, laws, belief, _grid(fleet))
    due_now = np.where(_measured_flags(fleet.wheelsets, measured), fleet.turning.unscheduled_window_km, np.inf)
    context = _Context(fleet, evaluations, belief, _turning_cycle(fleet, due_now))
    per_level = {lv: _level_paths(context, lv) for lv in fleet.speed_levels_kmh}
    risk = vehicle_share_columns(fleet, _risk_table(context, per_level, settings.wear_law), per_level)
    chosen, trainsets = choose_levels(fleet, context.cycle.routine, per_level)
    chosen, trainsets, roster = route_demand(fleet, per_level, chosen, trainsets)  # issue 25 (demand.py)
    plan, actions, turnings, visits = _plan_table(context, per_level, chosen, measured)
    band = cached_hopf_band(fleet.vehicle)  # the model's, cached: no numba on a plan from an atlas
    notes = _notes(context, per_level, band, measured, roster, curve_sets, laws)
    notes += vehicle_note(fleet, risk, plan, curve_sets)  # issue 26, item 4 (vehicle_scenarios.py)
    result = FleetPlan(
        fleet=fleet,
        risk=risk,
        plan=plan,
        actions=actions,
        windows=_fleet_windows(fleet, evaluations, settings.wear_law, belief),
        curves=main.curves,
        frequency_hz={lv: e.nominal_hz for lv, e in evaluations.items()},
        frequency_source=belief.source,
        band=band,
        wear_law=settings.wear_law,
        growth_source=main.note,
        trainsets=trainset_table(plan, actions, risk, fleet, evaluations, trainsets),
        belief=belief,
        evaluations=evaluations,
        notes=tuple(notes),
        turnings=turnings,
        visits=visits,
    )
    if value:
        from .value import value_comparison

        # the comparison reads the plan itself: a second, complete plan rather than one changed in place
        result = replace(result, value=value_comparison(result, context.cycle.due_now_km))
    return result


def _notes(context: _Context, per_level, band: HopfBand | None, measured, roster, curve_sets, laws) -> list[str]:
    """The plan's notes: the model's, the measured polygons', the roster changes of route demand, and
    the campaign note where f2 is the model's, uncertain."""
    fleet, belief = context.fleet, context.belief
    notes = plan_notes(fleet, belief, context.evaluations, band) + (measured.notes if measured is not None else [])
    notes += [f"Route demand, roster change: {line}" for line in roster]
    if belief.value_hz is None and belief.sd_hz > 0:
        notes.append(_campaign_note(context, per_level, curve_sets, laws))
    return notes


def _belief(
    fleet: Fleet, main: CurveSet, fitted: tuple[float, float, str] | None, wear_law: str, workers: int | None
) -> FrequencyBelief:
    """f2 as the plan assumes it: fitted (given, or from the campaign the fleet file names), measured,
    or the model's (the mean over the levels) with its uncertainty."""
    model_hz = float(np.mean([main.at(lv)[0].model_frequency_hz for lv in fleet.speed_levels_kmh]))
    if fitted is None and fleet.frequency.from_csv is not None:
        fitted = _fit_from_campaign(fleet, wear_law, workers)
    return frequency_belief(fleet, model_hz, fitted)


def _grid(fleet: Fleet) -> np.ndarray:
    """The diameter grid [mm] of the plan: the wheel life, widened to every wheelset's diameter."""
    d = fleet.wheelsets["diameter_mm"].to_numpy(dtype=float)
    return planning_grid(min(fleet.limit_diameter_mm, float(d.min())), max(fleet.new_diameter_mm, float(d.max())))


def _curve_sets(
    fleet: Fleet,
    laws: dict[ScenarioKey, float],
    settings: GrowthSettings,
    workers: int | None,
    progress: Callable[[int, int], None] | None,
) -> dict[ScenarioKey, CurveSet]:
    """The growth curves of every scenario (wear law, reading of the lateral modal mass) at the fleet's
    levels (:func:`~wheelmaint.atlas.store.curves_for`)."""
    levels = list(fleet.speed_levels_kmh)
    curve_sets: dict[ScenarioKey, CurveSet] = {}
    for key in laws:
        law, reading = scenario_parts(key)
        curve_sets[key] = curves_for(
            fleet.lateral_readings[reading] if reading else fleet.vehicle,
            levels,
            wear_law=law,
            # a weighed reading answers from its own shipped atlas (or is measured, as the fleet's "atlas: none")
            atlas=fleet.atlas if not reading or fleet.atlas is None else "shipped",
            settings=replace(settings, wear_law=law),
            reference_diameter_m=mid_life_diameter_mm(fleet.new_diameter_mm, fleet.limit_diameter_mm) / 1e3,
            workers=workers,
            progress=progress,
        )
    return curve_sets


def _fleet_windows(
    fleet: Fleet, evaluations: dict[float, LevelEvaluation], wear_law: str, belief: FrequencyBelief
) -> pd.DataFrame:
    """windows.csv of the plan (:func:`~wheelmaint.planning.windows_table.windows_frame`)."""
    return windows_frame(
        evaluations,
        new_diameter_mm=fleet.new_diameter_mm,
        limit_diameter_mm=fleet.limit_diameter_mm,
        radial_wear_mm_per_10k_km=fleet.radius_loss_mm_per_10k_km,
        thresholds=fleet.risk,
        profiles={lv: fleet.profile_for(lv) for lv in fleet.speed_levels_kmh},
        wear_law=wear_law,
        belief=belief,
    )


def _law_weights(fleet: Fleet, main: str) -> dict[str, float]:
    weights = fleet.risk.wear_law_weights
    if not weights:
        return {main: 1.0}
    ordered = {main: weights.get(main, 0.0)} | {law: w for law, w in weights.items() if law != main}
    return {law: w for law, w in ordered.items() if w > 0} or {main: 1.0}


def _scenario_weights(fleet: Fleet, main: str) -> dict[ScenarioKey, float]:
    """The wear-law weights times the weights of the readings of the lateral modal mass
    (``risk.lateral_reading_weights``): the fleet's own vehicle keyed by the law alone, first."""
    laws = _law_weights(fleet, main)
    readings = fleet.risk.lateral_reading_weights
    if not readings:
        return {law: w for law, w in laws.items()}
    own = fleet.vehicle.name
    share = {own: readings[own]} | {r: w for r, w in readings.items() if r != own and w > 0}
    return {
        law if reading == own else (law, reading): lw * rw for law, lw in laws.items() for reading, rw in share.items()
    }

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

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field, replace

import numpy as np
import pandas as pd

from ..analysis.stability import HopfBand, hopf_band
from ..atlas.store import CurveSet, curves_for
from ..fleet.defaults import CAMPAIGN_SD_HZ, RiskThresholds, mid_life_diameter_mm
from ..fleet.loader import Fleet, structure_label
from ..fleet.speed import SpeedProfile
from ..laws.wear import DEFAULT_WEAR_LAW
from ..model.kinematics import order_ratio, rotation_frequency_hz
from ..units import kmh_to_ms
from ..wear.curves import GrowthCurve
from ..wear.growth import GrowthSettings
from .actions import ACTIONS, Action, action_kind
from .demand import route_demand
from .evaluation import (
    FrequencyBelief,
    LevelEvaluation,
    ScenarioKey,
    evaluate_level,
    planning_grid,
    scenario_parts,
    weighted_quantiles,
)
from .levels import choose_levels, trainset_table
from .path import EVENT_KINDS, PathRules, WheelPaths, checked_paths
from .policy import level_policy
from .reasons import (
    EXTRA_CUT_MM,
    campaign_note,
    plan_notes,
    unknown_wheelsets_note,
    wheelset_reasons,
)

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
        ordered = self.plan.iloc[urgency_order(self.plan)]
        return ordered[ordered["recommended_action"] != Action.KEEP].head(n)

    def to_frame(self) -> pd.DataFrame:
        """The plan: one row per wheelset (:attr:`plan`)."""
        return self.plan

    def work_list(self) -> pd.DataFrame:
        """The depot's work: wheelsets to replace, to turn off the schedule, or to turn deeper than routine,
        soonest first (a speed-level change is the operator's, not the depot's)."""
        ordered = self.plan.iloc[urgency_order(self.plan)]
        return ordered[~ordered["recommended_action"].isin([Action.KEEP.value, Action.LEVEL.value])]

    def action_counts(self) -> dict[str, int]:
        """How many wheelsets get each action (every action listed, zero included)."""
        return {a.value: int((self.actions == a).sum()) for a in Action}


def urgency_order(plan: pd.DataFrame) -> np.ndarray:
    """Row positions of ``plan`` in the order a planner works through them: first the wheelsets at or
    below the limit and those in a high-risk window now that need action, then the lathe visits'
    wheelsets by the date of their visit, then the rest by the date of their action
    (``action_km``: never infinite; a wheelset with no next turning is due now), then by action and
    wheelset id. The wheelsets needing action come first (:meth:`FleetPlan.attention`)."""
    rank = {a: i for i, a in enumerate(ACTIONS)}
    kind = plan["recommended_action"].map(action_kind)
    key = kind.map(rank).to_numpy()
    acting = (kind != "keep").to_numpy()
    soon = np.nan_to_num(plan["action_km"].to_numpy(dtype=float), nan=0.0)
    replace_now = (kind == "replace").to_numpy() & (soon <= 0)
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
    vehicle = fleet.vehicle
    settings = GrowthSettings(wear_law=fleet.wear_law) if settings is None else settings
    laws = _scenario_weights(fleet, settings.wear_law)
    levels = list(fleet.speed_levels_kmh)
    curve_sets: dict[ScenarioKey, CurveSet] = {}
    for key in laws:
        law, reading = scenario_parts(key)
        curve_sets[key] = curves_for(
            fleet.lateral_readings[reading] if reading else vehicle,
            levels,
            wear_law=law,
            # a weighed reading answers from its own shipped atlas (or is measured, as the fleet's "atlas: none")
            atlas=fleet.atlas if not reading or fleet.atlas is None else "shipped",
            settings=replace(settings, wear_law=law),
            reference_diameter_m=mid_life_diameter_mm(fleet.new_diameter_mm, fleet.limit_diameter_mm) / 1e3,
            workers=workers,
            progress=progress,
        )
    main = curve_sets[settings.wear_law]
    model_hz = float(np.mean([main.at(lv)[0].model_frequency_hz for lv in levels]))
    if fitted_frequency is None and fleet.frequency.from_csv is not None:
        fitted_frequency = _fit_from_campaign(fleet, settings.wear_law, workers)
    belief = frequency_belief(fleet, model_hz, fitted_frequency)
    measured = _measured_polygons(fleet)
    d = fleet.wheelsets["diameter_mm"].to_numpy(dtype=float)
    grid = planning_grid(min(fleet.limit_diameter_mm, float(d.min())), max(fleet.new_diameter_mm, float(d.max())))
    evaluations = {
        lv: evaluate_level(
            vehicle,
            lv,
            {law: cs.at(lv) for law, cs in curve_sets.items()},
            laws,
            belief,
            fleet.profile_for(lv),
            fleet.risk,
            grid,
        )
        for lv in levels
    }
    polygon = _measured_flags(fleet.wheelsets, measured)
    due_now = np.where(polygon, fleet.turning.unscheduled_window_km, np.inf)
    context = _Context(fleet, evaluations, belief, _turning_cycle(fleet, due_now))
    per_level = {lv: _level_paths(context, lv) for lv in levels}
    risk = _risk_table(context, per_level, settings.wear_law)
    chosen, trainsets = choose_levels(fleet, context.cycle.routine, per_level)
    chosen, trainsets, roster = route_demand(fleet, per_level, chosen, trainsets)  # issue 25 (demand.py)
    plan, actions, turnings, visits = _plan_table(context, per_level, chosen, measured)
    windows = windows_frame(
        evaluations,
        new_diameter_mm=fleet.new_diameter_mm,
        limit_diameter_mm=fleet.limit_diameter_mm,
        radial_wear_mm_per_10k_km=fleet.radius_loss_mm_per_10k_km,
        thresholds=fleet.risk,
        profiles={lv: fleet.profile_for(lv) for lv in levels},
        wear_law=settings.wear_law,
        belief=belief,
    )
    band = hopf_band(vehicle)
    notes = plan_notes(fleet, belief, evaluations, band) + (measured.notes if measured is not None else [])
    notes += [f"Route demand, roster change: {line}" for line in roster]
    if belief.value_hz is None and belief.sd_hz > 0:
        notes.append(_campaign_note(context, per_level, curve_sets, laws))
    result = FleetPlan(
        fleet=fleet,
        risk=risk,
        plan=plan,
        actions=actions,
        windows=windows,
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


def _fit_from_campaign(fleet: Fleet, wear_law: str, workers: int | None) -> tuple[float, float, str]:
    """fixed_frequency_from: fit f2 to the roundness campaign the fleet file names."""
    from ..calibration.fitting import fit_frequency
    from ..calibration.runout import read_campaign

    path = fleet.frequency.from_csv
    assert path is not None
    campaign = read_campaign(path, dialect=fleet.csv_dialect)  # order columns or the device's runout export
    fit = fit_frequency(
        campaign,
        fleet.vehicle,
        wear_law=wear_law,
        atlas=fleet.atlas,
        profile={lv: fleet.profile_for(lv) for lv in fleet.speed_levels_kmh},
        radius_loss_mm_per_10k_km=fleet.radius_loss_mm_per_10k_km,
        compare_laws=False,
        workers=workers,
    )
    source = (
        f"fitted from {path.name}: {fit.value_hz:.2f} Hz, 90 % interval {fit.low_hz:.2f}-{fit.high_hz:.2f} Hz, "
        f"sd {fit.sd_hz:.2f} Hz"
    )
    return fit.value_hz, fit.sd_hz, source


@dataclass(frozen=True, eq=False)
class _Measured:
    """The latest measurement of each fleet wheelset that has one, and what it shows."""

    frame: pd.DataFrame  # index: wheelset id; measured_on, measured_diameter_mm, measured_peak_order, measured_peak_db
    threshold_db: float
    notes: list[str]


#: Polygon orders a measurement is checked at: from 4 up (1 is the eccentricity, 2 the ovality, 3 the
#: initial polygon of a freshly turned wheel).
_MEASURED_MIN_ORDER = 4


def _measured_polygons(fleet: Fleet) -> _Measured | None:
    if fleet.measurements_csv is None:
        return None
    from ..calibration.measurements import read_measurements, wheelsets_not_in_fleet

    campaign = read_measurements(fleet.measurements_csv, dialect=fleet.csv_dialect)
    frame = campaign.frame.copy()
    amplitudes = campaign.amplitudes_db[:, _MEASURED_MIN_ORDER - 1 :]
    frame["measured_peak_order"] = np.argmax(amplitudes, axis=1) + _MEASURED_MIN_ORDER
    frame["measured_peak_db"] = amplitudes.max(axis=1)
    frame["_order"] = np.arange(len(frame))
    frame = frame.sort_values(["measured_on", "_order"], na_position="first").groupby("wheelset_id").tail(1)
    frame = frame.rename(columns={"diameter_mm": "measured_diameter_mm"}).set_index("wheelset_id")
    unknown = wheelsets_not_in_fleet(campaign, fleet)
    notes = []
    if unknown:
        notes.append(unknown_wheelsets_note(fleet.measurements_csv.name, unknown))
    columns = ["measured_on", "measured_diameter_mm", "measured_peak_order", "measured_peak_db"]
    return _Measured(frame[columns], fleet.risk.measured_polygon_db, notes)


def _campaign_note(context: _Context, per_level, curve_sets, laws) -> str:
    """How much a roundness campaign would sharpen the plan: re-planned with f2 known to CAMPAIGN_SD_HZ."""
    fleet = context.fleet
    q = fleet.risk.high_probability
    now = sum(int((np.nan_to_num(p.p_high) >= q - 1e-12).sum()) for p in per_level.values())
    sharp = FrequencyBelief(None, CAMPAIGN_SD_HZ, f"model, sd {CAMPAIGN_SD_HZ:g} Hz")
    grid = next(iter(context.evaluations.values())).grid_mm
    evaluations = {
        lv: evaluate_level(
            fleet.vehicle,
            lv,
            {law: cs.at(lv) for law, cs in curve_sets.items()},
            laws,
            sharp,
            fleet.profile_for(lv),
            fleet.risk,
            grid,
        )
        for lv in fleet.speed_levels_kmh
    }
    sharper = _Context(fleet, evaluations, sharp, context.cycle)  # the same cycle: it does not depend on f2
    then = sum(int((np.nan_to_num(_level_paths(sharper, lv).p_high) >= q - 1e-12).sum()) for lv in evaluations)
    return campaign_note(now, then, q, CAMPAIGN_SD_HZ)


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


def _turning_cycle(fleet: Fleet, due_now_km: np.ndarray | None = None) -> _Cycle:
    d = fleet.wheelsets["diameter_mm"].to_numpy(dtype=float)
    next_km = _next_turning_km(fleet)
    pre = d - next_km * fleet.diameter_drop_per_km()
    at_limit = d <= fleet.limit_diameter_mm
    rules = PathRules.from_fleet(fleet)
    due = np.full(d.shape, np.inf) if due_now_km is None else due_now_km
    routine = _paths(fleet, next_km, np.empty((0, 2)), rules, np.full(d.shape, np.inf))
    return _Cycle(next_km, pre, at_limit, rules, due, routine)


def _paths(
    fleet: Fleet, next_km: np.ndarray, high: np.ndarray, rules: PathRules, due_now_km: np.ndarray, forbidden=None
) -> WheelPaths:
    """Every wheelset's path (:func:`~wheelmaint.planning.path.checked_paths`)."""
    ws = fleet.wheelsets
    d = ws["diameter_mm"].to_numpy(dtype=float)
    labels = ws["trainset"].to_numpy(), ws["bogie"].to_numpy(), ws["car"].to_numpy()
    return checked_paths(d, *labels, next_km, high, rules, due_now_km=due_now_km, forbidden_mm=forbidden)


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


def _level_paths(context: _Context, level: float) -> _LevelPaths:
    fleet, evaluation, cycle = context.fleet, context.evaluations[level], context.cycle
    d = fleet.wheelsets["diameter_mm"].to_numpy(dtype=float)
    high = evaluation.high_intervals()
    turning = level_policy(fleet, evaluation)  # the fleet's policy: rule, optimal or routine (policy.py)
    paths = _paths(fleet, cycle.next_km, turning.visit_high_mm, cycle.rules, cycle.due_now_km, turning.forbidden_mm)
    efolds = evaluation.path_efolds(paths.segments)
    radial_mm = fleet.horizon_km * context.diameter_drop_per_km / 2.0
    weights = evaluation.weights
    p_high = weights @ (efolds >= fleet.risk.high_efolds_per_mm * radial_mm)
    p_growth = weights @ (efolds > fleet.risk.medium_efolds_per_mm * radial_mm)
    expected = weights @ efolds
    low90, high90 = weighted_quantiles(efolds, weights, (0.05, 0.95))
    extra = _cuts(paths, d.size) - _cuts(cycle.routine, d.size)
    p_high = np.where(cycle.at_limit, np.nan, p_high)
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
    out = np.zeros(n)
    for e in paths.events:
        if e.kind != "replace":
            out[e.row] += e.cut_mm
    return out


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


# --- risk ----------------------------------------------------------------------------------------


def _risk_table(context: _Context, per_level: dict[float, _LevelPaths], wear_law: str) -> pd.DataFrame:
    fleet = context.fleet
    ws = fleet.wheelsets
    d = ws["diameter_mm"].to_numpy(dtype=float)
    rate = fleet.radius_loss_mm_per_10k_km
    frames = []
    for level, paths in per_level.items():
        evaluation = paths.evaluation
        v = kmh_to_ms(level)
        n = np.asarray(order_ratio(fleet.vehicle, v, d / 1e3, evaluation.nominal_hz))
        nearest = np.rint(n)
        growth, family, worst_order = evaluation.nominal_growth_at(d)
        grows = np.isfinite(growth)
        p_now, p_any = evaluation.probabilities_at(d)
        columns: dict[str, object] = {
            "wheelset_id": ws["id"].to_numpy(),
            "trainset": ws["trainset"].to_numpy(),
            "speed_kmh": level,
            "diameter_mm": d,
            "rotation_hz": rotation_frequency_hz(fleet.vehicle, v, d / 1e3),
            "order_ratio": n,
            "nearest_order": nearest.astype(int),
            "detuning": n - nearest,
            "in_hopf_band": evaluation.in_band,
            "worst_order": np.where(grows, worst_order, 0),
            "worst_family": np.where(grows, family, 0),
            "growth_efolds_per_mm": growth,
        }
        for k, values in evaluation.family_growth_at(d).items():
            columns[f"growth_family{k}_efolds_per_mm"] = values
        columns["growth_um_per_10k_km"] = np.where(
            grows, fleet.risk.reference_polygon_um * np.expm1(np.nan_to_num(growth) * rate), 0.0
        )
        columns["p_high_now"] = p_now
        columns["p_growth_now"] = p_any
        columns["risk"] = evaluation.risk_at(d)
        columns["p_high"] = paths.p_high
        columns["p_growth"] = paths.p_growth
        columns["efolds_over_horizon"] = paths.expected
        columns["efolds_over_horizon_p05"] = paths.low90
        columns["efolds_over_horizon_p95"] = paths.high90
        columns["wear_law"] = wear_law
        frames.append(pd.DataFrame(columns))
    out = pd.concat(frames, ignore_index=True)
    order = {lv: i for i, lv in enumerate(per_level)}
    out["_level"] = out["speed_kmh"].map(order)
    out["_row"] = np.tile(np.arange(len(ws)), len(per_level))
    return out.sort_values(["_row", "_level"]).drop(columns=["_row", "_level"]).reset_index(drop=True)


# --- the plan table ------------------------------------------------------------------------------


def _dates(fleet: Fleet, km) -> np.ndarray:
    """Dates [datetime64[ns]] at which the fleet has run ``km`` from the start date (NaT without one)."""
    km = np.asarray(km, dtype=float)
    if not (fleet.km_per_day and fleet.start_date):
        return np.full(km.shape, np.datetime64("NaT"), dtype="datetime64[ns]")
    days = np.where(np.isfinite(km), np.floor(km / fleet.km_per_day), np.nan)
    start = np.datetime64(fleet.start_date, "D")
    out = np.full(km.shape, np.datetime64("NaT"), dtype="datetime64[ns]")
    ok = np.isfinite(days)
    out[ok] = (start + days[ok].astype("timedelta64[D]")).astype("datetime64[ns]")
    return out


def _take(per_level: Mapping[float, object], level_of: np.ndarray, getter) -> np.ndarray:
    """Per wheelset, ``getter(paths)`` at its level."""
    out = None
    for lv, paths in per_level.items():
        values = np.asarray(getter(paths))
        if out is None:
            out = np.empty(values.shape, dtype=values.dtype if values.dtype != object else object)
            out[...] = values
        mask = level_of == lv
        out[mask] = values[mask]
    return out  # type: ignore[return-value]


def _path_columns(lp: _LevelPaths, fleet: Fleet, n: int) -> dict[str, np.ndarray]:
    """Each wheelset's path at one level read into plan.csv's columns (NaN where it has no such event)."""
    paths = lp.paths
    rate = fleet.diameter_drop_per_km()
    d = fleet.wheelsets["diameter_mm"].to_numpy(dtype=float)
    nan = np.full(n, np.nan)
    out = {
        key: nan.copy() for key in ("u_km", "u_from_km", "u_pre", "u_to", "u_due", "s_pre", "s_to", "r_km", "r_from_km")
    }
    out |= {"u_visit": np.full(n, -1), "r_visit": np.full(n, -1), "turnings": np.zeros(n, dtype=int)}
    out |= {key: np.full(n, "", dtype=object) for key in ("u_trigger", "s_trigger", "r_trigger", "path")}
    texts: list[list[str]] = [[] for _ in range(n)]
    for e in paths.events:
        i = e.row
        if e.kind == "replace":
            texts[i].append(f"{e.km:.0f} km replace at {e.from_mm:.2f} mm")
        else:
            texts[i].append(f"{e.km:.0f} km {e.kind} {e.from_mm:.2f}>{e.to_mm:.2f} mm")
            out["turnings"][i] += 1
    for i, e in paths.first_unscheduled.items():
        v = paths.visits[e.visit]
        out["u_km"][i], out["u_from_km"][i], out["u_pre"][i], out["u_to"][i] = e.km, v.from_km, e.from_mm, e.to_mm
        out["u_due"][i], out["u_visit"][i], out["u_trigger"][i] = e.due_km, e.visit, e.trigger
    for i, e in paths.first_scheduled.items():
        out["s_pre"][i], out["s_to"][i], out["s_trigger"][i] = e.from_mm, e.to_mm, e.trigger
    for i, e in paths.replacement.items():
        out["r_km"][i], out["r_trigger"][i], out["r_visit"][i] = e.km, e.trigger, e.visit
        out["r_from_km"][i] = paths.visits[e.visit].from_km if e.visit >= 0 else e.km
    # the diameter at the next scheduled turning, as the path has it (after an unscheduled turning)
    next_km = lp.next_turning_km
    base_mm = np.where(np.isfinite(out["u_to"]) & (out["u_km"] <= next_km), out["u_to"], d)
    base_km = np.where(np.isfinite(out["u_to"]) & (out["u_km"] <= next_km), out["u_km"], 0.0)
    reach = base_mm - (next_km - base_km) * rate
    gone_before = np.isfinite(out["r_km"]) & (out["r_km"] < next_km)
    out["s_pre"] = np.where(np.isfinite(out["s_pre"]), out["s_pre"], np.where(gone_before, np.nan, reach))
    out["path"] = np.array(["; ".join(t) for t in texts], dtype=object)
    out["end_mm"] = np.where(np.isnan(paths.replaced_km), paths.end_mm, np.nan)
    return out


def _plan_table(
    context: _Context, per_level: dict[float, _LevelPaths], level_of: np.ndarray, measured: _Measured | None = None
) -> tuple[pd.DataFrame, pd.Series, pd.DataFrame, pd.DataFrame]:
    """plan.csv (one row per wheelset), the :class:`Action` of each wheelset (indexed as plan.csv),
    turnings.csv and visits.csv, all read from the paths at each trainset's chosen level."""
    fleet = context.fleet
    ws = fleet.wheelsets
    n = len(ws)
    d = ws["diameter_mm"].to_numpy(dtype=float)
    current = ws["speed_kmh"].to_numpy(dtype=float)
    turnings, visits, number = _chosen_events(fleet, per_level, level_of)

    def at(getter):
        return _take(per_level, level_of, getter)

    cols = {lv: _path_columns(lp, fleet, n) for lv, lp in per_level.items()}
    c = {key: _take(cols, level_of, lambda x, key=key: x[key]) for key in next(iter(cols.values()))}
    visit_no = {
        key: np.array([number.get((lv, int(v)), -1) for lv, v in zip(level_of, c[key], strict=True)])
        for key in ("u_visit", "r_visit")
    }
    next_km = context.cycle.next_km
    p_high = at(lambda p: p.p_high)
    p_growth = at(lambda p: p.p_growth)
    expected = at(lambda p: p.expected)
    extra = at(lambda p: p.extra_cut_mm)
    peak = at(lambda p: p.trigger_p_high)
    risk_now = _take(per_level, current, lambda p: p.evaluation.risk_at(d))
    risk_then = at(lambda p: p.evaluation.risk_at(d))
    growth_now = np.full(d.shape, np.nan)
    family_now = np.zeros(d.shape, dtype=int)
    order_now = np.zeros(d.shape, dtype=int)
    p_now = np.full(d.shape, np.nan)
    p_any_now = np.full(d.shape, np.nan)
    for lv, paths in per_level.items():
        g, k, m = paths.evaluation.nominal_growth_at(d)
        ph, pg = paths.evaluation.probabilities_at(d)
        mask = current == lv
        growth_now[mask], family_now[mask], order_now[mask] = g[mask], k[mask], m[mask]
        p_now[mask], p_any_now[mask] = ph[mask], pg[mask]
    replaced = np.isfinite(c["r_km"])
    unscheduled = np.isfinite(c["u_km"])
    replace_first = replaced & (~unscheduled | (c["r_km"] <= np.nan_to_num(c["u_km"], nan=np.inf)))
    cut_next = c["s_pre"] - c["s_to"]
    # deeper than the window-blind routine (which matches bogies and cars too) would turn it
    deeper = np.isfinite(cut_next) & (extra > EXTRA_CUT_MM)
    changed = level_of != current
    # the first that applies, in the order of Action
    kind = np.array(list(Action), dtype=object)[
        np.select([replace_first, unscheduled, deeper, changed], [0, 1, 2, 3], default=4)
    ]
    action = np.array([k.text(t) for k, t in zip(kind, c["s_to"], strict=True)], dtype=object)
    next_high = _next_high_windows(per_level, level_of, d)
    km_to_window = np.where(np.isfinite(next_high["to"]), context.km_for_drop(d - next_high["to"]), np.nan)
    frame = pd.DataFrame(
        {
            "wheelset_id": ws["id"].to_numpy(),
            "trainset": ws["trainset"].to_numpy(),
            "car": [structure_label(key) for key in ws["car"]],  # keys are tuples; text only in outputs
            "bogie": [structure_label(key) for key in ws["bogie"]],
            "diameter_mm": d,
            "km_since_reprofile": ws["km_since_reprofile"].to_numpy(dtype=float),
            "current_speed_kmh": current,
            "current_risk": risk_now,
            "current_growth_efolds_per_mm": growth_now,
            "current_p_high": p_now,
            "current_p_growth": p_any_now,
            "worst_order": np.where(np.isfinite(growth_now), order_now, 0),
            "worst_family": np.where(np.isfinite(growth_now), family_now, 0),
            "recommended_speed_kmh": np.where(replace_first, np.nan, level_of),
            "risk_at_recommended": np.where(replace_first, "", risk_then),
            "p_high": p_high,
            "p_growth": p_growth,
            "efolds_over_horizon": expected,
            "recommended_action": action,
            "action_km": _action_km(kind, c, next_km),
            "action_date": _dates(fleet, _action_km(kind, c, next_km)),
            "visit": np.where(replace_first, visit_no["r_visit"], visit_no["u_visit"]) + 1,
            "unscheduled_from_km": c["u_from_km"],
            "unscheduled_to_km": c["u_km"],
            "unscheduled_from_date": _dates(fleet, c["u_from_km"]),
            "unscheduled_to_date": _dates(fleet, c["u_km"]),
            "unscheduled_due_km": c["u_due"],
            "diameter_at_unscheduled_mm": c["u_pre"],
            "unscheduled_turn_to_diameter_mm": c["u_to"],
            "unscheduled_cut_mm": c["u_pre"] - c["u_to"],
            "unscheduled_trigger": c["u_trigger"],
            "peak_p_high_before_turning": np.where(c["u_trigger"] == "window", peak, np.nan),
            "next_turning_km": next_km,
            "next_turning_date": _dates(fleet, next_km),
            "diameter_at_next_turning_mm": c["s_pre"],
            "turn_to_diameter_mm": c["s_to"],
            "cut_mm": cut_next,
            "scheduled_trigger": c["s_trigger"],
            "extra_cut_mm": extra,
            "replace_from_km": c["r_from_km"],
            "replace_km": c["r_km"],
            "replace_date": _dates(fleet, c["r_km"]),
            "replace_trigger": c["r_trigger"],
            "turnings_over_horizon": c["turnings"],
            "diameter_at_horizon_mm": c["end_mm"],
            "diameter_wear_mm_per_10k_km": np.full(n, fleet.diameter_drop_per_km() * 1e4),
            "horizon_km": np.full(n, fleet.horizon_km),
            "path": c["path"],
            "next_window_order": next_high["order"],
            "next_window_family": next_high["family"],
            "next_window_from_mm": next_high["from"],
            "next_window_to_mm": next_high["to"],
            "km_to_next_window": km_to_window,
            "date_of_next_window": _dates(fleet, km_to_window),
        }
    )
    frame["visit"] = frame["visit"].where(frame["visit"] > 0)
    if measured is not None:
        frame = _with_measurements(frame, per_level, current, measured, _measured_flags(ws, measured))
    frame["reason"] = wheelset_reasons(
        frame,
        fleet=fleet,
        evaluations=context.evaluations,
        belief=context.belief,
        level_of=level_of,
        entered_window=_entered_windows(per_level, level_of, c["u_trigger"], c["u_km"]),
        replace_from_date=_dates(fleet, c["r_from_km"]),
    )
    for column in fleet.extra_columns:
        frame[column] = ws[column].to_numpy()
    return frame, pd.Series(kind, index=frame.index, name="action", dtype=object), turnings, visits


def _entered_windows(
    per_level: dict[float, _LevelPaths], level_of: np.ndarray, trigger: np.ndarray, unscheduled_km: np.ndarray
) -> list[tuple[float, float] | None]:
    """Per wheelset, the high-risk window [mm] whose entry triggers its unscheduled turning (None: another
    trigger, or no unscheduled turning)."""
    out: list[tuple[float, float] | None] = []
    for row, (lv, why, km) in enumerate(zip(level_of, trigger, unscheduled_km, strict=True)):
        if why == "window" and np.isfinite(km):
            lp = per_level[lv]
            lo, hi = lp.high[int(lp.paths.unturned_window[row])]
            out.append((float(lo), float(hi)))
        else:
            out.append(None)
    return out


def _action_km(kind: np.ndarray, c: dict, next_km: np.ndarray) -> np.ndarray:
    """Km from now by which each wheelset's action (:class:`Action`) is due: the end of its visit's range,
    or its next scheduled turning (0: now)."""
    km = np.where(kind == Action.REPLACE, c["r_km"], np.where(kind == Action.UNSCHEDULED, c["u_km"], next_km))
    return np.nan_to_num(np.asarray(km, dtype=float), nan=0.0)


def _chosen_events(fleet: Fleet, per_level, level_of) -> tuple[pd.DataFrame, pd.DataFrame, dict]:
    """turnings.csv and visits.csv at each trainset's chosen level, and the visits' numbers
    ((level, index at that level) -> number in visits.csv)."""
    ws = fleet.wheelsets
    ids, names = ws["id"].to_numpy(), ws["trainset"].to_numpy()
    chosen_of = dict(zip(names, level_of, strict=True))
    frames, visit_rows = [], []
    for lv, lp in per_level.items():
        table = lp.paths.frame(ids, names)
        keep = table["trainset"].map(chosen_of).to_numpy() == lv
        frames.append(table.assign(_visit=table["visit"] - 1, _level=lv)[keep])
        for i, v in enumerate(lp.paths.visits):
            if chosen_of.get(v.trainset) == lv:
                visit_rows.append((v.to_km, str(v.trainset), lv, i, v))
    visit_rows.sort(key=lambda r: (r[0], r[1], r[3]))
    number = {(lv, i): k for k, (_, _, lv, i, _) in enumerate(visit_rows)}
    visits = pd.DataFrame(
        [
            {
                "visit": k + 1,
                "trainset": v.trainset,
                "from_km": v.from_km,
                "to_km": v.to_km,
                "from_date": None,
                "to_date": None,
                "wheelsets": len(v.rows),
                "lathe_shifts": v.shifts,
                "turned": len(v.rows) - v.replacements,
                "replaced": v.replacements,
                "total_cut_mm": v.total_cut_mm,
                "wheelset_ids": " ".join(str(ids[r]) for r in v.rows),
            }
            for k, (_, _, _, _, v) in enumerate(visit_rows)
        ],
        columns=VISITS_COLUMNS,
    )
    visits["from_date"] = _dates(fleet, visits["from_km"].to_numpy(dtype=float))
    visits["to_date"] = _dates(fleet, visits["to_km"].to_numpy(dtype=float))
    turnings = pd.concat(frames, ignore_index=True) if frames else pd.DataFrame()
    turnings["visit"] = [
        number[(lv, int(i))] + 1 if np.isfinite(i) and i >= 0 else np.nan
        for lv, i in zip(turnings["_level"], turnings["_visit"].to_numpy(dtype=float), strict=True)
    ]
    turnings = turnings.drop(columns=["_visit", "_level"])
    turnings.insert(4, "date", _dates(fleet, turnings["at_km"].to_numpy(dtype=float)))
    order = {k: i for i, k in enumerate(EVENT_KINDS)}
    turnings = turnings.assign(_k=turnings["kind"].map(order)).sort_values(
        ["at_km", "_k", "trainset", "wheelset_id"], kind="stable"
    )
    return turnings.drop(columns="_k").reset_index(drop=True), visits, number


#: The columns of visits.csv.
VISITS_COLUMNS = (
    "visit",
    "trainset",
    "from_km",
    "to_km",
    "from_date",
    "to_date",
    "wheelsets",
    "lathe_shifts",
    "turned",
    "replaced",
    "total_cut_mm",
    "wheelset_ids",
)


def _measured_flags(ws: pd.DataFrame, measured: _Measured | None) -> np.ndarray:
    """Wheelsets whose latest measurement shows a polygon at or above the threshold."""
    if measured is None:
        return np.zeros(len(ws), dtype=bool)
    peak = ws["id"].map(measured.frame["measured_peak_db"]).to_numpy(dtype=float)
    return np.nan_to_num(peak, nan=-np.inf) >= measured.threshold_db


def _with_measurements(frame, per_level, current, measured: _Measured, polygon) -> pd.DataFrame:
    """Model against measurement per wheelset: the measured peak, and the model's order there."""
    m = measured.frame.reindex(frame["wheelset_id"])
    frame = frame.copy()
    frame["measured_on"] = m["measured_on"].to_numpy()
    frame["measured_diameter_mm"] = m["measured_diameter_mm"].to_numpy(dtype=float)
    frame["measured_peak_order"] = m["measured_peak_order"].to_numpy(dtype=float)
    frame["measured_peak_db"] = m["measured_peak_db"].to_numpy(dtype=float)
    frame["measured_polygon"] = polygon
    model_order = np.full(len(frame), np.nan)
    for lv, paths in per_level.items():
        mask = (current == lv) & np.isfinite(frame["measured_diameter_mm"].to_numpy())
        if mask.any():
            g, _, orders = paths.evaluation.nominal_growth_at(frame["measured_diameter_mm"].to_numpy()[mask])
            model_order[mask] = np.where(np.isfinite(g) & (g > 0), orders, np.nan)
    frame["model_growing_order_at_measurement"] = model_order
    return frame


def _next_high_windows(per_level: dict[float, _LevelPaths], level_of: np.ndarray, d: np.ndarray) -> dict:
    """The high-risk window each wheel is in or wears into next at its level (NaN: none below it)."""
    out = {key: np.full(d.shape, np.nan) for key in ("from", "to", "order", "family")}
    for lv, paths in per_level.items():
        mask = level_of == lv
        if not mask.any():
            continue
        wins = [w for w in paths.evaluation.windows() if w.risk == "high"]
        if not wins:
            continue
        lo = np.array([w.from_mm for w in wins])
        hi = np.array([w.to_mm for w in wins])
        met = np.where(lo[None, :] < d[mask, None], np.minimum(hi[None, :], d[mask, None]), -np.inf)
        pick = np.argmax(met, axis=1)
        found = np.isfinite(met[np.arange(pick.size), pick])
        for key, values in (
            ("from", lo),
            ("to", hi),
            ("order", np.array([w.order for w in wins], dtype=float)),
            ("family", np.array([w.family for w in wins], dtype=float)),
        ):
            out[key][mask] = np.where(found, values[pick], np.nan)
    return out


# --- the windows table ---------------------------------------------------------------------------


def windows_frame(
    evaluations: dict[float, LevelEvaluation],
    *,
    new_diameter_mm: float,
    limit_diameter_mm: float,
    radial_wear_mm_per_10k_km: float,
    thresholds: RiskThresholds,
    profiles: dict[float, SpeedProfile],
    wear_law: str,
    belief: FrequencyBelief,
) -> pd.DataFrame:
    """The risk windows of every level: the runs of one risk of the plan's own evaluation, with the
    physics of their order (nominal scenario) and what they were made with. ``wheelmaint windows``
    and ``wheelmaint plan`` both write this table."""
    rows = []
    for level, evaluation in evaluations.items():
        for w in evaluation.windows():
            if w.to_mm < limit_diameter_mm - 1e-9 or w.from_mm > new_diameter_mm + 1e-9:
                continue
            gained = float(evaluation.exposure(np.array([w.to_mm]), np.array([w.from_mm]))[0])
            rows.append(
                {
                    "speed_kmh": level,
                    "family": w.family,
                    "order": w.order,
                    "centre_diameter_mm": evaluation.centre_mm(w.family, w.order),
                    "centre_sd_mm": evaluation.centre_sd_mm(w.family, w.order),
                    "window_from_mm": w.from_mm,
                    "window_to_mm": w.to_mm,
                    "window_width_mm": w.to_mm - w.from_mm,
                    "width_from_lateral_readings_mm": evaluation.width_from_readings_mm(w),
                    "risk": w.risk,
                    "peak_growth_efolds_per_mm": w.peak_growth_efolds_per_mm,
                    "peak_p_high": w.peak_p_high,
                    "peak_p_growth": w.peak_p_growth,
                    "efolds_gained_crossing": gained,
                    "km_to_wear_through": 0.5 * (w.to_mm - w.from_mm) / radial_wear_mm_per_10k_km * 1e4,
                    "wear_law": wear_law,
                    "speed_profile": profiles[level].label,
                    "fixed_frequency_hz": evaluation.nominal_hz,
                    "fixed_frequency_sd_hz": belief.sd_hz,
                    "threshold_efolds_per_mm": thresholds.medium_efolds_per_mm,
                    "high_risk_efolds_per_mm": thresholds.high_efolds_per_mm,
                    "high_probability": thresholds.high_probability,
                }
            )
    return pd.DataFrame(rows, columns=list(WINDOWS_COLUMNS))


WINDOWS_COLUMNS = (
    "speed_kmh",
    "family",
    "order",
    "centre_diameter_mm",
    "centre_sd_mm",
    "window_from_mm",
    "window_to_mm",
    "window_width_mm",
    "width_from_lateral_readings_mm",
    "risk",
    "peak_growth_efolds_per_mm",
    "peak_p_high",
    "peak_p_growth",
    "efolds_gained_crossing",
    "km_to_wear_through",
    "wear_law",
    "speed_profile",
    "fixed_frequency_hz",
    "fixed_frequency_sd_hz",
    "threshold_efolds_per_mm",
    "high_risk_efolds_per_mm",
    "high_probability",
)


def compute_windows(
    vehicle,
    speeds_kmh,
    *,
    wear_law: str = DEFAULT_WEAR_LAW,
    fixed_frequency_hz: float | None = None,
    fixed_frequency_sd_hz: float | None = None,
    profile: SpeedProfile | None = None,
    thresholds: RiskThresholds | None = None,
    new_diameter_mm: float | None = None,
    limit_diameter_mm: float | None = None,
    radial_wear_mm_per_10k_km: float | None = None,
    atlas="shipped",
    workers: int | None = None,
    progress: Callable[[int, int], None] | None = None,
) -> tuple[pd.DataFrame, list[GrowthCurve], FrequencyBelief, str]:
    """The risk windows at some speeds, exactly as a plan computes them (``wheelmaint windows``).

    Parameters
    ----------
    vehicle : VehicleParameters
    speeds_kmh : sequence of float
        Speed levels [km/h].
    wear_law : str
        "paper" (eq. 19, the default) or "energy".
    fixed_frequency_hz, fixed_frequency_sd_hz : float, optional
        A measured f2 and its sd [Hz]; without them, the model's f2 with its 1 % uncertainty.
    profile : SpeedProfile, optional
        How the speed is held (default: constant, as a fleet file's default).
    thresholds : RiskThresholds, optional
        Growth thresholds and the probability from which a diameter is in a window.
    new_diameter_mm, limit_diameter_mm, radial_wear_mm_per_10k_km : float, optional
        The wheel life [mm] and the natural tread wear [mm of radius per 10,000 km].
    atlas, workers, progress
        Where the growth curves come from, as :func:`~wheelmaint.atlas.store.curves_for`.

    Returns
    -------
    (DataFrame, list of GrowthCurve, FrequencyBelief, str)
        The windows table (columns :data:`WINDOWS_COLUMNS`, as the plan's ``windows.csv``), the
        growth curves, the f2 belief and where the curves came from. Defaults are a fleet file's
        (``wheelmaint.fleet.defaults``).
    """
    from ..fleet.defaults import LIMIT_DIAMETER_MM, NEW_DIAMETER_MM, RADIUS_LOSS_MM_PER_10K_KM
    from ..fleet.speed import constant_speed

    new_mm = NEW_DIAMETER_MM if new_diameter_mm is None else new_diameter_mm
    limit_mm = LIMIT_DIAMETER_MM if limit_diameter_mm is None else limit_diameter_mm
    rate = RADIUS_LOSS_MM_PER_10K_KM if radial_wear_mm_per_10k_km is None else radial_wear_mm_per_10k_km
    thresholds = RiskThresholds() if thresholds is None else thresholds
    profile = constant_speed() if profile is None else profile
    speeds = [float(v) for v in speeds_kmh]
    found = curves_for(
        vehicle,
        speeds,
        wear_law=wear_law,
        atlas=atlas,
        reference_diameter_m=mid_life_diameter_mm(new_mm, limit_mm) / 1e3,
        workers=workers,
        progress=progress,
    )
    model_hz = float(np.mean([found.at(v)[0].model_frequency_hz for v in speeds]))
    belief = FrequencyBelief.from_inputs(fixed_frequency_hz, fixed_frequency_sd_hz, model_hz)
    grid = planning_grid(limit_mm, new_mm)
    evaluations = {
        v: evaluate_level(vehicle, v, {wear_law: found.at(v)}, {wear_law: 1.0}, belief, profile, thresholds, grid)
        for v in speeds
    }
    table = windows_frame(
        evaluations,
        new_diameter_mm=new_mm,
        limit_diameter_mm=limit_mm,
        radial_wear_mm_per_10k_km=rate,
        thresholds=thresholds,
        profiles={v: profile for v in speeds},
        wear_law=wear_law,
        belief=belief,
    )
    return table, found.curves, belief, found.note

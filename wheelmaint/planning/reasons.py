"""Every reason text of a plan, built from the plan's structured facts and never parsed back.

A wheelset's reason (``plan.csv`` column ``reason``) is read from its row of the plan table: the
numbers the planner decided (diameters, km, dates, probabilities, triggers) plus the level's
evaluation and the f2 belief. A trainset's reason (``trainsets.csv``) is read from its level scores,
and the plan's notes from the fleet and the evaluations. Nothing here decides anything: each function
turns facts into words, and no caller reads a decision back from the words.

May import: the fleet, wear and planning-evaluation layers (docs/architecture.md).
"""

from __future__ import annotations

import functools
import math
from collections.abc import Iterator, Mapping, Sequence

import numpy as np
import pandas as pd

from ..analysis.stability import HopfBand
from ..fleet.defaults import F2_MODEL_UNCERTAINTY, RiskThresholds, mid_life_diameter_mm
from ..fleet.loader import Fleet
from ..wear.curves import family_name
from .evaluation import FrequencyBelief, LevelEvaluation

__all__ = [
    "EXTRA_CUT_MM",
    "wheelset_reasons",
    "trainset_reason",
    "plan_notes",
    "campaign_note",
    "unknown_wheelsets_note",
    "count_text",
]

#: A cut deeper than routine by more than this is a decision, not round-off [mm].
EXTRA_CUT_MM = 0.005


def _family_name(k: float) -> str:
    return family_name(int(k)) if np.isfinite(k) and k else "-"


def _km_text(km: float) -> str:
    return "now" if km <= 0 else f"in {km:,.0f} km"


def _date_text(value) -> str:
    return "" if pd.isna(value) else _iso_date_in_brackets(pd.Timestamp(value))


@functools.lru_cache(maxsize=4096)
def _iso_date_in_brackets(value: pd.Timestamp) -> str:
    return f" ({value.date().isoformat()})"  # cached: a fleet has few distinct turning dates


def wheelset_reasons(
    frame: pd.DataFrame,
    *,
    fleet: Fleet,
    evaluations: Mapping[float, LevelEvaluation],
    belief: FrequencyBelief,
    level_of: np.ndarray,
    entered_window: Sequence[tuple[float, float] | None],
    replace_from_date: np.ndarray,
) -> list[str]:
    """The reason of every wheelset, in the order of ``frame`` (the plan table, one row per wheelset).

    Parameters
    ----------
    frame : pandas.DataFrame
        The plan's columns (``diameter_mm``, ``current_speed_kmh``, ``unscheduled_trigger``, ...).
    fleet : Fleet
        The fleet planned (limits, routine cut, horizon, risk thresholds).
    evaluations : mapping of float to LevelEvaluation
        The model at each speed level [km/h].
    belief : FrequencyBelief
        What is known of f2.
    level_of : numpy.ndarray
        The recommended level of each wheelset's trainset [km/h].
    entered_window : sequence of (float, float) or None
        Per wheelset, the high-risk window [mm] it would enter before its scheduled turning where
        that triggers its unscheduled turning; None otherwise.
    replace_from_date : numpy.ndarray
        Per wheelset, the date the replacement range opens (NaT where there is none).

    Returns
    -------
    list of str
        One reason per wheelset.
    """
    q = fleet.risk.high_probability
    limit = fleet.limit_diameter_mm
    driver = _driver_text(belief, evaluations)
    out = []
    for i, r in enumerate(_records(frame)):
        parts = []
        dia = r["diameter_mm"]
        if dia <= limit:
            out.append(f"Diameter {dia:.2f} mm is at or below the {limit:g} mm limit: replace the wheelset now.")
            continue
        if dia > fleet.new_diameter_mm:
            parts.append(
                f"Diameter {dia:.2f} mm is above the new-wheel {fleet.new_diameter_mm:g} mm; check the measurement."
            )
        evaluation = evaluations[r["current_speed_kmh"]]
        parts.append(_now_text(r, evaluation, belief, fleet.risk))
        if r.get("measured_polygon"):
            parts.append(
                f"Measured {r['measured_peak_db']:.1f} dB re 1 um at order {int(r['measured_peak_order'])}"
                f"{_date_text(r['measured_on'])}: a grown polygon, flagged from the measurement "
                "itself."
            )
        level = level_of[i]
        if level != r["current_speed_kmh"]:
            parts.append(f"Trainset {r['trainset']} should run at {level:g} km/h (trainsets.csv gives why).")
        if np.isfinite(r["p_high"]):
            parts.append(
                f"Over the next {fleet.horizon_km:,.0f} km at {level:g} km/h, along the planned path (its turnings "
                f"included): p_high {r['p_high']:.2f}, p_growth {r['p_growth']:.2f}, "
                f"{r['efolds_over_horizon']:+.1f} e-folds expected{driver}."
            )
        parts += _action_texts(r, fleet, q, entered_window[i], replace_from_date[i])
        out.append(" ".join(parts))
    return out


def _records(frame: pd.DataFrame) -> Iterator[dict]:
    """The rows of ``frame`` as dicts of Python scalars, as ``frame.to_dict("records")`` gives them, built
    from each column's list (a fifth of its time at 10,000 rows)."""
    columns = list(frame.columns)
    for values in zip(*(frame[c].tolist() for c in columns), strict=True):
        yield dict(zip(columns, values, strict=True))


def _action_texts(r, fleet: Fleet, q: float, window: tuple[float, float] | None, replace_from_date) -> list[str]:
    """What happens to the wheel over the horizon, event by event, each with its trigger."""
    cut = fleet.turning.cut_mm
    texts = []
    when = _km_text(r["next_turning_km"]) + _date_text(r["next_turning_date"])
    visit = "" if pd.isna(r["visit"]) else f"at lathe visit {int(r['visit'])} (visits.csv), "
    trigger = r["unscheduled_trigger"]
    if np.isfinite(r["unscheduled_to_km"]):
        span = _range_text(
            r["unscheduled_from_km"], r["unscheduled_to_km"], r["unscheduled_from_date"], r["unscheduled_to_date"]
        )
        turn = (
            f"turn it {visit}{span}, "
            f"from {r['diameter_at_unscheduled_mm']:.2f} to {r['unscheduled_turn_to_diameter_mm']:.2f} mm "
            f"({r['unscheduled_cut_mm']:.2f} mm cut{_cut_words(r['unscheduled_cut_mm'], cut)})."
        )
        if trigger == "window":
            assert window is not None  # the planner gives the window wherever it is the trigger
            texts.append(
                "Without an unscheduled turning it would enter the high-risk window "
                f"{window[0]:.2f}-{window[1]:.2f} mm "
                f"{_km_text(r['unscheduled_due_km'] + fleet.reprofile_margin_mm / fleet.diameter_drop_per_km())}, "
                f"before its scheduled turning ({when}); on that path the probability of growth at "
                f">= {fleet.risk.high_efolds_per_mm:g} e-folds/mm reaches {r['peak_p_high_before_turning']:.2f} "
                f"(>= {q:g}, which makes the window high). Trigger: entry into a high-risk window within the horizon: "
                + turn
            )
        elif trigger == "measured polygon":
            texts.append("Trigger: the measured polygon: " + turn)
        elif trigger in ("bogie mate", "car mate"):
            group = "bogie" if trigger == "bogie mate" else "car"
            lim = fleet.turning.bogie_difference_mm if group == "bogie" else fleet.turning.car_difference_mm
            texts.append(
                f"Trigger: a {group} mate turned off the schedule; the {lim:g} mm {group} limit requires this wheel "
                "to be turned with it: " + turn
            )
        elif trigger == "limit":
            texts.append("Trigger: it would reach the limit before its turning: " + turn)
    if np.isfinite(r["replace_km"]):
        texts.append(_replace_text(r, fleet, when, replace_from_date))
    elif np.isfinite(r["turn_to_diameter_mm"]):
        texts.append(_turning_text(r, when, cut, r["scheduled_trigger"]))
    elif np.isfinite(r["next_turning_km"]) and r["next_turning_km"] >= fleet.horizon_km:
        texts.append(f"Its next scheduled turning ({when}) lies beyond the {fleet.horizon_km:,.0f} km horizon.")
    return texts


def _cut_words(cut_mm: float, routine_mm: float) -> str:
    """', the routine cut' only where the cut is the routine cut; else how much more it is."""
    if abs(cut_mm - routine_mm) <= EXTRA_CUT_MM:
        return ", the routine cut"
    return f", {cut_mm - routine_mm:.2f} mm more than the {routine_mm:g} mm routine cut"


def _replace_text(r, fleet: Fleet, when: str, from_date) -> str:
    limit, cut = fleet.limit_diameter_mm, fleet.turning.cut_mm
    trigger = r["replace_trigger"]
    at = _km_text(r["replace_km"]) + _date_text(r["replace_date"])
    if pd.isna(r["visit"]) or r["replace_km"] == r["next_turning_km"]:
        return (
            f"At its next scheduled turning ({when}) it is at {r['diameter_at_next_turning_mm']:.2f} mm: a turning "
            f"of at least the {cut:g} mm routine cut would leave it below the {limit:g} mm limit, or below it "
            "before the turning after: replace it at the next turning."
        )
    span = _range_text(r["replace_from_km"], r["replace_km"], from_date, r["replace_date"])
    if trigger == "limit":
        reach = r["diameter_mm"] - limit
        return (
            f"It would reach the {limit:g} mm limit after {reach / fleet.diameter_drop_per_km():,.0f} km, before its "
            f"next scheduled turning ({when}): replace it at lathe visit {int(r['visit'])} (visits.csv), {span}."
        )
    return (
        f"A turning at lathe visit {int(r['visit'])} ({at}) would leave it below the {limit:g} mm limit before its "
        f"next turning: replace it then, {span}."
    )


def _range_text(from_km, to_km, from_date, to_date) -> str:
    """When to do an off-schedule job: 'now (date)' or 'between A and B km from now (dates)'."""
    if to_km <= 0:
        return f"now{_date_text(from_date)}"
    dates = ""
    if not (pd.isna(from_date) or pd.isna(to_date)):
        dates = f" ({pd.Timestamp(from_date).date().isoformat()} to {pd.Timestamp(to_date).date().isoformat()})"
    return f"between {from_km:,.0f} and {to_km:,.0f} km from now{dates}"


def _now_text(r, evaluation: LevelEvaluation, belief: FrequencyBelief, risk: RiskThresholds) -> str:
    """The risk now, and what set its class: the nominal growth, or where f2 (or the wear law) is
    uncertain, the probability that set the class."""
    level, g = r["current_speed_kmh"], r["current_growth_efolds_per_mm"]
    if not evaluation.in_band:
        return (
            f"At {level:g} km/h the model predicts no polygon growth: the speed is outside the model's vibration "
            "(Hopf) band, where the wheelset's lateral vibration is not self-excited."
        )
    if not math.isfinite(g):
        return (
            f"At {level:g} km/h there is no polygon growth here (no self-excited vibration, or orders "
            "above the filter)."
        )
    name = _family_name(r["worst_family"])
    verb = "grows" if g > 0 else "is worn away"
    risk_now = r["current_risk"]
    head = f"At {level:g} km/h the fastest polygon here, order {r['worst_order']} ({name}), {verb}"
    uncertain = len(evaluation.scenarios) > 1
    if not uncertain:
        return f"{head} at {g:+.2f} e-folds/mm: {risk_now} risk now."
    what = f"with f2 uncertain by {belief.sd_hz:.2g} Hz" if belief.sd_hz > 0 else "over the wear laws"
    p_high, p_growth = r["current_p_high"], r["current_p_growth"]
    if risk_now == "high":
        why = (
            f"{what} it grows at >= {risk.high_efolds_per_mm:g} e-folds/mm in {100 * p_high:.0f} % of scenarios "
            f"(>= {100 * risk.high_probability:.0f} %): high risk now"
        )
    elif risk_now == "medium":
        why = (
            f"{what} it grows in {100 * p_growth:.0f} % of scenarios (>= {100 * risk.high_probability:.0f} %), "
            f"at >= {risk.high_efolds_per_mm:g} e-folds/mm in {100 * p_high:.0f} %: medium risk now"
        )
    else:
        why = (
            f"{what} it grows in {100 * p_growth:.0f} % of scenarios (below {100 * risk.high_probability:.0f} %): "
            "low risk now"
        )
    joint = ", and " if (g > 0) == (risk_now != "low") else ", but "
    return f"{head} at the model's f2 ({g:+.2f} e-folds/mm){joint}{why}."


def _turning_text(r, when: str, cut: float, trigger: str) -> str:
    target, total = r["turn_to_diameter_mm"], r["cut_mm"]
    head = (
        f"Next scheduled turning {when}: from {r['diameter_at_next_turning_mm']:.2f} to {target:.2f} mm "
        f"({total:.2f} mm cut{_cut_words(total, cut)}"
    )
    if trigger == "in window":
        return head + "); no target above the limit keeps the next interval out of a high-risk window."
    if trigger == "deeper: bogie or car":
        return head + ", to match its bogie or car)."
    if trigger == "deeper: window":
        return head + ", so that the next interval runs outside the high-risk windows)."
    return head + "; the next interval runs outside the high-risk windows)."


def _driver_text(belief: FrequencyBelief, evaluations: Mapping[float, LevelEvaluation]) -> str:
    scenarios = [s for e in evaluations.values() for s in e.scenarios if s.weight > 0]
    drivers = []
    if belief.sd_hz > 0:
        drivers.append(f"f2 uncertainty (sd {belief.sd_hz:.2g} Hz)")
    if len({s.wear_law for s in scenarios}) > 1:
        drivers.append("the wear law weights")
    if len({s.reading for s in scenarios}) > 1:
        drivers.append("the lateral modal mass readings")
    if not drivers:
        return ""
    return ("; drivers: " if len(drivers) > 1 else "; driver: ") + " and ".join(drivers)


def trainset_reason(
    s: Mapping,
    *,
    here: float,
    level: float,
    drivers: Sequence[str],
    fleet: Fleet,
    evaluations: Mapping[float, LevelEvaluation],
) -> str:
    """A trainset's reason: its level's scores against every other level's, and the wheelsets driving it.

    Parameters
    ----------
    s : mapping
        The trainset's level scores (``high_at_<level>``, ``visits_at_<level>``, ``extra_cut_at_<level>``,
        ``off_routine_at_<level>``).
    here, level : float
        Its current and recommended level [km/h].
    drivers : sequence of str
        The wheelsets that drive the choice, most at risk first.
    fleet : Fleet
        The fleet planned (levels, visit equivalent, high probability).
    evaluations : mapping of float to LevelEvaluation
        The model at each level (whether it is inside the Hopf band).

    Returns
    -------
    str
    """
    q = fleet.risk.high_probability
    visit_mm = fleet.turning.visit_equivalent_mm

    def summary(lv: float) -> str:
        band = "" if evaluations[lv].in_band else " (outside the model's Hopf band: no growth predicted)"
        visits = int(s[f"visits_at_{lv:g}"])
        cost = float(s[f"extra_cut_at_{lv:g}"]) + visit_mm * visits
        return (
            f"{lv:g} km/h{band}: {count_text(int(s[f'high_at_{lv:g}']), 'wheelset')} at p_high >= {q:g}, "
            f"{count_text(int(s[f'off_routine_at_{lv:g}']), 'turning')} off the routine in "
            f"{count_text(visits, 'off-routine lathe visit')}, {s[f'extra_cut_at_{lv:g}']:.1f} mm extra cut "
            f"({cost:.1f} mm with {visit_mm:g} mm per visit)"
        )

    who = f" Driven by {', '.join(drivers)}." if drivers else ""
    if level == here:
        others = "; ".join(summary(lv) for lv in fleet.speed_levels_kmh if lv != here)
        return f"Keep {here:g} km/h ({summary(here)}); " + (f"against {others}." if others else "the only level.") + who
    return f"Change to {level:g} km/h ({summary(level)}) from {summary(here)}.{who}"


def count_text(n: int, noun: str) -> str:
    """'1 wheelset', '2 wheelsets': a count that agrees in number."""
    return f"{n} {noun}" if n == 1 else f"{n} {noun}s"


def plan_notes(
    fleet: Fleet,
    belief: FrequencyBelief | None,
    evaluations: Mapping[float, LevelEvaluation],
    band: HopfBand | None,
) -> list[str]:
    """The plan's notes: what it assumed and where the model does not speak (one sentence each)."""
    notes = []
    if fleet.structure_source == "none":
        notes.append(
            "No trainset is given (columns or structure.id_pattern): every wheelset is treated as its own "
            "trainset, and levels are recommended per wheelset."
        )
    if belief is not None and belief.value_hz is None and belief.sd_hz > 0:
        # a centre D moves by D * sd / f2 for an f2 error of sd (D = v m / (pi f2)); at mid-life here
        mid_mm = mid_life_diameter_mm(fleet.new_diameter_mm, fleet.limit_diameter_mm)
        f2_hz = next(iter(evaluations.values())).nominal_hz
        notes.append(
            f"f2 is the model's with a {100 * F2_MODEL_UNCERTAINTY:g} % uncertainty (sd {belief.sd_hz:.1f} Hz): "
            f"a window's centre is known only to about {mid_mm * belief.sd_hz / f2_hz:.0f} mm."
        )
    for key, count in fleet.defaulted.items():
        if count:
            notes.append(
                f"{count_text(count, 'wheelset')} had no {key}: the fleet file's wheelset_defaults.{key} = "
                f"{fleet.wheelset_defaults[key]:,.0f} was used, which sets the next turning of their trainsets "
                "where turning.next_km or next_date does not."
            )
    outside = [lv for lv, e in evaluations.items() if not e.in_band]
    if outside and band is not None:
        notes.append(
            f"{', '.join(f'{lv:g}' for lv in outside)} km/h lie outside the model's vibration (Hopf) band "
            f"({band.lower_kmh:.0f}-{band.upper_kmh:.0f} km/h): the model predicts no polygon growth "
            "there, "
            "which is not the same as knowing there is none."
        )
    if fleet.speed_variation_kmh == 0 and not fleet.speed_profiles:
        notes.append(
            "The plan assumes the levels are held exactly (speed_variation_kmh 0): state the fleet's speed "
            "profile, or a +- band, to average the growth over it."
        )
    return notes


def campaign_note(now: int, then: int, q: float, campaign_sd_hz: float) -> str:
    """How much a roundness campaign would sharpen the plan: ``then`` wheelset-level pairs at
    ``p_high >= q`` with f2 known to ``campaign_sd_hz`` [Hz], against ``now``."""
    return (
        f"A roundness campaign (wheelmaint fit-frequency) would sharpen this plan: with f2 known to "
        f"+-{campaign_sd_hz:g} Hz (what a campaign of about 300 wheelsets gives), "
        f"{count_text(then, 'wheelset-level pair')} would be at "
        f"p_high >= {q:g} instead of {now} now, re-planned at the model's f2."
    )


def unknown_wheelsets_note(csv_name: str, unknown: Sequence[str]) -> str:
    """The warning for measured wheelsets the fleet does not hold (five named, the rest counted)."""
    shown = ", ".join(unknown[:5]) + (f" and {len(unknown) - 5} more" if len(unknown) > 5 else "")
    return (
        f"warning: {csv_name} measures {count_text(len(unknown), 'wheelset')} not "
        "in the fleet "
        f"({shown}); they are left out."
    )

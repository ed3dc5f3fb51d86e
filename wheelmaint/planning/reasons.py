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
from collections.abc import Mapping, Sequence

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
    "trainset_reasons",
    "plan_notes",
    "campaign_note",
    "unknown_wheelsets_note",
    "count_text",
]

#: A cut deeper than routine by more than this is a decision, not round-off [mm].
EXTRA_CUT_MM = 0.005


def _family_name(k: float) -> str:
    return family_name(int(k)) if np.isfinite(k) and k else "-"


def _date_text(value) -> str:
    return "" if pd.isna(value) else _iso_date_in_brackets(pd.Timestamp(value))


@functools.lru_cache(maxsize=4096)
def _iso_date_in_brackets(value: pd.Timestamp) -> str:
    return f" ({value.date().isoformat()})"  # cached: a fleet has few distinct turning dates


def _iso_date(value) -> str:
    return "" if pd.isna(value) else pd.Timestamp(value).date().isoformat()


def _each(values, func) -> np.ndarray:
    """``func(value)`` of every value (an object array of its results), called once per distinct value."""
    values = np.asarray(values)
    if values.dtype == np.float64:  # by the bits: -0.0 and 0.0 are formatted apart ("-0.00", "0.00")
        _, first, where = np.unique(values.view(np.uint64), return_index=True, return_inverse=True)
        distinct = values.reshape(-1)[first]
    else:
        distinct, where = np.unique(values, return_inverse=True)
    items = list(distinct) if distinct.dtype.kind in "mM" else distinct.tolist()
    return np.array([func(v) for v in items] + [""], dtype=object)[:-1][where.reshape(values.shape)]


def format_each(values, spec: str) -> np.ndarray:
    """``format(value, spec)`` of every value (object array), each distinct value formatted once."""
    return _each(values, lambda v: format(v, spec))


class _Columns:
    """The plan table's columns as arrays, read once; of the rows ``rows`` only (all by default)."""

    def __init__(self, frame: pd.DataFrame, rows: np.ndarray | None = None) -> None:
        self.frame = frame
        self.rows = rows

    def take(self, rows: np.ndarray) -> _Columns:
        """The same columns of the rows ``rows`` (positions among this one's)."""
        return _Columns(self.frame, rows if self.rows is None else self.rows[rows])

    def _pick(self, values: np.ndarray) -> np.ndarray:
        return values if self.rows is None else values[self.rows]

    def num(self, name: str) -> np.ndarray:
        return self._pick(self.frame[name].to_numpy(dtype=float))

    def raw(self, name: str) -> np.ndarray:
        return self._pick(self.frame[name].to_numpy())

    def text(self, name: str) -> np.ndarray:
        values = self._pick(self.frame[name].to_numpy(dtype=object))
        if pd.api.types.infer_dtype(values, skipna=False) == "string":
            return values
        return np.array([f"{v}" for v in values.tolist()] + [""], dtype=object)[:-1]

    def date(self, name: str) -> np.ndarray:
        return self._pick(np.asarray(self.frame[name].to_numpy(), dtype="datetime64[ns]"))


class _Sentences:
    """Each row's sentences so far, joined by a space: :meth:`add` appends ``words`` where ``mask``."""

    def __init__(self, n: int) -> None:
        self.value = np.full(n, "", dtype=object)
        self.started = np.zeros(n, dtype=bool)

    def add(self, mask, words) -> None:
        rows = np.flatnonzero(np.broadcast_to(np.asarray(mask, dtype=bool), self.started.shape))
        self.add_rows(rows, np.broadcast_to(np.asarray(words, dtype=object), self.started.shape)[rows])

    def add_rows(self, rows: np.ndarray, words) -> None:
        """Append ``words`` (one per row of ``rows``, or one for all) to the rows ``rows``."""
        words = np.broadcast_to(np.asarray(words, dtype=object), rows.shape)
        self.value[rows] = np.where(self.started[rows], self.value[rows] + " " + words, words)
        self.started[rows] = True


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

    Each sentence is made for every wheelset at once: its numbers formatted once per distinct value,
    its words joined column by column (no Python loop per wheelset).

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
    c = _Columns(frame)
    limit, new = fleet.limit_diameter_mm, fleet.new_diameter_mm
    dia = c.num("diameter_mm")
    current = c.num("current_speed_kmh")
    level = np.asarray(level_of, dtype=float)
    text = _Sentences(len(frame))
    dia_text = format_each(dia, ".2f")
    text.add(dia > new, "Diameter " + dia_text + f" mm is above the new-wheel {new:g} mm; check the measurement.")
    text.add(True, _now_texts(c, current, evaluations, belief, fleet.risk))
    if "measured_polygon" in frame:
        measured = np.array([bool(v) for v in frame["measured_polygon"].tolist()] + [False])[:-1]
        text.add(measured, _measured_texts(frame, measured))
    text.add(level != current, "Trainset " + c.text("trainset") + " should run at " + format_each(level, "g") + " km/h "
             "(trainsets.csv gives why).")  # fmt: skip
    p_high = c.num("p_high")
    text.add(
        np.isfinite(p_high),
        f"Over the next {fleet.horizon_km:,.0f} km at " + format_each(level, "g") + " km/h, along the planned path "
        "(its turnings included): p_high " + format_each(p_high, ".2f") + ", p_growth "
        + format_each(c.num("p_growth"), ".2f") + ", " + format_each(c.num("efolds_over_horizon"), "+.1f")
        + f" e-folds expected{_driver_text(belief, evaluations)}.",
    )  # fmt: skip
    for rows, words in _action_texts(c, fleet, entered_window, replace_from_date):
        text.add_rows(rows, words)
    replace_now = "Diameter " + dia_text + f" mm is at or below the {limit:g} mm limit: replace the wheelset now."
    return np.where(dia <= limit, replace_now, text.value).tolist()


def _measured_texts(frame: pd.DataFrame, measured: np.ndarray) -> np.ndarray:
    """The measured polygon's sentence of each measured wheelset (few: one by one)."""
    out = np.full(len(frame), "", dtype=object)
    rows = np.flatnonzero(measured)
    db, order, on = (
        frame[c].to_numpy()[rows].tolist() for c in ("measured_peak_db", "measured_peak_order", "measured_on")
    )
    out[rows] = [
        f"Measured {d:.1f} dB re 1 um at order {int(k)}{_date_text(when)}: a grown polygon, flagged from the "
        "measurement itself."
        for d, k, when in zip(db, order, on, strict=True)
    ]  # fmt: skip
    return out


def _km_texts(km: np.ndarray) -> np.ndarray:
    return np.where(km <= 0, "now", "in " + format_each(km, ",.0f") + " km")


def _date_texts(dates: np.ndarray) -> np.ndarray:
    return _each(dates, _date_text)


def _cut_words(cut_mm: np.ndarray, routine_mm: float) -> np.ndarray:
    """', the routine cut' only where the cut is the routine cut; else how much more it is."""
    more = ", " + format_each(cut_mm - routine_mm, ".2f") + f" mm more than the {routine_mm:g} mm routine cut"
    return np.where(np.abs(cut_mm - routine_mm) <= EXTRA_CUT_MM, ", the routine cut", more)


def _range_texts(from_km, to_km, from_date, to_date) -> np.ndarray:
    """When to do an off-schedule job: 'now (date)' or 'between A and B km from now (dates)'."""
    dated = ~(pd.isna(from_date) | pd.isna(to_date))
    dates = np.where(dated, " (" + _each(from_date, _iso_date) + " to " + _each(to_date, _iso_date) + ")", "")
    between = "between " + format_each(from_km, ",.0f") + " and " + format_each(to_km, ",.0f") + " km from now" + dates
    return np.where(to_km <= 0, "now" + _date_texts(from_date), between)


def _now_texts(
    c: _Columns, current: np.ndarray, evaluations: Mapping[float, LevelEvaluation], belief: FrequencyBelief,
    risk: RiskThresholds,
) -> np.ndarray:  # fmt: skip
    """The risk now, and what set its class: the nominal growth, or where f2 (or the wear law) is
    uncertain, the probability that set the class (each level's words made for its own rows)."""
    out = np.full(current.shape, "", dtype=object)
    finite = np.isfinite(c.num("current_growth_efolds_per_mm"))
    for lv, evaluation in evaluations.items():
        here = current == lv
        if not here.any():
            continue
        if not evaluation.in_band:
            out[here] = (
                f"At {lv:g} km/h the model predicts no polygon growth: the speed is outside the model's vibration "
                "(Hopf) band, where the wheelset's lateral vibration is not self-excited."
            )
            continue
        rows = np.flatnonzero(here & finite)
        out[rows] = _growth_now_texts(c.take(rows), lv, len(evaluation.scenarios) > 1, belief, risk)
        out[here & ~finite] = (
            f"At {lv:g} km/h there is no polygon growth here (no self-excited vibration, or orders above the filter)."
        )
    return out


def _growth_now_texts(c: _Columns, lv: float, uncertain: bool, belief: FrequencyBelief, risk: RiskThresholds):
    """:func:`_now_texts` of the rows of ``c``, all at level ``lv`` where something grows."""
    g = c.num("current_growth_efolds_per_mm")
    risk_now = c.text("current_risk")
    growth = format_each(g, "+.2f")
    kind = format_each(c.raw("worst_order"), "") + " (" + _each(c.num("worst_family"), _family_name)
    head = f"At {lv:g} km/h the fastest polygon here, order " + kind + "), " + np.where(g > 0, "grows", "is worn away")
    if not uncertain:
        return head + " at " + growth + " e-folds/mm: " + risk_now + " risk now."
    what = f"with f2 uncertain by {belief.sd_hz:.2g} Hz" if belief.sd_hz > 0 else "over the wear laws"
    q = f"{100 * risk.high_probability:.0f}"
    high = risk_now == "high"
    medium = ~high & (risk_now == "medium")
    low = ~high & ~medium
    p_high = format_each(100 * c.num("current_p_high")[high | medium], ".0f")
    p_growth = format_each(100 * c.num("current_p_growth")[medium | low], ".0f")
    why = np.empty(g.shape, dtype=object)
    why[high] = (
        f"{what} it grows at >= {risk.high_efolds_per_mm:g} e-folds/mm in " + p_high[high[high | medium]]
        + f" % of scenarios (>= {q} %): high risk now"
    )  # fmt: skip
    why[medium] = (
        f"{what} it grows in " + p_growth[medium[medium | low]] + f" % of scenarios (>= {q} %), at >= "
        f"{risk.high_efolds_per_mm:g} e-folds/mm in " + p_high[medium[high | medium]] + " %: medium risk now"
    )  # fmt: skip
    why[low] = f"{what} it grows in " + p_growth[low[medium | low]] + f" % of scenarios (below {q} %): low risk now"
    joint = np.where((g > 0) == (risk_now != "low"), ", and ", ", but ")
    return head + " at the model's f2 (" + growth + " e-folds/mm)" + joint + why + "."


def _action_texts(c: _Columns, fleet: Fleet, entered_window, replace_from_date) -> list[tuple[np.ndarray, np.ndarray]]:
    """What happens to each wheel over the horizon, event by event, each with its trigger: (rows, words)
    in the order the sentences come, each sentence made for its own rows only."""
    cut = fleet.turning.cut_mm
    next_km = c.num("next_turning_km")
    when = _km_texts(next_km) + _date_texts(c.date("next_turning_date"))
    visit = c.num("visit")
    visit_no = format_each(np.where(np.isnan(visit), 0, visit).astype(np.int64), "d")
    rows = np.flatnonzero(np.isfinite(c.num("unscheduled_to_km")))
    u = c.take(rows)
    u_cut = u.num("unscheduled_cut_mm")
    span = _range_texts(u.num("unscheduled_from_km"), u.num("unscheduled_to_km"), u.date("unscheduled_from_date"),
                        u.date("unscheduled_to_date"))  # fmt: skip
    turn = (
        "turn it " + np.where(np.isnan(visit[rows]), "", "at lathe visit " + visit_no[rows] + " (visits.csv), ")
        + span + ", from " + format_each(u.num("diameter_at_unscheduled_mm"), ".2f") + " to "
        + format_each(u.num("unscheduled_turn_to_diameter_mm"), ".2f") + " mm (" + format_each(u_cut, ".2f")
        + " mm cut" + _cut_words(u_cut, cut) + ")."
    )  # fmt: skip
    trigger = u.text("unscheduled_trigger")
    window = trigger == "window"
    unscheduled = [
        ("window", _window_texts(u.take(np.flatnonzero(window)), fleet, [entered_window[i] for i in rows[window]],
                                 when[rows[window]]) + turn[window]),
        ("measured polygon", "Trigger: the measured polygon: " + turn),
        *(
            (f"{group} mate", f"Trigger: a {group} mate turned off the schedule; the {lim:g} mm {group} limit "
             "requires this wheel to be turned with it: " + turn)
            for group, lim in (("bogie", fleet.turning.bogie_difference_mm), ("car", fleet.turning.car_difference_mm))
        ),
        ("limit", "Trigger: it would reach the limit before its turning: " + turn),
    ]  # fmt: skip
    out = [(rows[trigger == why], words if why == "window" else words[trigger == why]) for why, words in unscheduled]
    replaced = np.isfinite(c.num("replace_km"))
    turned = ~replaced & np.isfinite(c.num("turn_to_diameter_mm"))
    beyond = np.flatnonzero(~replaced & ~turned & np.isfinite(next_km) & (next_km >= fleet.horizon_km))
    beyond_words = (
        "Its next scheduled turning (" + when[beyond] + f") lies beyond the {fleet.horizon_km:,.0f} km horizon."
    )
    replaced, turned = np.flatnonzero(replaced), np.flatnonzero(turned)
    from_date = np.asarray(replace_from_date, dtype="datetime64[ns]")[replaced]
    return out + [
        (replaced, _replace_texts(c.take(replaced), fleet, when[replaced], visit_no[replaced], from_date)),
        (turned, _turning_texts(c.take(turned), when[turned], cut)),
        (beyond, beyond_words),
    ]


def _window_texts(c: _Columns, fleet: Fleet, entered_window, when: np.ndarray) -> np.ndarray:
    """Why a window's entry triggers the unscheduled turning (before the turning's own words)."""
    window = np.array([(np.nan, np.nan) if w is None else w for w in entered_window], dtype=float).reshape(-1, 2)
    due = c.num("unscheduled_due_km") + fleet.reprofile_margin_mm / fleet.diameter_drop_per_km()
    return (
        "Without an unscheduled turning it would enter the high-risk window " + format_each(window[:, 0], ".2f") + "-"
        + format_each(window[:, 1], ".2f") + " mm " + _km_texts(due) + ", before its scheduled turning (" + when
        + f"); on that path the probability of growth at >= {fleet.risk.high_efolds_per_mm:g} e-folds/mm reaches "
        + format_each(c.num("peak_p_high_before_turning"), ".2f") + f" (>= {fleet.risk.high_probability:g}, which "
        "makes the window high). Trigger: entry into a high-risk window within the horizon: "
    )  # fmt: skip


def _replace_texts(c: _Columns, fleet: Fleet, when, visit_no, from_date) -> np.ndarray:
    limit, cut = fleet.limit_diameter_mm, fleet.turning.cut_mm
    r_km, next_km = c.num("replace_km"), c.num("next_turning_km")
    replace_date = c.date("replace_date")
    at_next = np.isnan(c.num("visit")) | (r_km == next_km)
    next_words = (
        "At its next scheduled turning (" + when + ") it is at "
        + format_each(c.num("diameter_at_next_turning_mm"), ".2f") + f" mm: a turning of at least the {cut:g} mm "
        f"routine cut would leave it below the {limit:g} mm limit, or below it before the turning after: replace it "
        "at the next turning."
    )  # fmt: skip
    span = _range_texts(c.num("replace_from_km"), r_km, from_date, replace_date)
    reach = c.num("diameter_mm") - limit
    limit_words = (
        f"It would reach the {limit:g} mm limit after " + format_each(reach / fleet.diameter_drop_per_km(), ",.0f")
        + " km, before its next scheduled turning (" + when + "): replace it at lathe visit " + visit_no
        + " (visits.csv), " + span + "."
    )  # fmt: skip
    at = _km_texts(r_km) + _date_texts(replace_date)
    other_words = (
        "A turning at lathe visit " + visit_no + " (" + at + f") would leave it below the {limit:g} mm limit before "
        "its next turning: replace it then, " + span + "."
    )  # fmt: skip
    return np.where(at_next, next_words, np.where(c.text("replace_trigger") == "limit", limit_words, other_words))


def _turning_texts(c: _Columns, when: np.ndarray, cut: float) -> np.ndarray:
    total = c.num("cut_mm")
    head = (
        "Next scheduled turning " + when + ": from " + format_each(c.num("diameter_at_next_turning_mm"), ".2f")
        + " to " + format_each(c.num("turn_to_diameter_mm"), ".2f") + " mm (" + format_each(total, ".2f")
        + " mm cut" + _cut_words(total, cut)
    )  # fmt: skip
    trigger = c.text("scheduled_trigger")
    ending = np.select(
        [trigger == "in window", trigger == "deeper: bogie or car", trigger == "deeper: window"],
        [
            "); no target above the limit keeps the next interval out of a high-risk window.",
            ", to match its bogie or car).",
            ", so that the next interval runs outside the high-risk windows).",
        ],
        default="; the next interval runs outside the high-risk windows).",
    ).astype(object)
    return head + ending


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
    fleet, evaluations
        As for :func:`trainset_reasons`.

    Returns
    -------
    str
    """
    row = pd.DataFrame([{**s, "current_speed_kmh": here, "recommended_speed_kmh": level}])
    return trainset_reasons(row, [drivers], fleet=fleet, evaluations=evaluations)[0]


def trainset_reasons(
    scores: pd.DataFrame,
    drivers: Sequence[Sequence[str]],
    *,
    fleet: Fleet,
    evaluations: Mapping[float, LevelEvaluation],
) -> list[str]:
    """:func:`trainset_reason` of every row of ``scores`` at once (its numbers formatted once per
    distinct value, its words joined column by column: no Python loop per trainset).

    Parameters
    ----------
    scores : pandas.DataFrame
        One row per trainset: ``current_speed_kmh``, ``recommended_speed_kmh`` and the level scores
        (``high_at_<level>``, ...).
    drivers : sequence of sequences of str
        Per row, the wheelsets that drive the choice, most at risk first.
    fleet : Fleet
        The fleet planned (levels, visit equivalent, high probability).
    evaluations : mapping of float to LevelEvaluation
        The model at each level (whether it is inside the Hopf band).

    Returns
    -------
    list of str
    """
    q = fleet.risk.high_probability
    visit_mm = fleet.turning.visit_equivalent_mm
    here = scores["current_speed_kmh"].to_numpy(dtype=float)
    level = scores["recommended_speed_kmh"].to_numpy(dtype=float)
    made: dict[float, np.ndarray] = {}

    def summary(lv: float) -> np.ndarray:
        if lv in made:
            return made[lv]
        band = "" if evaluations[lv].in_band else " (outside the model's Hopf band: no growth predicted)"
        visits = scores[f"visits_at_{lv:g}"].to_numpy().astype(np.int64)
        extra = scores[f"extra_cut_at_{lv:g}"].to_numpy(dtype=float)
        cost = extra + visit_mm * visits
        high = scores[f"high_at_{lv:g}"].to_numpy().astype(np.int64)
        off = scores[f"off_routine_at_{lv:g}"].to_numpy().astype(np.int64)
        made[lv] = (
            f"{lv:g} km/h{band}: " + _count_texts(high, "wheelset") + f" at p_high >= {q:g}, "
            + _count_texts(off, "turning") + " off the routine in " + _count_texts(visits, "off-routine lathe visit")
            + ", " + format_each(extra, ".1f") + " mm extra cut (" + format_each(cost, ".1f")
            + f" mm with {visit_mm:g} mm per visit)"
        )  # fmt: skip
        return made[lv]

    who = np.array([f" Driven by {', '.join(d)}." if d else "" for d in drivers] + [""], dtype=object)[:-1]
    out = np.full(here.shape, "", dtype=object)
    for h in dict.fromkeys(here.tolist()):  # each sentence made for its own rows
        rows = np.flatnonzero((here == h) & (level == here))
        if rows.size:
            others = [summary(lv)[rows] for lv in fleet.speed_levels_kmh if lv != h]
            tail: str | np.ndarray = "the only level."
            if others:
                tail = "against " + functools.reduce(lambda a, b: a + "; " + b, others) + "."
            out[rows] = f"Keep {h:g} km/h (" + summary(h)[rows] + "); " + tail + who[rows]
        for lv in dict.fromkeys(level[(here == h) & (level != here)].tolist()):
            rows = np.flatnonzero((here == h) & (level == lv))
            out[rows] = f"Change to {lv:g} km/h (" + summary(lv)[rows] + ") from " + summary(h)[rows] + "." + who[rows]
    return out.tolist()


def _count_texts(n: np.ndarray, noun: str) -> np.ndarray:
    """:func:`count_text` of every count."""
    return format_each(n, "d") + np.where(n == 1, f" {noun}", f" {noun}s")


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

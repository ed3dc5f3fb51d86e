"""What a plan report states on its first page: counts by risk and by action, the urgency order of the
wheelsets, and what the plan assumed, in words. plan.html and plan.xlsx both read them from here."""

from __future__ import annotations

import datetime as dt

import numpy as np
import pandas as pd

from ..planning.planner import FleetPlan, action_kind, urgency_order

__all__ = [
    "RISKS",
    "RISK_COLOURS",
    "ACTION_COLOURS",
    "action_kind",
    "risk_counts",
    "urgency_order",
    "due",
    "assumptions",
    "trainsets_by_urgency",
]

#: The risk classes of a plan, most severe first.
RISKS = ("high", "medium", "low")
#: Background colours [RGB hex] of risk and action cells in plan.html and plan.xlsx (light tints, so
#: that black text stays readable; keep has none).
RISK_COLOURS = {"high": "F4B6B6", "medium": "FCE2B0", "low": "D8EED8"}
ACTION_COLOURS = {
    "replace": "C8C8C8",
    "unscheduled turning": "F4B6B6",
    "turn at next scheduled turning": "CFE6C6",
    "change speed level": "FCE2B0",
}


def risk_counts(plan: pd.DataFrame) -> dict[str, int]:
    """Wheelsets by their risk now (``current_risk``), every class listed, zero included."""
    counts = plan["current_risk"].value_counts()
    return {r: int(counts.get(r, 0)) for r in RISKS}


def due(plan: pd.DataFrame, start_date: dt.date | None = None) -> tuple[np.ndarray, np.ndarray]:
    """When each wheelset's action is due: (km from now [km], date [datetime64[ns]]), the plan's
    ``action_km`` and ``action_date``: the end of its lathe visit's range for a replacement or an
    unscheduled turning, else its next scheduled turning; a wheelset at or below the limit is due now
    (0 km, at ``start_date``; NaT without one).
    """
    km = plan["action_km"].to_numpy(dtype=float).copy()
    date = plan["action_date"].to_numpy().astype("datetime64[ns]")
    km[~np.isfinite(km)] = 0.0
    if start_date is not None:
        date = np.where(np.isnat(date), np.datetime64(start_date, "ns"), date)
    return km, date


def trainsets_by_urgency(result: FleetPlan) -> pd.DataFrame:
    """The trainsets table in urgency order: each trainset where its most urgent wheelset stands in
    :func:`~wheelmaint.planning.planner.urgency_order` (vectorised: one sort of the plan)."""
    plan = result.plan
    first = pd.unique(plan["trainset"].to_numpy()[result.urgency_order()])
    table = result.trainsets
    position = pd.Series(np.arange(len(first)), index=first)
    return table.iloc[np.argsort(position.reindex(table["trainset"]).to_numpy(), kind="stable")]


def _km(value: float) -> str:
    return f"{value:,.0f}"


def assumptions(result: FleetPlan) -> pd.DataFrame:
    """What the plan assumed, one row per item: columns ``item`` (unit in brackets) and ``value`` (text).

    Vehicle, f2 at each level and where it came from, wear law, growth curves, speed profile per
    level, horizon, risk thresholds, wheel life, wear rate, turning cycle, notes and the versions of
    wheelmaint, numpy and pandas.
    """
    from .. import __version__

    fleet = result.fleet
    risk = fleet.risk
    turning = fleet.turning
    rows: list[tuple[str, str]] = [
        ("fleet file", str(fleet.path)),
        ("vehicle", f"{fleet.vehicle.name} (parameter set {fleet.vehicle.digest()})"),
        ("speed levels [km/h]", ", ".join(f"{lv:g}" for lv in fleet.speed_levels_kmh)),
    ]
    for level, hz in result.frequency_hz.items():
        rows.append((f"f2 at {level:g} km/h [Hz]", f"{hz:.2f}"))
    rows.append(("f2 from", result.frequency_source))
    law = result.wear_law
    if risk.wear_law_weights:
        law += " (probabilities weighted over " + ", ".join(f"{k} {v:g}" for k, v in risk.wear_law_weights.items())
        law += ")"
    rows += [("wear law", law), ("growth curves", result.growth_source)]
    if risk.lateral_reading_weights:
        rows.append(
            (
                "lateral modal mass",
                "probabilities weighted over the readings "
                + ", ".join(
                    f"{name} ({fleet.lateral_readings[name].my:g} kg) {w:g}"
                    for name, w in risk.lateral_reading_weights.items()
                ),
            )
        )
    if fleet.vehicle_uncertainty:  # issue 26, item 4 (planning/vehicle_scenarios.py)
        spread = ", ".join(f"{k} {v:g}" for k, v in fleet.vehicle_uncertainty.items())
        rows.append(("vehicle uncertainty: sd [% of the value]", spread))
    for level in fleet.speed_levels_kmh:
        rows.append((f"speed profile at {level:g} km/h", fleet.profile_for(level).label))
    rows += [
        ("horizon [km]", _km(fleet.horizon_km)),
        ("high risk: growth at least [e-folds/mm]", f"{risk.high_efolds_per_mm:g}"),
        ("medium risk: growth above [e-folds/mm]", f"{risk.medium_efolds_per_mm:g}"),
        ("the plan acts from a probability of high-risk growth of [-]", f"{risk.high_probability:g}"),
        ("reference polygon [um]", f"{risk.reference_polygon_um:g}"),
        ("new diameter [mm]", f"{fleet.new_diameter_mm:g}"),
        ("limit diameter [mm]", f"{fleet.limit_diameter_mm:g}"),
        ("natural wear: radius loss [mm per 10,000 km]", f"{fleet.radius_loss_mm_per_10k_km:g}"),
        ("km per day [km]", _km(fleet.km_per_day) if fleet.km_per_day else "not given (no dates)"),
        ("start date", fleet.start_date.isoformat() if fleet.start_date else "not given (no dates)"),
        ("routine turning interval [km]", _km(turning.interval_km)),
        ("routine cut [mm]", f"{turning.cut_mm:g}"),
        ("largest difference within a bogie [mm]", f"{turning.bogie_difference_mm:g}"),
        ("largest difference within a car [mm]", f"{turning.car_difference_mm:g}"),
        ("unscheduled turning range [km]", _km(turning.unscheduled_window_km)),
        ("margin below a window's lower edge [mm]", f"{fleet.reprofile_margin_mm:g}"),
    ]
    rows += [("note", note) for note in result.notes]
    rows += [
        ("wheelmaint version", __version__),
        ("numpy version", np.__version__),
        ("pandas version", pd.__version__),
    ]
    return pd.DataFrame(rows, columns=["item", "value"])

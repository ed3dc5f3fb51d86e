"""Measured polygons in the plan: the latest measurement of each fleet wheelset, the wheelsets whose
measurement is at or above the threshold, and the model against the measurement in ``plan.csv``."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd

from ..fleet.loader import Fleet
from .reasons import unknown_wheelsets_note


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

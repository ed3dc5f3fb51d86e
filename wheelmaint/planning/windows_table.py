"""The risk windows table (``windows.csv``): the runs of one risk of the plan's own evaluation, for
``wheelmaint plan`` and ``wheelmaint windows``."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pandas as pd

from ..atlas.store import CurveSet
from ..fleet.defaults import RiskThresholds, mid_life_diameter_mm
from ..fleet.speed import SpeedProfile
from ..laws.names import DEFAULT_WEAR_LAW
from ..parameters import VehicleParameters
from ..wear.curves import GrowthCurve
from .curve_source import CurveSource
from .evaluation import FrequencyBelief, LevelEvaluation, evaluate_level, planning_grid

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


def mid_life_curves(
    vehicle: VehicleParameters,
    speeds_kmh: Sequence[float],
    wear_law: str,
    new_diameter_mm: float,
    limit_diameter_mm: float,
    source: CurveSource,
) -> CurveSet:
    """The growth curves of ``vehicle`` at ``speeds_kmh`` under ``wear_law`` from ``source``, measured (or
    read) at the mid-life diameter between ``new_diameter_mm`` and ``limit_diameter_mm``, as the windows use
    them.

    Parameters
    ----------
    vehicle, speeds_kmh, wear_law, new_diameter_mm, limit_diameter_mm
        As :func:`compute_windows` (speeds [km/h], diameters [mm]).
    source : CurveSource
        Where the curves come from (atlas, workers, progress).

    Returns
    -------
    CurveSet
    """
    reference_m = mid_life_diameter_mm(new_diameter_mm, limit_diameter_mm) / 1e3
    return source.curves(vehicle, speeds_kmh, wear_law=wear_law, reference_diameter_m=reference_m)


def compute_windows(
    vehicle: VehicleParameters,
    speeds_kmh: Sequence[float],
    *,
    wear_law: str = DEFAULT_WEAR_LAW,
    fixed_frequency_hz: float | None = None,
    fixed_frequency_sd_hz: float | None = None,
    profile: SpeedProfile | None = None,
    thresholds: RiskThresholds | None = None,
    new_diameter_mm: float | None = None,
    limit_diameter_mm: float | None = None,
    radial_wear_mm_per_10k_km: float | None = None,
    source: CurveSource = CurveSource(),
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
    source : CurveSource
        Where the growth curves come from (atlas, workers, progress; default: the shipped atlas).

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
    found = mid_life_curves(vehicle, speeds, wear_law, new_mm, limit_mm, source)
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

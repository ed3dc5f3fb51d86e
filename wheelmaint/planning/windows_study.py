"""The windows of a vehicle at some speed levels, with their sensitivity and a comparison of parameter sets:
everything ``wheelmaint windows`` computes, as a library call (:func:`windows_study`).

The command line only checks its options, calls :func:`windows_study` and writes the result.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, fields
from typing import Any

import pandas as pd

from ..fleet.defaults import RiskThresholds
from ..fleet.speed import SpeedProfile
from ..laws.wear import DEFAULT_WEAR_LAW, WEAR_LAWS
from ..parameters import VehicleParameters
from ..wear.curves import GrowthCurve
from .curve_source import CurveSource
from .evaluation import FrequencyBelief
from .planner import compute_windows
from .windows import window_sensitivity, windows_by_reading
from .windows_table import mid_life_curves

__all__ = ["WindowsSettings", "WindowsStudy", "windows_study"]


@dataclass(frozen=True)
class WindowsSettings:
    """What every parameter set's windows are computed with, as :func:`~wheelmaint.planning.planner.compute_windows`
    takes them: the speed profile and risk thresholds, the wheel life [mm] and the natural tread wear [mm of
    radius per 10,000 km], the wear law, and a measured f2 and its sd [Hz] (None: the model's)."""

    profile: SpeedProfile
    thresholds: RiskThresholds
    new_diameter_mm: float
    limit_diameter_mm: float
    radial_wear_mm_per_10k_km: float
    wear_law: str = DEFAULT_WEAR_LAW
    fixed_frequency_hz: float | None = None
    fixed_frequency_sd_hz: float | None = None

    def keywords(self) -> dict[str, Any]:
        """The settings as :func:`~wheelmaint.planning.planner.compute_windows`' keywords (not copied)."""
        return {f.name: getattr(self, f.name) for f in fields(self)}


@dataclass(frozen=True)
class WindowsStudy:
    """What :func:`windows_study` returns.

    ``table`` is the windows table (as a plan's ``windows.csv``), ``curves`` the growth curves behind it,
    ``belief`` the f2 belief, ``growth_source`` where the curves came from; ``sensitivity`` the window
    edges under both wear laws and several speed variations (None when not asked for); ``by_reading`` the
    windows of every compared parameter set side by side (None without a comparison).
    """

    table: pd.DataFrame
    curves: list[GrowthCurve]
    belief: FrequencyBelief
    growth_source: str
    sensitivity: pd.DataFrame | None
    by_reading: pd.DataFrame | None


def windows_study(
    vehicle: VehicleParameters,
    speeds_kmh: Sequence[float],
    settings: WindowsSettings,
    *,
    sensitivity: bool = True,
    compare: Sequence[VehicleParameters] = (),
    source: CurveSource = CurveSource(),
) -> WindowsStudy:
    """The windows of ``vehicle`` at ``speeds_kmh``, exactly as a plan computes them, with their sensitivity.

    Parameters
    ----------
    vehicle, speeds_kmh
        The parameter set and the speed levels [km/h], as :func:`~wheelmaint.planning.planner.compute_windows`.
    settings : WindowsSettings
        What the windows are computed with (of ``vehicle`` and of every compared parameter set).
    sensitivity : bool
        Also measure the curves of the other wear law and tabulate the window edges under both laws
        and several speed variations (:func:`~wheelmaint.planning.windows.window_sensitivity`).
    compare : sequence of VehicleParameters
        Other parameter sets (e.g. the other reading of the lateral modal mass) whose windows are
        computed with the same settings; their curves come from their own shipped atlas (measured
        when ``source`` measures: :meth:`CurveSource.for_other_vehicle`).
    source : CurveSource
        Where the growth curves come from (atlas, workers, progress; default: the shipped atlas).

    Returns
    -------
    WindowsStudy
    """
    table, curves, belief, growth_source = compute_windows(vehicle, speeds_kmh, **settings.keywords(), source=source)
    sensitivity_table = _law_sensitivity(vehicle, speeds_kmh, curves, settings, source) if sensitivity else None
    compared = {vehicle.name: (vehicle, table)}
    for other_vehicle in compare:
        other_table, *_ = compute_windows(
            other_vehicle, speeds_kmh, **settings.keywords(), source=source.for_other_vehicle()
        )
        compared[other_vehicle.name] = (other_vehicle, other_table)
    return WindowsStudy(
        table=table,
        curves=curves,
        belief=belief,
        growth_source=growth_source,
        sensitivity=sensitivity_table,
        by_reading=windows_by_reading(compared) if compare else None,
    )


def _law_sensitivity(
    vehicle: VehicleParameters,
    speeds_kmh: Sequence[float],
    curves: list[GrowthCurve],
    settings: WindowsSettings,
    source: CurveSource,
) -> pd.DataFrame:
    """The window edges under both wear laws and several speed variations: ``curves`` are those of the
    study's wear law, the other law's are measured (or read) with the same ``settings``."""
    new_mm, limit_mm = settings.new_diameter_mm, settings.limit_diameter_mm
    curves_by_law = {settings.wear_law: curves}
    for other in (w for w in WEAR_LAWS if w != settings.wear_law):
        found = mid_life_curves(vehicle, speeds_kmh, other, new_mm, limit_mm, source)
        curves_by_law[other] = found.curves
    return window_sensitivity(
        vehicle,
        curves_by_law,
        new_diameter_mm=new_mm,
        limit_diameter_mm=limit_mm,
        threshold_efolds_per_mm=settings.thresholds.medium_efolds_per_mm,
        thresholds=settings.thresholds,
        fixed_frequency_hz=settings.fixed_frequency_hz,
    )

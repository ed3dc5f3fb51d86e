"""Polygon growth over running speed x wheel diameter: the risk map.

At each speed the growth-against-detuning curve of every order family is measured once from the
model (from the growth atlas where one covers the speed, :mod:`wheelmaint.atlas.store`), and
every diameter is then read off it (:func:`~wheelmaint.fleet.diameter_growth.family_growth`). The map
shows the fastest-growing family at each point.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd

from ..analysis.stability import HopfBand, hopf_band
from ..errors import InputError, require_positive
from ..fleet.diameter_growth import family_growth
from ..fleet.speed import SpeedProfile
from ..model.kinematics import diameter_for_order, order_ratio
from ..parameters import VehicleParameters
from ..units import kmh_to_ms
from ..wear.curves import GrowthCurve, group_curves
from ..wear.growth import FAMILIES, GrowthSettings
from .curve_source import CurveSource

__all__ = ["RiskMap", "risk_map", "risk_map_grid"]


@dataclass
class RiskMap:
    """The map (one row per speed and diameter), the curves behind it and the Hopf band."""

    table: pd.DataFrame
    curves: list[GrowthCurve]
    band: HopfBand | None
    fixed_frequency_hz: float | None
    vehicle: VehicleParameters
    growth_source: str = ""

    def to_frame(self) -> pd.DataFrame:
        """The map: one row per speed and diameter (:attr:`table`)."""
        return self.table

    def order_lines(self, n_speeds: int = 50) -> list[tuple[int, np.ndarray, np.ndarray]]:
        """(m, speeds [km/h], diameters [mm]) of the lines n = m across the map."""
        speeds = np.linspace(self.table["speed_kmh"].min(), self.table["speed_kmh"].max(), n_speeds)
        f = self.fixed_frequency_hz or float(np.mean([c.model_frequency_hz for c in self.curves]))
        lines = []
        for m in range(int(self.table["nearest_order"].min()) - 1, int(self.table["nearest_order"].max()) + 2):
            diameters = np.asarray(diameter_for_order(self.vehicle, kmh_to_ms(speeds), m, f)) * 1e3
            lines.append((m, speeds, diameters))
        return lines


def risk_map_grid(
    from_kmh: float, to_kmh: float, speeds: int, from_mm: float, to_mm: float, step_mm: float
) -> tuple[np.ndarray, np.ndarray]:
    """The map's axes: ``speeds`` speeds from ``from_kmh`` to ``to_kmh`` [km/h], and diameters from
    ``from_mm`` to ``to_mm`` (inclusive within half a step) in steps of ``step_mm`` [mm].

    Raises
    ------
    InputError
        Naming the ``risk-map`` option: a bound or step that is not a positive number, ``to_kmh`` below
        ``from_kmh``, ``to_mm`` not above ``from_mm``, or fewer than one speed.
    """
    for name, value in (
        ("--from-kmh", from_kmh),
        ("--to-kmh", to_kmh),
        ("--from-mm", from_mm),
        ("--to-mm", to_mm),
        ("--step-mm", step_mm),
    ):
        require_positive(name, value)
    if to_kmh < from_kmh or to_mm <= from_mm or speeds < 1:
        raise InputError("need --from-kmh <= --to-kmh, --from-mm < --to-mm and --speeds >= 1")
    return np.linspace(from_kmh, to_kmh, speeds), np.arange(from_mm, to_mm + 0.5 * step_mm, step_mm)


def risk_map(
    vehicle: VehicleParameters,
    speeds_kmh: Sequence[float] | np.ndarray,
    diameters_mm: Sequence[float] | np.ndarray,
    *,
    fixed_frequency_hz: float | None = None,
    profile: SpeedProfile | None = None,
    settings: GrowthSettings = GrowthSettings(),
    families: Sequence[int] = FAMILIES,
    source: CurveSource = CurveSource(),
) -> RiskMap:
    """Growth [e-folds per mm of radial wear] of the fastest-growing order at every (speed, diameter).

    Parameters
    ----------
    vehicle : VehicleParameters
    speeds_kmh, diameters_mm : sequence of float
        The grid [km/h] x [mm].
    fixed_frequency_hz : float, optional
        A measured f2 [Hz] for integer division (default: the model's at each speed).
    profile : SpeedProfile, optional
        How the speed is held (default: constant).
    settings : GrowthSettings
        How the growth curves are measured (and their wear law).
    families : sequence of int
        The order families shown.
    source : CurveSource
        Where the growth curves come from (atlas, workers, progress; default: the shipped atlas).

    Returns
    -------
    RiskMap
        ``.table`` (one row per grid point; ``.to_frame()``), the curves behind it and the Hopf band.

    Columns: the order ratio n and the nearest order, the growth of each family, and the worst
    family with its order and growth (``growth_efolds_per_mm``). ``status`` says why a point has no
    growth: "no vibration" (outside the Hopf band) or "not resolved" (every family's order above
    the profile filter); "measured" otherwise.
    """
    diameters = np.sort(np.asarray(diameters_mm, dtype=float))
    reference = float(np.median(diameters)) / 1e3
    curve_set = source.curves(
        vehicle, list(speeds_kmh), wear_law=settings.wear_law, reference_diameter_m=reference, settings=settings
    )
    curves = [c for c in curve_set.curves if c.family in families]
    frames = [
        _speed_rows(vehicle, speed_kmh, curve_set.at(speed_kmh), diameters, families, profile, fixed_frequency_hz)
        for speed_kmh in speeds_kmh
    ]
    table = pd.concat(frames, ignore_index=True)
    return RiskMap(table, curves, hopf_band(vehicle), fixed_frequency_hz, vehicle, curve_set.note)


def _speed_rows(
    vehicle: VehicleParameters,
    speed_kmh: float,
    curves_at: Sequence[GrowthCurve],
    diameters: np.ndarray,
    families: Sequence[int],
    profile: SpeedProfile | None,
    fixed_frequency_hz: float | None,
) -> pd.DataFrame:
    """The map's rows at one speed: every diameter's order ratio, each family's growth and the worst."""
    at = [c for c in curves_at if c.family in families]
    evaluated = [
        family_growth(vehicle, g, diameters, profile=profile, fixed_frequency_hz=fixed_frequency_hz)
        for g in group_curves(at)
    ]
    f = evaluated[0].frequency_hz
    n = np.asarray(order_ratio(vehicle, kmh_to_ms(speed_kmh), diameters / 1e3, f))
    growth = np.column_stack([fg.growth for fg in evaluated])
    filled = np.nan_to_num(growth, nan=-np.inf)
    pick = np.argmax(filled, axis=1)
    rows = np.arange(diameters.size)
    worst = growth[rows, pick]
    in_band = at[0].in_band
    status = np.where(np.isfinite(worst), "measured", "not resolved" if in_band else "no vibration")
    frame = {
        "speed_kmh": float(speed_kmh),
        "diameter_mm": diameters,
        "order_ratio": n,
        "nearest_order": np.rint(n).astype(int),
        "detuning": n - np.rint(n),
        "in_hopf_band": in_band,
    }
    for fg in evaluated:
        frame[f"growth_family{fg.family}_efolds_per_mm"] = fg.growth
    frame["worst_family"] = np.where(np.isfinite(worst), np.array([fg.family for fg in evaluated])[pick], 0)
    frame["worst_order"] = np.where(np.isfinite(worst), np.column_stack([fg.orders for fg in evaluated])[rows, pick], 0)
    frame["growth_efolds_per_mm"] = worst
    frame["status"] = status
    return pd.DataFrame(frame)

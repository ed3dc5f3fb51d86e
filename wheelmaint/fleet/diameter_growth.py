"""A family's growth over the diameter grid of a wheel's life, under a speed profile.

The floor below both the calibration and the planning: the f2 fit (:mod:`wheelmaint.calibration.fitting`)
reads the speed-averaged curves (:func:`averaged_curve`), and the planning reads each family's
effective growth and cumulative e-folds along the diameter (:func:`family_growth`,
:func:`family_growth_scenarios`) for its evaluation (:mod:`wheelmaint.planning.evaluation`), risk maps
and windows (:mod:`wheelmaint.planning.windows`, where the physics of the windows is described).
Moved here from ``planning/windows.py`` unchanged, so that calibration need not import planning.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..model.kinematics import order_ratio
from ..parameters import VehicleParameters
from ..wear.curves import DELTA_GRID, DELTA_STEP, GrowthCurve
from ..wear.evolution import WearSettings
from .speed import SpeedProfile, constant_speed

__all__ = ["DIAMETER_STEP_MM", "FamilyGrowth", "averaged_curve", "family_growth", "family_growth_scenarios"]

#: Diameter resolution of the evaluation [mm] (1e-4 in detuning for order 20).
DIAMETER_STEP_MM = 0.005


@dataclass
class FamilyGrowth:
    """One order family at one speed level, evaluated on an ascending diameter grid.

    ``orders[i]`` is the family's order nearest k n at ``diameters_mm[i]``, ``detunings[i]`` its
    detuning, ``growth[i]`` the effective growth g_eff [1/mm] over the speed profile (NaN where
    nothing grows: outside the Hopf band, or an order above the profile filter), and
    ``cumulative_efolds[i]`` the integral of g_eff over radius from the grid's start (NaN counted
    as 0) [-].
    """

    speed_kmh: float
    family: int
    curves: list[GrowthCurve]
    frequency_hz: float
    diameters_mm: np.ndarray
    orders: np.ndarray
    detunings: np.ndarray
    growth: np.ndarray
    cumulative_efolds: np.ndarray

    def growth_at(self, diameter_mm: float | np.ndarray) -> np.ndarray:
        """g_eff at any diameter [mm] within the grid (linear interpolation) [1/mm]."""
        return np.interp(diameter_mm, self.diameters_mm, self.growth)

    def order_at(self, diameter_mm: float | np.ndarray) -> np.ndarray:
        """The family's order nearest k n at a diameter [mm]."""
        idx = np.clip(np.searchsorted(self.diameters_mm, diameter_mm), 0, self.diameters_mm.size - 1)
        return self.orders[idx]

    @property
    def in_band(self) -> bool:
        return self.curves[0].in_band

    @property
    def resolved(self) -> bool:
        return any(c.resolved for c in self.curves)


def _periodic_interp(delta: np.ndarray, values: np.ndarray) -> np.ndarray:
    """Linear interpolation of ``values`` on the uniform, one-periodic DELTA_GRID at ``delta``.

    The same as ``np.interp(delta, DELTA_GRID, values, period=1.0)``, without its sort of the grid
    on every call (the plan makes thousands of these).
    """
    u = (delta - DELTA_GRID[0]) / DELTA_STEP
    below = np.floor(u)
    frac = u - below
    i = below.astype(np.intp) % values.size
    return values[i] * (1.0 - frac) + values[(i + 1) % values.size] * frac


def averaged_curve(
    curves: list[GrowthCurve], order: int, profile: SpeedProfile, cache: dict | None
) -> np.ndarray | None:
    """The speed-averaged growth curve on DELTA_GRID that serves ``order`` (None where it cannot grow)."""
    curve = next((c for c in curves if c.serves(order)), None)
    if curve is None or not curve.grows or order > WearSettings().filter_max_order or order < 1:
        return None
    key = (id(curve), None if profile.kind == "constant" else order, id(profile))  # constant: one curve for all
    if cache is not None and key in cache:
        return cache[key]
    g = curve.averaged(*profile.detuning_shifts(order, curve.speed_kmh))
    if cache is not None:
        cache[key] = g
    return g


def _cumulative_efolds(growth: np.ndarray, d: np.ndarray) -> np.ndarray:
    """Integral of growth over radius (dr = dD / 2) from the grid's start, along the last axis (NaN as 0)."""
    g0 = np.nan_to_num(growth)
    dd = np.diff(d)
    if g0.dtype != np.float64 or dd.dtype != np.float64:
        steps = np.cumsum(0.5 * (g0[..., 1:] + g0[..., :-1]) * dd / 2.0, axis=-1)
        return np.concatenate((np.zeros(growth.shape[:-1] + (1,)), steps), axis=-1)
    # the same products in the same order, in one buffer (a plan makes 41 x 24,000 of these per family)
    half_sums = np.add(g0[..., 1:], g0[..., :-1])
    half_sums *= 0.5
    half_sums *= dd
    half_sums /= 2.0
    out = np.empty(growth.shape)
    out[..., 0] = 0.0
    np.cumsum(half_sums, axis=-1, out=out[..., 1:])
    return out


def family_growth(
    vehicle: VehicleParameters,
    curves: GrowthCurve | Sequence[GrowthCurve],
    diameters_mm: np.ndarray,
    *,
    profile: SpeedProfile | None = None,
    fixed_frequency_hz: float | None = None,
    averaged_cache: dict | None = None,
) -> FamilyGrowth:
    """Evaluate a family's effective growth over ``diameters_mm`` (ascending) at the curves' speed.

    ``averaged_cache`` (a dict) keeps the speed-averaged curves between calls that differ only in f2.

    ``curves`` are the family's curves at one speed (one for k = 1; the coincident and the
    between curve for k = 2, 3): each order is read off the curve of its class.
    """
    curves = [curves] if isinstance(curves, GrowthCurve) else list(curves)
    first = curves[0]
    profile = constant_speed() if profile is None else profile
    f = fixed_frequency_hz if fixed_frequency_hz else first.model_frequency_hz
    d = np.asarray(diameters_mm, dtype=float)
    kn = first.family * np.asarray(order_ratio(vehicle, first.speed_ms, d / 1e3, f))
    orders = np.rint(kn).astype(int)
    detunings = kn - orders
    growth = np.full(d.shape, np.nan)
    # the order is constant over runs of the grid (k n rises with the diameter): one slice per order
    starts = np.concatenate(([0], np.flatnonzero(np.diff(orders)) + 1))
    stops = np.append(starts[1:], orders.size)
    for start, stop in zip(starts, stops, strict=True):
        g = averaged_curve(curves, int(orders[start]), profile, averaged_cache)
        if g is not None:
            growth[start:stop] = _periodic_interp(detunings[start:stop], g)
    cumulative = _cumulative_efolds(growth, d)
    return FamilyGrowth(first.speed_kmh, first.family, curves, f, d, orders, detunings, growth, cumulative)


def family_growth_scenarios(
    vehicle: VehicleParameters,
    curves: Sequence[GrowthCurve],
    diameters_mm: np.ndarray,
    frequencies_hz: np.ndarray,
    *,
    profile: SpeedProfile | None = None,
    averaged_cache: dict | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """:func:`family_growth` for many values of f2 at once: (growth, cumulative e-folds), each of
    shape (len(frequencies_hz), len(diameters_mm)) [1/mm, -]; row s equals
    ``family_growth(..., fixed_frequency_hz=frequencies_hz[s])``'s growth and cumulative_efolds.
    """
    curves = list(curves)
    first = curves[0]
    profile = constant_speed() if profile is None else profile
    d = np.asarray(diameters_mm, dtype=float)
    f = np.asarray(frequencies_hz, dtype=float)[:, np.newaxis]
    kn = first.family * np.asarray(order_ratio(vehicle, first.speed_ms, d / 1e3, f))
    orders = np.rint(kn).astype(int)
    detunings = kn - orders
    lowest = int(orders.min())
    table = np.full((int(orders.max()) - lowest + 1, DELTA_GRID.size), np.nan)
    for m in range(lowest, lowest + table.shape[0]):
        g = averaged_curve(curves, m, profile, averaged_cache)
        if g is not None:
            table[m - lowest] = g
    # _periodic_interp on every row at once, each point reading the curve of its order (the same
    # operations in place: a plan makes 41 x 24,000 of these per family, level and belief)
    frac = np.subtract(detunings, DELTA_GRID[0], out=detunings)
    frac /= DELTA_STEP
    below = np.floor(frac)
    frac -= below
    i = below.astype(np.intp)
    i %= DELTA_GRID.size
    # each point's two neighbours on its order's curve, gathered from the flat table (a third of the time
    # of a two-axis gather; the same values)
    flat = table.ravel()
    base = orders
    base -= lowest
    base *= DELTA_GRID.size
    j = i + 1
    j %= DELTA_GRID.size
    j += base
    i += base
    growth = flat.take(i)
    growth *= 1.0 - frac
    upper = flat.take(j)
    upper *= frac
    growth += upper
    return growth, _cumulative_efolds(growth, d)

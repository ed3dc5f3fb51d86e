"""Integer division over the wheel life and model-derived risk windows (Section 5.1).

For a speed level v the order ratio is n(D) = f2 pi D cos(psi) / v (eq. 20). The wear carries f2
and its harmonics, so polygon order m of family k (k = 1, 2, 3: orders n, 2n, 3n) is centred
where k n = m, at D = m v / (k pi f2 cos psi). How wide the risky interval around it is comes
from the model:

1. **Growth against detuning** (:mod:`wheelmaint.wear.curves`). At the speed level the growth
   of a seeded polygon is measured from the coupled model with wear feedback on a grid of the
   family's detunings delta = k n - m and stated in e-folds per mm of radial wear; one curve serves
   every order of its class (for k = 2, 3: orders coincident with an integer n, and orders
   between). The curves come from a growth atlas where one covers the speed
   (:mod:`wheelmaint.atlas.store`), and are measured otherwise.
2. **Speed profile.** In service the speed is distributed about the level
   (:class:`~wheelmaint.fleet.speed.SpeedProfile`), and delta with it (by about -m dv / v).
   Growth in e-folds adds up over the running, so the effective growth is g averaged over the
   profile: a convolution in delta, one per order.
3. **Window.** A window is an interval of diameters where the effective growth exceeds the
   threshold (default 0: a polygon grows instead of being worn away). Every interval of every
   family over the life is listed.
4. **Diameter drift.** Natural wear moves the wheel through the window: it spends
   ``width / (2 x radial wear rate)`` of running in it and gains ``integral of g_eff dr`` e-folds.

A measured fixed frequency (``fixed_frequency_hz``) moves the centres; the growth curve keeps its
shape in delta. The same evaluation (:class:`~wheelmaint.fleet.diameter_growth.FamilyGrowth`) serves the
windows, the risk of each wheelset and the plan, so that they cannot disagree.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd

from ..errors import InputError
from ..fleet.defaults import LIMIT_DIAMETER_MM, NEW_DIAMETER_MM, RADIUS_LOSS_MM_PER_10K_KM, RiskThresholds
from ..fleet.diameter_growth import DIAMETER_STEP_MM, FamilyGrowth, family_growth
from ..fleet.speed import SpeedProfile, constant_speed
from ..laws.names import DEFAULT_WEAR_LAW
from ..model.kinematics import diameter_for_order, order_ratio
from ..parameters import VehicleParameters
from ..wear.curves import GrowthCurve, group_curves
from ..wear.evolution import WearSettings

__all__ = [
    "windows_by_reading",
    "Window",
    "life_windows",
    "windows_table",
    "window_sensitivity",
    "SENSITIVITY_VARIATIONS_KMH",
]

#: How far beyond the wheel life the evaluation runs, so that windows cut by the life's ends are
#: found whole [mm].
_LIFE_MARGIN_MM = 15.0
#: Speed variations of the sensitivity table [km/h].
SENSITIVITY_VARIATIONS_KMH = (0.0, 0.5, 1.0, 2.0, 3.0)


@dataclass(frozen=True)
class Window:
    """A polygon window at one speed level, or an order of the life with none.

    speed_kmh [km/h]; family k and polygon order m; centre_diameter_mm where k n = m [mm];
    from_mm / to_mm the interval where the effective growth exceeds the threshold (NaN when the
    order has no window) [mm]; peak_efolds_per_mm the largest growth in it [1/mm]; efolds_gained
    while natural wear carries the wheel through [-]; km_to_wear_through that running [km].
    """

    speed_kmh: float
    order: int
    centre_diameter_mm: float
    from_mm: float
    to_mm: float
    peak_efolds_per_mm: float
    efolds_gained: float
    km_to_wear_through: float
    status: str
    family: int = 1

    @property
    def has_window(self) -> bool:
        return math.isfinite(self.from_mm)


def _crossing(d: np.ndarray, g: np.ndarray, i: int, j: int, threshold: float) -> float:
    """Diameter between grid points i and j where g crosses the threshold (linear)."""
    gi, gj = g[i], g[j]
    if not (np.isfinite(gi) and np.isfinite(gj)) or gi == gj:
        return float(0.5 * (d[i] + d[j]))
    return float(d[i] + (threshold - gi) / (gj - gi) * (d[j] - d[i]))


def _intervals(fg: FamilyGrowth, threshold: float) -> list[tuple[float, float, int, float, float]]:
    """(from_mm, to_mm, order at the peak, peak growth, e-folds gained) of each interval above threshold."""
    d, g = fg.diameters_mm, fg.growth
    above = np.nan_to_num(g, nan=-np.inf) > threshold
    if not above.any():
        return []
    edges = np.flatnonzero(np.diff(np.concatenate(([0], above.astype(np.int8), [0]))))
    out = []
    for start, stop in zip(edges[::2], edges[1::2], strict=True):  # above[start:stop]
        lo = d[start] if start == 0 else _crossing(d, g, start - 1, start, threshold)
        hi = d[stop - 1] if stop == d.size else _crossing(d, g, stop - 1, stop, threshold)
        peak = start + int(np.argmax(g[start:stop]))
        gained = float(np.interp(hi, d, fg.cumulative_efolds) - np.interp(lo, d, fg.cumulative_efolds))
        out.append((lo, hi, int(fg.orders[peak]), float(g[peak]), gained))
    return out


def _life_grid(new_mm: float, limit_mm: float) -> np.ndarray:
    lo, hi = limit_mm - _LIFE_MARGIN_MM, new_mm + _LIFE_MARGIN_MM
    return np.arange(lo, hi + 0.5 * DIAMETER_STEP_MM, DIAMETER_STEP_MM)


def family_windows(
    vehicle: VehicleParameters,
    fg: FamilyGrowth,
    *,
    new_diameter_mm: float,
    limit_diameter_mm: float,
    radial_wear_mm_per_10k_km: float,
    threshold_efolds_per_mm: float,
    profile_label: str,
) -> list[Window]:
    """The windows of one family at one level over the life, plus a row for each order without one."""
    k, v = fg.family, fg.curves[0].speed_ms
    speed_kmh = fg.speed_kmh
    centre = lambda m: float(diameter_for_order(vehicle, v, m / k, fg.frequency_hz)) * 1e3  # noqa: E731
    n_low = order_ratio(vehicle, v, limit_diameter_mm / 1e3, fg.frequency_hz)
    n_high = order_ratio(vehicle, v, new_diameter_mm / 1e3, fg.frequency_hz)
    orders = range(int(math.ceil(k * n_low)), int(math.floor(k * n_high)) + 1)
    nan = float("nan")
    out: list[Window] = []
    if not fg.in_band:
        status = "outside the Hopf band: no self-excited vibration, no polygon growth"
        return [Window(speed_kmh, m, centre(m), nan, nan, nan, 0.0, nan, status, k) for m in orders]
    filter_order = WearSettings().filter_max_order
    found = [
        w for w in _intervals(fg, threshold_efolds_per_mm) if w[1] >= limit_diameter_mm and w[0] <= new_diameter_mm
    ]
    for lo, hi, m, peak, gained in found:
        km = 0.5 * (hi - lo) / radial_wear_mm_per_10k_km * 1e4
        out.append(Window(speed_kmh, m, centre(m), lo, hi, peak, gained, km, "growth window", k))
    with_window = {w.order for w in out}
    for m in orders:
        if m in with_window:
            continue
        curve = next((c for c in fg.curves if c.serves(m)), fg.curves[0])
        if m > filter_order or not curve.resolved:
            status = f"above the profile filter (order > {filter_order}): the contact patch smooths it"
        else:
            status = f"no growth window: at {profile_label} the polygon is worn away faster than it grows"
        out.append(Window(speed_kmh, m, centre(m), nan, nan, nan, 0.0, nan, status, k))
    return sorted(out, key=lambda w: (-w.centre_diameter_mm, w.from_mm if w.has_window else np.inf))


def life_windows(
    vehicle: VehicleParameters,
    curves: Sequence[GrowthCurve],
    *,
    new_diameter_mm: float = NEW_DIAMETER_MM,
    limit_diameter_mm: float = LIMIT_DIAMETER_MM,
    profile: SpeedProfile | None = None,
    radial_wear_mm_per_10k_km: float = RADIUS_LOSS_MM_PER_10K_KM,
    threshold_efolds_per_mm: float = 0.0,
    fixed_frequency_hz: float | None = None,
) -> list[Window]:
    """Every window of every family at each level over the life, and the orders of the life with none."""
    if not limit_diameter_mm < new_diameter_mm:
        raise InputError(
            f"limit diameter ({limit_diameter_mm:g} mm) must be below the new diameter ({new_diameter_mm:g} mm)"
        )
    if not radial_wear_mm_per_10k_km > 0:
        raise InputError(f"radial wear rate must be > 0 mm/10,000 km, got {radial_wear_mm_per_10k_km:g}")
    profile = constant_speed() if profile is None else profile
    grid = _life_grid(new_diameter_mm, limit_diameter_mm)
    windows = []
    for group in group_curves(curves):
        fg = family_growth(vehicle, group, grid, profile=profile, fixed_frequency_hz=fixed_frequency_hz)
        windows += family_windows(
            vehicle,
            fg,
            new_diameter_mm=new_diameter_mm,
            limit_diameter_mm=limit_diameter_mm,
            radial_wear_mm_per_10k_km=radial_wear_mm_per_10k_km,
            threshold_efolds_per_mm=threshold_efolds_per_mm,
            profile_label=profile.label,
        )
    return windows


WINDOW_COLUMNS = (
    "speed_kmh",
    "family",
    "order",
    "centre_diameter_mm",
    "window_from_mm",
    "window_to_mm",
    "window_width_mm",
    "peak_growth_efolds_per_mm",
    "efolds_gained_crossing",
    "km_to_wear_through",
    "risk",
    "status",
    "wear_law",
    "speed_profile",
    "threshold_efolds_per_mm",
    "high_risk_efolds_per_mm",
)


def windows_table(
    windows: Sequence[Window],
    *,
    thresholds: RiskThresholds = RiskThresholds(),
    wear_law: str = DEFAULT_WEAR_LAW,
    profile: SpeedProfile | None = None,
) -> pd.DataFrame:
    """The life table of windows: one row per level, family and window (or order without one).

    ``risk`` is "high" where the window's peak growth reaches ``thresholds.high_efolds_per_mm``,
    "medium" for any other window, "low" for an order without one. Every row carries the wear law,
    the speed profile and the thresholds it was made with.
    """
    profile = constant_speed() if profile is None else profile
    rows = [
        {
            "speed_kmh": w.speed_kmh,
            "family": w.family,
            "order": w.order,
            "centre_diameter_mm": w.centre_diameter_mm,
            "window_from_mm": w.from_mm,
            "window_to_mm": w.to_mm,
            "window_width_mm": w.to_mm - w.from_mm,
            "peak_growth_efolds_per_mm": w.peak_efolds_per_mm,
            "efolds_gained_crossing": w.efolds_gained,
            "km_to_wear_through": w.km_to_wear_through,
            "risk": "high"
            if w.has_window and w.peak_efolds_per_mm >= thresholds.high_efolds_per_mm
            else ("medium" if w.has_window else "low"),
            "status": w.status,
            "wear_law": wear_law,
            "speed_profile": profile.label,
            "threshold_efolds_per_mm": thresholds.medium_efolds_per_mm,
            "high_risk_efolds_per_mm": thresholds.high_efolds_per_mm,
        }
        for w in windows
    ]
    return pd.DataFrame(rows, columns=list(WINDOW_COLUMNS))


def window_sensitivity(
    vehicle: VehicleParameters,
    curves_by_law: Mapping[str, Sequence[GrowthCurve]],
    *,
    variations_kmh: Sequence[float] = SENSITIVITY_VARIATIONS_KMH,
    new_diameter_mm: float = NEW_DIAMETER_MM,
    limit_diameter_mm: float = LIMIT_DIAMETER_MM,
    threshold_efolds_per_mm: float = 0.0,
    thresholds: RiskThresholds = RiskThresholds(),
    fixed_frequency_hz: float | None = None,
) -> pd.DataFrame:
    """Window edges under each wear law for each uniform speed variation: how robust a window is.

    One row per law, speed level, speed variation and window (orders without a window at a
    variation are left out; a level and variation with no window at all get one row saying so).
    """
    rows = []
    for law, curves in curves_by_law.items():
        for dv in variations_kmh:
            profile = SpeedProfile.uniform(dv)
            found = life_windows(
                vehicle,
                curves,
                new_diameter_mm=new_diameter_mm,
                limit_diameter_mm=limit_diameter_mm,
                profile=profile,
                threshold_efolds_per_mm=threshold_efolds_per_mm,
                fixed_frequency_hz=fixed_frequency_hz,
            )
            for speed in sorted({c.speed_kmh for c in curves}, reverse=True):
                at = [w for w in found if w.speed_kmh == speed and w.has_window]
                for w in at:
                    rows.append(_sensitivity_row(law, speed, dv, w, thresholds))
                if not at:
                    rows.append(_sensitivity_row(law, speed, dv, None, thresholds))
    return pd.DataFrame(rows)


def _sensitivity_row(law, speed, dv, w: Window | None, thresholds: RiskThresholds) -> dict:
    nan = float("nan")
    return {
        "wear_law": law,
        "speed_kmh": speed,
        "speed_variation_kmh": dv,
        "family": w.family if w else 0,
        "order": w.order if w else 0,
        "window_from_mm": w.from_mm if w else nan,
        "window_to_mm": w.to_mm if w else nan,
        "window_width_mm": (w.to_mm - w.from_mm) if w else nan,
        "peak_growth_efolds_per_mm": w.peak_efolds_per_mm if w else nan,
        "risk": ("high" if w.peak_efolds_per_mm >= thresholds.high_efolds_per_mm else "medium") if w else "none",
    }


def windows_by_reading(tables: dict[str, tuple[VehicleParameters, pd.DataFrame]]) -> pd.DataFrame:
    """The windows tables of several parameter sets (readings of the lateral modal mass) in one table.

    Parameters
    ----------
    tables : dict
        {name: (parameter set, its windows table as :func:`~wheelmaint.planning.planner.compute_windows`
        returns it)}, the first the reference.

    Returns
    -------
    DataFrame
        ``vehicle``, ``reading_rank`` (0 for the reference, then in the order given),
        ``lateral_modal_mass_kg``, ``lateral_stiffness_MN_per_m``, then the windows columns; sorted by
        level, family, order and diameter so that each order's windows under every reading sit together.
    """
    frames = []
    for rank, (name, (vehicle, table)) in enumerate(tables.items()):
        frame = table.copy()
        frame.insert(0, "lateral_stiffness_MN_per_m", vehicle.value_in_yaml_units("lateral_stiffness_MN_per_m"))
        frame.insert(0, "lateral_modal_mass_kg", vehicle.value_in_yaml_units("lateral_modal_mass_kg"))
        frame.insert(0, "reading_rank", rank)
        frame.insert(0, "vehicle", name)
        frames.append(frame)
    out = pd.concat(frames, ignore_index=True)
    levels = list(dict.fromkeys(out["speed_kmh"]))
    out["_level"] = out["speed_kmh"].map({v: i for i, v in enumerate(levels)})
    out = out.sort_values(["_level", "family", "order", "reading_rank", "window_from_mm"], kind="stable")
    return out.drop(columns=["_level"]).reset_index(drop=True)

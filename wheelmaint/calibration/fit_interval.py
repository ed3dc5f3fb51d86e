"""The systematic part of the f2 fit's interval and the wear-law comparison that can widen it.

The window edges' position in detuning is known to :data:`DETUNING_SHIFT_SD` (the atlas's resolution near
the integer), which moves f2 by f2 x that / n (:func:`_systematic_sd_hz`); where the atlas holds both wear laws
the campaign is fitted under each and, when they cannot be told apart, the interval reaches the other law's
best f2 (:func:`_compare_laws`, :func:`_widen_for_law`). Split out of ``fitting.py``.
"""

from __future__ import annotations

import math

import numpy as np

from ..atlas.store import curves_for
from ..laws.wear import WEAR_LAWS
from ..model.kinematics import order_ratio
from ..parameters import VehicleParameters
from .likelihood_profile import DECISIVE_LIKELIHOOD_RATIO
from .wear_paths import WearPaths, _paths, blur_diameter

__all__ = [
    "DETUNING_SHIFT_SD",
]

#: sd of the window edges' position in detuning k n - m (the systematic part of the interval).
DETUNING_SHIFT_SD = 0.004


def _systematic_sd_hz(vehicle: VehicleParameters, paths: WearPaths, f_hz: float) -> dict:
    """The f2 uncertainty from the window edges' detuning: a shift s of the curves in k n - m moves f2 by
    f2 s / m (m the order), taken at the campaign's median order n (family n: the largest)."""
    n = order_ratio(vehicle, paths.speeds_kmh / 3.6, paths.end_mm / 1e3, f_hz)
    order = float(np.median(n))
    sd = f_hz * DETUNING_SHIFT_SD / order
    return {
        "detuning_shift_sd": DETUNING_SHIFT_SD,
        "median_order": round(order, 2),
        "sd_hz": round(sd, 4),
        "source": "the atlas's curves are measured at detunings 0.0025-0.05 apart near the integer and "
        "interpolated between: the window edges are known to about 0.004 in k n - m",
    }


def _widen_for_law(comparison: dict, low: float, high: float) -> tuple[float, float] | None:
    """The interval widened to the other law's best f2 when the data cannot tell the laws apart."""
    if not comparison.get("compared") or comparison.get("better_wear_law") is not None:
        return None
    values = list(comparison["best_fixed_frequency_hz"].values())
    new = (min(low, *values), max(high, *values))
    return new if new != (low, high) else None


def _compare_laws(
    vehicle, measurements, rows, levels, wear_law, curve_set, grid, profile, rate, model, ll, enabled
) -> tuple[dict, dict[str, np.ndarray]]:
    others = [law for law in WEAR_LAWS if law != wear_law]
    atlas = curve_set.atlas
    if not enabled:
        return {"compared": False, "reason": "not asked for"}, {}
    if atlas is None or curve_set.measured:
        return {"compared": False, "reason": "the growth curves were not all from an atlas"}, {}
    missing = [law for law in others if not all(atlas.covers(v, law) for v in levels)]
    if missing:
        return {"compared": False, "reason": f"the atlas does not hold the '{missing[0]}' law at these levels"}, {}
    results = {wear_law: ll}
    for law in others:
        other_set = curves_for(vehicle, levels, wear_law=law, atlas=atlas, settings=atlas.settings)
        paths = _paths(vehicle, other_set, measurements, rows, grid, profile, rate)
        values = paths.log_likelihood(measurements.amplitudes_db[rows], grid, model)
        results[law] = blur_diameter(values, grid, paths.end_mm, model.diameter_sd_mm).sum(axis=0)
    best = {law: float(values.max()) for law, values in results.items()}
    ranked = sorted(best, key=best.get, reverse=True)  # type: ignore[arg-type]
    ratio = best[ranked[0]] - best[ranked[1]]
    decisive = ratio >= math.log(DECISIVE_LIKELIHOOD_RATIO)
    verdict = (
        f"the '{ranked[0]}' law explains the data better"
        if decisive
        else f"cannot tell the wear laws apart (likelihood ratio below {DECISIVE_LIKELIHOOD_RATIO:g})"
    )
    comparison = {
        "compared": True,
        "better_wear_law": ranked[0] if decisive else None,
        "verdict": verdict,
        "ln_likelihood_ratio": round(best[wear_law] - best[[law for law in ranked if law != wear_law][0]], 3),
        "ln_likelihood_ratio_of": f"{wear_law} over {others[0]}",
        "best_fixed_frequency_hz": {law: round(float(grid[int(np.argmax(v))]), 3) for law, v in results.items()},
    }
    return comparison, {law: v for law, v in results.items() if law != wear_law}

"""What the f2 fit checks about itself: the wheelset bootstrap, the profile's shape, the
posterior-predictive check, the growth scale's profile and the campaign's sizing.

Pure functions of the fit's arrays (:func:`~wheelmaint.calibration.fitting.fit_frequency` calls them),
each returning what ``fit.json`` reports.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
from scipy.special import ndtri

from .observation import ObservationModel

__all__ = [
    "BOOTSTRAP_RESAMPLES",
    "MULTIMODAL_SHARE",
    "bootstrap_frequencies",
    "campaign_sizing",
    "planned_half_width_hz",
    "growth_scale_summary",
    "predictive_check",
    "profile_shape",
]

#: Resamples of the wheelset bootstrap.
BOOTSTRAP_RESAMPLES = 300
#: A second cluster of bootstrap estimates holding at least this share makes the profile multi-modal.
MULTIMODAL_SHARE = 0.10
#: Bootstrap estimates further apart than this are separate clusters [Hz].
CLUSTER_GAP_HZ = 1.0
#: Replicate campaigns of the posterior-predictive check.
PREDICTIVE_REPLICATES = 40
_Z90 = float(ndtri(0.95))


def bootstrap_frequencies(per_wheelset: np.ndarray, grid: np.ndarray, seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """Best f2 [Hz] and best growth-scale index of each resample of the wheelsets.

    ``per_wheelset`` is (scales x wheelsets x f2) of ln L. Each resample weights the wheelsets by
    Poisson(1) counts (the bootstrap of a sum) and takes the maximum over scale and f2: the spread of
    those maxima is the estimate's spread when the model is not exactly right (the sandwich variance
    of a misspecified likelihood), which the curvature of the profile alone does not show.
    """
    rng = np.random.default_rng(seed)
    scales, wheelsets, count = per_wheelset.shape
    weights = rng.poisson(1.0, (BOOTSTRAP_RESAMPLES, wheelsets)).astype(float)
    totals = np.einsum("bw,swf->bsf", weights, per_wheelset, optimize=True).reshape(BOOTSTRAP_RESAMPLES, -1)
    flat = np.argmax(totals, axis=1)
    return grid[flat % count], flat // count


def _clusters(values: np.ndarray) -> list[np.ndarray]:
    ordered = np.sort(values)
    cuts = np.flatnonzero(np.diff(ordered) > CLUSTER_GAP_HZ) + 1
    return np.split(ordered, cuts)


def profile_shape(
    grid: np.ndarray, ll: np.ndarray, boot_hz: np.ndarray, profile_interval: tuple[float, float], best_hz: float
) -> dict:
    """Smooth, rugged or multi-modal: local maxima of the profile near the estimate and the bootstrap's clusters.

    ``verdict`` is "smooth" (the bootstrap agrees with the profile), "rugged" (local maxima or a
    bootstrap spread wider than the profile interval: the interval is widened to the bootstrap's) or
    "multimodal" (a second cluster of bootstrap estimates more than 1 Hz away holds at least
    :data:`MULTIMODAL_SHARE` of them: refused).
    """
    low, high = profile_interval
    near = (grid >= best_hz - 3.0) & (grid <= best_hz + 3.0)
    inner = np.flatnonzero(near[1:-1] & (ll[1:-1] > ll[:-2]) & (ll[1:-1] >= ll[2:])) + 1
    strong = [int(i) for i in inner if ll[i] >= ll.max() - math.log(100.0)]
    clusters = _clusters(boot_hz)
    shares = sorted((c.size / boot_hz.size for c in clusters), reverse=True)
    q_low, q_high = (float(v) for v in np.percentile(boot_hz, [5.0, 95.0]))
    if len(shares) > 1 and shares[1] >= MULTIMODAL_SHARE:
        verdict = "multimodal"
    elif q_low < low - 1e-9 or q_high > high + 1e-9 or len(strong) > 1:
        verdict = "rugged"
    else:
        verdict = "smooth"
    return {
        "verdict": verdict,
        "local_maxima_within_3_hz": len(strong),
        "bootstrap_resamples": int(boot_hz.size),
        "bootstrap_low_hz": round(q_low, 3),
        "bootstrap_high_hz": round(q_high, 3),
        "bootstrap_sd_hz": round(float(np.std(boot_hz)), 4),
        "bootstrap_clusters": [
            {
                "from_hz": round(float(c[0]), 3),
                "to_hz": round(float(c[-1]), 3),
                "share": round(c.size / boot_hz.size, 3),
            }
            for c in clusters
        ],
    }


def predictive_check(
    model: ObservationModel,
    amplitudes_db: np.ndarray,
    efolds: np.ndarray,
    drawdown: np.ndarray,
    speeds_kmh: np.ndarray,
    seed: int = 0,
) -> tuple[pd.DataFrame, dict]:
    """The observed amplitudes against the fitted model, per level and order.

    For each level and order: the median measured amplitude, and the 5-95 % range of that median
    over :data:`PREDICTIVE_REPLICATES` campaigns drawn from the fitted model at the fitted f2
    (same wheelsets, same wear paths). About 10 % of cells fall outside by chance; many more say the
    model does not describe these spectra.
    """
    rng = np.random.default_rng(seed)
    rows = []
    for level in np.unique(speeds_kmh):
        at = speeds_kmh == level
        y, e, d = amplitudes_db[at], efolds[at], drawdown[at]
        medians = np.array([np.median(model.predictive(e, d, rng), axis=0) for _ in range(PREDICTIVE_REPLICATES)])
        low, mid, high = np.percentile(medians, [5.0, 50.0, 95.0], axis=0)
        observed = np.median(y, axis=0)
        spread = np.maximum(np.std(medians, axis=0), 0.05)
        for j in range(y.shape[1]):
            rows.append(
                {
                    "speed_kmh": float(level),
                    "order": j + 1,
                    "wheelsets": int(at.sum()),
                    "observed_median_db": float(observed[j]),
                    "predicted_median_db": float(mid[j]),
                    "predicted_low_db": float(low[j]),
                    "predicted_high_db": float(high[j]),
                    "z": float((observed[j] - mid[j]) / spread[j]),
                    "outside": bool(observed[j] < low[j] - 0.05 or observed[j] > high[j] + 0.05),
                }
            )
    table = pd.DataFrame(rows)
    worst = table.reindex(table["z"].abs().sort_values(ascending=False).index).head(5)
    summary = {
        "cells": int(len(table)),
        "outside_5_95": int(table["outside"].sum()),
        "share_outside": round(float(table["outside"].mean()), 3),
        "expected_share_outside": 0.1,
        "worst": [
            {
                "speed_kmh": r.speed_kmh,
                "order": int(r.order),
                "observed_median_db": round(r.observed_median_db, 2),
                "predicted_median_db": round(r.predicted_median_db, 2),
            }
            for r in worst.itertuples()
        ],
    }
    return table, summary


def growth_scale_summary(scales: np.ndarray, ll: np.ndarray, level: float) -> dict:
    """The growth scale's estimate and interval from its profile ln L (``level``: the ln L drop at the
    interval's edges). Linear interpolation between the scanned scales; an edge of the scan is reported
    as a bound."""
    best = int(np.argmax(ll))
    top = float(ll[best])
    inside = np.flatnonzero(ll >= top - level)

    def edge(i: int, j: int) -> float:
        if j < 0 or j >= scales.size:
            return float(scales[i])
        t = (ll[i] - (top - level)) / (ll[i] - ll[j]) if ll[i] != ll[j] else 0.0
        return float(scales[i] + t * (scales[j] - scales[i]))

    lo, hi = int(inside.min()), int(inside.max())
    return {
        "value": round(float(scales[best]), 3),
        "low": round(edge(lo, lo - 1), 3),
        "high": round(edge(hi, hi + 1), 3),
        "at_scan_edge": bool(lo == 0 or hi == scales.size - 1),
        "scales": [round(float(s), 4) for s in scales],
        "profile_ln_likelihood": [round(float(v), 3) for v in ll],
        "note": "multiplier on the atlas's growth curves (e-folds), estimated jointly with f2: 1.0 is the "
        "atlas's reading; the window width scales about as 1 / (lateral modal mass)",
    }


def campaign_sizing(
    wheelsets: int,
    statistical_half_hz: float,
    systematic_half_hz: float,
    information: pd.DataFrame,
    targets_hz: tuple[float, ...] = (0.1, 0.3),
) -> dict:
    """How many wheelsets would bring the 90 % half-width to each target, and where to measure them.

    The statistical half-width falls as 1 / sqrt(wheelsets) (each wheelset's information adds); the
    systematic part (the model's own uncertainty: the window edges' detuning) does not. ``information``
    has a row per used wheelset with speed_kmh, diameter_mm and information (its ln L curvature at the
    estimate); the bins of 10 mm with the most information per wheelset are where to measure.
    """
    table = information.copy()
    table["diameter_bin_mm"] = (np.floor(table["diameter_mm"] / 10.0) * 10.0).astype(int)
    bins = table.groupby(["speed_kmh", "diameter_bin_mm"])["information"].agg(["mean", "size"]).reset_index()
    bins = bins.sort_values("mean", ascending=False)
    best_bins = [
        {
            "speed_kmh": float(r.speed_kmh),
            "diameter_from_mm": int(r.diameter_bin_mm),
            "diameter_to_mm": int(r.diameter_bin_mm) + 10,
            "relative_information": round(float(r.mean / max(table["information"].mean(), 1e-12)), 2),
        }
        for r in bins.head(4).itertuples()
    ]
    mean_info = float(table["information"].mean())
    top_info = float(np.mean([b["relative_information"] for b in best_bins])) * mean_info if best_bins else 0.0
    out = []
    for target in targets_hz:
        if target <= systematic_half_hz:
            out.append(
                {
                    "half_width_hz": target,
                    "reachable": False,
                    "why": f"the model's own uncertainty alone is +-{systematic_half_hz:.2f} Hz (90 %): more "
                    "wheelsets do not narrow it",
                }
            )
            continue
        needed_stat = math.sqrt(target**2 - systematic_half_hz**2)
        factor = (statistical_half_hz / needed_stat) ** 2
        like_these = int(math.ceil(wheelsets * factor))
        chosen = int(math.ceil(wheelsets * factor * mean_info / top_info)) if top_info > 0 else like_these
        out.append(
            {
                "half_width_hz": target,
                "reachable": True,
                "wheelsets_like_these": max(like_these, 1),
                "wheelsets_in_the_best_bins": max(chosen, 1),
            }
        )
    return {
        "current": {
            "wheelsets": wheelsets,
            "statistical_half_width_hz": round(statistical_half_hz, 3),
            "systematic_half_width_hz": round(systematic_half_hz, 3),
        },
        "targets": out,
        "best_bins": best_bins,
        "rule": "statistical half-width ~ 1 / sqrt(wheelsets); systematic part fixed; wheelsets of the best "
        "bins count by their information relative to the campaign's mean",
    }


#: The largest campaign :func:`planned_half_width_hz` sizes [wheelsets] (``--plan-campaign``).
MAX_PLANNED_WHEELSETS = 1_000_000


def check_planned_campaign(wheelsets: int | None) -> None:
    """Refuse a planned campaign size outside 1 .. :data:`MAX_PLANNED_WHEELSETS` (None: none planned).

    Raises
    ------
    InputError
        Naming the option, ``--plan-campaign``; checked before the fit, which takes minutes.
    """
    from ..errors import InputError

    if wheelsets is not None and not 1 <= wheelsets <= MAX_PLANNED_WHEELSETS:
        raise InputError(f"--plan-campaign must be 1..{MAX_PLANNED_WHEELSETS:,} wheelsets, got {wheelsets}")


def planned_half_width_hz(sizing: dict, wheelsets: int) -> dict:
    """The 90 % half-width [Hz] a campaign of ``wheelsets`` would give, like the fitted one's wheelsets and in
    its best bins (:func:`campaign_sizing`'s rule)."""
    if wheelsets < 1:
        raise ValueError("a campaign needs at least one wheelset")
    current = sizing["current"]
    stat, sys_half, now = (
        current["statistical_half_width_hz"],
        current["systematic_half_width_hz"],
        current["wheelsets"],
    )
    gain = float(np.mean([b["relative_information"] for b in sizing["best_bins"]])) if sizing["best_bins"] else 1.0
    like = math.hypot(stat * math.sqrt(now / wheelsets), sys_half)
    best = math.hypot(stat * math.sqrt(now / (wheelsets * max(gain, 1e-9))), sys_half)
    return {
        "wheelsets": int(wheelsets),
        "half_width_like_these_hz": round(like, 3),
        "half_width_in_the_best_bins_hz": round(best, 3),
    }

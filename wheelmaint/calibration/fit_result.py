"""The f2 fit's result, :class:`FrequencyFit`, and the tables it carries (profile, used and rejected rows).

Split out of ``fitting.py``; :class:`FrequencyFit` stays importable from there.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from ..atlas.store import CurveSet
from ..fleet.defaults import RADIUS_LOSS_MM_PER_10K_KM
from .likelihood_profile import CONFIDENCE, FrequencyScan
from .measurements import Measurements
from .observation import ObservationModel
from .wear_paths import WearPaths

__all__ = [
    "FrequencyFit",
]


@dataclass(frozen=True)
class FrequencyFit:
    """The fitted f2 and everything it rests on.

    value_hz: the maximum of the profile likelihood [Hz]; low_hz, high_hz: its 90 % interval [Hz];
    sd_hz: the normal sd with that interval, (high - low) / 3.29 [Hz] (what the planner uses as
    value +- sd); profile: the profile table (fixed_frequency_hz, ln_likelihood_<law>,
    ln_likelihood_ratio_to_best, in_interval_90); used: one row per wheelset used; rejected: the
    rows not used and why (line, wheelset_id, reason); law_comparison: which wear law explains the
    data better, or why it was not compared; alias: the best separate f2 and its likelihood ratio
    (None when there is none within the decisive ratio); refusal: why the fit cannot single out
    one f2 (None when it can); quiet_orders: what the orders no family excites showed
    (:func:`calibrated_observation`); wheelset_ln_likelihood: ln L of each used wheelset (rows of
    ``used``) at each f2 of the profile.
    """

    value_hz: float
    low_hz: float
    high_hz: float
    sd_hz: float
    model_frequency_hz: float
    wear_law: str
    profile: pd.DataFrame = field(repr=False)
    used: pd.DataFrame = field(repr=False)
    rejected: pd.DataFrame = field(repr=False)
    law_comparison: dict = field(default_factory=dict)
    alias: dict | None = None
    refusal: str | None = None
    observation: ObservationModel = field(default_factory=ObservationModel)
    scan: FrequencyScan = field(default_factory=FrequencyScan)
    speed_profile: str = ""
    radius_loss_mm_per_10k_km: float = RADIUS_LOSS_MM_PER_10K_KM
    growth_source: str = ""
    source: str = ""
    quiet_orders: dict = field(default_factory=dict)
    wheelset_ln_likelihood: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)), repr=False)
    estimates: dict = field(default_factory=dict)
    growth_scale: dict = field(default_factory=dict)
    wear_rate_spread: dict = field(default_factory=dict)
    interval: dict = field(default_factory=dict)
    profile_shape: dict = field(default_factory=dict)
    predictive: dict = field(default_factory=dict)
    predictive_table: pd.DataFrame = field(default_factory=pd.DataFrame, repr=False)
    signal: dict = field(default_factory=dict)
    convergence: dict = field(default_factory=dict)
    campaign_sizing: dict = field(default_factory=dict)
    reading: dict = field(default_factory=dict)

    @property
    def interval_hz(self) -> tuple[float, float]:
        return (self.low_hz, self.high_hz)

    def as_dict(self) -> dict:
        """What fit.json and ``--json`` carry."""
        grid = self.profile["fixed_frequency_hz"]
        return {
            "fixed_frequency_hz": round(self.value_hz, 3),
            "fixed_frequency_low_hz": round(self.low_hz, 3),
            "fixed_frequency_high_hz": round(self.high_hz, 3),
            "fixed_frequency_sd_hz": round(self.sd_hz, 3),
            "confidence": CONFIDENCE,
            "model_frequency_hz": round(self.model_frequency_hz, 3),
            "wear_law": self.wear_law,
            "measurements_used": int(len(self.used)),
            "measurements_rejected": int(len(self.rejected)),
            "rejected": self.rejected.to_dict(orient="records"),
            "law_comparison": self.law_comparison,
            "alias": self.alias,
            "refusal": self.refusal,
            "scan": {"from_hz": float(grid.iloc[0]), "to_hz": float(grid.iloc[-1]), "step_hz": self.scan.step_hz},
            "observation_model": self.observation.as_dict(),
            "observation_estimates": self.estimates,
            "growth_scale": self.growth_scale,
            "wear_rate_spread": self.wear_rate_spread,
            "interval": self.interval,
            "reading": self.reading,
            "profile_shape": self.profile_shape,
            "predictive_check": self.predictive,
            "signal": self.signal,
            "convergence_record": self.convergence,
            "campaign_sizing": self.campaign_sizing,
            "quiet_orders": self.quiet_orders,
            "speed_profile": self.speed_profile,
            "radius_loss_mm_per_10k_km": self.radius_loss_mm_per_10k_km,
            "growth_source": self.growth_source,
            "source": self.source,
        }


def _information(per_wheelset, grid, best: int, measurements: Measurements, rows, paths: WearPaths) -> pd.DataFrame:
    """Each used wheelset's information on f2: the curvature of its ln L at the estimate (0.2 Hz either side)."""
    k = 4
    lo, hi = max(0, best - k), min(grid.size - 1, best + k)
    h = 0.5 * (grid[hi] - grid[lo])
    curvature = per_wheelset[:, best] - 0.5 * (per_wheelset[:, lo] + per_wheelset[:, hi])
    info = np.maximum(curvature, 0.0) * 2.0 / max(h, 1e-9) ** 2
    index = np.asarray(rows, dtype=int)
    return pd.DataFrame({"speed_kmh": measurements.speeds_kmh[index], "diameter_mm": paths.end_mm, "information": info})


def _convergence_record(curve_set: CurveSet) -> dict:
    atlas = curve_set.atlas
    rows = [] if atlas is None else list(atlas.meta.get("convergence", []))
    big = [r for r in rows if abs(r.get("efolds_per_mm", 0.0)) > 1.0]
    if not big:
        return {"points": len(rows), "note": "no convergence record: the growth scale's estimate carries it"}
    relative = sum(abs(r["difference"]) for r in big) / sum(abs(r["efolds_per_mm"]) for r in big)
    return {
        "points": len(rows),
        "mean_relative_difference": round(float(relative), 4),
        "note": "re-measured atlas points under finer settings; a relative error of the curves is a growth "
        "scale, which the fit estimates (prior 0.4-2.5)",
    }


def _profile_table(grid, ll, law, other_ll, low, high) -> pd.DataFrame:
    table = pd.DataFrame({"fixed_frequency_hz": grid, f"ln_likelihood_{law}": ll})
    for name, values in other_ll.items():
        table[f"ln_likelihood_{name}"] = values
    table["ln_likelihood_ratio_to_best"] = ll - ll.max()
    table["in_interval_90"] = (grid >= low) & (grid <= high)
    return table


def _used_table(measurements: Measurements, rows, paths: WearPaths, ll_best: np.ndarray) -> pd.DataFrame:
    index = np.asarray(rows, dtype=int)
    return pd.DataFrame(
        {
            "line": measurements.lines[index],
            "wheelset_id": measurements.ids[index],
            "speed_kmh": measurements.speeds_kmh[index],
            "diameter_mm": paths.end_mm,
            "diameter_at_reprofile_mm": paths.start_mm,
            "km_since_reprofile": measurements.km_since_reprofile[index],
            "ln_likelihood_at_fit": ll_best,
        }
    )


def _rejected_table(rejected: list[dict]) -> pd.DataFrame:
    table = pd.DataFrame(rejected, columns=["line", "wheelset_id", "reason"])
    return table.sort_values("line", kind="stable").reset_index(drop=True)

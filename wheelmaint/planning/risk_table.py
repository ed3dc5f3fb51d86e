"""``risk.csv``: one row per wheelset and speed level, the model at its diameter now and along its path."""

from __future__ import annotations

import numpy as np
import pandas as pd

from ..model.kinematics import order_ratio, rotation_frequency_hz
from ..units import kmh_to_ms
from .level_paths import _Context, _LevelPaths

# --- risk ----------------------------------------------------------------------------------------


def _risk_table(context: _Context, per_level: dict[float, _LevelPaths], wear_law: str) -> pd.DataFrame:
    fleet = context.fleet
    ws = fleet.wheelsets
    d = ws["diameter_mm"].to_numpy(dtype=float)
    rate = fleet.radius_loss_mm_per_10k_km
    frames = []
    for level, paths in per_level.items():
        evaluation = paths.evaluation
        v = kmh_to_ms(level)
        n = np.asarray(order_ratio(fleet.vehicle, v, d / 1e3, evaluation.nominal_hz))
        nearest = np.rint(n)
        growth, family, worst_order = evaluation.nominal_growth_at(d)
        grows = np.isfinite(growth)
        p_now, p_any = evaluation.probabilities_at(d)
        columns: dict[str, object] = {
            "wheelset_id": ws["id"].to_numpy(),
            "trainset": ws["trainset"].to_numpy(),
            "speed_kmh": level,
            "diameter_mm": d,
            "rotation_hz": rotation_frequency_hz(fleet.vehicle, v, d / 1e3),
            "order_ratio": n,
            "nearest_order": nearest.astype(int),
            "detuning": n - nearest,
            "in_hopf_band": evaluation.in_band,
            "worst_order": np.where(grows, worst_order, 0),
            "worst_family": np.where(grows, family, 0),
            "growth_efolds_per_mm": growth,
        }
        for k, values in evaluation.family_growth_at(d).items():
            columns[f"growth_family{k}_efolds_per_mm"] = values
        columns["growth_um_per_10k_km"] = np.where(
            grows, fleet.risk.reference_polygon_um * np.expm1(np.nan_to_num(growth) * rate), 0.0
        )
        columns["p_high_now"] = p_now
        columns["p_growth_now"] = p_any
        columns["risk"] = evaluation.risk_at(d)
        columns["p_high"] = paths.p_high
        columns["p_growth"] = paths.p_growth
        columns["efolds_over_horizon"] = paths.expected
        columns["efolds_over_horizon_p05"] = paths.low90
        columns["efolds_over_horizon_p95"] = paths.high90
        columns["wear_law"] = wear_law
        frames.append(pd.DataFrame(columns))
    out = pd.concat(frames, ignore_index=True)
    order = {lv: i for i, lv in enumerate(per_level)}
    out["_level"] = out["speed_kmh"].map(order)
    out["_row"] = np.tile(np.arange(len(ws)), len(per_level))
    return out.sort_values(["_row", "_level"]).drop(columns=["_row", "_level"]).reset_index(drop=True)

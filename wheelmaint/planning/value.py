"""The value of a plan: the fleet's remaining life simulated under the plan's policy and under a
window-blind routine, with the same natural wear, turning interval and model growth.

- **plan**: every trainset runs at its recommended level; at every turning each wheelset is turned
  to the window-avoiding target of :mod:`wheelmaint.planning.turning` (bogie and car limits held);
  wheels the plan gives an unscheduled turning get it first.
- **routine**: levels unchanged; every turning removes the routine cut, deeper only where a bogie or
  car mate needs it (the same diameter limits as the plan, blind to the windows).

Both start from today's diameters and run turning cycle after turning cycle (the trainset's next
scheduled turning, then every ``turning.interval_km``) until each wheelset is replaced (its next
turning would leave it below the worn-out limit). Growth is the nominal model's (f2 at its nominal
value, the main wear law): e-folds gained in windows in each interval (growth > 0 only), and the
amplitude a polygon starting at ``risk.reference_polygon_um`` reaches by the turning that ends the
interval (a turning removes it).
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from .turning import forbidden_targets, solve_turning

__all__ = ["value_comparison", "VALUE_COLUMNS"]

VALUE_COLUMNS = (
    "policy",
    "wheelsets",
    "km_run_total",
    "km_run_per_wheelset",
    "diameter_turned_off_mm",
    "km_per_mm_of_diameter",
    "turnings",
    "unscheduled_turnings",
    "efolds_in_windows",
    "efolds_in_windows_per_interval",
    "mean_amplitude_at_turning_um",
    "max_amplitude_at_turning_um",
    "intervals_growing_over_1_efold",
)
_MAX_CYCLES = 200


def value_comparison(result) -> pd.DataFrame:
    """One row per policy (plan, routine) with the figures of :data:`VALUE_COLUMNS`."""
    rows = [{"policy": policy, **_simulate(result, policy)} for policy in ("plan", "routine")]
    return pd.DataFrame(rows, columns=list(VALUE_COLUMNS))


def _simulate(result, policy: str) -> dict:
    fleet = result.fleet
    plan = result.plan
    ws = fleet.wheelsets
    turning = fleet.turning
    drop_per_km = fleet.diameter_drop_per_km()
    interval_drop = turning.interval_km * drop_per_km
    d = ws["diameter_mm"].to_numpy(dtype=float).copy()
    start = d.copy()
    n = d.size
    if policy == "plan":
        level = plan["recommended_speed_kmh"].fillna(plan["current_speed_kmh"]).to_numpy(dtype=float)
    else:
        level = ws["speed_kmh"].to_numpy(dtype=float)
    alive = d > fleet.limit_diameter_mm
    km_run = np.zeros(n)
    turned_off = 0.0
    turnings = 0
    unscheduled = 0
    efolds, amplitudes = [], []
    evaluations = result.evaluations
    forbidden = {
        lv: forbidden_targets(e.high_intervals(), interval_drop, fleet.reprofile_margin_mm)
        for lv, e in evaluations.items()
    }
    bogie, car = ws["bogie"].to_numpy(), ws["car"].to_numpy()
    a0 = fleet.risk.reference_polygon_um

    def wear(until_km: np.ndarray, mask: np.ndarray) -> None:
        """Run the wheels of ``mask`` for ``until_km`` km, booking exposure, stopping at the limit."""
        upper = d.copy()
        room = np.maximum(d - fleet.limit_diameter_mm, 0.0) / drop_per_km
        run = np.where(mask, np.minimum(until_km, room), 0.0)
        lower = d - run * drop_per_km
        for lv, evaluation in evaluations.items():
            sel = mask & (level == lv)
            if sel.any():
                gained = evaluation.exposure(upper[sel], lower[sel])
                efolds.extend(gained.tolist())
                amplitudes.extend((a0 * np.exp(gained)).tolist())
        km_run[mask] += run[mask]
        d[mask] = lower[mask]

    def turn(mask: np.ndarray, routine_only: bool) -> np.ndarray:
        """Turn the wheels of ``mask``; returns the wheels replaced instead."""
        nonlocal turned_off, turnings
        replaced = mask & (d - turning.cut_mm < fleet.limit_diameter_mm)
        target = d - turning.cut_mm
        for lv in evaluations:
            sel = mask & (level == lv) & ~replaced
            if sel.any():
                avoid = np.empty((0, 2)) if routine_only else forbidden[lv]
                solution = solve_turning(
                    d[sel],
                    np.ones(sel.sum(), dtype=bool),
                    turning.cut_mm,
                    avoid,
                    bogie[sel],
                    car[sel],
                    bogie_limit_mm=turning.bogie_difference_mm,
                    car_limit_mm=turning.car_difference_mm,
                    limit_mm=fleet.limit_diameter_mm,
                )
                target[sel] = np.where(solution.replace, -np.inf, solution.target_mm)
        replaced |= mask & ~np.isfinite(target)
        done = mask & ~replaced
        turned_off += float(np.sum(d[done] - target[done]))
        turnings += int(done.sum())
        d[done] = target[done]
        return replaced

    # the plan's unscheduled turnings come first, at the end of their km ranges
    if policy == "plan":
        first = plan["unscheduled_to_km"].to_numpy(dtype=float)
        early = alive & np.isfinite(first)
        if early.any():
            wear(np.where(early, first, 0.0), early)
            before = d.copy()
            replaced = turn(early, routine_only=False)
            alive &= ~replaced
            unscheduled = int((early & ~replaced & (d < before)).sum())
            elapsed = np.where(early, first, 0.0)
        else:
            elapsed = np.zeros(n)
    else:
        elapsed = np.zeros(n)
    next_km = plan["next_turning_km"].fillna(0.0).to_numpy(dtype=float)
    wait = np.maximum(next_km - elapsed, 0.0)
    for _ in range(_MAX_CYCLES):
        if not alive.any():
            break
        wear(wait, alive)
        replaced = turn(alive, routine_only=(policy == "routine"))
        alive &= ~replaced & (d > fleet.limit_diameter_mm)
        wait = np.full(n, turning.interval_km)
    gained = np.asarray(efolds)
    amplitude = np.asarray(amplitudes)
    spent = float(np.sum(start - np.maximum(d, fleet.limit_diameter_mm)))
    return {
        "wheelsets": int(n),
        "km_run_total": float(km_run.sum()),
        "km_run_per_wheelset": float(km_run.mean()) if n else 0.0,
        "diameter_turned_off_mm": turned_off,
        "km_per_mm_of_diameter": float(km_run.sum() / spent) if spent > 0 else 0.0,  # no life left: no km
        "turnings": turnings,
        "unscheduled_turnings": unscheduled,
        "efolds_in_windows": float(gained.sum()),
        "efolds_in_windows_per_interval": float(gained.mean()) if gained.size else 0.0,
        "mean_amplitude_at_turning_um": float(amplitude.mean()) if amplitude.size else 0.0,
        "max_amplitude_at_turning_um": float(amplitude.max()) if amplitude.size else 0.0,
        "intervals_growing_over_1_efold": int((gained > 1.0).sum()),
    }

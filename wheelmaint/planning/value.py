"""The value of a plan: the fleet's remaining life under the plan's policy and under a window-blind
routine, with the same natural wear, turning interval and model growth.

Both policies are run by the plan's own turning path (:func:`~wheelmaint.planning.path.plan_paths`,
the one home of the turning simulation), over a horizon long enough for every wheelset to be
replaced (natural wear alone takes it to the worn-out limit within it):

- **plan**: every trainset at its recommended level, the paths avoiding that level's high-risk
  windows (window-avoiding targets, unscheduled visits where a path would run into a window, a
  measured polygon turned within the unscheduled range), exactly as ``turnings.csv`` does over the
  planning horizon;
- **routine**: levels unchanged, the paths blind to the windows (the routine cut, deeper only
  where a bogie or car mate needs it; a visit only where a wheel would reach the limit before its
  turning): what a depot does without the model.

A wheelset's life ends at its replacement. Growth is the nominal model's (f2 at its nominal value,
the main wear law): e-folds gained in windows over each interval between two turnings (growth > 0
only), and the amplitude a polygon starting at ``risk.reference_polygon_um`` reaches by the
turning that ends the interval (a turning removes it).
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pandas as pd

from .path import PathRules, WheelPaths, plan_paths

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
    "lathe_visits_off_schedule",
    "efolds_in_windows",
    "efolds_in_windows_per_interval",
    "mean_amplitude_at_turning_um",
    "max_amplitude_at_turning_um",
    "intervals_growing_over_1_efold",
)
_TOLERANCE_MM = 1e-6


def value_comparison(result, due_now_km: np.ndarray | None = None) -> pd.DataFrame:
    """One row per policy (plan, routine) with the figures of :data:`VALUE_COLUMNS`.

    Parameters
    ----------
    result : PlanResult
        The plan (its fleet, per-wheelset table and level evaluations).
    due_now_km : array, optional
        Km by which a wheelset must be turned whatever the model says (a measured polygon; inf: none),
        as the plan had it; the plan's policy turns it, the routine does not know of it.

    Returns
    -------
    DataFrame
        Rows ``plan`` and ``routine``; km, mm and um in the column names.
    """
    rows = [{"policy": policy, **_simulate(result, policy, due_now_km)} for policy in ("plan", "routine")]
    return pd.DataFrame(rows, columns=list(VALUE_COLUMNS))


def _life_rules(fleet, d0: np.ndarray) -> PathRules:
    """The fleet's path rules over a horizon by which natural wear alone takes every wheel to the limit."""
    rules = PathRules.from_fleet(fleet)
    life_km = float(np.max(d0 - rules.limit_mm, initial=0.0)) / rules.drop_per_km
    return dataclasses.replace(rules, horizon_km=max(life_km, 0.0) + rules.interval_km)


def _simulate(result, policy: str, due_now_km: np.ndarray | None) -> dict:
    fleet, plan = result.fleet, result.plan
    ws = fleet.wheelsets
    d0 = ws["diameter_mm"].to_numpy(dtype=float)
    n = d0.size
    if policy == "plan":
        level = plan["recommended_speed_kmh"].fillna(plan["current_speed_kmh"]).to_numpy(dtype=float)
    else:
        level = ws["speed_kmh"].to_numpy(dtype=float)
    rules = _life_rules(fleet, d0)
    next_km = plan["next_turning_km"].fillna(0.0).to_numpy(dtype=float)
    urgent = np.full(n, np.inf) if due_now_km is None or policy != "plan" else np.asarray(due_now_km, dtype=float)
    labels = ws["trainset"].to_numpy(), ws["bogie"].to_numpy(), ws["car"].to_numpy()
    km_run = np.zeros(n)
    end_mm = d0.copy()
    turned_off, turnings, unscheduled, visits = 0.0, 0, 0, 0
    efolds: list[np.ndarray] = []
    for lv, evaluation in result.evaluations.items():
        rows = np.flatnonzero(level == lv)
        if rows.size == 0:
            continue
        high = evaluation.high_intervals() if policy == "plan" else np.empty((0, 2))
        trainset, bogie, car = (x[rows] for x in labels)
        # the planner checks its paths' invariants over the planning horizon; over the life they are
        # the same rules (tests/test_path.py checks them over long horizons), unchecked here for time
        paths = plan_paths(d0[rows], trainset, bogie, car, next_km[rows], high, rules, due_now_km=urgent[rows])
        km_run[rows] = np.where(np.isfinite(paths.replaced_km), paths.replaced_km, rules.horizon_km)
        end_mm[rows] = paths.end_mm
        for row, e in paths.replacement.items():  # a replaced wheel's life ends at the diameter it left at
            end_mm[rows[row]] = e.from_mm
        turned = [e for e in paths.events if e.kind != "replace"]
        turned_off += float(sum(e.cut_mm for e in turned))
        turnings += len(turned)
        unscheduled += sum(e.kind == "unscheduled turning" for e in turned)
        visits += len(paths.visits)
        upper, lower = _intervals(paths)
        efolds.append(evaluation.exposure(upper, lower))
    gained = np.concatenate(efolds) if efolds else np.empty(0)
    amplitude = fleet.risk.reference_polygon_um * np.exp(gained)
    km_run = np.where(d0 > rules.limit_mm, km_run, 0.0)  # a wheel at the limit now runs no km
    spent = float(np.sum(d0 - np.maximum(end_mm, rules.limit_mm)))
    return {
        "wheelsets": int(n),
        "km_run_total": float(km_run.sum()),
        "km_run_per_wheelset": float(km_run.mean()) if n else 0.0,
        "diameter_turned_off_mm": turned_off,
        "km_per_mm_of_diameter": float(km_run.sum() / spent) if spent > 0 else 0.0,  # no life left: no km
        "turnings": turnings,
        "unscheduled_turnings": int(unscheduled),
        "lathe_visits_off_schedule": visits,
        "efolds_in_windows": float(gained.sum()),
        "efolds_in_windows_per_interval": float(gained.mean()) if gained.size else 0.0,
        "mean_amplitude_at_turning_um": float(amplitude.mean()) if amplitude.size else 0.0,
        "max_amplitude_at_turning_um": float(amplitude.max()) if amplitude.size else 0.0,
        "intervals_growing_over_1_efold": int((gained > 1.0).sum()),
    }


def _intervals(paths: WheelPaths) -> tuple[np.ndarray, np.ndarray]:
    """The (upper, lower) diameters [mm] of every wheel's intervals between two turnings: the path's wear
    segments, joined where one begins at the diameter the one before it ends (no turning between)."""
    uppers: list[np.ndarray] = []
    lowers: list[np.ndarray] = []
    start = np.full(paths.end_mm.size, np.nan)
    end = np.full(paths.end_mm.size, np.nan)
    for upper, lower in paths.segments:
        real = upper > lower + _TOLERANCE_MM * 1e-3
        broken = real & np.isfinite(end) & (np.abs(upper - end) > _TOLERANCE_MM)
        uppers.append(start[broken])
        lowers.append(end[broken])
        start = np.where(real & ~np.isfinite(end) | broken, upper, start)
        end = np.where(real, lower, end)
    done = np.isfinite(end)
    uppers.append(start[done])
    lowers.append(end[done])
    return np.concatenate(uppers), np.concatenate(lowers)

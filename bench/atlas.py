"""Benchmark: what the growth atlas costs to build, per point and in total, DOP853 against RK4.

1. **The shipped atlas** (``wheelmaint/presets/crh3-atlas.sqlite``): its recorded build wall time,
   points, workers and the machine's load at build time, from its provenance (``atlas show``).
   Per point = total wall / points on the recorded workers.
2. **Side by side, now**: a one-speed slice of the same grid (300 km/h, paper law, family n, the 29
   default detunings; no convergence points) built twice on 2 local workers into temporary files,
   once with the package's default growth settings (DOP853 at 4e-4 s, wear booked through each step)
   and once with RK4 at 4e-5 s (the old default). Printed: wall time of each, per point, the ratio,
   and the growth figures of both at five detunings (RK4 books the wear half a step late: its
   figures come out 2-14 % low). The shipped atlas's total is then projected for RK4 by that ratio.

Both builds start with the kernels compiled (a warm-up point runs first), so compile time is not
counted. Wall times vary on a shared machine: compare the ratio, which is measured in one run.

Run: ``.venv/bin/python bench/atlas.py`` (about 1-2 min on 2 cores).
"""

from __future__ import annotations

import os
import tempfile
import time
from dataclasses import replace
from pathlib import Path

import numpy as np

SPEED_KMH = 300.0
WORKERS = 2
SHOWN_DETUNINGS = (-0.05, -0.01, 0.0025, 0.01, 0.05)
TARGET_RATIO = 3.0  # issue: a growth point at least 3x cheaper than RK4 at the same figure


def _load() -> str:
    return "/".join(f"{x:.1f}" for x in os.getloadavg())


def shipped_part() -> tuple[float, int]:
    from wheelmaint.atlas.store import atlas_summary, shipped_atlas
    from wheelmaint.parameters import load_vehicle

    atlas = shipped_atlas(load_vehicle("crh3"))
    summary = atlas_summary(atlas)
    wall, points = float(summary["build_wall_s"]), int(summary["points"])
    print(f"1. shipped atlas {atlas.path.name}: {points:,} points, model version {summary['model_version']}")
    print(
        f"   build wall time {wall:,.0f} s ({wall / 60:.1f} min), built on {summary['built_with']['scheduler']}: "
        f"{wall / points:.3f} s per point ({2 * wall / points:.2f} core-s per point)"
    )
    return wall, points


def _build(vehicle, settings, out: Path) -> float:
    from wheelmaint.atlas.store import build_atlas

    start = time.perf_counter()
    build_atlas(vehicle, out, [SPEED_KMH], wear_laws=["paper"], families=[1], settings=settings, workers=WORKERS,
                convergence=False)  # fmt: skip
    return time.perf_counter() - start


def side_by_side() -> float:
    from wheelmaint.atlas.store import load_atlas
    from wheelmaint.parameters import load_vehicle
    from wheelmaint.wear.curves import DEFAULT_DETUNINGS
    from wheelmaint.wear.growth import GrowthSettings

    vehicle = load_vehicle("crh3")
    dop853 = GrowthSettings()
    rk4 = replace(dop853, method="rk4", time_step_s=4e-5)
    points = len(DEFAULT_DETUNINGS)
    print(f"\n2. side by side: {SPEED_KMH:g} km/h, paper law, family n, {points} detunings, {WORKERS} workers")
    with tempfile.TemporaryDirectory(prefix="wheelmaint-bench-atlas-") as tmp:
        folder = Path(tmp)
        os.environ["WHEELMAINT_CACHE_DIR"] = str(folder / "cache")  # no cached growth point is reused
        from wheelmaint.atlas.store import build_atlas

        build_atlas(vehicle, folder / "warm.sqlite", [SPEED_KMH], wear_laws=["paper"], families=[1],
                    detunings=[0.3], settings=rk4, workers=1, convergence=False)  # fmt: skip
        build_atlas(vehicle, folder / "warm2.sqlite", [SPEED_KMH], wear_laws=["paper"], families=[1],
                    detunings=[0.3], settings=dop853, workers=1, convergence=False)  # fmt: skip
        load_before = _load()
        t_dop = _build(vehicle, dop853, folder / "dop853.sqlite")
        t_rk4 = _build(vehicle, rk4, folder / "rk4.sqlite")
        load_after = _load()
        tables = {name: load_atlas(folder / f"{name}.sqlite").table for name in ("dop853", "rk4")}
    ratio = t_rk4 / t_dop
    print(f"   DOP853 at 4e-4 s: {t_dop:6.1f} s ({t_dop / points:.2f} s per point)")
    print(f"   RK4 at 4e-5 s:    {t_rk4:6.1f} s ({t_rk4 / points:.2f} s per point)")
    print(f"   ratio RK4 / DOP853: {ratio:.2f}x   (load avg {load_before} -> {load_after})")
    print("   growth [e-folds per mm]   detuning:  DOP853    RK4   RK4/DOP853")
    for delta in SHOWN_DETUNINGS:
        values = []
        for name in ("dop853", "rk4"):
            t = tables[name]
            row = t.iloc[int(np.argmin(np.abs(t["nominal_detuning"].to_numpy() - delta)))]
            values.append(float(row["efolds_per_mm"]))
        print(f"   {'':24}{delta:>9g}: {values[0]:7.2f} {values[1]:7.2f} {values[1] / values[0]:8.3f}")
    return ratio


def main() -> None:
    start = time.perf_counter()
    wall, points = shipped_part()
    ratio = side_by_side()
    projected = wall * ratio
    ok = ratio >= TARGET_RATIO
    print(
        f"\n{'PASS' if ok else 'MISS'}: one growth point costs {ratio:.2f}x less with DOP853 than with RK4 "
        f"(target >= {TARGET_RATIO:g}x); the shipped atlas took {wall:,.0f} s for {points:,} points "
        f"({wall / points:.3f} s each on 2 cores), with RK4 it would take about {projected:,.0f} s "
        f"({projected / 3600:.1f} h). ({time.perf_counter() - start:.0f} s in all)"
    )


if __name__ == "__main__":
    main()

"""Benchmark: wear-run wall time, risk-map wall time (cold and warm cache), and convergence of the
risk windows in the wear acceleration factor and the number of revolutions.

Case: CRH3 (``wheelmaint.load_vehicle("crh3")``), all three parts in one run.

Measured:

1. ``run_wear(vehicle, [Stage(300 km/h, 500)])`` with default ``WearSettings`` (profile feedback on):
   wall time, split by a progress callback into "spin-up, calibration revolution and revolution 1"
   and "revolutions 2..500", and revolutions per wall second. A one-revolution warm-up run with a
   short spin-up comes first, so loading (or compiling) the numba kernel is not counted.
   **Target: the 500-revolution run under 2 s wall.**
2. ``risk_map(vehicle, [200, 250, 300, 350] km/h, 830..920 mm step 1, source=CurveSource(workers=2))``, first with
   ``WHEELMAINT_CACHE_DIR`` pointing to a fresh empty directory (cold: every growth point is
   measured; worker start-up included), then again on the same cache (warm: should be near-instant).
   The resolution (speeds, diameters, growth points per speed, revolutions per point) is printed.
   **Target: the cold map under 2 minutes on 2 cores.**
3. Convergence at 300 km/h: ``growth_curves`` with ``GrowthSettings()``, with
   ``GrowthSettings(beat_periods=12.0)`` (more revolutions per point, lower acceleration at equal
   wear) and with ``GrowthSettings(radial_wear_um=86.0)`` (twice the wear at the same revolutions,
   i.e. twice the acceleration), on its own fresh cache; the three curves side by side with their
   differences to the default, and the windows of orders 19 and 20 from
   ``life_windows(..., speed_variation_kmh=0)`` with their differences in mm. Not a pass/fail target:
   it is the evidence that the windows do not hinge on the acceleration factor or the revolutions.

Run: ``.venv/bin/python bench/wear.py``
"""

from __future__ import annotations

import contextlib
import math
import os
import tempfile
import time
from pathlib import Path

import numpy as np

import wheelmaint
from wheelmaint.analysis.timedomain import settling_duration
from wheelmaint.planning.curve_source import CurveSource
from wheelmaint.planning.riskmap import risk_map
from wheelmaint.planning.windows import life_windows
from wheelmaint.wear.curves import DEFAULT_DETUNINGS, growth_curves
from wheelmaint.wear.evolution import Stage, WearSettings, run_wear
from wheelmaint.wear.growth import GrowthSettings

WEAR_SPEED_KMH = 300.0
WEAR_REVOLUTIONS = 500
WEAR_TARGET_S = 2.0

MAP_SPEEDS_KMH = (200.0, 250.0, 300.0, 350.0)
MAP_DIAMETERS_MM = np.arange(830.0, 921.0, 1.0)
MAP_WORKERS = 2
MAP_TARGET_S = 120.0

CONVERGENCE_SPEED_KMH = 300.0
CONVERGENCE_ORDERS = (19, 20)
CONVERGENCE_SETTINGS = {
    "default": GrowthSettings(),
    "beats=12": GrowthSettings(beat_periods=12.0),
    "wear=86um": GrowthSettings(radial_wear_um=86.0),
}


@contextlib.contextmanager
def fresh_cache(label: str):
    """Point WHEELMAINT_CACHE_DIR at a new empty directory (set before any worker starts)."""
    previous = os.environ.get("WHEELMAINT_CACHE_DIR")
    with tempfile.TemporaryDirectory(prefix=f"wheelmaint-bench-{label}-") as root:
        os.environ["WHEELMAINT_CACHE_DIR"] = root
        try:
            yield Path(root)
        finally:
            if previous is None:
                os.environ.pop("WHEELMAINT_CACHE_DIR", None)
            else:
                os.environ["WHEELMAINT_CACHE_DIR"] = previous


def cached_points(root: Path) -> int:
    return len(list((root / "growth").glob("*.json")))


def verdict(wall: float, target: float) -> str:
    return "PASS" if wall < target else "MISS"


# --- 1. wear run ---------------------------------------------------------------------------------


def warm_up(vehicle) -> float:
    """One revolution after a 0.05 s spin-up: loads (or compiles) the numba kernel; not counted."""
    start = time.perf_counter()
    run_wear(vehicle, [Stage(WEAR_SPEED_KMH / 3.6, 1)], settings=WearSettings(spinup_s=0.05))
    return time.perf_counter() - start


def timed_wear_run(vehicle):
    """(result, wall to the end of revolution 1, total wall) of the benchmarked wear run [s]."""
    stamps: dict[int, float] = {}

    def progress(done: int, total: int) -> None:
        if done == 1:
            stamps[1] = time.perf_counter()

    start = time.perf_counter()
    result = run_wear(vehicle, [Stage(WEAR_SPEED_KMH / 3.6, WEAR_REVOLUTIONS)], progress=progress)
    end = time.perf_counter()
    return result, stamps[1] - start, end - start


def bench_wear_run(vehicle) -> None:
    v = WEAR_SPEED_KMH / 3.6
    settings = WearSettings()
    print(
        f"== 1. wear run: {WEAR_REVOLUTIONS} revolutions at {WEAR_SPEED_KMH:g} km/h, feedback on, default "
        f"WearSettings (dt target {settings.time_step_s:g} s, acceleration {settings.acceleration:g})"
    )
    print(f"warm-up (1 revolution, 0.05 s spin-up; numba cache load or compile, not counted): {warm_up(vehicle):.2f} s")
    result, first, total = timed_wear_run(vehicle)
    revs = total - first
    spin_s = settling_duration(vehicle, v, 1.0, 10.0)
    rows = (
        (f"spin-up ({spin_s:.2f} s simulated) + calibration revolution + revolution 1", first, ""),
        (f"revolutions 2..{WEAR_REVOLUTIONS}", revs, f"({(WEAR_REVOLUTIONS - 1) / revs:.0f} rev/s)"),
        ("total wall", total, f"({WEAR_REVOLUTIONS / total:.0f} rev per wall s overall)"),
    )
    for label, wall, note in rows:
        print(f"  {label:<66}{wall:8.3f} s  {note}")
    m = int(vehicle.n0)
    amp = result.amplitudes_m[:, m] * 1e6
    print(
        f"  run: {result.total_removed_m * 1e6:.1f} um mean radial wear, {result.service_km:,.0f} service km, "
        f"initial polygon (order n0 = {m}): {amp[0]:.2f} -> {amp[-1]:.2f} um"
    )
    print(
        f"{verdict(total, WEAR_TARGET_S)}: {WEAR_REVOLUTIONS}-revolution wear run took {total:.2f} s wall "
        f"(target < {WEAR_TARGET_S:g} s)\n"
    )


# --- 2. risk map ---------------------------------------------------------------------------------


def timed_risk_map(vehicle):
    start = time.perf_counter()
    result = risk_map(vehicle, MAP_SPEEDS_KMH, MAP_DIAMETERS_MM, source=CurveSource(workers=MAP_WORKERS))
    return result, time.perf_counter() - start


def print_resolution(curves) -> int:
    """Print speeds, curves and revolutions per point; return the simulated wear revolutions."""
    settings = GrowthSettings()
    nominal = [settings.revolutions_for(d) for d in DEFAULT_DETUNINGS]
    print(
        f"resolution: {len(MAP_SPEEDS_KMH)} speeds x {MAP_DIAMETERS_MM.size} diameters "
        f"({MAP_DIAMETERS_MM[0]:g}..{MAP_DIAMETERS_MM[-1]:g} mm step 1); "
        f"{len(DEFAULT_DETUNINGS)} growth points per speed (len(DEFAULT_DETUNINGS)); 2 seeded wear runs per point"
    )
    print(
        f"  revolutions per run from GrowthSettings() at the nominal detunings "
        f"(min {settings.min_revolutions}, {settings.beat_periods:g} beats, cap {settings.max_revolutions}):"
    )
    print("    " + "  ".join(f"{d:+g}:{n}" for d, n in zip(DEFAULT_DETUNINGS, nominal, strict=True)))
    total = 0
    for curve in curves:
        measured = sum(p.revolutions for p in curve.points)
        total += 2 * measured
        band = "in Hopf band" if curve.in_band else "outside the Hopf band: not measured"
        print(
            f"  {curve.speed_kmh:5.0f} km/h: order {curve.order}, f2 {curve.model_frequency_hz:.3f} Hz, {band}"
            + (f", {len(curve.points)} points, {2 * measured:,} wear revolutions" if curve.in_band else "")
        )
    print(f"  total: {total:,} simulated wear revolutions (+ one spin-up per point)")
    return total


def bench_risk_map(vehicle) -> None:
    print(f"== 2. risk map: risk_map(..., source=CurveSource(workers={MAP_WORKERS})), {os.cpu_count()} CPUs visible")
    with fresh_cache("riskmap") as root:
        cold, t_cold = timed_risk_map(vehicle)
        stored = cached_points(root)
        warm, t_warm = timed_risk_map(vehicle)
    revolutions = print_resolution(cold.curves)
    identical = cold.table.equals(warm.table)
    print(
        f"  cold (fresh cache, {stored} points measured): {t_cold:8.2f} s  "
        f"({revolutions / t_cold:.0f} wear rev per wall s on {MAP_WORKERS} workers)"
    )
    print(f"  warm (same cache):{'':>24}{t_warm:8.2f} s   warm table identical to cold: {'yes' if identical else 'NO'}")
    finite = cold.table["growth_efolds_per_mm"].notna().sum()
    print(f"  table: {len(cold.table)} rows, {finite} with a growth value")
    print(
        f"{verdict(t_cold, MAP_TARGET_S)}: cold risk map took {t_cold:.1f} s wall "
        f"(target < {MAP_TARGET_S:g} s on 2 cores)\n"
    )


# --- 3. convergence ------------------------------------------------------------------------------


def convergence_curves(vehicle) -> dict:
    """{label: (curve, wall)} at the convergence speed, all on one fresh cache."""
    out = {}
    with fresh_cache("convergence"):
        for label, settings in CONVERGENCE_SETTINGS.items():
            start = time.perf_counter()
            (curve,) = growth_curves(vehicle, [CONVERGENCE_SPEED_KMH / 3.6], settings=settings, workers=MAP_WORKERS)
            out[label] = (curve, time.perf_counter() - start)
    return out


def relative(x: float, ref: float) -> str:
    if not (math.isfinite(x) and math.isfinite(ref)) or ref == 0:
        return f"{'n/a':>8}"
    return f"{100 * (x - ref) / abs(ref):+7.1f}%"


def print_curves(curves: dict) -> None:
    labels = list(curves)
    base = curves[labels[0]][0]
    others = labels[1:]
    print(
        f"growth g [e-folds per mm of radial wear] at {CONVERGENCE_SPEED_KMH:g} km/h, order {base.order}; "
        f"revs = revolutions per seeded run; d = difference to default (absolute, relative)"
    )
    header = f"{'nominal':>8}{'measured':>10}" + "".join(f"{'revs ' + label:>15}{'g ' + label:>13}" for label in labels)
    header += "".join(f"{'d ' + label:>13}{'rel':>9}" for label in others)
    print(header)
    for i, nominal in enumerate(DEFAULT_DETUNINGS):
        g0 = base.efolds_per_mm[i]
        row = f"{nominal:>+8.4f}{base.detunings[i]:>+10.5f}"
        row += "".join(
            f"{curves[label][0].points[i].revolutions:>15d}{curves[label][0].efolds_per_mm[i]:>13.3f}"
            for label in labels
        )
        for label in others:
            g = curves[label][0].efolds_per_mm[i]
            row += f"{g - g0:>+13.3f}{relative(g, g0):>9}"
        print(row)
    print("  wall: " + ", ".join(f"{label} {curves[label][1]:.1f} s" for label in labels))


def print_windows(vehicle, curves: dict) -> None:
    labels = list(curves)
    print(
        f"windows (life_windows, speed_variation_kmh=0) at {CONVERGENCE_SPEED_KMH:g} km/h [mm]; "
        f"d = difference to default; edges are found on a 1e-4 detuning grid"
    )
    print(
        f"{'order':>5}{'setting':>11}{'centre':>9}{'from':>9}{'to':>9}{'width':>8}{'d from':>9}{'d to':>9}"
        f"{'d width':>9}{'grid':>8}"
    )
    windows = {
        label: {w.order: w for w in life_windows(vehicle, [curves[label][0]], speed_variation_kmh=0.0)}
        for label in labels
    }
    for order in CONVERGENCE_ORDERS:
        ref = windows[labels[0]].get(order)
        for label in labels:
            w = windows[label].get(order)
            if w is None:
                print(f"{order:>5}{label:>11}   order not within the wheel life at this speed")
                continue
            line = (
                f"{order:>5}{label:>11}{w.centre_diameter_mm:>9.2f}{w.from_mm:>9.2f}{w.to_mm:>9.2f}"
                f"{w.to_mm - w.from_mm:>8.2f}"
            )
            if label != labels[0] and ref is not None:
                line += (
                    f"{w.from_mm - ref.from_mm:>+9.3f}{w.to_mm - ref.to_mm:>+9.3f}"
                    f"{(w.to_mm - w.from_mm) - (ref.to_mm - ref.from_mm):>+9.3f}"
                )
            else:
                line += " " * 27
            line += f"{w.centre_diameter_mm / order * 1e-4:>8.4f}"  # diameter per 1e-4 of detuning
            if not w.has_window:
                line += f"   {w.status}"
            print(line)


def bench_convergence(vehicle) -> None:
    print(
        f"== 3. convergence in acceleration and revolutions at {CONVERGENCE_SPEED_KMH:g} km/h "
        f"(fresh cache, workers={MAP_WORKERS})"
    )
    for label, s in CONVERGENCE_SETTINGS.items():
        print(
            f"  {label:>10}: GrowthSettings(beat_periods={s.beat_periods:g}, radial_wear_um={s.radial_wear_um:g}, "
            f"min_revolutions={s.min_revolutions})"
        )
    curves = convergence_curves(vehicle)
    print_curves(curves)
    print_windows(vehicle, curves)


def main() -> None:
    vehicle = wheelmaint.load_vehicle("crh3")
    bench_wear_run(vehicle)
    bench_risk_map(vehicle)
    bench_convergence(vehicle)


if __name__ == "__main__":
    main()

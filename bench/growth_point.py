"""Benchmark: one growth point with RK4 at 4e-5 s against DOP853 with the wear booked through the step.

Case: CRH3 at 300 km/h, family 1 (order n) under the paper wear law, order m = the integer nearest
n at the parameter set's diameter D0 (m = 20), at five detunings n - m: -0.01, 0.0025, 0.01, 0.05,
0.2. For each, D = diameter_for_order(vehicle, v, m + delta, f2) with f2 the linear frequency at D0,
and ``measure_growth(vehicle, v, D, order=m, settings=..., family=1, use_cache=False)``.

Measured, side by side in one run:

* wall time per growth point (best of ``--repeats``, the two methods interleaved point by point so
  they share the machine's load) for ``GrowthSettings(method="rk4", time_step_s=4e-5)`` (the
  present default) and ``GrowthSettings(method="dop853", time_step_s=STEP)``; their ratio;
* the growth figures (e-folds per mm) and their relative difference;
* a converged reference (skip with ``--no-reference``): RK4 at 1e-5 and 5e-6 s extrapolated to
  dt -> 0 (RK4's wear booking is first order in dt), and both methods' differences to it; the
  wall time of RK4 at 5e-6 s against the new method (speed at equal accuracy);
* the limit cycle each method runs on (before any wear): the shift of f2 and of the lateral
  amplitude against RK4 at 2.5e-6 s over 30 revolutions on a round wheel.

Targets, printed as PASS/MISS: new method >= 3x faster per point (total over the five points)
and growth within 2 % (with a floor of 0.02 e-folds/mm where the growth crosses zero) at all five
detunings, against RK4 at 4e-5 s as asked, and against the converged reference.

With ``--fast`` (issue 26) the bench instead times the linear-response solver
(``wheelmaint.wear.fastgrowth.fast_growth``) against today's DOP853 time-domain point, side by side
in one run, at the detunings above with |n - m| >= 0.01 (closer ones fall back to the time domain
by design): a *cold* fast point (limit cycle found by shooting, then the response) and a *warm* one
(the limit cycle of that speed already found, as in an atlas build or a plan, where every diameter
and order at a speed shares it), their growth figures, and the ratios. Target, printed as PASS/MISS
both ways: >= 20x per point against this code's DOP853 point, and <= 18 ms on one core (the issue's own
figure: 20x its day's 0.364 s point; the DOP853 point timed here has since become faster itself, so the
ratio is the stricter test).

Run from the project root: ``.venv/bin/python bench/growth_point.py`` (~2 min; ~25 s with
``--no-reference``; ~15 s with ``--fast``). Options: ``--step`` (the new method's target step, default 4e-4 s),
``--repeats`` (default 2).
"""

from __future__ import annotations

import argparse
import math
import os
import time

import numpy as np

import wheelmaint
from wheelmaint.analysis.stability import stability_at
from wheelmaint.model.kernel import KERNELS
from wheelmaint.model.kinematics import diameter_for_order, order_ratio
from wheelmaint.model.state import RunConditions, pack_parameters
from wheelmaint.wear.evolution import WearSettings, _steps_per_revolution, spin_up
from wheelmaint.wear.growth import GrowthSettings, measure_growth

SPEED_KMH = 300.0
FAMILY = 1
DETUNINGS = (-0.01, 0.0025, 0.01, 0.05, 0.2)
BASELINE = ("rk4", 4e-5)
DEFAULT_STEP = 4e-4
REFERENCE_STEPS = (1e-5, 5e-6)  # RK4, extrapolated (first order) to dt -> 0
TRAJECTORY_REFERENCE_DT = 2.5e-6
TRAJECTORY_REVOLUTIONS = 30
TARGET_RATIO = 3.0
TARGET_AGREEMENT = 0.02
ZERO_FLOOR = 0.02  # e-folds per mm: the tolerance's floor where g crosses zero


def point(vehicle, speed, diameter, order, method, step):
    settings = GrowthSettings(method=method, time_step_s=step)
    t0 = time.perf_counter()
    g = measure_growth(vehicle, speed, diameter, order, settings, family=FAMILY, use_cache=False)
    return g.efolds_per_mm, time.perf_counter() - t0


def within(g, reference):
    return abs(g - reference) <= max(TARGET_AGREEMENT * abs(reference), ZERO_FLOOR)


def relative(g, reference):
    return (g - reference) / abs(reference)


def limit_cycle(vehicle, speed, method, step, x0):
    """f2 [Hz] (from the phase drift against the reference's) and half the peak-to-peak lateral
    displacement [m] over the last 3 of TRAJECTORY_REVOLUTIONS revolutions on a round wheel."""
    n, dt = _steps_per_revolution(vehicle, speed, step)
    p = pack_parameters(vehicle, RunConditions(speed))
    traj = KERNELS[method](x0, 0.0, dt, n * TRAJECTORY_REVOLUTIONS, p, np.zeros(720), 1, np.zeros(1))[0]
    return traj[::n], 0.5 * np.ptp(traj[-3 * n :, 8]), n * dt


FAST_TARGET_RATIO = 20.0
#: Issue 26's own figure for the same target: "per point >= 20x faster than today's DOP853 point. That is
#: <= 18 ms on one core", today's point being the shipped atlas's 0.364 s at the issue's filing. The DOP853
#: point this bench times has since become faster itself (rounds 7 and 8), so the ratio to it is stricter.
FAST_TARGET_MS = 18.0


def fast_versus_time_domain(step: float, repeats: int) -> None:
    """The issue-26 comparison: fast points (cold and warm) against DOP853 points, one run."""
    from wheelmaint.wear import fastgrowth

    vehicle = wheelmaint.load_vehicle("crh3")
    speed = SPEED_KMH / 3.6
    f2 = stability_at(vehicle, speed).frequency_hz
    order = int(round(FAMILY * order_ratio(vehicle, speed, vehicle.diameter, f2)))
    print(f"CRH3 at {SPEED_KMH:g} km/h, f2 = {f2:.3f} Hz, family {FAMILY}, order m = {order}, paper wear law")
    print(f"load average at start: {' '.join(f'{x:.2f}' for x in os.getloadavg())}")
    detunings = [d for d in DETUNINGS if abs(d) >= 0.01]
    diameters = [float(diameter_for_order(vehicle, speed, (order + d) / FAMILY, f2)) for d in detunings]

    def fast(diameter, cold):
        if cold:
            fastgrowth._ORBITS.clear()
        t0 = time.perf_counter()
        g = fastgrowth.fast_growth(vehicle, speed, diameter, order, family=FAMILY)
        return g.efolds_per_mm, time.perf_counter() - t0

    fast(diameters[0], True)  # compile (or load) outside the timing
    point(vehicle, speed, diameters[0], order, "dop853", step)
    totals = {"dop853": 0.0, "cold": 0.0, "warm": 0.0}
    print(f"{'n - m':>7} {'DOP853 ms':>10} {'cold ms':>8} {'warm ms':>8} {'DOP853 g':>9} {'fast g':>8} {'diff %':>7}")
    for d, diameter in zip(detunings, diameters, strict=True):
        best = {key: float("inf") for key in totals}
        for _ in range(repeats):  # interleaved, so the methods share the machine's load
            g_td, t = point(vehicle, speed, diameter, order, "dop853", step)
            best["dop853"] = min(best["dop853"], t)
            g_fast, t = fast(diameter, True)
            best["cold"] = min(best["cold"], t)
            _, t = fast(diameter, False)
            best["warm"] = min(best["warm"], t)
        for key in totals:
            totals[key] += best[key]
        print(
            f"{d:+7.3f} {1e3 * best['dop853']:10.1f} {1e3 * best['cold']:8.1f} {1e3 * best['warm']:8.2f} "
            f"{g_td:+9.3f} {g_fast:+8.3f} {100 * relative(g_fast, g_td):+7.1f}"
        )
    points = len(detunings)
    for key in ("cold", "warm"):
        ratio = totals["dop853"] / totals[key]
        per_point = 1e3 * totals[key] / points
        verdict = "PASS" if ratio >= FAST_TARGET_RATIO else "MISS"
        print(
            f"{key} fast point: {per_point:.1f} ms, this code's DOP853 point {1e3 * totals['dop853'] / points:.0f} ms: "
            f"{ratio:.1f}x (target >= {FAST_TARGET_RATIO:g}x) {verdict}; against the issue's {FAST_TARGET_MS:g} ms "
            f"per point: {'PASS' if per_point <= FAST_TARGET_MS else 'MISS'}"
        )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--step", type=float, default=DEFAULT_STEP, help="target step of the DOP853 method [s]")
    parser.add_argument("--repeats", type=int, default=2, help="timed runs per point and method (best is kept)")
    parser.add_argument("--no-reference", action="store_true", help="skip the converged RK4 reference (~90 s)")
    parser.add_argument("--fast", action="store_true", help="time the linear-response solver against DOP853 instead")
    args = parser.parse_args()
    if args.fast:
        fast_versus_time_domain(args.step, args.repeats)
        return
    new = ("dop853", args.step)

    vehicle = wheelmaint.load_vehicle("crh3")
    speed = SPEED_KMH / 3.6
    d0 = vehicle.diameter
    f2 = stability_at(vehicle.replace(diameter=d0), speed).frequency_hz
    order = int(round(FAMILY * order_ratio(vehicle, speed, d0, f2)))
    print(f"CRH3 at {SPEED_KMH:g} km/h, D0 = {d0 * 1e3:.1f} mm, f2 = {f2:.3f} Hz, family {FAMILY}, order m = {order}")
    print(f"load average at start: {' '.join(f'{x:.2f}' for x in os.getloadavg())}")

    # warm-up: compile (or load) both kernels, outside the timing
    for method, step in (BASELINE, new):
        warm = GrowthSettings(min_revolutions=3, max_revolutions=3, method=method, time_step_s=step)
        measure_growth(vehicle, speed, d0, order, warm, family=FAMILY, use_cache=False)

    # the limit cycle each method runs on
    x0 = spin_up(vehicle, speed, np.zeros(720), WearSettings(time_step_s=1e-5))
    ref_ends, ref_amp, period = limit_cycle(vehicle, speed, "rk4", TRAJECTORY_REFERENCE_DT, x0)
    mean = np.mean(ref_ends[:, 8])
    w2 = 2.0 * math.pi * f2

    def phase(ends):
        return np.unwrap(np.arctan2(-ends[:, 9] / w2, ends[:, 8] - mean))

    print(f"\nlimit cycle against RK4 at {TRAJECTORY_REFERENCE_DT:g} s ({TRAJECTORY_REVOLUTIONS} revolutions):")
    for method, step in (BASELINE, new):
        ends, amp, _ = limit_cycle(vehicle, speed, method, step, x0)
        shift = (phase(ends)[-1] - phase(ref_ends)[-1]) / (2.0 * math.pi * TRAJECTORY_REVOLUTIONS * period)
        print(f"  {method:6s} at {step:.1e} s: f2 shift {shift:+.2e} Hz, lateral amplitude {amp / ref_amp - 1:+.2e}")

    rows = []
    for delta in DETUNINGS:
        diameter = diameter_for_order(vehicle, speed, order + delta, f2)
        best = {}
        for _ in range(args.repeats):
            for method, step in (BASELINE, new):
                g, wall = point(vehicle, speed, diameter, order, method, step)
                if (method, step) not in best or wall < best[method, step][1]:
                    best[method, step] = (g, wall)
        reference = fine = None
        if not args.no_reference:
            coarse, _ = point(vehicle, speed, diameter, order, "rk4", REFERENCE_STEPS[0])
            fine = point(vehicle, speed, diameter, order, "rk4", REFERENCE_STEPS[1])
            reference = 2.0 * fine[0] - coarse
        rows.append((delta, best[BASELINE], best[new], reference, fine))
        g_old, w_old = best[BASELINE]
        g_new, w_new = best[new]
        print(f"  measured delta {delta:+.4f}: {w_old:.2f} s vs {w_new:.2f} s", flush=True)

    header = f"\n{'n - m':>8} {'revs':>5} | {'RK4 4e-5 s':>10} {'wall':>6} | {'DOP853':>10} {'wall':>6} | "
    header += f"{'ratio':>5} {'new/RK4-1':>9} |"
    if rows[0][3] is not None:
        header += f" {'reference':>10} {'RK4-ref':>8} {'new-ref':>8} {'RK4 5e-6':>8}"
    print(header)
    for delta, (g_old, w_old), (g_new, w_new), reference, fine in rows:
        revolutions = GrowthSettings().revolutions_for(delta)
        line = (
            f"{delta:+8.4f} {revolutions:5d} | {g_old:+10.4f} {w_old:5.2f}s | {g_new:+10.4f} {w_new:5.2f}s | "
            f"{w_old / w_new:5.2f} {relative(g_new, g_old):+9.2%} |"
        )
        if reference is not None:
            line += (
                f" {reference:+10.4f} {g_old - reference:+8.4f} {g_new - reference:+8.4f} {fine[1]:7.2f}s"
                f"  (rel. {relative(g_old, reference):+.1%}, {relative(g_new, reference):+.2%})"
            )
        print(line)

    total_old = sum(r[1][1] for r in rows)
    total_new = sum(r[2][1] for r in rows)
    ratio = total_old / total_new
    print(f"\nwall over the five points: RK4 at 4e-5 s {total_old:.2f} s, DOP853 at {args.step:g} s {total_new:.2f} s")
    print(f"load average at end: {' '.join(f'{x:.2f}' for x in os.getloadavg())}")
    agree_old = all(within(r[2][0], r[1][0]) for r in rows)
    print(f"{'PASS' if ratio >= TARGET_RATIO else 'MISS'}: speed {ratio:.2f}x (target >= {TARGET_RATIO:g}x)")
    print(
        f"{'PASS' if agree_old else 'MISS'}: growth within 2 % of RK4 at 4e-5 s at all five detunings "
        f"(worst {max(abs(relative(r[2][0], r[1][0])) for r in rows):.1%})"
    )
    if rows[0][3] is not None:
        agree_new = all(within(r[2][0], r[3]) for r in rows)
        agree_rk4 = all(within(r[1][0], r[3]) for r in rows)
        total_fine = sum(r[4][1] for r in rows)
        fine_off = sum(not within(r[4][0], r[3]) for r in rows)
        print(
            f"{'PASS' if agree_new else 'MISS'}: DOP853 growth within 2 % of the converged reference at all five "
            f"detunings (worst {max(abs(relative(r[2][0], r[3])) for r in rows if abs(r[3]) > 1):.2%} where |g| > 1; "
            f"RK4 at 4e-5 s: {'within' if agree_rk4 else 'not within'})"
        )
        print(
            f"near equal accuracy: RK4 at {REFERENCE_STEPS[1]:g} s (outside 2 % at {fine_off} of five) takes "
            f"{total_fine:.1f} s over the five points, {total_fine / total_new:.1f}x the DOP853 time"
        )


if __name__ == "__main__":
    main()

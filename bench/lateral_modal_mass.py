"""Does polygon growth scale as 1/my, the lateral modal mass? Growth points under both readings.

The two readings of the lateral modal mass (docs/decisions.md) are calibrated to the same f2, band
edges and damping (`wheelmaint calibrate`): only my and ky differ. This bench measures the growth
(e-folds per mm of radial wear, the seeded +-a method of :mod:`wheelmaint.wear.growth`) at the same
speed, diameter and order under each and prints the ratio modal / Table 1 next to the mass ratio
1627 / 325. If the ratio were the same at every detuning, one atlas and a scale would serve both
readings; it is not (see the printed figures and docs/decisions.md), so the plan's modal reading
uses the scaled curves as an approximation whose error this bench states.

    python bench/lateral_modal_mass.py              # 300 km/h, family n, 12 points, ~3 min on 2 cores
    python bench/lateral_modal_mass.py --speed-kmh 250 --workers 1
"""

from __future__ import annotations

import argparse
import math
import sys
import time

import wheelmaint as wm
from wheelmaint.analysis.stability import stability_at
from wheelmaint.model.kinematics import order_ratio
from wheelmaint.units import kmh_to_ms
from wheelmaint.wear.growth import GrowthSettings, measure_growth_many

DETUNINGS = (-0.1, -0.03, -0.01, 0.01, 0.02, 0.03, 0.05, 0.1, 0.15, 0.2)


def diameter_for(vehicle, speed_ms: float, order: int, detuning: float) -> float:
    """The diameter [m] at which order ``order`` sits at family-1 ``detuning`` (n = order + detuning)."""
    d = 0.875
    for _ in range(4):  # f2 barely depends on D: a few fixed-point steps
        f2 = stability_at(vehicle.replace(diameter=d), speed_ms).frequency_hz
        n = float(order_ratio(vehicle.replace(diameter=d), speed_ms, d, f2))
        d *= (order + detuning) / n
    return d


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--speed-kmh", type=float, default=300.0)
    parser.add_argument("--order", type=int, default=19)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--wear-law", default="paper")
    args = parser.parse_args(argv)
    table1, modal = wm.load_vehicle("crh3"), wm.load_vehicle("crh3-modal")
    speed = kmh_to_ms(args.speed_kmh)
    settings = GrowthSettings(wear_law=args.wear_law)
    diameters = [diameter_for(table1, speed, args.order, d) for d in DETUNINGS]
    points = [(speed, d, args.order, 1) for d in diameters]
    start = time.perf_counter()
    low = measure_growth_many(table1, points, settings, workers=args.workers)
    high = measure_growth_many(modal, points, settings, workers=args.workers)
    elapsed = time.perf_counter() - start
    mass_ratio = table1.my / modal.my
    print(
        f"{args.speed_kmh:g} km/h, order {args.order}, wear law {args.wear_law}; my {table1.my:g} kg vs {modal.my:g} kg"
    )
    print(f"mass ratio {mass_ratio:.3f}; {len(points) * 2} points in {elapsed:.0f} s")
    print("detuning  D [mm]   g_table1 [1/mm]  g_modal [1/mm]  ratio  ratio/mass_ratio")
    for p, q in zip(low, high, strict=True):
        ratio = q.efolds_per_mm / p.efolds_per_mm if p.efolds_per_mm else math.nan
        print(
            f"{p.detuning:+8.4f} {p.diameter_m * 1e3:8.2f} {p.efolds_per_mm:16.3f} {q.efolds_per_mm:15.3f} "
            f"{ratio:6.2f} {ratio / mass_ratio:8.2f}"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())

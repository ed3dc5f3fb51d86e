"""Benchmark: ``fit_frequency`` on 1,000 synthetic wheelsets on a warm atlas (target: under 10 s).

The campaign is ``examples/make_measurements.py``'s (CRH3, levels 300 and 250 km/h, 60 orders,
true f2 581 Hz, speed held to +-1 km/h, seeded). The growth curves come from ``--atlas``: the
shipped CRH3 atlas (default), an atlas file, or, when neither exists, a small atlas built here with
the tests' cut-down growth settings (said so in the output; its build is not timed).

* Warm: the atlas is loaded once (``load_atlas``), and one fit runs untimed first, so the timed
  fits read the growth curves from the loaded atlas and pay no import or first-call cost.
* Timed: ``fit_frequency`` with the law comparison (both profiles, where the atlas holds both
  laws), best of 3, and once without it; ``time.perf_counter``. The 1-minute load average is
  printed beside, since a shared machine skews the times.
* **Target: the fit (with the law comparison) under 10 s.** Printed as PASS/MISS.

Run: ``.venv/bin/python bench/fit.py [--atlas FILE] [--wheelsets 1000]``.
"""

from __future__ import annotations

import argparse
import os
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
TARGET_S = 10.0


def _example():
    from wheelmaint.calibration import campaign

    return campaign


def _atlas(vehicle, choice: str):
    from wheelmaint.atlas.store import build_atlas, load_atlas, shipped_atlas
    from wheelmaint.wear.growth import GrowthSettings

    if choice != "shipped":
        return load_atlas(choice), f"atlas {choice}"
    shipped = shipped_atlas(vehicle)
    if shipped is not None:
        return shipped, f"shipped atlas {shipped.path.name}"
    path = Path(tempfile.mkdtemp(prefix="wheelmaint-bench-fit-")) / "small.sqlite"
    started = time.perf_counter()
    fast = GrowthSettings(min_revolutions=60, max_revolutions=240, radial_wear_um=10.0)
    detunings = (-0.15, -0.03, -0.01, -0.0025, 0.0025, 0.01, 0.05, 0.15, 0.3)
    atlas = build_atlas(vehicle, path, (250.0, 300.0), detunings=detunings, settings=fast, workers=1, convergence=False)
    return atlas, f"no shipped atlas: a small one built here ({time.perf_counter() - started:.0f} s, cut-down settings)"


def main() -> None:
    parser = argparse.ArgumentParser(description="fit_frequency wall time on synthetic wheelsets")
    parser.add_argument("--atlas", default="shipped")
    parser.add_argument("--wheelsets", type=int, default=1000)
    args = parser.parse_args()

    from wheelmaint.calibration.fitting import fit_frequency
    from wheelmaint.fleet.speed import SpeedProfile
    from wheelmaint.parameters import load_vehicle

    vehicle = load_vehicle("crh3")
    atlas, source = _atlas(vehicle, args.atlas)
    profile = SpeedProfile.uniform(1.0)
    campaign = _example().synthetic_campaign(vehicle, wheelsets=args.wheelsets, atlas=atlas, profile=profile)
    print(f"growth curves: {source}; laws {', '.join(atlas.wear_laws)}")
    print(f"campaign: {len(campaign)} wheelsets, {campaign.n_orders} orders, true f2 581 Hz")

    def run(compare: bool):
        return fit_frequency(campaign, vehicle, atlas=atlas, profile=profile, compare_laws=compare)

    run(True)  # warm-up: not timed
    times, result = [], None
    for _ in range(3):
        started = time.perf_counter()
        result = run(True)
        times.append(time.perf_counter() - started)
    started = time.perf_counter()
    run(False)
    single = time.perf_counter() - started
    best = min(times)
    assert result is not None
    print(
        f"fit: f2 = {result.value_hz:.2f} Hz, 90 % {result.low_hz:.2f}-{result.high_hz:.2f} Hz, "
        f"{len(result.profile)} f2 values, law comparison: {result.law_comparison.get('verdict', 'not compared')}"
    )
    print(f"wall time with the law comparison: best {best:.2f} s of {', '.join(f'{t:.2f}' for t in times)} s")
    print(f"wall time of one law: {single:.2f} s; load average (1 min) {os.getloadavg()[0]:.1f}")
    print(f"target < {TARGET_S:g} s: {'PASS' if best < TARGET_S else 'MISS'}")


if __name__ == "__main__":
    main()

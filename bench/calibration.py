"""Benchmark: are the plan's probabilities calibrated? The plan states p_high; the model's future says
what happened.

A synthetic fleet of 2,000 wheelsets (1,000 per level at 300 and 250 km/h, diameters uniform over
831-920 mm, just turned) is planned with f2 = 586.2 Hz +- 1.0 Hz (sd; then again with 0.3 Hz) and
trains holding their level to +-1 km/h, over a 100,000 km horizon with no turning in it (routine
interval 2,000,000 km), so each wheel wears 1.0 mm of diameter (0.5 mm of radius) from where it is.
For every wheelset the plan's ``p_high`` at its own level is the probability that its fastest family
gains at least ``risk.high_efolds_per_mm`` x 0.5 mm = 1.0 e-fold over the horizon.

Each wheelset's future is then simulated 40 times with the model's growth: a true f2 drawn from
N(586.2, sd) Hz, and a speed sequence of 100 km legs, each at level + U(-1, 1) km/h. Along the wear
path (1,000 legs of 0.001 mm of diameter) every family's order k n is computed from the actual speed,
diameter and f2, and its growth read off the model's curves (the shipped atlas: growth against
detuning measured from the coupled model with wear feedback) at that detuning; the e-folds are summed
over the legs. A future "grows" when its fastest family gains at least 1.0 e-fold: the event p_high
states. The plan itself uses 41 quantile nodes of f2, the speed-averaged curve and a 0.005 mm grid;
the simulation uses none of these, so this checks those approximations against draws. It does not
check the model's growth itself against the field (that needs measured polygons: fit-frequency).

Printed: a reliability table (wheelsets binned by p_high; mean p_high and the observed share of
futures that grew) and the two figures the issue asks for. **Targets: of the wheelsets given
p_high >= 0.5, most (> 50 %) of futures grow; of those given p_high < 0.05, few (< 5 %) do.**

Run: ``.venv/bin/python bench/calibration.py`` (about 40 s).
"""

from __future__ import annotations

import tempfile
import time
from pathlib import Path

import numpy as np
import pandas as pd

SEED = 20261216
PER_LEVEL = 1000
LEVELS_KMH = (300.0, 250.0)
F2_HZ = 586.2
F2_SDS_HZ = (1.0, 0.3)  # a fleet-file sd, and what a fit to measured polygons gives (bench/fit.py: ~0.05)
SPEED_HALF_WIDTH_KMH = 1.0
HORIZON_KM, LEG_KM = 100_000.0, 100.0
RADIUS_LOSS_MM_PER_10K_KM = 0.05
FUTURES = 40
BINS = (0.0, 0.05, 0.2, 0.5, 0.8, 1.000001)

FLEET = """\
vehicle: crh3
speed_levels_kmh: [300, 250]
speed_variation_kmh: {variation}
fixed_frequency_hz: {{value: {f2}, sd_hz: {sd}}}
wheel: {{new_diameter_mm: 920, limit_diameter_mm: 830}}
wear: {{radius_loss_mm_per_10k_km: {wear}, law: paper}}
turning: {{interval_km: 2000000}}
planning: {{horizon_km: {horizon}}}
wheelsets_csv: wheelsets.csv
"""


def synthetic_fleet(folder: Path, sd_hz: float) -> Path:
    rng = np.random.default_rng(SEED)
    n = PER_LEVEL * len(LEVELS_KMH)
    wheelsets = pd.DataFrame(
        {
            "id": [f"W{i:05d}" for i in range(n)],
            "diameter_mm": np.round(rng.uniform(831.0, 920.0, n), 2),
            "speed_kmh": np.repeat(LEVELS_KMH, PER_LEVEL),
            "km_since_reprofile": 0,
        }
    )
    wheelsets.to_csv(folder / "wheelsets.csv", index=False)
    path = folder / "fleet.yaml"
    path.write_text(
        FLEET.format(
            variation=SPEED_HALF_WIDTH_KMH, f2=F2_HZ, sd=sd_hz, wear=RADIUS_LOSS_MM_PER_10K_KM, horizon=HORIZON_KM
        )
    )
    return path


def simulate_futures(vehicle, groups, level_kmh: float, d_mm: float, sd_hz: float, rng) -> np.ndarray:
    """E-folds of the fastest family over the horizon in each of FUTURES simulated futures."""
    from wheelmaint.model.kinematics import order_ratio
    from wheelmaint.units import kmh_to_ms

    legs = int(HORIZON_KM / LEG_KM)
    drop_mm = 2.0 * RADIUS_LOSS_MM_PER_10K_KM / 1e4 * LEG_KM  # diameter per leg
    diameters_m = (d_mm - (np.arange(legs) + 0.5) * drop_mm) / 1e3
    f2 = rng.normal(F2_HZ, sd_hz, (FUTURES, 1))
    speeds_ms = kmh_to_ms(level_kmh + rng.uniform(-SPEED_HALF_WIDTH_KMH, SPEED_HALF_WIDTH_KMH, (FUTURES, legs)))
    best = np.full(FUTURES, -np.inf)
    for curves in groups:
        k = curves[0].family
        kn = k * order_ratio(vehicle, speeds_ms, diameters_m, f2)
        orders = np.rint(kn).astype(int)
        delta = kn - orders
        growth = np.zeros_like(kn)
        for curve in curves:
            if not curve.grows:
                continue
            serves = (orders >= 1) & (orders <= 100) & ((orders % k == 0) == curve.coincident if k > 1 else True)
            growth[serves] = curve.growth(delta[serves])
        best = np.maximum(best, growth.sum(axis=1) * drop_mm / 2.0)
    return best


def scenario(sd_hz: float) -> bool:
    """Plan the synthetic fleet with f2 known to +- sd_hz, simulate its futures, print the reliability table."""
    import wheelmaint as wm
    from wheelmaint.atlas.store import curves_for
    from wheelmaint.wear.curves import group_curves

    start = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="wheelmaint-bench-calibration-") as tmp:
        fleet = wm.load_fleet(synthetic_fleet(Path(tmp), sd_hz))
        result = wm.plan_fleet(fleet, value=False)
    plan_s = time.perf_counter() - start
    risk = result.risk
    own = risk[risk["speed_kmh"] == risk["wheelset_id"].map(fleet.wheelsets.set_index("id")["speed_kmh"])]
    threshold = fleet.risk.high_efolds_per_mm * HORIZON_KM * RADIUS_LOSS_MM_PER_10K_KM / 1e4
    curve_set = curves_for(fleet.vehicle, list(LEVELS_KMH), wear_law="paper", atlas=fleet.atlas)
    rng = np.random.default_rng(SEED + 1)
    grown = []
    for _, row in own.iterrows():
        groups = group_curves(curve_set.at(row["speed_kmh"]))
        efolds = simulate_futures(fleet.vehicle, groups, row["speed_kmh"], row["diameter_mm"], sd_hz, rng)
        grown.append(float(np.mean(efolds >= threshold)))
    own = own.assign(observed=grown)
    sim_s = time.perf_counter() - start - plan_s
    print(
        f"{len(own):,} wheelsets at their own level, f2 {F2_HZ:g} +- {sd_hz:g} Hz, +-{SPEED_HALF_WIDTH_KMH:g} km/h, "
        f"horizon {HORIZON_KM:,.0f} km ({threshold:g} e-fold = high threshold x radial wear); "
        f"{FUTURES} simulated futures each, {LEG_KM:g} km legs\n"
        f"plan {plan_s:.1f} s, futures {sim_s:.1f} s\n"
    )
    print(f"{'p_high bin':>14}{'wheelsets':>11}{'mean p_high':>13}{'futures grown':>15}")
    bins = pd.cut(own["p_high"], BINS, right=False)
    for interval, group in own.groupby(bins, observed=True):
        print(
            f"{f'[{interval.left:.2f}, {min(interval.right, 1.0):.2f})':>14}{len(group):>11,}"
            f"{group['p_high'].mean():>13.3f}{group['observed'].mean():>15.3f}"
        )
    high = own[own["p_high"] >= 0.5]
    low = own[own["p_high"] < 0.05]
    high_share, low_share = high["observed"].mean(), low["observed"].mean()
    ok = high_share > 0.5 and low_share < 0.05
    print(
        f"\n{'PASS' if ok else 'MISS'}: f2 sd {sd_hz:g} Hz: of the {len(high):,} wheelsets given p_high >= 0.5, "
        f"{high_share:.1%} of futures grew past the high threshold (target > 50 %); of the {len(low):,} given "
        f"p_high < 0.05, {low_share:.1%} did (target < 5 %). Brier score "
        f"{np.mean((own['p_high'] - own['observed']) ** 2):.4f} (against the observed shares).\n"
    )
    return ok


def main() -> None:
    results = [scenario(sd) for sd in F2_SDS_HZ]
    print("PASS: every scenario" if all(results) else "MISS: at least one scenario")


if __name__ == "__main__":
    main()

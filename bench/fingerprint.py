"""Benchmark: the behavioural model fingerprint of the shipped atlas: its cost, its noise floor, its reach.

The fingerprint (``wheelmaint.wear.fingerprint``) decides whether an atlas is valid for this code:
the code must reproduce the probe set stored in the atlas within the stated tolerances. Measured
here, on the shipped CRH3 atlas's own probe set, in one run:

1. the cost of one probe run: CPU time of this single-threaded process, and wall time (which a
   loaded machine stretches) (target: under 30 s of one core);
2. the noise floor: four parameters acting on different terms (creep, friction, contact
   stiffness, wear) perturbed by 1e-12 relative, a stand-in for a refactor that reorders
   floating-point arithmetic; the largest change of each probed quantity, in units of its
   tolerance (target: below 0.1, so honest refactors pass by a wide margin);
3. the reach: every physics parameter perturbed by ``--perturbation`` (default 1e-4 relative, a
   term of the model scaled by 1.0001; 1e-4 absolute in SI units where the value is 0, one more for
   the initial polygon's order), and the
   growth settings that stand for the kernel's numerics (time step, seed, wear per run); for each,
   the first probe that catches it (cheap probes first, then the growth points one by one) and by
   how many tolerances (target: every one caught that acts on the atlas; the wear coefficient and
   density cancel in the calibration to the natural wear rate, and the severe-wear branch is not
   reached at the probe points: these are listed as NOT CAUGHT and named in docs/decisions.md).

Run from the project root: ``.venv/bin/python bench/fingerprint.py`` (about 2 min on a quiet core).
"""

from __future__ import annotations

import argparse
import dataclasses
import time

from wheelmaint.atlas.reader import _shipped_paths
from wheelmaint.atlas.store import load_atlas
from wheelmaint.parameters import load_vehicle
from wheelmaint.wear import fingerprint as fp
from wheelmaint.wear.growth import GrowthSettings

NOISE = 1e-12
NOISE_ATTRS = ("creep_a", "mu_s", "kr", "rho")
TARGET_CPU_S = 30.0
TARGET_NOISE = 0.1


def excess(recorded: dict, measured: dict, tolerances: dict) -> float:
    """Largest |change| / allowed change over the probe's quantities."""
    worst = 0.0
    for quantity, value in recorded["values"].items():
        got = measured["values"][quantity]
        allowed = fp.allowance(quantity, value, tolerances)
        if value != value or got != got:  # NaN
            continue
        worst = max(worst, abs(got - value) / allowed if allowed else float("inf") * (got != value))
    return worst


def first_catch(vehicle, settings, probes, tolerances):
    """(label, excess) of the first probe outside its tolerance, cheap probes first; None when none is."""
    for probe in sorted(probes, key=lambda p: p["probe"] == "growth"):
        measured = fp.measure_probes(vehicle, settings, [probe])[0]
        ratio = excess(probe, measured, tolerances)
        if ratio > 1.0:
            return fp._label(probe), ratio
    return None


def physics_attrs(vehicle) -> list[str]:
    return [f.name for f in dataclasses.fields(vehicle) if f.type == "float"]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--perturbation", type=float, default=1e-4)
    args = parser.parse_args()
    atlas = load_atlas(_shipped_paths()[0])
    fingerprint = atlas.meta["fingerprint"]
    probes, tolerances = fingerprint["probes"], fingerprint["tolerances"]
    vehicle = load_vehicle(atlas.meta["vehicle"])
    settings = GrowthSettings(**atlas.meta["settings"])

    started = time.perf_counter()
    fp.measure_probes(vehicle, settings, probes)  # warms the compiled kernels
    warm = time.perf_counter() - started
    started, cpu = time.perf_counter(), time.process_time()
    measured = fp.measure_probes(vehicle, settings, probes)
    wall, cpu = time.perf_counter() - started, time.process_time() - cpu
    problems = fp.compare_probes(probes, measured, tolerances)
    verdict = "PASS" if cpu < TARGET_CPU_S else "MISS"
    print(f"1. one probe run: {len(probes)} probes, {sum(len(p['values']) for p in probes)} values, {cpu:.1f} s of "
          f"CPU on one core, {wall:.1f} s wall (first run of the process {warm:.1f} s wall); reproduced: "
          f"{not problems}; {verdict} (target < {TARGET_CPU_S:g} s of one core)")  # fmt: skip

    worst_noise: dict[str, float] = {}
    for attr in NOISE_ATTRS:
        value = getattr(vehicle, attr)
        nudged = dataclasses.replace(vehicle, **{attr: value * (1.0 + NOISE)})
        for old, new in zip(probes, fp.measure_probes(nudged, settings, probes), strict=True):
            worst_noise[old["probe"]] = max(worst_noise.get(old["probe"], 0.0), excess(old, new, tolerances))
    noise = max(worst_noise.values())
    print(f"2. noise floor ({', '.join(NOISE_ATTRS)} x (1 + {NOISE:g})): largest change in tolerances by probe kind "
          + ", ".join(f"{k} {v:.2g}" for k, v in sorted(worst_noise.items()))
          + f"; {'PASS' if noise < TARGET_NOISE else 'MISS'} (target < {TARGET_NOISE:g})")  # fmt: skip

    print(f"3. reach: each parameter changed by {args.perturbation:g} (relative; absolute where 0)")
    missed = []
    cases = []
    for attr in physics_attrs(vehicle):
        value = getattr(vehicle, attr)
        changed = value + 1.0 if attr == "n0" else (value * (1.0 + args.perturbation) if value else args.perturbation)
        cases.append((attr, dataclasses.replace(vehicle, **{attr: changed}), settings))
    for name in ("time_step_s", "seed_um", "radial_wear_um"):
        cases.append((f"settings.{name}", vehicle, dataclasses.replace(
            settings, **{name: getattr(settings, name) * (1.0 + args.perturbation)})))  # fmt: skip
    for name, changed_vehicle, changed_settings in cases:
        caught = first_catch(changed_vehicle, changed_settings, probes, tolerances)
        if caught is None:
            missed.append(name)
            print(f"   {name:<24} NOT CAUGHT")
        else:
            print(f"   {name:<24} caught by {caught[0]} ({caught[1]:.3g} tolerances)")
    verdict = "PASS" if not missed else "MISS: " + ", ".join(missed)
    print(f"   {len(cases) - len(missed)} of {len(cases)} caught; {verdict}")


if __name__ == "__main__":
    main()

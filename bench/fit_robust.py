"""Benchmark: does the f2 fit hold on campaigns it was not made with?

An INDEPENDENT campaign generator (its own code: it does not use the fitter's observation model,
wear paths or speed-averaged curves) grows polygons wheelset by wheelset and order by order, then
``fit_frequency`` is run on each campaign as a depot would run it (told the speed profile's kind
and width and the nominal tread wear, nothing about the device or the fleet's spread).

The generator, per campaign:

* truth: f2 uniform within +-3 % of the model's f2; the atlas's growth curves shifted in detuning
  by U(-0.005, 0.005) per family and scaled by U(0.8, 1.2) (one factor per campaign): the fitter's
  curves are not the truth's;
* per wheelset: a level, km since reprofiling U(5,000, 200,000), the reprofiled diameter
  U(830, 920) mm, its own tread-wear rate 0.05 x (1 + spread N(0, 1)) mm/10,000 km, a measured
  diameter read to 0.2 mm;
* speed: a set of 15 speeds per wheelset drawn from the knob's law (constant, uniform +-1 km/h,
  normal sd 1 km/h) about its level; the growth is the time average over them;
* growth: the path from the reprofiled to the measured diameter in 0.02 mm steps; at each step
  and speed, each family k's nearest order m to k n gains g_k(k n - m - shift_k) x scale x dr;
  the lathe roughness is lognormal (median and spread from the knobs) per order; saturation is
  abrupt (min with the cap) or gradual (d ln a = g (1 - (a / cap)^2) dr while growing), the cap
  lognormal with spread 0.3;
* the device: a floor that is hard (max) or adds power (sqrt(a^2 + F^2)), noise in dB, 2 % of
  wheelsets with one spurious peak of 10-40 dB; optionally an earlier measurement of a third of
  the wheelsets at 60 % of their km (the fitter must use the latest).

Campaign styles the fitter's observation model does not have: a floor that varies per wheelset
(normal in dB, sd 6 dB: devices or set-ups differ), orders that grow without bound and are read
through a soft cap (a = cap tanh(a_linear / cap)), and polygons grown with the crh3-modal atlas's
curves (the lateral modal mass read as 325 kg) while the fitter uses the crh3 reading (1,627 kg);
every fit weighs its campaign under both readings (``reading`` in fit.json) and the row prints
the reading preferred, its ln likelihood ratio and whether the interval was widened for it.

No-information campaigns (no growth at all, every amplitude equal, every order under the floor)
must be refused; their refusals are counted apart.

Per knob value the table gives bias, RMS error, coverage of the 90 % interval, refusal rate and
confident misses (the fit accepted and more than 1 Hz off). **Targets** (pooled over the grid):
coverage >= 85 %, |bias| <= 0.3 Hz, confident misses 0, refusals <= 10 % outside the
no-information rows, and every no-information campaign refused.

Run: ``.venv/bin/python bench/fit_robust.py --quick`` (one campaign per knob value, a few
minutes on one core) or ``--campaigns 10`` for the full grid; ``--part 1/2`` and ``--part 2/2`` in two
processes split the grid (the no-information campaigns run in the last part). ``--seed S+1`` repeats the
grid with each value's second campaign of ``--seed S --campaigns 2``.
"""

from __future__ import annotations

import argparse
import math
import time
from dataclasses import dataclass

import numpy as np

#: What the fitter is told and what the generator does unless a knob says otherwise.
F2_SPAN = 0.03


@dataclass(frozen=True)
class Knobs:
    """One campaign's device and fleet."""

    floor_db: float = -20.0
    floor_kind: str = "hard"  # "hard" (max) or "power" (adds in power)
    roughness_um: float = 0.5
    roughness_spread: float = 0.5  # lognormal sigma
    noise_db: float = 2.0
    saturation_um: float = 30.0
    saturation_kind: str = "abrupt"  # or "gradual"
    wear_spread: float = 0.1
    speed: str = "uniform"  # "constant", "uniform" (+-1 km/h), "normal" (sd 1 km/h)
    levels: tuple[float, ...] = (300.0, 250.0)
    repeats: bool = False
    second_family: bool = True
    wheelsets: int = 300
    growth: bool = True  # False: no polygon grows (pure lathe roughness)
    flat: bool = False  # every amplitude equal
    floor_spread_db: float = 0.0  # the floor varies per wheelset: N(floor_db, this) [dB]
    reading: str = "crh3"  # the parameter set whose atlas grows the polygons ("crh3-modal": 325 kg)


GRID: list[tuple[str, Knobs]] = [
    ("baseline", Knobs()),
    ("floor -25 dB hard", Knobs(floor_db=-25.0)),
    ("floor -12 dB hard", Knobs(floor_db=-12.0)),
    ("floor -5 dB hard", Knobs(floor_db=-5.0)),
    ("floor -20 dB power", Knobs(floor_kind="power")),
    ("floor -12 dB power", Knobs(floor_db=-12.0, floor_kind="power")),
    ("floor -5 dB power", Knobs(floor_db=-5.0, floor_kind="power")),
    ("roughness 0.1 um", Knobs(roughness_um=0.1)),
    ("roughness 1.5 um", Knobs(roughness_um=1.5)),
    ("roughness spread 0.3", Knobs(roughness_spread=0.3)),
    ("roughness spread 0.8", Knobs(roughness_spread=0.8)),
    ("noise 0.5 dB", Knobs(noise_db=0.5)),
    ("noise 3 dB", Knobs(noise_db=3.0)),
    ("saturation 20 um abrupt", Knobs(saturation_um=20.0)),
    ("saturation 40 um abrupt", Knobs(saturation_um=40.0)),
    ("saturation 20 um gradual", Knobs(saturation_um=20.0, saturation_kind="gradual")),
    ("saturation 40 um gradual", Knobs(saturation_um=40.0, saturation_kind="gradual")),
    ("wear spread 0 %", Knobs(wear_spread=0.0)),
    ("wear spread 30 %", Knobs(wear_spread=0.3)),
    ("speed constant", Knobs(speed="constant")),
    ("speed normal sd 1", Knobs(speed="normal")),
    ("one level (300 km/h)", Knobs(levels=(300.0,))),
    ("repeated measurements", Knobs(repeats=True)),
    ("2n growth off", Knobs(second_family=False)),
    ("50 wheelsets", Knobs(wheelsets=50)),
    ("1000 wheelsets", Knobs(wheelsets=1000)),
    # campaign styles the fitter's observation model does not have
    ("floor per wheelset sd 6 dB", Knobs(floor_db=-12.0, floor_spread_db=6.0)),
    ("floor per wheelset, power", Knobs(floor_db=-10.0, floor_spread_db=6.0, floor_kind="power")),
    ("saturation 25 um soft cap", Knobs(saturation_um=25.0, saturation_kind="tanh")),
    # the lateral modal mass read as 325 kg (crh3-modal) by the truth, 1,627 kg by the fitter
    ("grown crh3-modal", Knobs(reading="crh3-modal")),
    ("grown crh3-modal, 1 level", Knobs(reading="crh3-modal", levels=(300.0,))),
]
#: Campaigns that hold no information on f2: refusal is the right answer.
NO_INFORMATION: list[tuple[str, Knobs]] = [
    ("no growth (pure roughness)", Knobs(growth=False)),
    ("every amplitude equal", Knobs(flat=True)),
    ("every order under the floor", Knobs(floor_db=20.0, roughness_um=0.3)),
]
QUICK = {"baseline", "floor per wheelset sd 6 dB", "saturation 25 um soft cap", "grown crh3-modal",
         "floor -12 dB hard", "floor -5 dB power", "roughness 0.1 um", "roughness 1.5 um",
         "roughness spread 0.8", "noise 3 dB", "saturation 20 um gradual", "wear spread 30 %", "speed constant",
         "speed normal sd 1", "repeated measurements", "2n growth off", "50 wheelsets"}  # fmt: skip


def _curves(vehicle, atlas, levels):
    from wheelmaint.atlas.store import curves_for

    return curves_for(vehicle, sorted(levels), wear_law="paper", atlas=atlas, settings=atlas.settings)


def generate(vehicle, curve_set, knobs: Knobs, f2_hz: float, rng: np.random.Generator, n_orders: int = 60):
    """One campaign (Measurements) grown by this module's own code (module docstring)."""
    from wheelmaint.calibration.measurements import Measurements

    w = knobs.wheelsets
    levels = rng.choice(np.asarray(knobs.levels), size=w)
    km = np.round(rng.uniform(5_000.0, 200_000.0, w))
    rate = 0.05 * np.clip(1.0 + knobs.wear_spread * rng.normal(0.0, 1.0, w), 0.2, None)
    span = 2.0 * rate * km / 1e4  # diameter lost since reprofiling [mm]
    start = rng.uniform(830.0 + span, 920.0)
    end = start - span
    shifts = {k: rng.uniform(-0.005, 0.005) for k in (1, 2, 3)}
    scale = rng.uniform(0.8, 1.2)
    ln_a = np.log(knobs.roughness_um) + knobs.roughness_spread * rng.normal(0.0, 1.0, (w, n_orders))
    ln_cap = np.log(knobs.saturation_um) + 0.3 * rng.normal(0.0, 1.0, (w, n_orders))
    families = (1, 2, 3) if knobs.second_family else (1,)
    n_speeds = 15
    if knobs.speed == "constant":
        offsets = np.zeros((w, n_speeds))
    elif knobs.speed == "uniform":
        offsets = rng.uniform(-1.0, 1.0, (w, n_speeds))
    else:
        offsets = rng.normal(0.0, 1.0, (w, n_speeds))
    speeds_ms = (levels[:, None] + offsets) / 3.6
    cos_psi = math.cos(vehicle.psi)
    steps = 200
    earlier = None
    for step in range(steps):
        d_mid = start - (step + 0.5) / steps * span  # [mm]
        dr = 0.5 * span / steps  # [mm of radius]
        n = f2_hz * math.pi * d_mid[:, None] / 1e3 * cos_psi / speeds_ms  # (w, speeds)
        rate_ln = np.zeros((w, n_orders))
        if knobs.growth:
            for k in families:
                m = np.floor(k * n + 0.5).astype(int)
                delta = k * n - m - shifts[k]
                g = np.zeros_like(delta)
                for curve in _family_curves(curve_set, levels, k):
                    level, c = curve
                    at = (levels[:, None] == level) & ((k == 1) | ((m % k == 0) == c.coincident))
                    if at.any():
                        g[at] = c.growth(delta[at])
                ok = (m >= 1) & (m <= n_orders)
                rows = np.repeat(np.arange(w)[:, None], n_speeds, axis=1)
                np.add.at(rate_ln, (rows[ok], m[ok] - 1), scale * g[ok] / n_speeds)
        gain = rate_ln * dr[:, None]
        if knobs.saturation_kind == "abrupt":
            ln_a = np.where(gain > 0, np.minimum(ln_a + gain, np.maximum(ln_cap, ln_a)), ln_a + gain)
        elif knobs.saturation_kind == "tanh":  # unbounded growth, read through a soft cap at the end
            ln_a = np.minimum(ln_a + gain, 40.0)
        else:
            soft = np.where(gain > 0, gain * np.clip(1.0 - np.exp(2.0 * (ln_a - ln_cap)), 0.0, 1.0), gain)
            ln_a = ln_a + soft
        if knobs.repeats and step == int(0.6 * steps):
            earlier = ln_a.copy()
    measured = end + rng.normal(0.0, 0.2, w)

    floor_db = np.full((w, 1), knobs.floor_db)
    if knobs.floor_spread_db > 0:
        floor_db = floor_db + knobs.floor_spread_db * rng.normal(0.0, 1.0, (w, 1))

    def read(ln_amplitude, rows=None):
        rows = np.arange(w) if rows is None else rows
        a = np.exp(ln_amplitude)
        if knobs.saturation_kind == "tanh":
            cap = np.exp(ln_cap[rows])
            a = cap * np.tanh(a / cap)
        floor = 10.0 ** (floor_db[rows] / 20.0)
        shown = np.maximum(a, floor) if knobs.floor_kind == "hard" else np.sqrt(a**2 + floor**2)
        db = 20.0 * np.log10(shown) + rng.normal(0.0, knobs.noise_db, shown.shape)
        spike = np.flatnonzero(rng.random(w) < 0.02)
        spike = spike[spike < db.shape[0]]
        db[spike, rng.integers(4, n_orders, spike.size)] = rng.uniform(10.0, 40.0, spike.size)
        return np.clip(np.round(db, 1), -60.0, 60.0)

    amplitudes = read(ln_a)
    if knobs.flat:
        amplitudes = np.full_like(amplitudes, -6.0)
    ids = [f"W{i:05d}" for i in range(w)]
    diameters, speeds, kms, values = np.round(measured, 1), levels, km, amplitudes
    if earlier is not None:
        third = np.arange(0, w, 3)
        early_d = np.round(start[third] - 0.6 * span[third] + rng.normal(0.0, 0.2, third.size), 1)
        ids = [ids[i] for i in third] + ids
        diameters = np.concatenate((early_d, diameters))
        speeds = np.concatenate((levels[third], speeds))
        kms = np.concatenate((np.round(0.6 * km[third]), kms))
        values = np.vstack((read(earlier[third], third), values))
    return Measurements.from_arrays(ids, diameters, speeds, kms, values)


def _family_curves(curve_set, levels, k):
    out = []
    for level in np.unique(levels):
        for c in curve_set.at(float(level)):
            if c.family == k and c.grows:
                out.append((float(level), c))
    return out


def _profile(knobs: Knobs):
    from wheelmaint.fleet.speed import SpeedProfile

    if knobs.speed == "constant":
        return SpeedProfile.uniform(0.0)
    return SpeedProfile.uniform(1.0) if knobs.speed == "uniform" else SpeedProfile.normal(1.0)


def run_one(vehicle, atlas, curve_sets, model_hz, knobs: Knobs, seed: int) -> dict:
    """Grow one campaign (with the curves of ``knobs.reading``) and fit it under the crh3 reading (which weighs
    the campaign under the crh3-modal reading too, and widens for it unless the data exclude it)."""
    from wheelmaint.calibration.fitting import fit_frequency
    from wheelmaint.errors import InputError

    rng = np.random.default_rng(seed)
    truth = float(model_hz * (1.0 + rng.uniform(-F2_SPAN, F2_SPAN)))
    campaign = generate(vehicle, curve_sets[knobs.reading], knobs, truth, rng)
    started = time.perf_counter()
    try:
        fit = fit_frequency(campaign, vehicle, atlas=atlas, profile=_profile(knobs), compare_laws=False)
    except InputError as error:
        return {"truth": truth, "refused": True, "reason": str(error), "seconds": time.perf_counter() - started}
    return {
        "preferred": _preferred_reading(fit.reading),
        "truth": truth,
        "refused": False,
        "value": fit.value_hz,
        "low": fit.low_hz,
        "high": fit.high_hz,
        "shape": fit.profile_shape.get("verdict"),
        "growth_scale": fit.growth_scale.get("value"),
        "wear_rate_spread": fit.wear_rate_spread.get("value"),
        "seconds": time.perf_counter() - started,
    }


def _preferred_reading(block: dict) -> str:
    """Which reading of the lateral modal mass the fit's own weighing prefers, and whether it widened."""
    if not block.get("weighed"):
        return "not weighed"
    ratio = block["ln_likelihood_ratio_other_to_vehicle"]
    decisive = math.log(block["decisive_ratio"])
    name = "neither"
    if abs(ratio) >= decisive:
        name = block["other_reading"] if ratio > 0 else block["vehicle_reading"]
    return f"{name} ({ratio:+.0f}{', widened' if block['widened'] else ''})"


def summarise(results: list[dict]) -> dict:
    accepted = [r for r in results if not r["refused"]]
    errors = np.array([r["value"] - r["truth"] for r in accepted])
    covered = [r["low"] <= r["truth"] <= r["high"] for r in accepted]
    return {
        "campaigns": len(results),
        "bias": float(errors.mean()) if errors.size else math.nan,
        "rms": float(math.sqrt(np.mean(errors**2))) if errors.size else math.nan,
        "coverage": float(np.mean(covered)) if covered else math.nan,
        "refused": sum(r["refused"] for r in results) / len(results),
        "misses": int(np.sum(np.abs(errors) > 1.0)),
        "half_width": float(np.mean([0.5 * (r["high"] - r["low"]) for r in accepted])) if accepted else math.nan,
    }


def main() -> None:
    parser = argparse.ArgumentParser(description="f2 fit on campaigns from an independent generator")
    parser.add_argument("--quick", action="store_true", help="one campaign for each of a subset of knob values")
    parser.add_argument("--campaigns", type=int, default=3, help="campaigns per knob value (full grid)")
    parser.add_argument("--seed", type=int, default=2026)
    parser.add_argument("--only", default="", help="run the knob values whose name contains this text")
    parser.add_argument("--part", default="1/1", help="K/N: run every N-th knob value from the K-th (parallel runs)")
    args = parser.parse_args()

    from wheelmaint.atlas.store import shipped_atlas
    from wheelmaint.parameters import load_vehicle

    vehicle = load_vehicle("crh3")
    atlas = shipped_atlas(vehicle)
    if atlas is None:
        raise SystemExit("this bench needs the shipped atlas")
    curve_set = _curves(vehicle, atlas, (250.0, 300.0))
    modal = load_vehicle("crh3-modal")
    modal_atlas = shipped_atlas(modal)
    if modal_atlas is None:
        raise SystemExit("this bench needs the shipped crh3-modal atlas")
    curve_sets = {"crh3": curve_set, "crh3-modal": _curves(modal, modal_atlas, (250.0, 300.0))}
    model_hz = float(np.mean([c.model_frequency_hz for c in curve_set.at(300.0) if c.family == 1]))
    # seeds follow a knob value's place in GRID, so --only and --part runs repeat the full run's campaigns
    grid = [(i, name, k) for i, (name, k) in enumerate(GRID) if (not args.quick or name in QUICK)]
    if args.only:
        grid = [(i, name, k) for i, name, k in grid if args.only in name]
    part, parts = (int(x) for x in args.part.split("/"))
    grid = grid[part - 1 :: parts]
    per = 1 if args.quick else args.campaigns
    started = time.perf_counter()
    rows, pooled, quiet = [], [], []
    print(f"model f2 {model_hz:.2f} Hz; truths within +-{100 * F2_SPAN:g} %; {per} campaign(s) per knob value")
    columns = f"{'n':>3s} {'bias Hz':>8s} {'RMS Hz':>7s} {'cover':>6s} {'refused':>8s} {'misses':>6s} {'+-Hz':>6s}"
    print(f"{'knob':28s} {columns}")
    for index, name, knobs in grid:
        seeds = [args.seed + 1000 * index + j for j in range(per)]
        results = [run_one(vehicle, atlas, curve_sets, model_hz, knobs, seed) for seed in seeds]
        pooled.extend(results)
        s = summarise(results)
        rows.append((name, s))
        print(
            f"{name:28s} {s['campaigns']:3d} {s['bias']:8.3f} {s['rms']:7.3f} {s['coverage']:6.2f} "
            f"{s['refused']:8.2f} {s['misses']:6d} {s['half_width']:6.2f}",
            flush=True,
        )
        for r in results:
            if r["refused"]:
                print(f"    refused: {r['reason'][:160]}")
            elif abs(r["value"] - r["truth"]) > 1.0 or not r["low"] <= r["truth"] <= r["high"]:
                print(
                    f"    missed: truth {r['truth']:.2f} Hz, fit {r['value']:.2f} ({r['low']:.2f}-{r['high']:.2f}) Hz"
                )
        readings = ", ".join(str(r.get("preferred", "refused")) for r in results)
        spreads = ", ".join(f"{r['wear_rate_spread']:.2f}" for r in results if not r["refused"])
        print(f"    reading preferred (ln LR crh3-modal to crh3): {readings}; wear-rate spread: {spreads}")
    for name, knobs in [] if args.only or part != parts else NO_INFORMATION:
        r = run_one(vehicle, atlas, curve_sets, model_hz, knobs, args.seed + 99)
        quiet.append(r)
        print(
            f"{name:28s} refused: {'yes' if r['refused'] else 'NO'}"
            + (f" ({r['reason'][:140]})" if r["refused"] else f" ({r['value']:.2f} Hz)")
        )
    total = summarise(pooled)
    print(
        f"{'pooled':28s} {total['campaigns']:3d} {total['bias']:8.3f} {total['rms']:7.3f} {total['coverage']:6.2f} "
        f"{total['refused']:8.2f} {total['misses']:6d} {total['half_width']:6.2f}"
    )
    mark = lambda ok: "PASS" if ok else "MISS"  # noqa: E731
    print(f"coverage {total['coverage']:.2f} >= 0.85: {mark(total['coverage'] >= 0.85)}")
    print(f"|bias| {abs(total['bias']):.3f} <= 0.3 Hz: {mark(abs(total['bias']) <= 0.3)}")
    print(f"confident misses {total['misses']} == 0: {mark(total['misses'] == 0)}")
    print(f"refusals {total['refused']:.2f} <= 0.10 outside the no-information rows: {mark(total['refused'] <= 0.10)}")
    if quiet:
        print(
            f"no-information campaigns refused: {sum(r['refused'] for r in quiet)} of {len(quiet)}: "
            f"{mark(all(r['refused'] for r in quiet))}"
        )
    print(f"wall time {time.perf_counter() - started:.0f} s; mean fit {np.mean([r['seconds'] for r in pooled]):.1f} s")


if __name__ == "__main__":
    main()

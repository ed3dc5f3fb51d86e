"""Benchmark: do the growth figures of every order family converge, as family n's do?

The atlas's growth points (and so every window and risk) rest on two numerical choices of
:class:`~wheelmaint.wear.growth.GrowthSettings`: how many revolutions a run covers (at least
``beat_periods`` beats 1/|k n - m| of the vibration against the polygon, at the matching acceleration
factor) and how much radial wear one run accumulates (``radial_wear_um``). This re-measures points of
the atlas grid with each doubled (:func:`wheelmaint.atlas.store.convergence_variants`), for every order
family (n, 2n, 3n) and class (for 2n and 3n: orders divisible by k, "coincident", and the others) under
both wear laws, at the atlas's middle grid speed (270 km/h), at detunings k n - m = -0.02, 0.0025,
0.01 and 0.05. Every point is measured afresh (no cache); 2 local workers.

Printed: the three figures side by side and the changes, and two checks, PASS/MISS per family:

* **Precision** (the statement of docs/decisions.md): doubling the beats or the wear changes the figure
  by at most 10 % or 0.5 e-folds per mm, wherever |growth| is below 20 e-folds per mm.
* **Decisions** (the target): the risk at the point's diameter (none / medium / high at the plan's
  thresholds 0 and 2 e-folds per mm) is the same under every setting. The risk at a diameter is the
  fastest of the families there, so the point's figure is set beside the other families' growth at the
  same diameter, read from the shipped atlas (the plan's own curves).

Near an integer (|k n - m| = 0.0025, growth about 40 per mm) a run of 43 um takes the seed out of its
linear range and doubling the wear lowers the figure; a risk there is high whatever the figure.

Run: ``.venv/bin/python bench/convergence.py`` (about 2-4 min on 2 cores).

``--far-field`` (issue 26, round 6) instead re-measures a fixed set of atlas points where the fast
solver (``wheelmaint.wear.fastgrowth``) and the shipped atlas disagree, one or two per class of miss
(``FAR_FIELD_POINTS``: family 3 at the speeds of its offset, family 2's coincident orders next to the
fundamental's locking band at 150-170 km/h, the 170 km/h curve of the largest window-edge shift) and
two controls, each under the atlas's settings and with one numerical choice refined at a time: the
time step halved and quartered (the step divides a revolution exactly, so the atlas's step count per
revolution is printed), the wear per run halved (half the acceleration over the same revolutions),
twice the beats at the same wear, a quarter of the seed; then the reference the fast solver is judged
against (``REFERENCE``: a quarter of the step and half the wear per run) and that reference refined
once more (an eighth of the step, a quarter of the wear). Printed beside them: the atlas's figure and
the fast solver's (its fallback off). Every point is measured afresh (no cache), 2 local workers;
about 2 min of CPU (4.5 min wall at load 12).
"""

from __future__ import annotations

import argparse
import time

import numpy as np
import pandas as pd

SPEED_KMH = 270.0
DETUNINGS = (-0.02, 0.0025, 0.01, 0.05)
WORKERS = 2
SMALL_GROWTH = 20.0  # [e-folds/mm]: below this the figure should converge
RELATIVE_TOLERANCE = 0.10  # "a few per cent", with margin
ABSOLUTE_TOLERANCE = 0.5  # [e-folds/mm]: where the figure is near zero

#: ``--far-field``: (speed km/h, law, family, coincident, nominal k n - m, why) of the atlas points re-measured
FAR_FIELD_POINTS = (
    (230.0, "energy", 3, False, -0.03, "3n offset: last point before the step"),
    (230.0, "energy", 3, False, -0.02, "3n offset: first point after the step"),
    (270.0, "energy", 3, True, 0.25, "3n offset"),
    (270.0, "energy", 3, True, 0.35, "3n offset: after the step"),
    (210.0, "paper", 3, True, 0.01, "3n offset"),
    (310.0, "paper", 3, False, -0.35, "3n offset"),
    (150.0, "energy", 2, True, -0.01, "2n coincident next to the band"),
    (150.0, "energy", 2, True, -0.015, "2n coincident next to the band"),
    (160.0, "energy", 2, True, -0.01, "2n coincident next to the band"),
    (150.0, "paper", 2, True, 0.01, "2n coincident next to the band"),
    (170.0, "energy", 2, True, 0.2, "window edge (0 e-folds/mm)"),
    (170.0, "energy", 2, True, 0.25, "window edge (0 e-folds/mm)"),
    (300.0, "paper", 1, True, 0.05, "control"),
    (370.0, "paper", 1, True, -0.015, "control"),
)
#: the converged time-domain reference of round 6: a quarter of the atlas's step, half its wear per run
REFERENCE = {"time_step_s": 1e-4, "radial_wear_um": 21.5}


def measure(vehicle, points, settings) -> list[float]:
    from dataclasses import replace

    from wheelmaint.units import kmh_to_ms
    from wheelmaint.wear.growth import measure_growth_many

    out = [float("nan")] * len(points)
    for law in sorted({p.wear_law for p in points}):
        index = [i for i, p in enumerate(points) if p.wear_law == law]
        jobs = [
            (kmh_to_ms(points[i].speed_kmh), points[i].diameter_m, points[i].order, points[i].family) for i in index
        ]
        measured = measure_growth_many(vehicle, jobs, replace(settings, wear_law=law), workers=WORKERS, use_cache=False)
        for i, g in zip(index, measured, strict=True):
            out[i] = g.efolds_per_mm
    return out


def main() -> None:
    from wheelmaint.atlas.store import atlas_points, convergence_variants
    from wheelmaint.laws.wear import WEAR_LAWS
    from wheelmaint.parameters import load_vehicle
    from wheelmaint.wear.growth import FAMILIES, GrowthSettings

    vehicle = load_vehicle("crh3")
    points = atlas_points(vehicle, [SPEED_KMH], WEAR_LAWS, families=FAMILIES, detunings=DETUNINGS)
    settings = GrowthSettings()
    start = time.perf_counter()
    figures = {"default": measure(vehicle, points, settings)}
    for name, variant in convergence_variants(settings).items():
        figures[name] = measure(vehicle, points, variant)
    wall = time.perf_counter() - start
    table = pd.DataFrame(
        {
            "law": [p.wear_law for p in points],
            "family": [p.family for p in points],
            "class": ["coincident" if p.coincident else ("-" if p.family == 1 else "between") for p in points],
            "order": [p.order for p in points],
            "detuning": [p.nominal_detuning for p in points],
            **figures,
        }
    )
    for name in convergence_variants(settings):
        table[f"change {name}"] = table[name] - table["default"]
    pd.set_option("display.width", 160)
    print(
        f"CRH3 at {SPEED_KMH:g} km/h, {len(points)} points x 3 settings, every point measured afresh on "
        f"{WORKERS} workers: {wall:.0f} s\n"
    )
    print(table.to_string(index=False, float_format=lambda x: f"{x:.3f}"))

    changes = table[[f"change {name}" for name in convergence_variants(settings)]].abs().max(axis=1)
    small = table["default"].abs() < SMALL_GROWTH
    allowed = np.maximum(RELATIVE_TOLERANCE * table["default"].abs(), ABSOLUTE_TOLERANCE)
    precise = (changes <= allowed) | ~small
    others = np.array([other_families_growth(vehicle, p) for p in points])
    risks = {name: risk_class(np.maximum(table[name].to_numpy(), others)) for name in figures}
    same_risk = np.all([risks[name] == risks["default"] for name in figures], axis=0)
    table["fastest other family"] = others
    table["risk"] = risks["default"]
    table["risk same"] = np.where(same_risk, "yes", "NO")
    print()
    print(
        table[["law", "family", "class", "detuning", "fastest other family", "risk", "risk same"]].to_string(
            index=False, float_format=lambda x: f"{x:.3f}"
        )
    )
    print()
    for family in FAMILIES:
        rows = table["family"] == family
        imprecise = table[rows & ~precise]
        print(
            f"{'PASS' if precise[rows].all() else 'MISS'}: family {family}, precision: where |growth| < "
            f"{SMALL_GROWTH:g} e-folds/mm, doubling the beats or the wear changes it by <= {RELATIVE_TOLERANCE:.0%} "
            f"or <= {ABSOLUTE_TOLERANCE:g} e-folds/mm"
            + "".join(
                f"\n      not at {r['law']} {r['class']} k n - m = {r['detuning']:g}: {r['default']:+.2f} -> "
                f"{r['beats x2']:+.2f} (beats x2), {r['wear x2']:+.2f} (wear x2)"
                for _, r in imprecise.iterrows()
            )
        )
        print(
            f"{'PASS' if same_risk[rows].all() else 'MISS'}: family {family}, decisions: the risk at the point's "
            f"diameter is the same under every setting ({int(same_risk[rows].sum())} of {int(rows.sum())} points)"
        )
    large = table[~small]
    if len(large):
        print(
            f"near the integer (|growth| >= {SMALL_GROWTH:g}): {len(large)} points, wear x2 changes them by "
            f"{large['change wear x2'].min():+.1f} to {large['change wear x2'].max():+.1f} e-folds/mm, beats x2 by "
            f"{large['change beats x2'].min():+.1f} to {large['change beats x2'].max():+.1f}"
        )


def _cpu_s() -> float:
    """CPU time of this process and of its finished worker processes [s]."""
    import resource

    own, workers = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + workers.ru_utime + workers.ru_stime


def far_field_variants(settings) -> dict:
    """The settings of ``--far-field``: the atlas's, each choice refined alone, the reference, and the
    reference refined once more."""
    from dataclasses import replace

    dt, wear = settings.time_step_s, settings.radial_wear_um
    return {
        "atlas settings": settings,
        "dt/2": replace(settings, time_step_s=dt / 2),
        "dt/4": replace(settings, time_step_s=dt / 4),
        "wear/2": replace(settings, radial_wear_um=wear / 2),
        "beats x2": replace(settings, beat_periods=2 * settings.beat_periods),
        "seed/4": replace(settings, seed_um=settings.seed_um / 4),
        "reference": replace(settings, **REFERENCE),
        "ref dt/2 wear/2": replace(
            settings, time_step_s=REFERENCE["time_step_s"] / 2, radial_wear_um=REFERENCE["radial_wear_um"] / 2
        ),
    }


def far_field() -> None:
    """``--far-field``: the points where the fast solver and the atlas disagree, re-measured (module docstring)."""
    import sqlite3
    from dataclasses import replace
    from pathlib import Path

    from wheelmaint.parameters import load_vehicle
    from wheelmaint.units import kmh_to_ms
    from wheelmaint.wear.evolution import _steps_per_revolution
    from wheelmaint.wear.fastgrowth import FastGrowthSettings, fast_growth
    from wheelmaint.wear.growth import GrowthSettings, measure_growth_many

    atlas_file = Path(__file__).resolve().parents[1] / "wheelmaint" / "presets" / "crh3-atlas.sqlite"
    with sqlite3.connect(atlas_file) as connection:
        atlas = pd.read_sql_query("SELECT * FROM growth WHERE in_band = 1 AND resolved = 1", connection)
    vehicle = load_vehicle("crh3")
    linearised = FastGrowthSettings(fallback_detuning=0.0, coincident_2n_fallback_detuning=0.0)
    rows = []
    for speed, law, family, coincident, detuning, why in FAR_FIELD_POINTS:
        hit = atlas[
            (atlas["speed_kmh"] == speed)
            & (atlas["wear_law"] == law)
            & (atlas["family"] == family)
            & (atlas["coincident"] == int(coincident))
            & (np.abs(atlas["nominal_detuning"] - detuning) < 1e-9)
        ]
        if len(hit) != 1:
            raise SystemExit(f"no single atlas point at {speed} km/h, {law}, k = {family}, {detuning}")
        row = hit.iloc[0]
        diameter_m, order = float(row["diameter_mm"]) / 1e3, int(row["order"])
        fast = fast_growth(
            vehicle, kmh_to_ms(speed), diameter_m, order, family=family, wear_law=law, settings=linearised
        )
        steps, _ = _steps_per_revolution(vehicle.replace(diameter=diameter_m), kmh_to_ms(speed), 4e-4)
        rows.append(
            {
                "km/h": speed,
                "law": law,
                "k": family,
                "class": "coincident" if coincident or family == 1 else "between",
                "k n - m": detuning,
                "m": order,
                "D mm": round(float(row["diameter_mm"]), 3),
                "steps/rev": steps,
                "why": why,
                "atlas": float(row["efolds_per_mm"]),
                "fast": fast.efolds_per_mm,
            }
        )
    table = pd.DataFrame(rows)
    start = time.perf_counter()
    cpu = _cpu_s()
    for name, variant in far_field_variants(GrowthSettings()).items():
        figures = []
        for i, spec in enumerate(FAR_FIELD_POINTS):
            figures.append((i, spec[1], (kmh_to_ms(spec[0]), table["D mm"][i] / 1e3, int(table["m"][i]), spec[2])))
        values = [float("nan")] * len(figures)
        for law in ("energy", "paper"):
            jobs = [f for f in figures if f[1] == law]
            measured = measure_growth_many(
                vehicle, [f[2] for f in jobs], replace(variant, wear_law=law), workers=WORKERS, use_cache=False
            )
            for (i, _, _), g in zip(jobs, measured, strict=True):
                values[i] = g.efolds_per_mm
        table[name] = values
    wall = time.perf_counter() - start
    pd.set_option("display.width", 250)
    pd.set_option("display.max_columns", 30)
    print(
        f"CRH3, {len(table)} atlas points re-measured under {len(far_field_variants(GrowthSettings()))} settings "
        f"on {WORKERS} workers: {wall:.0f} s wall, {_cpu_s() - cpu:.0f} s of CPU (workers included)\n"
    )
    print(table.drop(columns="why").to_string(index=False, float_format=lambda x: f"{x:.3f}"))
    print()
    for _, r in table.iterrows():
        allowed = max(0.3, 0.1 * abs(r["reference"]))
        print(
            f"{r['km/h']:g} km/h {r['law']} k = {r['k']} {r['class']} at {r['k n - m']:+g} ({r['why']}): "
            f"fast - reference {r['fast'] - r['reference']:+.3f}, "
            f"atlas - reference {r['atlas'] - r['reference']:+.3f}, "
            f"reference refined {r['ref dt/2 wear/2'] - r['reference']:+.3f} e-folds/mm; fast within the issue's "
            f"tolerance of the reference: {'yes' if abs(r['fast'] - r['reference']) <= allowed else 'NO'}"
        )


def other_families_growth(vehicle, point) -> float:
    """The fastest growth of the other families at the point's diameter, from the shipped atlas [1/mm]."""
    from wheelmaint.atlas.store import curves_for
    from wheelmaint.wear.growth import FAMILIES

    curves = _curves(vehicle, point.wear_law, curves_for)
    n = (point.order + point.nominal_detuning) / point.family
    best = -np.inf
    for k in FAMILIES:
        if k == point.family:
            continue
        order = int(round(k * n))
        for curve in curves:
            if curve.family == k and curve.serves(order) and curve.grows:
                best = max(best, float(curve.growth(k * n - order)))
    return best


_CURVES: dict = {}


def _curves(vehicle, law, curves_for):
    if law not in _CURVES:
        _CURVES[law] = curves_for(vehicle, [SPEED_KMH], wear_law=law).at(SPEED_KMH)
    return _CURVES[law]


def risk_class(growth: np.ndarray) -> np.ndarray:
    from wheelmaint.fleet.defaults import RiskThresholds

    t = RiskThresholds()
    return np.where(growth >= t.high_efolds_per_mm, "high", np.where(growth > t.medium_efolds_per_mm, "medium", "none"))


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--far-field", action="store_true", help="the fast solver's misses re-measured (issue 26)")
    if parser.parse_args().far_field:
        far_field()
    else:
        main()

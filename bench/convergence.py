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
from pathlib import Path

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
#: the converged time-domain reference, relative to the settings it checks: a quarter of their step and half
#: their wear per run (round 6, from the atlas's 4e-4 s and 43 um: 1e-4 s and 21.5 um)
REFERENCE = {"time_step_s": 0.25, "radial_wear_um": 0.5}


def reference_settings(settings):
    """``settings`` refined to the reference (``REFERENCE``'s factors on their step and wear per run)."""
    from dataclasses import replace

    return replace(
        settings,
        time_step_s=settings.time_step_s * REFERENCE["time_step_s"],
        radial_wear_um=settings.radial_wear_um * REFERENCE["radial_wear_um"],
    )


def base_settings(wear_um: float | None = None):
    """The package's growth settings, with another wear per run [um] where given (``--base-wear-um``: the
    round-6 studies ran from 43 um)."""
    from dataclasses import replace

    from wheelmaint.wear.growth import GrowthSettings

    return GrowthSettings() if wear_um is None else replace(GrowthSettings(), radial_wear_um=float(wear_um))


#: the reference file's settings (round 7): a quarter of the round-6 atlas's step and a quarter of its wear
#: per run; inside the fallback band the figures still move from half the wear to a quarter
#: (``--fallback``), and the wear per run costs nothing (the revolutions are the beats')
FILE_REFERENCE = {"time_step_s": 1e-4, "radial_wear_um": 10.75}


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
    reference = reference_settings(settings)
    return {
        "atlas settings": settings,
        "dt/2": replace(settings, time_step_s=dt / 2),
        "dt/4": replace(settings, time_step_s=dt / 4),
        "wear/2": replace(settings, radial_wear_um=wear / 2),
        "beats x2": replace(settings, beat_periods=2 * settings.beat_periods),
        "seed/4": replace(settings, seed_um=settings.seed_um / 4),
        "reference": reference,
        "ref dt/2 wear/2": replace(
            reference, time_step_s=reference.time_step_s / 2, radial_wear_um=reference.radial_wear_um / 2
        ),
    }


def far_field(base_wear_um: float | None = None) -> None:
    """``--far-field``: the points where the fast solver and the atlas disagree, re-measured (module docstring)."""
    import sqlite3
    from dataclasses import replace
    from pathlib import Path

    from wheelmaint.parameters import load_vehicle
    from wheelmaint.units import kmh_to_ms
    from wheelmaint.wear.evolution import _steps_per_revolution
    from wheelmaint.wear.fastgrowth import FastGrowthSettings, fast_growth
    from wheelmaint.wear.growth import measure_growth_many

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
    variants = far_field_variants(base_settings(base_wear_um))
    for name, variant in variants.items():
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
        f"CRH3, {len(table)} atlas points re-measured under {len(variants)} settings "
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


#: ``--fallback`` (issue 26, round 7): the speeds of the stratified sample of the fast solver's fallback band
FALLBACK_SPEEDS_KMH = (150.0, 160.0, 170.0, 200.0, 250.0, 270.0, 300.0, 330.0, 350.0)
#: the |2 n - m| of family 2's coincident fallback points, cycled over the sample's speeds
_COINCIDENT_CYCLE = (0.0025, 0.005, 0.0075)


def fallback_sample(atlas: pd.DataFrame, speeds_kmh=FALLBACK_SPEEDS_KMH) -> pd.DataFrame:
    """The stratified sample of ``--fallback``: at each speed one point of family 1, one of family 2 between
    and one of family 2 coincident inside the fast solver's fallback band, the wear law alternating, the
    side of the integer alternating and the coincident |2 n - m| cycling through 0.0025, 0.005, 0.0075."""
    from wheelmaint.wear.fastgrowth import FastGrowthSettings

    planned = FastGrowthSettings()
    inside = atlas[
        [
            planned.falls_back(int(k), int(m), float(d))
            for k, m, d in zip(atlas["family"], atlas["order"], atlas["detuning"], strict=True)
        ]
    ]
    picked = []
    for i, speed in enumerate(speeds_kmh):
        for j, (family, coincident) in enumerate(((1, 1), (2, 0), (2, 1))):
            law = ("paper", "energy")[(i + j) % 2]
            sign = 1.0 if (i + j) % 2 == 0 else -1.0
            size = _COINCIDENT_CYCLE[i % 3] if (family, coincident) == (2, 1) else 0.0025
            hit = inside[
                (inside["speed_kmh"] == speed)
                & (inside["wear_law"] == law)
                & (inside["family"] == family)
                & (inside["coincident"] == coincident)
                & (np.abs(inside["nominal_detuning"] - sign * size) < 1e-9)
            ]
            picked.append(hit)
    return pd.concat(picked).reset_index(drop=True)


def fallback_variants(settings) -> dict:
    """The settings of ``--fallback``: the shipped ones, half the wear per run, half the step with a half,
    a quarter and an eighth of the wear, the reference (``REFERENCE``: a quarter of the step, half the
    wear); the time step and the wear per run refined one at a time from the shipped settings."""
    from dataclasses import replace

    dt, wear = settings.time_step_s, settings.radial_wear_um
    return {
        "shipped": settings,
        "wear/2": replace(settings, radial_wear_um=wear / 2),
        "dt/2 wear/2": replace(settings, time_step_s=dt / 2, radial_wear_um=wear / 2),
        "reference": reference_settings(settings),
        "dt/2 wear/4": replace(settings, time_step_s=dt / 2, radial_wear_um=wear / 4),
        "dt/2 wear/8": replace(settings, time_step_s=dt / 2, radial_wear_um=wear / 8),
    }


def growth_jobs(table: pd.DataFrame, rows: np.ndarray) -> list[tuple[float, float, int, int]]:
    """``measure_growth_many``'s points for ``rows`` of a table of speed_kmh, diameter_mm, order and family:
    (speed [m/s], diameter [m], order, family)."""
    from wheelmaint.units import kmh_to_ms

    return [
        (
            kmh_to_ms(table["speed_kmh"][i]),
            table["diameter_mm"][i] / 1e3,
            int(table["order"][i]),
            int(table["family"][i]),
        )
        for i in rows
    ]


def fallback(speeds_kmh, names, csv, base_wear_um: float | None = None) -> None:
    """``--fallback``: the fast solver's own time-domain fallback points under finer settings."""
    import sqlite3
    from dataclasses import replace
    from pathlib import Path

    from wheelmaint.parameters import load_vehicle
    from wheelmaint.units import kmh_to_ms
    from wheelmaint.wear.growth import measure_growth_many

    atlas_file = Path(__file__).resolve().parents[1] / "wheelmaint" / "presets" / "crh3-atlas.sqlite"
    with sqlite3.connect(atlas_file) as connection:
        atlas = pd.read_sql_query("SELECT * FROM growth WHERE in_band = 1 AND resolved = 1", connection)
    vehicle = load_vehicle("crh3")
    sample = fallback_sample(atlas, speeds_kmh)
    table = sample[["speed_kmh", "wear_law", "family", "coincident", "nominal_detuning", "order", "diameter_mm"]].copy()
    table["atlas"] = sample["efolds_per_mm"]
    table["revolutions"] = sample["revolutions"]
    start, cpu = time.perf_counter(), _cpu_s()
    from wheelmaint.wear.fastgrowth import FastGrowthSettings, fast_growth

    linearised = FastGrowthSettings(fallback_detuning=0.0, coincident_2n_fallback_detuning=0.0)
    table["linearised"] = [
        fast_growth(vehicle, kmh_to_ms(r.speed_kmh), r.diameter_mm / 1e3, int(r.order), family=int(r.family),
                    wear_law=r.wear_law, settings=linearised).efolds_per_mm
        for r in table.itertuples(index=False)
    ]  # fmt: skip
    for name, variant in fallback_variants(base_settings(base_wear_um)).items():
        if names and name not in names:
            continue
        values = np.full(len(table), np.nan)
        for law in ("energy", "paper"):
            rows = np.flatnonzero((table["wear_law"] == law).to_numpy())
            # longest runs first, so the two workers finish together
            rows = rows[np.argsort(-table["revolutions"].to_numpy()[rows], kind="stable")]
            jobs = growth_jobs(table, rows)
            measured = measure_growth_many(vehicle, jobs, replace(variant, wear_law=law), workers=WORKERS)
            values[rows] = [g.efolds_per_mm for g in measured]
        table[name] = values
        print(f"{name}: done ({time.perf_counter() - start:.0f} s wall, {_cpu_s() - cpu:.0f} s of CPU)", flush=True)
    pd.set_option("display.width", 250)
    pd.set_option("display.max_columns", 30)
    print(table.to_string(index=False, float_format=lambda x: f"{x:.3f}"))
    if csv:
        table.to_csv(csv, index=False)


#: ``--write-reference``: the converged time-domain reference file (issue 26, round 7)
REFERENCE_FILE = Path(__file__).resolve().parent / "growth-reference.csv"
#: its grid speeds: every speed of the shipped grid with in-band points
REFERENCE_SPEEDS_KMH = tuple(float(v) for v in range(150, 380, 10))
#: the detuning strata: far field, next to the fallback band (the solver linearises both)
_FAR = 0.02
_SEED = 2607


def reference_sample(atlas: pd.DataFrame, speeds_kmh=REFERENCE_SPEEDS_KMH) -> pd.DataFrame:
    """The points of the reference file, from the atlas grid (its flags, not its figures).

    At every speed and for every family and class (1; 2 between, 2 coincident; 3 between, 3
    coincident): one point in the far field (|k n - m| >= 0.02) and, for families 1 and 2, one next to
    the fallback band (the first grid detunings the fast solver linearises, |k n - m| < 0.02), the
    wear law alternating by speed and class and the detuning drawn at random (seed 2607 and the
    speed, so a part of the file is the same whichever speeds are measured with it); where a
    speed has no in-band family-3 point (150-170 km/h: above the profile filter) a second far-field
    point of family 1 and of family 2 coincident stands in. Then the ``--fallback`` sample: points
    inside the fallback band, measured by the wear runs in every product path.
    """
    from wheelmaint.wear.fastgrowth import FastGrowthSettings

    planned = FastGrowthSettings()
    linearised = np.array(
        [
            not planned.falls_back(int(k), int(m), float(d))
            for k, m, d in zip(atlas["family"], atlas["order"], atlas["detuning"], strict=True)
        ]
    )
    grid = atlas[linearised]
    picked = []
    classes = ((1, 1), (2, 0), (2, 1), (3, 0), (3, 1))
    for speed in speeds_kmh:
        # the draw and the law depend on the speed alone, so the file can be made in parts
        i = int(round(speed / 10.0))
        rng = np.random.default_rng([_SEED, i])
        at = grid[grid["speed_kmh"] == speed]
        wanted = []
        for j, (family, coincident) in enumerate(classes):
            wanted.append((j, family, coincident, "far"))
            if family < 3:
                wanted.append((j, family, coincident, "edge"))
        if not len(at[at["family"] == 3]):
            wanted += [(5, 1, 1, "far"), (6, 2, 1, "far")]
        for j, family, coincident, stratum in wanted:
            law = ("paper", "energy")[(i + j) % 2]
            near = np.abs(at["nominal_detuning"]) < _FAR
            pool = at[
                (at["wear_law"] == law)
                & (at["family"] == family)
                & (at["coincident"] == coincident)
                & (~near if stratum == "far" else near)
            ]
            if len(pool):
                picked.append(pool.iloc[[int(rng.integers(len(pool)))]].assign(stratum=stratum))
    table = pd.concat([*picked, fallback_sample(atlas).assign(stratum="fallback")])
    return table.drop_duplicates(subset=["speed_kmh", "wear_law", "family", "coincident", "nominal_detuning"])


def _code_version() -> dict:
    import subprocess

    from wheelmaint._jit import source_digest
    from wheelmaint.wear.fingerprint import model_version

    root = Path(__file__).resolve().parents[1]
    commit = subprocess.run(["git", "-C", str(root), "rev-parse", "HEAD"], capture_output=True, text=True).stdout
    dirty = subprocess.run(
        ["git", "-C", str(root), "status", "--porcelain", "wheelmaint"], capture_output=True, text=True
    ).stdout
    return {
        "model_version": model_version(),
        "source_digest": source_digest(),
        "git_commit": commit.strip(),
        "wheelmaint_sources_modified": bool(dirty.strip()),
    }


def read_reference(path: Path = REFERENCE_FILE) -> tuple[pd.DataFrame, dict]:
    """The reference file: its rows and its header (settings, command, code version)."""
    import json

    header = {}
    for line in path.read_text().splitlines():
        if not line.startswith("# "):
            break
        key, _, value = line[2:].partition(": ")
        header[key] = json.loads(value) if value[:1] in "{[" else value
    if "code" in header:  # a file of one part names one code version
        header.setdefault("codes", [header.pop("code")])
    return pd.read_csv(path, comment="#"), header


def write_reference(speeds_kmh, out: Path) -> None:
    """``--write-reference``: measure the reference sample at ``speeds_kmh`` by wear runs at ``REFERENCE``
    and merge it into ``out`` (rows of other speeds are kept, so the file can be made in parts)."""
    import json
    import sqlite3
    from dataclasses import asdict, replace

    from wheelmaint.parameters import load_vehicle
    from wheelmaint.wear.growth import GrowthSettings, measure_growth_many

    atlas_file = Path(__file__).resolve().parents[1] / "wheelmaint" / "presets" / "crh3-atlas.sqlite"
    with sqlite3.connect(atlas_file) as connection:
        atlas = pd.read_sql_query("SELECT * FROM growth WHERE in_band = 1 AND resolved = 1", connection)
    sample = reference_sample(atlas[atlas["speed_kmh"].isin(speeds_kmh)], speeds_kmh).reset_index(drop=True)
    keys = ["speed_kmh", "wear_law", "family", "coincident", "nominal_detuning", "order", "diameter_mm", "stratum"]
    table = sample[keys].copy()
    vehicle = load_vehicle("crh3")
    settings = replace(GrowthSettings(), **FILE_REFERENCE)
    start, cpu = time.perf_counter(), _cpu_s()
    measured: list = [None] * len(table)
    for law in ("energy", "paper"):
        rows = np.flatnonzero((table["wear_law"] == law).to_numpy())
        rows = rows[np.argsort(-np.abs(1.0 / sample["nominal_detuning"].to_numpy()[rows]), kind="stable")]
        jobs = growth_jobs(table, rows)
        for i, point in zip(
            rows, measure_growth_many(vehicle, jobs, replace(settings, wear_law=law), workers=WORKERS), strict=True
        ):
            measured[i] = point
    table["detuning"] = [p.detuning for p in measured]
    table["revolutions"] = [p.revolutions for p in measured]
    table["reference_efolds_per_mm"] = [p.efolds_per_mm for p in measured]
    table["reference_phase_rad_per_mm"] = [p.phase_rad_per_mm for p in measured]
    command = "bench/convergence.py --write-reference" + (
        "" if tuple(speeds_kmh) == REFERENCE_SPEEDS_KMH else " --speeds " + " ".join(f"{v:g}" for v in speeds_kmh)
    )
    header = {"commands": [], "runs_cpu_s": []}
    if out.exists():
        old, header = read_reference(out)
        table = pd.concat([old[~old["speed_kmh"].isin(speeds_kmh)], table])
    header["codes"] = [*header.get("codes", []), _code_version()]
    header["commands"] = [*header.get("commands", []), command]
    header["runs_cpu_s"] = [*header.get("runs_cpu_s", []), round(_cpu_s() - cpu)]
    table = table.sort_values(["speed_kmh", "wear_law", "family", "coincident", "nominal_detuning"])
    lines = [
        "# what: converged time-domain growth of CRH3 (preset crh3) at points of the atlas grid, by wear runs only "
        "(wheelmaint.wear.growth.measure_growth: a spin-up and two +-seeded DOP853 wear runs); "
        "never by the fast solver",
        f"# settings: {json.dumps({k: v for k, v in asdict(settings).items() if k != 'wear_law'}, sort_keys=True)}",
        f"# codes: {json.dumps(header['codes'], sort_keys=True)}",
        f"# commands: {json.dumps(header['commands'])}",
        f"# runs_cpu_s: {json.dumps(header['runs_cpu_s'])}",
        "# units: speed_kmh [km/h], diameter_mm [mm], detuning = k n - m [-], growth [e-folds/mm], phase [rad/mm]",
    ]
    out.write_text("\n".join(lines) + "\n" + table.to_csv(index=False, float_format="%.10g"))
    print(f"{len(sample)} points in {time.perf_counter() - start:.0f} s wall, {_cpu_s() - cpu:.0f} s of CPU; {out}")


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
    parser.add_argument("--fallback", action="store_true", help="the fast solver's fallback points, refined")
    parser.add_argument("--variants", nargs="+", help="--fallback: only these settings (default all)")
    parser.add_argument("--speeds", type=float, nargs="+", default=list(FALLBACK_SPEEDS_KMH))
    parser.add_argument("--csv", help="--fallback: write the table here")
    parser.add_argument(
        "--base-wear-um",
        type=float,
        help="--fallback, --far-field: refine from this wear per run [um] instead of the package's "
        "(43 reproduces round 6's studies)",
    )
    parser.add_argument("--write-reference", action="store_true", help="measure (part of) bench/growth-reference.csv")
    args = parser.parse_args()
    if args.write_reference:
        write_reference(args.speeds, REFERENCE_FILE)
    elif args.fallback:
        fallback(args.speeds, args.variants, args.csv, args.base_wear_um)
    elif args.far_field:
        far_field(args.base_wear_um)
    else:
        main()

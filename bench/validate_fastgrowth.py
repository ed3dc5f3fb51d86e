"""Benchmark: the linear-response growth solver (``wheelmaint.wear.fastgrowth``) against the shipped
atlas's time-domain measurements.

Case: the shipped CRH3 atlas (``wheelmaint/presets/crh3-atlas.sqlite``, measured by spin-up plus two
seeded DOP853 wear runs per point; data this code did not make). For each atlas point at the chosen
speeds (default 250 and 300 km/h; ``--all-speeds`` for the whole grid), both wear laws, every family
and every detuning of the grid, ``fast_growth`` is evaluated at the point's own diameter and order
with the fallback switched off, so every point is the linearisation's own figure.

Printed:

* per speed, law and family: points, how many are within the issue's tolerance (10 % or 0.3
  e-folds/mm, whichever is larger) among those with |k n - m| >= 0.01, the largest difference
  there and where it sits (detuning, order), and the largest difference closer to the integer;
* the worst points overall;
* the locking band: per |k n - m| up to 0.015 and class (family, coincident or between), the share
  of points within the issue's tolerance, within 20 % or 0.3 e-folds/mm, and of the same risk class
  (growth <= 0, between 0 and 2, >= 2 e-folds/mm), and whether the solver linearises there or falls
  back to the wear runs (``FastGrowthSettings.falls_back``);
* window edges: per curve (speed, law, family, class), the diameters where the growth crosses the
  example fleet's risk thresholds (0 and 2 e-folds/mm), by linear interpolation along the curve's
  grid, from the atlas and from the fast solver *as plans use it* (the time-domain figure where
  the solver falls back), paired in order; the largest shift in mm;
* the wall time of the whole comparison (one orbit per speed and law, shared by every point).

Targets, printed as PASS/MISS: every point with |k n - m| >= 0.01 within the tolerance; every point
the solver linearises closer to the integer within 20 % or 0.3 e-folds/mm, and of the atlas's risk
class; every window edge within 0.2 mm (and the same number of edges on every curve).

The atlas is itself a finite time-domain measurement (DOP853 at 4e-4 s, 43 um of wear per run), and
``bench/convergence.py --far-field`` shows it unconverged where the two disagree (issue 26, round 6).
``--reference N`` therefore also measures a converged time-domain reference (``convergence.REFERENCE``:
a quarter of the atlas's step, half its wear per run; every other setting the atlas's) at a stated
subsample of the points with |k n - m| >= 0.01: the worst point against the atlas at every speed,
and N more drawn at random (seed 26). Printed: per speed and family, the fast solver and
the atlas each within the issue's tolerance of the reference, and the largest differences. With
``--reference-edges``, per speed the curve with the largest window-edge shift (atlas against fast),
where above 0.02 mm, is re-measured at the grid points that bracket both crossings, and each crossing found between two
re-measured points is set beside the fast solver's and the atlas's; the target applies to the edges
between two linearised points (an edge between wear-run points, inside the fallback band, is the
atlas's own figure in both). The reference points are cached on disk like any growth point (a
rerun is quick).

``--coincident-band [D ...]`` (issue 26, round 6: the coincident band) measures the reference at every
coincident point of family 2 at the chosen speeds, both laws and signs, at |2 n - m| = D (default
``COINCIDENT_DETUNINGS``: the grid's 0.005, 0.0075, 0.01 and 0.015; it has no 0.0125), and prints per
|2 n - m| the fast solver's linearisation (fallback off) and the atlas each within the issue's tolerance
(10 % or 0.3 e-folds/mm) and of the reference's risk class, and the smallest |2 n - m| from which the
fast solver holds every point of the sample: the candidate ``COINCIDENT_2N_FALLBACK_DETUNING``. Six
speeds at the four detunings: ~150 s of CPU, 3.5 min wall at load 2-8 (bench/README.md).

``--reference-file [CSV]`` (issue 26, round 7) compares any atlases (``--atlas A B ...``, default the
shipped one) and the fast solver with the converged time-domain reference file
(``bench/growth-reference.csv``, made by ``bench/convergence.py --write-reference`` from wear runs only;
it is read, not re-run): per stratum (far field, next to the fallback band, inside it), per family and
class and per speed, each within the tolerance (the issue's 10 % or 0.3 e-folds/mm at |k n - m| >= 0.01,
20 % or 0.3 inside) and of the reference's risk class, and the largest difference and where it sits.
The fast solver's column is its linearisation where it linearises (empty where it falls back to the
wear runs: there an atlas holds its wear runs). Since round 7 the shipped atlas is itself built by the
fast solver, so the comparisons above against "the atlas" compare the solver with itself unless
``--atlas`` names a time-domain atlas (e.g. the round-6 one: ``git show
b05f813:wheelmaint/presets/crh3-atlas.sqlite > old.sqlite``).

Run from the project root: ``.venv/bin/python bench/validate_fastgrowth.py`` (~20 s after the
first compilation; ``--all-speeds`` ~2 min; ``--reference 30`` adds about 1 min of CPU and
``--reference-edges`` about 4.5 min, on 2 workers). Options: ``--speeds 250 300``, ``--all-speeds``,
``--csv FILE`` (every point, fast against atlas), ``--reference N``, ``--reference-edges``,
``--coincident-band [D ...]``, ``--workers``.
"""

from __future__ import annotations

import argparse
import sqlite3
import time
from dataclasses import replace
from pathlib import Path

import numpy as np
import pandas as pd

from wheelmaint.parameters import load_vehicle
from wheelmaint.units import kmh_to_ms
from wheelmaint.wear.fastgrowth import FastGrowthSettings, fast_growth
from wheelmaint.wear.growth import GrowthSettings, measure_growth_many

ROOT = Path(__file__).resolve().parents[1]
ATLAS = ROOT / "wheelmaint" / "presets" / "crh3-atlas.sqlite"
RESOLVED_DETUNING = 0.01  # the tolerance applies from here outwards
BAND_TOLERANCE = 0.2  # relative tolerance validated for the linearised points inside 0.01
BAND_EDGE = 0.015  # the band table's outer |k n - m|


def tolerance(atlas: np.ndarray, relative: float = 0.1) -> np.ndarray:
    """The issue's tolerance: 10 % of the atlas figure or 0.3 e-folds/mm, whichever is larger."""
    return np.maximum(0.3, relative * np.abs(atlas))


def risk_class(growth: np.ndarray) -> np.ndarray:
    """0, 1, 2 for growth <= 0, in (0, 2], above 2 e-folds/mm (the example fleet's thresholds)."""
    return np.searchsorted(np.array(THRESHOLDS_EFOLDS_PER_MM), growth, side="left")


def compare(speeds_kmh: list[float] | None, atlas_path: Path = ATLAS) -> pd.DataFrame:
    """Every in-band, resolved atlas point at ``speeds_kmh`` (None: all) with its fast figure."""
    with sqlite3.connect(f"file:{atlas_path}?mode=ro", uri=True) as connection:
        table = pd.read_sql_query("SELECT * FROM growth WHERE in_band = 1 AND resolved = 1", connection)
    if speeds_kmh is not None:
        table = table[table["speed_kmh"].isin(speeds_kmh)]
    vehicle = load_vehicle("crh3")
    settings = FastGrowthSettings(fallback_detuning=0.0, coincident_2n_fallback_detuning=0.0)
    planned = FastGrowthSettings()
    fast = []
    for row in table.itertuples(index=False):
        point = fast_growth(
            vehicle,
            kmh_to_ms(row.speed_kmh),
            row.diameter_mm / 1e3,
            int(row.order),
            family=int(row.family),
            wear_law=row.wear_law,
            settings=settings,
        )
        fast.append(point.efolds_per_mm)
    table = table.assign(fast_efolds_per_mm=fast)
    table["difference"] = table["fast_efolds_per_mm"] - table["efolds_per_mm"]
    table["within"] = np.abs(table["difference"]) <= tolerance(table["efolds_per_mm"].to_numpy())
    table["within_band_tolerance"] = np.abs(table["difference"]) <= tolerance(
        table["efolds_per_mm"].to_numpy(), BAND_TOLERANCE
    )
    table["same_class"] = risk_class(table["fast_efolds_per_mm"].to_numpy()) == risk_class(
        table["efolds_per_mm"].to_numpy()
    )
    table["resolved_detuning"] = np.abs(table["detuning"]) >= RESOLVED_DETUNING
    table["linearised"] = [
        not planned.falls_back(int(k), int(m), float(d))
        for k, m, d in zip(table["family"], table["order"], table["detuning"], strict=True)
    ]
    return table


def band(table: pd.DataFrame) -> pd.DataFrame:
    """The linearisation near the integer, per |k n - m| and class, against the atlas."""
    near = table[np.abs(table["detuning"]) < BAND_EDGE + 1e-6]
    near = near.assign(abs_detuning=np.round(np.abs(near["detuning"]), 4))
    rows = []
    for (detuning, family, coincident), group in near.groupby(["abs_detuning", "family", "coincident"]):
        rows.append(
            {
                "abs_detuning": detuning,
                "k": family,
                "class": "coincident" if coincident or family == 1 else "between",
                "points": len(group),
                "within_10pct": round(float(group["within"].mean()), 2),
                "within_20pct": round(float(group["within_band_tolerance"].mean()), 2),
                "same_risk_class": round(float(group["same_class"].mean()), 2),
                "largest_diff": round(float(group["difference"].abs().max()), 2),
                "solver": "linearised" if group["linearised"].all() else "wear runs",
            }
        )
    return pd.DataFrame(rows)


def summary(table: pd.DataFrame) -> pd.DataFrame:
    rows = []
    for (speed, law, family), group in table.groupby(["speed_kmh", "wear_law", "family"]):
        far = group[group["resolved_detuning"]]
        near = group[~group["resolved_detuning"]]
        worst = far.loc[far["difference"].abs().idxmax()] if len(far) else None
        rows.append(
            {
                "speed_kmh": speed,
                "law": law,
                "k": family,
                "points": len(group),
                "within_tol": f"{int(far['within'].sum())}/{len(far)}",
                "max_diff_efolds_per_mm": None if worst is None else round(float(worst["difference"]), 3),
                "at_detuning": None if worst is None else round(float(worst["detuning"]), 4),
                "at_order": None if worst is None else int(worst["order"]),
                "atlas_there": None if worst is None else round(float(worst["efolds_per_mm"]), 3),
                "max_diff_near_integer": round(float(near["difference"].abs().max()), 3) if len(near) else None,
            }
        )
    return pd.DataFrame(rows)


THRESHOLDS_EFOLDS_PER_MM = (0.0, 2.0)  # the example fleet's medium and high risk thresholds
EDGE_TARGET_MM = 0.2
EDGE_RECHECK_MM = 0.02  # --reference-edges re-measures a speed's largest shift when above this


def crossings(diameter_mm: np.ndarray, growth: np.ndarray, threshold: float) -> list[float]:
    """Diameters [mm] where the growth crosses ``threshold``, by linear interpolation on the grid."""
    order = np.argsort(diameter_mm)
    d, g = diameter_mm[order], growth[order] - threshold
    out = []
    for i in range(len(d) - 1):
        if g[i] == 0.0 or g[i] * g[i + 1] < 0.0:
            out.append(float(d[i] - g[i] * (d[i + 1] - d[i]) / (g[i + 1] - g[i])))
    return out


def edges(table: pd.DataFrame) -> pd.DataFrame:
    """Window edges of every curve, atlas against the fast solver with its fallback."""
    as_planned = np.where(table["linearised"], table["fast_efolds_per_mm"], table["efolds_per_mm"])
    table = table.assign(as_planned=as_planned)
    rows = []
    for (speed, law, family, coincident), curve in table.groupby(["speed_kmh", "wear_law", "family", "coincident"]):
        for threshold in THRESHOLDS_EFOLDS_PER_MM:
            d = curve["diameter_mm"].to_numpy()
            atlas = crossings(d, curve["efolds_per_mm"].to_numpy(), threshold)
            fast = crossings(d, curve["as_planned"].to_numpy(), threshold)
            shift = max((abs(a - b) for a, b in zip(atlas, fast, strict=False)), default=0.0)
            rows.append(
                {
                    "speed_kmh": speed,
                    "law": law,
                    "k": family,
                    "coincident": coincident,
                    "threshold": threshold,
                    "edges_atlas": len(atlas),
                    "edges_fast": len(fast),
                    "max_shift_mm": round(shift, 3),
                }
            )
    return pd.DataFrame(rows)


def crossing_intervals(diameter_mm: np.ndarray, growth: np.ndarray, threshold: float) -> list[int]:
    """Positions i (in diameter order) with the crossing of ``threshold`` between points i and i + 1,
    as :func:`crossings` finds them."""
    g = growth[np.argsort(diameter_mm)] - threshold
    return [i for i in range(len(g) - 1) if g[i] == 0.0 or g[i] * g[i + 1] < 0.0]


def _convergence_bench():
    """``bench/convergence.py``, beside this script: the reference's one home."""
    import sys

    sys.path.insert(0, str(Path(__file__).resolve().parent))
    import convergence

    return convergence


def reference_settings() -> GrowthSettings:
    """The converged time-domain reference (``bench/convergence.py``, ``REFERENCE``)."""
    return _convergence_bench().reference_settings(GrowthSettings())


def measure_reference(table: pd.DataFrame, workers: int) -> np.ndarray:
    """The reference figure [e-folds/mm] at each row of ``table`` (atlas points), by wear runs."""
    vehicle = load_vehicle("crh3")
    out = np.full(len(table), np.nan)
    for law in sorted(set(table["wear_law"])):
        rows = np.flatnonzero((table["wear_law"] == law).to_numpy())
        jobs = [
            (kmh_to_ms(r.speed_kmh), r.diameter_mm / 1e3, int(r.order), int(r.family))
            for r in table.iloc[rows].itertuples(index=False)
        ]
        measured = measure_growth_many(vehicle, jobs, replace(reference_settings(), wear_law=law), workers=workers)
        out[rows] = [g.efolds_per_mm for g in measured]
    return out


def reference_sample(table: pd.DataFrame, n_random: int) -> pd.DataFrame:
    """The worst point against the atlas at every speed with |k n - m| >= 0.01, and ``n_random`` more
    at random (seed 26)."""
    far = table[table["resolved_detuning"]]
    worst = far.loc[far.groupby("speed_kmh")["difference"].apply(lambda d: d.abs().idxmax())]
    rest = far.drop(worst.index)
    rng = np.random.default_rng(26)
    picked = rest.iloc[rng.choice(len(rest), size=min(n_random, len(rest)), replace=False)]
    return pd.concat([worst.assign(chosen="worst"), picked.assign(chosen="random")])


def reference_summary(sample: pd.DataFrame) -> pd.DataFrame:
    """Per speed and family: the fast solver and the atlas within the issue's tolerance of the reference."""
    allowed = tolerance(sample["reference"].to_numpy())
    sample = sample.assign(
        fast_minus_ref=sample["fast_efolds_per_mm"] - sample["reference"],
        atlas_minus_ref=sample["efolds_per_mm"] - sample["reference"],
    )
    sample = sample.assign(
        fast_ok=np.abs(sample["fast_minus_ref"]) <= allowed, atlas_ok=np.abs(sample["atlas_minus_ref"]) <= allowed
    )
    rows = []
    for (speed, family), group in sample.groupby(["speed_kmh", "family"]):
        worst = group.loc[group["fast_minus_ref"].abs().idxmax()]
        rows.append(
            {
                "speed_kmh": speed,
                "k": family,
                "points": len(group),
                "fast_within": f"{int(group['fast_ok'].sum())}/{len(group)}",
                "atlas_within": f"{int(group['atlas_ok'].sum())}/{len(group)}",
                "max_fast_minus_ref": round(float(worst["fast_minus_ref"]), 3),
                "at": f"{worst['wear_law']} d={worst['detuning']:+.3f} m={int(worst['order'])}",
                "ref_there": round(float(worst["reference"]), 3),
                "max_atlas_minus_ref": round(float(group["atlas_minus_ref"].abs().max()), 3),
            }
        )
    return pd.DataFrame(rows)


def reference_edges(table: pd.DataFrame, window: pd.DataFrame, workers: int) -> pd.DataFrame:
    """Per speed, the curve-threshold with the largest window-edge shift, its crossings from the reference."""
    as_planned = np.where(table["linearised"], table["fast_efolds_per_mm"], table["efolds_per_mm"])
    table = table.assign(as_planned=as_planned)
    picks = window.loc[window.groupby("speed_kmh")["max_shift_mm"].idxmax()]
    picks = picks[picks["max_shift_mm"] > EDGE_RECHECK_MM]
    curves, positions = [], []
    for pick in picks.itertuples(index=False):
        curve = table[
            (table["speed_kmh"] == pick.speed_kmh)
            & (table["wear_law"] == pick.law)
            & (table["family"] == pick.k)
            & (table["coincident"] == pick.coincident)
        ].sort_values("diameter_mm")
        d = curve["diameter_mm"].to_numpy()
        wanted = set()
        for values in (curve["efolds_per_mm"].to_numpy(), curve["as_planned"].to_numpy()):
            for i in crossing_intervals(d, values, pick.threshold):
                wanted |= {i, i + 1}
        curves.append((pick, curve))
        positions.append(sorted(wanted))
    measured = pd.concat([curve.iloc[pos] for (_, curve), pos in zip(curves, positions, strict=True)])
    reference = measure_reference(measured, workers)
    rows, k = [], 0
    for (pick, curve), pos in zip(curves, positions, strict=True):
        ref = dict(zip(pos, reference[k : k + len(pos)], strict=True))
        k += len(pos)
        d = curve["diameter_mm"].to_numpy()
        ref_edges = [
            float(d[i] - (ref[i] - pick.threshold) * (d[i + 1] - d[i]) / (ref[i + 1] - ref[i]))
            for i in pos
            if i + 1 in ref and (ref[i] - pick.threshold) * (ref[i + 1] - pick.threshold) < 0.0
        ]
        fast = crossings(d, curve["as_planned"].to_numpy(), pick.threshold)
        # an edge between two points the solver hands to the wear runs is the atlas's own figure
        linear = curve["linearised"].to_numpy()
        solver = [
            "linearised" if linear[i] and linear[i + 1] else "wear runs"
            for i in crossing_intervals(d, curve["as_planned"].to_numpy(), pick.threshold)
        ]
        atlas = crossings(d, curve["efolds_per_mm"].to_numpy(), pick.threshold)

        def nearest(edges_mm: list[float], to: float) -> float:
            return min(edges_mm, key=lambda e: abs(e - to)) if edges_mm else float("nan")

        for edge, by in zip(fast, solver, strict=True):
            r = nearest(ref_edges, edge)
            rows.append(
                {
                    "speed_kmh": pick.speed_kmh,
                    "law": pick.law,
                    "k": pick.k,
                    "coincident": pick.coincident,
                    "threshold": pick.threshold,
                    "solver": by,
                    "fast_edge_mm": round(edge, 3),
                    "atlas_edge_mm": round(nearest(atlas, edge), 3),
                    "reference_edge_mm": round(r, 3),
                    "fast_minus_ref_mm": round(edge - r, 3),
                    "atlas_minus_ref_mm": round(nearest(atlas, edge) - r, 3),
                }
            )
    return pd.DataFrame(rows)


#: ``--coincident-band``: the |2 n - m| of the grid measured against the reference
COINCIDENT_DETUNINGS = (0.005, 0.0075, 0.01, 0.015)


def coincident_band(
    table: pd.DataFrame, workers: int, detunings: tuple[float, ...] = COINCIDENT_DETUNINGS
) -> pd.DataFrame:
    """Family 2's coincident points at |2 n - m| in ``detunings`` with their reference figure and verdicts."""
    abs_detuning = np.round(np.abs(table["detuning"]), 4)
    sample = table[(table["family"] == 2) & table["coincident"].astype(bool) & abs_detuning.isin(detunings)]
    sample = sample.assign(abs_detuning=abs_detuning[sample.index])
    sample = sample.assign(reference=measure_reference(sample, workers))
    allowed = tolerance(sample["reference"].to_numpy())
    ref_class = risk_class(sample["reference"].to_numpy())
    return sample.assign(
        fast_ok=np.abs(sample["fast_efolds_per_mm"] - sample["reference"]) <= allowed,
        fast_class=risk_class(sample["fast_efolds_per_mm"].to_numpy()) == ref_class,
        atlas_ok=np.abs(sample["efolds_per_mm"] - sample["reference"]) <= allowed,
        atlas_class=risk_class(sample["efolds_per_mm"].to_numpy()) == ref_class,
    )


def coincident_band_summary(sample: pd.DataFrame) -> pd.DataFrame:
    """Per |2 n - m|: how many points the fast solver and the atlas hold against the reference."""
    rows = []
    for detuning, group in sample.groupby("abs_detuning"):
        worst = group.loc[(group["fast_efolds_per_mm"] - group["reference"]).abs().idxmax()]
        rows.append(
            {
                "abs_2n_minus_m": detuning,
                "points": len(group),
                "fast_within": f"{int(group['fast_ok'].sum())}/{len(group)}",
                "fast_class": f"{int(group['fast_class'].sum())}/{len(group)}",
                "atlas_within": f"{int(group['atlas_ok'].sum())}/{len(group)}",
                "atlas_class": f"{int(group['atlas_class'].sum())}/{len(group)}",
                "max_fast_minus_ref": round(float(worst["fast_efolds_per_mm"] - worst["reference"]), 2),
                "at": f"{worst['speed_kmh']:g} {worst['wear_law']} d={worst['detuning']:+.4f} m={int(worst['order'])}",
                "ref_there": round(float(worst["reference"]), 2),
                "max_atlas_minus_ref": round(float((group["efolds_per_mm"] - group["reference"]).abs().max()), 2),
            }
        )
    return pd.DataFrame(rows)


def smallest_coincident_band(sample: pd.DataFrame) -> float:
    """The smallest measured |2 n - m| with every point of the sample at or beyond it held by the fast
    solver (within the issue's tolerance of the reference and of its class); NaN if none holds."""
    held = sample["fast_ok"] & sample["fast_class"]
    for edge in sorted(set(sample["abs_detuning"])):
        if bool(held[sample["abs_detuning"] >= edge].all()):
            return float(edge)
    return float("nan")


#: ``--reference-file``: the rows of an atlas and of the reference file are matched by this key
_POINT_KEY = ["speed_kmh", "wear_law", "family", "coincident", "nominal_detuning"]
_DIAMETER_MATCH_MM = 1e-6  # the same grid point: the diameters agree to this


def against_reference_file(
    atlas_paths: list[Path], path: Path | None = None, *, with_fast: bool = True
) -> pd.DataFrame:
    """Every point of the reference file (``bench/growth-reference.csv``, wear runs only; not re-run)
    with each atlas's figure and the fast solver's (its linearisation where it linearises, NaN where it
    falls back to the wear runs; left out with ``with_fast=False``), and their verdicts: within the
    tolerance (the issue's 10 % or 0.3 e-folds/mm at |k n - m| >= 0.01, 20 % or 0.3 inside) and of the
    reference's risk class."""
    convergence = _convergence_bench()
    reference, _ = convergence.read_reference(path or convergence.REFERENCE_FILE)
    reference = reference.sort_values(_POINT_KEY).reset_index(drop=True)
    ref = reference["reference_efolds_per_mm"].to_numpy()
    near = np.abs(reference["detuning"].to_numpy()) < RESOLVED_DETUNING
    allowed = np.where(near, tolerance(ref, BAND_TOLERANCE), tolerance(ref))
    ref_class = risk_class(ref)
    out = reference.assign(tolerance=allowed)
    for atlas_path in atlas_paths:
        with sqlite3.connect(f"file:{atlas_path}?mode=ro", uri=True) as connection:
            atlas = pd.read_sql_query("SELECT * FROM growth", connection)
        merged = reference[[*_POINT_KEY, "diameter_mm"]].merge(atlas, on=_POINT_KEY, how="left", suffixes=("", "_a"))
        if (
            len(merged) != len(reference)
            or merged["diameter_mm_a"].isna().any()  # a reference point the atlas does not hold
            or (np.abs(merged["diameter_mm"] - merged["diameter_mm_a"]) > _DIAMETER_MATCH_MM).any()
        ):
            raise SystemExit(f"{atlas_path}: not the grid of the reference file (a point is missing or moved)")
        name = atlas_path.stem
        g = merged["efolds_per_mm"].to_numpy()
        out[name] = g
        out[f"{name}_within"] = np.abs(g - ref) <= allowed
        out[f"{name}_class"] = risk_class(g) == ref_class
    if not with_fast:
        return out
    vehicle = load_vehicle("crh3")
    planned = FastGrowthSettings()
    linearised = FastGrowthSettings(fallback_detuning=0.0, coincident_2n_fallback_detuning=0.0)
    fast = []
    for row in reference.itertuples(index=False):
        if planned.falls_back(int(row.family), int(row.order), float(row.detuning)):
            fast.append(np.nan)
            continue
        point = fast_growth(
            vehicle, kmh_to_ms(row.speed_kmh), row.diameter_mm / 1e3, int(row.order), family=int(row.family),
            wear_law=row.wear_law, settings=linearised,
        )  # fmt: skip
        fast.append(point.efolds_per_mm)
    g = np.array(fast)
    out["fast"] = g
    out["fast_within"] = np.where(np.isnan(g), np.nan, np.abs(g - ref) <= allowed)
    out["fast_class"] = np.where(np.isnan(g), np.nan, risk_class(g) == ref_class)
    return out


def reference_file_summary(table: pd.DataFrame, names: list[str], by: list[str]) -> pd.DataFrame:
    """Per group of ``by``: how many points each atlas and the fast solver hold against the reference file,
    and the largest difference of each (where it sits; the reference there)."""
    rows = []
    for key, group in table.groupby(by):
        row = dict(zip(by, key if isinstance(key, tuple) else (key,), strict=True)) | {"points": len(group)}
        for name in [*names, "fast"]:
            values = group[group[name].notna()]
            row[f"{name} within"] = f"{int(values[f'{name}_within'].sum())}/{len(values)}"
            row[f"{name} class"] = f"{int(values[f'{name}_class'].sum())}/{len(values)}"
            if len(values):
                diff = values[name] - values["reference_efolds_per_mm"]
                worst = values.loc[diff.abs().idxmax()]
                row[f"{name} largest"] = (
                    f"{float(diff.loc[diff.abs().idxmax()]):+.2f} ({worst['wear_law']}, k={int(worst['family'])}"
                    f"{'c' if worst['coincident'] and worst['family'] > 1 else ('b' if worst['family'] > 1 else '')}, "
                    f"{worst['detuning']:+.4f}; ref {worst['reference_efolds_per_mm']:.2f})"
                )
        rows.append(row)
    return pd.DataFrame(rows)


def _cpu_s() -> float:
    """CPU time of this process and of its finished worker processes [s]."""
    return _convergence_bench()._cpu_s()


def _print_timed(title: str, cpu_s: float, start_s: float, *tables: str) -> None:
    """``title`` with the wall and CPU time since ``start_s`` and ``cpu_s``, then the tables."""
    print(f"\n{title} ({time.perf_counter() - start_s:.0f} s wall, {_cpu_s() - cpu_s:.0f} s of CPU, workers included):")
    for text in tables:
        print(text)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--speeds", type=float, nargs="+", default=[250.0, 300.0])
    parser.add_argument("--all-speeds", action="store_true")
    parser.add_argument("--csv", type=Path)
    parser.add_argument("--reference", type=int, metavar="N", help="converged wear runs: the worst and N random points")
    parser.add_argument("--reference-edges", action="store_true", help="the largest edge shift per speed, re-measured")
    parser.add_argument(
        "--coincident-band",
        type=float,
        nargs="*",
        metavar="DETUNING",
        help="family 2's coincident points at these |2n - m| (default all of the grid's up to 0.015), vs the reference",
    )
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument(
        "--reference-file",
        nargs="?",
        const=True,
        metavar="CSV",
        help="only compare the atlas(es) and the fast solver with the reference file "
        "(default bench/growth-reference.csv)",
    )
    parser.add_argument(
        "--atlas", type=Path, nargs="+", default=[ATLAS], help="the atlas to compare with (--reference-file: atlases)"
    )
    args = parser.parse_args()
    if args.reference_file is not None:
        reference_file_report(args.atlas, None if args.reference_file is True else Path(args.reference_file), args.csv)
        return
    start = time.perf_counter()
    table = compare(None if args.all_speeds else args.speeds, args.atlas[0])
    elapsed = time.perf_counter() - start
    with pd.option_context("display.width", 200, "display.max_rows", 500, "display.max_columns", 20):
        print(summary(table).to_string(index=False))
        far = table[table["resolved_detuning"]]
        print("\nworst points with |k n - m| >= 0.01 (fast - atlas, e-folds/mm):")
        cols = ["speed_kmh", "wear_law", "family", "order", "detuning", "efolds_per_mm", "fast_efolds_per_mm"]
        print(
            far.reindex(far["difference"].abs().sort_values(ascending=False).index)[cols]
            .head(12)
            .to_string(index=False)
        )
        print("\nthe locking band (fraction of points; the solver's choice there):")
        print(band(table).to_string(index=False))
        window = edges(table)
        print("\nwindow edges (diameters where the growth crosses 0 and 2 e-folds/mm), atlas against fast:")
        print(window.to_string(index=False))
    passed = bool(far["within"].all())
    inner = table[table["linearised"] & ~table["resolved_detuning"]]
    inner_ok = inner["within_band_tolerance"] & inner["same_class"]
    edges_ok = bool(
        ((window["edges_atlas"] == window["edges_fast"]) & (window["max_shift_mm"] <= EDGE_TARGET_MM)).all()
    )
    print(f"\n{len(table)} points compared in {elapsed:.1f} s ({1e3 * elapsed / max(1, len(table)):.1f} ms per point)")
    planned = far[far["linearised"]]
    print(
        f"target: every point with |k n - m| >= {RESOLVED_DETUNING} within 10 % or 0.3 e-folds/mm: "
        f"{'PASS' if passed else 'MISS'} ({int(far['within'].sum())}/{len(far)}; of those the solver "
        f"linearises, the rest being wear runs: {int(planned['within'].sum())}/{len(planned)})"
    )
    print(
        f"target: every linearised point with |k n - m| < {RESOLVED_DETUNING} within {BAND_TOLERANCE:.0%} or "
        f"0.3 e-folds/mm and of the atlas's risk class: {'PASS' if inner_ok.all() else 'MISS'} "
        f"({int(inner_ok.sum())}/{len(inner)}; same class {int(inner['same_class'].sum())}/{len(inner)})"
    )
    print(
        f"target: every window edge within {EDGE_TARGET_MM} mm, as many edges on every curve: "
        f"{'PASS' if edges_ok else 'MISS'} (largest shift {window['max_shift_mm'].max():.3f} mm)"
    )
    print("\nlargest window-edge shift per speed (mm):")
    print(window.groupby("speed_kmh")["max_shift_mm"].max().to_string())
    if args.reference is not None or args.reference_edges or args.coincident_band is not None:
        print(f"\nthe converged reference: {reference_settings()}")
    if args.reference is not None:
        cpu, start = _cpu_s(), time.perf_counter()
        sample = reference_sample(table, args.reference)
        sample = sample.assign(reference=measure_reference(sample, args.workers))
        with pd.option_context("display.width", 200, "display.max_rows", 500):
            cols = ["chosen", "speed_kmh", "wear_law", "family", "coincident", "order", "detuning"]
            _print_timed(
                f"{len(sample)} points with |k n - m| >= {RESOLVED_DETUNING} against the reference",
                cpu,
                start,
                reference_summary(sample).to_string(index=False),
                sample[[*cols, "efolds_per_mm", "fast_efolds_per_mm", "reference"]].to_string(
                    index=False, float_format=lambda x: f"{x:.3f}"
                ),
            )
        ok = np.abs(sample["fast_efolds_per_mm"] - sample["reference"]) <= tolerance(sample["reference"].to_numpy())
        atlas_ok = np.abs(sample["efolds_per_mm"] - sample["reference"]) <= tolerance(sample["reference"].to_numpy())
        print(
            f"target: every sampled point with |k n - m| >= {RESOLVED_DETUNING} within 10 % or 0.3 e-folds/mm of the "
            f"converged reference: {'PASS' if ok.all() else 'MISS'} ({int(ok.sum())}/{len(sample)}; the atlas: "
            f"{int(atlas_ok.sum())}/{len(sample)})"
        )
        if args.csv:
            sample.to_csv(args.csv.with_name(args.csv.stem + "-reference.csv"), index=False)
    if args.reference_edges:
        cpu, start = _cpu_s(), time.perf_counter()
        shifts = reference_edges(table, window, args.workers)
        print(
            f"\nthe largest edge shift of every speed, against the reference ({time.perf_counter() - start:.0f} s "
            f"wall, {_cpu_s() - cpu:.0f} s of CPU):"
        )
        with pd.option_context("display.width", 200, "display.max_rows", 500):
            print(shifts.to_string(index=False))
        linearised = shifts[shifts["solver"] == "linearised"] if len(shifts) else shifts
        worst = float(linearised["fast_minus_ref_mm"].abs().max()) if len(linearised) else float("nan")
        print(
            f"target: every such edge the fast solver linearises within {EDGE_TARGET_MM} mm of the reference's: "
            f"{'PASS' if worst <= EDGE_TARGET_MM else 'MISS'} (largest {worst:.3f} mm; the edges between wear-run "
            "points are the atlas's own figures, listed above)"
        )
    if args.coincident_band is not None:
        cpu, start = _cpu_s(), time.perf_counter()
        sample = coincident_band(table, args.workers, tuple(args.coincident_band) or COINCIDENT_DETUNINGS)
        with pd.option_context("display.width", 200, "display.max_rows", 500):
            cols = ["speed_kmh", "wear_law", "order", "detuning", "efolds_per_mm", "fast_efolds_per_mm", "reference"]
            _print_timed(
                f"family 2's coincident points against the reference ({len(sample)} points)",
                cpu,
                start,
                coincident_band_summary(sample).to_string(index=False),
                sample[cols].to_string(index=False, float_format=lambda x: f"{x:.3f}"),
            )
        print(
            f"smallest |2n - m| from which the fast solver holds every point of this sample: "
            f"{smallest_coincident_band(sample):g} (now {FastGrowthSettings().coincident_2n_fallback_detuning:g})"
        )
        if args.csv:
            sample.to_csv(args.csv.with_name(args.csv.stem + "-coincident.csv"), index=False)
    if args.csv:
        table.to_csv(args.csv, index=False)


def reference_file_report(atlas_paths: list[Path], path: Path | None, csv: Path | None) -> None:
    """``--reference-file``: the atlases and the fast solver against the reference file, per speed and
    family, per stratum, and the targets."""
    start, cpu = time.perf_counter(), _cpu_s()
    table = against_reference_file(atlas_paths, path)
    names = [p.stem for p in atlas_paths]
    table = table.assign(k=table["family"].astype(str) + np.where(
        table["family"] == 1, "", np.where(table["coincident"].astype(bool), "c", "b")
    ))  # fmt: skip
    with pd.option_context("display.width", 250, "display.max_rows", 500, "display.max_columns", 30):
        _print_timed(
            f"{len(table)} reference points ({', '.join(names)} and the fast solver)",
            cpu,
            start,
            "\nper stratum:",
            reference_file_summary(table, names, ["stratum"]).to_string(index=False),
            "\nper family and class:",
            reference_file_summary(table, names, ["k"]).to_string(index=False),
            "\nper speed:",
            reference_file_summary(table, names, ["speed_kmh"]).to_string(index=False),
        )
    for name in [*names, "fast"]:
        values = table[table[name].notna()]
        far = values[np.abs(values["detuning"]) >= RESOLVED_DETUNING]
        print(
            f"{name}: within the tolerance at {int(values[f'{name}_within'].sum())}/{len(values)} points "
            f"(|k n - m| >= {RESOLVED_DETUNING}: {int(far[f'{name}_within'].sum())}/{len(far)}), of the reference's "
            f"risk class at {int(values[f'{name}_class'].sum())}/{len(values)}"
        )
    if csv:
        table.to_csv(csv, index=False)


if __name__ == "__main__":
    main()

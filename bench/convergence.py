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
"""

from __future__ import annotations

import time

import numpy as np
import pandas as pd

SPEED_KMH = 270.0
DETUNINGS = (-0.02, 0.0025, 0.01, 0.05)
WORKERS = 2
SMALL_GROWTH = 20.0  # [e-folds/mm]: below this the figure should converge
RELATIVE_TOLERANCE = 0.10  # "a few per cent", with margin
ABSOLUTE_TOLERANCE = 0.5  # [e-folds/mm]: where the figure is near zero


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
    main()

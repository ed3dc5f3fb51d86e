"""What wheelmaint computes for each claim of claims.yaml, one small function per kind of claim.

Every function takes the run's :class:`~wheelmaint.reproduce.measure.Measurements`, the wear law
(None for a claim that does not depend on it) and the record's ``args``, and returns a
:class:`~wheelmaint.reproduce.claims.Finding`: the quantity the record's criterion tests, the
value in words, and the facts its note names. The words of the claims and notes live in
claims.yaml; :data:`FINDINGS` maps the names claims.yaml uses to these functions.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Sequence

import numpy as np
import pandas as pd
from numpy.typing import ArrayLike

from ..analysis.timedomain import SELF_EXCITED_VELOCITY_FRACTION
from ..parameters import MN
from ..units import beta_from_speed, ms_to_kmh, speed_from_beta
from ..wear.evolution import MAX_REPORTED_ORDER
from ..wear.growth import GrowthPoint
from .claims import Finding
from .jobs import FLOOR_RING_HZ, LINE_HALF_WIDTH_HZ, StageOutcome, um
from .measure import STUDIED, Measurements, WearStudy, candidate_orders, integer_sides, seeded_key
from .plan import AMPLITUDE_SPREAD_LIMIT, FREQUENCY_SPREAD_LIMIT, POLYGON_SPREAD_LIMIT, SEEDED_GROWTH_THRESHOLD
from .tables import (
    edge_table,
    implied_frequencies,
    integer_second_order,
    line_table,
    mean_implied_frequency_hz,
    paper_speeds_table,
    risky_diameters_mm,
    wear_summary,
)

__all__ = ["FINDINGS", "spread", "supercritical_fit", "accumulation_text"]

FINDINGS: dict[str, Callable[..., Finding]] = {}


def finding(func: Callable[..., Finding]) -> Callable[..., Finding]:
    """Register a findings function under its name (the ``compute`` field of claims.yaml)."""
    FINDINGS[func.__name__] = func
    return func


# --- helpers ------------------------------------------------------------------------------------


def spread(values: Iterable[float]) -> float:
    """Relative spread (max - min) / |mean| of a sequence. [-]"""
    values = [float(v) for v in values]
    mean = sum(values) / len(values)
    return (max(values) - min(values)) / abs(mean) if mean else float("inf")


def supercritical_fit(offsets: ArrayLike, amplitudes_m: ArrayLike) -> tuple[float, float]:
    """Fit amplitude^2 = s d + c over distances d into the unstable side; returns (s, d0 = -c/s).

    A supercritical Hopf point has amplitude^2 linear in the distance, vanishing at the edge (d0 ~ 0);
    a subcritical one jumps to a finite amplitude there (d0 well below 0)."""
    slope, intercept = np.polyfit(np.asarray(offsets, float), np.asarray(amplitudes_m, float) ** 2, 1)
    return float(slope), float(-intercept / slope) if slope else math.nan


def accumulation_text(o: StageOutcome, exclude: Sequence[int] = ()) -> str:
    """The orders that grew coherently in a stage, or the largest non-coherent growth."""
    grown = o.grown_orders(exclude)
    if grown:
        more = f" (+{len(grown) - 3} more)" if len(grown) > 3 else ""
        return "grown: " + "; ".join(o.describe(k) for k in grown[:3]) + more
    return f"no order grew coherently (largest growth {o.describe(o.leading_order(exclude))})"


def seeded_grew(p: GrowthPoint) -> bool:
    """An order grew: its seeded (+-a) growth exceeds SEEDED_GROWTH_THRESHOLD e-folds per mm."""
    return bool(p.self_excited and p.resolved and p.efolds_per_mm > SEEDED_GROWTH_THRESHOLD)


def seeded_rate(p: GrowthPoint) -> float:
    """The seeded growth [e-folds per mm], -inf where nothing vibrates (no growth of any order). [1/mm]"""
    return float(p.efolds_per_mm) if p.self_excited and p.resolved else -math.inf


def seeded_text(p: GrowthPoint) -> str:
    """One seeded measurement in words: order, family detuning k n - m, growth with its sign."""
    family = "" if p.family == 1 else f", family {p.family}n"
    if not p.self_excited:
        return f"order {p.order}: no vibration, no growth"
    if not p.resolved:
        return f"order {p.order}: above the profile filter, no growth"
    return (
        f"order {p.order} ({'grew' if seeded_grew(p) else 'did not grow'}: {p.efolds_per_mm:+.1f} e-folds/mm at "
        f"delta = {p.detuning:+.3f}{family})"
    )


def _seeded_candidates(study: WearStudy, speed_kmh: float, exclude: Sequence[int] = ()) -> list[GrowthPoint]:
    """The seeded growth of every order the wear at a stage's speed can excite (candidate_orders), less ``exclude``."""
    key = seeded_key(speed_kmh, 0, 0)[0]
    n = next(p.order_ratio for k, p in study.seeded.items() if k[0] == key)
    return [study.seeded_at(speed_kmh, k, f) for k, f in candidate_orders(n) if k not in exclude]


def _integer_points(m: Measurements, law: str, n: float, order: int, family: int = 1) -> tuple[GrowthPoint, ...]:
    """The seeded growth of ``order`` just below and just above the integer n (the paper's resolution)."""
    return tuple(m.wear[law].seeded_at(kmh, order, family) for kmh in integer_sides(m.located, n))


def _integer_grew(points: Sequence[GrowthPoint]) -> bool:
    """Grown at an integer n: on either side of it (the seeded growth changes sign at the integer itself)."""
    return any(seeded_grew(p) for p in points)


def _integer_text(points: Sequence[GrowthPoint]) -> str:
    below, above = points
    return (
        f"order {below.order} {'grew (on one side)' if _integer_grew(points) else 'did not grow'}: "
        f"{below.efolds_per_mm:+.1f} "
        f"e-folds/mm at delta = {below.detuning:+.4f}, {above.efolds_per_mm:+.1f} at {above.detuning:+.4f}"
    )


def _seeded_accumulation(points: Sequence[GrowthPoint]) -> str:
    grown = [p for p in points if seeded_grew(p)]
    shown = grown or sorted(points, key=seeded_rate, reverse=True)[:1]
    head = "grown (seeded): " if grown else "no order grew (seeded; fastest: "
    return head + "; ".join(seeded_text(p) for p in shown) + ("" if grown else ")")


def _order_2n_text(study: WearStudy, o: StageOutcome) -> str:
    """The seeded growth of the order nearest 2n at a stage's speed, at its own detuning 2n - m."""
    k = int(round(2 * o.n))
    if k > MAX_REPORTED_ORDER:
        return f"order {k} lies above order {MAX_REPORTED_ORDER}"
    return seeded_text(study.seeded_at(o.speed_kmh, k, 2))


def _trend_text(x, y, unit_x: str, unit_y: str, fmt_y: str = "{:.1f}") -> str:
    return ", ".join(f"{xv:g}: {fmt_y.format(yv)}" for xv, yv in zip(x, y, strict=True)) + f" ({unit_x} -> {unit_y})"


def _in_range(table: pd.DataFrame, key: str, values) -> pd.DataFrame:
    return table[table[STUDIED[key].column].between(min(values), max(values))]


def _calibration(m: Measurements) -> tuple[str, dict[str, str]]:
    """The note key and facts of a calibration target: "calibrated" with the targets, or "uncalibrated"."""
    targets = (m.vehicle.header.get("calibration") or {}).get("targets") or {}
    if not targets:
        return "uncalibrated", {}
    return "calibrated", {"targets": ", ".join(f"{k} = {v}" for k, v in targets.items())}


def _excited(m: Measurements) -> pd.Series:
    return m.bifurcation["self_excited"].astype(bool)


# --- Figure 3: linear stability -----------------------------------------------------------------


@finding
def band_edge(m: Measurements, law: str | None, edge: str) -> Finding:
    """A Hopf band edge at P0 = 80 kN ("lower" or "upper"). [beta]"""
    beta, kmh = (m.band.lower_beta, m.band.lower_kmh) if edge == "lower" else (m.band.upper_beta, m.band.upper_kmh)
    note, facts = _calibration(m)
    return Finding(beta, f"{beta:.4f} ({kmh:.1f} km/h)", facts=facts, note=note)


@finding
def edge_against_load(m: Measurements, law: str | None, edge: str, relative: bool = False) -> Finding:
    """Change of a band edge ("lower": beta1, "upper": beta2) over the wheel loads of Figure 3a [beta], or with
    ``relative`` that change as a share of the band width (what a reader sees on the figure) [-]."""
    p0, width = m.critical["p0"], m.band.upper_beta - m.band.lower_beta
    change = {e: float(p0[f"{e}_beta"].iloc[-1] - p0[f"{e}_beta"].iloc[0]) for e in ("lower", "upper")}
    loads = f"{p0['wheel_load_kN'].iloc[0]:g} -> {p0['wheel_load_kN'].iloc[-1]:g} kN"
    name = {"lower": "beta1", "upper": "beta2"}[edge]
    text = f"{name} changes by {change[edge]:+.2e} over {loads} ({change[edge] * 180:+.3g} km/h)"
    facts = {
        "fraction": f"{abs(change[edge]) / width:.1e}",
        "widening": f"{(change['upper'] - change['lower']) / width:.2%}",
    }
    return Finding(change[edge] / width if relative else change[edge], text, facts=facts)


@finding
def band_against_damping_via_cy(m: Measurements, law: str | None) -> Finding:
    """Largest move of a band edge as xi varies through cy (Figure 3b). [beta]"""
    xi, ratios = m.critical["xi"], m.damping_ratios
    move = max(np.ptp(xi["lower_beta"]), np.ptp(xi["upper_beta"]))
    text = (
        f"beta3 {xi['lower_beta'].min():.3f} - {xi['lower_beta'].max():.3f}, beta4 "
        f"{xi['upper_beta'].min():.3f} - {xi['upper_beta'].max():.3f} for xi = {ratios[0]:.5f} - {ratios[-1]:.5f}"
    )
    return Finding(move, text)


@finding
def band_against_damping_via_ky(m: Measurements, law: str | None) -> Finding:
    """Largest move of a band edge as xi varies through ky at fixed cy (Figure 3b). [beta]"""
    t = m.critical_via_ky
    move = max(np.ptp(t["lower_beta"]), np.ptp(t["upper_beta"]))
    text = (
        f"beta3 {t['lower_beta'].min():.4f} - {t['lower_beta'].max():.4f}, beta4 "
        f"{t['upper_beta'].min():.4f} - {t['upper_beta'].max():.4f}"
    )
    facts = {"f2_range": f"{t['f2_at_peak_hz'].min():.0f} - {t['f2_at_peak_hz'].max():.0f}"}
    return Finding(move, text, facts=facts)


@finding
def eigenvalue_f2(m: Measurements, law: str | None) -> Finding:
    """f2 of the unstable eigenvalue pair at the band's fastest-growing speed. [Hz]"""
    f2 = m.band.frequency_at_peak_hz
    note, facts = _calibration(m)
    text = f"{f2:.2f} Hz at the band's fastest-growing speed ({ms_to_kmh(m.band.peak_speed_ms):.1f} km/h)"
    return Finding(f2, text, facts=facts, note=note)


@finding
def eigenvalue_f2_spread(m: Measurements, law: str | None) -> Finding:
    """Relative spread of the eigenvalue f2 across the band (value: its range in Hz). [-]"""
    f = m.f2_across_band["eigenvalue_f2_hz"]
    estimate = math.sqrt(m.vehicle.ky / m.vehicle.my) / (2 * math.pi)
    text = f"{f.min():.2f} - {f.max():.2f} Hz at {len(f)} speeds in the band"
    return Finding(spread(f), text, number=float(np.ptp(f)), facts={"estimate": f"{estimate:.2f}"})


@finding
def phase_portraits(m: Measurements, law: str | None, sustained_ratio: float) -> Finding:
    """Amplitude at the end of each kicked run over that after the kick: sustained inside the band only."""
    ratios = {beta_from_speed(t.speed_ms): t.envelope_ratio() for t in m.trajectories}
    inside = {b: r for b, r in ratios.items() if m.band.contains_ms(speed_from_beta(b))}
    outside = {b: r for b, r in ratios.items() if b not in inside}
    ok = all(r >= sustained_ratio for r in inside.values()) and all(r < sustained_ratio for r in outside.values())
    text = f"amplitude at the end over amplitude after the kick ({m.plan.phase_duration_s:g} s): " + "; ".join(
        f"beta {b:.1f}: {r:.3g}" for b, r in ratios.items()
    )
    return Finding(ok, text, number=min(inside.values()) if inside else math.nan)


# --- Figure 4a, 4b: time domain -----------------------------------------------------------------


@finding
def self_excited_range(m: Measurements, law: str | None, margin: float) -> Finding:
    """Self-excited exactly inside the paper's band (beyond ``margin`` of its edges). Value: speeds excited."""
    table, excited = m.bifurcation, _excited(m)
    beta = table["beta"]
    lower, upper = m.plan.paper_band_beta
    outside = (beta < lower - margin) | (beta > upper + margin)
    inside = (beta > lower + margin) & (beta < upper - margin)
    ok = (not excited[outside].any()) and bool(excited[inside].all())
    agree = int(((table["linear_growth_rate_per_s"] > 0) == excited).sum())
    text = (
        f"self-excited at beta {beta[excited].min():.2f} - {beta[excited].max():.2f} ({int(excited.sum())} of "
        f"{len(table)} speeds); time domain and eigenvalues agree at {agree} of {len(table)}"
    )
    facts = {"velocity_fraction": f"{SELF_EXCITED_VELOCITY_FRACTION:.0%}"}
    return Finding(ok, text, number=int(excited.sum()), facts=facts)


@finding
def amplitude_peak(m: Measurements, law: str | None, beta: float) -> Finding:
    """Speed ratio of the largest limit-cycle amplitude (parabola through the top three points). [beta]"""
    betas, amplitude = m.bifurcation["beta"], m.bifurcation["amplitude_um"].to_numpy()
    k = int(np.argmax(amplitude))
    peak = float(betas[k])
    if 0 < k < len(amplitude) - 1:
        a, b, c = amplitude[k - 1 : k + 2]
        peak += 0.5 * float(betas[k + 1] - betas[k]) * (a - c) / (a - 2 * b + c)
    at = float(np.interp(beta, betas, amplitude))
    top = np.asarray(betas)[amplitude >= (1.0 - AMPLITUDE_SPREAD_LIMIT) * amplitude[k]]
    text = (
        f"greatest at beta = {peak:.2f} ({amplitude[k]:.1f} um), within {AMPLITUDE_SPREAD_LIMIT:.0%} of it over "
        f"beta {top.min():.2f} - {top.max():.2f}; at beta {beta:g}: {at:.1f} um "
        f"({at / amplitude[k]:.0%} of the maximum)"
    )
    facts = {"growth_peak": f"{beta_from_speed(m.band.peak_speed_ms):.2f}", "top": f"{top.min():.2f} - {top.max():.2f}"}
    return Finding(1.0 - at / float(amplitude[k]), text, number=peak, facts=facts)


@finding
def limit_cycle_f2(m: Measurements, law: str | None) -> Finding:
    """Mean f2 of the self-excited limit cycles of Figure 4a. [Hz]"""
    f2 = m.bifurcation.loc[_excited(m), "dominant_frequency_hz"]
    return Finding(f2.mean(), f"mean {f2.mean():.2f} Hz over {len(f2)} self-excited speeds")


@finding
def limit_cycle_f2_spread(m: Measurements, law: str | None) -> Finding:
    """Relative spread of the limit-cycle f2 over the self-excited speeds (value: range in Hz). [-]"""
    excited = _excited(m)
    f2, beta = m.bifurcation.loc[excited, "dominant_frequency_hz"], m.bifurcation["beta"][excited]
    text = f"{f2.min():.2f} - {f2.max():.2f} Hz over beta {beta.min():.2f} - {beta.max():.2f}"
    return Finding(spread(f2), text, number=float(np.ptp(f2)))


def _settling_text(m: Measurements) -> str:
    rows = edge_table(m)
    unsettled = int((~rows["settled"].astype(bool)).sum())
    if not unsettled:
        return "every run settled"
    return f"{unsettled} of {len(rows)} runs reached the {m.plan.edge_max_duration_s:g} s cap before settling"


@finding
def lower_edge_kind(m: Measurements, law: str | None, tolerance_kmh: float) -> Finding:
    """Supercritical at beta1: amplitude^2 rises linearly into the band from zero at the edge. Value: the zero."""
    offsets = m.plan.edge_offsets_kmh
    slope, zero = supercritical_fit(offsets, [c.amplitude_m for c in m.lower_edge_cycles])
    text = f"amplitude^2 linear in the distance past the edge, vanishing {zero:+.2f} km/h from it"
    facts = {"offsets": ", ".join(f"{d:g}" for d in offsets), "settling": _settling_text(m)}
    return Finding(slope > 0 and abs(zero) <= tolerance_kmh, text, number=zero, facts=facts)


@finding
def upper_edge_kind(m: Measurements, law: str | None, tolerance_kmh: float) -> Finding:
    """Subcritical at beta2: a large vibration survives above it, or the amplitude jumps at it. Value: the
    largest final over initial amplitude of the starts above beta2."""
    slope, zero = supercritical_fit(m.plan.edge_offsets_kmh, [c.amplitude_m for c in m.upper_edge_cycles])
    alive = [r for r in m.kicks if r.final_amplitude_m >= 0.5 * r.initial_amplitude_m and r.final_amplitude_m > 1e-6]
    subcritical = bool(alive) or (slope > 0 and zero < -tolerance_kmh)
    starts = ", ".join(
        f"{r.start}: {r.initial_amplitude_m * 1e6:.0f} -> {r.final_amplitude_m * 1e6:.2g} um" for r in m.kicks
    )
    fate = f"{len(alive)} of {len(m.kicks)} starts keep vibrating" if alive else "every start decays"
    text = (
        f"just above beta2 ({ms_to_kmh(m.kicks[0].speed_ms):.1f} km/h) {fate} ({starts}); amplitude^2 below the edge "
        f"vanishes {zero:+.2f} km/h from it"
    )
    final = max(r.final_amplitude_m / r.initial_amplitude_m for r in m.kicks)
    return Finding(subcritical, text, number=final, note="subcritical" if subcritical else "supercritical")


@finding
def frequency_components(m: Measurements, law: str | None) -> Finding:
    """The weakest of the f1, 3 f1 and f2 lines over the spectrum floor, at every speed of Figure 4b. [-]"""
    ratio = min(min(r.line_to_floor.values()) for r in m.spectra)
    worst = min(m.spectra, key=lambda r: min(r.line_to_floor.values()))
    lines = line_table(m)
    f1, f3, f2 = lines["f1_line_um"], lines["3f1_line_um"], lines["f2_line_um"]
    text = (
        f"all three lines stand >= {ratio:.0f} x above the spectrum floor at every beta tested (weakest at beta "
        f"{beta_from_speed(worst.speed_ms):.1f}); f1 {f1.min():.2g} - {f1.max():.2g} um, 3f1 {f3.min():.2g} - "
        f"{f3.max():.2g} um, f2 {f2.min():.1f} - {f2.max():.1f} um"
    )
    facts = {
        "ring": f"{2 * LINE_HALF_WIDTH_HZ:g}-{FLOOR_RING_HZ:g}",
        "over_f1": f"{(f2 / f1).min():.0f} - {(f2 / f1).max():.0f}",
        "over_3f1": f"{(f2 / f3).min():.0f} - {(f2 / f3).max():.0f}",
    }
    return Finding(ratio, text, facts=facts)


# --- Figure 4c: wear against speed --------------------------------------------------------------


@finding
def harmonic_wear_in_band(m: Measurements, law: str) -> Finding:
    """The smaller in-band modulation depth of the wear over the largest one outside the band. [-]"""
    betas, outcomes = m.plan.wear_betas, m.wear[law].against_speed
    depth = {b: o.modulation_depth for b, o in zip(betas, outcomes, strict=True)}
    stable = [b for b in betas if not m.band.contains_ms(speed_from_beta(b))]
    unstable = [b for b in betas if b not in stable]
    grown = [b for b, o in zip(betas, outcomes, strict=True) if o.accumulates()]
    facts = {
        "stable": ", ".join(f"{b:g}" for b in stable),
        "ns": ", ".join(f"{o.n:.2f}" for b, o in zip(betas, outcomes, strict=True) if b in unstable),
        "accumulation": f"accumulates at beta {grown}" if grown else "does not accumulate coherently",
    }
    text = "modulation depth of the wear of one revolution: " + ", ".join(f"beta {b:g}: {depth[b]:.2g}" for b in betas)
    return Finding(min(depth[b] for b in unstable) / max(depth[b] for b in stable), text, facts=facts)


# --- Figures 5-8: parameter studies -------------------------------------------------------------


@finding
def hopf_in_lateral_damping(m: Measurements, law: str | None, tolerance_percent: float) -> Finding:
    """Self-excited at the paper's smallest cy, and amplitude^2 vanishing linearly at the Hopf point in cy."""
    table, column, cy = m.sweeps["cy"], STUDIED["cy"].column, min(m.plan.cy_paper_kNs)
    at_paper = table[table[column] == cy].iloc[0]
    crit = m.critical_cy_kNs
    distances = [100.0 * (crit - c) / crit for c in m.near_critical_cy_kNs]
    slope, zero = supercritical_fit(distances, [c.amplitude_m for c in m.near_critical_cycles])
    ok = bool(at_paper["self_excited"]) and slope > 0 and abs(zero) <= tolerance_percent
    text = (
        f"self-excited at cy = {cy:.1f} ({at_paper['amplitude_um']:.1f} um); the Hopf point in cy at beta "
        f"{m.plan.parameter_beta:g} is cy = {crit:.1f} kN s/m, amplitude^2 linear below it, vanishing {zero:+.2f} % "
        "from it"
    )
    return Finding(ok, text, number=zero, facts={"beta": f"{m.plan.parameter_beta:g}"})


def _paper_range(m: Measurements, key: str) -> pd.DataFrame:
    values = {"cy": m.plan.cy_paper_kNs, "ky": m.plan.ky_paper_MN}[key]
    return _in_range(m.sweeps[key], key, values)


@finding
def amplitude_against_lateral_damping(m: Measurements, law: str | None) -> Finding:
    """Relative change of the limit-cycle amplitude from the paper's smallest to its largest cy. [-]"""
    table, column, cy = m.sweeps["cy"], STUDIED["cy"].column, m.calibrated["cy"]
    paper = _paper_range(m, "cy")
    amp = paper["amplitude_um"].to_numpy()
    change = amp[-1] / amp[0] - 1.0
    text = (
        f"{amp[0]:.1f} um at {paper[column].iloc[0]:g} -> {amp[-1]:.1f} um at {paper[column].iloc[-1]:g} kN s/m "
        f"({change:+.1%}); {table.loc[table[column] == cy, 'amplitude_um'].iloc[0]:.1f} um at the calibrated {cy:.1f}"
    )
    return Finding(change, text, facts={"critical_cy": f"{m.critical_cy_kNs:.1f}"})


def _wear_over_paper_range(m: Measurements, law: str, key: str) -> tuple[pd.DataFrame, dict[str, str]]:
    """The wear summary over the paper's range of cy or ky, and facts on the calibrated value."""
    summary = wear_summary(key, m.wear[law].parameters[key])
    column, calibrated = STUDIED[key].column, m.calibrated[key]
    at = summary[summary[column] == calibrated].iloc[0]
    facts = {
        "calibrated": f"{calibrated:.1f}" if key == "cy" else f"{calibrated:.0f}",
        "calibrated_order": f"{int(at['deposit_order'])}",
        "calibrated_depth": f"{at['deposit_depth']:.3g}",
        "n": f"{m.wear[law].parameters[key][0][1].n:.2f}",
    }
    values = {"cy": m.plan.cy_paper_kNs, "ky": m.plan.ky_paper_MN}[key]
    return _in_range(summary, key, values), facts


_AXIS = {"cy": "cy kN s/m", "ky": "ky MN/m"}


@finding
def polygon_order_constant(m: Measurements, law: str, key: str) -> Finding:
    """The order of the largest wear per revolution is the same over the paper's range."""
    rows, facts = _wear_over_paper_range(m, law, key)
    orders = rows["deposit_order"].tolist()
    text = _trend_text(
        rows[STUDIED[key].column], orders, _AXIS[key], "order of the largest wear per revolution", "{:d}"
    )
    return Finding(len(set(orders)) == 1, text, number=float(orders[0]), facts=facts)


@finding
def polygon_order_rises(m: Measurements, law: str, key: str) -> Finding:
    """The order of the largest wear per revolution never falls and ends higher over the paper's range."""
    rows, facts = _wear_over_paper_range(m, law, key)
    orders = rows["deposit_order"].to_numpy()
    text = _trend_text(
        rows[STUDIED[key].column], orders, _AXIS[key], "order of the largest wear per revolution", "{:d}"
    )
    facts = {**facts, "ns": ", ".join(f"{n:.2f}" for n in rows["order_ratio_n"])}
    ok = bool(np.all(np.diff(orders) >= 0) and orders[-1] > orders[0])
    return Finding(ok, text, number=float(orders[-1] - orders[0]), facts=facts)


@finding
def polygon_depth_trend(m: Measurements, law: str, key: str, rises: bool) -> Finding:
    """The depth per revolution of the most-written order is larger (``rises``) or smaller at the end of the paper's
    range. Value: its relative change. [-]"""
    rows, facts = _wear_over_paper_range(m, law, key)
    depth = rows["deposit_depth"].to_numpy()
    text = _trend_text(rows[STUDIED[key].column], depth, _AXIS[key], "its depth per revolution", "{:.3g}")
    ok = depth[-1] > depth[0] if rises else depth[-1] < depth[0]
    return Finding(bool(ok), text, number=depth[-1] / depth[0] - 1.0, facts=facts)


@finding
def hopf_points_in_lateral_stiffness(m: Measurements, law: str | None) -> Finding:
    """Sign changes of the linear growth rate over the ky scan."""
    scan = m.ky_scan
    rates = scan["growth_rate_per_s"].to_numpy()
    crossings = int(np.sum(np.diff(np.sign(rates)) != 0))
    text = (
        f"{crossings} sign changes of the growth rate over ky = {scan['ky_MN_per_m'].iloc[0]:g} - "
        f"{scan['ky_MN_per_m'].iloc[-1]:g} MN/m (rate {rates.min():.2f} - {rates.max():.2f} 1/s)"
    )
    return Finding(crossings, text)


@finding
def f2_rises_with_lateral_stiffness(m: Measurements, law: str | None) -> Finding:
    """f2 rises at every step of the paper's ky range. Value: its rise. [Hz]"""
    paper = _paper_range(m, "ky")
    f2 = paper["dominant_frequency_hz"].to_numpy()
    text = _trend_text(paper[STUDIED["ky"].column], f2, "ky MN/m", "f2 Hz")
    return Finding(bool(np.all(np.diff(f2) > 0)), text, number=f2[-1] - f2[0])


@finding
def f2_at_paper_lateral_stiffness(m: Measurements, law: str | None, f2_hz: float, tolerance_hz: float) -> Finding:
    """Some ky of the paper's range gives the paper's f2. Value: the highest f2 of the range. [Hz]"""
    f2 = _paper_range(m, "ky")["dominant_frequency_hz"].to_numpy()
    ky = m.plan.ky_paper_MN
    expected = [math.sqrt(k * MN / m.vehicle.my) / (2 * math.pi) for k in (ky[0], ky[-1])]
    text = f"{f2.min():.0f} - {f2.max():.0f} Hz (simulated); sqrt(ky/my)/2pi = {expected[0]:.0f} - {expected[1]:.0f} Hz"
    facts = {"ky_needed": f"{m.vehicle.my * (2 * math.pi * f2_hz) ** 2 / MN:.0f}", "my": f"{m.vehicle.my:g}"}
    return Finding(bool(np.any(np.abs(f2 - f2_hz) <= tolerance_hz)), text, number=float(f2.max()), facts=facts)


@finding
def amplitude_falls_with_lateral_stiffness(m: Measurements, law: str | None) -> Finding:
    """The limit-cycle amplitude is smaller at the end of the paper's ky range. Value: relative change. [-]"""
    paper = _paper_range(m, "ky")
    amp = paper["amplitude_um"].to_numpy()
    text = _trend_text(paper[STUDIED["ky"].column], amp, "ky MN/m", "amplitude um")
    return Finding(float(amp[-1] / amp[0] - 1.0), text)


@finding
def limit_cycle_unchanged(m: Measurements, law: str | None, key: str) -> Finding:
    """Spreads of f2 and of the limit-cycle amplitude over the parameter's values. Value: amplitude spread. [-]"""
    table = m.sweeps[key]
    f2, amp = table["dominant_frequency_hz"], table["amplitude_um"]
    text = (
        f"f2 {f2.min():.2f} - {f2.max():.2f} Hz (spread {spread(f2):.2%}); amplitude {amp.min():.2f} - "
        f"{amp.max():.2f} um (spread {spread(amp):.1%})"
    )
    ok = spread(f2) <= FREQUENCY_SPREAD_LIMIT and spread(amp) <= AMPLITUDE_SPREAD_LIMIT
    return Finding(ok, text, number=spread(amp))


@finding
def polygon_unchanged(m: Measurements, law: str, key: str) -> Finding:
    """One most-written order and a small spread of its depth over the parameter's values. Value: the spread. [-]"""
    summary = wear_summary(key, m.wear[law].parameters[key])
    orders, depth = summary["deposit_order"].tolist(), summary["deposit_depth"]
    text = (
        f"order of the largest wear per revolution {sorted(set(orders))}; its depth per revolution "
        f"{depth.min():.3g} - {depth.max():.3g} (spread {spread(depth):.0%})"
    )
    ok = len(set(orders)) == 1 and spread(depth) <= POLYGON_SPREAD_LIMIT
    return Finding(ok, text, number=spread(depth))


@finding
def f2_spread(m: Measurements, law: str | None, key: str, paper_range: bool = False) -> Finding:
    """Relative spread of the limit-cycle f2 over the values of a parameter (or over the paper's range only). [-]"""
    f2 = (_paper_range(m, key) if paper_range else m.sweeps[key])["dominant_frequency_hz"]
    text = f"f2 {f2.min():.2f} - {f2.max():.2f} Hz" + ("" if paper_range else f" (spread {spread(f2):.2%})")
    return Finding(spread(f2), text)


@finding
def polygon_line_rises_with_fastener_stiffness(m: Measurements, law: str | None) -> Finding:
    """The 3 f1 line rises at every step of kR. Value: last over first. [-]"""
    table = m.sweeps["kr"]
    line = table["amplitude_3f1_um"].to_numpy()
    text = _trend_text(table[STUDIED["kr"].column], line, "kR MN/m", "3f1 line um", "{:.3g}")
    return Finding(bool(np.all(np.diff(line) > 0)), text, number=line[-1] / line[0])


@finding
def polygon_line_against_f2_line(m: Measurements, law: str | None) -> Finding:
    """At the stiffest fastener, the 3 f1 line against the f2 line. Value: their ratio. [-]"""
    top = m.sweeps["kr"].iloc[-1]
    line, f2 = top["amplitude_3f1_um"], top["amplitude_f2_um"]
    text = f"at kR = {top[STUDIED['kr'].column]:g} MN/m: 3f1 {line:.3g} um vs f2 {f2:.1f} um"
    facts = {"factor": f"{f2 / line:.0f}"}
    return Finding(bool(line > f2), text, number=line / f2, facts=facts, note="default" if line > f2 else "below")


@finding
def initial_polygon_wear_rises(m: Measurements, law: str) -> Finding:
    """The initial polygon's order grows over the wear run, and more at every step of kR (signed: a polygon the
    wear removes is not "more visible"). Value: the change at the stiffest fastener [um]."""
    summary = wear_summary("kr", m.wear[law].parameters["kr"])
    change = summary["initial_order_change_um"].to_numpy()
    order = int(m.vehicle.n0)
    text = _trend_text(summary[STUDIED["kr"].column], change, "kR MN/m", f"change of order {order} um", "{:+.3g}")
    flips = int(np.count_nonzero(np.diff(np.sign(change))))
    sign = (
        f"the change changes sign {flips} time(s) over the kR range: |change| would hide it"
        if flips
        else ("it grows at every kR" if change[0] > 0 else "the wear removes it at every kR")
    )
    holds = bool(np.all(change > 0) and np.all(np.diff(change) > 0))
    return Finding(holds, text, number=float(change[-1]), facts={"n0": f"{order}", "sign": sign})


# --- Section 5, Figures 9 and 10: integer division ----------------------------------------------


@finding
def section5_frequencies(m: Measurements, law: str | None, f2_hz: float, tolerance_hz: float) -> Finding:
    """The fixed frequencies Section 5's numbers imply (its integer speeds, its risky diameters) against the f2 it
    states: one inconsistency, one finding. Value: the mean frequency the integer speeds imply. [Hz]"""
    plan = m.plan
    implied = implied_frequencies(m)["implied_f_hz"]
    by_diameter = implied.iloc[: len(plan.life_orders)]
    by_speed = implied.iloc[len(plan.life_orders) :]
    centres = risky_diameters_mm(m)
    text = (
        f"stated {f2_hz:g} Hz; the integer speeds imply {by_speed.min():.1f} - {by_speed.max():.1f} Hz, the risky "
        f"diameters {' and '.join(f'{f:.1f}' for f in by_diameter)} Hz; at the model's f2 = "
        f"{m.f2_at[plan.life_speed_kmh]:.2f} Hz the risky diameters are "
        + " / ".join(f"{centres[k]:.1f}" for k in plan.life_orders)
        + " mm"
    )
    facts = {
        "by_speed": f"{by_speed.mean():.1f}",
        "by_diameter": " and ".join(f"{f:.1f}" for f in by_diameter),
        "f2": f"{m.f2_at[plan.life_speed_kmh]:.2f}",
    }
    ok = bool(np.all(np.abs(implied - f2_hz) <= tolerance_hz))
    return Finding(ok, text, number=float(by_speed.mean()), facts=facts)


@finding
def paper_speed(m: Measurements, law: str, speed_kmh: float) -> Finding:
    """What the wear does at one of Section 5's speeds, against what the paper says happens there. Value: n."""
    plan = m.plan
    i = plan.section5_speeds_kmh.index(speed_kmh)
    row = paper_speeds_table(m, law).iloc[i]
    o = m.wear[law].paper_speeds[i]
    says, status = row["paper_says"], row["model_status"]
    study = m.wear[law]
    seeded = _seeded_candidates(study, o.speed_kmh) if says == "no vibration" else []
    accumulates = any(seeded_grew(p) for p in seeded) if says == "no vibration" else bool(row["accumulates"])
    if says == "integer":
        ok = accumulates
    elif says == "non-integer":
        ok = status != "no vibration" and not accumulates
    else:
        ok = status == "no vibration" and not accumulates
    lower, upper = plan.paper_band_beta
    note = "default"
    if says == "no vibration" and status != "no vibration":
        note = "vibrates_in_paper_band" if lower < row["beta"] < upper else "vibrates"
    facts = {
        "implied_f2": f"{mean_implied_frequency_hz(m):.1f}",
        "n_at_implied_f2": f"{row['n_at_paper_implied_f']:.2f}",
        "f2": f"{row['model_f2_hz']:.2f}",
        "status": status,
        "families": ", ".join(f"{k * o.n:.2f}" for k in (1, 2, 3)),
        "beta": f"{row['beta']:.3f}",
    }
    growth = _seeded_accumulation(seeded) if seeded else accumulation_text(o)
    text = f"n = {row['model_n']:.3f} ({status}); {growth}"
    return Finding(ok, text, number=float(row["model_n"]), facts=facts, note=note)


def _model_speed_runs(m: Measurements, law: str, integer: bool) -> list[tuple[float, StageOutcome]]:
    runs = zip(m.plan.model_orders, m.wear[law].model_speeds, strict=True)
    return [(n, o) for n, o in runs if float(n).is_integer() == integer]


@finding
def integer_orders_grow(m: Measurements, law: str) -> Finding:
    """Order n grows (seeded) at each integer n of the model's own speeds, on either side of the integer at the
    paper's resolution. Value: the smallest of the larger growths. [1/mm]"""
    runs = [(n, _integer_points(m, law, n, int(n))) for n, _ in _model_speed_runs(m, law, integer=True)]
    text = "; ".join(f"n = {n:g}: {_integer_text(ps)}" for n, ps in runs)
    number = min(max(seeded_rate(p) for p in ps) for _, ps in runs)
    return Finding(all(_integer_grew(ps) for _, ps in runs), text, number=number)


@finding
def neighbours_of_half_integer_quiet(m: Measurements, law: str) -> Finding:
    """At each of the paper's non-integer n the two orders next to n do not grow (seeded). Value: their largest
    growth. [1/mm]"""
    study = m.wear[law]
    near = [
        (n, [study.seeded_at(o.speed_kmh, k, 1) for k in (int(math.floor(n)), int(math.ceil(n)))])
        for n, o in _model_speed_runs(m, law, integer=False)
    ]
    text = "; ".join(f"n = {n:g}: " + ", ".join(seeded_text(p) for p in ps) for n, ps in near)
    ok = not any(seeded_grew(p) for _, ps in near for p in ps)
    return Finding(ok, text, number=max(seeded_rate(p) for _, ps in near for p in ps))


@finding
def half_integer_no_polygon(m: Measurements, law: str) -> Finding:
    """No polygon order the wear can excite (orders next to n, nearest 2n and 3n) grows (seeded) at the paper's
    non-integer n. Value: the largest growth. [1/mm]"""
    study = m.wear[law]
    runs = [(n, o, _seeded_candidates(study, o.speed_kmh)) for n, o in _model_speed_runs(m, law, integer=False)]
    grown_2n = [f"{2 * n:.2f}" for n, o, _ in runs if 2 * n <= MAX_REPORTED_ORDER and _grew_2n(study, o)]
    facts = {
        "orders_2n": "; ".join(f"n = {n:g} (2n = {2 * n:.2f}): {_order_2n_text(study, o)}" for n, o, _ in runs),
        "grown_2n": ", ".join(grown_2n) or "none",
    }
    text = "; ".join(f"n = {n:g}: {_seeded_accumulation(ps)}" for n, _, ps in runs)
    ok = not any(seeded_grew(p) for _, _, ps in runs for p in ps)
    number = max(seeded_rate(p) for _, _, ps in runs for p in ps)
    return Finding(ok, text, number=number, facts=facts, note="grown_2n" if grown_2n else "default")


def _grew_2n(study: WearStudy, o: StageOutcome) -> bool:
    return seeded_grew(study.seeded_at(o.speed_kmh, int(round(2 * o.n)), 2))


@finding
def leading_order_is_n(m: Measurements, law: str) -> Finding:
    """At each integer n of the model's own speeds the leading order is n. Value: the first leading order."""
    leads = [(n, o, o.leading_order()) for n, o in _model_speed_runs(m, law, integer=True)]
    text = "; ".join(
        f"n = {n:g}: leading order {lead} ({o.end_um[lead]:.2f} um; order {int(n)}: {o.end_um[int(n)]:.2f} um)"
        for n, o, lead in leads
    )
    facts = {
        "orders_2n": "; ".join(
            f"n = {n:g}: {_integer_text(_integer_points(m, law, n, 2 * int(n), 2))}" for n, _, _ in leads
        )
    }
    return Finding(all(lead == int(n) for n, o, lead in leads), text, number=float(leads[0][2]), facts=facts)


def _two_stage(m: Measurements, law: str, path: str) -> tuple[tuple[StageOutcome, ...], ...]:
    """Figure 10's outcomes for the "paper" or the "model" paths: (non-integer second stage, integer second stage)."""
    k = len(m.paper_paths)
    runs = [tuple(outcomes) for _, _, outcomes in m.wear[law].two_stage]
    return tuple(runs[:k] if path == "paper" else runs[k:])


def _stage_facts(m: Measurements, o: StageOutcome) -> dict[str, str]:
    return {"order": f"{int(m.plan.stage_first_order)}", "target": f"{integer_second_order(m)}", "n": f"{o.n:.2f}"}


@finding
def first_stage_polygon(m: Measurements, law: str, path: str) -> Finding:
    """The first stage's order grows (seeded) in stage 1. Value: its largest seeded growth. [1/mm]"""
    (stage1, _), _ = _two_stage(m, law, path)
    first = int(m.plan.stage_first_order)
    points = _stage_points(m, law, path, stage1, m.plan.stage_first_order, first)
    formed = _integer_grew(points)
    growth = _integer_text(points) if len(points) == 2 else seeded_text(points[0])
    text = f"{stage1.speed_kmh:.1f} km/h, n = {stage1.n:.3f}; {growth}; after the run {stage1.describe(first)}"
    note = "default" if formed else "not_formed"
    return Finding(formed, text, number=max(map(seeded_rate, points)), facts=_stage_facts(m, stage1), note=note)


def _stage_points(m: Measurements, law: str, path: str, o: StageOutcome, n: float, order: int) -> tuple:
    """The seeded growth judging a Figure 10 stage: either side of the integer n on the model's path, at the
    stage's own speed on the paper's."""
    if path == "model":
        return _integer_points(m, law, n, order)
    return (m.wear[law].seeded_at(o.speed_kmh, order, 1),)


@finding
def first_stage_polygon_fades(m: Measurements, law: str, path: str) -> Finding:
    """At the non-integer second speed the first stage's polygon (if it formed) shrinks. Value: end/start. [-]"""
    (stage1, stage2), _ = _two_stage(m, law, path)
    first = int(m.plan.stage_first_order)
    formed = _integer_grew(_stage_points(m, law, path, stage1, m.plan.stage_first_order, first))
    ratio = stage2.end_um[first] / stage2.start_um[first]
    per_mm = math.log(ratio) / (stage2.mean_wear_um / 1e3) if 0 < ratio < math.inf else math.nan
    text = (
        f"{stage2.speed_kmh:.1f} km/h, n = {stage2.n:.2f}; order {first}: {um(stage2.start_um[first])} -> "
        f"{um(stage2.end_um[first])} um (x {ratio:.3f})"
    )
    facts = {
        **_stage_facts(m, stage2),
        "ratio": f"{ratio:.2f}",
        "wear_um": f"{stage2.mean_wear_um:.0f}",
        "per_mm": f"{per_mm:+.1f}",
    }
    return Finding(formed and ratio < 1.0, text, number=ratio, facts=facts, note="default" if formed else "not_formed")


@finding
def no_new_order_off_integer(m: Measurements, law: str, path: str) -> Finding:
    """At the non-integer second speed no order other than the first stage's grows. Value: largest index. [-]"""
    (_, stage2), _ = _two_stage(m, law, path)
    first = int(m.plan.stage_first_order)
    study = m.wear[law]
    two_n = 2 * stage2.n
    near_integer_2n = abs(two_n - round(two_n)) < 0.1
    facts = {"two_n": f"{two_n:.2f}", "order_2n": _order_2n_text(study, stage2)}
    points = _seeded_candidates(study, stage2.speed_kmh, [first])
    number = max(seeded_rate(p) for p in points)
    note = "near_integer_2n" if near_integer_2n else "default"
    text = f"{stage2.speed_kmh:.1f} km/h, n = {stage2.n:.2f}; {_seeded_accumulation(points)}"
    return Finding(not any(seeded_grew(p) for p in points), text, number, facts, note)


@finding
def target_order_grows(m: Measurements, law: str, path: str) -> Finding:
    """At the integer second speed the target order grows. Value: its growth index. [-]"""
    _, (_, stage2) = _two_stage(m, law, path)
    first, target = int(m.plan.stage_first_order), integer_second_order(m)
    points = _stage_points(m, law, path, stage2, float(target), target)
    grew = _integer_grew(points)
    growth = _integer_text(points) if len(points) == 2 else seeded_text(points[0])
    text = (
        f"{stage2.speed_kmh:.1f} km/h, n = {stage2.n:.2f}; {growth}; after the run "
        f"{stage2.describe(target)}; order {first}: "
        f"{um(stage2.start_um[first])} -> {um(stage2.end_um[first])} um"
    )
    note = "not_grown" if not grew else ("below_first" if stage2.end_um[target] < stage2.end_um[first] else "default")
    facts = {**_stage_facts(m, stage2), "revolutions": f"{stage2.revolutions}"}
    return Finding(grew, text, number=max(map(seeded_rate, points)), facts=facts, note=note)

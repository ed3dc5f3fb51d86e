"""Findings for Figures 3 and 4 of the paper: the linear stability band, the time-domain runs and the
wear against speed (Figure 4c). Registered in :data:`~wheelmaint.reproduce.findings.FINDINGS`.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pandas as pd

from ..analysis.timedomain import SELF_EXCITED_VELOCITY_FRACTION
from ..units import beta_from_speed, ms_to_kmh, speed_from_beta
from .claims import Finding
from .findings_common import finding, spread, supercritical_fit
from .jobs import FLOOR_RING_HZ, LINE_HALF_WIDTH_HZ
from .measure import Measurements
from .plan import AMPLITUDE_SPREAD_LIMIT
from .tables import (
    edge_table,
    line_table,
)

__all__ = []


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


def _edge_ranges(edges: pd.DataFrame, digits: int) -> tuple[Any, str]:
    """The largest move of a band edge over the rows of ``edges`` [beta], and both edges' ranges in words."""
    low, high = edges["lower_beta"], edges["upper_beta"]
    move = max(np.ptp(low), np.ptp(high))
    d = digits
    return move, f"beta3 {low.min():.{d}f} - {low.max():.{d}f}, beta4 {high.min():.{d}f} - {high.max():.{d}f}"


@finding
def band_against_damping_via_cy(m: Measurements, law: str | None) -> Finding:
    """Largest move of a band edge as xi varies through cy (Figure 3b). [beta]"""
    ratios = m.damping_ratios
    move, text = _edge_ranges(m.critical["xi"], 3)
    return Finding(move, f"{text} for xi = {ratios[0]:.5f} - {ratios[-1]:.5f}")


@finding
def band_against_damping_via_ky(m: Measurements, law: str | None) -> Finding:
    """Largest move of a band edge as xi varies through ky at fixed cy (Figure 3b). [beta]"""
    t = m.critical_via_ky
    move, text = _edge_ranges(t, 4)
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

"""Findings for Figures 5-8 of the paper: the parameter studies (lateral damping and stiffness, fastener
stiffness, wheel load). Registered in :data:`~wheelmaint.reproduce.findings.FINDINGS`.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from ..parameters import MN
from .claims import Finding
from .findings_common import finding, spread, supercritical_fit
from .measure import STUDIED, Measurements
from .plan import AMPLITUDE_SPREAD_LIMIT, FREQUENCY_SPREAD_LIMIT, POLYGON_SPREAD_LIMIT
from .tables import (
    wear_summary,
)

__all__ = []


def _trend_text(x, y, unit_x: str, unit_y: str, fmt_y: str = "{:.1f}") -> str:
    return ", ".join(f"{xv:g}: {fmt_y.format(yv)}" for xv, yv in zip(x, y, strict=True)) + f" ({unit_x} -> {unit_y})"


def _in_range(table: pd.DataFrame, key: str, values) -> pd.DataFrame:
    return table[table[STUDIED[key].column].between(min(values), max(values))]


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


def _deposit_orders(m: Measurements, law: str, key: str) -> tuple[pd.DataFrame, dict[str, str], np.ndarray, str]:
    """The wear rows over the paper's range of ``key``, their facts, the order of the largest wear per revolution
    in each, and that order along the range in words."""
    rows, facts = _wear_over_paper_range(m, law, key)
    orders = rows["deposit_order"].to_numpy()
    what = "order of the largest wear per revolution"
    return rows, facts, orders, _trend_text(rows[STUDIED[key].column], orders, _AXIS[key], what, "{:d}")


@finding
def polygon_order_constant(m: Measurements, law: str, key: str) -> Finding:
    """The order of the largest wear per revolution is the same over the paper's range."""
    _, facts, orders, text = _deposit_orders(m, law, key)
    return Finding(len(set(orders.tolist())) == 1, text, number=float(orders[0]), facts=facts)


@finding
def polygon_order_rises(m: Measurements, law: str, key: str) -> Finding:
    """The order of the largest wear per revolution never falls and ends higher over the paper's range."""
    rows, facts, orders, text = _deposit_orders(m, law, key)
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

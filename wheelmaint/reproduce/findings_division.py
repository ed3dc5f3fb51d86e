"""Findings for Section 5 of the paper (Figures 9 and 10): integer division, the seeded growth of each
order on either side of an integer n and the two-stage paths. Registered in
:data:`~wheelmaint.reproduce.findings.FINDINGS`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from ..wear.evolution import MAX_REPORTED_ORDER
from ..wear.growth import GrowthPoint
from .claims import Finding
from .findings_common import accumulation_text, finding
from .jobs import StageOutcome, um
from .measure import Measurements, WearStudy, candidate_orders, integer_sides, seeded_key
from .plan import SEEDED_GROWTH_THRESHOLD
from .tables import (
    implied_frequencies,
    integer_second_order,
    mean_implied_frequency_hz,
    paper_speeds_table,
    risky_diameters_mm,
)

__all__ = ["seeded_grew", "seeded_rate", "seeded_text"]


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

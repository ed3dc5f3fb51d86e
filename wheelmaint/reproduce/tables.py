"""Tables derived from a run's measurements, and the CSV files of the report.

The claims, the figures and the data files share these tables. :data:`DATA_FILES` lists every
CSV of the report with the function that makes it; a name with ``{law}`` is written once per
wear law.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np
import pandas as pd

from ..model.kinematics import diameter_for_order
from ..units import beta_from_speed, kmh_to_ms, ms_to_kmh
from ..wear.evolution import MAX_REPORTED_ORDER
from .jobs import StageOutcome
from .measure import STUDIED, Measurements

__all__ = [
    "DATA_FILES",
    "NEAR",
    "outcome_table",
    "wear_summary",
    "implied_frequencies",
    "mean_implied_frequency_hz",
    "risky_diameters_mm",
    "paper_speeds_table",
    "model_speeds_table",
    "two_stage_table",
    "edge_table",
    "line_table",
    "order_status",
    "integer_second_order",
]

NEAR = 0.05  # |n - m| below this is "near-integer", within this of 0.5 "near half-integer"


def outcome_table(label_column: str, items: Sequence[tuple[Any, Sequence[StageOutcome]]]) -> pd.DataFrame:
    """Long table of order amplitudes per run and stage: [(label, [StageOutcome, ...]), ...]."""
    frames = []
    orders = np.arange(1, MAX_REPORTED_ORDER + 1)
    for label, outcomes in items:
        for i, o in enumerate(outcomes):
            growth = o.end_um[1:] - o.start_um[1:]
            frames.append(
                pd.DataFrame(
                    {
                        label_column: label,
                        "stage": i + 1,
                        "speed_kmh": o.speed_kmh,
                        "revolutions": o.revolutions,
                        "order_ratio_n": o.n,
                        "stage_mean_radial_wear_um": o.mean_wear_um,
                        "order": orders,
                        "start_amplitude_um": o.start_um[1:],
                        "end_amplitude_um": o.end_um[1:],
                        "growth_um": growth,
                        "growth_index": growth / o.mean_wear_um,
                        "coherence": o.coherence[1:],
                        "grown": [o.grew(int(m)) for m in orders],
                        "deposit_per_revolution_um": o.deposit_um[1:],
                    }
                )
            )
    return pd.concat(frames, ignore_index=True)


def wear_summary(key: str, items: list[tuple[float, StageOutcome]]) -> pd.DataFrame:
    """Figures 5c-8: per parameter value, the order written most per revolution, its depth, the leading order."""
    return pd.DataFrame(
        [
            {
                STUDIED[key].column: v,
                "order_ratio_n": o.n,
                "deposit_order": o.deposit_order(),
                "deposit_depth": o.deposit_depth(o.deposit_order()),
                "deposit_order_final_um": o.end_um[o.deposit_order()],
                "modulation_depth": o.modulation_depth,
                "leading_order": o.leading_order(),
                "leading_growth_um": o.growth_um(o.leading_order()),
                "accumulates": o.accumulates(),
                "initial_order_change_um": o.growth_um(o.initial_order),
            }
            for v, o in items
        ]
    )


def implied_frequencies(m: Measurements) -> pd.DataFrame:
    """The fixed frequency each of Section 5's numbers implies, f = m v / (pi D) (eq. 20)."""
    plan, diameter = m.plan, m.vehicle.diameter
    rows = []
    v300 = kmh_to_ms(plan.life_speed_kmh)
    for order, d_mm in zip(plan.life_orders, plan.life_paper_diameters_mm, strict=True):
        rows.append(
            {
                "source": f"D = {d_mm} mm is order {order} at {plan.life_speed_kmh:g} km/h",
                "speed_kmh": plan.life_speed_kmh,
                "diameter_mm": d_mm,
                "order": order,
                "implied_f_hz": order * v300 / (math.pi * d_mm / 1e3),
            }
        )
    stated = dict(plan.section5_stated_orders)
    f_mean = float(np.mean([k * kmh_to_ms(v) / (math.pi * diameter) for v, k in stated.items()]))
    for v, says in zip(plan.section5_speeds_kmh, plan.section5_paper_says, strict=True):
        if says != "integer":
            continue
        order = stated.get(v) or int(round(f_mean * math.pi * diameter / kmh_to_ms(v)))
        how = "order stated" if v in stated else f"order not stated; nearest integer at {f_mean:.1f} Hz"
        rows.append(
            {
                "source": f"{v} km/h is an integer speed ({how})",
                "speed_kmh": v,
                "diameter_mm": diameter * 1e3,
                "order": order,
                "implied_f_hz": order * kmh_to_ms(v) / (math.pi * diameter),
            }
        )
    return pd.DataFrame(rows)


def mean_implied_frequency_hz(m: Measurements) -> float:
    """The mean fixed frequency the paper's integer speeds imply. [Hz]"""
    return float(implied_frequencies(m).iloc[len(m.plan.life_orders) :]["implied_f_hz"].mean())


def risky_diameters_mm(m: Measurements) -> dict[int, float]:
    """Centres D_m of the life orders at the life speed with the model's simulated f2 there. [mm]"""
    plan = m.plan
    f2 = m.f2_at[plan.life_speed_kmh]
    return {k: diameter_for_order(m.vehicle, kmh_to_ms(plan.life_speed_kmh), k, f2) * 1e3 for k in plan.life_orders}


def order_status(n: float, vibrating: bool) -> str:
    """Where n lies: "no vibration", "near-integer", "near half-integer" or "between"."""
    if not vibrating:
        return "no vibration"
    delta = n - round(n)
    if abs(delta) <= NEAR:
        return "near-integer"
    if abs(abs(delta) - 0.5) <= NEAR:
        return "near half-integer"
    return "between"


def paper_speeds_table(m: Measurements, law: str) -> pd.DataFrame:
    """Figure 9 at the paper's Section 5 speeds under one wear law."""
    plan, f_paper = m.plan, mean_implied_frequency_hz(m)
    rows = []
    speeds = zip(plan.section5_speeds_kmh, plan.section5_paper_says, m.wear[law].paper_speeds, strict=True)
    for v, says, o in speeds:
        k = int(round(o.n))
        rows.append(
            {
                "speed_kmh": v,
                "beta": beta_from_speed(kmh_to_ms(v)),
                "paper_says": says,
                "n_at_paper_implied_f": f_paper * math.pi * m.vehicle.diameter / kmh_to_ms(v),
                "model_f2_hz": m.f2_at[v],
                "model_n": o.n,
                "model_delta": o.n - k,
                "model_status": order_status(o.n, m.vibrating[v]),
                "growth_index_order_round_n": o.index(k),
                "coherence_order_round_n": o.coherence[k] if k <= MAX_REPORTED_ORDER else 0.0,
                "leading_order": o.leading_order(),
                "leading_growth_index": o.index(o.leading_order()),
                "leading_coherence": o.coherence[o.leading_order()],
                "accumulates": o.accumulates(),
                "grown_orders": " ".join(str(g) for g in o.grown_orders()),
            }
        )
    return pd.DataFrame(rows)


def _order_columns(o: StageOutcome, order: int | None, name: str) -> dict:
    inside = order is not None and order <= MAX_REPORTED_ORDER
    return {
        f"growth_index_{name}": o.index(order) if inside and order is not None else math.nan,
        f"coherence_{name}": o.coherence[order] if inside else math.nan,
    }


def model_speeds_table(m: Measurements, law: str) -> pd.DataFrame:
    """Figure 9 at the model's own integer speeds and the paper's non-integer n under one wear law."""
    rows = []
    for n, o in zip(m.plan.model_orders, m.wear[law].model_speeds, strict=True):
        speed, f2 = m.located[n]
        two_n = int(round(2 * n)) if 2 * n <= MAX_REPORTED_ORDER else None
        rows.append(
            {
                "order_n": n,
                "speed_kmh": ms_to_kmh(speed),
                "model_f2_hz": f2,
                "model_n": o.n,
                "growth_index_floor_n": o.index(int(math.floor(n))),
                "growth_index_ceil_n": o.index(int(math.ceil(n))),
                "coherence_floor_n": o.coherence[int(math.floor(n))],
                "coherence_ceil_n": o.coherence[int(math.ceil(n))],
                **_order_columns(o, two_n, "order_2n"),
                "leading_order": o.leading_order(),
                "leading_amplitude_um": o.end_um[o.leading_order()],
                "grown_orders": " ".join(str(g) for g in o.grown_orders()),
            }
        )
    return pd.DataFrame(rows)


def integer_second_order(m: Measurements) -> int:
    """The order Figure 10c grows: the integer one of the second-stage orders."""
    return int(next(n for n in m.plan.stage_second_orders if float(n).is_integer()))


def two_stage_table(m: Measurements, law: str) -> pd.DataFrame:
    """Figure 10 under one wear law: per path, the first stage's order after each stage, the target order."""
    first, target = int(m.plan.stage_first_order), integer_second_order(m)
    rows = []
    for label, _, (s1, s2) in m.wear[law].two_stage:
        rows.append(
            {
                "path": label,
                "stage1_kmh": s1.speed_kmh,
                "stage1_n": s1.n,
                "stage2_kmh": s2.speed_kmh,
                "stage2_n": s2.n,
                f"order{first}_after_stage1_um": s1.end_um[first],
                f"order{first}_index_stage1": s1.index(first),
                f"order{first}_after_stage2_um": s2.end_um[first],
                f"order{target}_after_stage2_um": s2.end_um[target],
                f"order{target}_index_stage2": s2.index(target),
                "stage1_grown_orders": " ".join(map(str, s1.grown_orders())),
                "stage2_grown_orders": " ".join(map(str, s2.grown_orders())),
            }
        )
    return pd.DataFrame(rows)


def edge_table(m: Measurements) -> pd.DataFrame:
    """The limit cycles just inside each Hopf edge."""
    offsets = m.plan.edge_offsets_kmh
    return pd.DataFrame(
        [
            {
                "edge": edge,
                "distance_into_band_kmh": d,
                "speed_kmh": c.speed_kmh,
                "amplitude_um": c.amplitude_m * 1e6,
                "simulated_s": c.duration_s,
                "settled": c.settled,
            }
            for edge, cycles in (("beta1", m.lower_edge_cycles), ("beta2", m.upper_edge_cycles))
            for d, c in zip(offsets, cycles, strict=True)
        ]
    )


def _kick_table(m: Measurements) -> pd.DataFrame:
    return pd.DataFrame(
        [
            {
                "speed_kmh": ms_to_kmh(r.speed_ms),
                "start": r.start,
                "simulated_s": r.duration_s,
                "initial_amplitude_um": r.initial_amplitude_m * 1e6,
                "final_amplitude_um": r.final_amplitude_m * 1e6,
                "linear_growth_rate_per_s": r.linear_rate_per_s,
                "measured_rate_per_s": r.measured_rate_per_s,
            }
            for r in m.kicks
        ]
    )


def line_table(m: Measurements) -> pd.DataFrame:
    """Figure 4b: the f1, 3 f1 and f2 lines of each spectrum, and how far each stands above the floor."""
    return pd.DataFrame(
        [
            {
                "beta": beta_from_speed(r.speed_ms),
                "f1_hz": r.f1_hz,
                "f2_hz": r.f2_hz,
                **{f"{k}_line_um": v * 1e6 for k, v in r.lines_m.items()},
                **{f"{k}_line_to_floor": v for k, v in r.line_to_floor.items()},
            }
            for r in m.spectra
        ]
    )


def _phase_portraits(m: Measurements) -> pd.DataFrame:
    return pd.concat(
        [
            pd.DataFrame(
                {
                    "beta": beta_from_speed(t.speed_ms),
                    "t_s": t.t,
                    "yw_minus_equilibrium_um": t.y * 1e6,
                    "yw_dot_mm_per_s": t.y_dot * 1e3,
                }
            )
            for t in m.trajectories
        ],
        ignore_index=True,
    )


def _spectra(m: Measurements) -> pd.DataFrame:
    frames = [
        pd.DataFrame(
            {"beta": beta_from_speed(r.speed_ms), "frequency_hz": r.freqs_hz, "amplitude_um": r.amplitude_m * 1e6}
        )
        for r in m.spectra
    ]
    return pd.concat(frames, ignore_index=True)


def _parameter_files(fig: str, key: str) -> dict[str, Callable]:
    column = STUDIED[key].column
    return {
        f"{fig}_{key}_limit_cycle.csv": lambda m, law: m.sweeps[key],
        f"{fig}_{key}_wear_{{law}}.csv": lambda m, law: outcome_table(
            column, [(v, [o]) for v, o in m.wear[law].parameters[key]]
        ),
        f"{fig}_{key}_wear_summary_{{law}}.csv": lambda m, law: wear_summary(key, m.wear[law].parameters[key]),
    }


#: Every CSV of the report: file name -> function(measurements, law) -> table; "{law}" in a name: once per law.
DATA_FILES: dict[str, Callable[[Measurements, str], pd.DataFrame]] = {
    "fig3a_critical_p0.csv": lambda m, law: m.critical["p0"],
    "fig3b_critical_xi_via_cy.csv": lambda m, law: m.critical["xi"],
    "fig3b_critical_xi_via_ky.csv": lambda m, law: m.critical_via_ky,
    "f2_across_band_eigenvalue.csv": lambda m, law: m.f2_across_band,
    "fig3c_phase_portraits.csv": lambda m, law: _phase_portraits(m),
    "fig4a_bifurcation.csv": lambda m, law: m.bifurcation,
    "hopf_edges_amplitude.csv": lambda m, law: edge_table(m),
    "hopf_upper_edge_kicks.csv": lambda m, law: _kick_table(m),
    "fig4b_frequency_components.csv": lambda m, law: _spectra(m),
    "fig4b_lines.csv": lambda m, law: line_table(m),
    "fig4c_wear_{law}.csv": lambda m, law: outcome_table(
        "beta", [(b, [o]) for b, o in zip(m.plan.wear_betas, m.wear[law].against_speed, strict=True)]
    ),
    "fig6_ky_linear_scan.csv": lambda m, law: m.ky_scan,
    **_parameter_files("fig5", "cy"),
    **_parameter_files("fig6", "ky"),
    **_parameter_files("fig7", "k1"),
    **_parameter_files("fig7", "c1"),
    **_parameter_files("fig8", "kr"),
    **_parameter_files("fig8", "cr"),
    "section5_implied_frequency.csv": lambda m, law: implied_frequencies(m),
    "fig9_paper_speeds_{law}.csv": paper_speeds_table,
    "fig9_paper_speeds_orders_{law}.csv": lambda m, law: outcome_table(
        "speed_label_kmh", [(v, [o]) for v, o in zip(m.plan.section5_speeds_kmh, m.wear[law].paper_speeds, strict=True)]
    ),
    "fig9_model_speeds_{law}.csv": model_speeds_table,
    "fig9_model_speeds_orders_{law}.csv": lambda m, law: outcome_table(
        "order_n", [(n, [o]) for n, o in zip(m.plan.model_orders, m.wear[law].model_speeds, strict=True)]
    ),
    "fig10_two_stage_{law}.csv": two_stage_table,
    "fig10_two_stage_orders_{law}.csv": lambda m, law: outcome_table(
        "path", [(label, outcomes) for label, _, outcomes in m.wear[law].two_stage]
    ),
}

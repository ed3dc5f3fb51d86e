"""Every simulation of a reproduction run and what it measures: no files, no verdicts.

The run has three phases, each one batch of jobs on the worker processes: the vibration at every
speed and parameter value of the plan (limit cycles, trajectories, spectra, decays); the
vibration jobs that need the first phase's answers (the next iterations of the speeds at which n
is integer, a start from a settled limit cycle); the wear runs, under every wear law, longest
first. The result, :class:`Measurements`, is what the data files, the figures and the claims
are computed from.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd
from scipy.optimize import brentq

from ..analysis.frequency import critical_curves, damping_ratio, frequency_across_band
from ..analysis.stability import HopfBand, hopf_band, stability_at
from ..analysis.timedomain import LimitCycle, bifurcation_table
from ..model.kinematics import order_ratio, wheel_angular_speed
from ..parameters import KN, MN, VehicleParameters
from ..units import kmh_to_ms, ms_to_kmh, speed_from_beta
from ..wear.evolution import MAX_REPORTED_ORDER, WearResult, WearSettings
from ..wear.growth import GrowthPoint, GrowthSettings
from .jobs import (
    DecayRun,
    Runner,
    SpectrumRun,
    StageOutcome,
    Trajectory,
    decay_job,
    growth_job,
    limit_cycle_job,
    spectrum_job,
    stage_outcomes,
    trajectory_job,
    wear_job,
)
from .plan import POLYGON_MIN_ORDER, ReproducePlan, integer_resolution

__all__ = [
    "Measurements",
    "WearStudy",
    "Studied",
    "STUDIED",
    "measure",
    "calibrated_values",
    "critical_damping_kNs",
    "seeded_key",
    "candidate_orders",
    "integer_sides",
]

#: Options of the limit cycles: parameter studies (Figures 5-8), the f2 of Section 5, Figure 4a's sweep.
PARAMETER_CYCLE_S = 2.0
SECTION5_CYCLE = {"duration_s": 3.0, "window_s": 1.0}
BIFURCATION_CYCLE = {"duration_s": 2.0, "window_s": 0.5, "max_duration_s": 20.0}
EDGE_CYCLE_S = 4.0
KICK_FRACTION = 0.3  # lateral kick / creepage velocity of the phase portraits and the decay below beta2
SPECTRUM_WINDOW_S, SPECTRUM_MAX_HZ = 1.0, 1500.0
PHASE_RECORD_STRIDE = 10


@dataclass(frozen=True)
class Studied:
    """A parameter of Figures 5-8: its attribute of VehicleParameters, unit and axis."""

    key: str  # short name, file names
    attr: str  # SI attribute of VehicleParameters
    scale: float  # SI per the unit below
    unit: str
    label: str
    logx: bool

    @property
    def column(self) -> str:
        """The table column of its values, unit in the name (e.g. cy_kNs_per_m)."""
        slug = self.unit.replace(" s/m", "s_per_m").replace("/m", "_per_m").replace(" ", "")
        return f"{self.key}_{slug}"


STUDIED = {
    "cy": Studied("cy", "cy", KN, "kN s/m", "lateral damping cy", False),
    "ky": Studied("ky", "ky", MN, "MN/m", "lateral stiffness ky", True),
    "k1": Studied("k1", "k1", KN, "kN/m", "primary stiffness k1", True),
    "c1": Studied("c1", "c1", KN, "kN s/m", "primary damping c1", False),
    "kr": Studied("kr", "kr", MN, "MN/m", "fastener stiffness kR", True),
    "cr": Studied("cr", "cr", KN, "kN s/m", "fastener damping cR", False),
}


@dataclass(frozen=True)
class WearStudy:
    """The wear runs of one wear law; each outcome is a :class:`~wheelmaint.reproduce.jobs.StageOutcome`."""

    law: str
    settings: WearSettings
    against_speed: list[StageOutcome]  # Figure 4c, at plan.wear_betas
    parameters: dict[str, list[tuple[float, StageOutcome]]]  # Figures 5-8: key -> [(value in YAML units, outcome)]
    paper_speeds: list[StageOutcome]  # Figure 9, at plan.section5_speeds_kmh (n with the simulated f2)
    model_speeds: list[StageOutcome]  # Figure 9, at the speeds where n = plan.model_orders
    two_stage: list[tuple[str, WearResult, list[StageOutcome]]]  # Figure 10: (label, record, stages), paper first
    #: the seeded (+-a) growth of the orders the Figure 9 and 10 claims name: seeded_key(...) -> point
    seeded: dict[tuple[float, int, int], GrowthPoint]

    def seeded_at(self, speed_kmh: float, order: int, family: int = 1) -> GrowthPoint:
        """The seeded growth of ``order`` (family ``family``) at a stage's speed [km/h]."""
        return self.seeded[seeded_key(speed_kmh, order, family)]


@dataclass(frozen=True)
class Measurements:
    """What the simulations of one run measured (speeds in m/s unless named, parameter values in YAML units)."""

    vehicle: VehicleParameters
    plan: ReproducePlan
    band: HopfBand
    headline_law: str
    # Figure 3
    damping_ratio: float  # xi of the calibrated set [-]
    damping_ratios: list[float]  # the xi of Figure 3b [-]
    critical: dict[str, pd.DataFrame]  # "p0": edges against P0; "xi": against xi through cy
    critical_via_ky: pd.DataFrame  # edges against xi through ky
    f2_across_band: pd.DataFrame
    trajectories: list[Trajectory]
    # Figure 4
    bifurcation: pd.DataFrame
    spectra: list[SpectrumRun]
    lower_edge_cycles: list[LimitCycle]  # plan.edge_offsets_kmh inside beta1
    upper_edge_cycles: list[LimitCycle]  # ... inside beta2
    kicks: list[DecayRun]  # just above beta2: plan.kick_fractions, then from a limit-cycle state
    # Figures 5-8
    calibrated: dict[str, float]
    critical_cy_kNs: float  # Hopf point in cy at plan.parameter_beta
    sweeps: dict[str, pd.DataFrame]  # key -> limit cycles against the parameter
    near_critical_cy_kNs: list[float]
    near_critical_cycles: list[LimitCycle]
    ky_scan: pd.DataFrame  # linear growth rate against ky
    # Section 5, Figures 9, 10
    f2_at: dict[float, float]  # speed km/h -> simulated f2 (eigenvalue f2 where nothing vibrates) [Hz]
    vibrating: dict[float, bool]
    located: dict[float, tuple[float, float]]  # order n -> (speed [m/s], simulated f2 [Hz]) with n = f2/f1
    paper_paths: list[tuple[float, float]]  # Figure 10 speeds [km/h]
    model_paths: list[tuple[float, float]]
    wear: dict[str, WearStudy]  # per wear law, the headline law first

    @property
    def laws(self) -> tuple[str, ...]:
        """The wear laws measured, the headline law first."""
        return tuple(self.wear)

    @property
    def parameter_speed_ms(self) -> float:
        return speed_from_beta(self.plan.parameter_beta)


def calibrated_values(vehicle: VehicleParameters) -> dict[str, float]:
    """The vehicle's own values of the studied parameters, in YAML units."""
    return {k: getattr(vehicle, s.attr) / s.scale for k, s in STUDIED.items()}


def critical_damping_kNs(vehicle: VehicleParameters, beta: float) -> float:
    """The cy at which the lateral mode is neutrally stable at speed ratio beta (Hopf point in cy). [kN s/m]"""
    speed = speed_from_beta(beta)
    return (
        brentq(lambda cy: stability_at(vehicle.replace(cy=cy), speed).growth_rate, 1.0 * KN, 1.0e4 * KN, xtol=1e-6) / KN
    )


def variant(vehicle: VehicleParameters, key: str, value: float) -> VehicleParameters:
    """The vehicle with studied parameter ``key`` set to ``value`` (YAML units)."""
    return vehicle.replace(**{STUDIED[key].attr: value * STUDIED[key].scale})


class _Batch:
    """Jobs collected under names, run together, the results handed back by name."""

    def __init__(self) -> None:
        self.calls: list[tuple[Callable, Any]] = []
        self.names: list[str] = []
        self.costs: list[float] = []

    def add(self, name: str, calls, cost: float | list[float] = 0.0) -> None:
        calls = list(calls)
        self.calls += calls
        self.names += [name] * len(calls)
        self.costs += list(cost) if isinstance(cost, list) else [cost] * len(calls)

    def run(self, runner: Runner) -> dict[str, list]:
        results: dict[str, list] = {}
        for name, result in zip(self.names, runner.run(self.calls, self.costs), strict=True):
            results.setdefault(name, []).append(result)
        return results


def measure(
    vehicle: VehicleParameters,
    plan: ReproducePlan,
    band: HopfBand,
    runner: Runner,
    wear_settings: dict[str, WearSettings],
) -> Measurements:
    """Run every simulation of ``plan``; ``wear_settings`` holds one entry per wear law, the headline law first."""
    speed = speed_from_beta(plan.parameter_beta)
    calibrated = calibrated_values(vehicle)
    cy_crit = critical_damping_kNs(vehicle, plan.parameter_beta)
    sweeps = plan.sweeps(calibrated, cy_crit)
    near_cy = [cy_crit * (1.0 - f) for f in plan.near_critical_fractions]
    above = band.upper_ms * (1.0 + plan.above_edge_fraction)
    below = band.upper_ms - kmh_to_ms(max(plan.edge_offsets_kmh))
    section5_kmh = [*plan.section5_speeds_kmh, plan.life_speed_kmh]
    orders = plan.orders_to_locate()

    parameter_cycle = {"duration_s": PARAMETER_CYCLE_S, "max_duration_s": plan.edge_max_duration_s}
    vibration = _Batch()
    _add_time_domain(vibration, vehicle, plan, band, above, below)
    parameter_jobs = [(variant(vehicle, k, v), speed, parameter_cycle) for k, values in sweeps.items() for v in values]
    parameter_jobs += [(variant(vehicle, "cy", cy), speed, parameter_cycle) for cy in near_cy]
    vibration.add("parameters", [(limit_cycle_job, job) for job in parameter_jobs])
    vibration.add("section5", [(limit_cycle_job, (vehicle, kmh_to_ms(v), SECTION5_CYCLE)) for v in section5_kmh])
    f2 = {m: band.frequency_at_peak_hz for m in orders}
    vibration.add("locate", _locate_calls(vehicle, orders, f2))
    first = vibration.run(runner)

    located, follow_up = _locate_and_decay(vehicle, plan, runner, orders, first, above, below)

    cycles = first["section5"]
    f2_at = {
        v: c.frequency_hz if c.self_excited else float(stability_at(vehicle, kmh_to_ms(v)).frequency_hz)
        for v, c in zip(section5_kmh, cycles, strict=True)
    }
    paper_paths = [(plan.stage_first_kmh, v2) for v2 in plan.stage_second_kmh]
    first_kmh = ms_to_kmh(located[plan.stage_first_order][0])
    model_paths = [(first_kmh, ms_to_kmh(located[m][0])) for m in plan.stage_second_orders]
    wear = _measure_wear(vehicle, plan, runner, wear_settings, located, paper_paths, model_paths, f2_at)

    n_sweep = sum(len(v) for v in sweeps.values())
    xi0 = damping_ratio(vehicle)
    ratios = [float(f) * xi0 for f in plan.damping_ratio_factors]
    return Measurements(
        vehicle=vehicle,
        plan=plan,
        band=band,
        headline_law=next(iter(wear_settings)),
        damping_ratio=xi0,
        damping_ratios=ratios,
        critical=critical_curves(vehicle, wheel_loads_kN=plan.wheel_loads_kN, damping_ratios=ratios),
        critical_via_ky=_edges_via_ky(vehicle, ratios),
        f2_across_band=frequency_across_band(vehicle, n=9),
        trajectories=first["phase"],
        bifurcation=_with_growth_rates(bifurcation_table(first["bifurcation"]), vehicle, _bifurcation_speeds(plan)),
        spectra=first["spectra"],
        lower_edge_cycles=first["lower_edge"],
        upper_edge_cycles=first["upper_edge"],
        kicks=first["kicks"] + follow_up["from_cycle"],
        calibrated=calibrated,
        critical_cy_kNs=cy_crit,
        sweeps=_sweep_tables(vehicle, speed, sweeps, first["parameters"][:n_sweep]),
        near_critical_cy_kNs=near_cy,
        near_critical_cycles=first["parameters"][n_sweep:],
        ky_scan=_ky_scan(vehicle, plan),
        f2_at=f2_at,
        vibrating={v: c.self_excited for v, c in zip(section5_kmh, cycles, strict=True)},
        located=located,
        paper_paths=paper_paths,
        model_paths=model_paths,
        wear=wear,
    )


def _locate_and_decay(
    vehicle: VehicleParameters,
    plan: ReproducePlan,
    runner: Runner,
    orders: Sequence[float],
    first: dict[str, list],
    above: float,
    below: float,
) -> tuple[dict[float, tuple[float, float]], dict[str, list]]:
    """The second batch after ``first``: the decay above the band from the limit cycle at ``below`` [m/s], and
    the speeds where n = each order, iterated on the simulated f2. Returns ({order: (speed [m/s], f2 [Hz])},
    the second batch's results)."""
    f2 = _simulated_f2(orders, first["locate"])
    second = _Batch()
    start = f"limit-cycle state from {ms_to_kmh(below):.1f} km/h"
    state = first["below"][0].final_state
    second.add("from_cycle", [(decay_job, (vehicle, above, start, state, plan.edge_max_duration_s))])
    if plan.frequency_iterations > 1:
        second.add("locate", _locate_calls(vehicle, orders, f2))
    follow_up = second.run(runner)
    if plan.frequency_iterations > 1:
        f2 = _simulated_f2(orders, follow_up["locate"])
    for _ in range(2, plan.frequency_iterations):
        f2 = _simulated_f2(orders, runner.run(_locate_calls(vehicle, orders, f2)))
    located = {m: (_order_speed(vehicle, m, f2[m]), f2[m]) for m in orders}
    return located, follow_up


def _bifurcation_speeds(plan: ReproducePlan) -> list[float]:
    return [speed_from_beta(b) for b in plan.bifurcation_betas]


def _add_time_domain(batch: _Batch, vehicle, plan: ReproducePlan, band: HopfBand, above: float, below: float) -> None:
    """Figures 3c, 4a, 4b and the two Hopf edges."""
    batch.add(
        "phase",
        [
            (trajectory_job, (vehicle, speed_from_beta(b), plan.phase_duration_s, KICK_FRACTION, PHASE_RECORD_STRIDE))
            for b in plan.phase_betas
        ],
    )
    batch.add(
        "spectra",
        [
            (spectrum_job, (vehicle, speed_from_beta(b), SPECTRUM_WINDOW_S, SPECTRUM_MAX_HZ))
            for b in plan.spectrum_betas
        ],
    )
    options = {"duration_s": EDGE_CYCLE_S, "max_duration_s": plan.edge_max_duration_s}
    lower = [band.lower_ms + kmh_to_ms(d) for d in plan.edge_offsets_kmh]
    upper = [band.upper_ms - kmh_to_ms(d) for d in plan.edge_offsets_kmh]
    batch.add("lower_edge", [(limit_cycle_job, (vehicle, v, options)) for v in lower])
    batch.add("upper_edge", [(limit_cycle_job, (vehicle, v, options)) for v in upper])
    batch.add(
        "kicks",
        [(decay_job, (vehicle, above, f"kick {k:g} x vry0", k, plan.edge_max_duration_s)) for k in plan.kick_fractions],
    )
    batch.add(
        "below",
        [(decay_job, (vehicle, below, "limit cycle below beta2", KICK_FRACTION, plan.edge_max_duration_s))],
    )
    batch.add("bifurcation", [(limit_cycle_job, (vehicle, v, BIFURCATION_CYCLE)) for v in _bifurcation_speeds(plan)])


def _order_speed(vehicle: VehicleParameters, order: float, f2_hz: float) -> float:
    """The speed at which n = f2 pi D cos(psi) / v equals ``order`` (eq. 20 solved for v). [m/s]"""
    return f2_hz * math.pi * vehicle.diameter * math.cos(vehicle.psi) / order


def _simulated_f2(orders, cycles) -> dict[float, float]:
    return {m: c.frequency_hz for m, c in zip(orders, cycles, strict=True)}


def _locate_calls(vehicle: VehicleParameters, orders, f2: dict) -> list:
    """Limit cycles at the speeds where n = order for the f2 of the previous iteration."""
    return [(limit_cycle_job, (vehicle, _order_speed(vehicle, m, f2[m]), SECTION5_CYCLE)) for m in orders]


def _with_growth_rates(table: pd.DataFrame, vehicle: VehicleParameters, speeds) -> pd.DataFrame:
    table["linear_growth_rate_per_s"] = [stability_at(vehicle, v).growth_rate for v in speeds]
    return table


def _sweep_tables(vehicle, speed: float, sweeps: dict[str, list[float]], cycles) -> dict[str, pd.DataFrame]:
    """Per studied parameter, the limit cycles against its values, with the linear growth rate."""
    tables, done = {}, 0
    for key, values in sweeps.items():
        table = bifurcation_table(cycles[done : done + len(values)])
        table.insert(0, STUDIED[key].column, values)
        table["linear_growth_rate_per_s"] = [stability_at(variant(vehicle, key, v), speed).growth_rate for v in values]
        tables[key] = table
        done += len(values)
    return tables


def _edges_via_ky(vehicle: VehicleParameters, damping_ratios) -> pd.DataFrame:
    """Band edges with the damping ratio varied through ky at fixed cy (f2 moves with it)."""
    rows = []
    for xi in damping_ratios:
        ky = (vehicle.cy / (2.0 * xi)) ** 2 / vehicle.my
        band = hopf_band(vehicle.replace(ky=ky), search_to_kmh=3000.0)
        rows.append(
            {
                "damping_ratio": xi,
                "lateral_stiffness_MN_per_m": ky / MN,
                "lower_beta": band.lower_beta if band else math.nan,
                "upper_beta": band.upper_beta if band else math.nan,
                "f2_at_peak_hz": band.frequency_at_peak_hz if band else math.nan,
            }
        )
    table = pd.DataFrame(rows)
    table["lower_kmh"] = table["lower_beta"] * 180.0
    table["upper_kmh"] = table["upper_beta"] * 180.0
    return table


def _ky_scan(vehicle: VehicleParameters, plan: ReproducePlan) -> pd.DataFrame:
    """The linear growth rate at plan.parameter_beta over a wide range of ky (Hopf points in ky)."""
    lo, hi, n = plan.ky_scan_MN
    scan = np.geomspace(lo, hi, int(n))
    speed = speed_from_beta(plan.parameter_beta)
    rates = [stability_at(vehicle.replace(ky=k * MN), speed).growth_rate for k in scan]
    return pd.DataFrame({"ky_MN_per_m": scan, "growth_rate_per_s": rates})


# --- wear ---------------------------------------------------------------------------------------


def seeded_key(speed_kmh: float, order: int, family: int) -> tuple[float, int, int]:
    """Key of a seeded growth measurement: (speed [km/h] to 1e-6, order, family)."""
    return (round(float(speed_kmh), 6), int(order), int(family))


def candidate_orders(n: float) -> list[tuple[int, int]]:
    """The (order, family) pairs the wear at ratio n can excite: the two orders either side of n (family 1) and
    the order nearest k n for k = 2, 3 (the wear's harmonics), polygon orders 4-100 only."""
    pairs = [(int(math.floor(n)), 1), (int(math.ceil(n)), 1), (int(round(2 * n)), 2), (int(round(3 * n)), 3)]
    seen: list[tuple[int, int]] = []
    for pair in pairs:
        if POLYGON_MIN_ORDER <= pair[0] <= MAX_REPORTED_ORDER and pair not in seen:
            seen.append(pair)
    return seen


def integer_sides(located: Mapping[float, tuple[float, float]], order: float) -> tuple[float, float]:
    """The speeds [km/h] at which n = order - e and order + e, from the located speed of n = order (n scales as
    1 / v; e: :func:`~wheelmaint.reproduce.plan.integer_resolution`)."""
    speed_kmh, e = ms_to_kmh(located[order][0]), integer_resolution(order)
    return speed_kmh * order / (order - e), speed_kmh * order / (order + e)


def _seeded_probes(vehicle: VehicleParameters, plan: ReproducePlan, located, paper_paths) -> list[tuple]:
    """The (speed [km/h], order, family) of every seeded growth the Figure 9 and 10 claims judge by."""
    says = zip(plan.section5_speeds_kmh, plan.section5_paper_says, strict=True)
    quiet = [v for v, said in says if said == "no vibration"]
    other = [ms_to_kmh(located[m][0]) for m in plan.model_orders if not float(m).is_integer()]
    paper = sorted({v for path in paper_paths for v in path})
    probes: list[tuple[float, int, int]] = []
    for kmh in [*quiet, *other, *paper]:
        speed = kmh_to_ms(kmh)
        n = float(order_ratio(vehicle, speed, vehicle.diameter, stability_at(vehicle, speed).frequency_hz))
        probes += [(kmh, order, family) for order, family in candidate_orders(n)]
    for order in (m for m in plan.model_orders if float(m).is_integer()):  # either side of the integer
        for kmh in integer_sides(located, order):
            probes += [(kmh, int(order), 1), (kmh, 2 * int(order), 2)]
    first = int(plan.stage_first_order)
    target = next(int(x) for x in plan.stage_second_orders if float(x).is_integer())
    probes += [(v1, first, 1) for v1, _ in paper_paths] + [(v2, target, 1) for _, v2 in paper_paths]
    unique = {seeded_key(*p): p for p in probes}
    return list(unique.values())


def _wear_call(vehicle, stages_kmh_revs, settings: WearSettings) -> tuple[Callable, Any]:
    """A wear job: [(speed_kmh, revolutions), ...]."""
    return (wear_job, (vehicle, [(kmh_to_ms(v), int(n)) for v, n in stages_kmh_revs], settings))


def _wear_cost(call) -> float:
    """Simulated time of a wear job, the longest first in the batch. [s]"""
    vehicle, stages, _ = call[1]
    return sum(n * 2.0 * math.pi / wheel_angular_speed(vehicle, v) for v, n in stages)


def _growth_cost(vehicle: VehicleParameters, speed_kmh: float, settings: GrowthSettings) -> float:
    """Simulated time of a seeded growth measurement at most (two runs at the revolution cap). [s]"""
    return 2 * settings.max_revolutions * 2.0 * math.pi / wheel_angular_speed(vehicle, kmh_to_ms(speed_kmh))


def _measure_wear(vehicle, plan: ReproducePlan, runner: Runner, settings, located, paper_paths, model_paths, f2_at):
    """Every wear run of the plan under every wear law, in one batch."""
    N, speed_kmh = plan.revolutions, ms_to_kmh(speed_from_beta(plan.parameter_beta))
    wear_index = [(k, v) for k, values in plan.wear_sweeps(calibrated_values(vehicle)).items() for v in values]
    batch = _Batch()
    for law, s in settings.items():
        calls = {
            "against_speed": [_wear_call(vehicle, [(ms_to_kmh(speed_from_beta(b)), N)], s) for b in plan.wear_betas],
            "parameters": [_wear_call(variant(vehicle, k, v), [(speed_kmh, N)], s) for k, v in wear_index],
            "paper_speeds": [_wear_call(vehicle, [(v, N)], s) for v in plan.section5_speeds_kmh],
            "model_speeds": [_wear_call(vehicle, [(ms_to_kmh(located[m][0]), N)], s) for m in plan.model_orders],
            "two_stage": [_wear_call(vehicle, [(v1, N), (v2, N)], s) for v1, v2 in paper_paths + model_paths],
        }
        for name, group in calls.items():
            batch.add(f"{law}:{name}", group, [_wear_cost(c) for c in group])
    probes = _seeded_probes(vehicle, plan, located, paper_paths)
    for law in settings:
        growth = GrowthSettings(wear_law=law, max_revolutions=plan.seeded_max_revolutions)
        jobs = [(growth_job, (vehicle, kmh_to_ms(v), vehicle.diameter, k, f, growth)) for v, k, f in probes]
        batch.add(f"{law}:seeded", jobs, [_growth_cost(vehicle, v, growth) for v, _, _ in probes])
    results = batch.run(runner)
    labels = [f"paper: {v1} -> {v2} km/h" for v1, v2 in paper_paths] + [
        f"model: n = {plan.stage_first_order:g} -> {m:g} ({v1:.2f} -> {v2:.2f} km/h)"
        for (v1, v2), m in zip(model_paths, plan.stage_second_orders, strict=True)
    ]
    studies = {}
    for law, s in settings.items():
        got = {name: results[f"{law}:{name}"] for name in ("against_speed", "parameters", "paper_speeds")}
        parameters: dict[str, list[tuple[float, StageOutcome]]] = {}
        for (k, v), record in zip(wear_index, got["parameters"], strict=True):
            parameters.setdefault(k, []).append((v, stage_outcomes(record)[0]))
        studies[law] = WearStudy(
            law=law,
            settings=s,
            against_speed=[stage_outcomes(r)[0] for r in got["against_speed"]],
            parameters=parameters,
            paper_speeds=[
                stage_outcomes(r, f2_at[v])[0]
                for v, r in zip(plan.section5_speeds_kmh, got["paper_speeds"], strict=True)
            ],
            model_speeds=[
                stage_outcomes(r, located[m][1])[0]
                for m, r in zip(plan.model_orders, results[f"{law}:model_speeds"], strict=True)
            ],
            two_stage=[
                (label, r, stage_outcomes(r)) for label, r in zip(labels, results[f"{law}:two_stage"], strict=True)
            ],
            seeded={seeded_key(*p): g for p, g in zip(probes, results[f"{law}:seeded"], strict=True)},
        )
    return studies

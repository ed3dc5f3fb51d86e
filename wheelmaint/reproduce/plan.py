"""What a reproduction run computes: the grids, speeds, parameter values and revolutions.

Every value the paper names is taken from it (Sections 4 and 5 of Dong & Cao 2024). Where the
paper gives only a range (ky: 2250-6570 MN/m) the range is sampled evenly. ``--quick`` keeps all
of the paper's values (every claim is still tested) and thins the in-between grids and the wear
revolutions.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

__all__ = [
    "ReproducePlan",
    "plan_for",
    "GROWTH_INDEX_THRESHOLD",
    "SEEDED_GROWTH_THRESHOLD",
    "QUICK_SEEDED_MAX_REVOLUTIONS",
    "paper_detuned_order",
    "PAPER_SPEED_ROUNDING_KMH",
    "integer_resolution",
    "COHERENCE_THRESHOLD",
    "COHERENCE_WINDOW_REVOLUTIONS",
    "LINE_TO_FLOOR_THRESHOLD",
    "FREQUENCY_SPREAD_LIMIT",
    "AMPLITUDE_SPREAD_LIMIT",
    "POLYGON_SPREAD_LIMIT",
    "POLYGON_MIN_ORDER",
    "BAND_EDGE_TOLERANCE",
    "THRESHOLDS",
]

#: An order counts as *grown* (wear accumulated at the same place on the tread) when both hold over
#: the stage: its accumulation coherence |sum of the per-revolution changes of its complex Fourier
#: coefficient| / sum of their magnitudes is at least COHERENCE_THRESHOLD (1: every revolution's wear
#: adds in phase; incoherent wear at detuning delta gives |sin(pi N delta)| / (N |sin(pi delta)|),
#: below 0.02 for |delta| >= 0.1 and N >= 150), and its amplitude rose by at least
#: GROWTH_INDEX_THRESHOLD of the stage's mean radial wear (the forced, perfectly coherent patterns of
#: the eccentricity and the initial polygon stay near 1e-5; a polygon grown by the vibration reaches
#: 1e-3 to 1e-1).
COHERENCE_THRESHOLD = 0.1
#: The coherence is measured over the first revolutions of a stage (all of it when shorter): a
#: polygon that has grown saturates, and its later wobble would dilute the measure in long runs.
COHERENCE_WINDOW_REVOLUTIONS = 150
GROWTH_INDEX_THRESHOLD = 1e-3
#: Where a claim says an order *grew* (or did not), the verdict is the order's seeded growth rate: the
#: +-a seed measurement of the wear atlas (:func:`wheelmaint.wear.growth.measure_growth`: the part of the
#: order's change linear in a seed, so a pattern that only beats, or the limit cycle's own seed-free wear,
#: does not count). An order grew when that rate exceeds SEEDED_GROWTH_THRESHOLD e-folds per mm of radial
#: wear: a factor e over 1 mm of radial wear, about one reprofiling interval at the crh3 wear rate
#: (0.05 mm per 10,000 km: 200,000 km). A rate at or below it (negative: the contact wears the order away)
#: is "did not grow"; the sign is reported with every rate.
SEEDED_GROWTH_THRESHOLD = 1.0
#: The paper states its speeds to 0.1 km/h, so its "n = N" at an integer speed v means n within
#: N x PAPER_SPEED_ROUNDING_KMH / v of N (18: +-0.0029, 22: +-0.0044, 28: +-0.0071). The seeded growth
#: changes sign at the integer itself (strongly negative just below it, positive just above: the
#: window lies on one side, docs/model.md), so "order N grows at integer n" is tested on both sides of
#: the integer at that resolution, and holds when it grows on either.
PAPER_SPEED_ROUNDING_KMH = 0.05
#: Under --quick the seeded measurements cap their runs at this many revolutions (the full run: the
#: atlas's own 6,000): the beat 1/|delta| is still covered six times for |delta| >= 0.005.
QUICK_SEEDED_MAX_REVOLUTIONS = 1200
#: A spectral line counts as present when it stands this many times above the local spectrum floor.
LINE_TO_FLOOR_THRESHOLD = 10.0
#: "No effect" on a frequency: relative spread (max - min) / mean below this.
FREQUENCY_SPREAD_LIMIT = 0.005
#: "Almost no effect" on a limit-cycle amplitude: relative spread below this.
AMPLITUDE_SPREAD_LIMIT = 0.05
#: "Little effect" on a polygon amplitude: relative spread below this.
POLYGON_SPREAD_LIMIT = 0.25
#: Polygon orders: from 4 up (order 1 is the eccentricity ew, 3 the initial polygon, both given).
POLYGON_MIN_ORDER = 4
#: A band edge read off one of the paper's figures agrees within this (in beta = v / 50 m/s).
BAND_EDGE_TOLERANCE = 0.02

#: A change of a curve is visible on the paper's figure when it is at least this share of the plotted range
#: (the band width for a band edge): about a line width on a figure 8 cm high.
VISIBLE_CHANGE_FRACTION = 0.02

#: The thresholds above by name: claims.yaml names them in its criteria, the report lists them.
THRESHOLDS = {
    "VISIBLE_CHANGE_FRACTION": VISIBLE_CHANGE_FRACTION,
    "COHERENCE_THRESHOLD": COHERENCE_THRESHOLD,
    "GROWTH_INDEX_THRESHOLD": GROWTH_INDEX_THRESHOLD,
    "SEEDED_GROWTH_THRESHOLD": SEEDED_GROWTH_THRESHOLD,
    "LINE_TO_FLOOR_THRESHOLD": LINE_TO_FLOOR_THRESHOLD,
    "FREQUENCY_SPREAD_LIMIT": FREQUENCY_SPREAD_LIMIT,
    "AMPLITUDE_SPREAD_LIMIT": AMPLITUDE_SPREAD_LIMIT,
    "POLYGON_SPREAD_LIMIT": POLYGON_SPREAD_LIMIT,
    "BAND_EDGE_TOLERANCE": BAND_EDGE_TOLERANCE,
    "PAPER_SPEED_ROUNDING_KMH": PAPER_SPEED_ROUNDING_KMH,
}


def paper_detuned_order(order: float, integer_kmh: float, other_kmh: float) -> float:
    """The n the paper's own numbers give at its non-integer speed ``other_kmh``, beside the speed it calls
    n = ``order`` (``integer_kmh``): at fixed f2 and diameter n = f2 pi D cos(psi) / v scales as 1 / v. [-]"""
    return order * integer_kmh / other_kmh


def integer_resolution(order: float) -> float:
    """How near the integer the paper's "n = ``order``" is, from the rounding of its integer speed. [-]"""
    speed = next(v for n, v, _ in PAPER_NON_INTEGER if n == order)
    return order * PAPER_SPEED_ROUNDING_KMH / speed


#: Section 5's non-integer speeds beside its integer ones: (order, integer speed, non-integer speed) [km/h].
PAPER_NON_INTEGER = ((18.0, 308.7, 299.9), (22.0, 252.3, 247.0), (28.0, 197.6, 194.0))
#: The paper's orders and its own detunings at its non-integer speeds: n = 18.528, 22.472, 28.520
#: (2n = 37.06, 44.94, 57.04: 2n - m = +0.056, -0.056, +0.040), run at the model's f2.
MODEL_ORDERS = tuple(
    x
    for order, v_int, v_other in PAPER_NON_INTEGER
    for x in (order, round(paper_detuned_order(order, v_int, v_other), 4))
)


@dataclass(frozen=True)
class ReproducePlan:
    """Grids and run lengths of one reproduction run (speeds in beta = v / 50 m/s unless named)."""

    quick: bool
    revolutions: int  # wear revolutions per stage
    bifurcation_betas: tuple[float, ...]  # Figure 4a
    paper_band_beta: tuple[float, float] = (0.6, 2.1)  # the Hopf band the paper states (Figure 4a)
    phase_betas: tuple[float, ...] = (0.5, 0.8, 1.4, 2.0, 2.2)  # Figure 3c
    phase_duration_s: float = 2.0
    spectrum_betas: tuple[float, ...] = (0.8, 1.2, 1.4, 1.8, 2.0)  # Figure 4b
    wear_betas: tuple[float, ...] = (1.2, 1.4, 2.2)  # Figure 4c
    parameter_beta: float = 1.6  # Sections 4.2.2-4.2.4
    wheel_loads_kN: tuple[float, ...] = tuple(np.arange(40.0, 120.1, 10.0))  # Figure 3a
    damping_ratio_factors: tuple[float, ...] = tuple(np.linspace(0.5, 1.1, 7))  # Figure 3b, x calibrated xi
    edge_offsets_kmh: tuple[float, ...] = (2.0, 4.0, 6.0)  # inside the band, from each edge
    edge_max_duration_s: float = 30.0
    kick_fractions: tuple[float, ...] = (1.0, 3.0)  # large kicks just above beta2
    above_edge_fraction: float = 0.01  # the kicks run at beta2 (1 + this)
    cy_paper_kNs: tuple[float, ...] = (1.0, 5.0, 10.0, 15.0, 20.0)  # Section 4.2.2
    cy_sweep_points: int = 12
    near_critical_fractions: tuple[float, ...] = (0.02, 0.04, 0.06)  # cy below its Hopf value at beta 1.6 (Fig. 5a)
    cy_wear_kNs: tuple[float, ...] = (1.0, 10.0, 20.0)
    ky_paper_MN: tuple[float, ...] = tuple(np.linspace(2250.0, 6570.0, 5))  # Section 4.2.2 (range only)
    ky_sweep_points: int = 10
    ky_wear_MN: tuple[float, ...] = tuple(np.linspace(2250.0, 6570.0, 5))
    k1_kN: tuple[float, ...] = (7.0, 70.0, 700.0, 7000.0)  # Section 4.2.3
    c1_kNs: tuple[float, ...] = (5.0, 10.0, 20.0, 30.0, 40.0, 50.0)
    kr_MN: tuple[float, ...] = (0.2, 2.0, 20.0, 200.0)  # Section 4.2.4
    cr_kNs: tuple[float, ...] = (5.0, 10.0, 20.0, 30.0, 40.0)
    section5_speeds_kmh: tuple[float, ...] = (105.8, 194.0, 197.6, 247.0, 252.3, 299.9, 308.7, 370.4)
    #: what Section 5 says happens at each of those speeds (Figure 9)
    section5_paper_says: tuple[str, ...] = (
        "no vibration",
        "non-integer",
        "integer",
        "non-integer",
        "integer",
        "non-integer",
        "integer",
        "no vibration",
    )
    section5_stated_orders: tuple[tuple[float, int], ...] = ((308.7, 18), (252.3, 22))  # (speed km/h, order)
    model_orders: tuple[float, ...] = MODEL_ORDERS  # the paper's orders and detunings, at the model's f2
    stage_first_kmh: float = 308.7  # Figure 10
    stage_second_kmh: tuple[float, ...] = (247.0, 252.3)
    stage_first_order: float = 18.0
    stage_second_orders: tuple[float, ...] = (MODEL_ORDERS[3], 22.0)  # 247.0 and 252.3 km/h in the paper's n
    life_speed_kmh: float = 300.0  # Section 5: 915.1 / 869.4 mm
    life_orders: tuple[int, ...] = (20, 19)
    life_paper_diameters_mm: tuple[float, ...] = (915.1, 869.4)
    ky_scan_MN: tuple[float, float, int] = (100.0, 1.0e6, 200)  # linear scan for Hopf points in ky
    frequency_iterations: int = 2  # speed = f2 pi D cos psi / n, f2 simulated there, repeated
    seeded_max_revolutions: int = 6000  # cap of the seeded growth runs (GrowthSettings.max_revolutions)

    def sweeps(self, calibrated: dict[str, float], critical_cy_kNs: float) -> dict[str, list[float]]:
        """Parameter values of Figures 5-8 in YAML units (kN s/m, MN/m, kN/m), the calibrated value included.

        ``calibrated`` holds the vehicle's own cy [kN s/m], ky [MN/m], k1 [kN/m], c1 [kN s/m], kR [MN/m], cR [kN s/m].
        """
        cy_grid = np.linspace(1.0, 1.1 * critical_cy_kNs, self.cy_sweep_points)
        ky_grid = np.geomspace(self.ky_paper_MN[0], 1.4 * calibrated["ky"], self.ky_sweep_points)
        return {
            "cy": _values(self.cy_paper_kNs, cy_grid, calibrated["cy"]),
            "ky": _values(self.ky_paper_MN, ky_grid, calibrated["ky"]),
            "k1": _values(self.k1_kN, (), calibrated["k1"]),
            "c1": _values(self.c1_kNs, (), calibrated["c1"]),
            "kr": _values(self.kr_MN, (), calibrated["kr"]),
            "cr": _values(self.cr_kNs, (), calibrated["cr"]),
        }

    def wear_sweeps(self, calibrated: dict[str, float]) -> dict[str, list[float]]:
        """Parameter values at which Figures 5c-8 run a wear simulation (YAML units)."""
        return {
            "cy": _values(self.cy_wear_kNs, (), calibrated["cy"]),
            "ky": _values(self.ky_wear_MN, (), calibrated["ky"]),
            "k1": _values(self.k1_kN, (), calibrated["k1"]),
            "c1": _values(self.c1_kNs, (), calibrated["c1"]),
            "kr": _values(self.kr_MN, (), calibrated["kr"]),
            "cr": _values(self.cr_kNs, (), calibrated["cr"]),
        }

    def orders_to_locate(self) -> list[float]:
        """Orders n whose speed v = f2 pi D cos(psi) / n the run finds with the model's own f2 (Figures 9, 10)."""
        return sorted({*self.model_orders, self.stage_first_order, *self.stage_second_orders})

    def total_tasks(self, calibrated: dict[str, float], critical_cy_kNs: float, wear_laws: int) -> int:
        """Number of simulation jobs of the run (limit cycles, trajectories, wear runs under each of ``wear_laws``
        laws): the progress total."""
        edges = 2 * len(self.edge_offsets_kmh) + 1 + len(self.kick_fractions) + 1
        sweeps = sum(len(v) for v in self.sweeps(calibrated, critical_cy_kNs).values()) + len(
            self.near_critical_fractions
        )
        frequency = len(self.section5_speeds_kmh) + 1 + self.frequency_iterations * len(self.orders_to_locate())
        cycles = (
            len(self.bifurcation_betas) + len(self.phase_betas) + len(self.spectrum_betas) + edges + sweeps + frequency
        )
        wear = (
            len(self.wear_betas)
            + sum(len(v) for v in self.wear_sweeps(calibrated).values())
            + len(self.section5_speeds_kmh)
            + len(self.model_orders)
            + 2 * len(self.stage_second_kmh)
        )
        # seeded growth: about 4 orders at each quiet paper speed, model speed and Figure 10 paper speed, + 3
        quiet = sum(says == "no vibration" for says in self.section5_paper_says)
        seeded = 4 * (quiet + len(self.model_orders) + 1 + len(self.stage_second_kmh)) + 3
        return cycles + wear_laws * (wear + seeded)


def _values(paper: Sequence[float], grid: Sequence[float] | np.ndarray, calibrated: float) -> list[float]:
    """Sorted distinct values of the paper's list, a grid and the calibrated value (8 significant digits)."""
    merged = [float(f"{x:.8g}") for x in (*paper, *grid, calibrated)]
    return sorted(set(merged))


def plan_for(quick: bool) -> ReproducePlan:
    """The full plan (default) or the quick one: coarser grids, fewer revolutions, same claims."""
    if quick:
        return ReproducePlan(
            quick=True,
            revolutions=150,
            bifurcation_betas=tuple(np.round(np.arange(0.5, 2.5 + 1e-9, 0.1), 6)),
            phase_duration_s=2.0,
            cy_sweep_points=5,
            ky_sweep_points=4,
            ky_wear_MN=(2250.0, 6570.0),
            edge_max_duration_s=20.0,
            seeded_max_revolutions=QUICK_SEEDED_MAX_REVOLUTIONS,
        )
    return ReproducePlan(
        quick=False, revolutions=500, bifurcation_betas=tuple(np.round(np.arange(0.5, 2.5 + 1e-9, 0.02), 6))
    )

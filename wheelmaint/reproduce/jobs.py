"""Simulation jobs of a reproduction run, run in parallel, and the measures taken from them.

Every job is a module-level function of one picklable argument tuple, so the runner can send it
to a worker process. Results come back in submission order. The wear jobs run under the wear law
their :class:`~wheelmaint.wear.evolution.WearSettings` name.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from .._parallel import parallel_map
from ..analysis.stability import stability_at
from ..analysis.timedomain import (
    LimitCycle,
    initial_state,
    limit_cycle,
    peak_frequency,
    settling_duration,
    simulate,
    spectrum,
)
from ..model.kinematics import order_ratio, rotation_frequency_hz
from ..model.state import YW, YW_DOT
from ..parameters import VehicleParameters
from ..wear.evolution import MAX_REPORTED_ORDER, Stage, WearResult, WearSettings, run_wear
from ..wear.growth import GrowthPoint, GrowthSettings, measure_growth
from .plan import COHERENCE_THRESHOLD, COHERENCE_WINDOW_REVOLUTIONS, GROWTH_INDEX_THRESHOLD, POLYGON_MIN_ORDER

__all__ = [
    "Runner",
    "limit_cycle_job",
    "spectrum_job",
    "trajectory_job",
    "decay_job",
    "wear_job",
    "growth_job",
    "SpectrumRun",
    "um",
    "LINE_HALF_WIDTH_HZ",
    "FLOOR_RING_HZ",
    "Trajectory",
    "DecayRun",
    "StageOutcome",
    "stage_outcomes",
]


class Runner:
    """Runs batches of jobs on worker processes (:func:`~wheelmaint._parallel.parallel_map`) and counts
    them for one progress bar over the whole run."""

    def __init__(self, workers: int, total: int, progress: Callable[[int, int], None] | None = None):
        self.workers = max(1, int(workers))
        self.total = max(1, int(total))
        self.done = 0
        self._progress = progress

    def __enter__(self) -> Runner:
        return self

    def __exit__(self, *exc) -> None:
        return None

    def _report(self) -> None:
        self.total = max(self.total, self.done)
        if self._progress:
            self._progress(self.done, self.total)

    def finish(self) -> None:
        """Close the bar at 100 % (the planned total is exact; this only guards against a miscount)."""
        self.total = self.done
        if self._progress:
            self._progress(self.done, self.total)

    def progress_callback(self) -> Callable[[int, int], None]:
        """A (done, total) callback for one batch, counted on from the jobs done before it."""
        start = self.done

        def update(done: int, total: int) -> None:
            self.done = start + done
            self._report()

        return update

    def run(self, calls: Sequence[tuple[Callable, object]], cost: Sequence[float] | None = None) -> list:
        """Run ``[(func, args), ...]`` (jobs of different kinds in one batch); results in the order of ``calls``.

        ``cost`` (an estimate per call, any unit) starts the costliest first, so that no long job is left
        running alone at the end of the batch.
        """
        order = sorted(range(len(calls)), key=lambda i: -cost[i]) if cost is not None else range(len(calls))
        results = self.map(_call, [calls[i] for i in order])
        ordered = [None] * len(calls)
        for i, result in zip(order, results, strict=True):
            ordered[i] = result
        return ordered

    def map(self, func: Callable, jobs: Sequence) -> list:
        """``[func(job) for job in jobs]`` on the workers, in order."""
        return parallel_map(func, list(jobs), workers=self.workers, progress=self.progress_callback())


def _call(pair):
    func, args = pair
    return func(args)


# --- limit cycles and trajectories -----------------------------------------------------------------


def limit_cycle_job(args: tuple[VehicleParameters, float, dict[str, Any]]) -> LimitCycle:
    """(vehicle, speed_ms, options dict) -> :func:`~wheelmaint.analysis.timedomain.limit_cycle` (settled)."""
    vehicle, speed_ms, options = args
    return limit_cycle(vehicle, speed_ms, settle=True, **options)


@dataclass(frozen=True)
class SpectrumRun:
    """Spectrum of the settled lateral response at one speed, with the f1, 3 f1 and f2 lines."""

    speed_ms: float
    freqs_hz: np.ndarray
    amplitude_m: np.ndarray
    f1_hz: float
    f2_hz: float
    lines_m: dict  # {"f1": ..., "3f1": ..., "f2": ...} line amplitudes [m]
    line_to_floor: dict  # the same lines over the median of the spectrum 4-20 Hz either side [-]


#: A spectral line is the peak within LINE_HALF_WIDTH_HZ of its frequency; its floor the median of the
#: spectrum from 2 LINE_HALF_WIDTH_HZ to FLOOR_RING_HZ either side.
LINE_HALF_WIDTH_HZ = 2.0
FLOOR_RING_HZ = 20.0


def um(value: float) -> str:
    """An amplitude in um with 3 significant digits; round-off below 1e-9 um shows as 0."""
    return "0" if abs(value) < 1e-9 else f"{value:.3g}"


def _line(freqs, amplitude, f, width=LINE_HALF_WIDTH_HZ):
    near = np.abs(freqs - f) <= width
    ring = (np.abs(freqs - f) > 2 * width) & (np.abs(freqs - f) < FLOOR_RING_HZ)
    line = float(amplitude[near].max())
    floor = float(np.median(amplitude[ring])) if ring.any() else float("nan")
    return line, line / floor if floor > 0 else float("inf")


def spectrum_job(args: tuple[VehicleParameters, float, float, float]) -> SpectrumRun:
    """(vehicle, speed_ms, window_s, max_hz): settle, then the spectrum of yw over the last window_s."""
    vehicle, speed_ms, window_s, max_hz = args
    duration = settling_duration(vehicle, speed_ms, 2.0, 20.0) + window_s
    result = simulate(vehicle, speed_ms, duration, x0=initial_state(vehicle, speed_ms, 0.3))
    n = int(round(window_s / result.sample_interval))
    freqs, amplitude = spectrum(result.states[-n:, 8], result.sample_interval)
    f1 = rotation_frequency_hz(vehicle, speed_ms)
    f2, _ = peak_frequency(
        result.states[-n:, 8], result.sample_interval, exclude_hz=(f1, 3 * f1), exclude_width_hz=max(2.0, 0.1 * f1)
    )
    lines, ratios = {}, {}
    for name, f in (("f1", f1), ("3f1", 3 * f1), ("f2", f2)):
        lines[name], ratios[name] = _line(freqs, amplitude, f)
    keep = freqs <= max_hz
    return SpectrumRun(speed_ms, freqs[keep], amplitude[keep], f1, f2, lines, ratios)


@dataclass(frozen=True)
class Trajectory:
    """A lateral trajectory from a kick (phase portraits): t [s], yw - yw_eq [m], yw_dot [m/s]."""

    speed_ms: float
    t: np.ndarray
    y: np.ndarray
    y_dot: np.ndarray

    def envelope_ratio(self, window_s: float = 0.1) -> float:
        """Half peak-to-peak of yw over the last window over that of the first window. [-]"""
        dt = float(self.t[1] - self.t[0])
        n = max(8, int(round(window_s / dt)))
        return float(np.ptp(self.y[-n:]) / np.ptp(self.y[:n]))


def trajectory_job(args: tuple[VehicleParameters, float, float, float, int]) -> Trajectory:
    """(vehicle, speed_ms, duration_s, kick_fraction, record_stride) -> :class:`Trajectory`."""
    vehicle, speed_ms, duration_s, kick, stride = args
    x0 = initial_state(vehicle, speed_ms, kick)
    result = simulate(vehicle, speed_ms, duration_s, x0=x0, record_stride=stride)
    from ..analysis.stability import steady_sliding_equilibrium

    y_eq = steady_sliding_equilibrium(vehicle, speed_ms).state[8]
    return Trajectory(speed_ms, result.t, result.states[:, YW] - y_eq, result.states[:, YW_DOT])


@dataclass(frozen=True)
class DecayRun:
    """A run started off the equilibrium: does the vibration die out or settle on a limit cycle?"""

    speed_ms: float
    start: str
    duration_s: float
    initial_amplitude_m: float
    final_amplitude_m: float
    linear_rate_per_s: float
    final_state: np.ndarray

    @property
    def measured_rate_per_s(self) -> float:
        if self.final_amplitude_m <= 0 or self.initial_amplitude_m <= 0:
            return float("nan")
        return math.log(self.final_amplitude_m / self.initial_amplitude_m) / self.duration_s


def _half_ptp(y: np.ndarray) -> float:
    return 0.5 * float(y.max() - y.min())


def decay_job(args: tuple[VehicleParameters, float, str, float | np.ndarray, float]) -> DecayRun:
    """(vehicle, speed_ms, start label, x0 or kick fraction, max duration): run 8 e-folds of the linear rate.

    The amplitude is measured on 0.05-0.25 s after the start and on the last 0.2 s.
    """
    vehicle, speed_ms, label, start, max_duration_s = args
    x0 = initial_state(vehicle, speed_ms, float(start)) if np.ndim(start) == 0 else np.asarray(start, dtype=float)
    rate = float(stability_at(vehicle, speed_ms).growth_rate)
    duration = settling_duration(vehicle, speed_ms, 2.0, max_duration_s)
    result = simulate(vehicle, speed_ms, duration, x0=x0)
    dt = result.sample_interval
    early = result.states[int(0.05 / dt) : int(0.25 / dt), 8]
    late = result.states[-int(0.2 / dt) :, 8]
    return DecayRun(speed_ms, label, duration, _half_ptp(early), _half_ptp(late), rate, result.states[-1].copy())


# --- wear ---------------------------------------------------------------------------------------


def wear_job(args: tuple[VehicleParameters, Sequence[tuple[float, float]], WearSettings]) -> WearResult:
    """(vehicle, [(speed_ms, revolutions), ...], WearSettings) -> :class:`~wheelmaint.wear.evolution.WearResult`.

    Runs :func:`~wheelmaint.wear.evolution.run_wear` through the stages; its ``spectra`` hold the
    complex order spectrum after every revolution, so that both the growth and the coherence of
    every order can be measured (worker job: module level, picklable).
    """
    vehicle, stages, settings = args
    return run_wear(vehicle, [Stage(v, int(n)) for v, n in stages], settings=settings)


def growth_job(args: tuple[VehicleParameters, float, float, int, int, GrowthSettings]) -> GrowthPoint:
    """(vehicle, speed_ms, diameter_m, order, family, GrowthSettings) -> the seeded (+-a) growth of the order
    (:func:`~wheelmaint.wear.growth.measure_growth`, measured in this run: no cache)."""
    vehicle, speed_ms, diameter_m, order, family, settings = args
    return measure_growth(vehicle, speed_ms, diameter_m, order, settings, family=family, use_cache=False)


@dataclass(frozen=True)
class StageOutcome:
    """What one stage of a wear run did to the profile, orders 0..100.

    ``start_um``/``end_um``: order amplitudes at the start and end of the stage [um];
    ``coherence``: per order, |sum of the per-revolution changes of its complex coefficient| / sum of
    their magnitudes (1: all in phase, wear accumulated at the same place) [-];
    ``deposit_um``: per order, the median over the stage's revolutions of |change of its coefficient in
    one revolution|: what one revolution writes on the tread at that order, accumulating or not [um];
    ``modulation_depth``: median over revolutions of the rms of those changes over the polygon orders,
    over the revolution's mean radial wear: how harmonic the wear of one revolution is [-];
    ``mean_wear_um``: the uniform radial wear of the stage [um]; ``n``: f2 / f1 with the f2 given.
    The *growth index* of an order is its amplitude gain over the stage / the stage's mean radial
    wear. An order has *grown* when its coherence and growth index reach the thresholds of
    :mod:`wheelmaint.reproduce.plan`.
    """

    speed_kmh: float
    revolutions: int
    n: float
    mean_wear_um: float
    start_um: np.ndarray
    end_um: np.ndarray
    coherence: np.ndarray
    initial_order: int
    deposit_um: np.ndarray
    modulation_depth: float

    def growth_um(self, m: int) -> float:
        return float(self.end_um[m] - self.start_um[m])

    def index(self, m: int) -> float:
        """Growth index of order m (0 outside 1..100). [-]"""
        if not 1 <= m <= MAX_REPORTED_ORDER:
            return 0.0
        return self.growth_um(m) / self.mean_wear_um

    def grew(self, m: int) -> bool:
        """Wear accumulated coherently at order m into a polygon."""
        if not 1 <= m <= MAX_REPORTED_ORDER:
            return False
        return bool(self.coherence[m] >= COHERENCE_THRESHOLD and self.index(m) >= GROWTH_INDEX_THRESHOLD)

    def polygon_orders(self, exclude: Sequence[int] = ()) -> list[int]:
        skip = {self.initial_order, *exclude}
        return [m for m in range(POLYGON_MIN_ORDER, MAX_REPORTED_ORDER + 1) if m not in skip]

    def grown_orders(self, exclude: Sequence[int] = ()) -> list[int]:
        """Polygon orders (>= 4, not the initial polygon's) that grew, largest growth first."""
        return sorted((m for m in self.polygon_orders(exclude) if self.grew(m)), key=self.growth_um, reverse=True)

    def accumulates(self, exclude: Sequence[int] = ()) -> bool:
        return bool(self.grown_orders(exclude))

    def harmonic_index(self, exclude: Sequence[int] = ()) -> float:
        """The largest growth index of any polygon order, coherent or not (harmonic wear content). [-]"""
        return max(self.index(m) for m in self.polygon_orders(exclude))

    def leading_order(self, exclude: Sequence[int] = ()) -> int:
        """The grown polygon order with the largest growth, else the polygon order that grew most."""
        grown = self.grown_orders(exclude)
        return grown[0] if grown else int(max(self.polygon_orders(exclude), key=self.growth_um))

    def deposit_order(self, exclude: Sequence[int] = ()) -> int:
        """The polygon order on which one revolution's wear is largest."""
        return int(max(self.polygon_orders(exclude), key=lambda m: self.deposit_um[m]))

    def deposit_depth(self, m: int) -> float:
        """One revolution's wear at order m over one revolution's mean radial wear. [-]"""
        return float(self.deposit_um[m] / (self.mean_wear_um / self.revolutions))

    def describe(self, m: int) -> str:
        return (
            f"order {m}: {um(self.start_um[m])} -> {um(self.end_um[m])} um, index {self.index(m):.2g}, "
            f"coherence {self.coherence[m]:.2f}"
        )


def _coherence(spectra: np.ndarray) -> np.ndarray:
    steps = np.diff(spectra[: COHERENCE_WINDOW_REVOLUTIONS + 1], axis=0)
    total = np.abs(steps).sum(axis=0)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(total > 0, np.abs(steps.sum(axis=0)) / total, 0.0)


def _deposits(spectra: np.ndarray, mean_wear_m: np.ndarray, initial_order: int) -> tuple[np.ndarray, float]:
    steps = np.abs(np.diff(spectra, axis=0))  # [revolution, order] in m
    orders = [m for m in range(POLYGON_MIN_ORDER, spectra.shape[1]) if m != initial_order]
    per_revolution = np.diff(mean_wear_m)
    depth = np.sqrt((steps[:, orders] ** 2).sum(axis=1)) / per_revolution
    return np.median(steps, axis=0) * 1e6, float(np.median(depth))


def stage_outcomes(record: WearResult, f2_hz: float | None = None) -> list[StageOutcome]:
    """One :class:`StageOutcome` per stage. ``f2_hz`` defaults to the eigenvalue f2 at each stage's speed."""
    vehicle = record.vehicle
    ends = np.cumsum([s.revolutions for s in record.stages])
    starts = np.concatenate(([0], ends[:-1]))
    outcomes = []
    for stage, k0, k1 in zip(record.stages, starts, ends, strict=True):
        f2 = f2_hz if f2_hz is not None else float(stability_at(vehicle, stage.speed_ms).frequency_hz)
        spectra, wear = record.spectra[k0 : k1 + 1], record.mean_wear_m[k0 : k1 + 1]
        deposit_um, depth = _deposits(spectra, wear, int(vehicle.n0))
        outcomes.append(
            StageOutcome(
                speed_kmh=stage.speed_kmh,
                revolutions=stage.revolutions,
                n=order_ratio(vehicle, stage.speed_ms, vehicle.diameter, f2),
                mean_wear_um=float(wear[-1] - wear[0]) * 1e6,
                start_um=np.abs(spectra[0]) * 1e6,
                end_um=np.abs(spectra[-1]) * 1e6,
                coherence=_coherence(spectra),
                initial_order=int(vehicle.n0),
                deposit_um=deposit_um,
                modulation_depth=depth,
            )
        )
    return outcomes

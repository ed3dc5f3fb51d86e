"""The fixed frequency f2 and the critical curves of the Hopf band (Sections 4.1, 4.2.1).

f2 is reported twice: from the unstable lateral eigenvalue pair of the linearised model, and
from the spectrum of the simulated nonlinear limit cycle.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from ..model.state import YW
from ..parameters import KN, VehicleParameters
from ..units import beta_from_speed, kmh_to_ms, ms_to_kmh
from .stability import AtSpeed, HopfBand, hopf_band, stability_at
from .timedomain import LimitCycle, limit_cycle

__all__ = [
    "FixedFrequency",
    "fixed_frequency",
    "damping_ratio",
    "critical_curves",
    "frequency_across_band",
    "growth_table",
    "LateralSpectrum",
    "lateral_spectrum",
]


def damping_ratio(vehicle: VehicleParameters) -> float:
    """xi = cy / (2 sqrt(my ky)) of Section 4.1, my the lateral modal mass. [-]"""
    return vehicle.cy / (2.0 * math.sqrt(vehicle.my * vehicle.ky))


@dataclass(frozen=True)
class FixedFrequency(AtSpeed):
    """f2 at one speed, by eigenvalues and by simulation, with the band it sits in."""

    speed_ms: float
    eigenvalue_hz: float
    simulated_hz: float
    growth_rate: float  # [1/s], > 0 inside the band
    band: HopfBand | None
    cycle: LimitCycle | None = field(default=None, repr=False)

    @property
    def in_band(self) -> bool:
        return self.band is not None and self.band.contains_ms(self.speed_ms)


def fixed_frequency(
    vehicle: VehicleParameters, speed_ms: float | None = None, *, duration_s: float = 2.0, window_s: float = 1.0
) -> FixedFrequency:
    """The fixed frequency f2 by both methods: the lateral eigenvalue pair and the limit cycle.

    Parameters
    ----------
    vehicle : VehicleParameters
        The parameter set.
    speed_ms : float, optional
        Running speed [m/s]; default: the band's fastest-growing speed.
    duration_s, window_s : float
        Simulated time of the limit cycle [s] and the final part whose spectrum is read [s].

    Returns
    -------
    FixedFrequency
        ``eigenvalue_hz`` (imaginary part of the unstable pair of the linearised lateral block,
        Section 2.5.2) and ``simulated_hz`` (the spectral peak of the simulated lateral response,
        Fig. 4b) [Hz], the speed and the Hopf band. Outside the band there is no limit cycle:
        ``simulated_hz`` is NaN and ``eigenvalue_hz`` is the frequency of the damped lateral mode.
    """
    band = hopf_band(vehicle)
    if speed_ms is None:
        speed_ms = band.peak_speed_ms if band is not None else 83.33
    linear = stability_at(vehicle, speed_ms)
    cycle = None
    simulated = float("nan")
    if band is not None and band.contains_ms(speed_ms):
        cycle = limit_cycle(vehicle, speed_ms, duration_s=duration_s, window_s=window_s)
        if cycle.self_excited:
            simulated = cycle.frequency_hz
    return FixedFrequency(speed_ms, float(linear.frequency_hz), simulated, linear.growth_rate, band, cycle)


def frequency_across_band(vehicle: VehicleParameters, n: int = 9) -> pd.DataFrame:
    """Eigenvalue f2 at n speeds spread inside the band (speed-independence check)."""
    band = hopf_band(vehicle)
    if band is None:
        return pd.DataFrame(columns=["speed_kmh", "beta", "eigenvalue_f2_hz"])
    speeds = np.linspace(band.lower_ms, band.upper_ms, n + 2)[1:-1]
    return pd.DataFrame(
        {
            "speed_kmh": [ms_to_kmh(v) for v in speeds],
            "beta": [beta_from_speed(v) for v in speeds],
            "eigenvalue_f2_hz": [stability_at(vehicle, v).frequency_hz for v in speeds],
        }
    )


def _edges_row(vehicle: VehicleParameters) -> tuple[float, float]:
    band = hopf_band(vehicle, search_to_kmh=3000.0)
    return (band.lower_beta, band.upper_beta) if band else (float("nan"), float("nan"))


def critical_curves(
    vehicle: VehicleParameters,
    *,
    wheel_loads_kN: Sequence[float] | None = None,
    damping_ratios: Sequence[float] | None = None,
) -> dict[str, pd.DataFrame]:
    """Band edges against the wheel load P0 (Figure 3a) and the damping ratio xi (Figure 3b).

    ``damping_ratios`` vary cy at fixed ky. Returns {"p0": DataFrame, "xi": DataFrame} with the
    lower and upper edge in beta and km/h (NaN where the model is stable at every speed).
    """
    xi0 = damping_ratio(vehicle)
    loads = np.linspace(40.0, 120.0, 9) if wheel_loads_kN is None else np.asarray(wheel_loads_kN, dtype=float)
    ratios = np.linspace(0.5 * xi0, 1.1 * xi0, 7) if damping_ratios is None else np.asarray(damping_ratios, dtype=float)
    rows = []
    for p0 in loads:
        lo, hi = _edges_row(vehicle.replace(p0=float(p0) * KN))
        rows.append({"wheel_load_kN": float(p0), "lower_beta": lo, "upper_beta": hi})
    p0_table = pd.DataFrame(rows)
    rows = []
    for xi in ratios:
        cy = 2.0 * float(xi) * math.sqrt(vehicle.my * vehicle.ky)
        lo, hi = _edges_row(vehicle.replace(cy=cy))
        rows.append(
            {"damping_ratio": float(xi), "lateral_damping_kNs_per_m": cy / KN, "lower_beta": lo, "upper_beta": hi}
        )
    xi_table = pd.DataFrame(rows)
    for table in (p0_table, xi_table):
        table["lower_kmh"] = table["lower_beta"] * 180.0
        table["upper_kmh"] = table["upper_beta"] * 180.0
    return {"p0": p0_table, "xi": xi_table}


def growth_table(
    vehicle: VehicleParameters, from_kmh: float = 20.0, to_kmh: float = 500.0, n: int = 241
) -> pd.DataFrame:
    """Linear stability on a speed grid: growth rate, f2, and the eigenvalue and Routh-Hurwitz verdicts."""
    rows = []
    for speed_kmh in np.linspace(from_kmh, to_kmh, n):
        result = stability_at(vehicle, kmh_to_ms(float(speed_kmh)))
        rows.append(
            {
                "speed_kmh": float(speed_kmh),
                "beta": result.beta,
                "growth_rate_per_s": result.growth_rate,
                "lateral_frequency_hz": result.frequency_hz,
                "stable_by_eigenvalues": result.stable_by_eigenvalues,
                "stable_by_routh_hurwitz": result.stable_by_routh_hurwitz,
            }
        )
    return pd.DataFrame(rows)


@dataclass(frozen=True)
class LateralSpectrum:
    """Amplitude spectrum of the lateral displacement on a developed response (Figure 4b)."""

    speed_ms: float
    frequency_hz: np.ndarray
    amplitude_m: np.ndarray
    rotation_hz: float  # f1
    fixed_frequency_hz: float  # f2, the dominant line away from f1 and 3 f1

    def line_amplitude_m(self, f: float, width_hz: float = 2.0) -> float:
        band = np.abs(self.frequency_hz - f) <= width_hz
        return float(self.amplitude_m[band].max()) if band.any() else 0.0


def lateral_spectrum(
    vehicle: VehicleParameters, speed_ms: float, *, duration_s: float = 4.0, window_s: float = 2.0
) -> LateralSpectrum:
    """Simulate from a kick and take the spectrum of yw over the last ``window_s`` [s]."""
    from ..model.kinematics import rotation_frequency_hz
    from .timedomain import initial_state, peak_frequency, settling_duration, simulate, spectrum

    duration = max(duration_s, settling_duration(vehicle, speed_ms, duration_s, 20.0) + window_s)
    result = simulate(vehicle, speed_ms, duration, x0=initial_state(vehicle, speed_ms))
    n = int(round(window_s / result.sample_interval))
    y = result.states[-n:, YW]
    freqs, amplitude = spectrum(y, result.sample_interval)
    f1 = rotation_frequency_hz(vehicle, speed_ms)
    f2, _ = peak_frequency(y, result.sample_interval, exclude_hz=(f1, 3 * f1), exclude_width_hz=max(2.0, 0.1 * f1))
    return LateralSpectrum(speed_ms, freqs, amplitude, f1, f2)

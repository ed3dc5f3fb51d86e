"""Time-domain simulation of the coupled model: trajectories, limit cycles, bifurcation sweeps.

The fast path is the compiled fixed-step RK4 kernel (:mod:`wheelmaint.model.kernel`); the
reference path integrates the same right-hand side with ``scipy.integrate.solve_ivp``.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from .._jit import njit
from .._parallel import default_workers, parallel_map  # noqa: F401  (default_workers re-exported)
from ..errors import InputError, ModelError
from ..model.defaults import DEFAULT_KICK_FRACTION
from ..model.equations import contact_state, rhs
from ..model.kernel import KERNELS
from ..model.kinematics import rotation_frequency_hz
from ..model.profile import DEFAULT_PROFILE_POINTS, polygon_profile
from ..model.state import YW, YW_DOT, ZB, ZF, ZW, RunConditions, pack_parameters
from ..parameters import VehicleParameters
from ..units import ms_to_kmh
from .stability import AtSpeed, steady_sliding_equilibrium

if TYPE_CHECKING:
    import pandas as pd
    from scipy.integrate._ivp.ivp import OdeResult


__all__ = [
    "DEFAULT_TIME_STEP_S",
    "DEFAULT_KICK_FRACTION",
    "SimulationResult",
    "LimitCycle",
    "initial_profile",
    "initial_state",
    "simulate",
    "simulate_reference",
    "spectrum",
    "peak_frequency",
    "limit_cycle",
    "bifurcation_sweep",
    "bifurcation_table",
]

#: Default RK4 step [s]: 2e-5 s is 85 steps per period of a 586 Hz mode (omega*dt = 0.074);
#: the kernel's global error at this step is far below 1e-6 of the response (tests/bench).
DEFAULT_TIME_STEP_S = 2e-5


def initial_profile(vehicle: VehicleParameters, n_points: int = DEFAULT_PROFILE_POINTS) -> np.ndarray:
    """The initial polygon of eq. (5) as a radius-deviation profile. [m]"""
    return polygon_profile(int(vehicle.n0), vehicle.a0, vehicle.phi0 + math.pi, n_points)


def initial_state(
    vehicle: VehicleParameters, speed_ms: float, kick_fraction: float = DEFAULT_KICK_FRACTION
) -> np.ndarray:
    """Steady sliding plus a lateral velocity kick of ``kick_fraction`` x the creepage velocity."""
    eq = steady_sliding_equilibrium(vehicle, speed_ms)
    x0 = eq.state.copy()
    x0[YW_DOT] = kick_fraction * eq.vry0
    return x0


@njit
def _contact_series(t, states, p, profile):
    n = t.shape[0]
    out = np.empty((n, 4))
    for i in range(n):
        fz, fx, fy, vrx, vry, sdot = contact_state(t[i], states[i], p, profile)
        out[i, 0] = fz
        out[i, 1] = fx
        out[i, 2] = fy
        out[i, 3] = vry
    return out


@dataclass
class SimulationResult:
    """A simulated trajectory. Times [s]; states in SI (see :data:`~wheelmaint.model.state.STATE_NAMES`)."""

    speed_ms: float
    t: np.ndarray
    states: np.ndarray
    dt: float
    packed: np.ndarray = field(repr=False)
    profile: np.ndarray = field(repr=False)
    min_fz: float = float("nan")
    contact_lost_steps: int = 0

    @property
    def lateral_displacement(self) -> np.ndarray:
        return self.states[:, YW]

    def contact_forces(self) -> dict[str, np.ndarray]:
        """Fz, Fx, Fy [N] and vry [m/s] along the recorded trajectory."""
        series = _contact_series(self.t, self.states, self.packed, self.profile)
        return {"fz": series[:, 0], "fx": series[:, 1], "fy": series[:, 2], "vry": series[:, 3]}

    @property
    def sample_interval(self) -> float:
        return float(self.t[1] - self.t[0])


#: Beyond these the run is not the modelled physics: a wheelset flex mode vibrating laterally by
#: more than 5 mm (100x the CRH3 limit cycle), a vertical excursion of 50 mm, or the wheel off
#: the rail (Fz <= 0) for more than 1 % of the run: the model assumes permanent contact.
MAX_LATERAL_EXCURSION_M = 5e-3
MAX_VERTICAL_EXCURSION_M = 50e-3
MAX_CONTACT_LOSS_FRACTION = 0.01


def check_physical(
    vehicle: VehicleParameters,
    speed_ms: float,
    states: np.ndarray,
    contact_lost_steps: int,
    steps: int,
    what: str = "simulation",
    *,
    equilibrium_state: np.ndarray | None = None,
) -> None:
    """Raise :class:`ModelError` naming the speed and parameter set when a run left the model's validity.

    ``equilibrium_state`` is the steady-sliding state at ``speed_ms`` when the caller has it (a wear run
    checks every 50 revolutions at one speed); default: computed here.
    """
    eq = steady_sliding_equilibrium(vehicle, speed_ms).state if equilibrium_state is None else equilibrium_state

    def label() -> str:  # only for an error: the parameter set's digest costs a hash
        return (
            f"{what} at {ms_to_kmh(speed_ms):.1f} km/h, parameter set '{vehicle.name}' ({vehicle.digest()}; "
            f"ky = {vehicle.ky / 1e6:g} MN/m, cy = {vehicle.cy / 1e3:g} kN s/m, P0 = {vehicle.p0 / 1e3:g} kN)"
        )

    states = np.atleast_2d(states)
    if not np.all(np.isfinite(states)):
        raise ModelError(f"{label()}: the state became NaN/inf")
    lateral = float(np.max(np.abs(states[:, YW] - eq[YW])))
    if lateral > MAX_LATERAL_EXCURSION_M:
        raise ModelError(
            f"{label()}: lateral excursion {lateral * 1e3:.1f} mm exceeds the "
            f"{MAX_LATERAL_EXCURSION_M * 1e3:g} mm the model can represent"
        )
    vertical = float(np.max(np.abs(states[:, [ZB, ZF, ZW]])))
    if vertical > MAX_VERTICAL_EXCURSION_M:
        raise ModelError(
            f"{label()}: vertical excursion {vertical * 1e3:.1f} mm exceeds {MAX_VERTICAL_EXCURSION_M * 1e3:g} mm"
        )
    if steps > 0 and contact_lost_steps > MAX_CONTACT_LOSS_FRACTION * steps:
        raise ModelError(
            f"{label()}: the wheel lost contact with the rail (Fz <= 0) during "
            f"{100.0 * contact_lost_steps / steps:.1f} % of the run; the model assumes permanent contact"
        )


def _check_speed(speed_ms: float) -> None:
    if not (speed_ms > 0 and math.isfinite(speed_ms)):
        raise InputError(f"speed must be a positive number, got {ms_to_kmh(speed_ms):g} km/h")


def simulate(
    vehicle: VehicleParameters,
    speed_ms: float,
    duration_s: float,
    *,
    dt: float = DEFAULT_TIME_STEP_S,
    x0: np.ndarray | None = None,
    profile: np.ndarray | None = None,
    record_stride: int = 5,
    t0: float = 0.0,
    method: str = "rk4",
) -> SimulationResult:
    """Integrate the coupled model with a compiled fixed-step kernel.

    speed_ms [m/s], duration_s [s], dt [s]. ``x0`` defaults to :func:`initial_state`, ``profile``
    to :func:`initial_profile`. States are recorded every ``record_stride`` steps. ``method`` is
    "rk4" (classical Runge-Kutta) or "dop853" (8th-order Dormand-Prince tableau at a fixed step:
    at 1e-4 s it is more accurate than RK4 at 1e-5 s, see bench/kernel.py).
    Raises :class:`ModelError` when the state diverges, naming the speed and parameter set.
    """
    _check_speed(speed_ms)
    p = pack_parameters(vehicle, RunConditions(speed_ms=speed_ms))
    x0 = initial_state(vehicle, speed_ms) if x0 is None else np.asarray(x0, dtype=float)
    profile = initial_profile(vehicle) if profile is None else np.ascontiguousarray(profile, dtype=float)
    n_steps = int(round(duration_s / dt))
    if method not in KERNELS:
        raise InputError(f"integration method must be one of {sorted(KERNELS)}, got {method!r}")
    if isinstance(record_stride, bool) or not (isinstance(record_stride, (int, np.integer)) and record_stride >= 1):
        raise InputError(f"record_stride must be a whole number of steps >= 1, got {record_stride!r}")
    traj, done, min_fz, lost = KERNELS[method](x0, t0, dt, n_steps, p, profile, record_stride, np.zeros(1))
    if done < n_steps:
        raise ModelError(
            f"simulation diverged at t = {t0 + done * dt:.4f} s, {ms_to_kmh(speed_ms):.1f} km/h, parameter set "
            f"'{vehicle.name}' ({vehicle.digest()}); states exceeded physical bounds"
        )
    check_physical(vehicle, speed_ms, traj, int(lost), n_steps)
    t = t0 + dt * record_stride * np.arange(traj.shape[0])
    return SimulationResult(speed_ms, t, traj, dt, p, profile, float(min_fz), int(lost))


def simulate_reference(
    vehicle: VehicleParameters,
    speed_ms: float,
    duration_s: float,
    *,
    method: str = "RK45",
    rtol: float = 1e-6,
    atol: float | np.ndarray | None = None,
    x0: np.ndarray | None = None,
    profile: np.ndarray | None = None,
    t_eval: np.ndarray | None = None,
) -> OdeResult:
    """Reference path: ``scipy.integrate.solve_ivp`` on the pure-Python right-hand side.

    Returns the ``solve_ivp`` result object. The default absolute tolerances scale with the
    magnitude of each state (1e-12 m for displacements, 1e-9 m/s for velocities).
    """
    from scipy.integrate import solve_ivp

    _check_speed(speed_ms)
    p = pack_parameters(vehicle, RunConditions(speed_ms=speed_ms))
    x0 = initial_state(vehicle, speed_ms) if x0 is None else np.asarray(x0, dtype=float)
    profile = initial_profile(vehicle) if profile is None else np.ascontiguousarray(profile, dtype=float)
    if atol is None:
        atol = np.array([1e-12, 1e-9] * 5 + [1e-12])
    return solve_ivp(rhs, (0.0, duration_s), x0, method=method, rtol=rtol, atol=atol, args=(p, profile), t_eval=t_eval)


def spectrum(signal: np.ndarray, sample_interval: float) -> tuple[np.ndarray, np.ndarray]:
    """One-sided amplitude spectrum (Hann window, amplitude-corrected). Returns (f [Hz], |X|)."""
    x = np.asarray(signal, dtype=float) - np.mean(signal)
    window = np.hanning(x.size)
    amplitude = 2.0 * np.abs(np.fft.rfft(x * window)) / window.sum()
    freqs = np.fft.rfftfreq(x.size, sample_interval)
    return freqs, amplitude


def peak_frequency(
    signal: np.ndarray,
    sample_interval: float,
    *,
    exclude_hz: Sequence[float] = (),
    exclude_width_hz: float = 3.0,
    min_hz: float = 1.0,
) -> tuple[float, float]:
    """Frequency [Hz] and amplitude of the largest spectral peak, refined by parabolic
    interpolation of the log amplitude (Hann window); bands around ``exclude_hz`` are skipped."""
    freqs, amplitude = spectrum(signal, sample_interval)
    masked = amplitude.copy()
    masked[freqs < min_hz] = 0.0
    for f in exclude_hz:
        masked[np.abs(freqs - f) < exclude_width_hz] = 0.0
    k = int(np.argmax(masked))
    if 0 < k < amplitude.size - 1 and amplitude[k - 1] > 0 and amplitude[k + 1] > 0:
        a, b, c = np.log(amplitude[k - 1 : k + 2])
        offset = 0.5 * (a - c) / (a - 2 * b + c)
    else:
        offset = 0.0
    df = freqs[1] - freqs[0]
    return float(freqs[k] + offset * df), float(amplitude[k])


@dataclass(frozen=True)
class LimitCycle(AtSpeed):
    """Steady lateral response at one speed, measured on the last ``window_s`` of a simulation."""

    speed_ms: float
    amplitude_m: float  # half peak-to-peak lateral displacement about its mean [m]
    velocity_amplitude_ms: float  # half peak-to-peak lateral velocity [m/s]
    frequency_hz: float  # dominant lateral frequency (f2 when self-excited) [Hz]
    rotation_hz: float  # f1 [Hz]
    amplitude_f1_m: float
    amplitude_3f1_m: float
    amplitude_f2_m: float
    self_excited: bool
    min_fz: float
    duration_s: float = float("nan")  # simulated time used [s]
    settled: bool = True  # False when max_duration_s cut the settling short (near a band edge)


#: A lateral velocity amplitude above this fraction of the steady creepage velocity counts as
#: self-excited vibration; the forced response to 1 um eccentricity is orders of magnitude lower.
SELF_EXCITED_VELOCITY_FRACTION = 0.01


def _amplitude_at(freqs: np.ndarray, amplitude: np.ndarray, f: float, width: float = 2.0) -> float:
    band = np.abs(freqs - f) <= width
    return float(amplitude[band].max()) if band.any() else 0.0


#: Transient e-folds allowed to die out before the limit cycle is measured (see limit_cycle).
SETTLING_E_FOLDS = 8.0


def settling_duration(vehicle: VehicleParameters, speed_ms: float, minimum_s: float, maximum_s: float) -> float:
    """Simulated time for the transient to settle: 8 e-folds of the linear growth or decay rate.

    Near a supercritical Hopf edge the amplitude relaxes at a rate proportional to the linear
    growth rate, which goes to zero at the edge (critical slowing down), so a fixed duration would
    under- or over-state the amplitude there. [s]
    """
    from .stability import stability_at

    rate = abs(stability_at(vehicle, speed_ms).growth_rate)
    needed = SETTLING_E_FOLDS / rate if rate > 0 else maximum_s
    return float(min(max(minimum_s, needed), maximum_s))


def limit_cycle(
    vehicle: VehicleParameters,
    speed_ms: float,
    *,
    duration_s: float = 2.0,
    window_s: float = 0.5,
    dt: float = DEFAULT_TIME_STEP_S,
    kick_fraction: float = DEFAULT_KICK_FRACTION,
    x0: np.ndarray | None = None,
    settle: bool = True,
    max_duration_s: float = 20.0,
) -> LimitCycle:
    """Simulate from a lateral kick and measure the lateral response on the last ``window_s``.

    With ``settle`` (default) the run is extended beyond ``duration_s`` up to ``max_duration_s``
    until the transient has settled (:func:`settling_duration`); the duration used is reported.
    """
    settled = True
    if settle:
        needed = settling_duration(vehicle, speed_ms, duration_s, float("inf"))
        settled = needed <= max_duration_s
        duration_s = min(needed, max_duration_s)
    start = initial_state(vehicle, speed_ms, kick_fraction) if x0 is None else x0
    result = simulate(vehicle, speed_ms, duration_s, dt=dt, x0=start)
    n_window = max(16, int(round(window_s / result.sample_interval)))
    y = result.states[-n_window:, YW]
    y_dot = result.states[-n_window:, YW_DOT]
    f1 = rotation_frequency_hz(vehicle, speed_ms)
    freqs, amp = spectrum(y, result.sample_interval)
    f_peak, _ = peak_frequency(y, result.sample_interval, exclude_hz=(f1, 3 * f1), exclude_width_hz=max(2.0, 0.1 * f1))
    eq = steady_sliding_equilibrium(vehicle, speed_ms)
    velocity_amplitude = 0.5 * float(y_dot.max() - y_dot.min())
    quarter = max(4, y_dot.size // 4)
    trend = float(np.ptp(y_dot[-quarter:]) / max(np.ptp(y_dot[:quarter]), 1e-300))
    # an unsettled run counts as self-excited only while its envelope is not decaying
    sustained = settled or trend > 0.995
    return LimitCycle(
        speed_ms=speed_ms,
        amplitude_m=0.5 * float(y.max() - y.min()),
        velocity_amplitude_ms=velocity_amplitude,
        frequency_hz=f_peak,
        rotation_hz=f1,
        amplitude_f1_m=_amplitude_at(freqs, amp, f1),
        amplitude_3f1_m=_amplitude_at(freqs, amp, 3 * f1),
        amplitude_f2_m=_amplitude_at(freqs, amp, f_peak),
        self_excited=bool(velocity_amplitude > SELF_EXCITED_VELOCITY_FRACTION * abs(eq.vry0) and sustained),
        min_fz=result.min_fz,
        duration_s=duration_s,
        settled=settled,
    )


def _limit_cycle_job(args):
    vehicle, speed_ms, duration_s, window_s, dt, settle, max_duration_s = args
    return limit_cycle(
        vehicle, speed_ms, duration_s=duration_s, window_s=window_s, dt=dt, settle=settle, max_duration_s=max_duration_s
    )


def bifurcation_sweep(
    vehicle: VehicleParameters,
    speeds_ms: Sequence[float],
    *,
    duration_s: float = 2.0,
    window_s: float = 0.5,
    dt: float = DEFAULT_TIME_STEP_S,
    workers: int | None = None,
    progress: Callable[[int, int], None] | None = None,
    settle: bool = True,
    max_duration_s: float = 20.0,
) -> list[LimitCycle]:
    """Limit cycle at each speed (Figure 4a), computed in parallel on ``workers`` processes.

    ``duration_s`` is the minimum simulated time per speed; with ``settle`` it is extended near the
    band edges (see :func:`limit_cycle`). Results come back in the order of ``speeds_ms`` whatever
    the worker count.
    """
    for v in speeds_ms:
        _check_speed(v)
    jobs = [(vehicle, float(v), duration_s, window_s, dt, settle, max_duration_s) for v in speeds_ms]
    return parallel_map(_limit_cycle_job, jobs, workers=workers, progress=progress)


def bifurcation_table(cycles: Sequence[LimitCycle]) -> pd.DataFrame:
    """One row per speed: amplitude [um], dominant frequency [Hz] and the f1, 3 f1, f2 lines."""
    import pandas as pd

    return pd.DataFrame(
        [
            {
                "speed_kmh": c.speed_kmh,
                "beta": c.beta,
                "amplitude_um": c.amplitude_m * 1e6,
                "velocity_amplitude_mm_per_s": c.velocity_amplitude_ms * 1e3,
                "dominant_frequency_hz": c.frequency_hz,
                "rotation_frequency_hz": c.rotation_hz,
                "amplitude_f1_um": c.amplitude_f1_m * 1e6,
                "amplitude_3f1_um": c.amplitude_3f1_m * 1e6,
                "amplitude_f2_um": c.amplitude_f2_m * 1e6,
                "self_excited": c.self_excited,
                "min_contact_force_kN": c.min_fz / 1e3,
                "simulated_s": c.duration_s,
                "settled": c.settled,
            }
            for c in cycles
        ]
    )

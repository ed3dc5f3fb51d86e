"""Revolution-by-revolution wear of the circumferential profile, fed back into the contact.

Each revolution the kernel integrates the coupled model while booking the wear depth per passage
(eqs. 16-19) at the contact angle; at the end of the revolution the booked depth is removed from
the profile, which is eq. (15) with wheelmaint's sign convention (the profile is radius r, wear
lowers it: r(theta) <- r(theta) - dr(theta); the excitation z0 = -r then rises by dr). The mean of
the removed depth is booked as uniform radial wear and taken out of the profile, because a
uniformly smaller wheel only sits lower on its static equilibrium: the profile holds the
out-of-roundness alone.

Wear scale. The depth per passage of eq. (19) is multiplied by
``calibration x acceleration``:

- the *calibration* factor makes the model's mean radial wear equal a measured natural tread
  wear rate (mm of radius per 10,000 km), so that results are in service units; it is computed
  from the model's own mean wear per revolution at the run's first speed;
- the *acceleration* factor lets one simulated revolution stand for ``acceleration`` revolutions
  of service. Results stated per millimetre of radial wear do not depend on it while it is small
  enough (``bench/wear.py`` and the tests show the convergence).

Between revolutions the profile is low-pass filtered above ``filter_max_order`` (a contact patch
~15 mm long cannot resolve wavelengths much shorter than ~30 mm, order ~100 on a 920 mm wheel);
this also removes the grid-scale ripple of the deposit.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
from typing import TYPE_CHECKING

import numpy as np

from .._lazy import lazy_attributes

# the kernels, the profile transform and the time-domain checks (numba) are imported where a run uses
# them: settings are built (a plan from an atlas) without loading numba
from ..errors import InputError, ModelError
from ..laws.names import DEFAULT_WEAR_LAW, WEAR_LAWS
from ..model.defaults import DEFAULT_KICK_FRACTION, DEFAULT_PROFILE_POINTS
from ..model.kinematics import wheel_angular_speed
from ..model.state import RunConditions, pack_parameters
from ..parameters import VehicleParameters
from ..units import ms_to_kmh

if TYPE_CHECKING:
    import pandas as pd

    from ..model.profile import profile_spectrum


#: ``profile_spectrum`` re-exported from model.profile, imported on first use.
__getattr__ = lazy_attributes(__name__, __package__, {"profile_spectrum": "..model.profile"})


__all__ = [
    "WearSettings",
    "Stage",
    "WearResult",
    "run_wear",
    "run_wear_many",
    "spin_up",
    "profile_spectrum",
    "service_wear_per_revolution_m",
    "MAX_REPORTED_ORDER",
]

#: Orders a wear result reports: every order the profile keeps (the profile filter's cut-off, 100).
MAX_REPORTED_ORDER = 100
KM_PER_10K_KM = 1e7  # metres in 10,000 km


@dataclass(frozen=True)
class WearSettings:
    """How a wear run is scaled and resolved.

    acceleration: simulated revolutions stand for this many service revolutions [-].
    wear_rate_mm_per_10k_km: natural tread wear (radius) the wear coefficient is calibrated to;
        None keeps eq. (19) unscaled [mm/10,000 km].
    wear_law: "paper" (eq. 19 as printed, the default) or "energy" (friction power over the rolled area),
        see :mod:`wheelmaint.laws.wear`.
    profile_points: grid points around the wheel (720: 18 points per wave at order 40, 7 at order 100).
    filter_max_order: orders above this are removed from the profile every revolution.
    time_step_s: target step of the integration method; the actual step divides a revolution exactly [s].
    spinup_s: simulated time without wear before the first stage (None: let the transient settle) [s].
    kick_fraction: initial lateral velocity kick / creepage velocity [-].
    method: integration kernel of the spin-up and the wear runs, "rk4" or "dop853" (books the wear
        through each step, accurate at a 10x larger step, see :mod:`wheelmaint.model.kernel`).
    longitudinal: integrate the longitudinal wheelset mode in the wear runs (True, the default), or hold
        it (False: :class:`~wheelmaint.model.state.RunConditions`). Nothing the wear run books or
        returns but the held xw and its rate depends on it, bit for bit; the spin-up always integrates it.
    """

    acceleration: float = 1.0e4
    wear_rate_mm_per_10k_km: float | None = 0.05
    wear_law: str = DEFAULT_WEAR_LAW
    profile_points: int = DEFAULT_PROFILE_POINTS
    filter_max_order: int = 100
    time_step_s: float = 4e-4
    spinup_s: float | None = None
    kick_fraction: float = DEFAULT_KICK_FRACTION
    method: str = "dop853"
    longitudinal: bool = True

    def check(self) -> None:
        if not (self.acceleration > 0 and math.isfinite(self.acceleration)):
            raise InputError(f"wear acceleration factor must be > 0, got {self.acceleration}")
        if self.wear_rate_mm_per_10k_km is not None and not (self.wear_rate_mm_per_10k_km > 0):
            raise InputError(f"natural wear rate must be > 0 mm/10,000 km, got {self.wear_rate_mm_per_10k_km}")
        if self.wear_law not in WEAR_LAWS:
            raise InputError(f"wear law must be one of {', '.join(WEAR_LAWS)}, got {self.wear_law!r}")
        if self.profile_points < 2 * MAX_REPORTED_ORDER + 2:
            raise InputError(f"profile resolution must be at least {2 * MAX_REPORTED_ORDER + 2} points")
        _kernel(self)


@dataclass(frozen=True)
class Stage:
    """Running at one speed for a number of wheel revolutions."""

    speed_ms: float
    revolutions: int

    @property
    def speed_kmh(self) -> float:
        return ms_to_kmh(self.speed_ms)


@dataclass
class WearResult:
    """The outcome of a wear run.

    ``spectra[k, m]`` is the complex Fourier coefficient of order m (0..100) of the out-of-roundness
    after k revolutions (k = 0 is the initial profile), as peak amplitude: r = sum |c_m| cos(m theta + arg c_m).
    ``mean_wear_m[k]`` is the uniform radial wear after k revolutions (simulated, scaled) [m].
    """

    vehicle: VehicleParameters
    stages: list[Stage]
    settings: WearSettings
    initial_profile: np.ndarray
    profile: np.ndarray
    stage_profiles: list[np.ndarray]
    spectra: np.ndarray
    mean_wear_m: np.ndarray
    stage_of_revolution: np.ndarray
    calibration_factor: float
    wear_scale: float
    state: np.ndarray = field(repr=False)
    min_fz: float = float("nan")

    @property
    def revolutions(self) -> int:
        return int(self.spectra.shape[0] - 1)

    @property
    def amplitudes_m(self) -> np.ndarray:
        """|c_m| per revolution and order [m] (rows: revolutions 0..N, columns: orders 0..100)."""
        return np.abs(self.spectra)

    def to_frame(self) -> pd.DataFrame:
        """The run as a table, one row per revolution and order: ``revolution`` (0: the initial
        profile), ``stage`` (index into :attr:`stages`), ``speed_kmh``, ``mean_wear_um`` (uniform
        radial wear so far), ``order`` (1..100), ``amplitude_um`` and ``phase_rad`` of the order's
        coefficient (``spectra``).

        Returns
        -------
        pandas.DataFrame
            ``(revolutions + 1) x 100`` rows, revolution-major.
        """
        import pandas as pd

        revolutions = np.arange(self.spectra.shape[0])
        stage = np.concatenate(([0], self.stage_of_revolution)).astype(int)
        speeds = np.array([s.speed_kmh for s in self.stages])[stage]
        orders = np.arange(1, self.spectra.shape[1])
        coefficients = self.spectra[:, 1:]
        repeat = orders.size
        return pd.DataFrame(
            {
                "revolution": np.repeat(revolutions, repeat),
                "stage": np.repeat(stage, repeat),
                "speed_kmh": np.repeat(speeds, repeat),
                "mean_wear_um": np.repeat(self.mean_wear_m * 1e6, repeat),
                "order": np.tile(orders, revolutions.size),
                "amplitude_um": np.abs(coefficients).ravel() * 1e6,
                "phase_rad": np.angle(coefficients).ravel(),
            }
        )

    def order_amplitudes_m(self, profile: np.ndarray | None = None) -> np.ndarray:
        """Amplitude of orders 1..100 of a profile (default: the final one) [m]."""
        from ..model.profile import profile_spectrum

        return np.abs(profile_spectrum(self.profile if profile is None else profile)[1:])

    def order_ratio_at_stage(self, index: int) -> float:
        """n = f2 / f1 at stage ``index``, with the eigenvalue f2 at its speed (eq. 20). [-]"""
        from ..analysis.stability import stability_at
        from ..model.kinematics import order_ratio

        speed = self.stages[index].speed_ms
        f2 = stability_at(self.vehicle, speed).frequency_hz
        return float(order_ratio(self.vehicle, speed, self.vehicle.diameter, f2))

    @property
    def service_km(self) -> float:
        """Service distance the run stands for: revolutions x acceleration x pi D [km]."""
        return self.revolutions * self.settings.acceleration * math.pi * self.vehicle.diameter / 1e3

    def km_to_reach(self, order: int, amplitude_m: float) -> float:
        """Service km [km] after which order ``order`` first reaches ``amplitude_m`` (NaN if it never does)."""
        reached = np.nonzero(self.amplitudes_m[:, order] >= amplitude_m)[0]
        if reached.size == 0:
            return float("nan")
        return float(reached[0] * self.settings.acceleration * math.pi * self.vehicle.diameter / 1e3)

    @property
    def total_removed_m(self) -> float:
        """Mean radial wear over the run [m]."""
        return float(self.mean_wear_m[-1])


def _low_pass(profile: np.ndarray, max_order: int) -> tuple[np.ndarray, np.ndarray]:
    """The profile without orders above ``max_order`` and without its mean, and its spectrum
    (:func:`profile_spectrum`), from one transform; a 2-D ``profile`` is one profile per row."""
    c = np.fft.rfft(profile)
    c[..., max_order + 1 :] = 0.0
    c[..., 0] = 0.0  # out-of-roundness only; uniform wear is booked separately
    points = profile.shape[-1]
    spectrum = c[..., : MAX_REPORTED_ORDER + 1] / points
    spectrum[..., 1:] *= 2.0
    return np.fft.irfft(c, n=points), spectrum


def service_wear_per_revolution_m(rate_mm_per_10k_km: float, diameter_m: float) -> float:
    """Natural radial wear per wheel revolution for a rate in mm per 10,000 km [m]."""
    revolutions_per_10k_km = KM_PER_10K_KM / (math.pi * diameter_m)
    return rate_mm_per_10k_km * 1e-3 / revolutions_per_10k_km


def _kernel(settings: WearSettings):
    """The compiled kernel of ``settings.method``."""
    from ..model.kernel import KERNELS

    if settings.method not in KERNELS:
        raise InputError(f"integration method must be one of {', '.join(KERNELS)}, got {settings.method!r}")
    return KERNELS[settings.method]


def _steps_per_revolution(vehicle: VehicleParameters, speed_ms: float, dt_target: float) -> tuple[int, float]:
    period = 2.0 * math.pi / wheel_angular_speed(vehicle, speed_ms)
    n = max(8, int(math.ceil(period / dt_target)))
    return n, period / n


def _model_wear_per_revolution(vehicle, speed_ms, x, theta0, profile, settings) -> float:
    """Mean depth per revolution of eq. (19), unscaled, over one revolution from state x [m]."""
    p = pack_parameters(vehicle, RunConditions(speed_ms, wear_scale=1.0, wear_law=settings.wear_law, theta0=theta0))
    n, dt = _steps_per_revolution(vehicle, speed_ms, settings.time_step_s)
    booked = np.zeros(profile.size)
    _kernel(settings)(x, 0.0, dt, n, p, profile, n, booked)
    return float(booked.mean())


def spin_up(vehicle: VehicleParameters, speed_ms: float, profile: np.ndarray, settings: WearSettings) -> np.ndarray:
    """Run the model without wear until the transient has settled, a whole number of revolutions.

    Returns the state [SI] with the contact back at wheel angle theta = 0 of ``profile``.
    """
    from ..analysis.timedomain import check_physical, initial_state, settling_duration

    duration = settings.spinup_s
    if duration is None:
        duration = settling_duration(vehicle, speed_ms, 1.0, 10.0)
    n, dt = _steps_per_revolution(vehicle, speed_ms, settings.time_step_s)
    revolutions = max(1, int(math.ceil(duration / (n * dt))))
    p = pack_parameters(vehicle, RunConditions(speed_ms))
    x0 = initial_state(vehicle, speed_ms, settings.kick_fraction)
    traj, done, _, lost = _kernel(settings)(x0, 0.0, dt, n * revolutions, p, profile, n, np.zeros(1))
    if done < n * revolutions:
        raise ModelError(
            f"spin-up diverged at {ms_to_kmh(speed_ms):.1f} km/h for parameter set '{vehicle.name}' "
            f"({vehicle.digest()})"
        )
    check_physical(vehicle, speed_ms, traj, int(lost), n * revolutions, what="spin-up")
    return traj[-1].copy()


def _check_stages(stages: Sequence[Stage]) -> None:
    """Refuse an empty run, and a stage without a positive speed or a whole revolution."""
    if not stages:
        raise InputError("a wear run needs at least one stage")
    for stage in stages:
        if not (stage.speed_ms > 0 and math.isfinite(stage.speed_ms)):
            raise InputError(f"stage speed must be > 0 km/h, got {ms_to_kmh(stage.speed_ms):g}")
        if stage.revolutions < 1:
            raise InputError(f"stage revolutions must be >= 1, got {stage.revolutions}")


def _start_profile(
    vehicle: VehicleParameters, initial_profile: np.ndarray | None, settings: WearSettings
) -> np.ndarray:
    """The radius deviation a run starts from, without its mean [m]: ``initial_profile`` or the vehicle's
    initial polygon on the settings' grid."""
    if initial_profile is None:
        from ..analysis.timedomain import initial_profile as polygon_of

        profile = polygon_of(vehicle, settings.profile_points)
    else:
        profile = np.array(initial_profile, dtype=float)
        if profile.size != settings.profile_points:
            raise InputError(f"initial profile has {profile.size} points, settings ask for {settings.profile_points}")
    return profile - profile.mean()


def _wear_calibration(
    vehicle: VehicleParameters, speed_ms: float, x: np.ndarray, profile: np.ndarray, settings: WearSettings
) -> float:
    """The factor on eq. (19)'s depth that makes the model wear at the settings' natural wear rate over one
    revolution from state ``x`` at theta = 0 (1 without a rate). [-]"""
    if settings.wear_rate_mm_per_10k_km is None:
        return 1.0
    theta0 = 0.0  # spin-up runs whole revolutions: the contact is back at theta = 0
    model_depth = _model_wear_per_revolution(vehicle, speed_ms, x, theta0, profile, settings)
    if not model_depth > 0:
        raise ModelError("the model wears nothing at this speed; cannot calibrate the wear coefficient")
    return service_wear_per_revolution_m(settings.wear_rate_mm_per_10k_km, vehicle.diameter) / model_depth


def _wear_revolutions(
    vehicle: VehicleParameters,
    stages: Sequence[Stage],
    settings: WearSettings,
    xs: Sequence[np.ndarray],
    profiles: Sequence[np.ndarray],
    calibrations: Sequence[float],
    progress: Callable[[int, int], None] | None,
    run_settings: Sequence[WearSettings] | None = None,
) -> list[WearResult]:
    """Run ``stages`` revolution by revolution from each state ``xs[r]`` and profile ``profiles[r]``, the worn
    and filtered profile fed back into the contact after each revolution (eqs. 5, 15-19), and record each run.

    The runs are independent (run r is what it would be alone, bit for bit); they go side by side so that a
    revolution of all of them is one kernel call and one pair of transforms (the seeded runs of a growth
    point: the loop's own cost per revolution was a third of a run's). ``progress`` counts revolutions.
    ``run_settings`` gives each run its own settings where they differ from ``settings`` in the wear law
    only (the seeded runs of both laws at one point); default ``settings`` for every run.
    """
    from ..analysis.stability import steady_sliding_equilibrium
    from ..model.kernel import METHOD_CODES, integrate_runs
    from ..model.profile import profile_spectrum

    _kernel(settings)  # an unknown method is an InputError here, as for a single run
    method = METHOD_CODES[settings.method]
    runs = len(xs)
    profile = np.array(profiles, dtype=float).reshape(runs, -1)
    start_profiles = profile.copy()
    each = list(run_settings) if run_settings is not None else [settings] * runs
    if any(replace(r, wear_law=settings.wear_law) != settings for r in each):
        raise ValueError("runs side by side may differ in their wear law only")
    wear_scales = [c * settings.acceleration for c in calibrations]
    total = sum(stage.revolutions for stage in stages)
    spectra = np.empty((runs, total + 1, MAX_REPORTED_ORDER + 1), dtype=complex)
    for r in range(runs):
        spectra[r, 0] = profile_spectrum(profile[r])
    mean_wear = np.zeros((runs, total + 1))
    stage_index = np.empty(total, dtype=int)
    stage_profiles: list[list[np.ndarray]] = [[] for _ in range(runs)]
    booked = np.zeros(profile.shape)
    x = np.array(xs, dtype=float).reshape(runs, -1)
    x_end = np.empty_like(x)
    done = np.zeros(runs, dtype=np.int64)
    fz_min = np.zeros(runs)
    lost = np.zeros(runs, dtype=np.int64)
    min_fz = np.full(runs, np.inf)
    lost_steps = np.zeros(runs, dtype=np.int64)
    k = 0
    for s_index, stage in enumerate(stages):
        packed = _packed_runs(vehicle, stage, wear_scales, each)
        n, dt = _steps_per_revolution(vehicle, stage.speed_ms, settings.time_step_s)
        equilibrium = steady_sliding_equilibrium(vehicle, stage.speed_ms).state  # for the checks, once a stage
        for _ in range(stage.revolutions):
            booked[:] = 0.0
            integrate_runs(x, x_end, dt, n, packed, profile, booked, method, done, fz_min, lost)
            lost_steps += lost
            _check_revolution(vehicle, stage, k + 1, n, (x, x_end), (done, lost, lost_steps), wear_scales, equilibrium)
            np.minimum(min_fz, fz_min, out=min_fz)
            x, x_end = x_end, x
            mean_depth = np.add.reduce(booked, axis=1) / booked.shape[1]  # booked.mean(axis=1), bit for bit
            profile, spectra[:, k + 1] = _low_pass(profile - booked, settings.filter_max_order)
            k += 1
            mean_wear[:, k] = mean_wear[:, k - 1] + mean_depth
            stage_index[k - 1] = s_index
            if progress:
                progress(k, total)
        for r in range(runs):
            stage_profiles[r].append(profile[r].copy())
    histories = (spectra, mean_wear, stage_index)
    return _run_results(vehicle, stages, each, (start_profiles, profile, stage_profiles), histories, calibrations,
                        wear_scales, x, min_fz)  # fmt: skip


def _packed_runs(
    vehicle: VehicleParameters, stage: Stage, wear_scales: Sequence[float], each: Sequence[WearSettings]
) -> np.ndarray:
    """The kernel's parameter rows of the side-by-side runs in ``stage``: each its own wear scale and law."""
    return np.array(
        [
            pack_parameters(
                vehicle,
                RunConditions(stage.speed_ms, wear_scale=scale, wear_law=run.wear_law, longitudinal=run.longitudinal),
            )
            for scale, run in zip(wear_scales, each, strict=True)
        ]
    )


def _run_results(
    vehicle: VehicleParameters,
    stages: Sequence[Stage],
    each: Sequence[WearSettings],
    profiles: tuple[np.ndarray, np.ndarray, list[list[np.ndarray]]],
    histories: tuple[np.ndarray, np.ndarray, np.ndarray],
    calibrations: Sequence[float],
    wear_scales: Sequence[float],
    states: np.ndarray,
    min_fz: np.ndarray,
) -> list[WearResult]:
    """One :class:`WearResult` per side-by-side run r: ``profiles`` (start, end, after each stage) and
    ``histories`` (spectra, mean wear, stage of each revolution) indexed by r along their first axis."""
    start, end, after_stage = profiles
    spectra, mean_wear, stage_index = histories
    return [
        WearResult(
            vehicle,
            list(stages),
            each[r],
            start[r],
            end[r].copy(),
            after_stage[r],
            spectra[r],
            mean_wear[r],
            stage_index.copy() if r else stage_index,
            calibrations[r],
            wear_scales[r],
            states[r].copy(),
            float(min_fz[r]),
        )
        for r in range(len(each))
    ]


def _check_revolution(
    vehicle: VehicleParameters,
    stage: Stage,
    revolution: int,
    steps: int,
    states: tuple[np.ndarray, np.ndarray],
    counts: tuple[np.ndarray, np.ndarray, np.ndarray],
    wear_scales: Sequence[float],
    equilibrium: np.ndarray,
) -> None:
    """Refuse a revolution of the side-by-side wear runs that diverged (fewer than ``steps`` steps done),
    and check each run's state for physical sense every 50 revolutions or after a step lost contact.

    ``states``: the runs' states at the revolution's start and end; ``counts``: the steps done, the steps
    that lost contact in this revolution, and those over the whole run, per run."""
    from ..analysis.timedomain import check_physical

    x, x_end = states
    done, lost, lost_steps = counts
    for r in range(len(x)):
        if done[r] < steps:
            raise ModelError(
                f"wear run diverged in revolution {revolution} at {stage.speed_kmh:.1f} km/h "
                f"(parameter set '{vehicle.name}' ({vehicle.digest()}), wear scale {wear_scales[r]:.3g})"
            )
        if revolution % 50 == 0 or lost[r]:
            check_physical(
                vehicle, stage.speed_ms, np.stack((x[r], x_end[r])), int(lost_steps[r]), revolution * steps,
                what="wear run", equilibrium_state=equilibrium,
            )  # fmt: skip


def run_wear(
    vehicle: VehicleParameters,
    stages: Sequence[Stage],
    *,
    initial_profile: np.ndarray | None = None,
    settings: WearSettings = WearSettings(),
    start_state: np.ndarray | None = None,
    progress: Callable[[int, int], None] | None = None,
) -> WearResult:
    """Simulate the wear of the profile through ``stages`` (Figures 9 and 10), revolution by
    revolution with the worn profile fed back into the vertical contact (eqs. 5, 15-19).

    Parameters
    ----------
    vehicle : VehicleParameters
    stages : sequence of Stage
        Speed [m/s] and wheel revolutions of each stage, run in order.
    initial_profile : ndarray, optional
        Radius deviation r(theta) [m] on the settings' grid; default: the vehicle's initial polygon.
    settings : WearSettings
        Wear law, calibration to the natural wear rate, acceleration factor, kernel and filter.
    start_state : ndarray, optional
        A state at theta = 0 of the profile; skips the spin-up.
    progress : callable, optional
        ``progress(done, total)`` per revolution.

    Returns
    -------
    WearResult
        The profile after each stage (``stage_profiles``, radius deviation [m]), the complex
        coefficient of every order 0..100 after every revolution (``spectra`` [m]), the uniform
        radial wear after every revolution (``mean_wear_m`` [m]) and the wear calibration.
    """
    settings.check()
    _check_stages(stages)
    profile = _start_profile(vehicle, initial_profile, settings)

    first = stages[0]
    if start_state is None:
        x = spin_up(vehicle, first.speed_ms, profile, settings)
    else:
        x = np.array(start_state, dtype=float)
    calibration = _wear_calibration(vehicle, first.speed_ms, x, profile, settings)
    return _wear_revolutions(vehicle, stages, settings, [x], [profile], [calibration], progress)[0]


def run_wear_many(
    vehicle: VehicleParameters,
    stages: Sequence[Stage],
    initial_profiles: Sequence[np.ndarray],
    *,
    settings: WearSettings = WearSettings(),
    start_state: np.ndarray | None = None,
    wear_laws: Sequence[str] | None = None,
) -> list[WearResult]:
    """:func:`run_wear` from each of ``initial_profiles``, all from one start state, run side by side.

    Parameters
    ----------
    vehicle : VehicleParameters
    stages : sequence of Stage
        Speed [m/s] and wheel revolutions of each stage, the same for every run.
    initial_profiles : sequence of ndarray
        Each run's radius deviation r(theta) [m] on the settings' grid.
    settings : WearSettings
    start_state : ndarray, optional
        A state at theta = 0 of the profiles, shared by the runs; default: one spin-up on the first
        profile (as :func:`run_wear` spins up on its own; the spin-up wears nothing, so it is the
        same whatever the wear law).
    wear_laws : sequence of str, optional
        Each run's wear law (one per profile); default ``settings.wear_law`` for all. A run of law L
        is the run of ``settings`` with ``wear_law = L``.

    Returns
    -------
    list of WearResult
        One per profile, in order, each equal to what :func:`run_wear` returns for that profile from
        the same start state (the seeded runs of :func:`~wheelmaint.wear.growth.measure_growth`).
    """
    laws = [settings.wear_law] * len(initial_profiles) if wear_laws is None else list(wear_laws)
    if len(laws) != len(initial_profiles):
        raise InputError(f"{len(laws)} wear laws for {len(initial_profiles)} profiles")
    each = [settings if law == settings.wear_law else replace(settings, wear_law=law) for law in laws]
    for run in dict.fromkeys(each):
        run.check()
    _check_stages(stages)
    profiles = [_start_profile(vehicle, profile, settings) for profile in initial_profiles]
    if not profiles:
        return []
    first = stages[0]
    if start_state is None:
        x = spin_up(vehicle, first.speed_ms, profiles[0], settings)
    else:
        x = np.array(start_state, dtype=float)
    calibrations = [
        _wear_calibration(vehicle, first.speed_ms, x, profile, run) for profile, run in zip(profiles, each, strict=True)
    ]
    return _wear_revolutions(vehicle, stages, settings, [x] * len(profiles), profiles, calibrations, None, each)

"""Polygon growth from the limit cycle and its linearisation: no wear runs (issue 26).

:func:`~wheelmaint.wear.growth.measure_growth` wears a seeded wheel for 300-6,000 revolutions and
takes the part of the order-m coefficient that is odd in the seed. That odd part is, to first order
in the seed and in the wear per revolution, a *linear* property of the limit cycle, and this module
computes it from one limit-cycle period (the method is stated in ``docs/model.md``, "Fast growth
from the linearised limit cycle"):

1. **The limit cycle.** With the unbalance switched off (ew = 0: the 1 um eccentricity would make
   the orbit quasi-periodic) and a round wheel the model is autonomous; its self-excited
   oscillation at f2 is a periodic orbit x*(t) of period T. It is found by Newton shooting
   (RK4 with ``steps_per_period`` steps, monodromy matrix M from the variational equations),
   started from the spin-up state of :func:`~wheelmaint.wear.evolution.spin_up`.
2. **The tangent-linear response to a polygon.** A profile perturbation r = Re(c e^{i m theta}),
   theta = omega t, forces the variational equations y' = J(t) y + B(t) dr(t). The response that
   persists is the Floquet steady state y(t) = e^{i Omega t} P(t) with Omega = m omega and P
   T-periodic: y(0) solves (e^{i Omega T} I - M) y(0) = y_p(T), y_p the response over one
   period from rest. The matrix is singular where e^{i Omega T} = 1, i.e. m f1 = k f2: the
   neutral (phase) direction of the limit cycle resonates there, which is the phase pull
   sigma ~ 1/delta of the free oscillation near an integer k n (delta = k n - m). The
   non-resonant response and the resonant phase pull of every family k therefore come out of one
   linear solve, without separating them.
3. **The wear it books.** The linearised depth per passage dd(t) = (dd/dx) y + (dd/dr) dr
   (eqs. 16-19) is booked at theta = omega t; what stays at order m after many revolutions is its
   time average against e^{-i Omega t}, G = <dd e^{-i Omega t}> per unit c (the other products
   land at non-integer orders and average out over the beats). The kernel's deposit onto the
   profile grid (linear-interpolation basis) multiplies order m by sinc^2(pi m / N).
4. **Growth.** Each revolution removes G c from c_m, and the mean depth per passage dbar; so the
   order grows by -Re(G) / dbar e-folds per metre of radial wear and turns by -Im(G) / dbar rad
   per metre, whatever the wear calibration or acceleration (both scale G and dbar alike).

Derivatives of the right-hand side and of the wear depth are central differences (relative step
1e-7 of the state's orbit amplitude; the profile direction at 1e-12 m), so the one right-hand side of
:mod:`wheelmaint.model.equations` is the only statement of the physics.

Where it breaks: within a few thousandths of an integer the seed locks the oscillation's phase
(the response is no longer linear over a beat that long), and the seed-free pattern of the limit
cycle's own wear, which the time-domain measurement subtracts, is not computed here
(``seed_free_um_per_mm`` is NaN). :func:`fast_growth` therefore falls back to the time-domain
measurement for ``|k n - m| < FALLBACK_DETUNING`` (0.005) in families 1 and 2, and for the
coincident points of family 2 for ``|2 n - m| < COINCIDENT_2N_FALLBACK_DETUNING`` (0.01): where
``bench/validate_fastgrowth.py`` shows the linearisation leaving the tolerance (its band table against
the atlas, docs/decisions.md, "Issue 26, round 5"; ``--coincident-band`` against the converged
reference, "Issue 26, round 6: the coincident band"). Family 3 does not lock on the grid (its
growth stays near its far-field value next to the integer) and is linearised everywhere ("round 6").
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..analysis.stability import StabilityResult, stability_at
from ..errors import ModelError
from ..laws.wear import wear_law_code
from ..model.kinematics import order_ratio, wheel_angular_speed
from ..model.profile import DEFAULT_PROFILE_POINTS
from ..model.state import N_STATES, P_OMEGA, P_VRY0, YW_DOT, RunConditions, pack_parameters
from ..parameters import VehicleParameters
from .evolution import WearSettings, spin_up
from .fastgrowth_kernel import _f, _run
from .growth import GrowthPoint, GrowthSettings, _check_family, measure_growth, started_growth_many

__all__ = [
    "FALLBACK_DETUNING",
    "COINCIDENT_2N_FALLBACK_DETUNING",
    "FALLBACK_FAMILIES",
    "FALLBACK_NOTE",
    "ForcedPeriod",
    "forced_period",
    "FastGrowthSettings",
    "LimitCycleOrbit",
    "limit_cycle_orbit",
    "cached_orbit",
    "order_response",
    "fast_growth",
    "fast_growth_many",
]

#: Below this family detuning |k n - m| the fast solver hands a point of families 1 and 2 to the
#: time-domain measurement (phase locking; docs/decisions.md, "Issue 26, round 5" and "round 6").
FALLBACK_DETUNING = 0.005
#: The coincident points of family 2 (order 2N where n is near N) fall back below this |2 n - m|:
#: they sit at the fundamental's own detuning (2 n - m) / 2, inside its locking band. 0.01: from there
#: out the linearisation is within 10 % or 0.3 e-folds/mm of the converged time-domain reference and
#: of its risk class at every sampled point, at 0.0075 not (docs/decisions.md, "Issue 26, round 6:
#: the coincident band"; round 5's 0.015 was chosen against the unconverged atlas).
COINCIDENT_2N_FALLBACK_DETUNING = 0.01
#: The families that fall back below ``FALLBACK_DETUNING``. Family 3 is linearised at every detuning:
#: next to the integer it stays within 1.4 e-folds/mm of the atlas and in its risk class at every
#: grid point of the 24 speeds, where families 1 and 2 do not (docs/decisions.md, "Issue 26, round 6").
FALLBACK_FAMILIES = (1, 2)
#: Where the fast solver's figures are wear runs, as a plan's source note says it.
FALLBACK_NOTE = (
    f"wear runs within {FALLBACK_DETUNING:g} of an integer order of families 1 and 2, "
    f"{COINCIDENT_2N_FALLBACK_DETUNING:g} for family 2's coincident orders"
)


@dataclass(frozen=True)
class FastGrowthSettings:
    """How the linearised growth is computed.

    steps_per_period: RK4 steps per limit-cycle period (orbit, monodromy and forced response);
        80 is within 1e-4 of 320 in the response (``bench/growth_point.py``).
    spinup_s: simulated time from the kick before the shooting starts [s]; Newton needs a state
        near the cycle, not a settled one. If the shooting fails from there, it is retried from
        the fully settled spin-up of :func:`~wheelmaint.wear.evolution.spin_up`.
    newton_tolerance: Newton shooting stops when |x(T) - x(0)| / orbit amplitude is below this;
        1e-6 moves the growth by < 1e-5 e-folds/mm against 1e-10 (200, 300, 370 km/h, both laws,
        families 1-3; ``tests/wear/test_fastgrowth.py``).
    max_newton: at most this many periods with the monodromy (the shooting is a chord Newton:
        one monodromy serves several orbit-only steps); at most four times as many chord steps.
    fallback_detuning: |k n - m| below which the time-domain measurement is used for the families
        of ``fallback_families``.
    coincident_2n_fallback_detuning: the same for the coincident points of family 2 (even orders
        of family 2), whose linearisation leaves the tolerance further out.
    fallback_families: the families that fall back below ``fallback_detuning`` (family 2's even
        orders follow ``coincident_2n_fallback_detuning`` whatever this says).
    """

    steps_per_period: int = 80
    spinup_s: float | None = 0.3
    newton_tolerance: float = 1e-6
    max_newton: int = 10
    fallback_detuning: float = FALLBACK_DETUNING
    coincident_2n_fallback_detuning: float = COINCIDENT_2N_FALLBACK_DETUNING
    fallback_families: tuple[int, ...] = FALLBACK_FAMILIES

    def falls_back(self, family: int, order: int, detuning: float) -> bool:
        """Whether the point (family k, order m, k n - m) goes to the time-domain measurement.

        The detuning is compared at 1e-6, so a grid point at the limit itself (0.005 up to float
        noise) is linearised, as validated.
        """
        limit = self.fallback_detuning if family in self.fallback_families else 0.0
        if family == 2 and order % 2 == 0:
            limit = max(limit, self.coincident_2n_fallback_detuning)
        return round(abs(detuning), 6) < limit


@dataclass(frozen=True)
class LimitCycleOrbit:
    """The periodic orbit of the autonomous model (ew = 0, round wheel) at one speed and diameter.

    period_s [s]; state0 the state at t = 0 [SI]; monodromy the Floquet matrix M [-];
    homogeneous_ddepth d(depth)/dy(0) along the orbit at each of the period's step points
    ((steps + 1) x 11) [m per unit state]; mean_depth_m the mean unscaled depth per passage [m];
    scale the orbit amplitude of each state [SI]; packed the parameter vector it was run with.

    The orbit does not depend on the wheel diameter: with ew = 0 and a round wheel the diameter
    enters the right-hand side only through the creepage velocities omega R (1 - cos psi) and
    omega R sin psi, and omega R = v / cos psi. One orbit serves every diameter at a speed; only
    the polygon's forcing frequency m omega changes (tested).
    """

    vehicle: VehicleParameters
    speed_ms: float
    wear_law: str
    period_s: float
    steps: int
    state0: np.ndarray
    monodromy: np.ndarray
    homogeneous_ddepth: np.ndarray
    mean_depth_m: float
    scale: np.ndarray
    packed: np.ndarray

    @property
    def frequency_hz(self) -> float:
        """Limit-cycle frequency 1 / T [Hz]."""
        return 1.0 / self.period_s

    @property
    def floquet_multipliers(self) -> np.ndarray:
        """Eigenvalues of the monodromy matrix, largest modulus first (one of them is 1)."""
        mu = np.linalg.eigvals(self.monodromy)
        return mu[np.argsort(-np.abs(mu))]


_NO_PROFILE_DIRECTIONS = np.zeros((N_STATES, DEFAULT_PROFILE_POINTS))
_NOT_FORCED = np.zeros(N_STATES, dtype=np.bool_)
_NO_COLUMNS = np.zeros((N_STATES, 0))


def _first_period(traj: np.ndarray, dt: float, guess_s: float) -> tuple[float, np.ndarray]:
    """Period and the state at an upward crossing of the lateral velocity's mean, from a trajectory."""
    v = traj[:, YW_DOT] - traj[:, YW_DOT].mean()
    up = np.flatnonzero((v[:-1] < 0.0) & (v[1:] >= 0.0))
    if up.size < 3:
        raise ModelError("no limit cycle: the lateral oscillation does not cross its mean")
    times = (up + v[up] / (v[up] - v[up + 1])) * dt
    period = float(np.median(np.diff(times)))
    if not 0.5 * guess_s < period < 2.0 * guess_s:
        raise ModelError(f"limit-cycle period {period:.3g} s is far from the eigenvalue's {guess_s:.3g} s")
    i = int(up[-2])
    frac = float(times[-2] / dt - i)
    return period, traj[i] + frac * (traj[i + 1] - traj[i])


def _shoot(x_start, p, zero, guess, settings) -> dict[str, Any] | None:
    """Newton shooting for the periodic orbit from a state near it: the orbit's fields of
    :class:`LimitCycleOrbit` (state0, period_s, monodromy, homogeneous_ddepth, scale, mean_depth_m),
    or None when it does not converge to an oscillation."""
    from ..model.kernel import integrate

    n = settings.steps_per_period
    # a few periods at the orbit's step: the period, a state on a section, each state's amplitude
    dt0 = guess / n
    traj, done, _, _ = integrate(x_start, 0.0, dt0, 6 * n, p, zero, 1, np.zeros(1))
    if done < 6 * n:
        return None
    try:
        period, x0 = _first_period(traj, dt0, guess)
    except ModelError:
        return None
    scale = np.maximum(traj.max(axis=0) - traj.min(axis=0), 1e-12)
    scale = np.maximum(scale, 1e-6 * scale.max())
    eye = np.eye(N_STATES)
    # chord Newton: the monodromy of the first iterate serves the next steps (an orbit-only period
    # each, 1/23 of a period with the 11 tangent columns); it is refreshed when the residual stops
    # falling by half, and computed once more at the converged orbit for the response
    m = eye
    fresh = True
    full_runs = chord_runs = 0
    previous = np.inf
    while True:
        dt = period / n
        if fresh:
            xt, m, depth, ddepth = _run(
                x0, eye, dt, n, p, zero, _NO_PROFILE_DIRECTIONS, _NO_PROFILE_DIRECTIONS, 1.0, _NOT_FORCED, scale
            )
            full_runs += 1
        else:
            xt = _run(x0, _NO_COLUMNS, dt, n, p, zero, _NO_PROFILE_DIRECTIONS[:0], _NO_PROFILE_DIRECTIONS[:0], 1.0,
                      _NOT_FORCED[:0], scale)[0]  # fmt: skip
            chord_runs += 1
        fresh, was_fresh = False, fresh
        residual = (xt - x0) / scale
        if not np.all(np.isfinite(residual)):
            return None
        size = float(np.max(np.abs(residual)))
        if size < settings.newton_tolerance:
            if not was_fresh:
                _, m, depth, ddepth = _run(
                    x0, eye, dt, n, p, zero, _NO_PROFILE_DIRECTIONS, _NO_PROFILE_DIRECTIONS, 1.0, _NOT_FORCED, scale
                )
            # an oscillation, not the steady-sliding fixed point (which any period "closes")
            if _lateral_amplitude(x0, p, zero, period, n) <= 1e-6 * abs(p[P_VRY0]):
                return None
            found = {"state0": x0, "period_s": float(period), "monodromy": m, "homogeneous_ddepth": ddepth}
            return found | {"scale": scale, "mean_depth_m": float(np.mean(depth[:-1]))}  # trapezoid, periodic
        if not was_fresh and size > 0.5 * previous:  # the chord stalls: a fresh monodromy here
            fresh = True
            if full_runs >= settings.max_newton:
                return None
            continue
        if chord_runs > 4 * settings.max_newton:
            return None
        previous = size
        f_end = np.empty(N_STATES)
        _f(period, xt, p, zero, f_end)
        f0 = np.empty(N_STATES)
        _f(0.0, x0, p, zero, f0)
        # scaled unknowns: [M - I, f(x(T))] [dx; dT] = x0 - x(T), phase condition f(x0) . dx = 0
        a = np.zeros((N_STATES + 1, N_STATES + 1))
        a[:N_STATES, :N_STATES] = (m - eye) * scale[None, :] / scale[:, None]
        a[:N_STATES, N_STATES] = f_end / scale * period
        a[N_STATES, :N_STATES] = f0 * scale / np.linalg.norm(f0 * scale)
        try:
            step = np.linalg.solve(a, np.concatenate((-residual, [0.0])))
        except np.linalg.LinAlgError:
            return None
        x0 = x0 + step[:N_STATES] * scale
        period = period * (1.0 + step[N_STATES])
        if not 0.5 * guess < period < 2.0 * guess:
            return None


def _lateral_amplitude(x0, p, zero, period, n) -> float:
    """Peak-to-peak lateral velocity over one period of the orbit from x0 [m/s]."""
    from ..model.kernel import integrate

    traj, _, _, _ = integrate(x0, 0.0, period / n, n, p, zero, 1, np.zeros(1))
    return float(np.ptp(traj[:, YW_DOT]))


def limit_cycle_orbit(
    vehicle: VehicleParameters,
    speed_ms: float,
    diameter_m: float,
    wear_law: str,
    settings: FastGrowthSettings = FastGrowthSettings(),
) -> LimitCycleOrbit:
    """The limit cycle of the round wheel at (v [m/s], D [m]) by Newton shooting, with its monodromy.

    Raises ModelError when there is no self-excited oscillation to linearise about.
    """
    wheel = vehicle.replace(diameter=diameter_m, a0=0.0)
    linear = stability_at(wheel, speed_ms)
    if linear.growth_rate <= 0.0:
        raise ModelError("no self-excited oscillation at this speed: nothing to linearise")
    zero = np.zeros(DEFAULT_PROFILE_POINTS)
    autonomous = wheel.replace(ew=0.0)
    p = pack_parameters(autonomous, RunConditions(speed_ms, wear_scale=1.0, wear_law=wear_law))
    guess = 1.0 / float(linear.frequency_hz)
    found = None
    for spinup_s in dict.fromkeys((settings.spinup_s, None)):  # a short spin-up first, then a settled one
        x_start = spin_up(wheel, speed_ms, zero, WearSettings(spinup_s=spinup_s))
        found = _shoot(x_start, p, zero, guess, settings)
        if found is not None:
            break
    if found is None:
        raise ModelError(f"limit-cycle shooting did not converge at {speed_ms * 3.6:.1f} km/h")
    if not found["mean_depth_m"] > 0.0:
        raise ModelError("the limit cycle wears nothing: no growth to compute")
    return LimitCycleOrbit(
        vehicle=wheel, speed_ms=float(speed_ms), wear_law=wear_law, steps=settings.steps_per_period, packed=p, **found
    )


_ORBITS: dict[tuple, LimitCycleOrbit] = {}
_MAX_ORBITS = 256


def cached_orbit(
    vehicle: VehicleParameters, speed_ms: float, wear_law: str, settings: FastGrowthSettings = FastGrowthSettings()
) -> LimitCycleOrbit:
    """:func:`limit_cycle_orbit` at the vehicle's own diameter, kept in this process per parameter
    set, speed, wear law and settings (the orbit is the same at every diameter, see
    :class:`LimitCycleOrbit`)."""
    key = (vehicle.replace(a0=0.0).digest(), round(float(speed_ms), 9), wear_law, settings)
    orbit = _ORBITS.get(key)
    if orbit is None:
        if len(_ORBITS) >= _MAX_ORBITS:
            _ORBITS.pop(next(iter(_ORBITS)))
        orbit = limit_cycle_orbit(vehicle, speed_ms, vehicle.diameter, wear_law, settings)
        _ORBITS[key] = orbit
    return orbit


#: Profile step of the forcing's central difference [m] (the seed of the time-domain runs is 1 um).
_PROFILE_STEP_M = 1e-12


@dataclass(frozen=True)
class ForcedPeriod:
    """One limit-cycle period of the tangent-linear response to a unit polygon e^{i m theta}.

    particular_end: y_p(T), the response at the period's end from rest at its start [state per m];
    homogeneous_booking: <d(depth)/dy(0) e^{-i Omega t}> over the period, the order-m wear a
    tangent state at the period's start books during it [m per unit state];
    particular_booking: <dd_p e^{-i Omega t}>, the order-m wear the forcing books during the period
    from rest [m/m]; booking the grid deposit's sinc^2(pi m / N) [-]; omega_rad_s the forcing's
    angular frequency Omega = m omega [rad/s].
    """

    order: int
    omega_rad_s: float
    particular_end: np.ndarray
    homogeneous_booking: np.ndarray
    particular_booking: complex
    booking: float


def forced_period(
    orbit: LimitCycleOrbit, order: int, omega_rad_s: float, profile_points: int = DEFAULT_PROFILE_POINTS
) -> ForcedPeriod:
    """The forced tangent-linear equations over one period of ``orbit`` (module docstring, step 2).

    ``omega_rad_s`` is the wheel's angular speed at the point's diameter [rad/s].
    """
    theta = 2.0 * np.pi * np.arange(profile_points) / profile_points
    directions = np.zeros((2, profile_points))
    directions[0] = np.cos(order * theta)
    directions[1] = np.sin(order * theta)
    zero = np.zeros(profile_points)
    n = orbit.steps
    dt = orbit.period_s / n
    packed = orbit.packed.copy()
    packed[P_OMEGA] = omega_rad_s  # the contact's wheel angle theta = omega t at this diameter
    _, y_end, _, dd = _run(
        orbit.state0,
        np.zeros((N_STATES, 2)),
        dt,
        n,
        packed,
        zero,
        directions * _PROFILE_STEP_M,
        -directions * _PROFILE_STEP_M,
        _PROFILE_STEP_M,
        np.ones(2, dtype=np.bool_),
        orbit.scale,
    )
    omega = order * omega_rad_s
    # periodic integrands: the trapezoid rule over the period's n steps is spectral
    turn = np.exp(-1j * omega * dt * np.arange(n))
    return ForcedPeriod(
        order=order,
        omega_rad_s=omega,
        particular_end=y_end[:, 0] + 1j * y_end[:, 1],
        homogeneous_booking=turn @ orbit.homogeneous_ddepth[:-1] / n,
        particular_booking=complex(turn @ (dd[:-1, 0] + 1j * dd[:-1, 1]) / n),
        booking=float(np.sinc(order / profile_points) ** 2),  # np.sinc(x) = sin(pi x) / (pi x)
    )


def order_response(
    orbit: LimitCycleOrbit, order: int, omega_rad_s: float, profile_points: int = DEFAULT_PROFILE_POINTS
) -> complex:
    """G: the order-``order`` wear per passage that a unit polygon Re(e^{i m theta}) books, per
    unit of its coefficient, in the Floquet steady state (module docstring, steps 2-3) [m/m].

    ``omega_rad_s`` is the wheel's angular speed at the point's diameter [rad/s].
    """
    forced = forced_period(orbit, order, omega_rad_s, profile_points)
    turn = np.exp(1j * forced.omega_rad_s * orbit.period_s)
    start = np.linalg.solve(turn * np.eye(N_STATES) - orbit.monodromy, forced.particular_end)
    return complex(forced.homogeneous_booking @ start + forced.particular_booking) * forced.booking


def point_route(
    vehicle: VehicleParameters,
    speed_ms: float,
    diameter_m: float,
    order: int | None,
    family: int,
    settings: FastGrowthSettings = FastGrowthSettings(),
    stability: StabilityResult | None = None,
) -> tuple[str, StabilityResult, float, int]:
    """How :func:`fast_growth` computes a point, the one home of that rule.

    Returns (route, the stability result at (v [m/s], D [m]) with a0 = 0, the order ratio n, the order m):
    route "quiet" (the wheelset does not vibrate there), "unresolved" (m above the profile filter),
    "wear runs" (inside ``settings``' fallback band: the time-domain measurement) or "linear".
    ``order`` None is the integer nearest k n; ``stability`` is computed here unless given.
    """
    wheel = vehicle.replace(diameter=diameter_m, a0=0.0)
    linear = stability_at(wheel, speed_ms) if stability is None else stability
    n = float(order_ratio(wheel, speed_ms, diameter_m, linear.frequency_hz))
    m = int(round(family * n)) if order is None else int(order)
    if linear.growth_rate <= 0.0:
        return "quiet", linear, n, m
    if m > WearSettings().filter_max_order:
        return "unresolved", linear, n, m
    return ("wear runs" if settings.falls_back(family, m, family * n - m) else "linear"), linear, n, m


def fast_growth(
    vehicle: VehicleParameters,
    speed_ms: float,
    diameter_m: float,
    order: int | None = None,
    *,
    family: int = 1,
    wear_law: str | None = None,
    settings: FastGrowthSettings = FastGrowthSettings(),
    growth_settings: GrowthSettings = GrowthSettings(),
    orbit: LimitCycleOrbit | None = None,
    use_cache: bool = True,
    stability: StabilityResult | None = None,
) -> GrowthPoint:
    """Growth of polygon order ``order`` at (v [m/s], D [m]) from the linearised limit cycle.

    Parameters
    ----------
    vehicle : VehicleParameters
    speed_ms, diameter_m : float
        Running speed [m/s] and wheel diameter [m].
    order : int, optional
        Polygon order m; default the integer nearest k n.
    family : int
        Order family k (1, 2, 3).
    wear_law : str, optional
        "paper" or "energy"; default ``growth_settings.wear_law``.
    settings : FastGrowthSettings
    growth_settings : GrowthSettings
        The time-domain settings of the fallback (where ``settings.falls_back``: near the integer).
    orbit : LimitCycleOrbit, optional
        A limit cycle already computed at this speed and law (default: :func:`cached_orbit`).
    use_cache : bool
        Whether a time-domain fallback point may come from (and goes to) the on-disk growth cache.
    stability : StabilityResult, optional
        ``stability_at`` of the vehicle at ``diameter_m`` (a0 = 0) and ``speed_ms`` when the caller
        has it (:func:`fast_growth_many` does); default: computed here.

    Returns
    -------
    GrowthPoint
        As :func:`~wheelmaint.wear.growth.measure_growth` returns it; ``revolutions`` is 0 and
        ``seed_free_um_per_mm`` NaN for a point computed here, a fallback point is the
        time-domain measurement itself.
    """
    _check_family(family)
    law = growth_settings.wear_law if wear_law is None else wear_law
    wear_law_code(law)
    wheel = vehicle.replace(diameter=diameter_m, a0=0.0)
    route, _, n, m = point_route(vehicle, speed_ms, diameter_m, order, family, settings, stability)
    nan = float("nan")
    if route == "quiet":
        return GrowthPoint(speed_ms, diameter_m, m, n, False, nan, nan, 0.0, 0.0, 0, family)
    if route == "unresolved":
        return GrowthPoint(speed_ms, diameter_m, m, n, True, nan, nan, 0.0, 0.0, 0, family, resolved=False)
    if route == "wear runs":
        from dataclasses import replace

        return measure_growth(
            vehicle, speed_ms, diameter_m, m, replace(growth_settings, wear_law=law), family=family, use_cache=use_cache
        )
    if orbit is None:
        orbit = cached_orbit(vehicle, speed_ms, law, settings)
    g = order_response(orbit, m, float(wheel_angular_speed(wheel, speed_ms)))
    per_m = -g / orbit.mean_depth_m  # per metre of radial wear
    return GrowthPoint(speed_ms, diameter_m, m, n, True, per_m.real * 1e-3, per_m.imag * 1e-3, nan, 0.0, 0, family)


def fast_growth_many(
    vehicle: VehicleParameters,
    points: Sequence[tuple],
    settings: GrowthSettings = GrowthSettings(),
    *,
    fast_settings: FastGrowthSettings = FastGrowthSettings(),
    workers: int | None = None,
    progress: Callable[[int, int], None] | None = None,
) -> list[GrowthPoint]:
    """:func:`fast_growth` at many points, as :func:`~wheelmaint.wear.growth.measure_growth_many` takes them.

    Each point is (speed [m/s], diameter [m], order or None[, family]). The linearised points run in
    this process (the points of a speed share one limit cycle); those within the fallback detuning
    go to the time-domain measurement, in parallel on ``workers`` (the longest first) and cached on
    disk. The wear runs start first, and the linearised points are computed while they run. The
    results keep the order of ``points``.
    """
    results: list[GrowthPoint | None] = [None] * len(points)
    fallback: list[int] = []
    linear: list[tuple[int, float, float, int, int, StabilityResult]] = []
    revolutions: dict[int, int] = {}
    for i, point in enumerate(points):
        speed, diameter, order = float(point[0]), float(point[1]), point[2]
        family = int(point[3]) if len(point) > 3 else 1
        _check_family(family)
        route, stability, n, m = point_route(vehicle, speed, diameter, order, family, fast_settings)
        if route == "wear runs":
            fallback.append(i)
            revolutions[i] = settings.revolutions_for(family * n - m)
        else:
            linear.append((i, speed, diameter, m, family, stability))
    # longest runs first, so the workers finish together (the runs differ fourfold in length)
    fallback.sort(key=lambda i: -revolutions[i])
    with started_growth_many(vehicle, [points[i] for i in fallback], settings, workers=workers) as collect:
        for done, (i, speed, diameter, m, family, stability) in enumerate(linear, start=1):  # while the workers run
            results[i] = fast_growth(
                vehicle, speed, diameter, m, family=family, settings=fast_settings, growth_settings=settings,
                stability=stability,
            )  # fmt: skip
            if progress:
                progress(done, len(points))
        step = (lambda k, _n: progress(len(linear) + k, len(points))) if progress else None
        for i, measured_point in zip(fallback, collect(step), strict=True):
            results[i] = measured_point
    return results  # type: ignore[return-value]

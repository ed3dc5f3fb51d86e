"""Steady-sliding equilibrium and linear stability of the coupled model (Section 2.5.2).

The system is linearised about steady sliding (ew = 0, round wheel). Unlike the paper's printed
10x10 Jacobian (eq. 11), the LuGre bristle state s is kept: without it the lateral mode is damped
by cy alone and can never go unstable.

Structure of the 11x11 Jacobian. The vertical subsystem (zb, zf, zw) does not depend on the
longitudinal or lateral states; the longitudinal (xw) and lateral (yw, s) subsystems depend on
the vertical one (through Fz) and on themselves only. The Jacobian is therefore block lower
triangular and its eigenvalues are those of the three diagonal blocks:

- vertical 6x6: a passive spring-damper chain, always stable for positive parameters;
- longitudinal 2x2: ``mw l^2 + (cx + mu_x'(vrx0) P0) l + kx``, stable while mu_x' > -cx/P0,
  which holds at the tiny creepage of steady running;
- lateral 3x3 (yw, yw_dot, s): decides stability. Its characteristic polynomial is

  .. math:: \\lambda^3 + a_1 \\lambda^2 + a_2 \\lambda + a_3, \\quad
     a_1 = \\frac{c_y - \\sigma_1 g_w}{m_y} - g_s, \\quad
     a_2 = \\frac{k_y - c_y g_s - \\sigma_0 g_w}{m_y}, \\quad
     a_3 = -\\frac{g_s k_y}{m_y}

  with :math:`g_s = \\partial\\dot s/\\partial s = -\\sigma_0 |v_{ry}| / (\\mu_y F_z)` and
  :math:`g_w = \\partial\\dot s/\\partial \\dot y_w = -v_{ry} \\mu_y'(v_{ry}) / \\mu_y`. The falling
  Stribeck curve makes g_w > 0, so the bristle damping sigma1 feeds energy into the lateral mode:
  a negative damping sigma1 g_w that beats cy inside the Hopf band. Routh-Hurwitz for the cubic:
  a1 > 0, a3 > 0 and a1 a2 - a3 > 0; a Hopf bifurcation is where a1 a2 - a3 = 0.

  m_y is the lateral modal mass (``lateral_modal_mass_kg``), not the rigid wheelset mass m_w.
  Where the bristle pole is slow (|g_s| much below the lateral frequency) and sigma0 << ky,
  a1 a2 - a3 ~ (ky / my) (cy - sigma1 g_w) / my: the band edges (cy = sigma1 g_w) do not depend on my,
  the growth rate inside the band scales as 1/my.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

# the laws (numba) and scipy.optimize are imported where they are used: a plan from an atlas reads the
# band and f2 from the cache (wheelmaint.atlas.linear) and loads neither
from ..errors import InputError, ModelError
from ..parameters import VehicleParameters
from ..units import SpeedIn, beta_from_speed, kmh_to_ms, ms_to_kmh

__all__ = [
    "AtSpeed",
    "Equilibrium",
    "StabilityResult",
    "HopfBand",
    "steady_sliding_equilibrium",
    "jacobian",
    "longitudinal_mode_damped",
    "lateral_characteristic_coefficients",
    "routh_hurwitz",
    "stability_at",
    "hopf_band",
    "LATERAL_BLOCK",
    "LONGITUDINAL_BLOCK",
    "VERTICAL_BLOCK",
]

VERTICAL_BLOCK = slice(0, 6)
LONGITUDINAL_BLOCK = slice(6, 8)
LATERAL_BLOCK = slice(8, 11)


@dataclass(frozen=True)
class Equilibrium:
    """Steady sliding at a running speed: the state and the friction coefficients there."""

    speed_ms: float
    state: np.ndarray
    mu_x0: float
    mu_y0: float
    vrx0: float
    vry0: float
    fx0: float
    fy0: float


def steady_sliding_equilibrium(vehicle: VehicleParameters, speed_ms: float) -> Equilibrium:
    """Equilibrium of eq. (9) with ew = 0 and a round wheel: dx/dt = 0.

    Vertical states are zero (origin at static equilibrium), Fz = P0, the bristle deflection is
    s0 = sign(vry0) mu_y(vry0) P0 / sigma0 (ds/dt = 0), yw0 = Fy0 / ky and xw0 = Fx0 / kx.
    """
    from ..laws.creep import longitudinal_friction_coefficient
    from ..laws.friction import stribeck_friction_coefficient
    from ..model.state import N_STATES, P_VRX0, P_VRY0, XW, YW, RunConditions, S, pack_parameters

    p = pack_parameters(vehicle, RunConditions(speed_ms=speed_ms))
    vrx0, vry0 = float(p[P_VRX0]), float(p[P_VRY0])
    mu_x0 = float(
        longitudinal_friction_coefficient(vrx0, vehicle.creep_a, vehicle.creep_b, vehicle.creep_c, vehicle.creep_d)
    )
    mu_y0 = float(stribeck_friction_coefficient(vry0, vehicle.mu_s, vehicle.mu_m, vehicle.vs, vehicle.phi))
    fx0 = mu_x0 * vehicle.p0
    fy0 = math.copysign(mu_y0 * vehicle.p0, vry0)
    state = np.zeros(N_STATES)
    state[XW] = fx0 / vehicle.kx
    state[YW] = fy0 / vehicle.ky
    state[S] = fy0 / vehicle.sigma0
    return Equilibrium(speed_ms, state, mu_x0, mu_y0, vrx0, vry0, fx0, fy0)


def _bristle_partials(vehicle: VehicleParameters, eq: Equilibrium) -> tuple[float, float, float]:
    """(d sdot/d s [1/s], d sdot/d yw_dot [-], d sdot/d Fz [m/(s N)]) at the equilibrium."""
    from ..laws.friction import stribeck_friction_slope

    v = eq.vry0
    slope = float(stribeck_friction_slope(v, vehicle.mu_s, vehicle.mu_m, vehicle.vs, vehicle.phi))
    g_s = -vehicle.sigma0 * abs(v) / (eq.mu_y0 * vehicle.p0)
    g_w = -v * slope / eq.mu_y0
    g_fz = v / vehicle.p0
    return g_s, g_w, g_fz


def jacobian(vehicle: VehicleParameters, speed_ms: float) -> np.ndarray:
    """Analytic 11x11 Jacobian of the model at steady sliding (extends eq. 11 by the bristle)."""
    from ..laws.creep import longitudinal_friction_slope
    from ..model.state import N_STATES

    eq = steady_sliding_equilibrium(vehicle, speed_ms)
    mb, mf, mw = vehicle.mb, vehicle.mf, vehicle.mw
    k1, c1, k2, c2, kr, cr = vehicle.k1, vehicle.c1, vehicle.k2, vehicle.c2, vehicle.kr, vehicle.cr
    J = np.zeros((N_STATES, N_STATES))
    J[0, 1] = 1.0
    J[1, 0:4] = [-k2 / mb, -c2 / mb, k2 / mb, c2 / mb]
    J[2, 3] = 1.0
    J[3, 0:6] = [k2 / mf, c2 / mf, -(k1 + k2) / mf, -(c1 + c2) / mf, k1 / mf, c1 / mf]
    J[4, 5] = 1.0
    J[5, 2:6] = [k1 / mw, c1 / mw, -(k1 + kr) / mw, -(c1 + cr) / mw]
    J[6, 7] = 1.0
    mu_x_slope = float(
        longitudinal_friction_slope(eq.vrx0, vehicle.creep_a, vehicle.creep_b, vehicle.creep_c, vehicle.creep_d)
    )
    J[7, 4] = eq.mu_x0 * kr / mw
    J[7, 5] = eq.mu_x0 * cr / mw
    J[7, 6] = -vehicle.kx / mw
    J[7, 7] = -(vehicle.cx + mu_x_slope * vehicle.p0) / mw
    g_s, g_w, g_fz = _bristle_partials(vehicle, eq)
    s0, s1 = vehicle.sigma0, vehicle.sigma1
    J[8, 9] = 1.0
    my = vehicle.my
    J[9, 4] = s1 * g_fz * kr / my
    J[9, 5] = s1 * g_fz * cr / my
    J[9, 8] = -vehicle.ky / my
    J[9, 9] = (s1 * g_w - vehicle.cy) / my
    J[9, 10] = (s0 + s1 * g_s) / my
    J[10, 4] = g_fz * kr
    J[10, 5] = g_fz * cr
    J[10, 9] = g_w
    J[10, 10] = g_s
    return J


def longitudinal_mode_damped(vehicle: VehicleParameters, speed_ms: float) -> bool:
    """Whether the longitudinal wheelset mode is damped at steady sliding: both eigenvalues of the
    Jacobian's longitudinal block (:func:`jacobian`, rows and columns ``xw, xw_dot``) have a negative
    real part, i.e. kx > 0 and cx + P0 mu_x'(vrx0) > 0 (eqs. 1-3).

    The Jacobian is block lower triangular and no other row reads the longitudinal states, so these are
    the mode's own eigenvalues. The growth measurement holds the mode only where this is true
    (:meth:`wheelmaint.wear.growth.GrowthSettings.wear_settings`).
    """
    block = jacobian(vehicle, speed_ms)[LONGITUDINAL_BLOCK, LONGITUDINAL_BLOCK]
    return bool(np.all(np.linalg.eigvals(block).real < 0.0))


def lateral_characteristic_coefficients(vehicle: VehicleParameters, speed_ms: float) -> tuple[float, float, float]:
    """(a1, a2, a3) of the lateral block's monic cubic (module docstring). [1/s, 1/s^2, 1/s^3]"""
    eq = steady_sliding_equilibrium(vehicle, speed_ms)
    g_s, g_w, _ = _bristle_partials(vehicle, eq)
    my = vehicle.my
    a1 = (vehicle.cy - vehicle.sigma1 * g_w) / my - g_s
    a2 = (vehicle.ky - vehicle.cy * g_s - vehicle.sigma0 * g_w) / my
    a3 = -g_s * vehicle.ky / my
    return a1, a2, a3


def routh_hurwitz(coefficients: tuple[float, ...]) -> tuple[bool, np.ndarray]:
    """Routh-Hurwitz test of a monic polynomial ``l^n + a1 l^(n-1) + ... + an``.

    Returns (asymptotically stable, leading principal minors of the Hurwitz matrix). All minors
    > 0 is equivalent to every root having a negative real part (eqs. 13-15).
    """
    a = np.concatenate(([1.0], np.asarray(coefficients, dtype=float)))
    n = a.size - 1
    H = np.zeros((n, n))
    for i in range(n):
        for j in range(n):
            k = 2 * j - i + 1
            if 0 <= k <= n:
                H[i, j] = a[k]
    minors = np.array([np.linalg.det(H[:k, :k]) for k in range(1, n + 1)])
    return bool(np.all(minors > 0.0)), minors


class AtSpeed:
    """What a result at one running speed ``speed_ms`` [m/s] derives from it: the speed in km/h and
    the paper's beta (the results of the analyses share these)."""

    speed_ms: float
    speed_kmh = SpeedIn("speed_ms", ms_to_kmh, "The running speed [km/h].")
    beta = SpeedIn("speed_ms", beta_from_speed, "The speed as the paper's beta [-].")


@dataclass(frozen=True)
class StabilityResult(AtSpeed):
    """Linear stability at one running speed."""

    speed_ms: float
    eigenvalues: np.ndarray
    lateral_eigenvalues: np.ndarray
    lateral_coefficients: tuple[float, float, float]
    hurwitz_minors: np.ndarray
    stable_by_eigenvalues: bool
    stable_by_routh_hurwitz: bool
    growth_rate: float  # largest real part of the lateral mode [1/s]
    frequency_hz: float  # imaginary part of the lateral oscillatory pair / 2 pi [Hz]


def stability_at(vehicle: VehicleParameters, speed_ms: float) -> StabilityResult:
    """Eigenvalues and Routh-Hurwitz verdict of the linearised model at one speed."""
    if not speed_ms > 0:
        raise InputError(f"speed must be > 0, got {ms_to_kmh(speed_ms):g} km/h")
    J = jacobian(vehicle, speed_ms)
    eigenvalues = np.linalg.eigvals(J)
    lateral = np.linalg.eigvals(J[LATERAL_BLOCK, LATERAL_BLOCK])
    coefficients = lateral_characteristic_coefficients(vehicle, speed_ms)
    rh_stable, minors = routh_hurwitz(coefficients)
    oscillatory = lateral[np.abs(lateral.imag) > 0]
    if oscillatory.size:
        pair = oscillatory[np.argmax(oscillatory.real)]
        frequency = abs(pair.imag) / (2.0 * math.pi)
    else:
        frequency = float("nan")
    return StabilityResult(
        speed_ms=speed_ms,
        eigenvalues=eigenvalues,
        lateral_eigenvalues=lateral,
        lateral_coefficients=coefficients,
        hurwitz_minors=minors,
        stable_by_eigenvalues=bool(np.all(eigenvalues.real < 0.0)),
        stable_by_routh_hurwitz=rh_stable,
        growth_rate=float(lateral.real.max()),
        frequency_hz=frequency,
    )


@dataclass(frozen=True)
class HopfBand:
    """The speed interval in which steady sliding is unstable (lateral self-excited vibration)."""

    lower_ms: float
    upper_ms: float
    peak_speed_ms: float
    peak_growth_rate: float  # [1/s]
    frequency_at_peak_hz: float
    lower_kmh = SpeedIn("lower_ms", ms_to_kmh, "The lower edge [km/h].")
    upper_kmh = SpeedIn("upper_ms", ms_to_kmh, "The upper edge [km/h].")
    lower_beta = SpeedIn("lower_ms", beta_from_speed, "The lower edge as the paper's beta [-].")
    upper_beta = SpeedIn("upper_ms", beta_from_speed, "The upper edge as the paper's beta [-].")

    def contains_ms(self, speed_ms: float) -> bool:
        return self.lower_ms < speed_ms < self.upper_ms

    def contains_kmh(self, speed_kmh: float) -> bool:
        return self.contains_ms(kmh_to_ms(speed_kmh))


def _hurwitz_margin(vehicle: VehicleParameters, speed_ms: float) -> float:
    """a1 a2 - a3 scaled to order one; changes sign at the Hopf bifurcation."""
    a1, a2, a3 = lateral_characteristic_coefficients(vehicle, speed_ms)
    return (a1 * a2 - a3) / a3


def hopf_band(
    vehicle: VehicleParameters, *, search_from_kmh: float = 0.1, search_to_kmh: float = 1000.0, n_grid: int = 240
) -> HopfBand | None:
    """The unstable speed interval, edges found by root-finding (brentq) on a1 a2 - a3.

    A grid over ``search_from_kmh``..``search_to_kmh`` (geometric) brackets the sign changes; the
    interval holding the fastest-growing speed is returned, or None when the model is stable at
    every speed of the search range.
    """
    from scipy.optimize import brentq, minimize_scalar

    speeds = np.geomspace(kmh_to_ms(search_from_kmh), kmh_to_ms(search_to_kmh), n_grid)
    margins = np.array([_hurwitz_margin(vehicle, v) for v in speeds])
    unstable = margins < 0.0
    if not unstable.any():
        return None
    growth = np.array(
        [stability_at(vehicle, v).growth_rate if u else -np.inf for v, u in zip(speeds, unstable, strict=True)]
    )
    peak = int(np.argmax(growth))
    lo = peak
    while lo > 0 and unstable[lo - 1]:
        lo -= 1
    hi = peak
    while hi < n_grid - 1 and unstable[hi + 1]:
        hi += 1
    if lo == 0 or hi == n_grid - 1:
        raise ModelError(
            f"the unstable band reaches the edge of the search range {search_from_kmh:g}-{search_to_kmh:g} km/h; "
            "check lateral_damping_kNs_per_m and yaw_angle_deg"
        )
    f = lambda v: _hurwitz_margin(vehicle, v)  # noqa: E731
    lower = brentq(f, speeds[lo - 1], speeds[lo], xtol=1e-9, rtol=1e-12)
    upper = brentq(f, speeds[hi], speeds[hi + 1], xtol=1e-9, rtol=1e-12)
    best = minimize_scalar(
        lambda v: -stability_at(vehicle, v).growth_rate,
        bounds=(lower, upper),
        method="bounded",
        options={"xatol": 1e-6},
    )
    peak_result = stability_at(vehicle, float(best.x))
    return HopfBand(lower, upper, float(best.x), peak_result.growth_rate, peak_result.frequency_hz)

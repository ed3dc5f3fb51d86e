"""Right-hand side of the coupled model: eq. (1) with the contact laws of eqs. (2)-(5).

Physical signs (the state-space form eq. 9 of the paper has lost its minus signs)::

    mb zb'' + c2 (zb' - zf') + k2 (zb - zf) = 0
    mf zf'' + c2 (zf' - zb') + k2 (zf - zb) + c1 (zf' - zw') + k1 (zf - zw) = 0
    mw zw'' + c1 (zw' - zf') + k1 (zw - zf) + (Fz - P0) = mw ew omega^2 cos(omega t)
    mw xw'' + cx xw' + kx xw = mw ew omega^2 sin(omega t) + Fx
    my yw'' + cy yw' + ky yw = Fy          (my: the lateral modal mass)
    s' = vry - sigma0 s |vry| / Fvr

Vertical coordinates point down from static equilibrium, so P0 balances gravity and no m g
term appears. The contact point's wheel angle is theta = theta0 + omega t; the profile excitation is
z0 = -r(theta) (see :mod:`wheelmaint.laws.contact`).

One definition serves both integrators: :func:`rhs_into` is compiled for the kernel, and its
``py_func`` (pure Python) drives ``scipy.integrate.solve_ivp`` in :mod:`wheelmaint.analysis`.
"""

from __future__ import annotations

import math

import numpy as np

from .._jit import njit
from ..laws.contact import vertical_contact_force
from ..laws.creep import longitudinal_friction_coefficient
from ..laws.friction import lugre_bristle_rate, lugre_force, stribeck_friction_coefficient
from .profile import profile_value_and_slope
from .state import (
    P_C1,
    P_C2,
    P_CA,
    P_CB,
    P_CC,
    P_CD,
    P_CR,
    P_CX,
    P_CY,
    P_EW,
    P_FZ_FLOOR,
    P_HOLD_LONGITUDINAL,
    P_K1,
    P_K2,
    P_KR,
    P_KX,
    P_KY,
    P_MB,
    P_MF,
    P_MUM,
    P_MUS,
    P_MW,
    P_MY,
    P_OMEGA,
    P_P0,
    P_PHI,
    P_SIGMA0,
    P_SIGMA1,
    P_THETA0,
    P_VRX0,
    P_VRY0,
    P_VS,
    XW,
    XW_DOT,
    YW,
    YW_DOT,
    ZB,
    ZB_DOT,
    ZF,
    ZF_DOT,
    ZW,
    ZW_DOT,
    S,
)

__all__ = ["contact_state", "rhs_into", "rhs_into_turned", "rhs"]


@njit(inline="always")  # inlined into each right-hand side: 4-11 % of a DOP853 step (issue 26, round 8)
def contact_state(
    t: float, x: np.ndarray, p: np.ndarray, profile: np.ndarray
) -> tuple[float, float, float, float, float, float]:
    """Contact quantities at time t [s] for state x.

    Returns ``(fz, fx, fy, vrx, vry, sdot)``: normal force [N] (eq. 5), longitudinal creep
    force [N] (eq. 2), lateral creep force [N] (eq. 4), creepage velocities [m/s] (eqs. 3, 4)
    and the bristle rate [m/s].
    """
    omega = p[P_OMEGA]
    theta = p[P_THETA0] + omega * t
    r, dr_dtheta = profile_value_and_slope(profile, theta)
    z0 = -r
    z0_dot = -dr_dtheta * omega
    fz = vertical_contact_force(x[ZW], x[ZW_DOT], z0, z0_dot, p[P_P0], p[P_KR], p[P_CR])
    fz_law = fz if fz > p[P_FZ_FLOOR] else p[P_FZ_FLOOR]
    vrx = p[P_VRX0] - x[XW_DOT]
    fx = 0.0  # the longitudinal mode held (RunConditions.longitudinal): nothing else reads Fx
    if p[P_HOLD_LONGITUDINAL] == 0.0:
        fx = longitudinal_friction_coefficient(vrx, p[P_CA], p[P_CB], p[P_CC], p[P_CD]) * fz_law
    vry = p[P_VRY0] - x[YW_DOT]
    fvr = stribeck_friction_coefficient(vry, p[P_MUS], p[P_MUM], p[P_VS], p[P_PHI]) * fz_law
    sdot = lugre_bristle_rate(x[S], vry, fvr, p[P_SIGMA0])
    fy = lugre_force(x[S], sdot, p[P_SIGMA0], p[P_SIGMA1])
    return fz, fx, fy, vrx, vry, sdot


@njit
def rhs_into(t: float, x: np.ndarray, p: np.ndarray, profile: np.ndarray, dx: np.ndarray) -> tuple[float, float, float]:
    """Write dx/dt of the 11-state model into ``dx``.

    Returns ``(fz, fy, vry)`` at (t, x): normal force [N], lateral creep force [N] and lateral
    creepage velocity [m/s], so that the kernel books wear without evaluating the contact again.
    """
    wt = p[P_THETA0] + p[P_OMEGA] * t  # the unbalance turns with the wheel
    return rhs_into_turned(t, x, p, profile, dx, math.cos(wt), math.sin(wt))


@njit(inline="always")
def rhs_into_turned(
    t: float, x: np.ndarray, p: np.ndarray, profile: np.ndarray, dx: np.ndarray, cos_wt: float, sin_wt: float
) -> tuple[float, float, float]:
    """:func:`rhs_into` with the cosine and sine of the wheel angle theta0 + omega t given, for a
    kernel that gets them cheaper (by angle addition within a step). Same returns."""
    fz, fx, fy, vrx, vry, sdot = contact_state(t, x, p, profile)
    omega = p[P_OMEGA]
    unbalance = p[P_MW] * p[P_EW] * omega * omega
    zb, vb, zf, vf, zw, vw = x[ZB], x[ZB_DOT], x[ZF], x[ZF_DOT], x[ZW], x[ZW_DOT]
    secondary = p[P_C2] * (vb - vf) + p[P_K2] * (zb - zf)
    primary = p[P_C1] * (vf - vw) + p[P_K1] * (zf - zw)
    dx[ZB] = vb
    dx[ZB_DOT] = -secondary / p[P_MB]
    dx[ZF] = vf
    dx[ZF_DOT] = (secondary - primary) / p[P_MF]
    dx[ZW] = vw
    dx[ZW_DOT] = (primary - (fz - p[P_P0]) + unbalance * cos_wt) / p[P_MW]
    if p[P_HOLD_LONGITUDINAL] == 0.0:
        dx[XW] = x[XW_DOT]
        dx[XW_DOT] = (unbalance * sin_wt + fx - p[P_CX] * x[XW_DOT] - p[P_KX] * x[XW]) / p[P_MW]
    else:
        dx[XW] = 0.0
        dx[XW_DOT] = 0.0
    dx[YW] = x[YW_DOT]
    dx[YW_DOT] = (fy - p[P_CY] * x[YW_DOT] - p[P_KY] * x[YW]) / p[P_MY]
    dx[S] = sdot
    return fz, fy, vry


def rhs(t: float, x: np.ndarray, p: np.ndarray, profile: np.ndarray) -> np.ndarray:
    """dx/dt as a new array, in pure Python (the ``solve_ivp`` reference path)."""
    dx = np.empty(11)
    getattr(rhs_into, "py_func", rhs_into)(t, x, p, profile, dx)  # plain function under NUMBA_DISABLE_JIT
    return dx

"""State layout of the 11-state model and the packed parameter vector of the compiled code.

States (SI): ``zb, zb_dot, zf, zf_dot, zw, zw_dot`` (vertical, down positive, from static
equilibrium), ``xw, xw_dot`` (longitudinal), ``yw, yw_dot`` (lateral), ``s`` (LuGre bristle
deflection).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..laws.names import DEFAULT_WEAR_LAW, wear_law_code
from ..parameters import VehicleParameters
from .kinematics import wheel_angular_speed

__all__ = [
    "STATE_NAMES",
    "N_STATES",
    "RunConditions",
    "pack_parameters",
    "ZB",
    "ZB_DOT",
    "ZF",
    "ZF_DOT",
    "ZW",
    "ZW_DOT",
    "XW",
    "XW_DOT",
    "YW",
    "YW_DOT",
    "S",
]

STATE_NAMES = ("zb", "zb_dot", "zf", "zf_dot", "zw", "zw_dot", "xw", "xw_dot", "yw", "yw_dot", "s")
N_STATES = 11
(ZB, ZB_DOT, ZF, ZF_DOT, ZW, ZW_DOT, XW, XW_DOT, YW, YW_DOT, S) = range(N_STATES)

# Packed parameter vector indices (read by the compiled right-hand side).
(
    P_MB,
    P_MF,
    P_MW,
    P_K2,
    P_C2,
    P_K1,
    P_C1,
    P_KR,
    P_CR,
    P_P0,
    P_EW,
    P_KX,
    P_CX,
    P_KY,
    P_CY,
    P_SIGMA0,
    P_SIGMA1,
    P_VS,
    P_PHI,
    P_MUM,
    P_MUS,
    P_CA,
    P_CB,
    P_CC,
    P_CD,
    P_OMEGA,
    P_SPEED,
    P_VRX0,
    P_VRY0,
    P_FZ_FLOOR,
    P_RHO,
    P_BW,
    P_KW_MILD,
    P_KW_SEVERE,
    P_WW_THRESHOLD,
    P_WEAR_LAW,
    P_WEAR_SCALE,
    P_THETA0,
    P_MY,
    P_HOLD_LONGITUDINAL,
) = range(40)
N_PACKED = 40

#: Floor of the normal force used in the LuGre law, as a fraction of P0: guards F_vr against
#: division by zero at loss of contact (model-spec); the friction force is still mu*Fz -> small.
FZ_FLOOR_FRACTION = 1e-3


@dataclass(frozen=True)
class RunConditions:
    """What a single simulation or stability evaluation runs at.

    speed_ms: running speed v [m/s]; the wheel turns at omega = v / (R cos psi).
    wear_scale: multiplier of the wear depth per passage (0 = no wear bookkeeping) [-].
    wear_law: "paper" (eq. 19 as printed, the default) or "energy", see :mod:`wheelmaint.laws.wear`.
    theta0: wheel angle of the contact point at t = 0 [rad]; theta = theta0 + omega t.
    longitudinal: True (the default) integrates the longitudinal wheelset mode (row 4 of eq. 1 with the
        creep law of eqs. 2-3). False holds xw and its rate where they start and skips the creep law:
        the mode is driven by the normal force and the unbalance but drives nothing, since no other
        equation, the lateral creep force nor either wear law reads xw or Fx. Every other state is then
        the same bit for bit (DOP853 and RK4 combine stages component by component); the growth
        measurement's seeded wear runs use it (:meth:`wheelmaint.wear.growth.GrowthSettings.wear_settings`).
    """

    speed_ms: float
    wear_scale: float = 0.0
    wear_law: str = DEFAULT_WEAR_LAW
    theta0: float = 0.0
    longitudinal: bool = True


def pack_parameters(vehicle: VehicleParameters, run: RunConditions) -> np.ndarray:
    """The float64 vector the compiled right-hand side reads (indices ``P_*`` above)."""
    omega = wheel_angular_speed(vehicle, run.speed_ms)
    rolling = omega * vehicle.radius
    p = np.zeros(N_PACKED)
    p[P_MB], p[P_MF], p[P_MW] = vehicle.mb, vehicle.mf, vehicle.mw
    p[P_K2], p[P_C2], p[P_K1], p[P_C1] = vehicle.k2, vehicle.c2, vehicle.k1, vehicle.c1
    p[P_KR], p[P_CR], p[P_P0], p[P_EW] = vehicle.kr, vehicle.cr, vehicle.p0, vehicle.ew
    p[P_KX], p[P_CX], p[P_KY], p[P_CY] = vehicle.kx, vehicle.cx, vehicle.ky, vehicle.cy
    p[P_SIGMA0], p[P_SIGMA1], p[P_VS], p[P_PHI] = vehicle.sigma0, vehicle.sigma1, vehicle.vs, vehicle.phi
    p[P_MUM], p[P_MUS] = vehicle.mu_m, vehicle.mu_s
    p[P_CA], p[P_CB], p[P_CC], p[P_CD] = vehicle.creep_a, vehicle.creep_b, vehicle.creep_c, vehicle.creep_d
    p[P_OMEGA], p[P_SPEED] = omega, run.speed_ms
    p[P_VRX0] = rolling * (1.0 - math.cos(vehicle.psi))
    p[P_VRY0] = rolling * math.sin(vehicle.psi)
    p[P_FZ_FLOOR] = FZ_FLOOR_FRACTION * vehicle.p0
    p[P_RHO], p[P_BW] = vehicle.rho, vehicle.bw
    p[P_KW_MILD], p[P_KW_SEVERE], p[P_WW_THRESHOLD] = vehicle.kw_mild, vehicle.kw_severe, vehicle.ww_threshold
    p[P_WEAR_LAW] = wear_law_code(run.wear_law)
    p[P_WEAR_SCALE] = run.wear_scale
    p[P_THETA0] = run.theta0
    p[P_MY] = vehicle.my
    p[P_HOLD_LONGITUDINAL] = 0.0 if run.longitudinal else 1.0  # zero, as in a zero-filled row: integrated
    return p

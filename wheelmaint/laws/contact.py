"""Vertical wheel-rail force, eq. (5) of Dong & Cao (2024).

.. math:: F_z = P_0 + c_R (\\dot z_w - \\dot z_0) + k_R (z_w - z_0)

Sign convention (used throughout wheelmaint): vertical coordinates point down, toward the rail,
and are measured from static equilibrium, so the static load P0 balances gravity. The wheel's
out-of-roundness is stored as a radius deviation r(theta) (positive = more material). A locally
larger radius presses the wheel into the rail like a downward displacement, so the excitation in
eq. (5) is :math:`z_0 = -r(\\theta)` and worn (smaller) radius lowers the contact force.
"""

from __future__ import annotations

from .._jit import njit

__all__ = ["vertical_contact_force"]


@njit
def vertical_contact_force(
    zw: float, zw_dot: float, z0: float, z0_dot: float, p0: float, kr: float, cr: float
) -> float:
    """Fz of eq. (5). zw, z0 [m]; zw_dot, z0_dot [m/s]; p0 [N]; kr [N/m]; cr [N s/m]. [N]"""
    return p0 + cr * (zw_dot - z0_dot) + kr * (zw - z0)

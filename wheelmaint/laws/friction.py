"""LuGre lateral friction with a Stribeck curve, eq. (4) of Dong & Cao (2024) (sigma2 = 0).

.. math::

    F_y = \\sigma_0 s + \\sigma_1 \\dot s, \\qquad
    \\dot s = v_{ry} - \\frac{\\sigma_0 s}{F_{vr}} |v_{ry}|, \\qquad
    F_{vr} = \\mu_y F_z, \\qquad
    \\mu_y = \\mu_s + (\\mu_m - \\mu_s) e^{-|v_{ry}/v_s|^{\\varphi}}

with the lateral creepage velocity :math:`v_{ry} = \\omega R \\sin\\psi - \\dot y_w`.
Reference: Canudas de Wit et al., IEEE TAC 40 (1995) 419, doi:10.1109/9.376053.
"""

from __future__ import annotations

import math

from .._jit import njit

__all__ = [
    "stribeck_friction_coefficient",
    "stribeck_friction_slope",
    "lugre_bristle_rate",
    "lugre_force",
]


@njit
def stribeck_friction_coefficient(vry: float, mu_s: float, mu_m: float, vs: float, phi: float) -> float:
    """Steady friction coefficient mu_y(vry) of eq. (4). vry, vs [m/s]. [-]"""
    return mu_s + (mu_m - mu_s) * math.exp(-(abs(vry / vs) ** phi))


@njit
def stribeck_friction_slope(vry: float, mu_s: float, mu_m: float, vs: float, phi: float) -> float:
    """d mu_y / d vry for vry > 0 (odd in vry; zero at vry = 0 for phi > 1). [s/m]"""
    x = abs(vry / vs)
    if x == 0.0:
        return 0.0
    slope = -(mu_m - mu_s) * phi / vs * x ** (phi - 1.0) * math.exp(-(x**phi))
    return slope if vry > 0.0 else -slope


@njit
def lugre_bristle_rate(s: float, vry: float, fvr: float, sigma0: float) -> float:
    """Bristle deflection rate ds/dt of eq. (4). s [m], vry [m/s], fvr [N] > 0. [m/s]"""
    return vry - sigma0 * s * abs(vry) / fvr


@njit
def lugre_force(s: float, sdot: float, sigma0: float, sigma1: float) -> float:
    """Lateral creep force Fy = sigma0 s + sigma1 ds/dt of eq. (4) with sigma2 = 0. [N]"""
    return sigma0 * s + sigma1 * sdot

"""Longitudinal creep law, eqs. (2)-(3) of Dong & Cao (2024).

.. math:: F_x = \\mu_x F_z, \\qquad \\mu_x = a e^{-b v_{rx}} - c e^{-d v_{rx}}

with the creepage velocity :math:`v_{rx} = \\omega R (1-\\cos\\psi) - \\dot x_w` (eq. 3).
As printed the law grows without bound for :math:`v_{rx} < 0`; wheelmaint extends it as an odd
function, :math:`\\mu_x(-v) = -\\mu_x(v)`, so that the force always opposes the slip. With the
paper's a = c the law is continuous at zero.
"""

from __future__ import annotations

import math

from .._jit import njit

__all__ = ["longitudinal_friction_coefficient", "longitudinal_friction_slope"]


@njit
def longitudinal_friction_coefficient(vrx: float, a: float, b: float, c: float, d: float) -> float:
    """Friction coefficient mu_x(vrx) of eq. (2), odd extension. vrx [m/s], b and d [s/m]. [-]"""
    speed = abs(vrx)
    mu = a * math.exp(-b * speed) - c * math.exp(-d * speed)
    return mu if vrx >= 0.0 else -mu


@njit
def longitudinal_friction_slope(vrx: float, a: float, b: float, c: float, d: float) -> float:
    """d mu_x / d vrx of the odd-extended law (even in vrx). [s/m]"""
    speed = abs(vrx)
    return -a * b * math.exp(-b * speed) + c * d * math.exp(-d * speed)

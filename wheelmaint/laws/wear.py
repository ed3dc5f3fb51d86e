"""Wear-work model, eqs. (16)-(19) of Dong & Cao (2024).

The mass worn off is proportional to the friction work, :math:`\\Delta m = K_w W_w` (eq. 16), with
two regimes of the wear coefficient (eq. 17): 3e-9 kg/J up to a wear-work density of 4e6 J/m^2,
2e-8 kg/J above. The paper writes Ww in J but compares it with a threshold in J/m^2; wheelmaint
treats Ww as work per unit area of tread per passage of a wheel point through the contact, which
makes the depth :math:`\\Delta r = K_w W_w / \\rho` (eq. 19) a depth *per revolution* (eq. 15).

Two forms of the work density:

- ``printed`` (eq. 19 as printed): sliding distance equal to rolled distance,
  :math:`W_w = |F_y| / b_w`. It wears about 10^3-10^4 times faster than wheels wear in service.
- ``energy`` (default): friction power :math:`F_y v_{ry}` spread over the rolled tread area
  :math:`b_w v\\,dt`, :math:`W_w = |F_y v_{ry}| / (b_w v)`; energy-consistent.
"""

from __future__ import annotations

from .._jit import njit

__all__ = ["wear_work_density", "wear_depth_per_passage", "FORMULATION_ENERGY", "FORMULATION_PRINTED"]

FORMULATION_ENERGY = 0
FORMULATION_PRINTED = 1


@njit
def wear_work_density(fy, vry, speed, bw, formulation):
    """Wear work per unit tread area for one passage through the contact. [J/m^2]

    fy [N], vry [m/s], speed (running speed v) [m/s], bw [m]; ``formulation`` 0 = energy,
    1 = printed.
    """
    if formulation == FORMULATION_PRINTED:
        return abs(fy) / bw
    return abs(fy * vry) / (bw * speed)


@njit
def wear_depth_per_passage(ww, kw_mild, kw_severe, ww_threshold, rho):
    """Radial wear depth Delta r = Kw(Ww) Ww / rho of eqs. (17), (19), never negative. [m]"""
    kw = kw_mild if ww <= ww_threshold else kw_severe
    return kw * abs(ww) / rho

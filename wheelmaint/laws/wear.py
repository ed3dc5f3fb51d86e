"""Wear-work model, eqs. (16)-(19) of Dong & Cao (2024), and the two wear laws wheelmaint offers.

The mass worn off is proportional to the friction work, :math:`\\Delta m = K_w W_w` (eq. 16), with
two regimes of the wear coefficient (eq. 17): 3e-9 kg/J up to a wear-work density of 4e6 J/m^2,
2e-8 kg/J above. The paper writes Ww in J but compares it with a threshold in J/m^2; wheelmaint
treats Ww as work per unit area of tread per passage of a wheel point through the contact, which
makes the depth :math:`\\Delta r = K_w W_w / \\rho` (eq. 19) a depth *per revolution* (eq. 15).

The wear law is a named choice (one word everywhere: ``--wear-law``, ``wear.law`` in the fleet
file, ``wear_law=`` in the API):

- ``paper`` (the default): eq. (19) as printed, :math:`\\Delta r = K_w F_y / (\\rho b_w)`, i.e.
  :math:`W_w = |F_y| / b_w` per passage. The wear follows the lateral creep force, so it carries
  the fixed frequency f2 at first order and order n leads at integer n, as in the paper's
  Figures 9-10 and in field measurements (orders 20-24 at 300 km/h). Calibrated to a measured
  tread wear rate, it is the model this product implements.
- ``energy``: the friction power :math:`F_y v_{ry}` spread over the rolled tread area
  :math:`b_w v\\,dt`, :math:`W_w = |F_y v_{ry}| / (b_w v)`. Energy-consistent, but quadratic in
  the vibration on the falling Stribeck branch: it writes mostly 2 f2, so order 2n leads at
  integer n and the windows shrink to a fraction of a millimetre. Kept as a named alternative
  to show how much an answer depends on the law (``docs/decisions.md``).

Either law is calibrated to the same natural tread wear rate (:mod:`wheelmaint.wear.evolution`),
so only the *shape* of the wear in time differs, not its mean.
"""

from __future__ import annotations

from .._jit import njit
from .names import DEFAULT_WEAR_LAW, WEAR_LAW_ENERGY, WEAR_LAW_PAPER, WEAR_LAWS, wear_law_code

__all__ = [
    "wear_work_density",
    "wear_depth_per_passage",
    "WEAR_LAWS",
    "DEFAULT_WEAR_LAW",
    "WEAR_LAW_PAPER",
    "WEAR_LAW_ENERGY",
    "wear_law_code",
]


@njit
def wear_work_density(fy: float, vry: float, speed: float, bw: float, law: int) -> float:
    """Wear work per unit tread area for one passage through the contact. [J/m^2]

    fy [N], vry [m/s], speed (running speed v) [m/s], bw [m]; ``law`` is :data:`WEAR_LAW_PAPER`
    (eq. 19 as printed, :math:`|F_y| / b_w`) or :data:`WEAR_LAW_ENERGY`
    (:math:`|F_y v_{ry}| / (b_w v)`).
    """
    if law == WEAR_LAW_PAPER:
        return abs(fy) / bw
    return abs(fy * vry) / (bw * speed)


@njit
def wear_depth_per_passage(ww: float, kw_mild: float, kw_severe: float, ww_threshold: float, rho: float) -> float:
    """Radial wear depth Delta r = Kw(Ww) Ww / rho of eqs. (17), (19), never negative. [m]"""
    kw = kw_mild if ww <= ww_threshold else kw_severe
    return kw * abs(ww) / rho

"""Unit conversions at the edges, and the paper's dimensionless speed ratio.

Inside wheelmaint every quantity is SI. Engineering units (km/h, mm, kN, MN/m) appear only in
names that cross an edge, such as ``speed_kmh`` or ``diameter_mm``.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING, Any, TypeVar, overload

if TYPE_CHECKING:
    import numpy as np

__all__ = [
    "KMH",
    "kmh_to_ms",
    "ms_to_kmh",
    "beta_from_speed",
    "speed_from_beta",
    "SpeedIn",
    "BETA_REFERENCE_STRIBECK_SPEED_MS",
]

#: A speed, or an array of speeds (numpy arithmetic passes through)
Speed = TypeVar("Speed", float, "np.ndarray")

KMH = 1.0 / 3.6  # [m/s] per [km/h]

#: Reference velocity in the paper's speed ratio beta = v / (250 vs), Section 4.1, with the
#: paper's vs = 0.2 m/s, so beta = 1 is v = 50 m/s = 180 km/h. Kept fixed even when the model's
#: Stribeck velocity is changed, so that beta stays a pure label of running speed.
BETA_REFERENCE_STRIBECK_SPEED_MS = 0.2


def kmh_to_ms(speed_kmh: Speed) -> Speed:
    """Running speed [km/h] to [m/s]."""
    return speed_kmh * KMH


def ms_to_kmh(speed_ms: Speed) -> Speed:
    """Running speed [m/s] to [km/h]."""
    return speed_ms / KMH


def beta_from_speed(speed_ms: float) -> float:
    """Speed ratio beta = v / (250 vs) of Section 4.1 (v [m/s], vs = 0.2 m/s). [-]"""
    return speed_ms / (250.0 * BETA_REFERENCE_STRIBECK_SPEED_MS)


def speed_from_beta(beta: float) -> float:
    """Inverse of :func:`beta_from_speed`. [m/s]"""
    return beta * 250.0 * BETA_REFERENCE_STRIBECK_SPEED_MS


class SpeedIn:
    """A read-only attribute: a speed attribute [m/s] of the same object read through ``convert``.

    ``lower_kmh = SpeedIn("lower_ms", ms_to_kmh, "The lower edge [km/h].")`` in a class body gives
    ``obj.lower_kmh == ms_to_kmh(obj.lower_ms)``, typed ``float``: one line per derived speed instead of a
    property each.
    """

    def __init__(self, attribute: str, convert: Callable[[float], float], doc: str) -> None:
        self.attribute, self.convert, self.__doc__ = attribute, convert, doc

    @overload
    def __get__(self, obj: None, owner: type | None = None) -> SpeedIn: ...
    @overload
    def __get__(self, obj: object, owner: type | None = None) -> float: ...
    def __get__(self, obj: object | None, owner: type | None = None) -> SpeedIn | float:
        return self if obj is None else self.convert(getattr(obj, self.attribute))

    def __set__(self, obj: object, value: Any) -> None:
        raise AttributeError(f"{self.attribute} read in another unit: read-only")

"""Rolling kinematics: wheel speed, rotation frequency f1 and the order ratio n = f2 / f1 (eq. 20).

The one home of these relations; every other module calls them. The running speed is
v = omega R cos(psi) (Section 2.2), so the rotation frequency is f1 = v / (pi D cos psi) and a
vibration at the fixed frequency f2 meets the wheel n = f2 / f1 times per revolution. The
functions accept numpy arrays for the speed and the diameter.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, TypeAlias, overload

from ..parameters import VehicleParameters

if TYPE_CHECKING:
    import numpy as np

#: A speed, diameter or frequency, or an array of them: these functions broadcast as numpy does (a
#: float for floats, an array where any argument is one; the overlap of the two overloads is that rule).
Real: TypeAlias = "float | np.ndarray"

__all__ = ["wheel_angular_speed", "rotation_frequency_hz", "order_ratio", "diameter_for_order"]


@overload
def wheel_angular_speed(vehicle: VehicleParameters, speed_ms: float, diameter_m: float | None = None) -> float: ...  # type: ignore[overload-overlap]
@overload
def wheel_angular_speed(vehicle: VehicleParameters, speed_ms: Real, diameter_m: Real | None = None) -> np.ndarray: ...
def wheel_angular_speed(vehicle: VehicleParameters, speed_ms: Real, diameter_m: Real | None = None) -> Real:
    """omega = v / (R cos psi) from the running speed v [m/s] (Section 2.2). [rad/s]

    ``diameter_m`` defaults to the vehicle's wheel diameter.
    """
    diameter = vehicle.diameter if diameter_m is None else diameter_m
    return speed_ms / (0.5 * diameter * math.cos(vehicle.psi))


@overload
def rotation_frequency_hz(vehicle: VehicleParameters, speed_ms: float, diameter_m: float | None = None) -> float: ...  # type: ignore[overload-overlap]
@overload
def rotation_frequency_hz(vehicle: VehicleParameters, speed_ms: Real, diameter_m: Real | None = None) -> np.ndarray: ...
def rotation_frequency_hz(vehicle: VehicleParameters, speed_ms: Real, diameter_m: Real | None = None) -> Real:
    """Wheel rotation frequency f1 = v / (pi D cos psi), eq. (20). [Hz]"""
    return wheel_angular_speed(vehicle, speed_ms, diameter_m) / (2.0 * math.pi)


@overload
def order_ratio(vehicle: VehicleParameters, speed_ms: float, diameter_m: float, fixed_frequency_hz: float) -> float: ...  # type: ignore[overload-overlap]
@overload
def order_ratio(
    vehicle: VehicleParameters, speed_ms: Real, diameter_m: Real, fixed_frequency_hz: Real
) -> np.ndarray: ...
def order_ratio(vehicle: VehicleParameters, speed_ms: Real, diameter_m: Real, fixed_frequency_hz: Real) -> Real:
    """n = f2 / f1 = f2 pi D cos(psi) / v, eq. (20): vibration periods per wheel revolution. [-]"""
    return fixed_frequency_hz / rotation_frequency_hz(vehicle, speed_ms, diameter_m)


@overload
def diameter_for_order(  # type: ignore[overload-overlap]
    vehicle: VehicleParameters, speed_ms: float, order: float, fixed_frequency_hz: float
) -> float: ...
@overload
def diameter_for_order(
    vehicle: VehicleParameters, speed_ms: Real, order: Real, fixed_frequency_hz: Real
) -> np.ndarray: ...
def diameter_for_order(vehicle: VehicleParameters, speed_ms: Real, order: Real, fixed_frequency_hz: Real) -> Real:
    """The diameter at which n = ``order`` (inverse of :func:`order_ratio`). [m]"""
    return order * speed_ms / (fixed_frequency_hz * math.pi * math.cos(vehicle.psi))

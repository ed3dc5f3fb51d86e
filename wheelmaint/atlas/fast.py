"""The fast atlas build (``wheelmaint atlas build --method fast``, issue 26).

Each point is computed by :func:`wheelmaint.wear.fastgrowth.fast_growth` from the linearised limit
cycle instead of two seeded wear runs; points closer to the integer than the solver's fallback
detuning are measured in the time domain as before. A worker process keeps the limit cycle of each
speed and wear law it has met, so the points of one speed share one shooting.
"""

from __future__ import annotations

from dataclasses import replace
from typing import TYPE_CHECKING

from ..errors import InputError
from ..parameters import VehicleParameters
from ..units import kmh_to_ms
from ..wear.fastgrowth import fast_growth
from ..wear.growth import GrowthPoint, GrowthSettings

if TYPE_CHECKING:
    from .store import AtlasPoint

__all__ = ["BUILD_METHODS", "DEFAULT_BUILD_METHOD", "check_build_method", "measure_point_fast"]

#: How an atlas's points are computed: two seeded wear runs each, or the linear response.
BUILD_METHODS = ("time-domain", "fast")
DEFAULT_BUILD_METHOD = "time-domain"


def check_build_method(method: str) -> None:
    """InputError unless ``method`` is one of :data:`BUILD_METHODS`."""
    if method not in BUILD_METHODS:
        raise InputError(f"build method must be one of {', '.join(BUILD_METHODS)}, got {method!r}")


def measure_point_fast(vehicle: VehicleParameters, point: AtlasPoint, settings: GrowthSettings) -> GrowthPoint:
    """One atlas point by the linear-response solver (time domain within its fallback detuning)."""
    return fast_growth(
        vehicle,
        kmh_to_ms(point.speed_kmh),
        point.diameter_m,
        point.order,
        family=point.family,
        wear_law=point.wear_law,
        growth_settings=replace(settings, wear_law=point.wear_law),
        use_cache=False,
    )

"""The fast atlas build (``wheelmaint atlas build --method fast``, issue 26).

Each point is computed by :func:`wheelmaint.wear.fastgrowth.fast_growth` from the linearised limit
cycle instead of two seeded wear runs; points closer to the integer than the solver's fallback
detuning are measured in the time domain as before. A worker process keeps the limit cycle of each
speed and wear law it has met, so the points of one speed share one shooting.

Scheduling (:func:`fast_jobs`, issue 26 round 7): the wear-run points go to the workers first, longest
first, one job per grid point with both wear laws' runs side by side; the linearised points follow as
one job per speed and wear law (one limit cycle per job, whichever worker takes it, and one round trip
to the pool instead of one per point), so the two cores finish together rather than one of them ending
on a long wear run.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace
from typing import TYPE_CHECKING

from ..errors import InputError
from ..parameters import VehicleParameters
from ..units import kmh_to_ms
from ..wear.fastgrowth import FastGrowthSettings, fast_growth, point_route
from ..wear.growth import GrowthPoint, GrowthSettings, measure_growth_laws

if TYPE_CHECKING:
    from .store import AtlasPoint

__all__ = [
    "BUILD_METHODS",
    "DEFAULT_BUILD_METHOD",
    "check_build_method",
    "measure_point_fast",
    "measure_points_fast",
    "fast_jobs",
]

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


def measure_points_fast(args: tuple) -> list[tuple[tuple, GrowthPoint]]:
    """Worker job of a fast build (:func:`fast_jobs`): ``(vehicle, points, settings)``, each point as
    :func:`measure_point_fast` computes it, in order; returns ``[(point.key, growth point), ...]``.

    Points that differ only in their wear law and go to the wear runs are measured together
    (:func:`~wheelmaint.wear.growth.measure_growth_laws`: one spin-up, the runs side by side), which
    gives each the figures it gets alone.
    """
    vehicle, points, settings = args
    if len(points) > 1 and _same_point(points) and _falls_back_at(vehicle, points[0]):
        first = points[0]
        measured = measure_growth_laws(
            vehicle, kmh_to_ms(first.speed_kmh), first.diameter_m, first.order, settings,
            [p.wear_law for p in points], family=first.family, use_cache=False,
        )  # fmt: skip
        return [(p.key, g) for p, g in zip(points, measured, strict=True)]
    return [(point.key, measure_point_fast(vehicle, point, settings)) for point in points]


def _same_point(points: Sequence[AtlasPoint]) -> bool:
    """Whether the points are one grid point under different wear laws."""
    where = {(p.speed_kmh, p.family, p.coincident, p.nominal_detuning, p.order, p.diameter_m) for p in points}
    return len(where) == 1 and len({p.wear_law for p in points}) == len(points)


def _falls_back_at(
    vehicle: VehicleParameters, point: AtlasPoint, fast_settings: FastGrowthSettings | None = None
) -> bool:
    """Whether :func:`~wheelmaint.wear.fastgrowth.fast_growth` sends ``point`` to the wear runs
    (:func:`~wheelmaint.wear.fastgrowth.point_route`, at the point's diameter)."""
    fast_settings = FastGrowthSettings() if fast_settings is None else fast_settings
    speed = kmh_to_ms(point.speed_kmh)
    route = point_route(vehicle, speed, point.diameter_m, point.order, point.family, fast_settings)[0]
    return route == "wear runs"


def fast_jobs(
    vehicle: VehicleParameters,
    points: Sequence[AtlasPoint],
    settings: GrowthSettings,
    fast_settings: FastGrowthSettings | None = None,
) -> list[tuple]:
    """The jobs of :func:`measure_points_fast` for ``points``, in the order the pool should take them.

    The points the solver sends to the wear runs (``fast_settings.falls_back`` at their grid detuning;
    default :class:`~wheelmaint.wear.fastgrowth.FastGrowthSettings`) come first, the most revolutions
    first (``settings.revolutions_for``), one job per grid point with its wear laws together; then one
    job per speed and wear law for the linearised points (they share a limit cycle). The order and
    the grouping change no figure: every point is computed as :func:`measure_point_fast` computes it.
    """
    fast_settings = FastGrowthSettings() if fast_settings is None else fast_settings
    timed: dict[tuple, list[AtlasPoint]] = {}
    linear: dict[tuple[float, str], list[AtlasPoint]] = {}
    for point in points:
        if fast_settings.falls_back(point.family, point.order, point.nominal_detuning):
            where = (point.speed_kmh, point.family, point.coincident, point.nominal_detuning, point.order)
            timed.setdefault((*where, point.diameter_m), []).append(point)
        else:
            linear.setdefault((point.speed_kmh, point.wear_law), []).append(point)
    # stable: equal lengths keep the grid's order
    groups = sorted(timed.values(), key=lambda group: -settings.revolutions_for(group[0].nominal_detuning))
    jobs = [(vehicle, group, settings) for group in groups]
    return jobs + [(vehicle, group, settings) for _, group in sorted(linear.items())]

"""The points of an atlas grid: which growth points a build measures, and one measured as a row.

Moved from :mod:`wheelmaint.atlas.store` (issue 24), which still imports every public name.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace

from ..analysis.stability import stability_at
from ..laws.names import WEAR_LAWS
from ..model.kinematics import diameter_for_order, order_ratio
from ..parameters import VehicleParameters
from ..units import kmh_to_ms
from ..wear.curves import DEFAULT_DETUNINGS, reference_orders
from ..wear.growth import FAMILIES, GrowthPoint, measure_growth

#: Reference diameter of an atlas: the order of each curve is the one nearest k n there. For CRH3
#: it is the middle of the 920 -> 830 mm life; another vehicle's default is 45 mm below its new
#: diameter.
_REFERENCE_BELOW_NEW_MM = 45.0


def grid_speeds_kmh(from_kmh: float, to_kmh: float, step_kmh: float) -> list[float]:
    """The grid speeds of a build [km/h]: ``from_kmh`` to ``to_kmh`` inclusive (within half a step) in
    steps of ``step_kmh``, each rounded to 1e-6 km/h so that a rerun finds the same keys.

    Raises
    ------
    InputError
        Unless 0 < ``from_kmh`` <= ``to_kmh`` and ``step_kmh`` > 0 (the ``atlas build`` options).
    """
    import numpy as np

    from ..errors import InputError

    if not (0 < from_kmh <= to_kmh) or not step_kmh > 0:
        raise InputError("need 0 < --from-kmh <= --to-kmh and --step-kmh > 0")
    return [round(float(v), 6) for v in np.arange(from_kmh, to_kmh + 0.5 * step_kmh, step_kmh)]


@dataclass(frozen=True)
class AtlasPoint:
    """One growth point of an atlas grid: where to measure, and its key."""

    speed_kmh: float
    wear_law: str
    family: int
    coincident: bool
    nominal_detuning: float
    order: int
    diameter_m: float
    model_frequency_hz: float

    @property
    def key(self) -> tuple:
        return (_r(self.speed_kmh), self.wear_law, self.family, int(self.coincident), _r(self.nominal_detuning))


def _r(value: float) -> float:
    return round(float(value), 9)


def atlas_points(
    vehicle: VehicleParameters,
    speeds_kmh: Sequence[float],
    wear_laws: Sequence[str] = WEAR_LAWS,
    *,
    families: Sequence[int] = FAMILIES,
    detunings: Sequence[float] = DEFAULT_DETUNINGS,
    reference_diameter_mm: float | None = None,
) -> list[AtlasPoint]:
    """Every point of a grid, in a fixed order (speed, law, family, class, detuning)."""
    reference = _reference_mm(vehicle, reference_diameter_mm) / 1e3
    points = []
    for speed_kmh in speeds_kmh:
        v = kmh_to_ms(speed_kmh)
        f2 = float(stability_at(vehicle.replace(diameter=reference), v).frequency_hz)
        n = float(order_ratio(vehicle, v, reference, f2))
        for law in wear_laws:
            for k in families:
                for m, coincident in reference_orders(k, n):
                    for d in detunings:
                        diameter = float(diameter_for_order(vehicle, v, (m + d) / k, f2))
                        points.append(AtlasPoint(_r(speed_kmh), law, k, coincident, _r(d), m, diameter, f2))
    return points


def _reference_mm(vehicle: VehicleParameters, reference_diameter_mm: float | None) -> float:
    if reference_diameter_mm is not None:
        return float(reference_diameter_mm)
    return vehicle.diameter * 1e3 - _REFERENCE_BELOW_NEW_MM


def _measure_point(args) -> tuple[tuple, GrowthPoint]:
    """Worker job: measure one atlas point by wear runs (module level, picklable). A fast build's points
    go through :mod:`wheelmaint.atlas.fast` instead."""
    vehicle, point, settings = args
    measured = measure_growth(
        vehicle,
        kmh_to_ms(point.speed_kmh),
        point.diameter_m,
        point.order,
        replace(settings, wear_law=point.wear_law),
        family=point.family,
        use_cache=False,
    )
    return point.key, measured


def _row(point: AtlasPoint, measured: GrowthPoint) -> dict:
    return {
        "speed_kmh": point.speed_kmh,
        "wear_law": point.wear_law,
        "family": point.family,
        "coincident": int(point.coincident),
        "nominal_detuning": point.nominal_detuning,
        "detuning": measured.detuning,
        "order": point.order,
        "diameter_mm": point.diameter_m * 1e3,
        "order_ratio": measured.order_ratio,
        "model_frequency_hz": point.model_frequency_hz,
        "in_band": int(measured.self_excited),
        "resolved": int(measured.resolved),
        "efolds_per_mm": measured.efolds_per_mm,
        "phase_rad_per_mm": measured.phase_rad_per_mm,
        "seed_free_um_per_mm": measured.seed_free_um_per_mm,
        "revolutions": measured.revolutions,
        "radial_wear_um": measured.radial_wear_um,
    }

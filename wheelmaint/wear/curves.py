"""Growth curves: a family's polygon growth against its detuning at one speed, measured from the model.

A curve g(delta) [e-folds per mm of radial wear] holds the growth of polygon order m of family k
(order k n, k = 1, 2, 3) against the detuning delta = k n - m, measured with
:func:`~wheelmaint.wear.growth.measure_growth` on a grid of detunings at one order of the family
near mid-life. It is periodic in delta (period 1: the next order takes over) and serves every
order of its class at that speed. For k = 2, 3 there are two classes, measured apart: orders
divisible by k sit where n itself is near an integer, so the order-n resonance acts on them too
(*coincident*, e.g. order 40 at n = 20); the others sit between the integers of n (*between*,
e.g. order 39 at n = 19.5).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np

from ..analysis.stability import stability_at
from ..errors import InputError
from ..laws.names import DEFAULT_WEAR_LAW, WEAR_LAWS
from ..model.kinematics import diameter_for_order, order_ratio
from ..parameters import VehicleParameters
from ..units import ms_to_kmh
from .evolution import WearSettings
from .growth import FAMILIES, GrowthPoint, GrowthSettings, measure_growth_many

__all__ = [
    "DEFAULT_DETUNINGS",
    "DELTA_GRID",
    "DELTA_STEP",
    "GrowthCurve",
    "family_name",
    "growth_curves",
    "group_curves",
    "reference_orders",
]


def family_name(k: int) -> str:
    """The name of order family k: "n", "2n", "3n" (orders near k n, k = f2 / f1 ratio multiple)."""
    return "n" if int(k) == 1 else f"{int(k)}n"


#: Detunings k n - m at which each growth curve is measured: symmetric (which side of the integer
#: grows depends on the speed), dense near the integer where the curve varies fastest, and dense
#: enough at 0.05-0.35 to place the far edge of the paper law's windows (about +0.18 at 300 km/h)
#: within a few tenths of a mm. The exact integer is the singular point of the beat and is not
#: sampled.
DEFAULT_DETUNINGS = (
    -0.35,
    -0.25,
    -0.2,
    -0.15,
    -0.1,
    -0.075,
    -0.05,
    -0.03,
    -0.02,
    -0.015,
    -0.01,
    -0.0075,
    -0.005,
    -0.0025,
    0.0025,
    0.005,
    0.0075,
    0.01,
    0.015,
    0.02,
    0.03,
    0.05,
    0.075,
    0.1,
    0.15,
    0.2,
    0.25,
    0.35,
    0.5,
)
#: Resolution of the periodic detuning grid the speed average is taken on [-].
DELTA_STEP = 1e-4
DELTA_GRID = np.arange(-0.5, 0.5, DELTA_STEP)


@dataclass
class GrowthCurve:
    """Growth g(delta) [e-folds per mm of radial wear] of one order family at one speed.

    speed_ms [m/s]; ``order`` is the order it was measured at; ``family`` k (delta = k n - m);
    ``model_frequency_hz`` the model's f2 there; ``in_band`` whether the speed is inside the Hopf
    band (no vibration, no growth otherwise); ``resolved`` whether the family's orders are below
    the profile filter (order 100); ``detunings`` and ``efolds_per_mm`` the measured points.
    """

    speed_ms: float
    order: int
    model_frequency_hz: float
    in_band: bool
    detunings: np.ndarray
    efolds_per_mm: np.ndarray
    points: list[GrowthPoint] = field(default_factory=list, repr=False)
    family: int = 1
    wear_law: str = DEFAULT_WEAR_LAW
    resolved: bool = True
    source: str = "measured"
    coincident: bool = True

    def serves(self, order: int) -> bool:
        """Whether this curve is the one for polygon ``order`` of its family (its residue class)."""
        return self.family == 1 or ((order % self.family == 0) == self.coincident)

    @property
    def speed_kmh(self) -> float:
        return round(ms_to_kmh(self.speed_ms), 9)  # 300 km/h stays 300, not 299.99999999999994

    @property
    def grows(self) -> bool:
        """Whether the curve can grow a polygon at all (in the band and resolved)."""
        return self.in_band and self.resolved

    def growth(self, detuning: np.ndarray | float) -> np.ndarray:
        """g at any detuning: periodic (period 1) linear interpolation of the measured points."""
        wrapped = (np.asarray(detuning, dtype=float) + 0.5) % 1.0 - 0.5
        x = np.concatenate((self.detunings - 1.0, self.detunings, self.detunings + 1.0))
        y = np.tile(self.efolds_per_mm, 3)
        return np.interp(wrapped, x, y)

    def averaged(self, shifts: np.ndarray, weights: np.ndarray) -> np.ndarray:
        """g averaged over detuning shifts with weights (a speed profile), on :data:`DELTA_GRID`.

        ``g_eff(delta) = sum_j w_j g(delta + s_j)``, evaluated as a circular cross-correlation.
        """
        g = self.growth(DELTA_GRID)
        if shifts.size == 1 and shifts[0] == 0.0:
            return g
        # g_eff(delta) = sum_j w_j g(delta + s_j): a circular cross-correlation on the grid
        kernel = np.zeros(DELTA_GRID.size)
        np.add.at(kernel, np.rint(shifts / DELTA_STEP).astype(int) % DELTA_GRID.size, weights)
        return np.fft.irfft(np.fft.rfft(g) * np.conj(np.fft.rfft(kernel)), n=DELTA_GRID.size)


def reference_orders(k: int, n: float) -> list[tuple[int, bool]]:
    """(order, coincident) of the curves to measure for family k near n: one for k = 1, two above."""
    if k == 1:
        return [(max(1, int(round(n))), True)]
    coincident = k * max(1, int(round(n)))
    between = min(
        (m for m in range(int(k * n) - k, int(k * n) + k + 1) if m % k and m > 0), key=lambda m: abs(m - k * n)
    )
    return [(coincident, True), (between, False)]


def growth_curves(
    vehicle: VehicleParameters,
    speeds_ms: Sequence[float],
    *,
    reference_diameter_m: float = 0.875,
    families: Sequence[int] = FAMILIES,
    detunings: Sequence[float] = DEFAULT_DETUNINGS,
    settings: GrowthSettings = GrowthSettings(),
    workers: int | None = None,
    progress: Callable[[int, int], None] | None = None,
    method: str = "time-domain",
) -> list[GrowthCurve]:
    """Measure g(delta) of each family at each speed (one parallel batch of cached points).

    Returns the curves speed by speed, family by family (for k = 2, 3 the coincident curve, then the
    one between). A curve whose order at the reference diameter is above the profile filter is not
    measured (``resolved = False``). ``method`` "fast" computes the points by the linear-response
    solver (:func:`~wheelmaint.wear.fastgrowth.fast_growth_many`; the time domain near the integer).
    """
    if settings.wear_law not in WEAR_LAWS:
        raise InputError(f"wear law must be one of {', '.join(WEAR_LAWS)}, got {settings.wear_law!r}")
    jobs: list[tuple] = []
    layout: list[tuple] = []
    filter_order = WearSettings().filter_max_order
    for speed in speeds_ms:
        linear = stability_at(vehicle.replace(diameter=reference_diameter_m), speed)
        f2 = linear.frequency_hz
        n = float(order_ratio(vehicle, speed, reference_diameter_m, f2))
        in_band = linear.growth_rate > 0
        for k in families:
            for m, coincident in reference_orders(k, n):
                resolved = m <= filter_order
                layout.append((speed, k, m, coincident, f2, in_band, resolved))
                if in_band and resolved:
                    jobs.extend((speed, diameter_for_order(vehicle, speed, (m + d) / k, f2), m, k) for d in detunings)
    if method == "fast":
        from .fastgrowth import fast_growth_many

        points = fast_growth_many(vehicle, jobs, settings, workers=workers, progress=progress) if jobs else []
    else:
        points = measure_growth_many(vehicle, jobs, settings, workers=workers, progress=progress) if jobs else []
    curves, cursor = [], 0
    for speed, k, m, coincident, f2, in_band, resolved in layout:
        if in_band and resolved:
            chunk = points[cursor : cursor + len(detunings)]
            cursor += len(detunings)
            det = np.array([p.detuning for p in chunk])
            eff = np.array([p.efolds_per_mm for p in chunk])
        else:
            chunk, det, eff = [], np.array(detunings, dtype=float), np.full(len(detunings), np.nan)
        curves.append(
            GrowthCurve(speed, m, f2, in_band, det, eff, chunk, k, settings.wear_law, resolved, "measured", coincident)
        )
    return curves


def group_curves(curves: Sequence[GrowthCurve]) -> list[list[GrowthCurve]]:
    """The curves grouped by speed and family, in their order: one group per FamilyGrowth."""
    groups: dict[tuple[float, int], list[GrowthCurve]] = {}
    for c in curves:
        groups.setdefault((round(c.speed_ms, 9), c.family), []).append(c)
    return list(groups.values())

"""How a planning study obtains its growth curves: :class:`CurveSource`, one argument for the atlas
choice, the worker count and the progress callback that :func:`~wheelmaint.atlas.store.curves_for`
takes, so that the risk map, the windows and the windows study pass them on as one.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import TYPE_CHECKING

from ..atlas.store import CurveSet, GrowthAtlas, curves_for

if TYPE_CHECKING:
    from ..parameters import VehicleParameters
    from ..wear.growth import GrowthSettings

__all__ = ["CurveSource"]


@dataclass(frozen=True)
class CurveSource:
    """Where a study's growth curves come from and how they are computed where no atlas covers them.

    Parameters
    ----------
    atlas : GrowthAtlas, str, Path or None
        As :func:`~wheelmaint.atlas.store.curves_for`: "shipped" (the atlas shipped for the parameter set,
        the default), "fast" (the linear-response solver), an atlas file or object, or None (measure the
        curves from the time-domain model).
    workers : int, optional
        Worker processes for the curves that must be measured (default: all cores).
    progress : callable, optional
        ``progress(done, total)``, called as the measured curves finish.
    """

    atlas: GrowthAtlas | str | Path | None = "shipped"
    workers: int | None = None
    progress: Callable[[int, int], None] | None = None

    def curves(
        self,
        vehicle: VehicleParameters,
        speeds_kmh: Sequence[float],
        *,
        wear_law: str,
        reference_diameter_m: float,
        settings: GrowthSettings | None = None,
    ) -> CurveSet:
        """The growth curves of ``vehicle`` at ``speeds_kmh`` [km/h] under ``wear_law``, measured at
        ``reference_diameter_m`` [m] with ``settings``, from this source
        (:func:`~wheelmaint.atlas.store.curves_for`)."""
        return curves_for(
            vehicle,
            speeds_kmh,
            wear_law=wear_law,
            atlas=self.atlas,
            settings=settings,
            reference_diameter_m=reference_diameter_m,
            workers=self.workers,
            progress=self.progress,
        )

    def for_other_vehicle(self) -> CurveSource:
        """The source for another parameter set compared with the study's: its own shipped atlas (a file or
        atlas object belongs to one parameter set), or measured when this source measures."""
        return self if self.atlas is None else replace(self, atlas="shipped")

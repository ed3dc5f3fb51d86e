"""The f2 fit under the other reading of the lateral modal mass: which reading, and the interval it asks for.

Two readings of the mass of the lateral wheelset mode at f2 are stated (docs/decisions.md, "The lateral modal
mass"): Table 1's 1,627 kg (preset ``crh3``) and the modal 325 kg (``crh3-modal``). Calibrated to the same f2
they differ in the width of every growth curve in detuning, so a campaign grown under one and fitted under the
other comes out some tenths of a Hz off with an interval that excludes the truth. The fit therefore weighs
the campaign under the other reading too (``reading`` in fit.json) and, unless the data exclude it,
widens its interval to cover that reading's (:func:`reading_interval`).
"""

from __future__ import annotations

import math

from ..parameters import VehicleParameters, load_vehicle
from .likelihood_profile import DECISIVE_LIKELIHOOD_RATIO

__all__ = ["READING_PRESETS", "other_reading", "reading_interval"]

#: The stated readings of the lateral modal mass: shipped parameter sets that differ in it (and the ky
#: calibrated with it) alone. A fit under one is weighed under the other.
READING_PRESETS = ("crh3", "crh3-modal")


def other_reading(vehicle: VehicleParameters) -> VehicleParameters | None:
    """The other stated reading of ``vehicle``'s lateral modal mass, or None when it is not one of them.

    A vehicle counts as a stated reading by its name, if its kinematics (wheel diameter, yaw angle) are the
    preset's: the wear paths of both readings must be the same.
    """
    if vehicle.name not in READING_PRESETS:
        return None
    other = load_vehicle(next(n for n in READING_PRESETS if n != vehicle.name))
    same = math.isclose(other.psi, vehicle.psi, rel_tol=1e-9) and math.isclose(
        other.diameter, vehicle.diameter, rel_tol=1e-9
    )
    return other if same else None


def reading_interval(
    fitted: tuple[float, float, float],
    other_hz: float,
    other_profile_hz: tuple[float, float],
    ln_ratio: float,
) -> tuple[tuple[float, float] | None, bool, tuple[float, float]]:
    """The interval widened for the other reading: (widened or None, whether the data exclude it, its interval).

    Parameters
    ----------
    fitted : (value, low, high)
        The fit's f2 and 90 % interval under the vehicle's reading [Hz] (statistical and systematic parts).
    other_hz : float
        The other reading's best f2 on the same wheelsets and observation model [Hz].
    other_profile_hz : (low, high)
        Its profile-likelihood interval [Hz].
    ln_ratio : float
        Its profile maximum less the vehicle's [-].

    Returns
    -------
    (widened, excluded, covers)
        ``covers``: the other reading's interval, its best f2 with the fit's own half-widths each side (the
        profile alone lacks the bootstrap and systematic parts) joined to its profile interval. ``excluded``:
        ln_ratio at most -ln :data:`DECISIVE_LIKELIHOOD_RATIO`; then ``widened`` is None, else it is the
        union of both intervals (None when that is the fit's own).
    """
    value, low, high = fitted
    covers = (min(other_profile_hz[0], other_hz - (value - low)), max(other_profile_hz[1], other_hz + (high - value)))
    excluded = ln_ratio <= -math.log(DECISIVE_LIKELIHOOD_RATIO)
    union = (min(low, covers[0]), max(high, covers[1]))
    return (None if excluded or union == (low, high) else union), excluded, covers

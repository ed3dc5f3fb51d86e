"""The f2 fit under the other reading of the lateral modal mass: which reading, and the interval it asks for.

Two readings of the mass of the lateral wheelset mode at f2 are stated (docs/decisions.md, "The lateral modal
mass"): Table 1's 1,627 kg (preset ``crh3``) and the modal 325 kg (``crh3-modal``). Calibrated to the same f2
they differ in the width of every growth curve in detuning, so a campaign grown under one and fitted under the
other comes out some tenths of a Hz off with an interval that excludes the truth. The fit therefore weighs
the campaign under the other reading too (``reading`` in fit.json) and, unless the data exclude it,
widens its interval to cover that reading's (:func:`reading_interval`; the weighing itself is
:func:`_weigh_reading`, which :func:`~wheelmaint.calibration.fitting.fit_frequency` calls).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import replace

import numpy as np

from ..atlas.store import CurveSet, curves_for
from ..fleet.speed import SpeedProfile
from ..parameters import VehicleParameters, load_vehicle
from .likelihood_profile import DECISIVE_LIKELIHOOD_RATIO, _summarise
from .measurements import Measurements
from .nuisances import PILOT_STRIDE, SCALE_FACTORS
from .observation import PRIORS, ObservationModel
from .wear_paths import _paths, blur_diameter

__all__ = ["READING_PRESETS", "other_reading", "reading_interval", "reading_profile"]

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


def reading_profile(
    vehicle: VehicleParameters,
    curve_set: CurveSet,
    measurements: Measurements,
    rows: Sequence[int],
    grid: np.ndarray,
    profile: SpeedProfile | Mapping[float, SpeedProfile] | None,
    rate: float,
    model: ObservationModel,
) -> tuple[np.ndarray, float]:
    """A reading's profile log-likelihood over f2 on a fit's wheelsets and observation model, the growth scale
    profiled: (ln L on ``grid`` summed over the wheelsets [-], the growth scale at its maximum [-]).

    The one computation behind every ratio between readings (``reading`` and ``reading_comparison`` in
    fit.json): ``vehicle``'s curves on the wheelsets ``rows`` of ``measurements``, with ``model``'s wear-rate
    spread and every other observation parameter held at the fit's, and the growth scale profiled as the fit
    profiles its own (:data:`SCALE_FACTORS` x ``model.growth_scale``, within the prior; chosen on every
    :data:`PILOT_STRIDE`-th f2 and then evaluated on the whole grid). The fit's own profile, which the ratios
    are taken against, is the held scan's (:func:`~wheelmaint.calibration.nuisances._held_scan`), whose scales
    are the same factors around the fit's first estimate; both profile the scale over the same range of
    factors, so a ratio compares the readings' curves, each at its best scale. (A fit made with its growth
    scale given, ``fit_frequency(growth_scale=...)``, profiles none of its own: the other reading's is still
    profiled, which favours the other reading.)

    Parameters
    ----------
    vehicle : VehicleParameters
        The reading (its kinematics give the wear paths).
    curve_set : CurveSet
        Its growth curves at the campaign's levels.
    measurements : Measurements
        The campaign.
    rows : sequence of int
        The rows of ``measurements`` the fit used.
    grid : ndarray
        The fit's f2 grid [Hz].
    profile, rate
        The speed profile and the natural tread wear [mm of radius per 10,000 km], as the fit's.
    model : ObservationModel
        The fit's observation model (its held scan's, with the wear-rate spread).

    Returns
    -------
    (ln_likelihood, growth_scale)
    """
    paths = _paths(vehicle, curve_set, measurements, rows, grid, profile, rate).with_spread(model.wear_rate_spread)
    amplitudes = measurements.amplitudes_db[rows]
    low_s, high_s, _ = PRIORS["growth_scale"]
    scales = np.unique(np.clip(model.growth_scale * np.asarray(SCALE_FACTORS), low_s, high_s))
    pilot = grid[::PILOT_STRIDE]

    def profile_at_scale(f: np.ndarray, scale: float) -> np.ndarray:
        trial = replace(model, growth_scale=float(scale))
        return blur_diameter(paths.log_likelihood(amplitudes, f, trial), f, paths.end_mm, model.diameter_sd_mm).sum(0)

    scale = float(scales[int(np.argmax([profile_at_scale(pilot, s).max() for s in scales]))])
    return profile_at_scale(grid, scale), scale


def _weigh_reading(
    vehicle, measurements, rows, levels, wear_law, grid, profile, rate, model: ObservationModel,
    held_ll: np.ndarray, fitted: tuple[float, float, float], enabled: bool,
) -> tuple[dict, tuple[float, float] | None]:  # fmt: skip
    """The campaign under the other reading of the lateral modal mass, and the interval it asks for: (the
    fit.json block, the widened interval [Hz] or None).

    The other reading's growth curves (its shipped atlas) are evaluated on the same wheelsets, f2 grid and
    observation model, with the growth scale profiled (:data:`SCALE_FACTORS` x the fit's, on the pilot grid;
    the full grid at the best), and compared by their profile maxima with the fit's own profile (observation
    model held, as here). Unless the fit's reading is preferred by at least ln :data:`DECISIVE_LIKELIHOOD_RATIO`,
    the interval is widened to cover the other reading's: its best f2 with the fit's own half-widths each side
    (statistical and systematic), and its profile-likelihood interval. A reading the data exclude leaves the
    interval as it is.
    """
    if not enabled:
        return {"weighed": False, "reason": "not asked for"}, None
    other = other_reading(vehicle)
    if other is None:
        why = f"'{vehicle.name}' is not one of the stated readings {READING_PRESETS}"
        return {"weighed": False, "reason": why}, None
    from ..atlas.store import shipped_atlas

    atlas = shipped_atlas(other)
    if atlas is None or not all(atlas.covers(v, wear_law) for v in levels):
        return {"weighed": False, "reason": f"no shipped atlas of '{other.name}' covers these levels"}, None
    curve_set = curves_for(other, levels, wear_law=wear_law, atlas=atlas, settings=atlas.settings)
    ll, scale = reading_profile(other, curve_set, measurements, rows, grid, profile, rate, model)
    best, other_low, other_high, _ = _summarise(grid, ll)
    other_value = float(grid[best])
    ratio = float(ll.max() - held_ll.max())  # the other reading's ln L over the fit's
    widened, excluded, covers = reading_interval(fitted, other_value, (other_low, other_high), ratio)
    if excluded:
        verdict = f"the data exclude '{other.name}' (likelihood ratio above {DECISIVE_LIKELIHOOD_RATIO:g})"
    elif ratio >= math.log(DECISIVE_LIKELIHOOD_RATIO):
        verdict = (
            f"the data prefer '{other.name}' decisively: the interval covers both readings' f2; fit with "
            f"--vehicle {other.name} for that reading's own estimate"
        )
    else:
        verdict = "the data cannot tell the readings apart: the interval covers both readings' f2"
    block = {
        "weighed": True,
        "vehicle_reading": vehicle.name,
        "vehicle_lateral_modal_mass_kg": round(float(vehicle.my), 1),
        "other_reading": other.name,
        "other_lateral_modal_mass_kg": round(float(other.my), 1),
        "other_fixed_frequency_hz": round(other_value, 3),
        "other_profile_interval_hz": [round(other_low, 3), round(other_high, 3)],
        "other_interval_hz": [round(covers[0], 3), round(covers[1], 3)],
        "other_growth_scale": round(scale, 4),
        "ln_likelihood_ratio_other_to_vehicle": round(ratio, 3),
        "decisive_ratio": DECISIVE_LIKELIHOOD_RATIO,
        "other_excluded": bool(excluded),
        "widened": widened is not None,
        "widened_interval_hz": None if widened is None else [round(widened[0], 3), round(widened[1], 3)],
        "verdict": verdict,
        "how": "the other reading's curves (its shipped atlas) on the same wheelsets, f2 grid and observation model, "
        "the growth scale profiled; unless the data exclude it (ln likelihood ratio at most -ln 100) the interval "
        "is widened to its best f2 with this fit's half-widths each side and to its profile-likelihood interval",
    }
    return block, widened

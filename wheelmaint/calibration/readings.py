"""The readings of the lateral modal mass: what separates them in the growth, and in a campaign.

Two readings of the mass of the lateral wheelset mode at f2 are stated (docs/decisions.md, "The
lateral modal mass"): Table 1's rigid 1/2 wheelset (``crh3``, 1,627 kg) and a modal mass that puts ky
inside the paper's sweep (``crh3-modal``, 325 kg). Calibrated to the same f2 and band, they share
f2, cy and psi; what differs is the width of every growth curve in detuning.

- :data:`GROWTH_MAPS` is the measured mapping from a reading to the Table 1 curve: the modal curve is
  the Table 1 curve stretched in detuning, ``g(delta) ~ amplitude * g_table1(delta / stretch)``, and
  the best plain amplitude scale (what a fit with an amplitude scale alone can represent) with its
  misfit. :func:`fit_growth_map` computes both from two curves.
- :func:`reading_log_likelihoods` tells which reading a roundness campaign prefers: each reading's
  profile log-likelihood over f2 on the same wheelsets, with the same observation model, and the
  likelihood ratio of each against the first.
- :func:`stretch_profile` *estimates* the reading: the campaign's log-likelihood over the detuning
  stretch s of the Table 1 curves (the map of :data:`GROWTH_MAPS`: s = 1 is Table 1, s = 1.6-2.6 the
  modal reading), profiled jointly with f2, with its 90 % interval and the lateral modal mass the
  stretch corresponds to (:func:`stretch_to_modal_mass_kg`, through the two measured readings).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from ..atlas.store import CurveSet, curves_for
from ..errors import InputError
from ..fleet.defaults import RADIUS_LOSS_MM_PER_10K_KM
from ..fleet.speed import SpeedProfile
from ..parameters import VehicleParameters
from ..wear.curves import GrowthCurve
from .fit_result import FrequencyFit
from .fitting import fit_frequency
from .likelihood_profile import CHI2_HALF, DECISIVE_LIKELIHOOD_RATIO, FrequencyScan
from .measurements import Measurements
from .reading_check import other_reading, reading_profile
from .wear_paths import _paths, blur_diameter, resolve_atlas

__all__ = [
    "STATED_READINGS",
    "GrowthMap",
    "GROWTH_MAPS",
    "fit_growth_map",
    "ReadingComparison",
    "RATIO_STATISTIC",
    "reading_log_likelihoods",
    "STRETCH_GRID",
    "TABLE1_MASS_KG",
    "StretchEstimate",
    "stretched_curves",
    "stretch_to_modal_mass_kg",
    "stretch_profile",
]

#: The stated readings of the lateral modal mass: name -> shipped parameter set.
STATED_READINGS = {"table1": "crh3", "modal": "crh3-modal"}


@dataclass(frozen=True)
class GrowthMap:
    """How one reading's growth curve relates to the Table 1 reading's at one level and family.

    ``g(delta) ~ amplitude * g_table1(delta / stretch)`` to ``rms_efolds_per_mm``; the best plain
    amplitude scale ``amplitude_only * g_table1(delta)`` misses by ``amplitude_only_rms_efolds_per_mm``.
    Measured at the atlas detunings (29, -0.35..0.5) by :func:`fit_growth_map`.
    """

    reading: str
    lateral_modal_mass_kg: float
    speed_kmh: float
    family: int
    stretch: float
    amplitude: float
    rms_efolds_per_mm: float
    amplitude_only: float
    amplitude_only_rms_efolds_per_mm: float

    @property
    def stretch_describes_reading(self) -> bool:
        """Whether the stretch maps the reading onto Table 1's closely enough to identify a mass: its rms must
        be at most :data:`STRETCH_MAP_MAX_RMS_RATIO` of the plain amplitude scale's."""
        return self.rms_efolds_per_mm <= STRETCH_MAP_MAX_RMS_RATIO * self.amplitude_only_rms_efolds_per_mm


#: The stretch map identifies a lateral modal mass only where it explains the reading clearly better than a
#: plain amplitude scale: its rms at most 0.6 of the scale's. Chosen between the two measured cases: the
#: round-6 atlases (43 um per run; ratios 0.45 and 0.54), on which a campaign made under 325 kg was estimated at
#: 343 kg, and the round-7 atlases (10.75 um; ratios 0.90 and 0.85), on which it is estimated at about 1,540 kg.
#: Affects: whether fit-frequency --compare-reading converts the stretch estimate to a mass (docs/decisions.md).
STRETCH_MAP_MAX_RMS_RATIO = 0.6


#: Measured: :func:`fit_growth_map` of the shipped crh3-modal atlas's curves against the shipped crh3
#: atlas's, family n, law paper, all 29 detunings (a test recomputes them from the two files;
#: ``bench/lateral_modal_mass.py`` measures points at chosen detunings). Neither an amplitude scale nor a
#: stretch maps one reading onto the other near the integer (the rms are 45-54 e-folds per mm against
#: peaks of 100-270): the modal reading needs its own curves. The Table 1 reading maps to itself.
#: Re-measured on the atlases of issue 26, round 7 (10.75 um of wear per run; was 43 um: stretches 3.63
#: and 3.30, rms 9-21 against peaks of 40-75, the 43 um runs having flattened both readings' peaks).
GROWTH_MAPS: tuple[GrowthMap, ...] = (
    GrowthMap("crh3-modal", 325.0, 300.0, 1, 1.57, 2.04, 45.68, 2.04, 51.02),
    GrowthMap("crh3-modal", 325.0, 250.0, 1, 2.62, 1.33, 45.31, 1.36, 53.58),
)


def _periodic(detunings: np.ndarray, values: np.ndarray, at: np.ndarray) -> np.ndarray:
    x = np.concatenate((detunings - 1.0, detunings, detunings + 1.0))
    y = np.tile(values, 3)
    return np.interp((np.asarray(at) + 0.5) % 1.0 - 0.5, x, y)


#: Candidate stretches of :func:`fit_growth_map`: 1 to 8 in steps of 0.01.
STRETCHES = np.linspace(1.0, 8.0, 701)


def fit_growth_map(
    reference_detunings: ArrayLike,
    reference_efolds: ArrayLike,
    detunings: ArrayLike,
    efolds: ArrayLike,
    *,
    stretches: np.ndarray = STRETCHES,
) -> tuple[float, float, float, float, float]:
    """Fit ``efolds ~ amplitude * reference(detunings / stretch)`` and ``efolds ~ a * reference(detunings)``.

    Parameters
    ----------
    reference_detunings, reference_efolds : array_like
        The reference curve (Table 1 reading): family detunings [-] and growth [e-folds per mm],
        interpolated periodically (period 1) as :class:`~wheelmaint.wear.curves.GrowthCurve` does.
    detunings, efolds : array_like
        The other reading's measured points.
    stretches : array_like
        Candidate stretches (the best amplitude is solved for each by least squares).

    Returns
    -------
    (stretch, amplitude, rms, amplitude_only, amplitude_only_rms)
        rms in e-folds per mm over the points.
    """
    d_ref = np.asarray(reference_detunings, dtype=float)
    g_ref = np.asarray(reference_efolds, dtype=float)
    d = np.asarray(detunings, dtype=float)
    g = np.asarray(efolds, dtype=float)
    ok = np.isfinite(g)
    if ok.sum() < 2 or not np.isfinite(g_ref).all():
        raise InputError("a growth map needs at least two finite points and a finite reference curve")
    d, g = d[ok], g[ok]

    def best(base: np.ndarray) -> tuple[float, float]:
        amplitude = float(base @ g / (base @ base)) if base @ base > 0 else 0.0
        return amplitude, float(np.sqrt(np.mean((amplitude * base - g) ** 2)))

    fits = [(s, *best(_periodic(d_ref, g_ref, d / s))) for s in np.asarray(stretches, dtype=float)]
    stretch, amplitude, rms = min(fits, key=lambda f: f[2])
    plain, plain_rms = best(_periodic(d_ref, g_ref, d))
    return float(stretch), amplitude, rms, plain, plain_rms


#: What every ratio between readings is (fit.json ``reading_comparison.ln_likelihood_ratio_is``): one statistic,
#: the fit's own weighing's (``reading.ln_likelihood_ratio_other_to_vehicle``).
RATIO_STATISTIC = (
    "each reading's profile maximum of ln L over f2, the growth scale profiled, on the first reading's wheelsets "
    "with its fitted observation model and wear-rate spread, less the first reading's; the same statistic as "
    "reading.ln_likelihood_ratio_other_to_vehicle, which the fit's verdict and interval use (the reading "
    "estimate, stretch_estimate, is a profile of its own: the growth scale held at the fit's, no wear-rate spread)"
)


@dataclass(frozen=True)
class ReadingComparison:
    """Which reading of the lateral modal mass a campaign prefers.

    ``ln_likelihood``: each reading's profile maximum over f2, the growth scale profiled and the rest of the
    observation model held at the first reading's fit [-]; ``best_fixed_frequency_hz``: where it lies [Hz];
    ``ln_likelihood_ratio``: each reading's maximum less the first's (:data:`RATIO_STATISTIC`);
    ``preferred``: the reading with the largest, or None when no ratio reaches ln(DECISIVE_LIKELIHOOD_RATIO).
    """

    ln_likelihood: dict[str, float]
    best_fixed_frequency_hz: dict[str, float]
    ln_likelihood_ratio: dict[str, float]
    preferred: str | None
    wheelsets: int
    estimate: StretchEstimate | None = None

    def as_dict(self) -> dict:
        """What a fit.json ``reading_comparison`` block would carry."""
        estimate = {"stretch_estimate": self.estimate.as_dict()} if self.estimate is not None else {}
        return {
            "ln_likelihood": {k: round(v, 3) for k, v in self.ln_likelihood.items()},
            "best_fixed_frequency_hz": {k: round(v, 3) for k, v in self.best_fixed_frequency_hz.items()},
            "ln_likelihood_ratio_to_first": {k: round(v, 3) for k, v in self.ln_likelihood_ratio.items()},
            "ln_likelihood_ratio_is": RATIO_STATISTIC,
            "preferred": self.preferred,
            "decisive_ratio": DECISIVE_LIKELIHOOD_RATIO,
            "wheelsets": self.wheelsets,
            **estimate,
        }


def reading_log_likelihoods(
    measurements: Measurements,
    readings: Mapping[str, VehicleParameters],
    *,
    wear_law: str = "paper",
    profile: SpeedProfile | Mapping[float, SpeedProfile] | None = None,
    radius_loss_mm_per_10k_km: float = RADIUS_LOSS_MM_PER_10K_KM,
    scan: FrequencyScan = FrequencyScan(),
    atlas: Any = "shipped",
    workers: int | None = None,
    estimate: bool = True,
    fit: FrequencyFit | None = None,
) -> ReadingComparison:
    """The profile log-likelihood over f2 of a campaign under each reading, and their ratios.

    The f2 fit (:func:`~wheelmaint.calibration.fitting.fit_frequency`) under the first reading chooses
    the wheelsets and calibrates the observation model; every other reading's curves are evaluated on
    the same wheelsets, f2 grid and observation model, with the growth scale profiled as the fit profiles
    its own (:func:`~wheelmaint.calibration.reading_check.reading_profile`), so the ratios compare the
    readings' curves alone. This is the statistic of the fit's own weighing (``reading`` in fit.json): a
    reading the fit has weighed already (its stated other reading, from its shipped atlas) is taken from the
    fit, not computed again, so both report one number.

    Parameters
    ----------
    measurements : Measurements
        The campaign.
    readings : mapping of str to VehicleParameters
        Name -> parameter set (e.g. ``{"crh3": load_vehicle("crh3"), "crh3-modal": ...}``); they must
        share the kinematics (diameter, yaw angle).
    wear_law, profile, radius_loss_mm_per_10k_km, scan, workers
        As :func:`~wheelmaint.calibration.fitting.fit_frequency`.
    atlas
        Where the curves come from, as ``fit_frequency`` takes it, for every reading ("shipped": each
        reading's own shipped atlas, or measured), or a mapping reading name -> that.
    estimate
        Also estimate the reading: :func:`stretch_profile` of the first reading's curves, on the same
        wheelsets, f2 grid and observation model (only when the first reading is Table 1's mass, from
        which the stretch is measured).
    fit
        The fit of ``measurements`` under the first reading with these settings, when it has been made
        already (``fit-frequency`` passes its own); None fits here.

    Returns
    -------
    ReadingComparison
    """
    names = _check_readings(readings)
    first = readings[names[0]]

    def source(name: str) -> Any:
        return atlas.get(name, "shipped") if isinstance(atlas, Mapping) else atlas

    if fit is None:
        fit = fit_frequency(
            measurements,
            first,
            wear_law=wear_law,
            atlas=source(names[0]),
            profile=profile,
            radius_loss_mm_per_10k_km=radius_loss_mm_per_10k_km,
            scan=scan,
            compare_laws=False,
            check=False,
            weigh_readings=False,
            workers=workers,
        )
    else:
        _check_fit_matches(fit, first, wear_law, radius_loss_mm_per_10k_km)
    line_row = {int(line): i for i, line in enumerate(measurements.lines)}
    if any(int(line) not in line_row for line in fit.used["line"]):
        raise InputError("the fit passed was made on another campaign: its wheelsets are not all in these measurements")
    rows = [line_row[int(line)] for line in fit.used["line"]]  # the wheelsets the fit used
    grid = fit.profile["fixed_frequency_hz"].to_numpy(dtype=float)
    levels = sorted({float(v) for v in measurements.speeds_kmh[rows]})

    def curves(name: str) -> CurveSet:
        chosen, settings = resolve_atlas(source(name))
        return curves_for(readings[name], levels, wear_law=wear_law, atlas=chosen, settings=settings, workers=workers)

    own = fit.wheelset_ln_likelihood.sum(axis=0)  # the fit's held profile: growth scale profiled
    best = {names[0]: float(own.max())}
    where = {names[0]: float(grid[int(np.argmax(own))])}
    ratio = {names[0]: 0.0}
    weighed, preset = fit.reading, other_reading(first)  # the reading the fit weighed itself, if any
    for name in names[1:]:
        same_reading = preset is not None and preset.name == name and readings[name].digest() == preset.digest()
        if (
            weighed.get("weighed")
            and weighed.get("other_reading") == name
            and same_reading
            and source(name) == "shipped"
        ):
            ratio[name] = float(weighed["ln_likelihood_ratio_other_to_vehicle"])
            where[name] = float(weighed["other_fixed_frequency_hz"])
            best[name] = best[names[0]] + ratio[name]
            continue
        ll, _ = reading_profile(
            readings[name], curves(name), measurements, rows, grid, profile, radius_loss_mm_per_10k_km, fit.observation
        )
        best[name], where[name] = float(ll.max()), float(grid[int(np.argmax(ll))])
        ratio[name] = best[name] - best[names[0]]
    found = None
    if estimate and math.isclose(first.my, TABLE1_MASS_KG, rel_tol=1e-6):

        def along_f2(_stretch: float, curve_set: CurveSet) -> np.ndarray:
            """The campaign's ln L over ``grid`` under stretched curves, the fit's observation model held."""
            paths = _paths(first, curve_set, measurements, rows, grid, profile, radius_loss_mm_per_10k_km)
            values = paths.log_likelihood(measurements.amplitudes_db[rows], grid, fit.observation)
            return blur_diameter(values, grid, paths.end_mm, fit.observation.diameter_sd_mm).sum(axis=0)

        found = stretch_profile(curves(names[0]), along_f2, grid, first.my)
    return _compare(best, where, ratio, len(rows), found)


def _check_fit_matches(fit: FrequencyFit, first: VehicleParameters, wear_law: str, radius_loss: float) -> None:
    """Refuse a fit made for another question than the comparison's (its figures would be reused)."""
    if fit.wear_law != wear_law:
        raise InputError(f"the fit passed was made under the '{fit.wear_law}' wear law, not '{wear_law}'")
    if not math.isclose(fit.radius_loss_mm_per_10k_km, radius_loss, rel_tol=1e-12):
        raise InputError(
            f"the fit passed was made at {fit.radius_loss_mm_per_10k_km:g} mm of tread wear per 10,000 km, "
            f"not {radius_loss:g}"
        )
    made_under = fit.reading.get("vehicle_reading")
    if made_under is not None and made_under != first.name:
        raise InputError(f"the fit passed was made under '{made_under}', not the first reading '{first.name}'")


def _check_readings(readings: Mapping[str, VehicleParameters]) -> list[str]:
    """The readings' names, once at least two share the first's yaw angle (the wear paths depend on it)."""
    if len(readings) < 2:
        raise InputError("comparing readings needs at least two parameter sets")
    names = list(readings)
    for name in names[1:]:
        if not math.isclose(readings[name].psi, readings[names[0]].psi, rel_tol=1e-6):
            raise InputError(f"reading '{name}' has another yaw angle than '{names[0]}': the wear paths would differ")
    return names


def _compare(
    best: Mapping[str, float],
    where: Mapping[str, float],
    ratio: Mapping[str, float],
    wheelsets: int,
    found: StretchEstimate | None,
) -> ReadingComparison:
    """The comparison of each reading's best log-likelihood, its f2 and its ratio to the first's, with the
    reading the data prefer decisively (None when the best two are within ln DECISIVE_LIKELIHOOD_RATIO)."""
    ranked = sorted(best, key=lambda n: best[n], reverse=True)
    decisive = best[ranked[0]] - best[ranked[1]] >= math.log(DECISIVE_LIKELIHOOD_RATIO)
    return ReadingComparison(dict(best), dict(where), dict(ratio), ranked[0] if decisive else None, wheelsets, found)


# --- estimating the reading: the detuning stretch, profiled jointly with f2 -------------------------------

#: Table 1's wheelset mass: the stretch 1 of :data:`GROWTH_MAPS` [kg].
TABLE1_MASS_KG = 1627.0
#: Candidate stretches of :func:`stretch_profile`: 0.7 (a mass above Table 1's) to 8 (about 200 kg), geometric.
STRETCH_GRID = np.geomspace(0.7, 8.0, 37)


def _map_for(speed_kmh: float) -> GrowthMap:
    """The measured modal map of the level nearest ``speed_kmh``."""
    return min(GROWTH_MAPS, key=lambda g: abs(g.speed_kmh - speed_kmh))


def _exponents(speed_kmh: float) -> tuple[float, float]:
    """(p, q) of stretch = (m_table1 / my)^p and amplitude = stretch^q, through the level's two readings."""
    g = _map_for(speed_kmh)
    p = math.log(g.stretch) / math.log(TABLE1_MASS_KG / g.lateral_modal_mass_kg)
    return p, math.log(g.amplitude) / math.log(g.stretch)


def stretch_to_modal_mass_kg(stretch: float, speed_kmh: float = 300.0) -> float:
    """The lateral modal mass a detuning stretch corresponds to [kg].

    Interpolated (a power law) through the two measured readings of :data:`GROWTH_MAPS` at the nearest
    level: stretch 1 at Table 1's 1,627 kg and the modal reading's stretch at 325 kg. Outside 325-1,627 kg
    it is an extrapolation.
    """
    p, _ = _exponents(speed_kmh)
    return TABLE1_MASS_KG * float(stretch) ** (-1.0 / p)


def stretched_curves(curve_set: CurveSet, stretch: float) -> CurveSet:
    """The curve set with every curve stretched in detuning, ``g_s(delta) = stretch^q g(delta / stretch)``.

    The amplitude exponent q and the stretch come from the measured modal map of the curve's level
    (:data:`GROWTH_MAPS`, family n). Families 2n and 3n are stretched alike: the map was measured on
    family n only, and the resonance width scales with the lateral mode's damping ratio whatever the
    harmonic (an assumption, docs/decisions.md). The stretched curve is sampled where the original was,
    at those detunings times the stretch (so no resolution is lost next to the integer) and at the
    period's ends, -0.5 and 0.5.
    """
    curves = []
    for c in curve_set.curves:
        _, q = _exponents(c.speed_kmh)
        d = np.asarray(c.detunings, dtype=float)
        at = np.unique(np.concatenate((d, d * stretch, [-0.5, 0.5 - 1e-9])))
        at = at[(at >= -0.5) & (at < 0.5)]  # one period; the next order's resonance begins beyond it
        values = float(stretch) ** q * c.growth(at / stretch)
        curves.append(
            GrowthCurve(
                speed_ms=c.speed_ms,
                order=c.order,
                model_frequency_hz=c.model_frequency_hz,
                in_band=c.in_band,
                detunings=at,
                efolds_per_mm=values,
                family=c.family,
                wear_law=c.wear_law,
                resolved=c.resolved,
                source=f"{c.source}, stretched x {stretch:.3g}",
                coincident=c.coincident,
            )
        )
    note = f"{curve_set.note}; stretched x {stretch:.3g} in detuning"
    return CurveSet(curves, curve_set.from_atlas, curve_set.measured, curve_set.atlas, note)


@dataclass(frozen=True)
class StretchEstimate:
    """The reading estimated from a campaign: the detuning stretch s of the reference curves, profiled with f2.

    ``stretches`` and ``ln_likelihood`` (each the maximum over the f2 grid) give the profile; ``estimate``
    and ``interval`` (90 %, ln L within CHI2_HALF of its maximum) the stretch; ``fixed_frequency_hz`` the
    f2 at the estimate; ``modal_mass_kg`` the same as lateral modal masses (:func:`stretch_to_modal_mass_kg`;
    a larger stretch is a smaller mass). ``at_edge`` says that the interval reaches the grid's end.
    """

    stretches: np.ndarray
    ln_likelihood: np.ndarray
    estimate: float
    interval: tuple[float, float]
    fixed_frequency_hz: float
    modal_mass_kg: float
    modal_mass_interval_kg: tuple[float, float]
    reference_mass_kg: float
    at_edge: bool
    mass_from_stretch: str = "power law through Table 1 (stretch 1) and the modal reading (GROWTH_MAPS)"

    @property
    def has_mass(self) -> bool:
        """Whether the stretch was converted to a lateral modal mass (the level's map describes the reading)."""
        return math.isfinite(self.modal_mass_kg)

    def as_dict(self) -> dict:
        """The fit.json block (the masses are null where the stretch identifies none: ``mass_from_stretch``)."""
        return {
            "parameter": "detuning stretch of the reference reading's growth curves (1: the reference itself)",
            "estimate": round(self.estimate, 3),
            "interval_90": [round(self.interval[0], 3), round(self.interval[1], 3)],
            "fixed_frequency_hz_at_estimate": round(self.fixed_frequency_hz, 3),
            "lateral_modal_mass_kg": round(self.modal_mass_kg, 0) if self.has_mass else None,
            "lateral_modal_mass_interval_90_kg": [round(v, 0) for v in self.modal_mass_interval_kg]
            if self.has_mass
            else None,
            "reference_lateral_modal_mass_kg": self.reference_mass_kg,
            "interval_reaches_grid_edge": self.at_edge,
            "profile": {
                f"{s:.4g}": round(float(v), 3) for s, v in zip(self.stretches, self.ln_likelihood, strict=True)
            },
            "mass_from_stretch": self.mass_from_stretch,
        }


def stretch_profile(
    base: CurveSet,
    ln_likelihood: Callable[[float, CurveSet], np.ndarray],
    grid: np.ndarray,
    reference_mass_kg: float,
    stretches: np.ndarray = STRETCH_GRID,
) -> StretchEstimate:
    """Profile a campaign's log-likelihood over the detuning stretch of ``base``, jointly with f2.

    Parameters
    ----------
    base : CurveSet
        The reference reading's curves (Table 1's: the stretch is measured from them).
    ln_likelihood : callable
        (stretch, stretched CurveSet) -> the campaign's ln L on ``grid`` (summed over wheelsets) [-].
    grid : ndarray
        The f2 grid [Hz].
    reference_mass_kg : float
        The reference reading's lateral modal mass [kg]; must be Table 1's 1,627 kg, where the stretch is 1.
    stretches : array_like
        Candidate stretches (ascending) [-].

    Returns
    -------
    StretchEstimate
    """
    if not math.isclose(reference_mass_kg, TABLE1_MASS_KG, rel_tol=1e-6):
        raise InputError(
            f"the reading estimate stretches Table 1's curves (lateral modal mass {TABLE1_MASS_KG:g} kg); "
            f"this vehicle's is {reference_mass_kg:g} kg: compare from --vehicle crh3"
        )
    s = np.asarray(stretches, dtype=float)
    values = np.array([ln_likelihood(float(x), stretched_curves(base, float(x))) for x in s])  # [stretch, f2]
    profile = values.max(axis=1)
    k = int(np.argmax(profile))
    if 0 < k < s.size - 1:  # parabola in ln s through the best three
        x, y = np.log(s[k - 1 : k + 2]), profile[k - 1 : k + 2]
        denominator = y[0] - 2 * y[1] + y[2]
        best = math.exp(x[1] + 0.5 * (x[1] - x[0]) * (y[0] - y[2]) / denominator) if denominator < 0 else s[k]
    else:
        best = float(s[k])
    inside = profile >= profile.max() - CHI2_HALF
    low, high = _crossing(s, profile, inside, k, -1), _crossing(s, profile, inside, k, +1)
    speed = base.curves[0].speed_kmh if base.curves else 300.0
    growth_map = _map_for(speed)
    if growth_map.stretch_describes_reading:
        mass = stretch_to_modal_mass_kg(best, speed)
        masses = (stretch_to_modal_mass_kg(high, speed), stretch_to_modal_mass_kg(low, speed))
        how = StretchEstimate.mass_from_stretch
    else:
        mass, masses = math.nan, (math.nan, math.nan)
        how = (
            f"none: at {growth_map.speed_kmh:g} km/h no detuning stretch maps the {growth_map.reading} reading onto "
            f"Table 1's (rms {growth_map.rms_efolds_per_mm:.1f} against a plain scale's "
            f"{growth_map.amplitude_only_rms_efolds_per_mm:.1f} e-folds/mm, GROWTH_MAPS), so the stretch identifies "
            "no lateral modal mass; the reading comparison's likelihood ratio is the answer"
        )
    return StretchEstimate(
        stretches=s,
        ln_likelihood=profile,
        estimate=float(best),
        interval=(low, high),
        fixed_frequency_hz=float(grid[int(np.argmax(values[k]))]),
        modal_mass_kg=mass,
        modal_mass_interval_kg=masses,
        reference_mass_kg=float(reference_mass_kg),
        at_edge=bool(inside[0] or inside[-1]),
        mass_from_stretch=how,
    )


def _crossing(s: np.ndarray, profile: np.ndarray, inside: np.ndarray, k: int, step: int) -> float:
    """Where the profile falls CHI2_HALF below its maximum, walking from k in direction ``step`` (log-linear)."""
    level = profile.max() - CHI2_HALF
    j = k
    while 0 <= j + step < s.size and inside[j + step]:
        j += step
    if not 0 <= j + step < s.size:
        return float(s[j])
    a, b = j, j + step
    t = (profile[a] - level) / (profile[a] - profile[b])
    return float(math.exp(math.log(s[a]) + t * (math.log(s[b]) - math.log(s[a]))))

r"""Fit the fixed frequency f2 to a fleet's measured polygon spectra, with the model.

Which polygon orders a wheelset grew, at which diameters and speed level, tells where its orders
sat against n = f2 / f1 (eq. 20) while it wore: f2 is what moves every window at once. The fit
does not average the dominant orders' m v / (pi D): growth is one-sided of the integer (the paper
law grows k n - m in about (0, +0.2), and wears it away below), so such an average is biased by
the window's offset. Instead, for each candidate f2 on a fine grid, every spectrum gets a
likelihood from the growth curves along its wheelset's wear path, and the profile of the
likelihood over f2 gives the estimate and its interval.

The wear path
-------------
A wheelset measured at diameter D after K km since its reprofiling at speed level v started the
interval at D0 = D + 2 q K / 1e4 [mm] (natural tread wear, q mm of radius per 10,000 km). For
order m of family k (k = 1, 2, 3: orders n, 2n, 3n) with detuning delta = k n(D) - m, and
D = (m + delta) c with c = v / (k pi f2 cos psi) [mm] (linear in delta), the e-folds gained are

.. math:: E_m = \int g(k n(D) - m)\, dr = \frac{c}{2} \left[G(\delta_0) - G(\delta_1)\right],

with G the antiderivative of the speed-averaged growth curve
(:meth:`~wheelmaint.wear.curves.GrowthCurve.averaged`) and r the radius. Order m belongs to
family k only while it is the family's nearest order, |k n - m| <= 0.5: the path is clipped to
that part. The curves come from the growth atlas (:func:`~wheelmaint.atlas.store.curves_for`).

Modelling choices (:class:`ObservationModel`, each with its value)
------------------------------------------------------------------
The values below are the observation model's **starting values**: every one but the outlier range
and the diameter's uncertainty is estimated from the campaign within a stated prior range
(:mod:`~wheelmaint.calibration.observation`, ``PRIORS``), profiled jointly with f2, together with a
growth-curve amplitude scale (1.0: the atlas's curves); see "Estimated, not assumed" below.

- **Lathe roughness** (the starting amplitude of each order after reprofiling): independent per
  order and wheelset, normal in dB with mean ``roughness_mean_db`` = -6 dB re 1 um (0.5 um) and
  standard deviation ``roughness_sd_db`` = 5 dB (95 % within 0.2-1.6 um). Assumption: a wheel
  turned on an underfloor lathe is round to a few um, most of it in orders 1-3; at the polygon
  orders each order holds a fraction of a um. The mean is replaced by the median of the orders
  that no family excites, when there are enough of them (:func:`calibrated_observation`).
- **Growth.** The roughness grows by E_m e-folds (8.686 dB per e-fold). An order no family
  excites along the path (it is not the nearest order to n, 2n or 3n anywhere on it), or one the
  model does not resolve (above the profile filter, order 100) or whose level is outside the Hopf
  band, keeps its lathe roughness: E = 0. It still counts: which orders are excited depends on f2.
  The model's seed-free accumulation (the even part of a growth measurement) is not modelled:
  the lathe roughness is the seed.
- **Saturation.** Exponential growth cannot go on for ever: the self-excited vibration has a
  finite amplitude, and a polygon deep enough takes the contact out of the linear regime. An
  order stops growing at ``saturation_db`` = 30 dB re 1 um (32 um; field polygons of orders
  19-24 on CRH-class EMUs are reported at 10-100 um, and a depot acts at 20 dB,
  :data:`~wheelmaint.fleet.defaults.MEASURED_POLYGON_DB`), with a spread of
  ``saturation_sd_db`` = 4 dB between wheelsets. The cap holds along the path: a polygon that
  saturated and was then worn away (the path crossed the integer into the decaying side) decays
  from the cap, so its amplitude is min(L0 + E, S - drawdown), drawdown the e-folds lost after
  the path's peak (the reflection of the growth at the cap).
- **Measurement.** Gaussian noise ``noise_sd_db`` = 2 dB (a roundness device repeats to about
  25 %), and a floor ``floor_db`` = -20 dB re 1 um (0.1 um): an amplitude below it reads as the
  floor plus noise. If the orders that no family excites scatter more than the roughness prior
  and this noise explain, the measurement noise is raised to what they show
  (:func:`calibrated_observation`), so a noisy campaign gives a wide profile; above
  :data:`MAX_NOISE_DB` = 8 dB (a factor 2.5 in amplitude) it is refused: in synthetic campaigns
  the interval then covered the truth less often than it claims.
- **Diameter.** A measured diameter is uncertain by ``diameter_sd_mm`` = 0.2 mm (a wheel gauge
  or lathe probe reads to about 0.1-0.3 mm). As n depends on f2 D only, that is an f2 error of
  f2 0.2 / D = 0.13 Hz for each wheelset, integrated out by convolving its likelihood over f2
  (:func:`blur_diameter`). Without it the model's curves at constant speed, steep next to the
  integer, would claim f2 to a few mHz.
- **Outliers.** Each amplitude is a mixture: with probability 1 - ``outlier_fraction`` (0.02)
  the model above, otherwise uniform over the plausible range -60..+60 dB. A single order the
  model cannot explain (a wheel flat, a bad reading, a wrong speed level) has a log likelihood of
  no less than ln(0.02 / 120) = -8.7, so it cannot dominate the profile.

The likelihood of one amplitude y given E and the drawdown is closed-form (a normal censored at
the floor and the cap, convolved with the noise; :meth:`ObservationModel.log_likelihood`);
amplitudes are independent given f2 and the path. Only the latest measurement of each wheelset
is used (repeated measurements of one interval share their lathe roughness, so they are not
independent); the others are reported as superseded.

The estimate and its refusals
-----------------------------
f2 is scanned over ``model f2 +- 5 %`` in 0.05 Hz steps (:class:`FrequencyScan`). The estimate is
the maximum of the profile; the 90 % interval is where 2 (ln L_max - ln L) <= 2.706 (chi-squared,
one degree of freedom) around it, and ``sd = width / 3.29`` (the normal sd with that 90 %
interval). :func:`fit_frequency` refuses (:class:`~wheelmaint.errors.InputError`) data that cannot
single out one f2: fewer than :data:`MIN_WHEELSETS` usable wheelsets; an interval that touches
the scan's edge; an sd above :data:`MAX_SD_FRACTION` of f2 (half the model's own stated
uncertainty, :data:`~wheelmaint.fleet.defaults.F2_MODEL_UNCERTAINTY`: a fit no better would
hardly change a plan); and aliasing: a separate f2 (more than :data:`ALIAS_SEPARATION_HZ` away)
with a likelihood within a factor :data:`DECISIVE_LIKELIHOOD_RATIO` of the best.

Where the atlas holds both wear laws for the levels, the profile is computed under each and the
log likelihood ratio of their best fits says which law explains the data better (decisive at a
ratio of 100) or that the data cannot tell.

Estimated, not assumed (issue 20)
---------------------------------
The observation model is profiled (pilot scans at 0.2 Hz, the model estimated at the best peaks,
repeated until f2 settles); the growth scale is profiled jointly with f2 within 3 Hz of the best f2.
The interval is the wider of the profile-likelihood interval and a wheelset bootstrap's 5-95 %
(:func:`~wheelmaint.calibration.fit_checks.bootstrap_frequencies`: the spread of a misspecified
likelihood), with the window edges' detuning uncertainty (sd :data:`DETUNING_SHIFT_SD`) added in
quadrature and, where the wear laws cannot be told apart, the other law's best f2. Refused besides:
no signal (every amplitude equal, or the best ln L less than :data:`NO_SIGNAL_LN_RATIO` above no
growth at all), growth explaining the data worse than none, a multi-modal bootstrap. A
posterior-predictive check per level and order and the campaign's sizing are reported. The
calibration figures below are from before issue 20 (fixed observation model); the independent
bench is ``bench/fit_robust.py``.

Calibration and limits
----------------------
On synthetic campaigns (``examples/make_measurements.py``: 300 wheelsets, true f2 drawn over
578-592 Hz, the package's growth curves at 250 and 300 km/h) the 90 % interval covered the truth
in 27 of 30 campaigns with the speed held to +-1 km/h (the statistic 2 (ln L_max - ln L_true)
averaged 0.72; chi-squared: 1), and in 16 of 20 at constant speed (average 1.44: the interval is
then somewhat optimistic, the curves being steep next to the integer); the error of the estimate
was below 0.2 Hz in every one. The fit takes the model at its word:

- much of the information is the model's statement that away from the window the order nearest
  k n is worn away (g about -2 to -5 per mm for k = 1), as much as where polygons grew; a real
  tread re-roughened by other causes keeps less of that signature than the fit assumes;
- the speed profile must be the one run in service (fitting a +-1 km/h campaign at constant
  speed moved the estimate by up to 0.3 Hz, outside its interval); the tread wear rate is one
  figure for every wheelset;
- growth curves keep their shape in detuning when f2 moves (as in the windows), and f2 is one
  value for every level.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np

from ..atlas.store import CurveSet, GrowthAtlas, curves_for
from ..errors import InputError
from ..fleet.defaults import RADIUS_LOSS_MM_PER_10K_KM
from ..fleet.schema import WEAR_KEYS
from ..fleet.speed import SpeedProfile
from ..laws.wear import DEFAULT_WEAR_LAW, WEAR_LAWS
from ..parameters import VehicleParameters
from .fit_checks import bootstrap_frequencies, campaign_sizing, growth_scale_summary, predictive_check, profile_shape
from .fit_interval import DETUNING_SHIFT_SD, _compare_laws, _systematic_sd_hz, _widen_for_law
from .fit_result import FrequencyFit, _convergence_record, _information, _profile_table, _rejected_table, _used_table
from .likelihood_profile import (
    _Z,
    ALIAS_SEPARATION_HZ,
    CHI2_HALF,
    CONFIDENCE,
    DECISIVE_LIKELIHOOD_RATIO,
    FrequencyScan,
    _summarise,
)
from .measurements import Measurements
from .nuisances import (
    FINE_HALF_WIDTH_HZ,
    PILOT_STRIDE,
    QUIET_FROM_ORDER,
    QUIET_MIN_VALUES,
    SCALE_FACTORS,
    WEAR_RATE_SPREADS,
    _free_parameters,
    _held_scan,
    _HeldScan,
    _profile_nuisances,
    _reprofile_nuisances,
    _sharp_alias,
    _wear_spread_profile,
    calibrated_observation,
)
from .observation import DB_PER_NEPER, ObservationModel
from .reading_check import READING_PRESETS, _weigh_reading
from .refusals import (
    FLAT_DB,
    MAX_NOISE_DB,
    MAX_SD_FRACTION,
    MIN_WHEELSETS,
    NO_SIGNAL_LN_RATIO,
    _drop_outside_band,
    _first_reason,
    _latest_rows,
    _name,
    _refusal,
    _refuse_flat,
    _rejection,
    _signal,
    _too_few,
    _uninformative_reason,
)
from .wear_paths import (
    WearPaths,
    _model_frequency,
    _paths,
    _profile_label,
    blur_diameter,
    profile_at,
    resolve_atlas,
    start_diameters_mm,
)

__all__ = [  # every name importable here before the split stays so (the modules above are their homes)
    "ALIAS_SEPARATION_HZ",
    "DETUNING_SHIFT_SD",
    "FINE_HALF_WIDTH_HZ",
    "FLAT_DB",
    "NO_SIGNAL_LN_RATIO",
    "PILOT_STRIDE",
    "READING_PRESETS",
    "SCALE_FACTORS",
    "WEAR_RATE_SPREADS",
    "CONFIDENCE",
    "CHI2_HALF",
    "DB_PER_NEPER",
    "DECISIVE_LIKELIHOOD_RATIO",
    "MAX_NOISE_DB",
    "MAX_SD_FRACTION",
    "MIN_WHEELSETS",
    "QUIET_FROM_ORDER",
    "QUIET_MIN_VALUES",
    "FrequencyFit",
    "FrequencyScan",
    "ObservationModel",
    "WearPaths",
    "blur_diameter",
    "calibrated_observation",
    "fit_frequency",
    "profile_at",
    "resolve_atlas",
    "start_diameters_mm",
]

#: The natural tread wear a fit may assume: the fleet file's range of wear.radius_loss_mm_per_10k_km.
_RATE_RANGE = next(k.plausible for k in WEAR_KEYS if k.name == "radius_loss_mm_per_10k_km" and k.plausible)


@dataclass(frozen=True)
class _Campaign:
    """What a fit holds fixed before its profile: the rows used (the latest measurement of each wheelset, inside
    the band, informative) and those rejected with why, the levels and their curves, the model's f2, the scan's
    grid, the wear paths (with the wear-rate spread once it is chosen) and the amplitudes used."""

    measurements: Measurements
    vehicle: VehicleParameters
    wear_law: str
    profile: SpeedProfile | Mapping[float, SpeedProfile] | None
    rate: float
    rows: list[int]
    rejected: list[dict]
    levels: list[float]
    curve_set: CurveSet
    model_hz: float
    grid: np.ndarray
    paths: WearPaths
    amplitudes: np.ndarray


@dataclass(frozen=True)
class _Interval:
    """The profile made proper near its maximum and the interval built on it (:func:`_interval`)."""

    value: float
    low: float
    high: float
    best: int
    ll: np.ndarray
    profile_low: float
    profile_high: float
    stat_low: float
    stat_high: float
    systematic: dict
    nuisance_profile: dict
    shape: dict
    comparison: dict
    other_ll: dict[str, np.ndarray]
    law_widened: bool
    reading: dict


def fit_frequency(
    measurements: Measurements,
    vehicle: VehicleParameters,
    *,
    wear_law: str = DEFAULT_WEAR_LAW,
    atlas: GrowthAtlas | str | Path | None = "shipped",
    profile: SpeedProfile | Mapping[float, SpeedProfile] | None = None,
    radius_loss_mm_per_10k_km: float = RADIUS_LOSS_MM_PER_10K_KM,
    observation: ObservationModel | None = None,
    scan: FrequencyScan = FrequencyScan(),
    compare_laws: bool = True,
    check: bool = True,
    estimate: bool = True,
    growth_scale: float | None = None,
    weigh_readings: bool = True,
    workers: int | None = None,
    progress: Callable[[int, int], None] | None = None,
) -> FrequencyFit:
    """Fit f2 [Hz] to a measurement campaign (see the module docstring).

    Parameters
    ----------
    measurements
        The campaign (:func:`~wheelmaint.calibration.measurements.read_measurements`).
    vehicle
        Parameter set the growth curves belong to.
    wear_law
        Wear law of the growth curves ("paper", eq. 19, or "energy").
    atlas
        Growth atlas: "shipped", a path or atlas (its own growth settings are used), or None (measure).
    profile
        Speed distribution about each level: one for all, or a mapping level [km/h] -> profile (as
        ``Fleet.profile_for``); default constant speed.
    radius_loss_mm_per_10k_km
        Natural tread wear [mm of radius per 10,000 km] (wear path D0 -> D).
    observation
        The observation model (default :class:`ObservationModel`; its noise is raised when the quiet
        orders show more, and its roughness level is theirs: :func:`calibrated_observation`).
    scan
        The f2 grid.
    compare_laws
        Also fit under the other wear law where the atlas holds it.
    check
        Raise :class:`~wheelmaint.errors.InputError` when the data cannot single out one f2
        (else the refusal is returned in ``FrequencyFit.refusal``).
    estimate
        Estimate the observation model from the campaign (:func:`~wheelmaint.calibration.observation.
        estimate_observation`, within the priors :data:`~wheelmaint.calibration.observation.PRIORS`);
        False holds ``observation`` (after :func:`calibrated_observation`) fixed.
    growth_scale
        Hold the growth-curve amplitude scale at this value [-] instead of estimating it (1.0: the
        atlas's curves); :func:`ln_likelihood_at_growth_scale` uses it.
    weigh_readings
        Also weigh the campaign under the other stated reading of the lateral modal mass (``crh3`` and
        ``crh3-modal``, from its shipped atlas) and widen the interval to cover that reading's f2 unless the
        data exclude it decisively (:func:`_weigh_reading`; ``reading`` in fit.json).
    workers, progress
        For growth curves that must be measured (no atlas covers a level).

    Returns
    -------
    FrequencyFit
    """
    rate = radius_loss_mm_per_10k_km
    c = _campaign(measurements, vehicle, wear_law, atlas, profile, rate, scan, check, workers, progress)
    c, held, free, found = _nuisances(c, observation, estimate, growth_scale, check)
    interval = _interval(c, held, free, compare_laws, weigh_readings)
    fit = _result(c, held, interval, free, found, scan)
    if check and fit.refusal:
        raise InputError(f"{_name(measurements)}: {fit.refusal}")
    return fit


def _campaign(measurements, vehicle, wear_law, atlas, profile, rate, scan, check, workers, progress) -> _Campaign:
    """The rows a fit can use, their curves and wear paths; refused (InputError) where none can be used."""
    if wear_law not in WEAR_LAWS:
        raise InputError(f"wear law must be one of {', '.join(WEAR_LAWS)}, got {wear_law!r}")
    if not _RATE_RANGE.contains(rate):
        raise InputError(f"radius loss {rate:g} mm/10,000 km is not plausible ({_RATE_RANGE.why})")
    chosen, settings = resolve_atlas(atlas)
    rows, rejected = _latest_rows(measurements)
    if len(rows) < MIN_WHEELSETS and check:  # refused before any growth curve is read or measured
        raise InputError(f"{_name(measurements)}: {_too_few(len(rows), rejected)}")
    levels = sorted({float(v) for v in measurements.speeds_kmh[rows]})
    curve_set = curves_for(
        vehicle, levels, wear_law=wear_law, atlas=chosen, settings=settings, workers=workers, progress=progress
    )
    rows, rejected = _drop_outside_band(measurements, rows, rejected, curve_set)
    model_hz = _model_frequency(curve_set, levels)
    grid = scan.grid(model_hz)
    paths = _paths(vehicle, curve_set, measurements, rows, grid, profile, rate)
    keep = paths.informative()
    for i in np.asarray(rows)[~keep]:
        rejected.append(_rejection(measurements, i, _uninformative_reason(measurements, i, rate)))
    rows = list(np.asarray(rows)[keep])
    if not rows:
        raise InputError(f"{_name(measurements)}: no measurement can be used to fit f2 ({_first_reason(rejected)})")
    if not keep.all():  # the wear paths of the wheelsets that are left
        paths = _paths(vehicle, curve_set, measurements, rows, grid, profile, rate)
    amplitudes = measurements.amplitudes_db[rows]
    return _Campaign(
        measurements, vehicle, wear_law, profile, rate, rows, rejected, levels, curve_set, model_hz, grid, paths,
        amplitudes,
    )  # fmt: skip


def _nuisances(c: _Campaign, observation, estimate: bool, growth_scale, check: bool):
    """(campaign with the spread's paths, the held scan, the free parameters, what was found): the observation
    model calibrated on the quiet orders and profiled, the wear-rate spread profiled, the scan at both."""
    grid, amplitudes = c.grid, c.amplitudes
    base = ObservationModel() if observation is None else observation
    _refuse_flat(amplitudes, _name(c.measurements), check)
    start, quiet = calibrated_observation(c.paths, amplitudes, grid, base)
    quiet = {**quiet, "noise_sd_db": round(start.noise_sd_db, 3), "roughness_sd_db": start.roughness_sd_db}
    free = _free_parameters(estimate, growth_scale)
    if growth_scale is not None:
        start = replace(start, growth_scale=float(growth_scale))
    used_model, estimates = _profile_nuisances(c.paths, amplitudes, grid, start, free)
    wear_spread = _wear_spread_profile(c.paths, amplitudes, grid, used_model, estimates, estimate)
    held = _held_scan(c.paths, amplitudes, grid, used_model, "growth_scale" in free)
    if wear_spread["value"] > 0:  # the spread's scan; the alias is judged at spread 0 as well
        sharp = held
        c = replace(c, paths=c.paths.with_spread(wear_spread["value"]))
        spread_model = replace(used_model, wear_rate_spread=float(wear_spread["value"]))
        held = _held_scan(c.paths, amplitudes, grid, spread_model, "growth_scale" in free)
        wear_spread = {**wear_spread, "alias_at_spread_0": sharp.alias}
        if held.alias is None and sharp.alias is not None:
            held = replace(held, alias=_sharp_alias(sharp, float(grid[sharp.best]), float(grid[held.best])))
    return c, held, free, {"quiet": quiet, "estimates": estimates, "wear_spread": wear_spread}


def _interval(c: _Campaign, held: _HeldScan, free, compare_laws: bool, weigh_readings: bool) -> _Interval:
    """The proper profile near its maximum, and the 90 % interval: the wider of the profile's and the bootstrap's,
    the systematic part in quadrature, widened for the wear laws and for the reading where the data ask."""
    grid, model = c.grid, held.model
    profile_low, profile_high = held.low_hz, held.high_hz
    partial = (round(profile_low, 3), round(profile_high, 3))
    ll, nuisance_profile = _reprofile_nuisances(c.paths, c.amplitudes, grid, held.best, model, free, held.ll)
    best = held.best
    if nuisance_profile.get("applied"):  # the alias is judged on the held profile: the gains are only near the best
        best, profile_low, profile_high, _ = _summarise(grid, ll)
        nuisance_profile["partial_profile_interval_hz"] = list(partial)
        nuisance_profile["proper_profile_interval_hz"] = [round(profile_low, 3), round(profile_high, 3)]
    boot_hz, _ = bootstrap_frequencies(held.tensor, held.fine)
    ll_fine = held.tensor.sum(axis=1)  # (scales x fine f2)
    shape = profile_shape(held.fine, ll_fine.max(axis=0), boot_hz, (profile_low, profile_high), float(grid[best]))
    value = float(grid[best])
    stat_low = min(profile_low, shape["bootstrap_low_hz"])
    stat_high = max(profile_high, shape["bootstrap_high_hz"])
    systematic = _systematic_sd_hz(c.vehicle, c.paths, value)
    low_hz = value - math.hypot(value - stat_low, _Z * systematic["sd_hz"])
    high_hz = value + math.hypot(stat_high - value, _Z * systematic["sd_hz"])
    comparison, other_ll = _compare_laws(
        c.vehicle, c.measurements, c.rows, c.levels, c.wear_law, c.curve_set, grid, c.profile, c.rate, model, ll,
        compare_laws,
    )  # fmt: skip
    law_widened = _widen_for_law(comparison, low_hz, high_hz)
    if law_widened is not None:
        low_hz, high_hz = law_widened
    reading, widened = _weigh_reading(
        c.vehicle, c.measurements, c.rows, c.levels, c.wear_law, grid, c.profile, c.rate, model, held.ll,
        (value, low_hz, high_hz), weigh_readings,
    )  # fmt: skip
    if widened is not None:
        low_hz, high_hz = widened
    return _Interval(
        value, low_hz, high_hz, best, ll, profile_low, profile_high, stat_low, stat_high, systematic,
        nuisance_profile, shape, comparison, other_ll, law_widened is not None, reading,
    )  # fmt: skip


def _result(c: _Campaign, held: _HeldScan, interval: _Interval, free, found: dict, scan) -> FrequencyFit:
    """The FrequencyFit, with its checks, its campaign sizing and its refusal (None when it has none)."""
    grid, model, i = c.grid, held.model, interval
    scales, ll_fine = held.scales, held.tensor.sum(axis=1)
    efolds, drawdown = c.paths.efolds(i.value)
    ppc_table, ppc = predictive_check(model, c.amplitudes, efolds, drawdown, c.paths.speeds_kmh)
    signal = _signal(c.amplitudes, float(held.ll.max()), model, free)  # calibrated on the held profile
    information = _information(held.per_wheelset, grid, i.best, c.measurements, c.rows, c.paths)
    fit = FrequencyFit(
        value_hz=i.value,
        low_hz=i.low,
        high_hz=i.high,
        sd_hz=(i.high - i.low) / (2.0 * _Z),
        model_frequency_hz=c.model_hz,
        wear_law=c.wear_law,
        profile=_profile_table(grid, i.ll, c.wear_law, i.other_ll, i.low, i.high),
        used=_used_table(c.measurements, c.rows, c.paths, held.per_wheelset[:, i.best]),
        rejected=_rejected_table(c.rejected),
        law_comparison=i.comparison,
        alias=held.alias,
        observation=model,
        scan=scan,
        speed_profile=_profile_label(c.profile, c.levels),
        radius_loss_mm_per_10k_km=c.rate,
        growth_source=c.curve_set.note,
        source=_name(c.measurements),
        quiet_orders=found["quiet"],
        wheelset_ln_likelihood=held.per_wheelset,
        estimates=found["estimates"],
        wear_rate_spread=found["wear_spread"],
        growth_scale=growth_scale_summary(scales, ll_fine.max(axis=1), CHI2_HALF)
        if scales.size > 1
        else {"value": float(model.growth_scale), "fixed": True, "note": "held fixed (growth_scale given)"},
        interval={
            "profile_likelihood_low_hz": round(i.profile_low, 3),
            "profile_likelihood_high_hz": round(i.profile_high, 3),
            "statistical_low_hz": round(i.stat_low, 3),
            "statistical_high_hz": round(i.stat_high, 3),
            "systematic": i.systematic,
            "wear_law_widened": i.law_widened,
            "reading_widened": bool(i.reading.get("widened")),
            "nuisance_profile": i.nuisance_profile,
            "how": "statistical part: the wider of the profile-likelihood interval and the wheelset bootstrap's "
            "5-95 %; the systematic part (the window edges' detuning) added in quadrature on each side; widened "
            "to the other wear law's best f2 where the data cannot tell the laws apart, and to the other reading "
            "of the lateral modal mass's interval unless the data exclude that reading (reading)",
        },
        reading=i.reading,
        profile_shape=i.shape,
        predictive=ppc,
        predictive_table=ppc_table,
        signal=signal,
        convergence=_convergence_record(c.curve_set),
        campaign_sizing=campaign_sizing(
            len(c.rows), 0.5 * (i.stat_high - i.stat_low), _Z * i.systematic["sd_hz"], information
        ),
    )
    # the refusal reads the finished fit, so it is set on a copy rather than by mutation
    return replace(fit, refusal=_refusal(fit, grid, len(c.rows)))


def ln_likelihood_at_growth_scale(
    measurements: Measurements, vehicle: VehicleParameters, growth_scale: float, **options: Any
) -> float:
    """The profile ln L of a campaign at a growth-curve amplitude scale [-]: maximised over f2 and the other
    observation parameters with the scale held at ``growth_scale`` (1.0: the atlas's curves).

    The window width scales about as 1 / (lateral modal mass), so the ln L difference between two
    readings of the modal mass (as two growth scales) is their log likelihood ratio. ``options`` go to
    :func:`fit_frequency` (atlas, profile, wear_law, ...); the fit is not refused here.
    """
    options = {
        **options,
        "check": False,
        "compare_laws": False,
        "weigh_readings": False,
        "growth_scale": float(growth_scale),
    }
    fit = fit_frequency(measurements, vehicle, **options)
    column = f"ln_likelihood_{fit.wear_law}"
    return float(fit.profile[column].max())

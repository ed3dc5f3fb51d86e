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
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from ..atlas.store import curves_for
from ..errors import InputError
from ..fleet.defaults import RADIUS_LOSS_MM_PER_10K_KM
from ..fleet.speed import SpeedProfile
from ..parameters import VehicleParameters
from .fitting import DECISIVE_LIKELIHOOD_RATIO, FrequencyScan, _paths, blur_diameter, fit_frequency, resolve_atlas
from .measurements import Measurements

__all__ = [
    "STATED_READINGS",
    "GrowthMap",
    "GROWTH_MAPS",
    "fit_growth_map",
    "ReadingComparison",
    "reading_log_likelihoods",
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


#: Measured: :func:`fit_growth_map` of the shipped crh3-modal atlas's curves against the shipped crh3
#: atlas's, family n, law paper, all 29 detunings (a test recomputes them from the two files;
#: ``bench/lateral_modal_mass.py`` measures points at chosen detunings). Neither an amplitude scale nor a
#: stretch maps one reading onto the other near the integer (the rms are 9-21 e-folds per mm against
#: peaks of 40-75): the modal reading needs its own curves. The Table 1 reading maps to itself.
GROWTH_MAPS: tuple[GrowthMap, ...] = (
    GrowthMap("crh3-modal", 325.0, 300.0, 1, 3.63, 1.28, 9.13, 1.36, 20.33),
    GrowthMap("crh3-modal", 325.0, 250.0, 1, 3.30, 1.20, 11.28, 1.28, 20.72),
)


def _periodic(detunings: np.ndarray, values: np.ndarray, at: np.ndarray) -> np.ndarray:
    x = np.concatenate((detunings - 1.0, detunings, detunings + 1.0))
    y = np.tile(values, 3)
    return np.interp((np.asarray(at) + 0.5) % 1.0 - 0.5, x, y)


#: Candidate stretches of :func:`fit_growth_map`: 1 to 8 in steps of 0.01.
STRETCHES = np.linspace(1.0, 8.0, 701)


def fit_growth_map(
    reference_detunings, reference_efolds, detunings, efolds, *, stretches=STRETCHES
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


@dataclass(frozen=True)
class ReadingComparison:
    """Which reading of the lateral modal mass a campaign prefers.

    ``ln_likelihood``: each reading's profile maximum over f2 [-]; ``best_fixed_frequency_hz``: where
    it lies [Hz]; ``ln_likelihood_ratio``: each reading's maximum less the first's; ``preferred``: the
    reading with the largest, or None when no ratio reaches ln(DECISIVE_LIKELIHOOD_RATIO).
    """

    ln_likelihood: dict[str, float]
    best_fixed_frequency_hz: dict[str, float]
    ln_likelihood_ratio: dict[str, float]
    preferred: str | None
    wheelsets: int

    def as_dict(self) -> dict:
        """What a fit.json ``reading_comparison`` block would carry."""
        return {
            "ln_likelihood": {k: round(v, 3) for k, v in self.ln_likelihood.items()},
            "best_fixed_frequency_hz": {k: round(v, 3) for k, v in self.best_fixed_frequency_hz.items()},
            "ln_likelihood_ratio_to_first": {k: round(v, 3) for k, v in self.ln_likelihood_ratio.items()},
            "preferred": self.preferred,
            "decisive_ratio": DECISIVE_LIKELIHOOD_RATIO,
            "wheelsets": self.wheelsets,
        }


def reading_log_likelihoods(
    measurements: Measurements,
    readings: Mapping[str, VehicleParameters],
    *,
    wear_law: str = "paper",
    profile: SpeedProfile | Mapping[float, SpeedProfile] | None = None,
    radius_loss_mm_per_10k_km: float = RADIUS_LOSS_MM_PER_10K_KM,
    scan: FrequencyScan = FrequencyScan(),
    atlas="shipped",
    workers: int | None = None,
) -> ReadingComparison:
    """The profile log-likelihood over f2 of a campaign under each reading, and their ratios.

    The f2 fit (:func:`~wheelmaint.calibration.fitting.fit_frequency`) under the first reading chooses
    the wheelsets and calibrates the observation model; every other reading's curves are evaluated on
    the same wheelsets, f2 grid and observation model, so the ratios compare the readings alone.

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

    Returns
    -------
    ReadingComparison
    """
    if len(readings) < 2:
        raise InputError("comparing readings needs at least two parameter sets")
    names = list(readings)
    first = readings[names[0]]
    for name in names[1:]:
        if not math.isclose(readings[name].psi, first.psi, rel_tol=1e-6):
            raise InputError(f"reading '{name}' has another yaw angle than '{names[0]}': the wear paths would differ")

    def source(name: str):
        return atlas.get(name, "shipped") if isinstance(atlas, Mapping) else atlas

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
        workers=workers,
    )
    line_row = {int(line): i for i, line in enumerate(measurements.lines)}
    rows = [line_row[int(line)] for line in fit.used["line"]]
    grid = fit.profile["fixed_frequency_hz"].to_numpy(dtype=float)
    levels = sorted({float(v) for v in measurements.speeds_kmh[rows]})
    amplitudes = measurements.amplitudes_db[rows]
    profiles: dict[str, np.ndarray] = {names[0]: fit.wheelset_ln_likelihood.sum(axis=0)}
    for name in names[1:]:
        chosen, settings = resolve_atlas(source(name))
        curve_set = curves_for(
            readings[name], levels, wear_law=wear_law, atlas=chosen, settings=settings, workers=workers
        )
        paths = _paths(readings[name], curve_set, measurements, rows, grid, profile, radius_loss_mm_per_10k_km)
        values = paths.log_likelihood(amplitudes, grid, fit.observation)
        profiles[name] = blur_diameter(values, grid, paths.end_mm, fit.observation.diameter_sd_mm).sum(axis=0)
    best = {name: float(ll.max()) for name, ll in profiles.items()}
    where = {name: float(grid[int(np.argmax(ll))]) for name, ll in profiles.items()}
    ratio = {name: best[name] - best[names[0]] for name in names}
    ranked = sorted(best, key=lambda n: best[n], reverse=True)
    decisive = best[ranked[0]] - best[ranked[1]] >= math.log(DECISIVE_LIKELIHOOD_RATIO)
    return ReadingComparison(best, where, ratio, ranked[0] if decisive else None, len(rows))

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
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np
import pandas as pd

from ..atlas.store import CurveSet, GrowthAtlas, curves_for, load_atlas
from ..errors import InputError
from ..fleet.defaults import F2_MODEL_UNCERTAINTY, RADIUS_LOSS_MM_PER_10K_KM
from ..fleet.diameter_growth import averaged_curve
from ..fleet.loader import PLAUSIBLE
from ..fleet.speed import SpeedProfile, constant_speed
from ..laws.wear import DEFAULT_WEAR_LAW, WEAR_LAWS
from ..model.kinematics import diameter_for_order, order_ratio
from ..parameters import VehicleParameters
from ..wear.curves import DELTA_GRID, DELTA_STEP, GrowthCurve
from ..wear.growth import GrowthSettings
from .fit_checks import bootstrap_frequencies, campaign_sizing, growth_scale_summary, predictive_check, profile_shape
from .likelihood_profile import (
    _Z,
    ALIAS_SEPARATION_HZ,
    CHI2_HALF,
    CONFIDENCE,
    DECISIVE_LIKELIHOOD_RATIO,
    FrequencyScan,
    _peaks,
    _summarise,
)
from .measurements import Measurements, chronological_order
from .observation import (
    DB_PER_NEPER,
    ESTIMATED,
    PRIORS,
    ObservationModel,
    estimate_floor_mode,
    estimate_observation,
)
from .reading_check import READING_PRESETS, other_reading, reading_interval

__all__ = [
    "ALIAS_SEPARATION_HZ",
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

#: Fewest usable wheelsets a fit accepts.
MIN_WHEELSETS = 20
#: Largest accepted sd of the fit as a fraction of f2: half the model's stated uncertainty.
MAX_SD_FRACTION = 0.5 * F2_MODEL_UNCERTAINTY
#: Above this measurement noise [dB] (what the quiet orders show) a campaign is refused as too noisy.
MAX_NOISE_DB = 8.0
#: Quiet orders (for the roughness level and the noise) start at this order, and need this many values.
QUIET_FROM_ORDER = 5
QUIET_MIN_VALUES = 50
#: Below this spread of all amplitudes [dB] a campaign holds no signal (every amplitude the same).
FLAT_DB = 0.1
#: A fit that explains the data by fewer ln units than this over no growth at all is refused as no signal
#: (the look-elsewhere maximum of the scan over f2 and the growth scale on pure roughness is about 10).
NO_SIGNAL_LN_RATIO = 25.0
#: The pilot scans that profile the observation model: every PILOT_STRIDE-th f2, the diameter blurred by
#: at least PILOT_BLUR_MM, the best PILOT_MODES peaks tried, at most PILOT_ROUNDS rounds.
PILOT_STRIDE = 4
PILOT_BLUR_MM = 0.5
PILOT_MODES = 3
PILOT_ROUNDS = 4
#: The growth scale is profiled within this distance of the best f2 [Hz], at these multiples of its estimate.
FINE_HALF_WIDTH_HZ = 3.0
SCALE_FACTORS = (0.7, 0.8, 0.9, 1.0, 1.1, 1.25, 1.4)
#: The proper profile: the observation model re-estimated every REPROFILE_STEP_HZ within REPROFILE_HALF_WIDTH_HZ
#: of the best f2 [Hz].
REPROFILE_STEP_HZ = 0.5
REPROFILE_HALF_WIDTH_HZ = 1.0
#: The wheelsets' tread-wear-rate spreads profiled [-] (within PRIORS["wear_rate_spread"]), and the f2 region
#: about the pilot's best f2 they are profiled over [Hz]. A spread widens every wheelset's likelihood and can
#: merge two sub-fleets' f2 into one mode, so aliasing is judged on the profile at spread 0 as well
#: (``wear_rate_spread.alias_at_spread_0`` in fit.json).
WEAR_RATE_SPREADS = (0.0, 0.1, 0.2, 0.3, 0.45)
SPREAD_HALF_WIDTH_HZ = 1.0
#: sd of the window edges' position in detuning k n - m (the systematic part of the interval).
DETUNING_SHIFT_SD = 0.004
#: Elements per block of the vectorised likelihood (bounds the memory to some tens of MB).
_BLOCK = 400_000


# --- growth tables: the antiderivative of each order's speed-averaged curve ----------------------


@dataclass
class _FamilyTable:
    """G(delta) of each order m_min..m_max of one family at one level, on the detuning grid."""

    speed_kmh: float
    speed_ms: float
    family: int
    m_min: int
    active: np.ndarray  # (M,) the order grows in the model and is measured
    antiderivative: np.ndarray  # (M, NG + 1) G at -0.5 + i DELTA_STEP [1/mm x detuning]
    minima_at: np.ndarray  # (M, Q) detunings of the local minima of G (inf: none)
    minima: np.ndarray  # (M, Q) G there


_NG = DELTA_GRID.size


def _antiderivative(g: np.ndarray) -> np.ndarray:
    """G(delta) = integral of g from -0.5 (trapezoid), at the NG + 1 grid points -0.5 ... 0.5."""
    closed = np.concatenate((g, g[:1]))  # periodic: g(0.5) = g(-0.5)
    return np.concatenate(([0.0], np.cumsum(0.5 * (closed[1:] + closed[:-1]) * DELTA_STEP)))


def _minima(g: np.ndarray, antiderivative: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Where G has a local minimum inside (-0.5, 0.5): g crosses zero upwards."""
    i = np.flatnonzero((g[:-1] < 0) & (g[1:] >= 0)) + 1
    return DELTA_GRID[i], antiderivative[i]


def _family_table(curves: Sequence[GrowthCurve], orders: range, n_orders: int, profile: SpeedProfile) -> _FamilyTable:
    first = curves[0]
    tables, minima_at, minima, active = [], [], [], []
    cache: dict = {}
    serving = list(curves)
    for m in orders:
        averaged = averaged_curve(serving, m, profile, cache) if m <= n_orders else None
        grows = averaged is not None
        g: np.ndarray = np.zeros(_NG) if averaged is None else np.nan_to_num(averaged)
        big_g = _antiderivative(g)
        at, values = _minima(g, big_g)
        tables.append(big_g)
        minima_at.append(at)
        minima.append(values)
        active.append(grows)
    q = max(1, max(len(a) for a in minima_at))
    pad = lambda rows, fill: np.array([np.pad(r, (0, q - len(r)), constant_values=fill) for r in rows])  # noqa: E731
    return _FamilyTable(
        first.speed_kmh,
        first.speed_ms,
        first.family,
        orders.start,
        np.array(active, dtype=bool),
        np.array(tables),
        pad(minima_at, np.inf),
        pad(minima, np.inf),
    )


def _interp_rows(table: np.ndarray, rows: np.ndarray, delta: np.ndarray) -> np.ndarray:
    """table[row, .] at detuning delta in [-0.5, 0.5] (linear on the grid), elementwise."""
    position = (delta + 0.5) / DELTA_STEP
    i = np.clip(np.floor(position).astype(np.int64), 0, _NG - 1)
    t = position - i
    flat = rows * (_NG + 1) + i
    values = table.ravel()
    return values[flat] * (1.0 - t) + values[flat + 1] * t


# --- wear paths ---------------------------------------------------------------------------------


def profile_at(profile: SpeedProfile | Mapping[float, SpeedProfile] | None, level_kmh: float) -> SpeedProfile:
    """The speed profile at a level [km/h]: the one profile, the level's in a mapping, else constant speed."""
    if profile is None:
        return constant_speed()
    if isinstance(profile, SpeedProfile):
        return profile
    return profile.get(float(level_kmh), constant_speed())


def _profile_label(profile, levels: Sequence[float]) -> str:
    labels = {f"{v:g} km/h": profile_at(profile, v).label for v in levels}
    if len(set(labels.values())) == 1:
        return next(iter(labels.values()))
    return "; ".join(f"{level} {label}" for level, label in labels.items())


def start_diameters_mm(diameters_mm, km_since_reprofile, radius_loss_mm_per_10k_km: float) -> np.ndarray:
    """D0 = D + 2 q K / 1e4: the diameter at the last reprofiling [mm] from natural tread wear."""
    km = np.asarray(km_since_reprofile, dtype=float)
    return np.asarray(diameters_mm, dtype=float) + 2.0 * radius_loss_mm_per_10k_km * km / 1e4


class WearPaths:
    """The wear path of each wheelset since its reprofiling, and the model's growth along it.

    Parameters
    ----------
    vehicle
        Parameter set (kinematics: cos psi).
    curve_set
        Growth curves at every level of ``speeds_kmh`` (:func:`~wheelmaint.atlas.store.curves_for`).
    speeds_kmh, diameters_mm, km_since_reprofile
        Per wheelset: level [km/h], diameter now [mm], running since reprofiling [km].
    n_orders
        Orders 1..N are measured.
    frequency_range_hz
        (low, high): the f2 values the paths will be evaluated at [Hz] (sizes the order tables).
    profile
        How the speed is distributed about each level: one profile for all, or one per level
        (a mapping level [km/h] -> profile; levels it lacks run at constant speed). Default: constant.
    radius_loss_mm_per_10k_km
        Natural tread wear [mm of radius per 10,000 km].
    wear_rate_spread
        Relative sd of each wheelset's own tread-wear rate about ``radius_loss_mm_per_10k_km`` [-]: its
        diameter at reprofiling is uncertain by 2 q spread K / 1e4 [mm], growing with km.
        :meth:`log_likelihood` integrates it out by 3-point Gauss-Hermite quadrature (rates q (1 - sqrt 3
        spread), q, q (1 + sqrt 3 spread), weights 1/6, 2/3, 1/6: exact for a normal's moments to 5th order).
    """

    def __init__(
        self,
        vehicle: VehicleParameters,
        curve_set: CurveSet,
        speeds_kmh,
        diameters_mm,
        km_since_reprofile,
        n_orders: int,
        frequency_range_hz: tuple[float, float],
        *,
        profile: SpeedProfile | Mapping[float, SpeedProfile] | None = None,
        radius_loss_mm_per_10k_km: float = RADIUS_LOSS_MM_PER_10K_KM,
        wear_rate_spread: float = 0.0,
    ):
        self.vehicle = vehicle
        self.wear_rate_spread = float(wear_rate_spread)
        self.speeds_kmh = np.asarray(speeds_kmh, dtype=float)
        self.end_mm = np.asarray(diameters_mm, dtype=float)
        self.start_mm = start_diameters_mm(self.end_mm, km_since_reprofile, radius_loss_mm_per_10k_km)
        self._km = np.asarray(km_since_reprofile, dtype=float)
        self._rate = float(radius_loss_mm_per_10k_km)
        self._curve_set = curve_set
        self.n_orders = int(n_orders)
        self.profile = profile
        low, high = frequency_range_hz
        self.frequency_range_hz = (float(low), float(high))
        self.levels: dict[float, np.ndarray] = {}
        self.tables: dict[float, list[_FamilyTable]] = {}
        for level in np.unique(self.speeds_kmh):
            rows = np.flatnonzero(self.speeds_kmh == level)
            self.levels[float(level)] = rows
            curves = curve_set.at(float(level))
            families = sorted({c.family for c in curves})
            built = []
            for k in families:
                group = [c for c in curves if c.family == k]
                v = group[0].speed_ms
                lo = int(np.floor(k * order_ratio(vehicle, v, self.end_mm[rows].min() / 1e3, low) + 0.5))
                hi = int(np.floor(k * order_ratio(vehicle, v, self.start_mm[rows].max() / 1e3, high) + 0.5))
                built.append(_family_table(group, range(lo, hi + 1), self.n_orders, profile_at(profile, level)))
            self.tables[float(level)] = built
        self.nodes: list[tuple[float, WearPaths]] = self._spread_nodes()

    def informative(self) -> np.ndarray:
        """Per wheelset: whether it ran at all and one of its orders at some scanned f2 is measured and grows
        or decays in the model (else its likelihood is the same at every f2)."""
        out = np.zeros(self.end_mm.size, dtype=bool)
        for level, rows in self.levels.items():
            for table in self.tables[level]:
                k, v = table.family, table.speed_ms
                low = np.floor(
                    k * order_ratio(self.vehicle, v, self.end_mm[rows] / 1e3, self.frequency_range_hz[0]) + 0.5
                )
                high = np.floor(
                    k * order_ratio(self.vehicle, v, self.start_mm[rows] / 1e3, self.frequency_range_hz[1]) + 0.5
                )
                active = np.concatenate(([0], np.cumsum(table.active)))  # active orders below index i
                first = np.clip(low.astype(int) - table.m_min, 0, table.active.size)
                last = np.clip(high.astype(int) - table.m_min + 1, 0, table.active.size)
                out[rows] |= active[last] > active[first]
        return out & (self.start_mm > self.end_mm)

    def _excitation(self, table: _FamilyTable, rows: np.ndarray, f_hz: np.ndarray):
        """Yield (order, valid, E, drawdown), each (rows x f2), for the orders family k excites."""
        k, v = table.family, table.speed_ms
        kn_start = k * order_ratio(self.vehicle, v, self.start_mm[rows, None] / 1e3, f_hz[None, :])
        kn_end = k * order_ratio(self.vehicle, v, self.end_mm[rows, None] / 1e3, f_hz[None, :])
        half_c = 0.5e3 * diameter_for_order(self.vehicle, v, 1.0 / k, f_hz)[None, :]  # c / 2 [mm]
        m_low = np.floor(kn_end + 0.5).astype(np.int64)
        m_high = np.floor(kn_start + 0.5).astype(np.int64)
        count = int((m_high - m_low).max()) + 1 if m_low.size else 0
        last = table.active.size - 1
        for j in range(count):
            m = m_low + j
            index = np.clip(m - table.m_min, 0, last)
            valid = (m <= m_high) & (m - table.m_min == index) & table.active[index]  # inside the table
            hi = np.clip(kn_start - m, -0.5, 0.5)
            lo = np.clip(kn_end - m, -0.5, 0.5)
            g_hi = _interp_rows(table.antiderivative, index, hi)
            g_lo = _interp_rows(table.antiderivative, index, lo)
            lowest = np.minimum(g_hi, g_lo)
            for q in range(table.minima.shape[1]):
                at = table.minima_at[index, q]
                inside = (at > lo) & (at < hi)
                lowest = np.where(inside, np.minimum(lowest, table.minima[index, q]), lowest)
            yield m, valid, half_c * (g_hi - g_lo), half_c * (g_lo - lowest)

    def efolds(self, fixed_frequency_hz: float) -> tuple[np.ndarray, np.ndarray]:
        """(E, drawdown) [e-folds], each (wheelsets x N), of every measured order at one f2 [Hz]."""
        efolds = np.zeros((self.end_mm.size, self.n_orders))
        drawdown = np.zeros_like(efolds)
        f = np.array([float(fixed_frequency_hz)])
        for level, rows in self.levels.items():
            for table in self.tables[level]:
                for m, valid, e, d in self._excitation(table, rows, f):
                    r, _ = np.nonzero(valid)
                    efolds[rows[r], m[valid] - 1] += e[valid]
                    drawdown[rows[r], m[valid] - 1] += d[valid]
        return efolds, drawdown

    def _spread_nodes(self) -> list[tuple[float, WearPaths]]:
        """The quadrature's outer nodes (weight, paths at another wear rate); none without a spread."""
        if self.wear_rate_spread <= 0:
            return []
        nodes = []
        for z in (-math.sqrt(3.0), math.sqrt(3.0)):
            rate = self._rate * max(0.05, 1.0 + z * self.wear_rate_spread)
            paths = WearPaths(
                self.vehicle, self._curve_set, self.speeds_kmh, self.end_mm, self._km, self.n_orders,
                self.frequency_range_hz, profile=self.profile, radius_loss_mm_per_10k_km=rate,
            )  # fmt: skip
            nodes.append((1.0 / 6.0, paths))
        return nodes

    def with_spread(self, wear_rate_spread: float) -> WearPaths:
        """These paths with another wear-rate spread [-] (the same wheelsets and tables at the central rate)."""
        if wear_rate_spread == self.wear_rate_spread:
            return self
        import copy

        other = copy.copy(self)
        other.wear_rate_spread = float(wear_rate_spread)
        other.nodes = other._spread_nodes()
        return other

    def log_likelihood(
        self, amplitudes_db: np.ndarray, frequencies_hz: np.ndarray, observation: ObservationModel
    ) -> np.ndarray:
        """ln L of each wheelset's spectrum at each f2: (wheelsets x f2), amplitudes [dB re 1 um]; with a
        wear-rate spread, integrated over each wheelset's wear rate (class docstring)."""
        central = self._log_likelihood(amplitudes_db, frequencies_hz, observation)
        if not self.nodes:
            return central
        terms = [central + math.log(2.0 / 3.0)]
        for weight, paths in self.nodes:
            terms.append(paths._log_likelihood(amplitudes_db, frequencies_hz, observation) + math.log(weight))
        return np.logaddexp.reduce(np.stack(terms), axis=0)

    def _log_likelihood(
        self, amplitudes_db: np.ndarray, frequencies_hz: np.ndarray, observation: ObservationModel
    ) -> np.ndarray:
        y = np.asarray(amplitudes_db, dtype=float)
        f_all = np.asarray(frequencies_hz, dtype=float)
        base = observation.log_likelihood(y, 0.0, 0.0)  # every order at its lathe roughness
        out = np.repeat(base.sum(axis=1)[:, None], f_all.size, axis=1)
        for level, rows in self.levels.items():
            step = max(1, _BLOCK // max(1, rows.size))
            for start in range(0, f_all.size, step):
                cols = slice(start, start + step)
                f = f_all[cols]
                for table in self.tables[level]:
                    for m, valid, e, d in self._excitation(table, rows, f):
                        r, _ = np.nonzero(valid)
                        order = m[valid] - 1
                        block = np.zeros(valid.shape)
                        block[valid] = (
                            observation.log_likelihood(y[rows[r], order], e[valid], d[valid]) - base[rows[r], order]
                        )
                        out[rows, cols] += block
        return out


# --- the scan, the fit and its result ----------------------------------------------------------


@dataclass
class FrequencyFit:
    """The fitted f2 and everything it rests on.

    value_hz: the maximum of the profile likelihood [Hz]; low_hz, high_hz: its 90 % interval [Hz];
    sd_hz: the normal sd with that interval, (high - low) / 3.29 [Hz] (what the planner uses as
    value +- sd); profile: the profile table (fixed_frequency_hz, ln_likelihood_<law>,
    ln_likelihood_ratio_to_best, in_interval_90); used: one row per wheelset used; rejected: the
    rows not used and why (line, wheelset_id, reason); law_comparison: which wear law explains the
    data better, or why it was not compared; alias: the best separate f2 and its likelihood ratio
    (None when there is none within the decisive ratio); refusal: why the fit cannot single out
    one f2 (None when it can); quiet_orders: what the orders no family excites showed
    (:func:`calibrated_observation`); wheelset_ln_likelihood: ln L of each used wheelset (rows of
    ``used``) at each f2 of the profile.
    """

    value_hz: float
    low_hz: float
    high_hz: float
    sd_hz: float
    model_frequency_hz: float
    wear_law: str
    profile: pd.DataFrame = field(repr=False)
    used: pd.DataFrame = field(repr=False)
    rejected: pd.DataFrame = field(repr=False)
    law_comparison: dict = field(default_factory=dict)
    alias: dict | None = None
    refusal: str | None = None
    observation: ObservationModel = field(default_factory=ObservationModel)
    scan: FrequencyScan = field(default_factory=FrequencyScan)
    speed_profile: str = ""
    radius_loss_mm_per_10k_km: float = RADIUS_LOSS_MM_PER_10K_KM
    growth_source: str = ""
    source: str = ""
    quiet_orders: dict = field(default_factory=dict)
    wheelset_ln_likelihood: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)), repr=False)
    estimates: dict = field(default_factory=dict)
    growth_scale: dict = field(default_factory=dict)
    wear_rate_spread: dict = field(default_factory=dict)
    interval: dict = field(default_factory=dict)
    profile_shape: dict = field(default_factory=dict)
    predictive: dict = field(default_factory=dict)
    predictive_table: pd.DataFrame = field(default_factory=pd.DataFrame, repr=False)
    signal: dict = field(default_factory=dict)
    convergence: dict = field(default_factory=dict)
    campaign_sizing: dict = field(default_factory=dict)
    reading: dict = field(default_factory=dict)

    @property
    def interval_hz(self) -> tuple[float, float]:
        return (self.low_hz, self.high_hz)

    def as_dict(self) -> dict:
        """What fit.json and ``--json`` carry."""
        grid = self.profile["fixed_frequency_hz"]
        return {
            "fixed_frequency_hz": round(self.value_hz, 3),
            "fixed_frequency_low_hz": round(self.low_hz, 3),
            "fixed_frequency_high_hz": round(self.high_hz, 3),
            "fixed_frequency_sd_hz": round(self.sd_hz, 3),
            "confidence": CONFIDENCE,
            "model_frequency_hz": round(self.model_frequency_hz, 3),
            "wear_law": self.wear_law,
            "measurements_used": int(len(self.used)),
            "measurements_rejected": int(len(self.rejected)),
            "rejected": self.rejected.to_dict(orient="records"),
            "law_comparison": self.law_comparison,
            "alias": self.alias,
            "refusal": self.refusal,
            "scan": {"from_hz": float(grid.iloc[0]), "to_hz": float(grid.iloc[-1]), "step_hz": self.scan.step_hz},
            "observation_model": self.observation.as_dict(),
            "observation_estimates": self.estimates,
            "growth_scale": self.growth_scale,
            "wear_rate_spread": self.wear_rate_spread,
            "interval": self.interval,
            "reading": self.reading,
            "profile_shape": self.profile_shape,
            "predictive_check": self.predictive,
            "signal": self.signal,
            "convergence_record": self.convergence,
            "campaign_sizing": self.campaign_sizing,
            "quiet_orders": self.quiet_orders,
            "speed_profile": self.speed_profile,
            "radius_loss_mm_per_10k_km": self.radius_loss_mm_per_10k_km,
            "growth_source": self.growth_source,
            "source": self.source,
        }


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
    if wear_law not in WEAR_LAWS:
        raise InputError(f"wear law must be one of {', '.join(WEAR_LAWS)}, got {wear_law!r}")
    low, high, why = PLAUSIBLE["radius_loss_mm_per_10k_km"]
    if not low <= radius_loss_mm_per_10k_km <= high:
        raise InputError(f"radius loss {radius_loss_mm_per_10k_km:g} mm/10,000 km is not plausible ({why})")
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
    paths = _paths(vehicle, curve_set, measurements, rows, grid, profile, radius_loss_mm_per_10k_km)
    keep = paths.informative()
    for i in np.asarray(rows)[~keep]:
        rejected.append(_rejection(measurements, i, _uninformative_reason(measurements, i, radius_loss_mm_per_10k_km)))
    rows = list(np.asarray(rows)[keep])
    if not rows:
        raise InputError(f"{_name(measurements)}: no measurement can be used to fit f2 ({_first_reason(rejected)})")
    if not keep.all():  # the wear paths of the wheelsets that are left
        paths = _paths(vehicle, curve_set, measurements, rows, grid, profile, radius_loss_mm_per_10k_km)
    base = ObservationModel() if observation is None else observation
    amplitudes = measurements.amplitudes_db[rows]
    _refuse_flat(amplitudes, _name(measurements), check)
    start, quiet = calibrated_observation(paths, amplitudes, grid, base)
    quiet = {**quiet, "noise_sd_db": round(start.noise_sd_db, 3), "roughness_sd_db": start.roughness_sd_db}
    free = _free_parameters(estimate, growth_scale)
    if growth_scale is not None:
        start = replace(start, growth_scale=float(growth_scale))
    used_model, estimates = _profile_nuisances(paths, amplitudes, grid, start, free)
    wear_spread = _wear_spread_profile(paths, amplitudes, grid, used_model, estimates, estimate)
    held = _held_scan(paths, amplitudes, grid, used_model, "growth_scale" in free)
    if wear_spread["value"] > 0:  # the spread's scan; the alias is judged at spread 0 as well
        sharp = held
        paths = paths.with_spread(wear_spread["value"])
        spread_model = replace(used_model, wear_rate_spread=float(wear_spread["value"]))
        held = _held_scan(paths, amplitudes, grid, spread_model, "growth_scale" in free)
        wear_spread = {**wear_spread, "alias_at_spread_0": sharp.alias}
        if held.alias is None and sharp.alias is not None:
            held = replace(held, alias=_sharp_alias(sharp, float(grid[sharp.best]), float(grid[held.best])))
    used_model, per_wheelset, ll, best, alias = held.model, held.per_wheelset, held.ll, held.best, held.alias
    profile_low, profile_high, fine, scales, tensor = held.low_hz, held.high_hz, held.fine, held.scales, held.tensor
    ll_fine = tensor.sum(axis=1)  # (scales x fine f2)
    partial = (round(profile_low, 3), round(profile_high, 3))
    held_best = float(ll.max())  # the signal test's figure: calibrated on the profile with the model held
    held_ll = ll
    ll, nuisance_profile = _reprofile_nuisances(paths, amplitudes, grid, best, used_model, free, ll)
    if nuisance_profile.get("applied"):  # the alias is judged on the held profile: the gains are only near the best
        best, profile_low, profile_high, _ = _summarise(grid, ll)
        nuisance_profile["partial_profile_interval_hz"] = list(partial)
        nuisance_profile["proper_profile_interval_hz"] = [round(profile_low, 3), round(profile_high, 3)]
    boot_hz, _ = bootstrap_frequencies(tensor, fine)
    shape = profile_shape(fine, ll_fine.max(axis=0), boot_hz, (profile_low, profile_high), float(grid[best]))
    value = float(grid[best])
    stat_low = min(profile_low, shape["bootstrap_low_hz"])
    stat_high = max(profile_high, shape["bootstrap_high_hz"])
    systematic = _systematic_sd_hz(vehicle, paths, value)
    low_hz = value - math.hypot(value - stat_low, _Z * systematic["sd_hz"])
    high_hz = value + math.hypot(stat_high - value, _Z * systematic["sd_hz"])
    comparison, other_ll = _compare_laws(
        vehicle, measurements, rows, levels, wear_law, curve_set, grid, profile, radius_loss_mm_per_10k_km,
        used_model, ll, compare_laws,
    )  # fmt: skip
    law_widened = _widen_for_law(comparison, low_hz, high_hz)
    if law_widened is not None:
        low_hz, high_hz = law_widened
    reading = _weigh_reading(
        vehicle, measurements, rows, levels, wear_law, grid, profile, radius_loss_mm_per_10k_km, used_model,
        held_ll, (value, low_hz, high_hz), weigh_readings,
    )  # fmt: skip
    if reading.get("widened"):
        low_hz, high_hz = reading["widened_interval_hz"]
    sd = (high_hz - low_hz) / (2.0 * _Z)
    efolds, drawdown = paths.efolds(value)
    ppc_table, ppc = predictive_check(used_model, amplitudes, efolds, drawdown, paths.speeds_kmh)
    signal = _signal(amplitudes, held_best, used_model, free)
    information = _information(per_wheelset, grid, best, measurements, rows, paths)
    fit = FrequencyFit(
        value_hz=value,
        low_hz=low_hz,
        high_hz=high_hz,
        sd_hz=sd,
        model_frequency_hz=model_hz,
        wear_law=wear_law,
        profile=_profile_table(grid, ll, wear_law, other_ll, low_hz, high_hz),
        used=_used_table(measurements, rows, paths, per_wheelset[:, best]),
        rejected=_rejected_table(rejected),
        law_comparison=comparison,
        alias=alias,
        observation=used_model,
        scan=scan,
        speed_profile=_profile_label(profile, levels),
        radius_loss_mm_per_10k_km=radius_loss_mm_per_10k_km,
        growth_source=curve_set.note,
        source=_name(measurements),
        quiet_orders=quiet,
        wheelset_ln_likelihood=per_wheelset,
        estimates=estimates,
        wear_rate_spread=wear_spread,
        growth_scale=growth_scale_summary(scales, ll_fine.max(axis=1), CHI2_HALF)
        if scales.size > 1
        else {"value": float(used_model.growth_scale), "fixed": True, "note": "held fixed (growth_scale given)"},
        interval={
            "profile_likelihood_low_hz": round(profile_low, 3),
            "profile_likelihood_high_hz": round(profile_high, 3),
            "statistical_low_hz": round(stat_low, 3),
            "statistical_high_hz": round(stat_high, 3),
            "systematic": systematic,
            "wear_law_widened": law_widened is not None,
            "reading_widened": bool(reading.get("widened")),
            "nuisance_profile": nuisance_profile,
            "how": "statistical part: the wider of the profile-likelihood interval and the wheelset bootstrap's "
            "5-95 %; the systematic part (the window edges' detuning) added in quadrature on each side; widened "
            "to the other wear law's best f2 where the data cannot tell the laws apart, and to the other reading "
            "of the lateral modal mass's interval unless the data exclude that reading (reading)",
        },
        reading=reading,
        profile_shape=shape,
        predictive=ppc,
        predictive_table=ppc_table,
        signal=signal,
        convergence=_convergence_record(curve_set),
    )
    fit.campaign_sizing = campaign_sizing(
        len(rows), 0.5 * (stat_high - stat_low), _Z * systematic["sd_hz"], information
    )
    fit.refusal = _refusal(fit, grid, len(rows))
    if check and fit.refusal:
        raise InputError(f"{_name(measurements)}: {fit.refusal}")
    return fit


def ln_likelihood_at_growth_scale(
    measurements: Measurements, vehicle: VehicleParameters, growth_scale: float, **options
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


def _free_parameters(estimate: bool, growth_scale: float | None) -> tuple[str, ...]:
    if not estimate:
        return ()
    return tuple(n for n in ESTIMATED if not (n == "growth_scale" and growth_scale is not None))


def _refuse_flat(amplitudes: np.ndarray, name: str, check: bool) -> None:
    spread = float(np.std(amplitudes))
    if spread < FLAT_DB:
        raise InputError(
            f"{name}: no signal to fit f2: every amplitude is the same ({float(np.mean(amplitudes)):.2f} dB re 1 um, "
            f"spread {spread:.3f} dB): no order stands out; check the device's export"
        )


def _profile_nuisances(paths, amplitudes, grid, start: ObservationModel, free) -> tuple[ObservationModel, dict]:
    """The observation model profiled at the best f2: a coarse scan at the current model, the model estimated
    at each of its best :data:`PILOT_MODES` peaks (the one explaining the data best kept), repeated until
    the best f2 moves less than 0.5 Hz (at most :data:`PILOT_ROUNDS` times)."""
    if not free:
        return start, {"estimated": False}
    pilot = grid[::PILOT_STRIDE]
    model, previous = start, None
    history: list[float] = []
    report: dict = {}
    for _ in range(PILOT_ROUNDS):
        blur = max(model.diameter_sd_mm, PILOT_BLUR_MM)
        ll = blur_diameter(paths.log_likelihood(amplitudes, pilot, model), pilot, paths.end_mm, blur).sum(axis=0)
        chosen = None
        for f in _peaks(pilot, ll, PILOT_MODES):
            efolds, drawdown = paths.efolds(f)
            candidate, found = estimate_observation(amplitudes, efolds, drawdown, model, free=free, errors=False)
            if chosen is None or found["ln_likelihood"] > chosen[2]["ln_likelihood"]:
                chosen = (f, candidate, found)
        assert chosen is not None
        f, model, report = chosen
        if not history:  # the floor's mode, decided once at the first round's best peak
            efolds, drawdown = paths.efolds(f)
            model, report = estimate_floor_mode(amplitudes, efolds, drawdown, model, free=free, errors=False)
        history.append(round(f, 3))
        if previous is not None and abs(f - previous) < 0.5:
            break
        previous = f
    efolds, drawdown = paths.efolds(f)
    model, modes = estimate_floor_mode(amplitudes, efolds, drawdown, model, free=free, errors=False)
    model, report = estimate_observation(amplitudes, efolds, drawdown, model, free=free)  # with its errors
    report["floor_mode"] = modes["floor_mode"]
    return model, {"estimated": True, **report, "pilot_fixed_frequency_hz": history}


def _reprofile_nuisances(paths, amplitudes, grid, best: int, model: ObservationModel, free, ll: np.ndarray):
    """The profile made proper near its maximum: the observation model re-estimated at f2 points every
    :data:`REPROFILE_STEP_HZ` within :data:`REPROFILE_HALF_WIDTH_HZ` of the best f2 (warm-started from the
    neighbour nearer the best), and the gain in ln L over the model held at its estimate added to the
    profile (interpolated between the points; zero outside them)."""
    if not free:
        return ll, {"applied": False, "reason": "the observation model is held"}
    centre = float(grid[best])
    offsets = np.arange(-REPROFILE_HALF_WIDTH_HZ, REPROFILE_HALF_WIDTH_HZ + 1e-9, REPROFILE_STEP_HZ)
    points = np.clip(centre + offsets, grid[0], grid[-1])
    gains = np.zeros(points.size)
    middle = int(np.argmin(np.abs(offsets)))
    for order in (range(middle, points.size), range(middle, -1, -1)):  # outwards, each way
        current = model
        for i in order:
            efolds, drawdown = paths.efolds(float(points[i]))
            held = float(model.log_likelihood(amplitudes, efolds, drawdown).sum())
            current, found = estimate_observation(amplitudes, efolds, drawdown, current, free=free, errors=False)
            gains[i] = max(gains[i], found["ln_likelihood"] - held, 0.0)
    inside = (grid >= points[0] - 1e-9) & (grid <= points[-1] + 1e-9)
    out = ll.copy()
    out[inside] += np.interp(grid[inside], points, gains)
    return out, {
        "applied": True,
        "points_hz": [round(float(f), 3) for f in points],
        "ln_likelihood_gain": [round(float(g), 3) for g in gains],
        "how": "the observation model re-estimated at each point (warm starts outwards from the best f2); the ln "
        "likelihood gained over the model held at its estimate is added to the profile",
    }


def _wear_spread_profile(paths, amplitudes, grid, model: ObservationModel, estimates: dict, estimate: bool) -> dict:
    """The wheelsets' tread-wear-rate spread profiled jointly with f2: the profile ln L (maximised over f2
    within :data:`SPREAD_HALF_WIDTH_HZ` of the pilot's best f2, the observation model held) at each of
    :data:`WEAR_RATE_SPREADS`; its maximum is used, with its chi-squared interval (prior: PRIORS)."""
    low, high, why = PRIORS["wear_rate_spread"]
    if not estimate:
        value = float(np.clip(model.wear_rate_spread, low, high))
        return {"value": value, "fixed": True, "prior": [low, high], "note": "held (observation not estimated)"}
    pilots = estimates.get("pilot_fixed_frequency_hz") or [float(np.median(grid))]
    region = grid[np.abs(grid - pilots[-1]) <= SPREAD_HALF_WIDTH_HZ + 1e-9]
    spreads = np.asarray(WEAR_RATE_SPREADS)
    ll = np.array(
        [
            blur_diameter(
                paths.with_spread(float(v)).log_likelihood(amplitudes, region, model),
                region,
                paths.end_mm,
                model.diameter_sd_mm,
            )
            .sum(axis=0)
            .max()
            for v in spreads
        ]
    )
    summary = growth_scale_summary(spreads, ll, CHI2_HALF)
    return {
        "value": summary["value"],
        "low": summary["low"],
        "high": summary["high"],
        "at_scan_edge": summary["at_scan_edge"],
        "spreads": summary["scales"],
        "profile_ln_likelihood": summary["profile_ln_likelihood"],
        "prior": [low, high],
        "note": "relative sd of each wheelset's tread-wear rate (its diameter at reprofiling uncertain by "
        f"2 q spread K / 1e4 mm), integrated out of every wheelset's likelihood; prior: {why}",
    }


@dataclass(frozen=True)
class _HeldScan:
    """The profile over f2 with the observation model held (the growth scale profiled within
    :data:`FINE_HALF_WIDTH_HZ` of the best f2): the model at the best scale, per-wheelset and summed ln L on the
    grid, the best index, the profile interval [Hz], the alias, and the fine region's (f2, scales, ln L tensor)."""

    model: ObservationModel
    per_wheelset: np.ndarray
    ll: np.ndarray
    best: int
    low_hz: float
    high_hz: float
    alias: dict | None
    fine: np.ndarray
    scales: np.ndarray
    tensor: np.ndarray


def _held_scan(paths, amplitudes, grid, model: ObservationModel, free_scale: bool) -> _HeldScan:
    """The scan over the whole grid at ``model``, then the growth scale profiled jointly with f2 near the best."""
    per_wheelset = blur_diameter(
        paths.log_likelihood(amplitudes, grid, model), grid, paths.end_mm, model.diameter_sd_mm
    )
    ll = per_wheelset.sum(axis=0)
    best, low, high, alias = _summarise(grid, ll)
    fine, scales, tensor = _growth_scale_profile(paths, amplitudes, grid, best, model, free_scale)
    if scales.size > 1:  # in the fine region, the profile over f2 with the growth scale profiled out
        ll_fine = tensor.sum(axis=1)  # (scales x fine f2)
        model = replace(model, growth_scale=float(scales[int(np.argmax(ll_fine.max(axis=1)))]))
        inside = np.flatnonzero((grid >= fine[0] - 1e-9) & (grid <= fine[-1] + 1e-9))
        at_best_scale = np.argmax(ll_fine, axis=0)
        ll = ll.copy()
        ll[inside] = ll_fine.max(axis=0)
        per_wheelset = per_wheelset.copy()
        per_wheelset[:, inside] = tensor[at_best_scale, :, np.arange(fine.size)].T
        best, low, high, alias = _summarise(grid, ll)
    return _HeldScan(model, per_wheelset, ll, best, low, high, alias, fine, scales, tensor)


def _sharp_alias(sharp: _HeldScan, sharp_hz: float, value_hz: float) -> dict:
    """The alias found at wear-rate spread 0, as seen from the fit's f2: of that profile's two modes (its best
    and its alias), the one farther from ``value_hz``, with that profile's likelihood ratio."""
    assert sharp.alias is not None
    modes = (sharp_hz, float(sharp.alias["fixed_frequency_hz"]))
    other = max(modes, key=lambda f: abs(f - value_hz))
    return {**sharp.alias, "fixed_frequency_hz": round(other, 3), "judged_at_wear_rate_spread": 0.0,
            "modes_at_spread_0_hz": [round(f, 3) for f in sorted(modes)]}  # fmt: skip


def _growth_scale_profile(paths, amplitudes, grid, best: int, model: ObservationModel, free_scale: bool):
    """(fine f2 grid, growth scales, ln L per scale, wheelset and f2): the region within
    :data:`FINE_HALF_WIDTH_HZ` of the best f2, at the scales :data:`SCALE_FACTORS` x the estimate."""
    fine = grid[np.abs(grid - grid[best]) <= FINE_HALF_WIDTH_HZ + 1e-9]
    low, high, _ = PRIORS["growth_scale"]
    if free_scale:
        scales = np.unique(np.clip(model.growth_scale * np.asarray(SCALE_FACTORS), low, high))
    else:
        scales = np.array([model.growth_scale])
    tensor = np.stack(
        [
            blur_diameter(
                paths.log_likelihood(amplitudes, fine, replace(model, growth_scale=float(s))),
                fine,
                paths.end_mm,
                model.diameter_sd_mm,
            )
            for s in scales
        ]
    )
    return fine, scales, tensor


def _systematic_sd_hz(vehicle: VehicleParameters, paths: WearPaths, f_hz: float) -> dict:
    """The f2 uncertainty from the window edges' detuning: a shift s of the curves in k n - m moves f2 by
    f2 s / m (m the order), taken at the campaign's median order n (family n: the largest)."""
    n = order_ratio(vehicle, paths.speeds_kmh / 3.6, paths.end_mm / 1e3, f_hz)
    order = float(np.median(n))
    sd = f_hz * DETUNING_SHIFT_SD / order
    return {
        "detuning_shift_sd": DETUNING_SHIFT_SD,
        "median_order": round(order, 2),
        "sd_hz": round(sd, 4),
        "source": "the atlas's curves are measured at detunings 0.0025-0.05 apart near the integer and "
        "interpolated between: the window edges are known to about 0.004 in k n - m",
    }


def _widen_for_law(comparison: dict, low: float, high: float) -> tuple[float, float] | None:
    """The interval widened to the other law's best f2 when the data cannot tell the laws apart."""
    if not comparison.get("compared") or comparison.get("better_wear_law") is not None:
        return None
    values = list(comparison["best_fixed_frequency_hz"].values())
    new = (min(low, *values), max(high, *values))
    return new if new != (low, high) else None


def _weigh_reading(
    vehicle, measurements, rows, levels, wear_law, grid, profile, rate, model: ObservationModel,
    held_ll: np.ndarray, fitted: tuple[float, float, float], enabled: bool,
) -> dict:  # fmt: skip
    """The campaign under the other reading of the lateral modal mass, and the interval it asks for.

    The other reading's growth curves (its shipped atlas) are evaluated on the same wheelsets, f2 grid and
    observation model, with the growth scale profiled (:data:`SCALE_FACTORS` x the fit's, on the pilot grid;
    the full grid at the best), and compared by their profile maxima with the fit's own profile (observation
    model held, as here). Unless the fit's reading is preferred by at least ln :data:`DECISIVE_LIKELIHOOD_RATIO`,
    the interval is widened to cover the other reading's: its best f2 with the fit's own half-widths each side
    (statistical and systematic), and its profile-likelihood interval. A reading the data exclude leaves the
    interval as it is.
    """
    if not enabled:
        return {"weighed": False, "reason": "not asked for"}
    other = other_reading(vehicle)
    if other is None:
        return {"weighed": False, "reason": f"'{vehicle.name}' is not one of the stated readings {READING_PRESETS}"}
    from ..atlas.store import shipped_atlas

    atlas = shipped_atlas(other)
    if atlas is None or not all(atlas.covers(v, wear_law) for v in levels):
        return {"weighed": False, "reason": f"no shipped atlas of '{other.name}' covers these levels"}
    curve_set = curves_for(other, levels, wear_law=wear_law, atlas=atlas, settings=atlas.settings)
    paths = _paths(other, curve_set, measurements, rows, grid, profile, rate).with_spread(model.wear_rate_spread)
    amplitudes = measurements.amplitudes_db[rows]
    low_s, high_s, _ = PRIORS["growth_scale"]
    scales = np.unique(np.clip(model.growth_scale * np.asarray(SCALE_FACTORS), low_s, high_s))
    pilot = grid[::PILOT_STRIDE]

    def profile_at_scale(f: np.ndarray, scale: float) -> np.ndarray:
        trial = replace(model, growth_scale=float(scale))
        return blur_diameter(paths.log_likelihood(amplitudes, f, trial), f, paths.end_mm, model.diameter_sd_mm).sum(0)

    scale = float(scales[int(np.argmax([profile_at_scale(pilot, s).max() for s in scales]))])
    ll = profile_at_scale(grid, scale)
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
    return {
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


def _signal(amplitudes, best_ln_likelihood: float, model: ObservationModel, free) -> dict:
    """The profile's best ln L over the best model with no growth at all (every order its lathe roughness, the
    observation model estimated again without growth)."""
    zeros = np.zeros_like(amplitudes)
    null_free = tuple(n for n in free if n != "growth_scale")
    if null_free:
        _, found = estimate_floor_mode(amplitudes, zeros, zeros, model, free=null_free, errors=False)
        null = found["ln_likelihood"]
    else:
        null = float(model.log_likelihood(amplitudes, zeros, zeros).sum())
    fitted = float(best_ln_likelihood)
    at_floor = float(np.mean(amplitudes <= model.floor_db + 2.0 * model.noise_sd_db))
    return {
        "ln_likelihood_ratio_to_no_growth": round(fitted - null, 3),
        "threshold": NO_SIGNAL_LN_RATIO,
        "share_at_floor": round(at_floor, 4),
        "amplitude_sd_db": round(float(np.std(amplitudes)), 3),
    }


def _information(per_wheelset, grid, best: int, measurements: Measurements, rows, paths: WearPaths) -> pd.DataFrame:
    """Each used wheelset's information on f2: the curvature of its ln L at the estimate (0.2 Hz either side)."""
    k = 4
    lo, hi = max(0, best - k), min(grid.size - 1, best + k)
    h = 0.5 * (grid[hi] - grid[lo])
    curvature = per_wheelset[:, best] - 0.5 * (per_wheelset[:, lo] + per_wheelset[:, hi])
    info = np.maximum(curvature, 0.0) * 2.0 / max(h, 1e-9) ** 2
    index = np.asarray(rows, dtype=int)
    return pd.DataFrame({"speed_kmh": measurements.speeds_kmh[index], "diameter_mm": paths.end_mm, "information": info})


def _convergence_record(curve_set: CurveSet) -> dict:
    atlas = curve_set.atlas
    rows = [] if atlas is None else list(atlas.meta.get("convergence", []))
    big = [r for r in rows if abs(r.get("efolds_per_mm", 0.0)) > 1.0]
    if not big:
        return {"points": len(rows), "note": "no convergence record: the growth scale's estimate carries it"}
    relative = sum(abs(r["difference"]) for r in big) / sum(abs(r["efolds_per_mm"]) for r in big)
    return {
        "points": len(rows),
        "mean_relative_difference": round(float(relative), 4),
        "note": "re-measured atlas points under finer settings; a relative error of the curves is a growth "
        "scale, which the fit estimates (prior 0.4-2.5)",
    }


def _name(measurements: Measurements) -> str:
    return str(measurements.path) if measurements.path is not None else "measurements"


def resolve_atlas(atlas) -> tuple[GrowthAtlas | str | None, GrowthSettings | None]:
    """(atlas, growth settings) for :func:`~wheelmaint.atlas.store.curves_for`: "shipped" and None as they
    are (the package's settings), an atlas or a path loaded, with the growth settings it was measured with."""
    if atlas is None or (isinstance(atlas, str) and atlas == "shipped"):
        return atlas, None
    loaded = atlas if isinstance(atlas, GrowthAtlas) else load_atlas(atlas)
    return loaded, loaded.settings


def _model_frequency(curve_set: CurveSet, levels: Sequence[float]) -> float:
    values = [c.model_frequency_hz for v in levels for c in curve_set.at(v) if c.family == 1]
    return float(np.mean(values))


def _paths(vehicle, curve_set, measurements, rows, grid, profile, rate) -> WearPaths:
    index = np.asarray(rows, dtype=int)
    return WearPaths(
        vehicle,
        curve_set,
        measurements.speeds_kmh[index],
        measurements.diameters_mm[index],
        measurements.km_since_reprofile[index],
        measurements.n_orders,
        (float(grid[0]), float(grid[-1])),
        profile=profile,
        radius_loss_mm_per_10k_km=rate,
    )


# --- which rows are used ------------------------------------------------------------------------


def _rejection(measurements: Measurements, row: int, reason: str) -> dict:
    return {"line": int(measurements.lines[row]), "wheelset_id": str(measurements.ids[row]), "reason": reason}


def _first_reason(rejected: list[dict]) -> str:
    return rejected[0]["reason"] if rejected else "none given"


def _latest_rows(measurements: Measurements) -> tuple[list[int], list[dict]]:
    """The latest measurement of each wheelset (date order when all its rows are dated, else file order)."""
    order = chronological_order(measurements.frame)
    ids = measurements.frame["wheelset_id"].to_numpy()[order]
    last = np.ones(order.size, dtype=bool)
    last[:-1] = ids[1:] != ids[:-1]  # the order groups each wheelset's rows together, oldest first
    latest_of = dict(zip(ids[last].tolist(), order[last].tolist(), strict=True))
    rejected = [
        _rejection(
            measurements,
            int(row),
            f"superseded by the later measurement on line {measurements.lines[latest_of[ident]]} (repeated "
            "measurements of one interval share their lathe roughness: only the latest is used)",
        )
        for row, ident in zip(order[~last].tolist(), ids[~last].tolist(), strict=True)
    ]
    return sorted(order[last].tolist()), rejected


def _drop_outside_band(measurements, rows, rejected, curve_set: CurveSet):
    keep = []
    for i in rows:
        level = float(measurements.speeds_kmh[i])
        curves = curve_set.at(level)
        if curves and any(c.grows for c in curves):
            keep.append(i)
        else:
            reason = f"{level:g} km/h is outside the Hopf band: the model grows no polygon there, so the spectrum "
            rejected.append(_rejection(measurements, i, reason + "says nothing about f2"))
    return keep, rejected


def _uninformative_reason(measurements: Measurements, row: int, rate: float) -> str:
    if measurements.km_since_reprofile[row] <= 0:
        return "no running since reprofiling: the spectrum is the lathe roughness and says nothing about f2"
    return (
        f"the orders the model grows at {measurements.speeds_kmh[row]:g} km/h are not among the measured "
        f"orders 1..{measurements.n_orders}"
    )


# --- the diameter's uncertainty -----------------------------------------------------------------


def blur_diameter(per_wheelset: np.ndarray, grid: np.ndarray, diameters_mm: np.ndarray, sd_mm: float) -> np.ndarray:
    """Each wheelset's ln L over f2, marginalised over the error of its measured diameter.

    n = f2 pi D cos psi / v depends on f2 D only, so an error e of the diameter is an error
    f2 e / D of f2 for that wheelset: its likelihood over f2 is convolved with a normal of
    sd f2 sd_mm / D [Hz] (one kernel, at the mean diameter and the scan's middle; cut at 4 sd).
    """
    if sd_mm <= 0 or grid.size < 2:
        return per_wheelset
    from scipy.ndimage import convolve1d

    sd_steps = float(np.median(grid)) * sd_mm / float(np.mean(diameters_mm)) / (grid[1] - grid[0])
    half = int(math.ceil(4.0 * sd_steps))
    kernel = np.exp(-0.5 * (np.arange(-half, half + 1) / sd_steps) ** 2)
    kernel /= kernel.sum()
    top = per_wheelset.max(axis=1, keepdims=True)
    with np.errstate(divide="ignore"):
        blurred = np.log(convolve1d(np.exp(per_wheelset - top), kernel, axis=1, mode="nearest")) + top
    return np.maximum(blurred, per_wheelset + math.log(kernel[half]))  # where exp underflowed


# --- the noise the quiet orders show ------------------------------------------------------------


def calibrated_observation(
    paths: WearPaths, amplitudes_db: np.ndarray, grid: np.ndarray, model: ObservationModel
) -> tuple[ObservationModel, dict]:
    """The observation model the fit uses: ``model`` with the roughness level and noise the quiet orders show.

    Quiet orders are those no family excites at any scanned f2 (E = 0 whatever f2 is; checked every
    1 Hz, and the orders next to an excited one count as excited), from order
    :data:`QUIET_FROM_ORDER` up (orders 1-4 carry the lathe's eccentricity and ovality). Under the
    model they read N(roughness_mean_db, roughness_sd_db) plus noise. With at least
    :data:`QUIET_MIN_VALUES` of them, their median replaces ``roughness_mean_db``, and their spread
    s, from the upper half of their distribution ((75th - 50th percentile) / 0.6745: clear of the
    floor, which censors the lower tail, and hardly moved by the outlier share), raises the noise to
    sqrt(s^2 - roughness_sd_db^2) where that exceeds ``noise_sd_db``.

    Returns the model and what was found (``quiet_orders``, ``quiet_median_db``, ``quiet_spread_db``).
    """
    excited = np.zeros(amplitudes_db.shape, dtype=bool)
    every = max(1, int(round(1.0 / (grid[1] - grid[0])))) if grid.size > 1 else 1
    for f in grid[::every]:
        efolds, drawdown = paths.efolds(float(f))
        excited |= (efolds != 0) | (drawdown != 0)
    quiet = ~excited
    quiet[:, 1:] &= ~excited[:, :-1]
    quiet[:, :-1] &= ~excited[:, 1:]
    quiet[:, : QUIET_FROM_ORDER - 1] = False
    values = amplitudes_db[quiet]
    if values.size < QUIET_MIN_VALUES:
        return model, {"quiet_orders": int(values.size), "quiet_median_db": None, "quiet_spread_db": None}
    median, upper = np.percentile(values, [50.0, 75.0])
    spread = float(upper - median) / 0.6745
    noise = max(model.noise_sd_db, math.sqrt(max(0.0, spread**2 - model.roughness_sd_db**2)))
    found = {"quiet_orders": int(values.size), "quiet_median_db": float(median), "quiet_spread_db": spread}
    return replace(model, roughness_mean_db=float(median), noise_sd_db=noise), found


# --- the profile: estimate, interval, aliasing ---------------------------------------------------


def _too_few(wheelsets: int, rejected) -> str:
    return (
        f"too few usable wheelsets to fit f2: {wheelsets}, at least {MIN_WHEELSETS} are needed "
        f"({len(rejected)} measurement(s) not usable)"
    )


def _refusal(fit: FrequencyFit, grid: np.ndarray, wheelsets: int) -> str | None:
    if wheelsets < MIN_WHEELSETS:
        return _too_few(wheelsets, fit.rejected)
    noise = max(fit.observation.noise_sd_db, fit.quiet_orders.get("noise_sd_db", 0.0))
    if noise > MAX_NOISE_DB:
        return (
            f"the spectra are too noisy to fit f2: the orders no family excites scatter as with "
            f"{noise:.1f} dB of measurement noise (above {MAX_NOISE_DB:g} dB, beyond the "
            f"lathe roughness's {fit.quiet_orders.get('roughness_sd_db', fit.observation.roughness_sd_db):g} dB); "
            "check the measuring device and its units"
        )
    ratio = fit.signal.get("ln_likelihood_ratio_to_no_growth")
    flat = fit.signal.get("amplitude_sd_db", 99.0) < 3.0
    if ratio is not None and (0.0 <= ratio < NO_SIGNAL_LN_RATIO or (flat and ratio < NO_SIGNAL_LN_RATIO)):
        # a flat campaign (every order within a few dB, as at a device's floor) holds no signal, whatever
        # shape its profile takes: a multi-modal profile would be the symptom, not the diagnosis
        if fit.signal.get("share_at_floor", 0.0) > 0.95 and flat:
            what = f"every order reads at the device's floor ({fit.observation.floor_db:.1f} dB re 1 um)"
        else:
            what = "no order stands out of the lathe roughness"
        return (
            f"no signal to fit f2: {what}; the spectra are explained as well without any polygon growth "
            f"(ln likelihood ratio {ratio:.1f}, below {NO_SIGNAL_LN_RATIO:g})"
        )
    if fit.profile_shape.get("verdict") == "multimodal":
        clusters = ", ".join(
            f"{c['from_hz']:.2f}-{c['to_hz']:.2f} Hz ({100 * c['share']:.0f} %)"
            for c in fit.profile_shape["bootstrap_clusters"]
        )
        return (
            f"the likelihood profile of f2 is multi-modal: resampling the wheelsets puts the best f2 in "
            f"separate places ({clusters}); the model does not describe these spectra well enough to single out "
            "one f2"
        )
    if fit.alias is not None:
        return (
            f"f2 is aliased: {fit.value_hz:.2f} Hz and {fit.alias['fixed_frequency_hz']:.2f} Hz explain the data "
            f"nearly as well (likelihood ratio {fit.alias['likelihood_ratio']:.3g}, below "
            f"{DECISIVE_LIKELIHOOD_RATIO:g}); measure wheelsets over a wider range of diameters or at another "
            "speed level"
        )
    if ratio is not None and ratio < 0.0:
        return (
            f"no signal to fit f2: the spectra are explained better without any polygon growth than by the model's "
            f"growth at any one f2 (ln likelihood ratio {ratio:.1f}): either no order grew (pure lathe roughness) or "
            "the spectra do not follow the model (two wheelset types or f2 values in one campaign, wrong speed "
            "levels or km?)"
        )
    step = fit.scan.step_hz
    if fit.low_hz <= grid[0] + 0.5 * step or fit.high_hz >= grid[-1] - 0.5 * step:
        return (
            f"the 90 % interval of f2 ({fit.low_hz:.2f}-{fit.high_hz:.2f} Hz) reaches the edge of the scan "
            f"({grid[0]:.2f}-{grid[-1]:.2f} Hz, the model's f2 +-{100 * fit.scan.fraction:g} %): the data do not "
            "single out one f2 within it"
        )
    limit = MAX_SD_FRACTION * fit.model_frequency_hz
    if fit.sd_hz > limit:
        return (
            f"the data do not single out one f2: its 90 % interval is {fit.low_hz:.2f}-{fit.high_hz:.2f} Hz "
            f"(sd {fit.sd_hz:.2f} Hz, above {limit:.2f} Hz, half the model's own uncertainty); measure more "
            "wheelsets"
        )
    return None


# --- the wear laws ------------------------------------------------------------------------------


def _compare_laws(
    vehicle, measurements, rows, levels, wear_law, curve_set, grid, profile, rate, model, ll, enabled
) -> tuple[dict, dict[str, np.ndarray]]:
    others = [law for law in WEAR_LAWS if law != wear_law]
    atlas = curve_set.atlas
    if not enabled:
        return {"compared": False, "reason": "not asked for"}, {}
    if atlas is None or curve_set.measured:
        return {"compared": False, "reason": "the growth curves were not all from an atlas"}, {}
    missing = [law for law in others if not all(atlas.covers(v, law) for v in levels)]
    if missing:
        return {"compared": False, "reason": f"the atlas does not hold the '{missing[0]}' law at these levels"}, {}
    results = {wear_law: ll}
    for law in others:
        other_set = curves_for(vehicle, levels, wear_law=law, atlas=atlas, settings=atlas.settings)
        paths = _paths(vehicle, other_set, measurements, rows, grid, profile, rate)
        values = paths.log_likelihood(measurements.amplitudes_db[rows], grid, model)
        results[law] = blur_diameter(values, grid, paths.end_mm, model.diameter_sd_mm).sum(axis=0)
    best = {law: float(values.max()) for law, values in results.items()}
    ranked = sorted(best, key=best.get, reverse=True)  # type: ignore[arg-type]
    ratio = best[ranked[0]] - best[ranked[1]]
    decisive = ratio >= math.log(DECISIVE_LIKELIHOOD_RATIO)
    verdict = (
        f"the '{ranked[0]}' law explains the data better"
        if decisive
        else f"cannot tell the wear laws apart (likelihood ratio below {DECISIVE_LIKELIHOOD_RATIO:g})"
    )
    comparison = {
        "compared": True,
        "better_wear_law": ranked[0] if decisive else None,
        "verdict": verdict,
        "ln_likelihood_ratio": round(best[wear_law] - best[[law for law in ranked if law != wear_law][0]], 3),
        "ln_likelihood_ratio_of": f"{wear_law} over {others[0]}",
        "best_fixed_frequency_hz": {law: round(float(grid[int(np.argmax(v))]), 3) for law, v in results.items()},
    }
    return comparison, {law: v for law, v in results.items() if law != wear_law}


# --- tables -------------------------------------------------------------------------------------


def _profile_table(grid, ll, law, other_ll, low, high) -> pd.DataFrame:
    table = pd.DataFrame({"fixed_frequency_hz": grid, f"ln_likelihood_{law}": ll})
    for name, values in other_ll.items():
        table[f"ln_likelihood_{name}"] = values
    table["ln_likelihood_ratio_to_best"] = ll - ll.max()
    table["in_interval_90"] = (grid >= low) & (grid <= high)
    return table


def _used_table(measurements: Measurements, rows, paths: WearPaths, ll_best: np.ndarray) -> pd.DataFrame:
    index = np.asarray(rows, dtype=int)
    return pd.DataFrame(
        {
            "line": measurements.lines[index],
            "wheelset_id": measurements.ids[index],
            "speed_kmh": measurements.speeds_kmh[index],
            "diameter_mm": paths.end_mm,
            "diameter_at_reprofile_mm": paths.start_mm,
            "km_since_reprofile": measurements.km_since_reprofile[index],
            "ln_likelihood_at_fit": ll_best,
        }
    )


def _rejected_table(rejected: list[dict]) -> pd.DataFrame:
    table = pd.DataFrame(rejected, columns=["line", "wheelset_id", "reason"])
    return table.sort_values("line", kind="stable").reset_index(drop=True)

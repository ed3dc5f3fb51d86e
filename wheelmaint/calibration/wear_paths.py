"""The likelihood of a campaign at each f2: every wheelset's wear path and the model's growth along it.

Each wheelset measured at diameter D after K km since its reprofiling started the interval at
D0 = D + 2 q K / 1e4 [mm] (:func:`start_diameters_mm`); the e-folds each order gained along the path come from
the antiderivative of the speed-averaged growth curves (:class:`WearPaths`, the derivation in
:mod:`~wheelmaint.calibration.fitting`), and the observation model
(:class:`~wheelmaint.calibration.observation.ObservationModel`) turns them into each wheelset's ln L over the
f2 grid. :func:`blur_diameter` integrates out the measured diameter's error. Split out of ``fitting.py``
(issue 24's size targets); every name stays importable from there.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from ..atlas.store import CurveSet, GrowthAtlas, load_atlas
from ..fleet.defaults import RADIUS_LOSS_MM_PER_10K_KM
from ..fleet.diameter_growth import averaged_curve
from ..fleet.speed import SpeedProfile, constant_speed
from ..model.kinematics import diameter_for_order, order_ratio
from ..parameters import VehicleParameters
from ..wear.curves import DELTA_GRID, DELTA_STEP, GrowthCurve
from ..wear.growth import GrowthSettings
from .observation import ObservationModel

__all__ = [
    "WearPaths",
    "blur_diameter",
    "profile_at",
    "resolve_atlas",
    "start_diameters_mm",
]

#: Elements per block of the vectorised likelihood (bounds the memory to some tens of MB).
_BLOCK = 400_000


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


def start_diameters_mm(
    diameters_mm: ArrayLike, km_since_reprofile: ArrayLike, radius_loss_mm_per_10k_km: float
) -> np.ndarray:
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


def resolve_atlas(atlas: Any) -> tuple[GrowthAtlas | str | None, GrowthSettings | None]:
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

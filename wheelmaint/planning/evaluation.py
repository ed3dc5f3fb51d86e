"""What the model says at one speed level, with what is still unknown: the evaluation every table,
window and decision of a plan is read from.

For a level the evaluation holds, on a fine diameter grid, the effective growth of every order
family (:func:`~wheelmaint.fleet.diameter_growth.family_growth`, speed profile included) in each of a
set of *scenarios*: a value of the fixed frequency f2 drawn from what is known of it
(:class:`FrequencyBelief`) under a wear law (one, or several with weights). From the scenarios:

- ``p_high_now(D)``: the probability that a polygon grows at least ``risk.high_efolds_per_mm`` at
  diameter D (the fastest family);
- ``p_growth_now(D)``: the probability that one grows at all (above ``risk.medium_efolds_per_mm``);
- the **risk** at D: *high* where p_high_now >= ``risk.high_probability``, *medium* where
  p_growth_now >= it, *low* otherwise. With f2 known exactly and one law the probabilities are 0
  or 1 and this is the plain "growth above the threshold";
- the **windows**: the runs of diameters of one risk: the same evaluation, so that a wheelset
  inside a high-risk window is rated high and none outside is;
- along a wheelset's diameter path (natural wear and turnings): the e-folds gained in each
  scenario, hence the probability of growth faster than the high threshold over the path.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike

from ..fleet.defaults import F2_MODEL_UNCERTAINTY, RiskThresholds
from ..fleet.diameter_growth import DIAMETER_STEP_MM, FamilyGrowth, family_growth, family_growth_scenarios
from ..fleet.speed import SpeedProfile
from ..model.kinematics import diameter_for_order
from ..parameters import VehicleParameters
from ..wear.curves import GrowthCurve, group_curves

__all__ = [
    "FrequencyBelief",
    "Scenario",
    "ScenarioKey",
    "scenario_parts",
    "RiskWindow",
    "LevelEvaluation",
    "evaluate_level",
    "planning_grid",
    "F2_NODES",
]

#: Wheelsets per block of :meth:`LevelEvaluation.path_efolds` (a block's sums: 2,048 x 41 x 8 bytes).
_PATH_ROWS = 2048
#: Scenarios of f2: equal-weight quantiles of its normal distribution (probability resolution 1/41).
F2_NODES = 41
#: A risk band narrower than this many grid points (0.025 mm) between or beside bands of higher risk
#: joins them: it is the step where a steep growth curve crosses both thresholds.
SLIVER_POINTS = 5
_RISKS = np.array(["low", "medium", "high"], dtype=object)


@dataclass(frozen=True)
class FrequencyBelief:
    """What is known of the fixed frequency f2.

    ``value_hz``: a measured or fitted f2 (None: each level's model f2) [Hz]; ``sd_hz``: its standard
    deviation (0: known exactly) [Hz]; ``source`` says where both came from, in words.
    """

    value_hz: float | None
    sd_hz: float
    source: str

    def nodes(self) -> tuple[np.ndarray, np.ndarray]:
        """(offsets [Hz], weights) of the f2 scenarios about the nominal value; the middle one is 0."""
        if self.sd_hz <= 0:
            return np.zeros(1), np.ones(1)
        from statistics import NormalDist  # the normal quantile without scipy.special's import (0.15 s)

        q = (np.arange(F2_NODES) + 0.5) / F2_NODES
        return self.sd_hz * np.array([NormalDist().inv_cdf(p) for p in q.tolist()]), np.full(F2_NODES, 1.0 / F2_NODES)

    def nominal_at(self, model_hz: float) -> float:
        """The nominal f2 at a level whose model f2 is ``model_hz`` [Hz]."""
        return float(self.value_hz) if self.value_hz is not None else float(model_hz)

    @classmethod
    def from_inputs(cls, value_hz: float | None, sd_hz: float | None, model_hz: float) -> FrequencyBelief:
        """The belief a fleet file or command line states: a measured value (sd 0 unless given), or the
        model's f2 with the stated model uncertainty (:data:`~wheelmaint.fleet.defaults.F2_MODEL_UNCERTAINTY`)."""
        if value_hz is not None:
            sd = 0.0 if sd_hz is None else float(sd_hz)
            return cls(float(value_hz), sd, f"measured {value_hz:g} Hz, sd {sd:g} Hz")
        sd = F2_MODEL_UNCERTAINTY * model_hz if sd_hz is None else float(sd_hz)
        why = f"{100 * F2_MODEL_UNCERTAINTY:g} % model uncertainty: no measurement" if sd_hz is None else "given"
        return cls(None, sd, f"model ({model_hz:.1f} Hz), sd {sd:.1f} Hz ({why})")


@dataclass(frozen=True)
class Scenario:
    """One scenario: a wear law, a reading of the lateral modal mass and an f2 offset from the nominal
    value [Hz], with its probability. ``reading`` is the name of the parameter set of a weighed
    reading (``risk.lateral_reading_weights``), "" for the plan's own vehicle; ``vehicle`` the name of a
    vehicle scenario (``vehicle_uncertainty``, :mod:`~wheelmaint.planning.vehicle_scenarios`), "" for
    the vehicle's own values."""

    wear_law: str
    f2_offset_hz: float
    weight: float
    reading: str = ""
    vehicle: str = ""


#: A key of :func:`evaluate_level`'s curves: a wear law, or (wear law, reading) for the curves of a
#: weighed reading of the lateral modal mass (another parameter set, see ``risk.lateral_reading_weights``),
#: or (wear law, "", vehicle scenario) for a parameter set of ``vehicle_uncertainty``.
ScenarioKey = str | tuple[str, str] | tuple[str, str, str]


def scenario_parts(key: ScenarioKey) -> tuple[str, str]:
    """(wear law, reading) of a scenario key; the reading is "" for the plan's own vehicle."""
    return (key, "") if isinstance(key, str) else (key[0], key[1])


@dataclass(frozen=True)
class RiskWindow:
    """A run of diameters [from_mm, to_mm] of one risk at a level, with the family and order of the
    fastest family where the probability peaks (nominal scenario), the largest growth inside that
    is exceeded with probability ``risk.high_probability`` [1/mm] (the nominal peak growth when f2
    is known), and the largest probabilities inside."""

    speed_kmh: float
    risk: str
    from_mm: float
    to_mm: float
    family: int
    order: int
    peak_growth_efolds_per_mm: float
    peak_p_high: float
    peak_p_growth: float


@dataclass
class LevelEvaluation:
    """The model at one level over a diameter grid, in every scenario (see the module docstring).

    ``worst[s, i]``: growth of the fastest family in scenario s at grid point i (NaN where nothing
    grows); ``cumulative[s, k, i]``: the integral of family k's growth over radius from the grid's
    start; ``nominal``: the families of the nominal scenario (the main law at the nominal f2), whole.
    """

    vehicle: VehicleParameters
    speed_kmh: float
    in_band: bool
    grid_mm: np.ndarray
    scenarios: list[Scenario]
    worst: np.ndarray
    cumulative: np.ndarray
    nominal: list[FamilyGrowth]
    nominal_hz: float
    thresholds: RiskThresholds
    p_high_now: np.ndarray = field(init=False, repr=False)
    p_growth_now: np.ndarray = field(init=False, repr=False)
    risk_code: np.ndarray = field(init=False, repr=False)
    # computed once on first use: the plan reads the windows and the exposure many times
    _windows: tuple[RiskWindow, ...] | None = field(init=False, default=None, repr=False)
    _positive_cumulative: list[np.ndarray] | None = field(init=False, default=None, repr=False)
    _cumulative_rows: np.ndarray | None = field(init=False, default=None, repr=False)

    def __post_init__(self) -> None:
        w = self.weights[:, None]
        filled = np.nan_to_num(self.worst, nan=-np.inf)
        self.p_high_now = np.sum(w * (filled >= self.thresholds.high_efolds_per_mm), axis=0)
        self.p_growth_now = np.sum(w * (filled > self.thresholds.medium_efolds_per_mm), axis=0)
        q = self.thresholds.high_probability - 1e-12
        code = np.where(self.p_high_now >= q, 2, np.where(self.p_growth_now >= q, 1, 0)).astype(np.int8)
        self.risk_code = _absorb_slivers(code, SLIVER_POINTS)

    @property
    def weights(self) -> np.ndarray:
        w = np.array([s.weight for s in self.scenarios])
        return w / w.sum()

    def risk_code_of(self, keep: np.ndarray) -> np.ndarray:
        """The risk code (0 low, 1 medium, 2 high) of the grid from the scenarios where ``keep`` is
        true only (weights renormalised): e.g. the plan's own reading of the lateral modal mass."""
        w = self.weights * keep
        w = (w / w.sum())[:, None]
        filled = np.nan_to_num(self.worst, nan=-np.inf)
        p_high = np.sum(w * (filled >= self.thresholds.high_efolds_per_mm), axis=0)
        p_growth = np.sum(w * (filled > self.thresholds.medium_efolds_per_mm), axis=0)
        q = self.thresholds.high_probability - 1e-12
        code = np.where(p_high >= q, 2, np.where(p_growth >= q, 1, 0)).astype(np.int8)
        return _absorb_slivers(code, SLIVER_POINTS)

    def width_from_readings_mm(self, window: RiskWindow) -> float:
        """How much of ``window``'s width [mm] the weighed readings of the lateral modal mass add: its
        width less the part of it that is as risky under the plan's own reading alone (0 with one reading)."""
        own = np.array([s.reading == "" for s in self.scenarios])
        if own.all() or not own.any():
            return 0.0
        level = 2 if window.risk == "high" else 1
        code = self.risk_code_of(own)
        step = self.grid_mm[1] - self.grid_mm[0]
        inside = (self.grid_mm >= window.from_mm - 1e-9) & (self.grid_mm <= window.to_mm + 1e-9)
        kept = float(np.count_nonzero(inside & (code >= level))) * step
        return max(0.0, (window.to_mm - window.from_mm) - min(kept, window.to_mm - window.from_mm))

    def growth_quantile(self, q: float) -> np.ndarray:
        """The fastest family's growth exceeded with probability 1 - q at each grid point [1/mm]
        (NaN where it grows in none of the scenarios); the nominal growth when f2 is known."""
        (values,) = weighted_quantiles(np.nan_to_num(self.worst, nan=-np.inf), self.weights, [q])
        return np.where(np.isfinite(values), values, np.nan)

    # --- at wheelset diameters --------------------------------------------------------------------

    def _index(self, d_mm) -> np.ndarray:
        """Grid index of each diameter: the grid point at or below it (the risk is read grid point by
        grid point, so a wheel and the window edge it sits next to agree)."""
        step = self.grid_mm[1] - self.grid_mm[0]
        i = np.floor((np.asarray(d_mm, dtype=float) - self.grid_mm[0]) / step + 0.5)
        return np.clip(i.astype(int), 0, self.grid_mm.size - 1)

    def risk_at(self, d_mm: ArrayLike) -> np.ndarray:
        """'high', 'medium' or 'low' at diameters [mm]."""
        return _RISKS[self.risk_code[self._index(d_mm)]]

    def probabilities_at(self, d_mm: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        """(p_high_now, p_growth_now) at diameters [mm]."""
        idx = self._index(d_mm)
        return self.p_high_now[idx], self.p_growth_now[idx]

    def nominal_growth_at(self, d_mm: ArrayLike) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(growth of the fastest family [1/mm], that family, its order) in the nominal scenario."""
        d = np.asarray(d_mm, dtype=float)
        stack = np.column_stack([fg.growth_at(d) for fg in self.nominal])
        filled = np.nan_to_num(stack, nan=-np.inf)
        pick = np.argmax(filled, axis=1)
        rows = np.arange(d.size)
        family = np.array([fg.family for fg in self.nominal])[pick]
        orders = np.column_stack([fg.order_at(d) for fg in self.nominal])[rows, pick]
        return stack[rows, pick], family, orders

    def family_growth_at(self, d_mm: ArrayLike) -> dict[int, np.ndarray]:
        """Each family's growth at diameters [mm], nominal scenario [1/mm]."""
        return {fg.family: fg.growth_at(np.asarray(d_mm, dtype=float)) for fg in self.nominal}

    # --- along diameter paths ---------------------------------------------------------------------

    def family_rows(self) -> np.ndarray:
        """:attr:`cumulative` as (family, grid, scenario) (:func:`family_rows_of`), made once."""
        if self._cumulative_rows is None:
            self._cumulative_rows = family_rows_of(self.cumulative)
        return self._cumulative_rows

    def path_efolds(self, segments: Sequence[tuple[np.ndarray, np.ndarray]]) -> np.ndarray:
        """e-folds gained along a path of wear segments [(upper_mm, lower_mm), ...], per scenario.

        Returns (scenarios, wheelsets): in each scenario the most any one family gains over the
        whole path. A turning between segments starts the next segment at the turned diameter.

        A segment adds to the wheelsets that wear in it only: where its upper and lower diameters
        are equal the interpolated difference is exactly 0.0, and a running sum that starts at +0.0
        is unchanged by adding it (so the sums keep their bits). The wheelsets are taken
        :data:`_PATH_ROWS` at a time, so that a block's sums stay in the processor's cache.
        """
        n = segments[0][0].size
        ends = []
        for top, bottom in segments:
            wearing = np.flatnonzero(top != bottom)
            ends.append(
                (wearing, wearing.size == n, self._grid_position(top[wearing]), self._grid_position(bottom[wearing]))
            )
        out = np.empty((n, len(self.scenarios)))
        for a in range(0, n, _PATH_ROWS):
            b = min(a + _PATH_ROWS, n)
            parts = []
            for wearing, every, (i_top, t_top), (i_bottom, t_bottom) in ends:
                lo, hi = np.searchsorted(wearing, (a, b))
                rows = None if every else wearing[lo:hi] - a
                parts.append((rows, i_top[lo:hi], t_top[lo:hi], i_bottom[lo:hi], t_bottom[lo:hi]))
            out[a:b] = self._block_efolds(parts, b - a)
        return np.ascontiguousarray(out.T)

    def _block_efolds(self, parts: list, size: int) -> np.ndarray:
        """:meth:`path_efolds` of one block of ``size`` wheelsets: (wheelsets, scenarios)."""
        best = np.full((size, len(self.scenarios)), -np.inf)
        for table in self.family_rows():
            total = np.zeros_like(best)
            for rows, i_top, t_top, i_bottom, t_bottom in parts:
                gained = _lerp_rows(table, i_top, t_top)
                gained -= _lerp_rows(table, i_bottom, t_bottom)
                if rows is None:
                    total += gained
                else:
                    total[rows] += gained
            np.maximum(best, total, out=best)
        return best

    def _grid_position(self, d_mm) -> tuple[np.ndarray, np.ndarray]:
        """Index of the grid cell below each diameter and the fraction across it (column vector)."""
        x = np.atleast_1d(np.asarray(d_mm, dtype=float))
        step = self.grid_mm[1] - self.grid_mm[0]
        u = np.clip((x - self.grid_mm[0]) / step, 0.0, self.grid_mm.size - 1.000001)
        i = u.astype(int)
        return i, (u - i)[:, None]

    def exposure(self, upper_mm: np.ndarray, lower_mm: np.ndarray) -> np.ndarray:
        """e-folds gained where a polygon grows (growth > 0 only), fastest family, nominal scenario,
        while the wheel wears from ``upper_mm`` down to ``lower_mm`` [-]."""
        if self._positive_cumulative is None:
            self._positive_cumulative = [
                _integral(fg.diameters_mm, np.maximum(np.nan_to_num(fg.growth), 0.0)) for fg in self.nominal
            ]
        shape = np.shape(upper_mm)
        upper, lower = np.ravel(upper_mm).astype(float), np.ravel(lower_mm).astype(float)
        # each distinct diameter interpolated once (a path's diameters repeat from wheel to wheel; interp
        # reads each point alone, so its values are those of the whole arrays)
        values, where = np.unique(np.concatenate([upper, lower]), return_inverse=True)
        best = np.zeros(upper.size)
        for fg, cumulative in zip(self.nominal, self._positive_cumulative, strict=True):
            at = np.interp(values, fg.diameters_mm, cumulative)
            best = np.maximum(best, at[where[: upper.size]] - at[where[upper.size :]])
        return best.reshape(shape)

    # --- windows ----------------------------------------------------------------------------------

    def windows(self) -> list[RiskWindow]:
        """The runs of the grid with one risk (high or medium), ascending by diameter."""
        if self._windows is None:
            self._windows = tuple(self._find_windows())
        return list(self._windows)

    def _find_windows(self) -> list[RiskWindow]:
        code = self.risk_code
        change = np.flatnonzero(np.diff(code)) + 1
        starts, stops = np.concatenate(([0], change)), np.concatenate((change, [code.size]))
        _, family, orders = self.nominal_growth_at(self.grid_mm)
        quantile = self.growth_quantile(1.0 - self.thresholds.high_probability)
        out = []
        for a, b in zip(starts, stops, strict=True):
            if code[a] == 0:
                continue
            risk = "high" if code[a] == 2 else "medium"
            lo = 0.5 * (self.grid_mm[a - 1] + self.grid_mm[a]) if a > 0 else self.grid_mm[a]
            hi = 0.5 * (self.grid_mm[b - 1] + self.grid_mm[b]) if b < code.size else self.grid_mm[b - 1]
            p = (self.p_high_now if risk == "high" else self.p_growth_now)[a:b]
            peak = a + int(np.argmax(p))
            g = quantile[a:b]
            out.append(
                RiskWindow(
                    self.speed_kmh,
                    risk,
                    float(lo),
                    float(hi),
                    int(family[peak]),
                    int(orders[peak]),
                    float(np.nanmax(g)) if np.isfinite(g).any() else math.nan,
                    float(self.p_high_now[a:b].max()),
                    float(self.p_growth_now[a:b].max()),
                )
            )
        return out

    def high_intervals(self) -> np.ndarray:
        """(from, to) [mm] of the high-risk windows, as an (N, 2) array."""
        found = [(w.from_mm, w.to_mm) for w in self.windows() if w.risk == "high"]
        return np.array(found, dtype=float) if found else np.empty((0, 2))

    def centre_mm(self, family: int, order: int) -> float:
        """The diameter where k n equals ``order`` exactly at the nominal f2 (integer division) [mm]."""
        speed = self.nominal[0].curves[0].speed_ms
        return float(diameter_for_order(self.vehicle, speed, order / max(family, 1), self.nominal_hz)) * 1e3

    def centre_sd_mm(self, family: int, order: int) -> float:
        """How far an order's centre moves for one standard deviation of f2 [mm]."""
        offsets = np.array([s.f2_offset_hz for s in self.scenarios])
        sd = float(np.sqrt(np.sum(self.weights * offsets**2)))
        return self.centre_mm(family, order) * sd / self.nominal_hz


def family_rows_of(cumulative: np.ndarray) -> np.ndarray:
    """``cumulative`` (S, K, G) laid out as (K, G, S): one diameter's scenarios side by side, so an
    interpolation of one family gathers whole rows (the e-folds along paths, the interval prices)."""
    return np.ascontiguousarray(np.transpose(cumulative, (1, 2, 0)))


def _absorb_slivers(code: np.ndarray, points: int) -> np.ndarray:
    """Runs of one risk narrower than ``points`` grid points between two runs of a higher risk take the
    lower of their neighbours' (a steep growth curve crosses both thresholds within a grid step or two,
    which would otherwise list a 0.01 mm medium window beside a high one)."""
    out = code.copy()
    for a, b in _short_interior_runs(out, points):
        neighbours = min(out[a - 1], out[b])
        if neighbours > out[a]:
            out[a:b] = neighbours
    # a sliver at the start or end of a run of higher risk, next to lower risk: join the higher run
    for a, b in _short_interior_runs(out, points):
        higher = max(out[a - 1], out[b])
        if higher > out[a] and min(out[a - 1], out[b]) < out[a]:
            out[a:b] = higher
    return out


def _short_interior_runs(code: np.ndarray, points: int) -> list[tuple[int, int]]:
    """[start, stop) of the runs of one value shorter than ``points`` that touch neither end."""
    change = np.flatnonzero(np.diff(code)) + 1
    starts, stops = np.concatenate(([0], change)), np.concatenate((change, [code.size]))
    return [(a, b) for a, b in zip(starts, stops, strict=True) if b - a < points and a > 0 and b < code.size]


def _integral(d: np.ndarray, g: np.ndarray) -> np.ndarray:
    """Cumulative integral of g over radius (dr = dD / 2) along ascending diameters [-]."""
    return np.concatenate(([0.0], np.cumsum(0.25 * (g[1:] + g[:-1]) * np.diff(d))))


def evaluate_level(
    vehicle: VehicleParameters,
    level_kmh: float,
    curves_by_law: dict[ScenarioKey, list[GrowthCurve]],
    law_weights: dict[ScenarioKey, float],
    belief: FrequencyBelief,
    profile: SpeedProfile,
    thresholds: RiskThresholds,
    grid_mm: np.ndarray,
    vehicles: Mapping[ScenarioKey, VehicleParameters] | None = None,
) -> LevelEvaluation:
    """Evaluate one level over ``grid_mm`` in every scenario of f2, the wear laws, the readings of
    the lateral modal mass and the vehicle scenarios.

    ``curves_by_law`` holds each law's curves at this level, the main law first, keyed by the law or
    by (law, reading) for a weighed reading's curves (:data:`ScenarioKey`); ``law_weights`` their
    probabilities (normalised). Every key's curves share the vehicle's kinematics (diameter, yaw angle):
    readings differ in the lateral modal mass and stiffness only. A key in ``vehicles`` (a vehicle
    scenario) is read with its own parameter set's kinematics, and its f2 is the nominal f2 moved by
    the model's change in f2 from the main key's curves to its own.
    """
    offsets, f2_weights = belief.nodes()
    main = next(iter(curves_by_law))
    nominal_hz = belief.nominal_at(curves_by_law[main][0].model_frequency_hz)
    total = sum(law_weights[law] for law in curves_by_law)
    scenarios, worst, cumulative, nominal = [], [], [], []
    frequencies = nominal_hz + np.asarray(offsets, dtype=float)
    own = {} if vehicles is None else vehicles
    for key, curves in curves_by_law.items():
        law, reading = scenario_parts(key)
        groups = group_curves(curves)
        cache: dict = {}
        shift = curves[0].model_frequency_hz - curves_by_law[main][0].model_frequency_hz if key in own else 0.0
        named = key[2] if key in own else ""  # type: ignore[misc]
        moved = np.asarray(offsets, dtype=float) + shift if key in own else offsets
        scenarios += [
            Scenario(law, float(offset), law_weights[key] / total * float(w), reading, named)
            for offset, w in zip(moved, f2_weights, strict=True)
        ]
        kinematics, hz = own.get(key, vehicle), (frequencies + shift if key in own else frequencies)
        # every f2 scenario at once, one family at a time: (scenarios, grid) arrays
        growth, integral = zip(
            *(family_growth_scenarios(kinematics, g, grid_mm, hz, profile=profile, averaged_cache=cache)
              for g in groups),
            strict=True,
        )  # fmt: skip
        filled = np.nan_to_num(np.stack(growth), nan=-np.inf).max(axis=0)
        worst.append(np.where(np.isfinite(filled), filled, np.nan).astype(np.float32))
        cumulative.append(np.stack(integral, axis=1).astype(np.float32))
        if key == main:
            nominal = [
                family_growth(vehicle, g, grid_mm, profile=profile, fixed_frequency_hz=nominal_hz, averaged_cache=cache)
                for g in groups
            ]
    in_band = curves_by_law[main][0].in_band
    return LevelEvaluation(
        vehicle,
        float(level_kmh),
        in_band,
        grid_mm,
        scenarios,
        np.concatenate(worst),
        np.concatenate(cumulative),
        nominal,
        nominal_hz,
        thresholds,
    )


def planning_grid(lowest_mm: float, highest_mm: float) -> np.ndarray:
    """The diameter grid of an evaluation: the range with 15 mm either side for windows cut by it."""
    return np.arange(lowest_mm - 15.0, highest_mm + 15.0 + 0.5 * DIAMETER_STEP_MM, DIAMETER_STEP_MM)


def _lerp_rows(rows: np.ndarray, i: np.ndarray, t: np.ndarray) -> np.ndarray:
    """Rows of ``rows`` interpolated linearly between row i and i + 1 at fraction t (a new array)."""
    out = rows[i] * (1.0 - t)
    out += rows[i + 1] * t
    return out


def weighted_quantiles(values: np.ndarray, weights: np.ndarray, qs: Sequence[float]) -> list[np.ndarray]:
    """Weighted quantiles over the scenario axis (0) of ``values``: for each q, the smallest value whose
    cumulative weight reaches q."""
    if weights.size and np.all(weights == weights[0]) and not np.isnan(values).any():
        # equal weights (f2's nodes under one law): the cumulative weight after k values is the same in
        # every column, so the quantile is the k-th smallest value, found without sorting the columns
        steps = np.cumsum(weights)
        ranks = [int(np.argmax(steps >= q - 1e-12)) for q in qs]
        parted = np.partition(values, sorted(set(ranks)), axis=0)
        return [parted[k] for k in ranks]
    order = np.argsort(values, axis=0)
    sorted_values = np.take_along_axis(values, order, axis=0)
    cumulative = np.cumsum(weights[order], axis=0)
    columns = np.arange(values.shape[1])
    return [sorted_values[np.argmax(cumulative >= q - 1e-12, axis=0), columns] for q in qs]

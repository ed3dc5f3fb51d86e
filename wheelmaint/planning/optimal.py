"""Turning targets optimal over the wheel's whole life: a dynamic programme on a diameter grid.

A wheel runs in intervals of ``interval_km`` between scheduled turnings. After a turning to the target
T it wears by natural wear from T down to T - W (W the diameter an interval removes). At the end of the
interval it is turned again, to any target T' <= T - W - cut (at least the routine cut) that keeps the
next interval above the limit (T' - W >= limit), or it is replaced. What a life costs
(:class:`~wheelmaint.fleet.costs.Costs`):

- each interval: the polygon it carries (:func:`interval_costs`: the expected km above the exposure
  amplitude, and the chance that the polygon reaches the hard limit and forces a turning), and the
  diameter natural wear uses up;
- each turning: the turning and the diameter it cuts;
- the replacement: fitting, and the diameter left on the scrapped wheel.

Each new wheel repeats the life, so the quantity to minimise is the cost per km of a life (a
renewal-reward ratio), not the cost of one life, which a policy could cut by ending the life early.
:func:`solve_life_policy` finds the exact minimum on the grid by Dinkelbach's method: for a trial
rate lambda the programme V(T) = stage(T) - lambda * interval_km + min(replace, turn to the best T')
is solved backwards from the limit (one suffix minimum per state, O(grid)); lambda is then set to
the rate of the policy found, until it stops changing (it decreases monotonically and converges in a
few steps, because the policy set is finite). The expectation over the f2 scenarios (and wear laws,
readings) sits inside ``stage``: a policy that depends on the diameter only cannot learn f2 along
the life, so the expected cost of any policy is the sum of its expected stage costs.

The grid runs down from the new diameter in steps that divide W + cut exactly, so the routine policy
(always the routine cut) stays on the grid and the optimum never cuts less than the routine cut.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ..fleet.costs import Costs
from .evaluation import family_rows_of

__all__ = [
    "IntervalCosts",
    "GrowthTable",
    "interval_costs",
    "LifePolicy",
    "LifeRules",
    "solve_life_policy",
    "fixed_policy_life",
    "routine_life",
    "target_grid",
]

_GRID_STEP_MM = 0.05
_SAMPLES_PER_INTERVAL = 41
_MAX_DINKELBACH_STEPS = 60


@dataclass(frozen=True)
class IntervalCosts:
    """What one interval costs after a turning to each target [per wheelset], in expectation.

    ``target_mm`` (T,): the targets; ``exposure_km`` (T,): expected km with a polygon above the
    exposure amplitude; ``p_forced`` (T,): the probability that the polygon reaches the hard limit in
    the interval; ``polygon_eur`` (T,): both priced (exposure km, and a forced turning as a visit, a
    turning and the routine cut).
    """

    target_mm: np.ndarray
    exposure_km: np.ndarray
    p_forced: np.ndarray
    polygon_eur: np.ndarray


def target_grid(
    new_mm: float, limit_mm: float, interval_drop_mm: float, cut_mm: float, wear_rate_sd: float = 0.0
) -> np.ndarray:
    """The targets of the programme, descending from ``new_mm`` in steps near 0.05 mm that divide
    ``interval_drop_mm + cut_mm`` exactly, down to the lowest one whose interval can end at or above
    ``limit_mm`` (at the slowest wear node of ``wear_rate_sd``) [mm]."""
    stride = interval_drop_mm + cut_mm
    if stride <= 0.0:
        raise ValueError("interval drop plus routine cut must be positive")
    step = stride / max(1, round(stride / _GRID_STEP_MM))
    lowest = limit_mm + interval_drop_mm * min(f for f, _ in _lognormal_nodes(wear_rate_sd))
    count = int(math.floor((new_mm - lowest) / step + 1e-9)) + 1
    return new_mm - step * np.arange(max(count, 0))


def interval_costs(
    target_mm: np.ndarray,
    grid_mm: np.ndarray,
    cumulative: np.ndarray,
    weights: np.ndarray,
    *,
    interval_drop_mm: float | np.ndarray,
    interval_km: float | np.ndarray,
    cut_mm: float,
    roughness_um: float,
    costs: Costs,
    roughness_sd_db: float = 0.0,
    wear_rate_sd: float = 0.0,
    table: GrowthTable | None = None,
) -> IntervalCosts:
    """Expected polygon cost of the interval after a turning to each target.

    Parameters
    ----------
    target_mm : (T,) targets [mm].
    grid_mm : (G,) ascending diameter grid of ``cumulative`` [mm].
    cumulative : (S, K, G) each scenario's integral over radius of family k's growth from the grid's
        start [e-folds]: a polygon of family k gains ``cumulative(upper) - cumulative(lower)`` e-folds
        while the wheel wears from ``upper`` to ``lower`` (``LevelEvaluation.cumulative``).
    weights : (S,) scenario probabilities (normalised here).
    roughness_um : the median amplitude a turning leaves [um] (the lathe roughness).
    roughness_sd_db : its lognormal spread between turnings [dB] (0: always ``roughness_um``).
    interval_drop_mm, interval_km : the interval's wear [mm] and length [km]; one for every target, or
        (T,) arrays (intervals of different lengths: ``planning/value.py`` prices a path's intervals).
    wear_rate_sd : the lognormal spread of a wheel's natural wear rate about the fleet's [-]: the
        interval then ends anywhere near ``T - interval_drop_mm``, so a target that only just clears a
        window is not rated as safe as one with room to spare.
    table : GrowthTable, optional
        ``cumulative`` laid out for pricing (:class:`GrowthTable`), for a caller that prices many blocks
        of targets on one growth table; made here by default.

    The amplitude after wearing from T to x is ``roughness_um * exp(max_k gained_k)`` (the fastest
    family; a family that decays stays below the roughness). It is sampled at 41 points over the
    interval; the exposure is the share of them above ``costs.polygon_exposure_um``, counted up to the
    first sample at the hard limit (the turning it forces removes the polygon). An interval whose
    bound on the e-folds it can gain (:meth:`GrowthTable.quiet`) keeps every sample below both
    amplitudes at the largest roughness is not sampled: its share and its forced turning are 0, as
    its samples would give.
    """
    targets = np.asarray(target_mm, dtype=float)
    drop_mm = np.broadcast_to(np.asarray(interval_drop_mm, dtype=float), targets.shape)
    length_km = np.broadcast_to(np.asarray(interval_km, dtype=float), targets.shape)
    w = np.asarray(weights, dtype=float)
    w = w / w.sum()
    fractions = np.linspace(0.0, 1.0, _SAMPLES_PER_INTERVAL)
    exposure_km = np.zeros(targets.size)
    p_forced = np.zeros(targets.size)
    table = GrowthTable.of(cumulative) if table is None else table
    roughness = [
        (math.log(roughness_um * factor), weight)
        for factor, weight in _lognormal_nodes(roughness_sd_db * math.log(10.0) / 20.0)
    ]
    lowest = min(math.log(costs.polygon_exposure_um), math.log(costs.polygon_hard_limit_um))
    shape = (targets.size, w.size)
    for wear_factor, wear_weight in _lognormal_nodes(wear_rate_sd):
        diameters = targets[:, None] - drop_mm[:, None] * wear_factor * fractions[None, :]  # (T, N)
        loud = ~table.quiet(grid_mm, diameters, lowest - max(c for c, _ in roughness))
        # (T', N, S): e-folds since the turning, fastest family, of the intervals that may reach an amplitude
        gained = _gained_efolds(grid_mm, table.rows, diameters[loud])
        for log_roughness, roughness_weight in roughness:
            exposed_share, forced = np.zeros(shape), np.zeros(shape, dtype=bool)
            exposed_share[loud], forced[loud] = _exposure_and_forced(gained, log_roughness, costs)
            weight = wear_weight * roughness_weight
            exposed = np.ascontiguousarray((exposed_share * length_km[:, None]).T)
            exposure_km += weight * (w @ exposed)
            p_forced += weight * (w @ np.ascontiguousarray(forced.T))
    forced_eur = costs.forced_turning_eur(cut_mm)
    polygon_eur = exposure_km * costs.polygon_eur_per_km + p_forced * forced_eur
    return IntervalCosts(targets, exposure_km, p_forced, polygon_eur)


#: Grid points per block of :class:`GrowthTable`'s range minimum (0.08 mm on the 0.005 mm grid).
_RANGE_BLOCK = 16
#: What the bound of :meth:`GrowthTable.quiet` allows for the rounding of the interpolation [e-folds]
#: (it is of order 1e-13 on tables of a few hundred e-folds).
_BOUND_TOLERANCE = 1e-6


@dataclass(frozen=True)
class GrowthTable:
    """A level's cumulative growth laid out for pricing many intervals: ``rows`` (K, G, S), by family
    and grid diameter (:func:`~wheelmaint.planning.evaluation.family_rows_of`), and ``minima``
    (L, K, B, S), a sparse table of its least values over blocks of :data:`_RANGE_BLOCK` grid points
    (level l: the least over 2**l blocks from each), for a bound on what an interval can gain."""

    rows: np.ndarray
    minima: np.ndarray

    @classmethod
    def of(cls, cumulative: np.ndarray) -> GrowthTable:
        """The table of ``cumulative`` (S, K, G)."""
        rows = family_rows_of(cumulative)
        k, g, s = rows.shape
        blocks = -(-g // _RANGE_BLOCK)
        padded = np.full((k, blocks * _RANGE_BLOCK, s), np.inf, dtype=rows.dtype)
        padded[:, :g] = rows
        levels = [padded.reshape(k, blocks, _RANGE_BLOCK, s).min(axis=2)]
        while 2 ** len(levels) <= blocks:
            below, half = levels[-1], 2 ** (len(levels) - 1)
            level = below.copy()  # past the end (never read): the level below's
            np.minimum(below[:, :-half], below[:, half:], out=level[:, :-half])
            levels.append(level)
        return cls(rows, np.stack(levels))

    def quiet(self, grid_mm: np.ndarray, diameters_mm: np.ndarray, headroom: float) -> np.ndarray:
        """Per interval (a row of ``diameters_mm`` (T, N), descending from its start), whether no sample
        can gain ``headroom`` e-folds or more from the start in any scenario: the start's value less the
        least grid value over every cell a sample may read (whole blocks: a lower bound) bounds each
        family's gain, up to :data:`_BOUND_TOLERANCE`."""
        start = diameters_mm[:, 0]
        first, fraction = _cells(grid_mm, start)
        last, _ = _cells(grid_mm, diameters_mm[:, -1])
        at = self.rows[:, first] * (1.0 - fraction[None, :, None]) + self.rows[:, first + 1] * fraction[None, :, None]
        low, high = last // _RANGE_BLOCK, (first + 1) // _RANGE_BLOCK
        level = np.floor(np.log2(high - low + 1)).astype(int)
        level += 2 ** (level + 1) <= high - low + 1  # log2's rounding at a power of two, either way
        level -= 2**level > high - low + 1
        least = np.minimum(self.minima[level, :, low], self.minima[level, :, high - 2**level + 1])  # (T, K, S)
        bound = (np.moveaxis(at, 0, 1) - least).max(axis=(1, 2))
        return bound + _BOUND_TOLERANCE < headroom


def _cells(grid_mm: np.ndarray, diameters_mm: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The grid cell of each diameter and the fraction across it, as :func:`_gained_efolds` reads them."""
    step = grid_mm[1] - grid_mm[0]
    u = np.clip((diameters_mm - grid_mm[0]) / step, 0.0, grid_mm.size - 1.000001)
    i = u.astype(int)
    return i, u - i


def _exposure_and_forced(gained: np.ndarray, log_roughness: float, costs: Costs) -> tuple[np.ndarray, np.ndarray]:
    """From the e-folds gained at each sample (T, N, S) of an interval started at ``exp(log_roughness)``:
    the share of the samples above the exposure amplitude up to the first at the hard limit (T, S),
    and whether any sample reaches the hard limit (T, S).

    The share is the count of such samples over N, as ``mean`` gives it (a sum of zeros and ones is
    exact); the first sample at the hard limit is found by ``argmax`` rather than a running ``or``
    along the samples (the same samples, a tenth of the time)."""
    log_amplitude = np.add(gained, log_roughness)
    at_hard = log_amplitude >= math.log(costs.polygon_hard_limit_um)
    forced = at_hard.any(axis=1)
    first = np.where(forced, np.argmax(at_hard, axis=1), gained.shape[1])  # (T, S): N where never
    counted = np.greater(log_amplitude, math.log(costs.polygon_exposure_um), out=at_hard)
    counted &= np.arange(gained.shape[1])[None, :, None] < first[:, None, :]
    return np.count_nonzero(counted, axis=1) / gained.shape[1], forced


def _lognormal_nodes(sd: float) -> list[tuple[float, float]]:
    """Three-point Gauss-Hermite nodes of a lognormal factor exp(N(0, sd)) with their weights."""
    if sd <= 0.0:
        return [(1.0, 1.0)]
    return [(math.exp(-math.sqrt(3.0) * sd), 1.0 / 6.0), (1.0, 2.0 / 3.0), (math.exp(math.sqrt(3.0) * sd), 1.0 / 6.0)]


def _gained_efolds(grid_mm: np.ndarray, family_rows: np.ndarray, diameters_mm: np.ndarray) -> np.ndarray:
    """E-folds gained from each row's first diameter to each of its diameters, by the fastest family.

    ``family_rows`` (K, G, S) is the cumulative growth by family and grid diameter
    (:func:`~wheelmaint.planning.evaluation.family_rows_of`), ``diameters_mm`` (T, N) the samples of T
    intervals, the first of each its start; returns (T, N, S): ``max_k (C_k(first) - C_k(sample))``,
    with C interpolated linearly in diameter on the grid, one family at a time (the same products and
    differences as on the whole (T, N, S, K) block, in a third of its memory).
    """
    i, t = _cells(grid_mm, diameters_mm)
    t = t[..., None]
    keep = 1.0 - t
    gained = np.empty(0)
    for k, rows in enumerate(family_rows):
        at = rows[i] * keep
        at += rows[i + 1] * t  # (T, N, S)
        np.subtract(at[:, :1, :].copy(), at, out=at)
        gained = at if k == 0 else np.maximum(gained, at, out=gained)
    return gained


@dataclass(frozen=True)
class LifePolicy:
    """A policy over a wheel's life on the target grid, with what it costs (:func:`solve_life_policy`).

    ``target_mm`` (J,): the grid, descending from the new diameter; ``choice`` (J, Q): the index of the
    next target after the interval from each target, for each node of the wear rate (-1: replaced);
    ``value_eur`` (J,): the expected cost of the rest of the life from a turning to each target, each
    km charged at ``rate_eur_per_km`` (``value_eur[0]``, a new wheel, is 0 at the optimum);
    ``cost_eur``/``km``/``exposure_km`` (J,): the expected cost, km, and km with a polygon above the
    exposure amplitude, of the rest of the life under the policy;
    ``rate_eur_per_km``: the cost per km of a life, per wheelset, ``cost_eur[0] / km[0]``.
    """

    target_mm: np.ndarray
    choice: np.ndarray
    value_eur: np.ndarray
    cost_eur: np.ndarray
    km: np.ndarray
    exposure_km: np.ndarray
    rate_eur_per_km: float
    wear_nodes: tuple[tuple[float, float], ...]
    rules: LifeRules
    costs: Costs

    def next_target_mm(self, pre_mm: np.ndarray) -> np.ndarray:
        """The best target for wheels whose diameter at the coming turning is ``pre_mm`` (NaN: replace).

        The candidates are the routine target ``pre - cut`` itself (its value interpolated on the grid,
        so a wheel off the grid is not cut deeper than the routine for the grid's sake) and every grid
        target below it. For a bogie or a car turned to one common target, pass the group's lowest
        diameter: the sum of the mates' costs differs from one wheel's only by terms that do not depend
        on the target.
        """
        pre = np.atleast_1d(np.asarray(pre_mm, dtype=float))
        p = self.costs.diameter_eur_per_mm
        turn = self.value_eur - p * self.target_mm  # (J,), descending targets
        best_from = _suffix_argmin(turn)
        routine = pre - self.rules.cut_mm
        first = _first_at_or_below(self.target_mm, routine)
        on_grid = first < self.target_mm.size
        j = best_from[np.minimum(first, self.target_mm.size - 1)]
        grid_turn = np.where(on_grid, turn[j], np.inf)
        routine_ok = routine >= self.target_mm[-1] - 1e-9
        routine_value = np.interp(-routine, -self.target_mm, self.value_eur)
        routine_turn = np.where(routine_ok, routine_value - p * routine, np.inf)
        target = np.where(routine_turn <= grid_turn, routine, self.target_mm[j])
        turn_cost = self.costs.wheelset_turning_eur + p * pre + np.minimum(routine_turn, grid_turn)
        replace_cost = self.costs.replacement_eur + p * (pre - self.rules.limit_mm)
        return np.where(np.isfinite(turn_cost) & (turn_cost <= replace_cost), target, np.nan)

    def nominal_path(self) -> list[float]:
        """The targets a new wheel follows when it wears at exactly the nominal rate [mm]."""
        q = int(np.argmin([abs(f - 1.0) for f, _ in self.wear_nodes]))
        path, j = [], 0
        while j >= 0:
            path.append(float(self.target_mm[j]))
            j = int(self.choice[j, q])
        return path


def _first_at_or_below(descending: np.ndarray, x) -> np.ndarray:
    """Index of the first entry of a descending grid at or below x (len(grid) where none is)."""
    return np.searchsorted(-descending, -np.asarray(x, dtype=float) - 1e-9, side="left")


def _suffix_argmin(values: np.ndarray) -> np.ndarray:
    """For each i, the index of the smallest of values[i:] (the first one on ties, within rounding)."""
    out = np.empty(values.size, dtype=int)
    best = values.size - 1
    for i in range(values.size - 1, -1, -1):
        if values[i] <= values[best] + 1e-12 * (1.0 + abs(values[i])):
            best = i
        out[i] = best
    return out


def _programme(
    polygon: IntervalCosts,
    rules: LifeRules,
    costs: Costs,
    rate_eur_per_km: float,
    target_of: Callable[[float], float] | None = None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """One backward pass from the lowest target: (value at the trial rate, expected cost, expected km,
    expected km above the exposure amplitude, choice). ``target_of``: a fixed policy's target for a
    wheel at a diameter (the grid target at or below it is taken; NaN: replace) instead of the best."""
    target_mm, polygon_eur, exposure_km = polygon.target_mm, polygon.polygon_eur, polygon.exposure_km
    drop_mm, interval_km, cut_mm, limit_mm = rules.interval_drop_mm, rules.interval_km, rules.cut_mm, rules.limit_mm
    nodes = _wear_nodes(rules)
    persistent_sd = rules.wear_rate_sd if rules.wear_rate_persists else 0.0
    n = target_mm.size
    p = costs.diameter_eur_per_mm
    value, cost, km, exposed = np.empty(n), np.empty(n), np.empty(n), np.empty(n)
    choice = np.full((n, len(nodes)), -1)
    suffix_value = np.full(n + 1, math.inf)  # min over j' >= i of value[j'] - p * target[j']
    suffix_index = np.full(n + 1, -1)
    stride_mm = drop_mm + cut_mm
    for j in range(n - 1, -1, -1):
        t = target_mm[j]
        v = c = k = e = 0.0
        if persistent_sd > 0.0:
            # a wheel's wear rate persists: the spread of the wear still to come grows with the intervals left
            left = max(1.0, (t - limit_mm) / stride_mm)
            nodes = tuple(_lognormal_nodes(persistent_sd * math.sqrt(left)))
        for q, (factor, weight) in enumerate(nodes):
            drop = drop_mm * factor
            end = t - drop
            if end < limit_mm:  # reaches the limit within the interval: replaced when it does
                run = interval_km * (t - limit_mm) / drop
                step_cost = costs.replacement_eur + p * (t - limit_mm)
                v += weight * (step_cost - rate_eur_per_km * run)
                c += weight * step_cost
                k += weight * run
                continue
            replace = costs.replacement_eur + p * (end - limit_mm)
            if target_of is None:
                nxt = int(suffix_index[_first_at_or_below(target_mm, end - cut_mm)])
            else:
                wanted = min(target_of(end), end - cut_mm)
                first = int(_first_at_or_below(target_mm, wanted)) if math.isfinite(wanted) else n
                nxt = first if first < n else -1
            turn = costs.wheelset_turning_eur + p * (end - target_mm[nxt]) + value[nxt] if nxt >= 0 else math.inf
            wear = p * drop
            if nxt >= 0 and (target_of is not None or turn < replace):
                choice[j, q] = nxt
                v += weight * (wear - rate_eur_per_km * interval_km + turn)
                c += weight * (wear + costs.wheelset_turning_eur + p * (end - target_mm[nxt]) + cost[nxt])
                k += weight * (interval_km + km[nxt])
                e += weight * exposed[nxt]
            else:
                v += weight * (wear - rate_eur_per_km * interval_km + replace)
                c += weight * (wear + replace)
                k += weight * interval_km
        value[j], cost[j], km[j], exposed[j] = v + polygon_eur[j], c + polygon_eur[j], k, e + exposure_km[j]
        candidate = value[j] - p * t
        # on a tie (within rounding) the larger target wins: never cut deeper for nothing
        if candidate <= suffix_value[j + 1] + 1e-12 * (1.0 + abs(candidate)):
            suffix_value[j], suffix_index[j] = candidate, j
        else:
            suffix_value[j], suffix_index[j] = suffix_value[j + 1], suffix_index[j + 1]
    return value, cost, km, exposed, choice


@dataclass(frozen=True)
class LifeRules:
    """What a wheel's life follows [mm, km]: the diameter natural wear removes in an interval
    (``interval_drop_mm``) of ``interval_km``, the routine cut, the worn-out limit, and the spread
    of the wheel's natural wear rate about the fleet's (``wear_rate_sd``, lognormal, on three
    Gauss-Hermite nodes: an interval then ends at one of three diameters, and a wheel whose interval
    would cross the limit is replaced when it reaches it).

    ``wear_rate_persists``: a wheel keeps its rate over its life, so the spread of the wear still to
    come is that of the rate times the intervals left, not of independent intervals; each interval's
    end is then spread by ``wear_rate_sd * sqrt(intervals left)``. Without it the programme spends
    the slack that a fast-wearing wheel needs at the end of its life.
    """

    interval_drop_mm: float
    interval_km: float
    cut_mm: float
    limit_mm: float
    wear_rate_sd: float = 0.0
    wear_rate_persists: bool = True


def solve_life_policy(polygon: IntervalCosts, rules: LifeRules, costs: Costs) -> LifePolicy:
    """The turning targets that minimise the expected cost per km over a wheel's life (module docstring).

    ``polygon`` must be computed on :func:`target_grid` (descending from the new diameter).
    """
    rate = 0.0
    for _ in range(_MAX_DINKELBACH_STEPS):
        out = _programme(polygon, rules, costs, rate)
        new_rate = float(out[1][0] / out[2][0])
        if abs(new_rate - rate) <= 1e-12 * max(1.0, abs(rate)):
            break
        rate = new_rate
    return _policy(polygon, rules, costs, out, new_rate)


def fixed_policy_life(
    polygon: IntervalCosts, rules: LifeRules, costs: Costs, target_of: Callable[[float], float]
) -> LifePolicy:
    """A fixed policy's life on the same grid, prices and wear nodes: at each turning the target
    ``target_of(diameter)`` (at most the routine target; the grid target at or below it; NaN or
    below the grid: replaced). Its ``rate_eur_per_km`` is what the optimum is compared with."""
    out = _programme(polygon, rules, costs, 0.0, target_of=target_of)
    return _policy(polygon, rules, costs, out, float(out[1][0] / out[2][0]))


def routine_life(polygon: IntervalCosts, rules: LifeRules, costs: Costs) -> LifePolicy:
    """The routine policy (always the routine cut) as a :func:`fixed_policy_life`."""
    return fixed_policy_life(polygon, rules, costs, lambda d: d - rules.cut_mm)


def _policy(polygon: IntervalCosts, rules: LifeRules, costs: Costs, out: tuple, rate: float) -> LifePolicy:
    value, cost, km, exposed, choice = out
    return LifePolicy(polygon.target_mm, choice, value, cost, km, exposed, rate, _wear_nodes(rules), rules, costs)


def _wear_nodes(rules: LifeRules) -> tuple[tuple[float, float], ...]:
    return tuple(_lognormal_nodes(rules.wear_rate_sd))

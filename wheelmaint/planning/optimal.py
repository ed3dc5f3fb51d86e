"""Turning targets optimal over the wheel's whole life: a dynamic programme on a diameter grid.

A wheel runs in intervals of ``interval_km`` between scheduled turnings. After a turning to the target
T it wears by natural wear from T down to T - W (W the diameter an interval removes). At the end of the
interval it is turned again, to any target T' <= T - W - cut (at least the routine cut) that keeps the
next interval above the limit (T' - W >= limit), or it is replaced. What a life costs
(:class:`~wheelmaint.planning.costs.Costs`):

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
from dataclasses import dataclass

import numpy as np

from .costs import Costs

__all__ = ["IntervalCosts", "interval_costs", "LifePolicy", "solve_life_policy", "routine_life", "target_grid"]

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


def target_grid(new_mm: float, limit_mm: float, interval_drop_mm: float, cut_mm: float) -> np.ndarray:
    """The targets of the programme, descending from ``new_mm`` to the lowest one whose interval ends at
    or above ``limit_mm``, in steps near 0.05 mm that divide ``interval_drop_mm + cut_mm`` exactly [mm]."""
    stride = interval_drop_mm + cut_mm
    if stride <= 0.0:
        raise ValueError("interval drop plus routine cut must be positive")
    step = stride / max(1, round(stride / _GRID_STEP_MM))
    lowest = limit_mm + interval_drop_mm
    count = int(math.floor((new_mm - lowest) / step + 1e-9)) + 1
    return new_mm - step * np.arange(max(count, 0))


def interval_costs(
    target_mm: np.ndarray,
    grid_mm: np.ndarray,
    cumulative: np.ndarray,
    weights: np.ndarray,
    *,
    interval_drop_mm: float,
    interval_km: float,
    cut_mm: float,
    roughness_um: float,
    costs: Costs,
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
    roughness_um : the amplitude a turning leaves [um] (the lathe roughness).

    The amplitude after wearing from T to x is ``roughness_um * exp(max_k gained_k)`` (the fastest
    family; a family that decays stays below the roughness). It is sampled at 41 points over the
    interval; the exposure is the share of them above ``costs.polygon_exposure_um``, counted up to the
    first sample at the hard limit (the turning it forces removes the polygon).
    """
    targets = np.asarray(target_mm, dtype=float)
    w = np.asarray(weights, dtype=float)
    w = w / w.sum()
    fractions = np.linspace(0.0, 1.0, _SAMPLES_PER_INTERVAL)
    diameters = targets[:, None] - interval_drop_mm * fractions[None, :]  # (T, N)
    at = _interpolate(grid_mm, cumulative, diameters.ravel()).reshape(*cumulative.shape[:2], *diameters.shape)
    gained = (at[..., :1] - at).max(axis=1)  # (S, T, N): e-folds since the turning, fastest family
    log_amplitude = math.log(roughness_um) + gained
    above_exposure = log_amplitude > math.log(costs.polygon_exposure_um)
    at_hard = log_amplitude >= math.log(costs.polygon_hard_limit_um)
    forced = at_hard.any(axis=-1)  # (S, T)
    before_forced = np.cumsum(at_hard, axis=-1) == 0
    exposure_share = (above_exposure & before_forced).mean(axis=-1)
    exposure_km = w @ (exposure_share * interval_km)
    p_forced = w @ forced
    forced_eur = costs.lathe_visit_eur + costs.wheelset_turning_eur + cut_mm * costs.diameter_eur_per_mm
    polygon_eur = exposure_km * costs.polygon_eur_per_km + p_forced * forced_eur
    return IntervalCosts(targets, exposure_km, p_forced, polygon_eur)


def _interpolate(grid_mm: np.ndarray, cumulative: np.ndarray, d_mm: np.ndarray) -> np.ndarray:
    """``cumulative`` (S, K, G) interpolated linearly in diameter at ``d_mm`` -> (S, K, len(d_mm))."""
    step = grid_mm[1] - grid_mm[0]
    u = np.clip((d_mm - grid_mm[0]) / step, 0.0, grid_mm.size - 1.000001)
    i = u.astype(int)
    t = u - i
    return cumulative[..., i] * (1.0 - t) + cumulative[..., i + 1] * t


@dataclass(frozen=True)
class LifePolicy:
    """The optimal policy over a wheel's life on the target grid (:func:`solve_life_policy`).

    ``target_mm`` (J,): the grid, descending from the new diameter; ``next_index`` (J,): the index of
    the next target after the interval from each target (-1: replace at the end of that interval);
    ``value_eur`` (J,): the cost of the rest of the life from a turning to each target, each km
    charged at ``rate_eur_per_km`` (so ``value_eur[0]``, a new wheel, is 0 at the optimum);
    ``rate_eur_per_km``: the cost per km of a life under the policy, per wheelset.
    """

    target_mm: np.ndarray
    next_index: np.ndarray
    value_eur: np.ndarray
    rate_eur_per_km: float
    stage_eur: np.ndarray
    interval_drop_mm: float
    interval_km: float
    cut_mm: float
    limit_mm: float
    costs: Costs

    def next_target_mm(self, pre_mm: np.ndarray) -> np.ndarray:
        """The best target for wheels whose diameter at the coming turning is ``pre_mm`` (NaN: replace).

        For a bogie or a car turned to one common target, pass the group's lowest diameter: the sum of
        the mates' costs differs from one wheel's only by terms that do not depend on the target.
        """
        pre = np.atleast_1d(np.asarray(pre_mm, dtype=float))
        p = self.costs.diameter_eur_per_mm
        turn = self.value_eur - p * self.target_mm  # (J,), descending targets
        best_from = _suffix_argmin(turn)
        first = np.searchsorted(-self.target_mm, -(pre - self.cut_mm) - 1e-9, side="left")
        feasible = first < self.target_mm.size
        j = best_from[np.minimum(first, self.target_mm.size - 1)]
        turn_cost = self.costs.wheelset_turning_eur + p * pre + turn[j]
        replace_cost = self.costs.replacement_eur + p * (pre - self.limit_mm)
        return np.where(feasible & (turn_cost <= replace_cost), self.target_mm[j], np.nan)

    def life(self, start_index: int = 0) -> tuple[list[float], float, float]:
        """The targets a wheel turned to ``target_mm[start_index]`` follows, its cost [EUR] and km."""
        path, cost, j = [], 0.0, start_index
        while j >= 0:
            path.append(float(self.target_mm[j]))
            cost += float(self.stage_eur[j])
            nxt = int(self.next_index[j])
            cost += _transition_eur(self, j, nxt)
            j = nxt
        return path, cost, len(path) * self.interval_km


def _transition_eur(policy: LifePolicy, j: int, nxt: int) -> float:
    end = policy.target_mm[j] - policy.interval_drop_mm
    p = policy.costs.diameter_eur_per_mm
    if nxt < 0:
        return policy.costs.replacement_eur + p * (end - policy.limit_mm)
    return policy.costs.wheelset_turning_eur + p * (end - policy.target_mm[nxt])


def _suffix_argmin(values: np.ndarray) -> np.ndarray:
    """For each i, the index of the smallest of values[i:] (the first one on ties)."""
    out = np.empty(values.size, dtype=int)
    best = values.size - 1
    for i in range(values.size - 1, -1, -1):
        if values[i] <= values[best]:
            best = i
        out[i] = best
    return out


def _programme(stage_eur: np.ndarray, target_mm: np.ndarray, rate: float, stride: int, *, drop_mm: float,
               limit_mm: float, costs: Costs) -> tuple[np.ndarray, np.ndarray]:  # fmt: skip
    """Solve V for one trial rate, backwards from the lowest target: (value, next index)."""
    n = target_mm.size
    p = costs.diameter_eur_per_mm
    value = np.empty(n)
    nxt = np.full(n, -1)
    best_turn, best_index = math.inf, -1  # min over j' >= j + stride of value[j'] - p * target[j']
    for j in range(n - 1, -1, -1):
        k = j + stride
        if k < n:
            candidate = value[k] - p * target_mm[k]
            if candidate <= best_turn:
                best_turn, best_index = candidate, k
        end = target_mm[j] - drop_mm
        replace = costs.replacement_eur + p * (end - limit_mm)
        turn = costs.wheelset_turning_eur + p * end + best_turn if best_index >= 0 else math.inf
        value[j] = stage_eur[j] - rate + min(replace, turn)
        nxt[j] = best_index if turn < replace else -1
    return value, nxt


def solve_life_policy(
    polygon: IntervalCosts,
    *,
    interval_drop_mm: float,
    interval_km: float,
    cut_mm: float,
    limit_mm: float,
    costs: Costs,
) -> LifePolicy:
    """The turning targets that minimise the expected cost per km over a wheel's life (module docstring).

    ``polygon`` must be computed on :func:`target_grid` (descending from the new diameter). The
    natural wear of each interval is priced with the stage, every transition by :func:`_transition_eur`.
    """
    target = polygon.target_mm
    step = target[0] - target[1] if target.size > 1 else 1.0
    stride = round((interval_drop_mm + cut_mm) / step)
    stage = polygon.polygon_eur + costs.diameter_eur_per_mm * interval_drop_mm
    rate = 0.0
    for _ in range(_MAX_DINKELBACH_STEPS):
        value, nxt = _programme(stage, target, rate * interval_km, stride, drop_mm=interval_drop_mm,
                                limit_mm=limit_mm, costs=costs)  # fmt: skip
        policy = LifePolicy(target, nxt, value, rate, stage, interval_drop_mm, interval_km, cut_mm, limit_mm, costs)
        _, cost, km = policy.life()
        new_rate = cost / km
        if abs(new_rate - rate) <= 1e-12 * max(1.0, abs(rate)):
            break
        rate = new_rate
    return LifePolicy(target, nxt, value, new_rate, stage, interval_drop_mm, interval_km, cut_mm, limit_mm, costs)


def routine_life(polygon: IntervalCosts, *, interval_drop_mm: float, interval_km: float, cut_mm: float,
                 limit_mm: float, costs: Costs) -> LifePolicy:  # fmt: skip
    """The routine policy on the same grid and prices: always the routine cut, replaced when the next
    interval would end below the limit. Its ``rate_eur_per_km`` is the baseline the optimum beats."""
    target = polygon.target_mm
    step = target[0] - target[1] if target.size > 1 else 1.0
    stride = round((interval_drop_mm + cut_mm) / step)
    index = np.arange(target.size) + stride
    nxt = np.where(index < target.size, index, -1)
    stage = polygon.polygon_eur + costs.diameter_eur_per_mm * interval_drop_mm
    policy = LifePolicy(target, nxt, np.zeros(target.size), 0.0, stage, interval_drop_mm, interval_km, cut_mm,
                        limit_mm, costs)  # fmt: skip
    _, cost, km = policy.life()
    return LifePolicy(target, nxt, np.zeros(target.size), cost / km, stage, interval_drop_mm, interval_km, cut_mm,
                      limit_mm, costs)  # fmt: skip

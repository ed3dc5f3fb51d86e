"""The plan's turning policy at a level (the fleet file's ``policy:``): which targets a turning may take,
and which high-risk windows make a wheel due off its schedule.

- ``rule`` (the default): today's rule. A turning takes the largest target at or below the routine
  one whose next interval stays out of the level's high-risk windows, and a wheel whose path would
  enter a window comes to the lathe before it (``planning/turning.py``, ``planning/path.py``).
- ``routine``: the routine cut, blind to the windows. A visit comes only where a wheel would reach
  the limit, or for a measured polygon: what a depot does without the model.
- ``optimal``: the life-optimal programme (:func:`~wheelmaint.planning.optimal.solve_life_policy`,
  solved on the level's f2 scenarios, the lathe roughness and the wear-rate spread). It is used
  **only where its predicted gain clears the guard**. A turning goes deeper than the next higher
  target only where the programme predicts a saving of at least :data:`GUARD_SHARE` of a wheel life's
  cost. That share is twice the largest out-of-sample shortfall of the programme against its own
  prediction (0.2-0.3 % of the cost per km, ``bench/policies.py``, uncalibrated fleet). Elsewhere the
  turning takes the routine cut. The windows make no wheel due off its schedule: the programme prices
  the polygon they grow (exposure, and forced turnings) instead.

Under every policy the targets go through the same turning solver, so the bogie and car limits, the
wheel limit and the visits hold as they do under the rule. A bogie's or car's wheels are turned to
each wheel's target and then brought within the limits, which pulls the higher mates down to the
lowest one's target where they differ by more. The programme is written per wheel; for a group
turned to one common target, the mates' costs differ from one wheel's only by terms that do not
depend on the target (``optimal.LifePolicy.next_target_mm``).

The programme's inputs that the paper does not give are stated in docs/decisions.md (issue 25):
:data:`ROUGHNESS_UM`, :data:`ROUGHNESS_SD_DB` and :data:`WEAR_RATE_SD`.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from ..fleet.costs import Costs
from .evaluation import LevelEvaluation
from .optimal import (
    IntervalCosts,
    LifePolicy,
    LifeRules,
    interval_costs,
    solve_life_policy,
    target_grid,
)
from .turning import best_targets, forbidden_targets

if TYPE_CHECKING:
    from ..fleet.loader import Fleet


__all__ = [
    "ROUGHNESS_UM",
    "ROUGHNESS_SD_DB",
    "WEAR_RATE_SD",
    "GUARD_SHARE",
    "LevelPolicy",
    "level_policy",
    "life_problem",
    "rule_target",
    "guarded_forbidden",
]

#: The median polygon a turning leaves [um]: the lathe roughness, the f2 fit's prior centre (-6 dB re 1 um).
ROUGHNESS_UM = 0.5
#: Its lognormal spread between turnings [dB] (the fit's prior).
ROUGHNESS_SD_DB = 5.0
#: The lognormal spread of a wheel's natural wear rate about the fleet's [-] (a choice, not a measured figure).
WEAR_RATE_SD = 0.15
#: The guard of the optimal policy: the least predicted saving, as a share of a wheel life's expected
#: cost, for which a turning goes deeper than the next higher target.
GUARD_SHARE = 0.005


@dataclass(frozen=True)
class LevelPolicy:
    """A level's turning policy as the paths take it, with the three policies' lives in the model.

    ``visit_high_mm`` (N, 2): the windows whose entry makes a wheel due off its schedule;
    ``forbidden_mm`` (M, 2) or None: the targets to avoid (None: the windows', as the rule has it);
    ``lives`` (optimal only; empty otherwise): the unguarded ``optimum`` as :class:`LifePolicy`
    (expected cost per km, km and exposure of a new wheel's life) in the programme's model at the
    fleet's prices;
    ``guard_eur``: the optimal policy's guard [EUR per wheelset].
    """

    level_kmh: float
    policy: str
    visit_high_mm: np.ndarray
    forbidden_mm: np.ndarray | None
    lives: dict[str, LifePolicy]
    guard_eur: float


def life_problem(fleet: Fleet, evaluation: LevelEvaluation, costs: Costs) -> tuple[IntervalCosts, LifeRules]:
    """The life programme of a level: each target's interval cost, and the rules a life follows."""
    t = fleet.turning
    drop = fleet.diameter_drop_per_km() * t.interval_km
    targets = target_grid(fleet.new_diameter_mm, fleet.limit_diameter_mm, drop, t.cut_mm, wear_rate_sd=WEAR_RATE_SD)
    polygon = interval_costs(
        targets,
        evaluation.grid_mm,
        evaluation.cumulative,
        evaluation.weights,
        interval_drop_mm=drop,
        interval_km=t.interval_km,
        cut_mm=t.cut_mm,
        roughness_um=ROUGHNESS_UM,
        costs=costs,
        roughness_sd_db=ROUGHNESS_SD_DB,
        wear_rate_sd=WEAR_RATE_SD,
    )
    return polygon, LifeRules(drop, t.interval_km, t.cut_mm, fleet.limit_diameter_mm, wear_rate_sd=WEAR_RATE_SD)


def rule_target(fleet: Fleet, evaluation: LevelEvaluation, drop_mm: float) -> Callable[[float], float]:
    """The rule for one wheel, as a function of its diameter at the turning [mm]: the largest target at
    or below the routine one whose next interval (``drop_mm`` of wear) stays out of the high-risk
    windows; the routine target where that would leave the next interval below the limit."""
    forbidden = forbidden_targets(evaluation.high_intervals(), drop_mm, fleet.reprofile_margin_mm)
    cut, limit = fleet.turning.cut_mm, fleet.limit_diameter_mm

    def decide(pre: float) -> float:
        own = float(best_targets(np.array([pre - cut]), forbidden)[0])
        return own if own - drop_mm >= limit else pre - cut

    return decide


def guarded_forbidden(life: LifePolicy, guard_eur: float) -> np.ndarray:
    """The targets the optimal policy avoids, as open intervals (M, 2) [mm] for ``best_targets``.

    A grid target is allowed where its value (the expected cost of the rest of the life after a
    turning to it, net of the diameter it keeps) is within ``guard_eur`` of the best value of every
    lower target. The largest allowed target at or below a wheel's routine target is then the
    programme's choice for it (``LifePolicy.next_target_mm``), kept at the routine target unless a
    deeper one saves more than the guard.
    """
    target = life.target_mm  # descending
    turn = life.value_eur - life.costs.diameter_eur_per_mm * target
    allowed = np.zeros(target.size, dtype=bool)
    best = np.inf
    for j in range(target.size - 1, -1, -1):
        if turn[j] <= best + guard_eur:
            allowed[j] = True
        best = min(best, turn[j])
    index = np.flatnonzero(allowed)
    spans = [(target[b], target[a]) for a, b in zip(index[:-1], index[1:], strict=True) if b - a > 1]
    if index.size and index[0] > 0:
        spans.append((target[index[0]], target[0] + 1.0))
    spans.sort()
    return np.array(spans, dtype=float).reshape(-1, 2)


_RECENT: list[tuple[object, object, str, LevelPolicy]] = []  # the plan and its value ask for the same levels
_RECENT_SIZE = 8


def level_policy(fleet: Fleet, evaluation: LevelEvaluation, policy: str | None = None) -> LevelPolicy:
    """The turning policy of ``fleet`` (or ``policy``) at one level (module docstring)."""
    name = fleet.policy if policy is None else policy
    for f, e, n, found in _RECENT:
        if f is fleet and e is evaluation and n == name:
            return found
    made = _level_policy(fleet, evaluation, name)
    _RECENT.append((fleet, evaluation, name, made))
    del _RECENT[:-_RECENT_SIZE]
    return made


def _level_policy(fleet, evaluation: LevelEvaluation, name: str) -> LevelPolicy:
    none = np.empty((0, 2))
    if name == "rule":
        return LevelPolicy(evaluation.speed_kmh, name, evaluation.high_intervals(), None, {}, 0.0)
    if name == "routine":
        return LevelPolicy(evaluation.speed_kmh, name, none, none, {}, 0.0)
    if name != "optimal":
        raise ValueError(f"unknown policy {name!r}")
    costs = fleet.costs
    polygon, rules = life_problem(fleet, evaluation, costs)
    optimum = solve_life_policy(polygon, rules, costs)
    guard = GUARD_SHARE * float(optimum.cost_eur[0])
    forbidden = guarded_forbidden(optimum, guard)
    lives = {"optimum": optimum}
    return LevelPolicy(evaluation.speed_kmh, name, none, forbidden, lives, guard)

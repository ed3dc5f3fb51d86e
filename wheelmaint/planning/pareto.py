"""The trade between polygon exposure and wheel diameter as a Pareto front, per speed level.

The life programme (``planning/optimal.py``) is solved for a sweep of the polygon price
(:data:`PARETO_PRICES`, EUR per wheelset-km above the exposure amplitude): each price gives the
optimum's diameter spent (mm of diameter per 10,000 km: a life's usable diameter over its km) and
its polygon exposure (km above the exposure amplitude per 10,000 km), in the programme's own model.
No policy can have both less exposure and less diameter spent than a point on the front (the
programme is exact on its grid at each price). The routine, the rule and the optimum at the fleet's
price are marked, so a depot can see what each um of polygon costs in wheel life and how far inside
the front the rule lies.

The interval costs are computed once per level: the polygon price enters them linearly
(``exposure_km * price + p_forced * forced turning``), so only the programme is solved again.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

from .evaluation import LevelEvaluation
from .optimal import IntervalCosts, LifePolicy, fixed_policy_life, routine_life, solve_life_policy
from .policy import life_problem, rule_target

if TYPE_CHECKING:
    from ..fleet.loader import Fleet
    from .planner import FleetPlan


__all__ = ["PARETO_PRICES", "ParetoFront", "pareto_front", "fronts_of"]

#: The polygon prices of the sweep [EUR per wheelset-km above the exposure amplitude].
PARETO_PRICES = (0.0, 0.005, 0.01, 0.02, 0.05, 0.1, 0.2, 0.5, 1.0, 2.0, 5.0)


@dataclass(frozen=True)
class ParetoFront:
    """One level's front: for each price of ``prices_eur_per_km``, the optimum's ``diameter_mm_per_10k_km``
    and ``exposure_km_per_10k_km``; ``marks`` the same two figures of ``routine``, ``rule`` and
    ``optimum`` (at ``price_eur_per_km``, the fleet's price)."""

    level_kmh: float
    prices_eur_per_km: tuple[float, ...]
    diameter_mm_per_10k_km: tuple[float, ...]
    exposure_km_per_10k_km: tuple[float, ...]
    marks: dict[str, tuple[float, float]]
    price_eur_per_km: float


def _figures(life: LifePolicy, usable_mm: float) -> tuple[float, float]:
    km = float(life.km[0])
    return usable_mm / km * 1e4, float(life.exposure_km[0]) / km * 1e4


def pareto_front(fleet: Fleet, evaluation: LevelEvaluation, prices: Sequence[float] = PARETO_PRICES) -> ParetoFront:
    """The front of one level at the fleet's other prices (module docstring)."""
    costs = fleet.costs
    polygon, rules = life_problem(fleet, evaluation, costs)
    usable = fleet.new_diameter_mm - fleet.limit_diameter_mm
    forced_eur = costs.forced_turning_eur(rules.cut_mm)

    def repriced(price: float):
        c = costs.with_polygon_price(price)
        eur = polygon.exposure_km * price + polygon.p_forced * forced_eur
        return IntervalCosts(polygon.target_mm, polygon.exposure_km, polygon.p_forced, eur), c

    diameter, exposure = [], []
    for price in prices:
        p, c = repriced(float(price))
        d, e = _figures(solve_life_policy(p, rules, c), usable)
        diameter.append(d)
        exposure.append(e)
    marks = {
        "routine": _figures(routine_life(polygon, rules, costs), usable),
        "rule": _figures(
            fixed_policy_life(polygon, rules, costs, rule_target(fleet, evaluation, rules.interval_drop_mm)), usable
        ),
        "optimum": _figures(solve_life_policy(polygon, rules, costs), usable),
    }
    return ParetoFront(
        float(evaluation.speed_kmh),
        tuple(float(p) for p in prices),
        tuple(diameter),
        tuple(exposure),
        marks,
        float(costs.polygon_eur_per_km),
    )


def fronts_of(result: FleetPlan) -> list[ParetoFront]:
    """Every level's front of a plan (its fleet and evaluations)."""
    return [pareto_front(result.fleet, e) for e in result.evaluations.values()]

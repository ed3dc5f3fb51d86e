"""Vehicle scenarios: the parameter sets of the fleet file's ``vehicle_uncertainty`` in the plan's risk
(issue 26, item 4; docs/decisions.md, "Issue 26, item 4").

Each parameter set of the quadrature (:func:`~wheelmaint.fleet.uncertainty.vehicle_nodes`: the
vehicle's own values, and each uncertain parameter at its two Gauss nodes) enters the evaluation as
one more scenario key ``(law, "", node name)``, the way a weighed reading of the lateral modal mass
does, with the node's probability times the law's:

- **its growth curves**: the plan's own curves of the vehicle (atlas, fast solver or wear runs, as the
  fleet file chooses) plus the change the linear-response solver computes between the node's
  parameter set and the vehicle's own, detuning by detuning: g_node = g_own + (g_fast,node -
  g_fast,own) (:func:`shifted_curves`). The atlas holds the vehicle's own values only; the
  difference of one solver's two answers carries the vehicle's effect without the solver's own
  difference from the wear runs (validated within 10 % or 0.3 e-folds/mm, docs/model.md), so the
  scenarios collapse onto the vehicle's curves as the spread goes to 0. Within 0.01 of an integer
  both fast answers are wear runs (the solver's fallback);
- **its own Hopf band**: a node outside the band at a level does not grow there (its fast curve
  says so); a node inside where the vehicle's own curve is not takes its fast curve whole;
- **its own f2**: the nominal f2 moved by the model's change in f2 between the node and the vehicle
  (:func:`~wheelmaint.planning.evaluation.evaluate_level`, ``vehicles``): the node's model f2 when f2
  is the model's, the measured or fitted value shifted by that change otherwise; and its own
  kinematics (yaw angle) for the order ratio.

The decomposition (:func:`vehicle_share_columns`): per wheelset and level, ``p_high_vehicle_nominal``
is p_high over the scenarios with the vehicle at its own values (f2 and speed only, along the same
planned path) and ``p_high_from_vehicle`` = p_high - p_high_vehicle_nominal, so the two add up to
``p_high`` exactly.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Sequence
from dataclasses import replace

import numpy as np
import pandas as pd

from ..atlas.store import CurveSet
from ..fleet.defaults import mid_life_diameter_mm
from ..fleet.loader import Fleet
from ..fleet.uncertainty import VehicleNode, vehicle_nodes
from ..parameters import VehicleParameters
from ..units import kmh_to_ms
from ..wear.curves import DEFAULT_DETUNINGS, GrowthCurve, growth_curves
from ..wear.growth import GrowthSettings
from .evaluation import LevelEvaluation, ScenarioKey

__all__ = [
    "DETUNINGS",
    "with_vehicle_scenarios",
    "shifted_curves",
    "scenario_vehicles",
    "nominal_vehicle_p_high",
    "vehicle_share_columns",
    "vehicle_note",
]

#: Detunings of the fast solver's curves for the vehicle scenarios (the atlas's grid).
DETUNINGS: Sequence[float] = DEFAULT_DETUNINGS


def _fast_curves(
    fleet: Fleet,
    vehicle: VehicleParameters,
    settings: GrowthSettings,
    workers: int | None,
    progress: Callable[[int, int], None] | None,
) -> list[GrowthCurve]:
    """The linear-response solver's curves of ``vehicle`` at the fleet's levels (``--atlas fast``)."""
    return growth_curves(
        vehicle,
        [kmh_to_ms(lv) for lv in fleet.speed_levels_kmh],
        reference_diameter_m=mid_life_diameter_mm(fleet.new_diameter_mm, fleet.limit_diameter_mm) / 1e3,
        detunings=DETUNINGS,
        settings=settings,
        workers=workers,
        progress=progress,
        method="fast",
    )


def _match(curves: Sequence[GrowthCurve], like: GrowthCurve) -> GrowthCurve:
    """The curve of ``curves`` at ``like``'s speed, family and class."""
    return next(
        c
        for c in curves
        if np.isclose(c.speed_ms, like.speed_ms, rtol=1e-12)
        and c.family == like.family
        and c.coincident == like.coincident
    )


def shifted_curves(
    own: Sequence[GrowthCurve], fast_own: Sequence[GrowthCurve], fast_node: Sequence[GrowthCurve], label: str
) -> list[GrowthCurve]:
    """A node's curves: the vehicle's own curves ``own`` plus the fast solver's change from the vehicle's
    values (``fast_own``) to the node's (``fast_node``), at ``own``'s detunings; f2 moved by the model's
    change in f2; band and resolution the node's (module docstring)."""
    out = []
    for c in own:
        base, node = _match(fast_own, c), _match(fast_node, c)
        f2 = c.model_frequency_hz + (node.model_frequency_hz - base.model_frequency_hz)
        if not node.grows:
            detunings, efolds = c.detunings, np.full(c.detunings.shape, np.nan)
        elif c.grows and base.grows:
            detunings = c.detunings
            efolds = c.efolds_per_mm + node.growth(detunings) - base.growth(detunings)
        elif base.grows:  # the vehicle's own curve does not grow where the solver's does: no change to move it by
            detunings, efolds = c.detunings, c.efolds_per_mm
        else:  # the node enters the band where the vehicle is outside it
            detunings, efolds = node.detunings, node.efolds_per_mm
        out.append(
            GrowthCurve(c.speed_ms, c.order, f2, node.in_band, detunings, efolds, [], c.family, c.wear_law,
                        node.resolved, label, c.coincident)
        )  # fmt: skip
    return out


def with_vehicle_scenarios(
    fleet: Fleet,
    weights: dict[ScenarioKey, float],
    curve_sets: dict[ScenarioKey, CurveSet],
    settings: GrowthSettings,
    workers: int | None = None,
    progress: Callable[[int, int], None] | None = None,
) -> tuple[dict[ScenarioKey, float], dict[ScenarioKey, CurveSet]]:
    """The scenario weights and curve sets with the vehicle scenarios of ``fleet.vehicle_uncertainty``
    added (unchanged without it): each wear law's key keeps its curves at the centre weight, and each
    node adds the key ``(law, "", node name)`` at its weight."""
    if not fleet.vehicle_uncertainty:
        return weights, curve_sets
    centre, *sides = vehicle_nodes(fleet.vehicle, fleet.vehicle_uncertainty)
    out_weights: dict[ScenarioKey, float] = {}
    out_sets: dict[ScenarioKey, CurveSet] = {}
    for key, weight in weights.items():
        law = key if isinstance(key, str) else key[0]
        law_settings = replace(settings, wear_law=law)
        own = curve_sets[key]
        out_weights[key], out_sets[key] = weight * centre.weight, own
        reuse = fleet.atlas == "fast" and tuple(DETUNINGS) == tuple(DEFAULT_DETUNINGS)
        fast_own = own.curves if reuse else _fast_curves(fleet, fleet.vehicle, law_settings, workers, progress)
        for node in sides:
            label = f"vehicle scenario {node.name}"
            curves = shifted_curves(
                own.curves, fast_own, _fast_curves(fleet, node.vehicle, law_settings, workers, progress), label
            )
            note = f"{label}: the vehicle's curves moved by the linear-response solver's change"
            out_sets[(law, "", node.name)] = CurveSet(curves, [], list(fleet.speed_levels_kmh), None, note)
            out_weights[(law, "", node.name)] = weight * node.weight
    return out_weights, out_sets


def _nodes(fleet: Fleet) -> list[VehicleNode]:
    return vehicle_nodes(fleet.vehicle, fleet.vehicle_uncertainty) if fleet.vehicle_uncertainty else []


def scenario_vehicles(fleet: Fleet, keys: Iterable[ScenarioKey]) -> dict[ScenarioKey, VehicleParameters]:
    """The parameter set of each vehicle-scenario key among ``keys`` (for its f2 and kinematics)."""
    by_name = {n.name: n.vehicle for n in _nodes(fleet)[1:]}
    return {k: by_name[k[2]] for k in keys if isinstance(k, tuple) and len(k) == 3}


def nominal_vehicle_p_high(evaluation: LevelEvaluation, exceeds: np.ndarray) -> np.ndarray:
    """p_high over the scenarios with the vehicle at its own values only (weights renormalised), from
    ``exceeds`` (scenarios x wheelsets: whether each scenario's e-folds reach the high threshold)."""
    keep = np.array([s.vehicle == "" for s in evaluation.scenarios])
    w = evaluation.weights * keep
    return (w / w.sum()) @ exceeds


def vehicle_share_columns(fleet: Fleet, risk: pd.DataFrame, per_level: dict) -> pd.DataFrame:
    """risk.csv with ``p_high_vehicle_nominal`` and ``p_high_from_vehicle`` after ``p_high`` (module
    docstring); ``risk`` unchanged without ``vehicle_uncertainty``. ``per_level``: level -> the
    level's paths (``efolds``, ``p_high``, ``evaluation``), in risk.csv's level order."""
    if not fleet.vehicle_uncertainty:
        return risk
    threshold = fleet.horizon_high_efolds()
    nominal = np.column_stack(
        [
            np.where(np.isnan(p.p_high), np.nan, nominal_vehicle_p_high(p.evaluation, p.efolds >= threshold))
            for p in per_level.values()
        ]
    ).ravel()  # risk.csv: wheelset by wheelset, each wheelset's levels in order
    out = risk.copy()
    at = out.columns.get_loc("p_high") + 1
    out.insert(at, "p_high_vehicle_nominal", nominal)
    out.insert(at + 1, "p_high_from_vehicle", out["p_high"].to_numpy(dtype=float) - nominal)
    return out


def vehicle_note(fleet: Fleet, risk: pd.DataFrame, plan: pd.DataFrame, curve_sets: dict) -> list[str]:
    """The plan's summary line of the decomposition at each wheelset's recommended level (empty
    without ``vehicle_uncertainty``)."""
    nodes = _nodes(fleet)
    if not nodes:
        return []
    q = fleet.risk.high_probability
    level = dict(zip(plan["wheelset_id"], plan["recommended_speed_kmh"], strict=True))
    rows = risk[risk["speed_kmh"].to_numpy() == risk["wheelset_id"].map(level).to_numpy()]
    rows = rows[np.isfinite(rows["p_high"].to_numpy(dtype=float))]
    spread = ", ".join(f"{k} sd {v:g} %" for k, v in fleet.vehicle_uncertainty.items())
    main = next(iter(curve_sets))
    f2 = []
    for lv in fleet.speed_levels_kmh:
        own = curve_sets[main].at(lv)[0].model_frequency_hz
        shifts = [curve_sets[(main, "", n.name)].at(lv)[0].model_frequency_hz - own for n in nodes[1:]]
        low, high = (round(x, 2) + 0.0 for x in (min(shifts), max(shifts)))  # + 0.0: no "-0.00"
        f2.append(f"{lv:g} km/h {low:+.2f} to {high:+.2f} Hz")
    p, p0 = rows["p_high"].to_numpy(dtype=float), rows["p_high_vehicle_nominal"].to_numpy(dtype=float)
    return [
        f"Vehicle uncertainty ({spread}; {len(nodes)} parameter sets at truncated-normal Gauss nodes, their curves "
        "the vehicle's moved by the linear-response solver's change): at the "
        f"recommended levels {int(np.sum(p >= q - 1e-12))} wheelsets at p_high >= {q:g} with the vehicle "
        f"scenarios, {int(np.sum(p0 >= q - 1e-12))} with the vehicle at its own values; mean p_high "
        f"{p.mean() if p.size else 0.0:.3f} = {p0.mean() if p0.size else 0.0:.3f} from f2 and speed "
        f"+ {(p - p0).mean() if p.size else 0.0:+.3f} from the vehicle; the sets move the model's f2 by {'; '.join(f2)}"
    ]

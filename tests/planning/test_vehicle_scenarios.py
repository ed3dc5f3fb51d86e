"""Vehicle scenarios in the plan (issue 26, item 4): a small plan with one uncertain parameter, its
curves from the linear-response solver on a short detuning grid (none of it within the solver's
fallback band, so no wear runs), checked for (a) the zero-spread limit, (b) the decomposition of
p_high adding up, and (c) f2 following the parameters as the linear stability analysis says."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml

from wheelmaint.analysis.stability import stability_at
from wheelmaint.fleet.loader import load_fleet
from wheelmaint.fleet.uncertainty import vehicle_nodes
from wheelmaint.parameters import load_vehicle
from wheelmaint.planning import vehicle_scenarios
from wheelmaint.planning.planner import plan_fleet
from wheelmaint.units import kmh_to_ms

#: The short grid: no detuning within the fast solver's fallback of 0.01 of an integer.
SHORT = (-0.35, -0.2, -0.1, -0.05, -0.03, -0.02, 0.02, 0.03, 0.05, 0.1, 0.2, 0.35, 0.5)
F2_HZ = 586.2  # measured, sd 0: one f2 scenario, so the vehicle is the only spread of the probabilities
FLEET = {
    "vehicle": "crh3",
    "fixed_frequency_hz": F2_HZ,
    "speed_levels_kmh": [300],
    "speed_variation_kmh": 1.0,
    "wheel": {"new_diameter_mm": 920, "limit_diameter_mm": 830},
    "wear": {"radius_loss_mm_per_10k_km": 0.05},
    "risk": {"high_efolds_per_mm": 2.0, "medium_efolds_per_mm": 0.0, "high_probability": 0.2},
    "planning": {"horizon_km": 100000},
    "wheelsets": [
        {
            "id": f"A-{i}",
            "trainset": f"T{i // 8}",
            "diameter_mm": round(float(d), 1),
            "speed_kmh": 300,
            "km_since_reprofile": 20000,
        }
        for i, d in enumerate(np.arange(833.0, 920.0, 1.7))  # across the life: through windows and between them
    ],
}


def _plan(tmp: Path, name: str, uncertainty: dict | None):
    data = dict(FLEET)
    if uncertainty:
        data["vehicle_uncertainty"] = uncertainty
    path = tmp / f"{name}.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False), encoding="utf-8")
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(vehicle_scenarios, "DETUNINGS", SHORT)
        return plan_fleet(load_fleet(path), value=False)


@pytest.fixture(scope="module")
def plans(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("vehicle")
    return {
        "plain": _plan(tmp, "plain", None),
        "stiffness": _plan(tmp, "stiffness", {"lateral_stiffness_MN_per_m": {"sd_percent": 3}}),
        "tiny": _plan(tmp, "tiny", {"lateral_stiffness_MN_per_m": {"sd_percent": 1e-4}}),
    }


@pytest.mark.slow
def test_a_vanishing_spread_gives_the_plan_without_it(plans):
    plain, tiny = plans["plain"], plans["tiny"]
    np.testing.assert_allclose(tiny.risk["p_high"], plain.risk["p_high"], atol=1e-12)
    np.testing.assert_allclose(tiny.risk["p_high_now"], plain.risk["p_high_now"], atol=1e-12)
    np.testing.assert_allclose(tiny.risk["p_high_from_vehicle"], 0.0, atol=1e-12)
    assert list(tiny.plan["recommended_action"]) == list(plain.plan["recommended_action"])
    assert "p_high_vehicle_nominal" not in plain.risk.columns  # without the key the outputs are as before


@pytest.mark.slow
def test_the_decomposition_adds_up_and_its_nominal_part_is_the_vehicles_own_scenarios(plans):
    result = plans["stiffness"]
    risk = result.risk
    total = risk["p_high_vehicle_nominal"] + risk["p_high_from_vehicle"]
    np.testing.assert_allclose(total, risk["p_high"], atol=1e-12)
    evaluation = result.evaluations[300.0]
    nodes = vehicle_nodes(result.fleet.vehicle, result.fleet.vehicle_uncertainty)
    weights = {s.vehicle: s.weight for s in evaluation.scenarios}  # one f2 scenario: one per parameter set
    assert weights == pytest.approx({n.name: n.weight for n in nodes}, abs=1e-12)
    # the vehicle's own scenario alone: 0 or 1 with f2 known exactly, and the spread's share is what is left
    assert set(np.unique(risk["p_high_vehicle_nominal"])) <= {0.0, 1.0}
    assert (risk["p_high"] != risk["p_high_vehicle_nominal"]).any(), "3 % of ky moves no wheelset: test is blind"
    assert any(n.startswith("Vehicle uncertainty (lateral_stiffness_MN_per_m sd 3 %") for n in result.notes)


@pytest.mark.slow
def test_f2_follows_the_parameters_as_the_stability_analysis_says(plans):
    result = plans["stiffness"]
    vehicle = result.fleet.vehicle
    evaluation = result.evaluations[300.0]
    reference = vehicle_scenarios.mid_life_diameter_mm(920, 830) / 1e3
    v = kmh_to_ms(300.0)
    own_hz = stability_at(vehicle.replace(diameter=reference), v).frequency_hz
    for node in vehicle_nodes(vehicle, result.fleet.vehicle_uncertainty)[1:]:
        scenario = next(s for s in evaluation.scenarios if s.vehicle == node.name)
        model_hz = stability_at(node.vehicle.replace(diameter=reference), v).frequency_hz
        # measured f2, shifted by the model's change in f2 from the vehicle to the node
        assert scenario.f2_offset_hz == pytest.approx(model_hz - own_hz, abs=1e-9)
        # stiffer: higher; f2 ~ sqrt(ky / my) to first order (within 5 % of the shift)
        ratio = node.value / vehicle.value_in_yaml_units("lateral_stiffness_MN_per_m")
        assert np.sign(scenario.f2_offset_hz) == np.sign(ratio - 1.0)
        assert scenario.f2_offset_hz == pytest.approx(F2_HZ * (np.sqrt(ratio) - 1.0), rel=0.05)


def test_a_heavier_lateral_mode_lowers_f2_and_a_stiffer_raises_it():
    vehicle = load_vehicle("crh3")
    v = kmh_to_ms(300.0)
    own = stability_at(vehicle, v).frequency_hz
    spread = {"lateral_modal_mass_kg": 10.0, "lateral_stiffness_MN_per_m": 10.0}
    for node in vehicle_nodes(vehicle, spread)[1:]:
        moved = stability_at(node.vehicle, v).frequency_hz - own
        heavier_or_stiffer = np.sign(node.offset_sd)
        assert np.sign(moved) == (-heavier_or_stiffer if node.key == "lateral_modal_mass_kg" else heavier_or_stiffer)


def test_shifted_curves_collapse_onto_the_vehicles_own_when_the_node_is_the_vehicle():
    from wheelmaint.wear.curves import GrowthCurve

    det = np.array(SHORT)
    own = [GrowthCurve(83.3, 20, 586.0, True, det, np.sin(det * 9.0), [], 1, "paper", True, "atlas", True)]
    fast = [GrowthCurve(83.3, 20, 585.0, True, det, np.cos(det * 5.0), [], 1, "paper", True, "measured", True)]
    moved = [GrowthCurve(83.3, 20, 590.0, True, det, np.cos(det * 5.0) + 0.5, [], 1, "paper", True, "measured", True)]
    same = vehicle_scenarios.shifted_curves(own, fast, fast, "x")[0]
    np.testing.assert_allclose(same.efolds_per_mm, own[0].efolds_per_mm, atol=1e-12)
    assert same.model_frequency_hz == 586.0
    shifted = vehicle_scenarios.shifted_curves(own, fast, moved, "x")[0]
    np.testing.assert_allclose(shifted.efolds_per_mm, own[0].efolds_per_mm + 0.5, atol=1e-12)
    assert shifted.model_frequency_hz == pytest.approx(591.0)
    outside = [GrowthCurve(83.3, 20, 590.0, False, det, np.full(det.size, np.nan), [], 1, "paper", True, "m", True)]
    assert not vehicle_scenarios.shifted_curves(own, fast, outside, "x")[0].grows


def test_a_curve_the_vehicle_does_not_grow_stays_so_where_the_solver_grows_it_for_vehicle_and_node():
    # the vehicle's own curve unresolved (NaN) where the fast solver's curves of vehicle and node grow:
    # no change to move it by, so the node keeps the vehicle's curve and the limit sd -> 0 holds
    from wheelmaint.wear.curves import GrowthCurve

    det = np.array(SHORT)
    own = [GrowthCurve(83.3, 20, 586.0, True, det, np.full(det.size, np.nan), [], 1, "paper", False, "atlas", True)]
    fast = [GrowthCurve(83.3, 20, 585.0, True, det, np.cos(det * 5.0), [], 1, "paper", True, "measured", True)]
    node = vehicle_scenarios.shifted_curves(own, fast, fast, "x")[0]
    assert np.isnan(node.efolds_per_mm).all()
    # a node that enters the band where the vehicle's solver curve is outside it takes the node's curve
    out = [GrowthCurve(83.3, 20, 585.0, False, det, np.full(det.size, np.nan), [], 1, "paper", True, "m", True)]
    entered = vehicle_scenarios.shifted_curves(own, out, fast, "x")[0]
    np.testing.assert_allclose(entered.efolds_per_mm, np.cos(det * 5.0))

"""The fleet file's ``vehicle_uncertainty:`` (issue 26, item 4): its rows, its errors (``file:line: field``,
exit 2), its JSON Schema, and the quadrature's nodes against the truncated normal they stand for."""

from __future__ import annotations

import math
import re
from pathlib import Path

import jsonschema
import pytest
import yaml
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy import integrate
from typer.testing import CliRunner

from wheelmaint.errors import InputError
from wheelmaint.fleet.loader import load_fleet
from wheelmaint.fleet.schema import json_schema
from wheelmaint.fleet.uncertainty import (
    MAX_SD_PERCENT,
    NOT_UNCERTAIN,
    TRUNCATION_SD,
    UNCERTAIN_KEYS,
    gauss_truncated_normal,
    vehicle_nodes,
)
from wheelmaint.parameters import PARAMETER_SPECS, SPEC_BY_KEY, load_vehicle

ROOT = Path(__file__).resolve().parents[2]
VALIDATOR = jsonschema.Draft202012Validator(json_schema())
BASE = {
    "vehicle": "crh3",
    "speed_levels_kmh": [300],
    "wheel": {"new_diameter_mm": 920, "limit_diameter_mm": 830},
    "wear": {"radius_loss_mm_per_10k_km": 0.05},
    "wheelsets": [{"id": "A-1", "trainset": "A", "diameter_mm": 910.0, "speed_kmh": 300, "km_since_reprofile": 0}],
}


def write(tmp: Path, uncertainty) -> Path:
    path = tmp / "fleet.yaml"
    path.write_text(yaml.safe_dump({**BASE, "vehicle_uncertainty": uncertainty}, sort_keys=False), encoding="utf-8")
    return path


def test_the_rows_are_the_set_keys_less_those_that_cannot_move_the_growth():
    assert set(UNCERTAIN_KEYS) | set(NOT_UNCERTAIN) == {s.key for s in PARAMETER_SPECS}
    assert not set(UNCERTAIN_KEYS) & set(NOT_UNCERTAIN)
    assert {"lateral_damping_kNs_per_m", "lateral_stiffness_MN_per_m", "lateral_modal_mass_kg"} <= set(UNCERTAIN_KEYS)


def test_a_good_entry_loads(tmp_path):
    fleet = load_fleet(write(tmp_path, {"lateral_damping_kNs_per_m": {"sd_percent": 10}}))
    assert fleet.vehicle_uncertainty == {"lateral_damping_kNs_per_m": 10.0}
    assert VALIDATOR.is_valid({**BASE, "vehicle_uncertainty": {"lateral_damping_kNs_per_m": {"sd_percent": 10}}})


def test_without_the_key_the_fleet_has_no_vehicle_uncertainty():
    assert load_fleet(ROOT / "configs" / "fleet-example.yaml").vehicle_uncertainty == {}


@pytest.mark.parametrize(
    ("entry", "expected"),
    [
        ({"lateral_damping_kNs_per_m": {"sd_percent": 40}}, "sd_percent must be in (0, 30]"),
        ({"lateral_damping_kNs_per_m": {"sd_percent": 0}}, "sd_percent must be > 0"),
        ({"lateral_damping_kNs_per_m": {"sd_percent": -5}}, "sd_percent must be > 0"),
        ({"lateral_damping_kNs_per_m": {"sd_percent": "ten"}}, "sd_percent must be a number"),
        ({"lateral_damping_kNs_per_m": {"sd": 10}}, "unknown key 'vehicle_uncertainty.lateral_damping_kNs_per_m.sd'"),
        ({"lateral_damping_kNs_per_m": {}}, "needs sd_percent"),
        ({"lateral_damping_kNs_per_m": 10}, "lateral_damping_kNs_per_m must be a mapping"),
        ({"lateral_damping_kNs_per_n": {"sd_percent": 5}}, "did you mean 'lateral_damping_kNs_per_m'"),
        ({"wheel_diameter_mm": {"sd_percent": 5}}, "cannot be uncertain in a plan"),
        (
            {k: {"sd_percent": 5} for k in ("lateral_damping_kNs_per_m", "yaw_angle_deg", "lateral_modal_mass_kg")},
            "at most 2",
        ),
        ([1, 2], "vehicle_uncertainty must be a mapping"),
    ],
)
def test_a_bad_entry_is_refused_naming_file_line_and_field(tmp_path, entry, expected):
    path = write(tmp_path, entry)
    with pytest.raises(InputError) as info:
        load_fleet(path)
    message = str(info.value)
    assert re.match(rf"^{re.escape(str(path))}:\d+: ", message), message
    assert expected in message
    assert not VALIDATOR.is_valid(yaml.safe_load(path.read_text(encoding="utf-8"))), "the JSON Schema accepted it"


def test_vehicle_uncertainty_and_lateral_readings_are_not_combined(tmp_path):
    data = {**BASE, "vehicle_uncertainty": {"lateral_damping_kNs_per_m": {"sd_percent": 10}}}
    data["risk"] = {"lateral_reading_weights": {"crh3": 0.5, "crh3-modal": 0.5}}
    path = tmp_path / "fleet.yaml"
    path.write_text(yaml.safe_dump(data), encoding="utf-8")
    with pytest.raises(InputError, match=r"fleet\.yaml:\d+: give vehicle_uncertainty or risk.lateral_reading_weights"):
        load_fleet(path)


@pytest.mark.integration
def test_the_plan_command_exits_2_with_one_line(tmp_path):
    from wheelmaint.cli.app import app

    path = write(tmp_path, {"lateral_damping_kNs_per_m": {"sd_percent": 31}})
    result = CliRunner().invoke(app, ["plan", str(path), "--out", str(tmp_path / "out")])
    assert result.exit_code == 2
    assert "Traceback" not in result.output
    assert re.search(r"fleet\.yaml:\d+: vehicle_uncertainty\.lateral_damping_kNs_per_m\.sd_percent", result.output)


@pytest.mark.parametrize("c", [0.5, 1.5, 3.0])
def test_the_gauss_rule_integrates_the_truncated_normal_exactly_to_degree_5(c):
    a, w = gauss_truncated_normal(c)
    mass = integrate.quad(lambda x: math.exp(-0.5 * x * x), -c, c)[0]
    for power in (0, 2, 4):
        exact = integrate.quad(lambda x, p=power: x**p * math.exp(-0.5 * x * x), -c, c)[0] / mass
        rule = (1.0 - 2.0 * w) * (0.0**power if power else 1.0) + 2.0 * w * a**power
        assert rule == pytest.approx(exact, rel=1e-10)
    assert 0 < a < c


def test_without_truncation_the_rule_is_gauss_hermite():
    a, w = gauss_truncated_normal(40.0)
    assert a == pytest.approx(math.sqrt(3.0), rel=1e-12)
    assert w == pytest.approx(1.0 / 6.0, rel=1e-12)


@settings(max_examples=25, deadline=None)
@given(
    st.lists(st.sampled_from(UNCERTAIN_KEYS), min_size=1, max_size=2, unique=True),
    st.floats(0.01, MAX_SD_PERCENT),
)
def test_the_nodes_are_physical_symmetric_and_their_weights_add_to_one(keys, percent):
    vehicle = load_vehicle("crh3")
    spread = {k: percent for k in keys}
    nominal = {k: vehicle.value_in_yaml_units(k) for k in keys}
    if any(v == 0 for v in nominal.values()):
        with pytest.raises(InputError, match="no spread"):
            vehicle_nodes(vehicle, spread)
        return
    try:
        nodes = vehicle_nodes(vehicle, spread)
    except InputError as exc:  # a node that breaks a rule across parameters (friction) is refused, never kept
        assert "not a valid vehicle" in str(exc) or "centre weight" in str(exc)
        return
    assert nodes[0].vehicle is vehicle and nodes[0].weight > 0
    assert sum(n.weight for n in nodes) == pytest.approx(1.0, abs=1e-12)
    for key in keys:
        low, high = (n for n in nodes if n.key == key)
        sd = abs(nominal[key]) * percent / 100
        assert low.offset_sd == -high.offset_sd and 0 < high.offset_sd <= TRUNCATION_SD
        assert low.value == pytest.approx(nominal[key] - high.offset_sd * sd, rel=1e-12)
        assert SPEC_BY_KEY[key].check(low.value) is None and SPEC_BY_KEY[key].check(high.value) is None
        assert low.vehicle.value_in_yaml_units(key) == pytest.approx(low.value, rel=1e-9)
        others = [k for k in keys if k != key]
        for other in others:  # one at a time: the other parameters stay at the vehicle's values
            assert high.vehicle.value_in_yaml_units(other) == pytest.approx(nominal[other], rel=1e-12)

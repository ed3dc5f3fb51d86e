"""The fleet file's economics (issue 25): ``costs:``, ``policy:`` and route demand in ``speed_levels_kmh``."""

from __future__ import annotations

import re

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from wheelmaint.errors import InputError
from wheelmaint.fleet.costs import Costs
from wheelmaint.fleet.economics import DEFAULT_POLICY, POLICIES
from wheelmaint.fleet.loader import load_fleet

BASE = """\
vehicle: crh3
speed_levels_kmh: [300, 250]
wheel: {new_diameter_mm: 920, limit_diameter_mm: 830}
wear: {radius_loss_mm_per_10k_km: 0.05}
wheelsets:
  - {id: A-1, diameter_mm: 915.6, speed_kmh: 300, km_since_reprofile: 85000}
  - {id: A-2, diameter_mm: 870.0, speed_kmh: 250, km_since_reprofile: 1000}
"""


def load(tmp_path, text):
    path = tmp_path / "fleet.yaml"
    path.write_text(text)
    return load_fleet(path)


def error_of(tmp_path, text) -> str:
    with pytest.raises(InputError) as info:
        load(tmp_path, text)
    message = str(info.value)
    assert "\n" not in message
    return message


def test_a_fleet_without_economics_keeps_the_defaults(tmp_path):
    fleet = load(tmp_path, BASE)
    assert fleet.costs == Costs()
    assert fleet.policy == DEFAULT_POLICY == "rule"
    assert fleet.level_demand is None
    assert fleet.speed_levels_kmh == (300.0, 250.0)


def test_costs_override_only_the_prices_given(tmp_path):
    fleet = load(tmp_path, BASE + "costs:\n  lathe_visit_eur: 4500\n  polygon_eur_per_km: 0\n")
    assert fleet.costs.lathe_visit_eur == 4500.0
    assert fleet.costs.polygon_eur_per_km == 0.0
    assert fleet.costs.diameter_eur_per_mm == Costs().diameter_eur_per_mm


@pytest.mark.parametrize(
    ("extra", "pattern"),
    [
        (
            "costs:\n  lathe_visit: 4500\n",
            r"fleet\.yaml:9: unknown key 'costs\.lathe_visit' "
            r"\(did you mean 'lathe_visit_eur'\?\)",
        ),
        ("costs:\n  lathe_visit_eur: -1\n", r"fleet\.yaml:9: costs\.lathe_visit_eur must be >= 0, got -1"),
        ("costs:\n  diameter_eur_per_mm: lots\n", r"fleet\.yaml:9: costs\.diameter_eur_per_mm must be a number"),
        ("costs: 12\n", r"fleet\.yaml:8: costs must be a mapping"),
        (
            "costs:\n  polygon_exposure_um: 40\n",
            r"fleet\.yaml:\d+: costs: polygon_hard_limit_um \(30\.0\) must exceed polygon_exposure_um",
        ),
        ("policy: cheapest\n", r"fleet\.yaml:8: policy must be one of rule, optimal, routine, got 'cheapest'"),
    ],
)
def test_bad_economics_name_file_line_and_field(tmp_path, extra, pattern):
    assert re.search(pattern, error_of(tmp_path, BASE + extra)), error_of(tmp_path, BASE + extra)


@pytest.mark.parametrize("policy", POLICIES)
def test_each_policy_is_read(tmp_path, policy):
    assert load(tmp_path, BASE + f"policy: {policy.upper()}\n").policy == policy


def test_route_demand_as_a_mapping(tmp_path):
    text = BASE.replace("[300, 250]", "{300: {trainsets: 1}, 250: {trainsets: 1}}")
    fleet = load(tmp_path, text)
    assert fleet.speed_levels_kmh == (300.0, 250.0)
    assert fleet.level_demand == {300.0: 1, 250.0: 1}


@pytest.mark.parametrize(
    ("levels", "pattern"),
    [
        (
            "{300: {trainsets: 2}, 250: {trainsets: 1}}",
            r"fleet\.yaml:2: speed_levels_kmh: the levels need 3 trainsets .*the fleet has 2",
        ),
        (
            "{300: {trainsets: 1.5}, 250: {trainsets: 1}}",
            r"fleet\.yaml:2: speed_levels_kmh\.300\.trainsets must be a whole number",
        ),
        ("{300: {trains: 1}, 250: {trainsets: 1}}", r"fleet\.yaml:2: speed_levels_kmh\.300 must be a mapping like"),
        ("{300: {trainsets: 1, spare: 1}, 250: {trainsets: 1}}", r"unknown key 'speed_levels_kmh\.300\.spare'"),
        ("{fast: {trainsets: 1}, 250: {trainsets: 1}}", r"fleet\.yaml:2: speed_levels_kmh: a level must be a speed"),
        (
            "{3000: {trainsets: 1}, 250: {trainsets: 1}}",
            r"fleet\.yaml:2: speed_levels_kmh\.3000 = 3000 is not plausible",
        ),
    ],
)
def test_bad_route_demand_is_refused_in_one_line(tmp_path, levels, pattern):
    message = error_of(tmp_path, BASE.replace("[300, 250]", levels))
    assert re.search(pattern, message), message


@settings(max_examples=25, deadline=None)
@given(st.integers(0, 4), st.integers(0, 4))
def test_demand_must_add_up_to_the_trainsets(tmp_path_factory, fast, slow):
    tmp_path = tmp_path_factory.mktemp("demand")
    text = BASE.replace("[300, 250]", f"{{300: {{trainsets: {fast}}}, 250: {{trainsets: {slow}}}}}")
    if fast + slow == 2:
        assert load(tmp_path, text).level_demand == {300.0: fast, 250.0: slow}
    else:
        assert "the fleet has 2" in error_of(tmp_path, text)


def test_the_shipped_demand_example_states_demand_prices_and_policy():
    from pathlib import Path

    fleet = load_fleet(Path(__file__).resolve().parents[2] / "configs" / "fleet-example-demand.yaml")
    assert fleet.level_demand == {300.0: 4, 250.0: 2}
    assert fleet.policy == "optimal"
    assert fleet.costs.level_change_eur == 500.0
    assert fleet.wheelsets["trainset"].nunique() == 6

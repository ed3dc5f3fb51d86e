"""The fleet schema: one table of keys, one validator, and the JSON Schema an editor validates with.

The JSON Schema is checked with the ``jsonschema`` package (another implementation than ours): the
README's fleet example and every shipped fleet file validate against it, typical mistakes do not, and
fleets drawn at random from the table both load and validate, while a key moved out of its range is
refused by both, the loader naming the key and its line.
"""

from __future__ import annotations

import copy
import datetime as dt
import json
import re
from pathlib import Path
from typing import Any

import jsonschema
import pytest
import yaml
from hypothesis import given, settings
from hypothesis import strategies as st
from typer.testing import CliRunner

from wheelmaint.errors import InputError
from wheelmaint.fleet.loader import load_fleet
from wheelmaint.fleet.schema import FLEET_KEYS, NO_DEFAULT, Key, Kind, json_schema

ROOT = Path(__file__).resolve().parents[2]
SCHEMA = json_schema()
VALIDATOR = jsonschema.Draft202012Validator(SCHEMA, format_checker=jsonschema.FormatChecker())
TOP = {k.name: k for k in FLEET_KEYS}


def as_json(value: Any) -> Any:
    """YAML data as a YAML 1.2 language server hands it to the schema: dates as text, keys as text."""
    if isinstance(value, dict):
        return {str(k): as_json(v) for k, v in value.items()}
    if isinstance(value, list):
        return [as_json(v) for v in value]
    if isinstance(value, dt.date):
        return value.isoformat()
    return value


def schema_errors(data: Any) -> list[str]:
    return [e.message for e in VALIDATOR.iter_errors(as_json(data))]


def readme_fleet() -> dict:
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    section = text.split("## Fleet file", 1)[1]
    block = re.search(r"```yaml\n(.*?)```", section, re.S)
    assert block is not None, "the README's fleet example (a ```yaml block under 'Fleet file')"
    return yaml.safe_load(block.group(1))


def shipped_fleets() -> list[Path]:
    files = sorted((ROOT / "configs").glob("*.yaml")) + sorted((ROOT / "examples").glob("**/*.yaml"))
    return [p for p in files if "speed_levels_kmh" in (yaml.safe_load(p.read_text(encoding="utf-8")) or {})]


def test_the_schema_is_a_valid_draft_2020_12_schema_with_every_key_described():
    jsonschema.Draft202012Validator.check_schema(SCHEMA)
    assert set(SCHEMA["properties"]) == set(TOP)
    for section in ("wheel", "wear", "turning", "risk", "planning", "structure"):
        for name, prop in SCHEMA["properties"][section]["properties"].items():
            assert prop.get("description"), f"{section}.{name} has no description"
    assert "[mm]" in SCHEMA["properties"]["wheel"]["properties"]["new_diameter_mm"]["description"]
    cut = TOP["turning"].named("cut_mm").plausible
    assert cut is not None and SCHEMA["properties"]["turning"]["properties"]["cut_mm"]["minimum"] == cut.low


def test_the_readme_fleet_example_validates():
    data = readme_fleet()
    assert {"wheel", "wear", "turning", "risk", "wheelsets"} <= set(data)
    assert schema_errors(data) == []


def test_every_shipped_fleet_validates_and_loads():
    fleets = shipped_fleets()
    assert len(fleets) >= 3
    for path in fleets:
        assert schema_errors(yaml.safe_load(path.read_text(encoding="utf-8"))) == [], path
        assert len(load_fleet(path).wheelsets) > 0


@pytest.mark.parametrize(
    ("change", "expected"),
    [
        (lambda d: d["wheel"].update(new_diameter_mm="920"), "is not of type"),  # wrong type
        (lambda d: d["turning"].update(cut_mm=45.0), "greater than the maximum"),  # out of range
        (lambda d: d.update(speed_level_kmh=[300]), "Additional properties"),  # unknown key, a near miss
        (lambda d: d["wear"].pop("radius_loss_mm_per_10k_km"), "is a required property"),  # missing key
        (lambda d: d["risk"]["wear_law_weights"].update(papr=0.1), "is not one of"),  # bad nested value
        (lambda d: d["speed_profile"].update({300: {"sd_kmh": 1, "uniform_kmh": 1}}), "too many properties"),
        (lambda d: d["wear"].update(law="archard"), "is not one of"),
        (lambda d: d["wheelsets"][0].pop("diameter_mm"), "is a required property"),
        (lambda d: [d.pop(k) for k in ("wheelsets",)], "is not valid under any of the given schemas"),
    ],
)
def test_typical_mistakes_fail_the_schema(change, expected):
    data = readme_fleet()
    change(data)
    errors = schema_errors(data)
    assert errors, "the schema accepted a bad fleet"
    assert any(expected in e for e in errors), errors


def test_the_schema_command_prints_the_schema():
    from wheelmaint.cli.app import app

    result = CliRunner().invoke(app, ["schema", "fleet"])
    assert result.exit_code == 0, result.output
    assert json.loads(result.output) == json.loads(json.dumps(SCHEMA))
    assert CliRunner().invoke(app, ["schema", "flet"]).exit_code == 2


# --- property tests: fleets drawn from the table -------------------------------------------------


def number_values(key: Key) -> st.SearchStrategy:
    """Valid values of a number key, from its sign, range and bounds in the table."""
    if key.whole is not None:
        return st.integers(*key.whole)
    if key.plausible is not None:
        low, high = key.plausible.low, key.plausible.high
        return st.floats(low, high, exclude_min=low == 0 and key.sign == "positive")
    if key.maximum is not None:
        return st.floats(0.0, key.maximum, exclude_min=True)
    low = {"positive": 1e-3, "nonnegative": 0.0}.get(key.sign, -1e3)
    return st.floats(low, 1e3)


def section_values(keys: tuple[Key, ...]) -> st.SearchStrategy:
    """A mapping of the drawable keys (numbers, choices, dates; nested maps are left out)."""
    drawable = {
        k.name: number_values(k)
        if k.kind in (Kind.NUMBER, Kind.WHOLE)
        else st.sampled_from(k.choices)
        if k.kind is Kind.CHOICE
        else st.dates(dt.date(2000, 1, 1), dt.date(2100, 1, 1))
        for k in keys
        if k.kind in (Kind.NUMBER, Kind.WHOLE, Kind.CHOICE, Kind.DATE)
    }
    required = {n: s for n, s in drawable.items() if next(k for k in keys if k.name == n).required}
    return st.fixed_dictionaries(required, optional={n: s for n, s in drawable.items() if n not in required})


SECTIONS = ("wheel", "wear", "turning", "structure", "risk", "planning", "wheelset_defaults")


@st.composite
def fleets(draw) -> dict:
    """A fleet mapping drawn from the table, with the cross-key rules the table cannot state kept."""
    data: dict[str, Any] = {"vehicle": "crh3", "speed_levels_kmh": [300, 250]}
    for name in SECTIONS:
        data[name] = draw(section_values(TOP[name].keys))
    data["speed_variation_kmh"] = draw(number_values(TOP["speed_variation_kmh"]))
    wheel = data["wheel"]
    new = wheel["new_diameter_mm"] = max(wheel.get("new_diameter_mm", 920.0), 302.0)  # a life above the range
    wheel["limit_diameter_mm"] = new - draw(st.floats(1.0, min(200.0, new - 300.0)))
    risk = data["risk"]
    medium, high = risk.get("medium_efolds_per_mm", 0.0), risk.get("high_efolds_per_mm", 2.0)
    if medium > high:  # medium may not exceed high: swap them
        risk["medium_efolds_per_mm"], risk["high_efolds_per_mm"] = high, medium
    data["wheelsets"] = [
        {"id": "T1-1", "diameter_mm": wheel["limit_diameter_mm"] + 0.5, "speed_kmh": 300, "km_since_reprofile": 10},
        {"id": "T1-2", "diameter_mm": new, "speed_kmh": 250},
    ]
    if "km_since_reprofile" not in data["wheelset_defaults"]:
        data["wheelsets"][1]["km_since_reprofile"] = 0
    return data


def write(tmp: Path, data: dict) -> Path:
    path = tmp / "fleet.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False), encoding="utf-8")
    return path


@settings(max_examples=15, deadline=None)  # each example loads the vehicle: about 0.3 s
@given(fleets())
def test_fleets_drawn_from_the_table_load_and_validate(tmp_path_factory, data):
    assert schema_errors(data) == []
    fleet = load_fleet(write(tmp_path_factory.mktemp("fleet"), data))
    assert fleet.new_diameter_mm == data["wheel"]["new_diameter_mm"]
    for name, key in ((k.name, k) for k in TOP["turning"].keys if k.default is not NO_DEFAULT):
        if key.kind in (Kind.NUMBER, Kind.WHOLE):
            assert getattr(fleet.turning, name) == data["turning"].get(name, key.default)


#: Every number key of a section with a range, as (section, key).
RANGED = [
    (section, key)
    for section in SECTIONS
    for key in TOP[section].keys
    if key.kind in (Kind.NUMBER, Kind.WHOLE) and (key.plausible or key.whole or key.maximum)
]


@settings(max_examples=30, deadline=None)
@given(fleets(), st.sampled_from(RANGED), st.booleans(), st.floats(1.01, 100.0))
def test_a_key_moved_out_of_its_range_is_refused_naming_it(tmp_path_factory, data, ranged, above, factor):
    section, key = ranged
    if key.whole is not None:
        low, high = key.whole
    elif key.plausible is not None:
        low, high = key.plausible.low, key.plausible.high
    else:
        low, high = 0.0, float(key.maximum or 0)
    bad = copy.deepcopy(data)
    bad[section][key.name] = high * factor + 1.0 if above else (low / factor if low > 0 else -factor)
    assert schema_errors(bad), f"the schema accepted {section}.{key.name} = {bad[section][key.name]}"
    with pytest.raises(InputError) as info:
        load_fleet(write(tmp_path_factory.mktemp("fleet"), bad))
    message = str(info.value)
    assert f"{section}.{key.name}" in message or (key.name == "limit_diameter_mm" and "wheel" in message)
    assert re.match(r"^\S+fleet\.yaml:\d+: ", message), message


def test_a_key_can_be_delegated_to_its_own_parse_function(tmp_path):
    """How another module's section (issue 25's ``costs:``) enters the table: one Key with its parse."""
    from wheelmaint.fleet.schema import read_section
    from wheelmaint.io.yamlio import load_yaml

    def parse_costs(doc, value, path):
        if not isinstance(value, dict) or not all(isinstance(v, int | float) and v >= 0 for v in value.values()):
            raise InputError(f"{doc.where(*path)}: {'.'.join(path)} must map each price to a number >= 0")
        return {str(k): float(v) for k, v in value.items()}

    keys = (Key("costs", Kind.CUSTOM, "Prices.", parse=parse_costs, schema={"type": "object"}),)
    path = tmp_path / "f.yaml"
    path.write_text("costs:\n  lathe_visit_eur: 1200\n", encoding="utf-8")
    assert read_section(load_yaml(path), load_yaml(path).data, keys) == {"costs": {"lathe_visit_eur": 1200.0}}
    path.write_text("costs:\n  lathe_visit_eur: -1\n", encoding="utf-8")
    with pytest.raises(InputError, match=r"f\.yaml:1: costs must map"):
        read_section(load_yaml(path), load_yaml(path).data, keys)
    path.write_text("cost: {}\n", encoding="utf-8")
    with pytest.raises(InputError, match=r"f\.yaml:1: unknown key 'cost' \(did you mean 'costs'\?\)"):
        read_section(load_yaml(path), load_yaml(path).data, keys)


@pytest.mark.parametrize(("value", "loaded"), [("fast", "fast"), ("shipped", "shipped"), ("none", None)])
def test_the_atlas_key_takes_fast_in_the_schema_and_the_loader(tmp_path, value, loaded):
    # issue 26: "atlas: fast" plans from the linear-response solver, as --atlas fast does
    data = readme_fleet()
    data["atlas"] = value
    assert schema_errors(data) == []
    fleet = (
        "vehicle: crh3\nspeed_levels_kmh: [300]\nwheel: {new_diameter_mm: 920, limit_diameter_mm: 830}\n"
        "wear: {radius_loss_mm_per_10k_km: 0.05}\nturning: {cut_mm: 1.0}\n"
        "wheelsets:\n  - {id: A-1, diameter_mm: 915.6, speed_kmh: 300, km_since_reprofile: 85000}\n"
    )
    path = tmp_path / "fleet.yaml"
    path.write_text(f"atlas: {value}\n{fleet}")
    assert load_fleet(path).atlas == loaded
    path.write_text(f"atlas: my-atlas.sqlite\n{fleet}")
    assert load_fleet(path).atlas == tmp_path / "my-atlas.sqlite"

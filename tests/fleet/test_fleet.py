"""The fleet file: the contract keys, and one clear error per problem (file, line or row, field)."""

from __future__ import annotations

import re
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from wheelmaint.errors import InputError
from wheelmaint.fleet import schema
from wheelmaint.fleet.loader import load_fleet

ROOT = Path(__file__).resolve().parents[2]
BASE = """\
vehicle: crh3
speed_levels_kmh: [300, 250]
speed_variation_kmh: 0.1
wheel: {new_diameter_mm: 920, limit_diameter_mm: 830}
wear:
  radius_loss_mm_per_10k_km: 0.05
  km_per_day: 2500
  start_date: 2026-12-01
turning: {cut_mm: 1.0}
wheelsets:
  - {id: A-1, diameter_mm: 915.6, speed_kmh: 300, km_since_reprofile: 85000}
  - {id: A-2, diameter_mm: 870.0, speed_kmh: 250, km_since_reprofile: 1000}
"""


def write(tmp_path, text, name="fleet.yaml"):
    path = tmp_path / name
    path.write_text(text)
    return path


def error_of(path) -> str:
    with pytest.raises(InputError) as info:
        load_fleet(path)
    message = str(info.value)
    assert "\n" not in message
    return message


def test_shipped_examples_load_and_agree():
    inline = load_fleet(ROOT / "configs" / "fleet-example.yaml")
    from_csv = load_fleet(ROOT / "configs" / "fleet-example-csv.yaml")
    assert len(inline.wheelsets) == 192
    assert inline.wheelsets.equals(from_csv.wheelsets)
    assert set(inline.wheelsets["speed_kmh"]) == {300.0, 250.0}
    assert inline.wheelsets["diameter_mm"].between(825, 921).all()


def test_a_minimal_fleet_loads(tmp_path):
    fleet = load_fleet(write(tmp_path, BASE))
    assert fleet.speed_levels_kmh == (300.0, 250.0)
    assert fleet.start_date.isoformat() == "2026-12-01"
    assert list(fleet.wheelsets["id"]) == ["A-1", "A-2"]


@pytest.mark.parametrize(
    "old, new, pattern",
    [
        ("speed_levels_kmh: [300, 250]\n", "", r"missing key 'speed_levels_kmh'"),
        ("  radius_loss_mm_per_10k_km: 0.05\n", "", r":5: missing key 'wear.radius_loss_mm_per_10k_km'"),
        ("speed_levels_kmh: [300, 250]", "speed_levels_kmh: [300, -250]", r":2: speed_levels_kmh.1 must be > 0"),
        ("speed_levels_kmh: [300, 250]", "speed_levels_kmh: 300", r":2: speed_levels_kmh must be a non-empty list"),
        ("speed_variation_kmh: 0.1", "speed_variation_kmh: fast", r":3: speed_variation_kmh must be a number"),
        (
            "speed_variation_kmh: 0.1",
            "speed_varation_kmh: 0.1",
            r":3: unknown key 'speed_varation_kmh' \(did you mean 'speed_variation_kmh'\?\)",
        ),
        ("limit_diameter_mm: 830", "limit_diameter_mm: 930", r"limit_diameter_mm \(930\) must be below"),
        ("turning: {cut_mm: 1.0}", "turning: {cut_mm: 0}", r":9: turning.cut_mm must be > 0"),
        ("  start_date: 2026-12-01", "  start_date: soon", r":8: wear.start_date must be a date"),
        ("diameter_mm: 915.6", "diameter_mm: big", r":11: wheelset 'A-1': diameter_mm must be a number, got 'big'"),
        ("diameter_mm: 915.6", "diameter_mm: .nan", r":11: wheelset 'A-1': diameter_mm must be finite, got nan"),
        ("diameter_mm: 915.6", "diameter_mm: -1", r":11: wheelset 'A-1': diameter_mm must be > 0"),
        ("speed_kmh: 300, km", "speed_kmh: 0, km", r":11: wheelset 'A-1': speed_kmh must be > 0"),
        ("speed_kmh: 300, km", "speed_kmh: 280, km", r"wheelset 'A-1': speed_kmh 280 is not one of speed_levels_kmh"),
        ("{id: A-2,", "{id: A-1,", r"duplicate wheelset id 'A-1'"),
        (
            "{id: A-2, diameter_mm: 870.0,",
            "{id: A-2, diamter_mm: 870.0,",
            r":12: wheelset 'A-2': unknown field 'diamter_mm' \(did you mean 'diameter_mm'\?\)",
        ),
        ("{id: A-2, diameter_mm: 870.0,", "{id: A-2,", r":12: wheelset 'A-2': missing field 'diameter_mm'"),
        ("vehicle: crh3", "vehicle: crh9", r":1: vehicle: unknown vehicle preset 'crh9' \(did you mean 'crh3'\?\)"),
        ("vehicle: crh3", "vehicle: missing.yaml", r":1: vehicle: .*missing.yaml: vehicle file not found"),
    ],
)
def test_each_problem_is_one_line_naming_file_line_and_field(tmp_path, old, new, pattern):
    assert old in BASE
    path = write(tmp_path, BASE.replace(old, new))
    message = error_of(path)
    assert str(path) in message
    assert re.search(pattern, message), message


def test_a_vehicle_file_that_fails_its_own_checks(tmp_path):
    vehicle = (ROOT / "configs" / "crh3.yaml").read_text().replace("{value: 1627.0,", "{value: -5,")
    write(tmp_path, vehicle, "bad-vehicle.yaml")
    message = error_of(write(tmp_path, BASE.replace("vehicle: crh3", "vehicle: bad-vehicle.yaml")))
    assert "bad-vehicle.yaml" in message and "wheelset_mass_kg" in message and "must be > 0" in message


def test_csv_problems_name_the_row_and_field(tmp_path):
    (tmp_path / "ws.csv").write_text(
        "id,diameter_mm,speed_kmh,km_since_reprofile\nB-1,900,300,0\nB-2,nine hundred,300,0\n"
    )
    fleet_text = BASE.split("wheelsets:")[0] + "wheelsets_csv: ws.csv\n"
    message = error_of(write(tmp_path, fleet_text))
    assert re.search(r"ws\.csv:3: wheelset 'B-2': diameter_mm must be a number > 0, got 'nine hundred'", message), (
        message
    )
    (tmp_path / "ws.csv").write_text("id,diameter,speed_kmh\nB-1,900,300\n")
    assert re.search(
        r"ws\.csv:1: missing column 'diameter_mm' \(is 'diameter' meant to be it\?\)", error_of(tmp_path / "fleet.yaml")
    )


def test_inline_and_csv_wheelsets_combine_and_duplicates_across_them_fail(tmp_path):
    (tmp_path / "ws.csv").write_text("id,diameter_mm,speed_kmh,km_since_reprofile\nB-1,900,300,0\n")
    fleet = load_fleet(write(tmp_path, BASE + "wheelsets_csv: ws.csv\n"))
    assert list(fleet.wheelsets["id"]) == ["A-1", "A-2", "B-1"]
    (tmp_path / "ws.csv").write_text("id,diameter_mm,speed_kmh,km_since_reprofile\nA-1,900,300,0\n")
    assert "duplicate wheelset id 'A-1'" in error_of(tmp_path / "fleet.yaml")


def test_a_missing_or_empty_km_since_reprofile_is_refused_with_file_line_and_column(tmp_path):
    """Planning a wheel from 0 km since its turning moves its next turning by months: never silently."""
    (tmp_path / "ws.csv").write_text("id,diameter_mm,speed_kmh\nB-1,900,300\n")
    message = error_of(write(tmp_path, BASE + "wheelsets_csv: ws.csv\n"))
    assert message.startswith(f"{tmp_path / 'ws.csv'}:1: missing column 'km_since_reprofile'")
    (tmp_path / "ws.csv").write_text("id,diameter_mm,speed_kmh,km_since_reprofile\nB-1,900,300,12\nB-2,900,300,\n")
    message = error_of(tmp_path / "fleet.yaml")
    assert message.startswith(f"{tmp_path / 'ws.csv'}:3: wheelset 'B-2': km_since_reprofile is empty")
    inline = BASE.replace(", km_since_reprofile: 1000}", "}")
    message = error_of(write(tmp_path, inline))
    assert "km_since_reprofile" in message and "fleet.yaml:" in message and "A-2" in message


def test_a_fleet_that_lacks_km_since_reprofile_states_its_default_and_the_plan_counts_it(tmp_path):
    (tmp_path / "ws.csv").write_text("id,diameter_mm,speed_kmh,km_since_reprofile\nB-1,900,300,12\nB-2,900,300,\n")
    text = BASE.replace(", km_since_reprofile: 1000}", "}") + "wheelsets_csv: ws.csv\n"
    fleet = load_fleet(write(tmp_path, text + "wheelset_defaults: {km_since_reprofile: 100000}\n"))
    km = dict(zip(fleet.wheelsets["id"], fleet.wheelsets["km_since_reprofile"], strict=True))
    assert km == {"A-1": 85000.0, "A-2": 100000.0, "B-1": 12.0, "B-2": 100000.0}
    assert fleet.defaulted == {"km_since_reprofile": 2}
    assert "wheelset_defaults.km_since_reprofil" in error_of(
        write(tmp_path, text + "wheelset_defaults: {km_since_reprofil: 1}\n")
    )


def test_a_level_above_the_vehicle_maximum_operating_speed_is_refused(tmp_path):
    message = error_of(
        write(tmp_path, BASE.replace("speed_levels_kmh: [300, 250]", "speed_levels_kmh: [300, 250, 400]"))
    )
    assert (
        "fleet.yaml:2: speed_levels_kmh.2 = 400 km/h is above the crh3 maximum operating speed of 350 km/h" in message
    )
    assert load_fleet(write(tmp_path, BASE.replace("[300, 250]", "[350, 300, 250]"))).speed_levels_kmh[0] == 350.0
    # the fleet file may lower the vehicle's maximum (a line's limit), never raise it
    lowered = BASE + "max_operating_speed_kmh: 280\n"
    message = error_of(write(tmp_path, lowered))
    assert "speed_levels_kmh.0 = 300 km/h is above the crh3 maximum operating speed of 280 km/h" in message
    assert "the fleet file's max_operating_speed_kmh" in message
    raised = error_of(write(tmp_path, BASE + "max_operating_speed_kmh: 420\n"))
    assert re.search(r"fleet.yaml:\d+: max_operating_speed_kmh = 420 km/h is above the crh3 vehicle's", raised)


def test_the_maximum_operating_speed_comes_from_the_vehicle_file(tmp_path):
    """A vehicle file of its own states its maximum; without one the fleet file may state it."""
    vehicle = (ROOT / "configs" / "crh3.yaml").read_text()
    (tmp_path / "v.yaml").write_text(vehicle.replace("{value: 350.0,", "{value: 240.0,"))
    message = error_of(write(tmp_path, BASE.replace("vehicle: crh3", "vehicle: v.yaml")))
    expected = "fleet.yaml:2: speed_levels_kmh.0 = 300 km/h is above the crh3 maximum operating speed of 240 km/h"
    assert expected in message
    assert "vehicle file's service.max_operating_speed_kmh" in message
    start, end = vehicle.index("service:"), vehicle.index("parameters:")
    (tmp_path / "v.yaml").write_text(vehicle[:start] + vehicle[end:])
    free = BASE.replace("vehicle: crh3", "vehicle: v.yaml").replace("[300, 250]", "[400, 300, 250]")
    assert load_fleet(write(tmp_path, free)).speed_levels_kmh[0] == 400.0
    assert "400 km/h is above" in error_of(write(tmp_path, free + "max_operating_speed_kmh: 350\n"))


def test_a_diameter_outside_the_life_is_not_an_input_error(tmp_path):
    fleet = load_fleet(write(tmp_path, BASE.replace("diameter_mm: 915.6", "diameter_mm: 825.0")))
    assert fleet.wheelsets["diameter_mm"].iloc[0] == 825.0


@settings(max_examples=40, deadline=None)
@given(st.one_of(st.text(max_size=12), st.integers(), st.floats(allow_nan=True), st.booleans(), st.none()))
def test_any_diameter_value_loads_or_is_an_input_error(tmp_path_factory, value):
    tmp_path = tmp_path_factory.mktemp("fuzz")
    import yaml

    text = BASE.replace(
        "diameter_mm: 915.6",
        "diameter_mm: " + yaml.safe_dump(value, default_flow_style=True).strip().removesuffix("...").strip(),
    )
    path = write(tmp_path, text)
    try:
        fleet = load_fleet(path)
    except InputError:
        return
    assert fleet.wheelsets["diameter_mm"].iloc[0] > 0


# --- every plausible range: refused with file, line, field, value and the range's reason -----------


def _range(*path: str) -> schema.Range:
    """The range in the row of the fleet key at ``path``."""
    key = next(k for k in schema.FLEET_KEYS if k.name == path[0])
    for name in path[1:]:
        key = key.named(name)
    assert key.plausible is not None, path
    return key.plausible


def _number_keys(keys: tuple[schema.Key, ...]) -> list[schema.Key]:
    """Every number key of ``keys`` and of their sections, custom mappings and map items."""
    out = []
    for key in keys:
        out += [key] if key.kind in (schema.Kind.NUMBER, schema.Kind.WHOLE) else []
        out += _number_keys(key.keys + ((key.item,) if key.item else ()))
    return out


#: (the range, the edit of BASE (old, new, or "" to append new), the message before " is not plausible")
RANGE_CASES = [
    (schema.SPEED_KMH, ("[300, 250]", "[300, 500]"), ":2: speed_levels_kmh.1 = 500"),
    (schema.SPEED_KMH, ("speed_kmh: 300, km", "speed_kmh: 460, km"), ":11: wheelset 'A-1': speed_kmh = 460"),
    (schema.SPEED_KMH, ("", "max_operating_speed_kmh: 10\n"), ":13: max_operating_speed_kmh = 10"),
    (schema.DIAMETER_MM, ("new_diameter_mm: 920", "new_diameter_mm: 2000"), ":4: wheel.new_diameter_mm = 2000"),
    (schema.DIAMETER_MM, ("diameter_mm: 870.0", "diameter_mm: 5000"), ":12: wheelset 'A-2': diameter_mm = 5000"),
    (
        schema.KM_SINCE_REPROFILE,
        ("km_since_reprofile: 85000", "km_since_reprofile: 6000000"),
        ":11: wheelset 'A-1': km_since_reprofile = 6e\\+06",
    ),
    (
        schema.KM_SINCE_REPROFILE,
        ("", "wheelset_defaults: {km_since_reprofile: 6000000}\n"),
        ":13: wheelset_defaults.km_since_reprofile = 6e\\+06",
    ),
    (schema.DIFFERENCE_MM, ("{cut_mm: 1.0}", "{car_difference_mm: 60}"), ":9: turning.car_difference_mm = 60"),
    (schema.SPEED_SPREAD_KMH, ("speed_variation_kmh: 0.1", "speed_variation_kmh: 31"), ":3: speed_variation_kmh = 31"),
    (
        schema.WHEEL_LIFE_MM,
        ("new_diameter_mm: 920", "new_diameter_mm: 1100"),
        r":4: the wheel life \(new - limit, mm\) = 270",
    ),
    (
        schema.F2_RELATIVE,
        ("", "fixed_frequency_hz: 5000\n"),
        r":13: fixed_frequency_hz = 5000 Hz is not plausible for 'crh3' \(model f2 [0-9.]+ Hz;",
    ),
    (_range("wear", "radius_loss_mm_per_10k_km"), ("_km: 0.05", "_km: 5"), ":6: wear.radius_loss_mm_per_10k_km = 5"),
    (_range("wear", "km_per_day"), ("km_per_day: 2500", "km_per_day: 20000"), ":7: wear.km_per_day = 20000"),
    (_range("turning", "cut_mm"), ("{cut_mm: 1.0}", "{cut_mm: 40}"), ":9: turning.cut_mm = 40"),
    (_range("turning", "interval_km"), ("{cut_mm: 1.0}", "{interval_km: 1000}"), ":9: turning.interval_km = 1000"),
    (_range("planning", "horizon_km"), ("", "planning: {horizon_km: 100}\n"), ":13: planning.horizon_km = 100"),
    (
        _range("fixed_frequency_hz", "sd_hz"),
        ("", "fixed_frequency_hz: {value: 586, sd_hz: 900}\n"),
        ":13: fixed_frequency_hz.sd_hz = 900",
    ),
]


@pytest.mark.parametrize(("plausible", "edit", "expected"), RANGE_CASES)
def test_a_value_outside_its_range_is_one_line_with_the_range_reason(tmp_path, plausible, edit, expected):
    old, new = edit
    assert old in BASE
    path = write(tmp_path, BASE.replace(old, new) if old else BASE + new)
    message = error_of(path)
    assert re.match(rf"^{re.escape(str(path))}{expected}", message), message
    assert message.endswith(f"{plausible.why})") and "is not plausible" in message, message


def test_every_range_of_the_schema_has_a_case():
    ranges = {id(k.plausible) for k in _number_keys(schema.FLEET_KEYS) if k.plausible is not None}
    ranges |= {id(schema.WHEEL_LIFE_MM), id(schema.F2_RELATIVE)}
    assert ranges == {id(plausible) for plausible, _, _ in RANGE_CASES}


def test_a_wheelset_csv_column_outside_its_range_names_the_row(tmp_path):
    (tmp_path / "ws.csv").write_text("id,diameter_mm,speed_kmh,km_since_reprofile\nB-1,900,300,0\nB-2,5000,300,0\n")
    message = error_of(write(tmp_path, BASE.split("wheelsets:")[0] + "wheelsets_csv: ws.csv\n"))
    why = schema.DIAMETER_MM.why
    assert message.endswith(f"ws.csv:3: wheelset 'B-2': diameter_mm = 5000 is not plausible ({why})"), message

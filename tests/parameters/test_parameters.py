"""The parameter schema, the shipped CRH3 set, vehicle-file validation and ``--set`` overrides."""

from __future__ import annotations

import dataclasses
import math
import re
from pathlib import Path

import pytest
import yaml
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

from wheelmaint.errors import InputError
from wheelmaint.parameters import (
    PARAMETER_SPECS,
    SPEC_BY_KEY,
    VALID_SOURCES,
    VehicleParameters,
    list_presets,
    load_vehicle,
    parse_overrides,
    vehicle_to_yaml_text,
)

REPO = Path(__file__).resolve().parents[2]
CONFIG = REPO / "configs" / "crh3.yaml"
PRESET_TEXT = CONFIG.read_text(encoding="utf-8")
SPEC_KEYS = [spec.key for spec in PARAMETER_SPECS]
SI_ATTRS = [spec.attr for spec in PARAMETER_SPECS]
NOT_FROM_PAPER = ("assumed", "calibrated", "literature")


@pytest.fixture(scope="module")
def preset() -> VehicleParameters:
    return load_vehicle("crh3")


def _line_of(text: str, key: str) -> int:
    """1-based line of the parameter entry ``key`` in a vehicle file text."""
    for number, line in enumerate(text.splitlines(), start=1):
        if line.strip().startswith(f"{key}:"):
            return number
    raise AssertionError(f"{key} not in text")


def _set_value(text: str, key: str, value: str) -> str:
    """The vehicle file text with the value of entry ``key`` replaced by the YAML text ``value``."""
    pattern = re.compile(rf"^(\s*{re.escape(key)}: \{{value: )([^,]+)(,)", re.MULTILINE)
    new, count = pattern.subn(lambda m: f"{m.group(1)}{value}{m.group(3)}", text)
    assert count == 1, key
    return new


def _write(tmp_path: Path, text: str, name: str = "vehicle.yaml") -> Path:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def _si_values(vehicle: VehicleParameters) -> dict[str, float]:
    return {attr: getattr(vehicle, attr) for attr in SI_ATTRS}


# --- the schema and the shipped preset ---------------------------------------------------------------------------


def test_schema_keys_and_attrs_are_unique_and_cover_the_dataclass():
    assert len(set(SPEC_KEYS)) == len(SPEC_KEYS)
    assert len(set(SI_ATTRS)) == len(SI_ATTRS)
    not_parameters = {"name", "provenance", "origin", "header", "max_operating_speed"}  # labels; a service limit
    value_fields = {f.name for f in dataclasses.fields(VehicleParameters)} - not_parameters
    assert set(SI_ATTRS) == value_fields


def test_crh3_is_a_listed_preset_and_configs_file_is_the_same_file():
    assert "crh3" in list_presets()
    preset_file = REPO / "wheelmaint" / "presets" / "crh3.yaml"
    assert CONFIG.resolve().samefile(preset_file)


def test_shipped_preset_loads_with_every_spec_key(preset):
    assert preset.name == "crh3"
    raw = yaml.safe_load(PRESET_TEXT)["parameters"]
    assert list(raw) == SPEC_KEYS  # same keys, schema order
    assert set(preset.provenance) == set(SPEC_KEYS)
    for spec in PARAMETER_SPECS:
        value = getattr(preset, spec.attr)
        assert isinstance(value, float) and math.isfinite(value), spec.key
        assert spec.check(preset.value_in_yaml_units(spec.key)) is None, spec.key


@pytest.mark.parametrize("key", SPEC_KEYS)
def test_every_entry_has_a_valid_source_and_a_note(preset, key):
    prov = preset.provenance[key]
    assert prov["source"] in VALID_SOURCES, (key, prov["source"])
    assert prov["note"].strip(), key


def test_parameters_not_given_in_the_paper_are_documented(preset):
    not_given = {key: prov for key, prov in preset.provenance.items() if prov["source"] in NOT_FROM_PAPER}
    # the CRH3 set does have such parameters (kx, cx, ky, cy, psi, A0, phi0, rho, bw)
    assert {"lateral_stiffness_MN_per_m", "lateral_damping_kNs_per_m", "yaw_angle_deg"} <= set(not_given)
    assert {"longitudinal_stiffness_MN_per_m", "initial_polygon_amplitude_um"} <= set(not_given)
    for key, prov in not_given.items():
        note = prov["note"].strip()
        # more than a symbol name: a sentence saying why the value is what it is
        assert len(note) >= 20 and len(note.split()) >= 4, (key, note)


def test_preset_name_and_path_load_the_same_values(preset):
    by_path = load_vehicle(CONFIG)
    assert _si_values(by_path) == _si_values(preset)
    assert by_path.digest() == preset.digest()


def test_load_vehicle_passes_a_vehicle_through(preset):
    assert load_vehicle(preset) is preset


def test_unknown_preset_suggests_the_nearest():
    with pytest.raises(InputError, match=r"unknown vehicle preset 'crh'.*did you mean 'crh3'"):
        load_vehicle("crh")


# --- YAML round trip -----------------------------------------------------------------------------------------------


def test_yaml_text_round_trip(preset, tmp_path):
    path = _write(tmp_path, vehicle_to_yaml_text(preset))
    again = load_vehicle(path)
    assert _si_values(again) == _si_values(preset)
    assert again.yaml_values() == preset.yaml_values()
    assert again.name == preset.name
    assert again.provenance == preset.provenance
    assert dict(again.header) == dict(preset.header)
    assert again.digest() == preset.digest()


def test_yaml_text_of_the_preset_is_the_shipped_file(preset):
    assert vehicle_to_yaml_text(preset) == PRESET_TEXT


def test_round_trip_keeps_overridden_values(preset, tmp_path):
    changed = preset.with_overrides(
        {"lateral_damping_kNs_per_m": 50.0, "wheel_diameter_mm": 860.5, "initial_polygon_order": 20.0}
    )
    again = load_vehicle(_write(tmp_path, vehicle_to_yaml_text(changed)))
    assert _si_values(again) == _si_values(changed)
    assert again.cy == 50e3
    assert again.n0 == 20.0


# --- vehicle-file validation ----------------------------------------------------------------------------------------


def test_unknown_key_names_file_line_and_nearest_key(tmp_path):
    line = _line_of(PRESET_TEXT, "wheel_load_kN")
    path = _write(tmp_path, PRESET_TEXT.replace("  wheel_load_kN:", "  wheel_lod_kN:"))
    with pytest.raises(InputError) as info:
        load_vehicle(path)
    message = str(info.value)
    assert f"{path}:{line}:" in message
    assert "unknown parameter 'wheel_lod_kN'" in message
    assert "did you mean 'wheel_load_kN'" in message


def test_unknown_top_level_key_names_line_and_suggests(tmp_path):
    path = _write(tmp_path, PRESET_TEXT.replace("\ndescription:", "\ndescripton:"))
    line = _line_of(PRESET_TEXT, "description")
    with pytest.raises(
        InputError,
        match=rf"{re.escape(str(path))}:{line}: unknown top-level key 'descripton'"
        r".*did you mean 'description'",
    ):
        load_vehicle(path)


def test_unknown_entry_field_is_refused(tmp_path):
    path = _write(tmp_path, PRESET_TEXT.replace("{value: 80.0, source: Table 1,", "{value: 80.0, sorce: Table 1,"))
    with pytest.raises(InputError, match=r"wheel_load_kN: unknown field\(s\) \['sorce'\]"):
        load_vehicle(path)


def test_entry_without_value_is_refused(tmp_path):
    path = _write(tmp_path, PRESET_TEXT.replace("{value: 80.0, source: Table 1,", "{source: Table 1,"))
    with pytest.raises(InputError, match=r"wheel_load_kN: missing 'value'"):
        load_vehicle(path)


@pytest.mark.parametrize("key", ["car_body_mass_kg", "yaw_angle_deg", "wear_work_threshold_J_per_m2"])
def test_missing_key_is_named(tmp_path, key):
    text = "".join(line for line in PRESET_TEXT.splitlines(keepends=True) if not line.strip().startswith(f"{key}:"))
    path = _write(tmp_path, text)
    with pytest.raises(InputError, match=rf"{re.escape(str(path))}:\d+: missing parameter\(s\): {key}$"):
        load_vehicle(path)


def test_missing_parameters_section(tmp_path):
    path = _write(tmp_path, "name: x\ndescription: no parameters\n")
    with pytest.raises(InputError, match="'parameters' must be a mapping"):
        load_vehicle(path)


@pytest.mark.parametrize(
    ("yaml_value", "expected"),
    [
        ("abc", "must be a number, got str 'abc'"),
        ("'40384'", "must be a number, got str '40384'"),
        ("true", "must be a number, got bool True"),
        ("[1, 2]", "must be a number, got list [1, 2]"),
        ("null", "must be a number, got NoneType None"),
    ],
)
def test_wrong_type_names_file_line_key_and_type(tmp_path, yaml_value, expected):
    key = "car_body_mass_kg"
    path = _write(tmp_path, _set_value(PRESET_TEXT, key, yaml_value))
    with pytest.raises(InputError) as info:
        load_vehicle(path)
    assert str(info.value) == f"{path}:{_line_of(PRESET_TEXT, key)}: {key}: {expected}"


def test_bare_value_without_mapping_is_accepted_as_unspecified(tmp_path):
    text = re.sub(r"^  wheel_load_kN: .*$", "  wheel_load_kN: 85", PRESET_TEXT, flags=re.MULTILINE)
    vehicle = load_vehicle(_write(tmp_path, text))
    assert vehicle.p0 == 85e3
    assert vehicle.provenance["wheel_load_kN"]["source"] == "unspecified"


@pytest.mark.parametrize(
    ("key", "yaml_value", "expected"),
    [
        ("car_body_mass_kg", "-1.0", "must be > 0, got -1.0"),
        ("wheelset_mass_kg", "0", "must be > 0, got 0"),
        ("primary_stiffness_MN_per_m", "0.0", "must be > 0, got 0.0"),
        ("lateral_stiffness_MN_per_m", "0", "must be > 0, got 0"),
        ("lateral_damping_kNs_per_m", "-5", "must be >= 0, got -5"),
        ("yaw_angle_deg", "0", "must be > 0, got 0"),
        ("yaw_angle_deg", "6", "must be < 5, got 6"),
        ("yaw_angle_deg", "5", "must be < 5, got 5"),
        ("car_body_mass_kg", ".nan", "must be finite, got nan"),
        ("wheel_load_kN", ".inf", "must be finite, got inf"),
        ("initial_polygon_order", "3.5", "must be a whole number, got 3.5"),
        ("initial_polygon_order", "-1", "must be >= 0, got -1"),
        ("max_static_friction", "2.5", "must be < 2, got 2.5"),
    ],
)
def test_non_physical_values_are_refused(tmp_path, key, yaml_value, expected):
    path = _write(tmp_path, _set_value(PRESET_TEXT, key, yaml_value))
    with pytest.raises(InputError) as info:
        load_vehicle(path)
    assert str(info.value) == f"{path}:{_line_of(PRESET_TEXT, key)}: {key}: {expected}"


def test_zero_damping_is_allowed(tmp_path):
    vehicle = load_vehicle(_write(tmp_path, _set_value(PRESET_TEXT, "lateral_damping_kNs_per_m", "0")))
    assert vehicle.cy == 0.0


def test_sliding_friction_above_static_friction_is_refused(tmp_path):
    path = _write(tmp_path, _set_value(PRESET_TEXT, "sliding_friction", "0.6"))
    with pytest.raises(InputError, match=r"sliding_friction \(0\.6\) must not exceed max_static_friction \(0\.5\)"):
        load_vehicle(path)


def test_sliding_friction_equal_to_static_friction_is_allowed(tmp_path):
    vehicle = load_vehicle(_write(tmp_path, _set_value(PRESET_TEXT, "sliding_friction", "0.5")))
    assert vehicle.mu_s == vehicle.mu_m == 0.5


def test_severe_wear_coefficient_below_mild_is_refused(tmp_path):
    path = _write(tmp_path, _set_value(PRESET_TEXT, "wear_coefficient_severe_kg_per_J", "1.0e-09"))
    with pytest.raises(InputError, match="wear_coefficient_severe_kg_per_J must be >= wear_coefficient_mild"):
        load_vehicle(path)


def test_huge_integer_value_is_an_input_error(tmp_path):
    path = _write(tmp_path, _set_value(PRESET_TEXT, "car_body_mass_kg", "9" * 400))
    with pytest.raises(InputError, match="car_body_mass_kg"):
        load_vehicle(path)


# --- parse_overrides -------------------------------------------------------------------------------------------------


def test_parse_overrides_reads_numbers():
    assert parse_overrides(["lateral_damping_kNs_per_m=50", " yaw_angle_deg = 0.3 ", "wheel_load_kN=8e1"]) == {
        "lateral_damping_kNs_per_m": 50.0,
        "yaw_angle_deg": 0.3,
        "wheel_load_kN": 80.0,
    }
    assert parse_overrides([]) == {}


def test_parse_overrides_unknown_key_suggests_nearest():
    with pytest.raises(
        InputError,
        match=r"unknown parameter 'lateral_dampng_kNs_per_m' "
        r"\(did you mean 'lateral_damping_kNs_per_m'\?\)",
    ):
        parse_overrides(["lateral_dampng_kNs_per_m=50"])


def test_parse_overrides_unknown_key_far_from_any_has_no_hint():
    with pytest.raises(InputError) as info:
        parse_overrides(["zzzz=1"])
    assert "unknown parameter 'zzzz'" in str(info.value)
    assert "did you mean" not in str(info.value)


@pytest.mark.parametrize("text", ["abc", "", "5 kN", "1,5", "0x10", "--1"])
def test_parse_overrides_non_numeric_value(text):
    with pytest.raises(InputError, match=rf"value '{re.escape(text)}' is not a number"):
        parse_overrides([f"lateral_damping_kNs_per_m={text}"])


@pytest.mark.parametrize("item", ["lateral_damping_kNs_per_m", "lateral_damping_kNs_per_m:50", ""])
def test_parse_overrides_missing_equals(item):
    with pytest.raises(InputError, match="expected KEY=VALUE"):
        parse_overrides([item])


@pytest.mark.parametrize(
    ("item", "problem"),
    [
        ("yaw_angle_deg=6", "must be < 5"),
        ("yaw_angle_deg=0", "must be > 0"),
        ("wheelset_mass_kg=-1", "must be > 0"),
        ("lateral_damping_kNs_per_m=nan", "must be finite"),
        ("lateral_damping_kNs_per_m=1e400", "must be finite"),
        ("initial_polygon_order=2.5", "must be a whole number"),
    ],
)
def test_parse_overrides_checks_bounds(item, problem):
    with pytest.raises(InputError, match=problem):
        parse_overrides([item])


# --- with_overrides and digest ---------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("key", "value", "attr", "si"),
    [
        ("lateral_damping_kNs_per_m", 50, "cy", 50e3),
        ("lateral_stiffness_MN_per_m", 3000, "ky", 3000e6),
        ("wheel_load_kN", 75, "p0", 75e3),
        ("wheel_diameter_mm", 860, "diameter", 0.86),
        ("mass_eccentricity_um", 2, "ew", 2e-6),
        ("yaw_angle_deg", 0.3, "psi", math.radians(0.3)),
        ("initial_polygon_phase_deg", 90, "phi0", math.pi / 2),
        ("wheelset_mass_kg", 1500, "mw", 1500.0),
    ],
)
def test_with_overrides_converts_to_si(preset, key, value, attr, si):
    changed = preset.with_overrides({key: value})
    assert getattr(changed, attr) == pytest.approx(si, rel=1e-12)
    assert changed.value_in_yaml_units(key) == pytest.approx(value, rel=1e-12)
    for other in SI_ATTRS:
        if other != attr:
            assert getattr(changed, other) == getattr(preset, other), other
    assert getattr(preset, attr) != getattr(changed, attr)  # the original is untouched


def test_with_overrides_exact_damping_scale(preset):
    assert preset.with_overrides(parse_overrides(["lateral_damping_kNs_per_m=50"])).cy == 50e3


def test_with_overrides_refuses_bad_input(preset):
    with pytest.raises(InputError, match="did you mean 'lateral_damping_kNs_per_m'"):
        preset.with_overrides({"lateral_damping_kN": 50.0})
    with pytest.raises(InputError, match="yaw_angle_deg: must be < 5"):
        preset.with_overrides({"yaw_angle_deg": 6.0})
    with pytest.raises(InputError, match="must be a number"):
        preset.with_overrides({"wheel_load_kN": "80"})
    with pytest.raises(InputError, match="must not exceed max_static_friction"):
        preset.with_overrides({"sliding_friction": 0.7})


def test_with_overrides_cross_check_sees_both_new_values(preset):
    changed = preset.with_overrides({"max_static_friction": 0.8, "sliding_friction": 0.7})
    assert (changed.mu_m, changed.mu_s) == (0.8, 0.7)


def test_digest_is_stable(preset):
    again = load_vehicle("crh3")
    assert re.fullmatch(r"[0-9a-f]{16}", preset.digest())
    assert again.digest() == preset.digest()
    assert preset.with_overrides({}).digest() == preset.digest()
    same = preset.with_overrides({"wheel_load_kN": preset.value_in_yaml_units("wheel_load_kN")})
    assert same.digest() == preset.digest()
    # name, origin and provenance are labels, not values
    assert dataclasses.replace(preset, name="other", origin="elsewhere").digest() == preset.digest()


@pytest.mark.parametrize(
    "key",
    [
        "lateral_damping_kNs_per_m",
        "yaw_angle_deg",
        "wheel_load_kN",
        "initial_polygon_order",
        "wear_coefficient_mild_kg_per_J",
    ],
)
def test_digest_changes_when_a_value_changes(preset, key):
    old = preset.value_in_yaml_units(key)
    new = old + 1 if SPEC_BY_KEY[key].integer else old * 1.01
    assert preset.with_overrides({key: new}).digest() != preset.digest()


# --- property tests --------------------------------------------------------------------------------------------------


def _in_bounds(spec):
    if spec.integer:
        lo = 0 if spec.lower is None else math.ceil(spec.lower) + (0 if spec.lower_inclusive else 1)
        hi = 10**6 if spec.upper is None else math.floor(spec.upper) - (0 if spec.upper_inclusive else 1)
        return st.integers(min_value=lo, max_value=hi)
    return st.floats(
        min_value=spec.lower,
        max_value=spec.upper,
        exclude_min=spec.lower is not None and not spec.lower_inclusive,
        exclude_max=spec.upper is not None and not spec.upper_inclusive,
        allow_nan=False,
        allow_infinity=False,
    )


PROPERTY_KEYS = [
    "lateral_damping_kNs_per_m",
    "yaw_angle_deg",
    "lugre_stiffness_N_per_m",
    "wheel_diameter_mm",
    "initial_polygon_order",
    "initial_polygon_phase_deg",
    "wear_coefficient_mild_kg_per_J",
]


@st.composite
def _key_and_value(draw):
    key = draw(st.sampled_from(PROPERTY_KEYS))
    return key, draw(_in_bounds(SPEC_BY_KEY[key]))


@settings(max_examples=300, deadline=None)
@given(_key_and_value())
def test_parse_overrides_round_trips_in_bounds_values(key_value):
    key, value = key_value
    parsed = parse_overrides([f"{key}={value!r}"])
    assert parsed == {key: value}
    assert parsed[key] == value and (math.copysign(1, parsed[key]) == math.copysign(1, value))


def _is_number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.filter_too_much])
@given(st.text().filter(lambda t: not _is_number(t)))
@example("")
@example("\udcff")  # an undecodable argv byte under surrogateescape
@example("1e5kN")
@example("infinity!")
@example("=5")
def test_parse_overrides_non_numbers_are_input_errors(text):
    with pytest.raises(InputError, match="is not a number"):
        parse_overrides([f"lateral_damping_kNs_per_m={text}"])


@settings(max_examples=200, deadline=None)
@given(st.text(min_size=1).filter(lambda t: "=" not in t and t.strip() not in SPEC_BY_KEY))
def test_parse_overrides_unknown_keys_are_input_errors(key):
    with pytest.raises(InputError, match="unknown parameter"):
        parse_overrides([f"{key}=1"])


# --- the service section: the maximum operating speed (issue 21) ---------------------------------


@pytest.mark.parametrize(("preset", "digest"), [("crh3", "db14685a73c07a9a"), ("crh3-modal", "85232a6e9b35253b")])
def test_the_maximum_operating_speed_is_the_vehicles_and_leaves_the_digest_alone(preset, digest):
    """The presets state 350 km/h; the digest (the key of the shipped atlases) is the one they had
    before the vehicle file had a service section, and no service limit enters it."""
    vehicle = load_vehicle(preset)
    assert vehicle.max_operating_speed * 3.6 == pytest.approx(350.0, rel=1e-12)
    assert vehicle.digest() == digest
    assert dataclasses.replace(vehicle, max_operating_speed=100.0).digest() == digest


def test_a_vehicle_file_without_a_service_section_states_no_maximum(tmp_path):
    text = CONFIG.read_text()
    start, end = text.index("service:"), text.index("parameters:")
    path = tmp_path / "v.yaml"
    path.write_text(text[:start] + text[end:])
    vehicle = load_vehicle(path)
    assert math.isnan(vehicle.max_operating_speed)
    assert vehicle.digest() == load_vehicle("crh3").digest()


@pytest.mark.parametrize(
    ("entry", "fragment"),
    [
        ("{value: 900}", "service.max_operating_speed_kmh: must be within 20-600 km/h, got 900"),
        ("{value: fast}", "service.max_operating_speed_kmh: must be a number of km/h"),
        ("{value: 350, unit: kmh}", "unknown field(s) ['unit']"),
        ("{source: assumed}", "missing 'value'"),
    ],
)
def test_a_bad_maximum_operating_speed_names_its_line(tmp_path, entry, fragment):
    text = CONFIG.read_text()
    line = next(s for s in text.splitlines() if s.startswith("  max_operating_speed_kmh:"))
    number = text.splitlines().index(line) + 1
    path = tmp_path / "v.yaml"
    path.write_text(text.replace(line, f"  max_operating_speed_kmh: {entry}"))
    with pytest.raises(InputError) as info:
        load_vehicle(path)
    assert f"v.yaml:{number}:" in str(info.value) and fragment in str(info.value)


def test_an_unknown_service_key_is_refused_with_a_suggestion(tmp_path):
    text = CONFIG.read_text().replace("  max_operating_speed_kmh:", "  max_operating_sped_kmh:")
    path = tmp_path / "v.yaml"
    path.write_text(text)
    with pytest.raises(InputError, match="did you mean 'max_operating_speed_kmh'"):
        load_vehicle(path)


def test_the_service_section_survives_a_round_trip_through_the_vehicle_file(tmp_path):
    path = tmp_path / "v.yaml"
    path.write_text(vehicle_to_yaml_text(load_vehicle("crh3")))
    assert load_vehicle(path).max_operating_speed == load_vehicle("crh3").max_operating_speed

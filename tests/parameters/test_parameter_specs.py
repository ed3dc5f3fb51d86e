"""The vehicle parameter schema's table (``wheelmaint/parameter_specs.toml``) and its reader."""

from __future__ import annotations

import dataclasses
import math
import tomllib
from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st

from wheelmaint.parameter_specs import (
    DEG,
    KN,
    MN,
    PARAMETER_SPECS,
    SPECS_TABLE,
    UNIT_SCALES,
    specs_from_table,
)
from wheelmaint.parameters import VehicleParameters

REPO = Path(__file__).resolve().parents[2]
TABLE = tomllib.loads((REPO / "wheelmaint" / SPECS_TABLE).read_text(encoding="utf-8"))

#: How each unit is spelled at the end of a key (the style rule: the unit in the name); "1" is a
#: dimensionless value, whose key carries no unit.
KEY_SPELLING = {
    "kg": "_kg",
    "kN": "_kN",
    "MN/m": "_MN_per_m",
    "kN s/m": "_kNs_per_m",
    "N/m": "_N_per_m",
    "N s/m": "_Ns_per_m",
    "s/m": "_s_per_m",
    "m/s": "_m_per_s",
    "mm": "_mm",
    "um": "_um",
    "deg": "_deg",
    "kg/m3": "_kg_per_m3",
    "kg/J": "_kg_per_J",
    "J/m2": "_J_per_m2",
}


def _row(**fields):
    return {"attr": "x", "unit": "kg", "description": "d", "affects": "a", **fields}


def test_the_table_gives_every_si_attribute_of_a_parameter_set_in_order():
    names = [f.name for f in dataclasses.fields(VehicleParameters)]
    assert [spec.attr for spec in PARAMETER_SPECS] == names[: names.index("name")]  # the model's values
    assert [spec.key for spec in PARAMETER_SPECS] == list(TABLE)


@pytest.mark.parametrize("key", list(TABLE))
def test_each_key_names_the_unit_its_scale_converts(key):
    unit = TABLE[key]["unit"]
    if unit == "1":
        assert not any(key.endswith(spelling) for spelling in KEY_SPELLING.values()), key
    else:
        assert key.endswith(KEY_SPELLING[unit]), (key, unit)


def test_unit_scales_convert_to_si():
    assert set(KEY_SPELLING) | {"1"} == set(UNIT_SCALES)
    assert UNIT_SCALES["MN/m"] == MN == 1e6 and UNIT_SCALES["kN s/m"] == UNIT_SCALES["kN"] == KN == 1e3
    assert UNIT_SCALES["mm"] == 1e-3 and UNIT_SCALES["um"] == 1e-6
    assert UNIT_SCALES["deg"] == DEG and math.isclose(180 * DEG, math.pi, rel_tol=1e-15)


@pytest.mark.parametrize(
    ("fields", "message"),
    [
        (_row(maximum=3.0), r"\[k\]: unknown field\(s\) \['maximum'\]"),
        ({"attr": "x", "unit": "kg", "affects": "a"}, r"\[k\]: .*missing text field\(s\) \['description'\]"),
        (_row(unit="MN"), r"\[k\]: unit 'MN' is not one of"),
        (_row(above=0, at_least=0), r"\[k\]: at_least must be a number, and the only lower bound"),
        (_row(below="10"), r"\[k\]: below must be a number"),
        (_row(at_most=True), r"\[k\]: at_most must be a number"),
        (_row(integer="yes"), r"\[k\]: integer must be true or false"),
        (1.0, r"\[k\]: must be a table of fields, got float 1.0"),
        (_row(below=math.inf), r"\[k\]: below must be finite \(leave the bound out for none\), got inf"),
        (_row(above=math.nan), r"\[k\]: above must be finite"),
        (_row(above=5, below=5), r"\[k\]: the lower bound 5 is not below the upper 5"),
        (_row(at_least=5, below=5), r"\[k\]: the lower bound 5 is not below the upper 5"),
        (_row(at_least=6, at_most=5), r"\[k\]: the lower bound 6 is not below the upper 5"),
        (_row(below=10**400), r"\[k\]: below must be finite"),
    ],
)
def test_a_malformed_row_is_refused_naming_the_key_and_field(fields, message):
    with pytest.raises(ValueError, match=message):
        specs_from_table({"k": fields}, origin="table.toml")


def test_two_keys_for_one_attribute_are_refused():
    with pytest.raises(ValueError, match=r"table.toml: an attr names two keys: \['x'\]"):
        specs_from_table({"a_kg": _row(), "b_kg": _row()}, origin="table.toml")


@given(
    st.floats(-1e6, 1e6, allow_nan=False),
    st.sampled_from(["above", "at_least", "below", "at_most"]),
)
def test_a_bound_word_says_whether_the_bound_itself_is_accepted(bound, word):
    (spec,) = specs_from_table({"k": _row(**{word: bound})})
    inclusive = word.startswith("at_")
    inside = math.nextafter(bound, math.inf if word in ("above", "at_least") else -math.inf)
    outside = math.nextafter(bound, -math.inf if word in ("above", "at_least") else math.inf)
    assert (spec.check(bound) is None) == inclusive
    assert spec.check(inside) is None
    problem = spec.check(outside)
    op = {"above": ">", "at_least": ">=", "below": "<", "at_most": "<="}[word]
    assert problem == f"must be {op} {bound:g}, got {outside!r}"


def test_only_the_order_of_polygons_must_be_whole():
    assert [spec.key for spec in PARAMETER_SPECS if spec.integer] == ["initial_polygon_order"]
    (spec,) = specs_from_table({"k": _row(integer=True)})
    assert spec.check(2.5) == "must be a whole number, got 2.5" and spec.check(3.0) is None


def test_a_closed_one_point_range_is_a_range():
    (spec,) = specs_from_table({"k": _row(at_least=5, at_most=5)})
    assert spec.check(5) is None and spec.check(5.1) is not None

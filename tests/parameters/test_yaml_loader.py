"""Safe YAML loading of vehicle files: every bad file is one InputError naming the file (and line)."""

from __future__ import annotations

import re
import time
from pathlib import Path

import pytest
import yaml
from hypothesis import example, given, settings
from hypothesis import strategies as st

from wheelmaint.errors import InputError
from wheelmaint.io.yamlio import YamlDocument, load_yaml
from wheelmaint.parameters import load_vehicle

REPO = Path(__file__).resolve().parents[2]
PRESET_TEXT = (REPO / "configs" / "crh3.yaml").read_text(encoding="utf-8")


def _write_text(tmp_path: Path, text: str, name: str = "vehicle.yaml") -> Path:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def _write_bytes(tmp_path: Path, data: bytes, name: str = "vehicle.yaml") -> Path:
    path = tmp_path / name
    path.write_bytes(data)
    return path


def _load_error(path) -> str:
    with pytest.raises(InputError) as info:
        load_vehicle(path)
    message = str(info.value)
    assert "\n" not in message
    return message


# --- files that are not YAML text ------------------------------------------------------------------------------------


def test_missing_file(tmp_path):
    path = tmp_path / "nope.yaml"
    assert _load_error(path) == f"{path}: vehicle file not found"


def test_missing_file_with_yml_suffix(tmp_path):
    path = tmp_path / "sub" / "nope.yml"
    assert _load_error(path) == f"{path}: vehicle file not found"


def test_directory(tmp_path):
    folder = tmp_path / "cfg.yaml"
    folder.mkdir()
    assert _load_error(folder) == f"{folder}: is a directory, expected a vehicle file"
    assert _load_error(tmp_path).startswith(f"{tmp_path}: is a directory")  # existing path without suffix


@pytest.mark.parametrize("text", ["", "\n\n", "  \n", "# only a comment\n"])
def test_empty_file(tmp_path, text):
    path = _write_text(tmp_path, text)
    assert _load_error(path) == f"{path}: vehicle file is empty"


def test_binary_garbage_with_nul_bytes(tmp_path):
    path = _write_bytes(tmp_path, b"\x7fELF\x02\x01\x01\x00\x00\x00\x00" + bytes(range(256)))
    assert _load_error(path) == f"{path}: vehicle file holds binary data (NUL bytes), expected text"


def test_utf16_file_is_binary(tmp_path):
    path = _write_bytes(tmp_path, PRESET_TEXT[:200].encode("utf-16"))
    assert "binary data" in _load_error(path)


def test_invalid_utf8(tmp_path):
    path = _write_bytes(tmp_path, b"name: caf\xe9\nparameters: {}\n")
    assert _load_error(path) == f"{path}: vehicle file is not valid UTF-8 (byte 9)"


def test_utf8_bom_is_accepted(tmp_path):
    path = _write_bytes(tmp_path, b"\xef\xbb\xbf" + PRESET_TEXT.encode("utf-8"))
    assert load_vehicle(path).name == "crh3"


# --- YAML that is not a vehicle file ---------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("text", "line"),
    [
        ("name: x\nparameters:\n  a: 1\n    b: 2\n", 4),
        ("name: x\nparameters: [1, 2\n", 3),
        ('name: x\ndescription: "unterminated\n', 3),
        ("name: x\n\tparameters: {}\n", 2),
        ("name: x\n---\nname: y\n", 2),
    ],
)
def test_yaml_syntax_error_names_the_line(tmp_path, text, line):
    path = _write_text(tmp_path, text)
    message = _load_error(path)
    assert message.startswith(f"{path}:{line}: invalid YAML: "), message
    assert re.search(r":\d+:", message)


def test_syntax_error_in_the_preset_names_the_line(tmp_path):
    lines = PRESET_TEXT.splitlines(keepends=True)
    index = next(i for i, line in enumerate(lines) if line.strip().startswith("wheel_load_kN:"))
    lines[index] = lines[index].replace("{value: 80.0,", "{value: 80.0,,,[")
    path = _write_text(tmp_path, "".join(lines))
    message = _load_error(path)
    assert re.match(rf"{re.escape(str(path))}:(\d+): invalid YAML", message)
    reported = int(re.match(rf"{re.escape(str(path))}:(\d+):", message).group(1))
    assert abs(reported - (index + 1)) <= 1, message


@pytest.mark.parametrize("text", ["- a\n- b\n", "[1, 2, 3]\n", "just a string\n", "42\n", "---\n", "~\n"])
def test_top_level_must_be_a_mapping(tmp_path, text):
    path = _write_text(tmp_path, text)
    assert _load_error(path) == f"{path}: vehicle file must be a mapping with a 'parameters' section"


@pytest.mark.parametrize(
    "tag",
    [
        '!!python/object/apply:os.system ["touch {marker}"]',
        '!!python/object/new:os.system ["touch {marker}"]',
        "!!python/name:os.system",
        'name: !!python/object/apply:os.system ["touch {marker}"]',
        'parameters:\n  car_body_mass_kg: !!python/object/apply:os.system ["touch {marker}"]',
    ],
)
def test_python_object_tags_are_refused(tmp_path, tag):
    marker = tmp_path / "executed"
    path = _write_text(tmp_path, tag.format(marker=marker) + "\n")
    message = _load_error(path)
    assert re.match(
        rf"{re.escape(str(path))}:[12]: invalid YAML: could not determine a constructor for the tag", message
    ), message
    assert "python/" in message
    assert not marker.exists()


def _alias_bomb(levels: int = 9, width: int = 9) -> str:
    lines = ["a0: &a0 [" + ", ".join(['"lol"'] * width) + "]"]
    for level in range(1, levels + 1):
        lines.append(f"a{level}: &a{level} [" + ", ".join([f"*a{level - 1}"] * width) + "]")
    return "\n".join(lines) + "\n"


def test_alias_bomb_is_refused_quickly(tmp_path):
    path = _write_text(tmp_path, _alias_bomb())
    start = time.perf_counter()
    message = _load_error(path)
    elapsed = time.perf_counter() - start
    assert message == f"{path}: YAML aliases expand to too many nodes (alias bomb?)"
    # generous bound: expanding 9**9 nodes would take minutes and gigabytes
    assert elapsed < 5.0


def test_alias_bomb_in_an_allowed_header_field_is_refused(tmp_path):
    bomb = "".join(f"  {line}\n" for line in _alias_bomb().splitlines())
    text = re.sub(
        r"^description: .*$", lambda _: "description:\n" + bomb.rstrip("\n"), PRESET_TEXT, count=1, flags=re.MULTILINE
    )
    assert "description:\n  a0: &a0" in text
    assert "alias bomb" in _load_error(_write_text(tmp_path, text))


def test_small_aliases_are_fine(tmp_path):
    doc = load_yaml(_write_text(tmp_path, "a: &x [1, 2]\nb: *x\nc: {<<: {k: 1}}\n"))
    assert doc.data == {"a": [1, 2], "b": [1, 2], "c": {"k": 1}}


@pytest.mark.parametrize(
    ("text", "value"),
    [
        ("4.05e6", 4.05e6),
        ("4.05E6", 4.05e6),
        ("1e6", 1e6),
        ("-2.5e-3", -2.5e-3),
        ("3.0e-09", 3e-9),
        ("4.05e+6", 4.05e6),
        ("1_000.5", 1000.5),
    ],
)
def test_exponent_floats_are_floats(tmp_path, text, value):
    doc = load_yaml(_write_text(tmp_path, f"x: {text}\n"))
    assert isinstance(doc.data["x"], float)
    assert doc.data["x"] == value


def test_exponent_float_in_a_vehicle_file(tmp_path):
    text = PRESET_TEXT.replace("{value: 4050000.0,", "{value: 4.05e6,")
    assert text != PRESET_TEXT
    vehicle = load_vehicle(_write_text(tmp_path, text))
    assert vehicle.sigma0 == 4.05e6
    assert isinstance(vehicle.sigma0, float)


def test_exponent_float_resolver_does_not_leak_into_pyyaml():
    assert yaml.safe_load("x: 1e6") == {"x": "1e6"}  # PyYAML's own SafeLoader is unchanged


def test_line_numbers_are_recorded(tmp_path):
    doc = load_yaml(_write_text(tmp_path, "name: x\nparameters:\n  a: 1\n  b:\n    - 2\n"))
    assert isinstance(doc, YamlDocument)
    assert doc.line("name") == 1
    assert doc.line("parameters", "b") == 4
    assert doc.line("parameters", "b", 0) == 5
    assert doc.line("parameters", "missing") == 2  # falls back to the deepest recorded key
    assert doc.where("nothing") == str(doc.path)


# --- known gaps: PyYAML errors that are not YAMLErrors, or raised outside the try -----------------------------------


@pytest.mark.parametrize("text", ["name: crh3\x07\n", "\x1b[31mname: x\n", "name: x\x85\x9f\n"])
def test_control_characters_are_an_input_error(tmp_path, text):
    path = _write_text(tmp_path, text)
    with pytest.raises(InputError, match=re.escape(str(path))):
        load_yaml(path)


@pytest.mark.parametrize(
    "text",
    [
        "name: 2024-02-30\n",
        "2001-13-01\n",
        "x: !!float abc\n",
        "x: !!int x\n",
        "x: !!bool maybe\n",
        "x: !!timestamp foo\n",
    ],
)
def test_bad_scalar_constructions_are_input_errors(tmp_path, text):
    path = _write_text(tmp_path, text)
    with pytest.raises(InputError, match=re.escape(str(path))):
        load_yaml(path)


# --- property tests --------------------------------------------------------------------------------------------------

# Characters the YAML reader accepts (YAML 1.1 printable set). Control characters are a known bug, above.
_PRINTABLE = st.characters(exclude_categories=("Cc", "Cs"), exclude_characters="\ufffe\uffff") | st.sampled_from(
    "\t\n\r"
)

# YAML-structure fragments; the only digit is 1, so that no impossible date such as 2001-13-01 can be formed.
_TOKENS = st.sampled_from(
    [
        ":",
        ": ",
        "-",
        "- ",
        " ",
        "  ",
        "\n",
        "\n  ",
        "[",
        "]",
        "{",
        "}",
        ",",
        "?",
        "? ",
        "|",
        ">",
        "#",
        "'",
        '"',
        "\\",
        "&a ",
        "*a",
        "&b ",
        "*b",
        "!",
        "!!",
        "!!str ",
        "!!map ",
        "!!seq ",
        "!!set ",
        "!!omap ",
        "!!binary ",
        "!!python/object:os.system ",
        "!<tag:x>",
        "%YAML 1.1\n",
        "%TAG ! tag:x:\n",
        "---",
        "...",
        "<<",
        "<<: ",
        "a",
        "b",
        "key",
        "1",
        "11",
        "1111",
        "1.1",
        "1e1",
        ".nan",
        ".inf",
        "~",
        "null",
        "true",
        "yes",
        "=",
        "@",
        "`",
        "\ufeff",
        "é",
        "\u2028",
    ]
)


@pytest.fixture(scope="module")
def fuzz_file(tmp_path_factory) -> Path:
    return tmp_path_factory.mktemp("yamlfuzz") / "fuzz.yaml"


def _load_or_input_error(path: Path, text: str) -> None:
    path.write_text(text, encoding="utf-8")
    try:
        doc = load_yaml(path)
    except InputError as exc:
        message = str(exc)
        assert message.startswith(str(path)), message
        return
    assert isinstance(doc, YamlDocument)
    assert doc.path == path


@settings(max_examples=300, deadline=None)
@given(text=st.text(alphabet=_PRINTABLE, max_size=200))
@example(text="[" * 1000)
@example(text="- " * 3000)
@example(text="[" * 450 + "]" * 450)
@example(text="&a [*a, *a]")
@example(text="? [a, b]\n: 1")
@example(text="!!binary '@@@'")
def test_arbitrary_printable_text_loads_or_is_an_input_error(fuzz_file, text):
    _load_or_input_error(fuzz_file, text)


@settings(max_examples=400, deadline=None)
@given(tokens=st.lists(_TOKENS, max_size=40))
def test_yaml_like_text_loads_or_is_an_input_error(fuzz_file, tokens):
    _load_or_input_error(fuzz_file, "".join(tokens))


@settings(max_examples=100, deadline=None, report_multiple_bugs=False)
@given(text=st.text(max_size=100))
@example(text="\x07")
def test_arbitrary_text_loads_or_is_an_input_error(fuzz_file, text):
    _load_or_input_error(fuzz_file, text)

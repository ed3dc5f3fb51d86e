"""Command-line error handling: bad input is one stderr line and exit code 2, never a traceback."""

from __future__ import annotations

import json
import re
import subprocess
import sys
from pathlib import Path

import pytest

from wheelmaint.cli.app import app, main

REPO = Path(__file__).resolve().parents[2]
PRESET_TEXT = (REPO / "configs" / "crh3.yaml").read_text(encoding="utf-8")
# Commands that take --vehicle and --set; `plan` reads its vehicle from the fleet file (tests/planning/test_plan.py),
# `reproduce` always runs the shipped CRH3 set (tests/reproduce/test_reproduce.py).
COMMANDS = ["frequency", "params", "stability", "bifurcation", "calibrate", "wear", "windows", "risk-map"]
ALL_COMMANDS = COMMANDS + ["plan", "reproduce", "atlas", "fit-frequency", "schema"]


def run(capsys, argv: list[str]) -> tuple[int, str, str]:
    """Run the console entry point in-process; return (exit code, stdout, stderr)."""
    with pytest.raises(SystemExit) as info:
        main(argv)
    code = info.value.code
    out, err = capsys.readouterr()
    return (0 if code is None else code), out, err


def assert_usage_error(code: int, out: str, err: str) -> str:
    """Exit 2, nothing on stdout, exactly one line on stderr, no traceback; returns the stderr line."""
    assert code == 2, (code, out, err)
    assert "Traceback" not in out + err
    assert out == "", out
    assert err.endswith("\n") and err.count("\n") == 1, err
    line = err.rstrip("\n")
    # wheelmaint's own errors say "wheelmaint: error:"; click's usage errors use the program name click
    # detects (in-process under pytest that is not "wheelmaint"), then the command name.
    assert re.match(r"[\w .-]+: error: \S", line), line
    return line


def usage_message(line: str) -> str:
    """The part of a click usage-error line after "PROG [COMMAND]: error: "."""
    return line.split(": error: ", 1)[1]


def _console_script() -> Path | None:
    """The ``wheelmaint`` console script next to the interpreter (``python -m wheelmaint`` if it exists)."""
    script = Path(sys.executable).parent / "wheelmaint"
    return script if script.exists() else None


def _subprocess_argv(args: list[str]) -> list[str]:
    if (REPO / "wheelmaint" / "__main__.py").exists():
        return [sys.executable, "-m", "wheelmaint", *args]
    script = _console_script()
    if script is None:
        pytest.skip("no wheelmaint console script next to sys.executable and no wheelmaint/__main__.py")
    return [str(script), *args]


def run_subprocess(args: list[str], cwd: Path) -> subprocess.CompletedProcess:
    return subprocess.run(_subprocess_argv(args), capture_output=True, text=True, cwd=cwd, timeout=120)


# Commands whose required option is filled in so that only the bad input is wrong.
def _base(command: str, tmp_path: Path) -> list[str]:
    if command in ("stability", "bifurcation", "risk-map"):
        return [command, "--out", str(tmp_path / "report")]
    if command in ("wear", "windows"):
        return [command, "--out", str(tmp_path / "report"), "--speed-kmh", "300"]
    if command == "calibrate":
        return [command, "--output", str(tmp_path / "calibrated.yaml")]
    return [command]


# --- help ------------------------------------------------------------------------------------------------------------


def test_the_command_list_is_the_expected_one():
    import typer.main

    group = typer.main.get_command(app)
    assert sorted(group.commands) == sorted(ALL_COMMANDS)


def test_top_level_help(capsys):
    code, out, err = run(capsys, ["--help"])
    assert code == 0
    assert "Usage" in out and "wheelmaint" in out
    for command in ALL_COMMANDS:
        assert command in out
    assert err == ""


@pytest.mark.parametrize("command", COMMANDS)
def test_subcommand_help(capsys, command):
    code, out, err = run(capsys, [command, "--help"])
    assert code == 0
    assert "Usage" in out and command in out
    assert "--vehicle" in out
    assert err == ""


@pytest.mark.integration
def test_help_via_console_script(tmp_path):
    result = run_subprocess(["--help"], tmp_path)
    assert result.returncode == 0, result.stderr
    assert "Usage" in result.stdout
    assert result.stderr == ""


@pytest.mark.integration
def test_importing_the_cli_does_not_import_heavy_modules(tmp_path):
    code = (
        "import sys, wheelmaint.cli; "
        "print(sorted(m for m in ('numba','scipy','matplotlib','pandas') if m in sys.modules))"
    )
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=tmp_path, timeout=60)
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == "[]"


# --- usage errors: one line, exit 2 -----------------------------------------------------------------------------------


@pytest.mark.parametrize("command", COMMANDS)
def test_unknown_preset(capsys, tmp_path, command):
    line = assert_usage_error(*run(capsys, _base(command, tmp_path) + ["--vehicle", "crh"]))
    assert line == "wheelmaint: error: unknown vehicle preset 'crh' (did you mean 'crh3'?)"


def test_unknown_preset_far_from_any_lists_the_presets(capsys):
    line = assert_usage_error(*run(capsys, ["params", "--vehicle", "zzz"]))
    assert line == "wheelmaint: error: unknown vehicle preset 'zzz'; presets: crh3, crh3-modal"


@pytest.mark.parametrize("command", COMMANDS)
def test_missing_vehicle_file(capsys, tmp_path, command):
    missing = tmp_path / "no_such_vehicle.yaml"
    line = assert_usage_error(*run(capsys, _base(command, tmp_path) + ["--vehicle", str(missing)]))
    assert line == f"wheelmaint: error: {missing}: vehicle file not found"


def test_vehicle_is_a_directory(capsys, tmp_path):
    line = assert_usage_error(*run(capsys, ["params", "--vehicle", str(tmp_path)]))
    assert line == f"wheelmaint: error: {tmp_path}: is a directory, expected a vehicle file"


def test_invalid_vehicle_file_names_file_and_line(capsys, tmp_path):
    path = tmp_path / "bad.yaml"
    path.write_text(PRESET_TEXT.replace("  wheel_load_kN:", "  wheel_lod_kN:"), encoding="utf-8")
    line_no = next(i for i, line in enumerate(PRESET_TEXT.splitlines(), 1) if "wheel_load_kN:" in line)
    line = assert_usage_error(*run(capsys, ["params", "--vehicle", str(path)]))
    assert line.startswith(f"wheelmaint: error: {path}:{line_no}: unknown parameter 'wheel_lod_kN'")
    assert "did you mean 'wheel_load_kN'" in line


@pytest.mark.parametrize("command", COMMANDS)
def test_unknown_set_key_suggests_the_nearest(capsys, tmp_path, command):
    line = assert_usage_error(*run(capsys, _base(command, tmp_path) + ["--set", "lateral_dampng_kNs_per_m=50"]))
    assert line == (
        "wheelmaint: error: --set lateral_dampng_kNs_per_m: unknown parameter "
        "'lateral_dampng_kNs_per_m' (did you mean 'lateral_damping_kNs_per_m'?)"
    )


@pytest.mark.parametrize("command", COMMANDS)
def test_non_numeric_set_value(capsys, tmp_path, command):
    line = assert_usage_error(*run(capsys, _base(command, tmp_path) + ["--set", "lateral_damping_kNs_per_m=abc"]))
    assert line == "wheelmaint: error: --set lateral_damping_kNs_per_m: value 'abc' is not a number"


@pytest.mark.parametrize(
    ("item", "fragment"),
    [
        ("lateral_damping_kNs_per_m", "expected KEY=VALUE"),
        ("yaw_angle_deg=6", "yaw_angle_deg: must be < 5, got 6.0"),
        ("wheelset_mass_kg=-1", "wheelset_mass_kg: must be > 0, got -1.0"),
        ("lateral_damping_kNs_per_m=nan", "must be finite"),
        ("sliding_friction=0.9", "must not exceed max_static_friction"),
    ],
)
def test_bad_set_items(capsys, item, fragment):
    line = assert_usage_error(*run(capsys, ["params", "--set", "wheel_load_kN=80", "--set", item]))
    assert fragment in line


def test_second_bad_set_is_reported_even_after_a_good_one(capsys):
    line = assert_usage_error(*run(capsys, ["params", "--set", "wheel_load_kN=80", "--set", "foo=1"]))
    assert "unknown parameter 'foo'" in line


@pytest.mark.parametrize("speed", ["0", "-5", "0.0", "nan", "inf", "-inf"])
def test_non_positive_speed(capsys, speed):
    line = assert_usage_error(*run(capsys, ["frequency", "--speed-kmh", speed]))
    assert line.startswith("wheelmaint: error: --speed-kmh must be a positive number, got ")


@pytest.mark.parametrize("speed", ["abc", "", "300km/h"])
def test_non_numeric_speed(capsys, speed):
    line = assert_usage_error(*run(capsys, ["frequency", "--speed-kmh", speed]))
    assert re.match(r".* frequency: error: Invalid value for '--speed-kmh'", line), line
    assert line.endswith("(see --help)")


def test_speed_without_value(capsys):
    line = assert_usage_error(*run(capsys, ["frequency", "--speed-kmh"]))
    assert "--speed-kmh" in line


@pytest.mark.parametrize(
    "argv",
    [
        ["frequency", "--bogus"],
        ["params", "--speed-kmh", "300"],
        ["--bogus"],
        ["params", "extra-argument"],
    ],
)
def test_unknown_option_or_argument(capsys, argv):
    line = assert_usage_error(*run(capsys, argv))
    assert line.endswith("(see --help)")


def test_unknown_option_names_the_option(capsys):
    line = assert_usage_error(*run(capsys, ["frequency", "--bogus"]))
    assert line.split(": error: ")[0].endswith(" frequency")
    assert usage_message(line) == "No such option: --bogus (Possible options: --out) (see --help)"


def test_unknown_command(capsys):
    line = assert_usage_error(*run(capsys, ["frequncy"]))
    assert usage_message(line).startswith("No such command 'frequncy'. Did you mean 'frequency'")


@pytest.mark.parametrize("argv", [["stability"], ["bifurcation"], ["calibrate"]])
def test_missing_required_option(capsys, argv):
    line = assert_usage_error(*run(capsys, argv))
    assert "Missing option" in line


@pytest.mark.parametrize(
    "extra",
    [
        ["--from-kmh", "0"],
        ["--from-kmh", "-5"],
        ["--from-kmh", "300", "--to-kmh", "200"],
    ],
)
def test_stability_bad_speed_range(capsys, tmp_path, extra):
    out_dir = tmp_path / "report"
    assert_usage_error(*run(capsys, ["stability", "--out", str(out_dir), *extra]))
    assert not out_dir.exists()


@pytest.mark.parametrize(
    "extra",
    [
        ["--step-kmh", "0"],
        ["--from-kmh", "300", "--to-kmh", "200"],
        ["--duration-s", "0.4"],
        ["--duration-s", "5", "--max-duration-s", "3"],
        ["--workers", "0"],
    ],
)
def test_bifurcation_bad_options(capsys, tmp_path, extra):
    out_dir = tmp_path / "report"
    assert_usage_error(*run(capsys, ["bifurcation", "--out", str(out_dir), *extra]))
    assert not out_dir.exists()


# --- no partial output -----------------------------------------------------------------------------------------------


@pytest.mark.parametrize("bad_set", ["lateral_dampng_kNs_per_m=50", "lateral_damping_kNs_per_m=abc", "yaw_angle_deg=6"])
def test_stability_with_bad_set_does_not_create_out(capsys, tmp_path, bad_set):
    out_dir = tmp_path / "report"
    assert_usage_error(*run(capsys, ["stability", "--out", str(out_dir), "--set", bad_set]))
    assert not out_dir.exists()


def test_stability_with_bad_set_leaves_existing_out_empty(capsys, tmp_path):
    out_dir = tmp_path / "report"
    out_dir.mkdir()
    assert_usage_error(*run(capsys, ["stability", "--out", str(out_dir), "--set", "nope=1"]))
    assert list(out_dir.iterdir()) == []
    assert sorted(p.name for p in tmp_path.iterdir()) == ["report"]  # no staging directory left beside it


def test_calibrate_with_bad_set_writes_nothing(capsys, tmp_path):
    output = tmp_path / "calibrated.yaml"
    assert_usage_error(*run(capsys, ["calibrate", "--output", str(output), "--set", "nope=1"]))
    assert list(tmp_path.iterdir()) == []


# --- a good run, for contrast ----------------------------------------------------------------------------------------


def test_params_json_succeeds(capsys):
    code, out, err = run(capsys, ["params", "--json", "--set", "lateral_damping_kNs_per_m=50"])
    assert code == 0, err
    assert err == ""
    payload = json.loads(out)
    assert payload["vehicle"] == "crh3"
    values = {row["key"]: row["value"] for row in payload["parameters"]}
    assert values["lateral_damping_kNs_per_m"] == 50.0
    assert len(values) == 36  # 35 and the lateral modal mass (issue 28)


# --- the real console script ----------------------------------------------------------------------------------------


@pytest.mark.integration
@pytest.mark.parametrize(
    ("args", "expected"),
    [
        (["frequency", "--vehicle", "crh"], "wheelmaint: error: unknown vehicle preset 'crh' (did you mean 'crh3'?)"),
        (
            ["params", "--set", "lateral_dampng_kNs_per_m=50"],
            "wheelmaint: error: --set lateral_dampng_kNs_per_m: unknown parameter 'lateral_dampng_kNs_per_m' "
            "(did you mean 'lateral_damping_kNs_per_m'?)",
        ),
        (["frequency", "--speed-kmh", "-5"], "wheelmaint: error: --speed-kmh must be a positive number, got -5"),
        (
            ["frequency", "--bogus"],
            "wheelmaint frequency: error: No such option: --bogus (Possible options: --out) (see --help)",
        ),
    ],
)
def test_console_script_usage_errors(tmp_path, args, expected):
    result = run_subprocess(args, tmp_path)
    assert result.returncode == 2, result.stderr
    assert "Traceback" not in result.stdout + result.stderr
    assert result.stdout == ""
    assert result.stderr == expected + "\n"


@pytest.mark.integration
def test_console_script_undecodable_argv_byte(tmp_path):
    # a non-UTF-8 byte in argv arrives as a lone surrogate; the error line must still be written
    result = run_subprocess(["params", "--set", "lateral_damping_kNs_per_m=\udcff"], tmp_path)
    assert result.returncode == 2
    assert "Traceback" not in result.stdout + result.stderr
    assert result.stderr.count("\n") == 1
    assert "lateral_damping_kNs_per_m: value " in result.stderr and "is not a number" in result.stderr


@pytest.mark.integration
def test_console_script_stability_bad_set_creates_nothing(tmp_path):
    out_dir = tmp_path / "report"
    result = run_subprocess(["stability", "--out", str(out_dir), "--set", "lateral_damping_kNs_per_m=abc"], tmp_path)
    assert result.returncode == 2
    assert "Traceback" not in result.stdout + result.stderr
    assert result.stderr.count("\n") == 1
    assert not out_dir.exists()


# --- known bugs -----------------------------------------------------------------------------------------------------


@pytest.mark.integration
def test_control_character_in_vehicle_file_is_a_usage_error(tmp_path):
    path = tmp_path / "bell.yaml"
    path.write_text(PRESET_TEXT.replace("name: crh3", "name: crh3\x07"), encoding="utf-8")
    result = run_subprocess(["params", "--vehicle", str(path)], tmp_path)
    assert "Traceback" not in result.stderr
    assert result.returncode == 2
    assert result.stderr.count("\n") == 1


def test_impossible_date_in_vehicle_file_is_a_usage_error(capsys, tmp_path):
    path = tmp_path / "date.yaml"
    path.write_text(PRESET_TEXT.replace("name: crh3", "name: 2024-02-30"), encoding="utf-8")
    assert_usage_error(*run(capsys, ["params", "--vehicle", str(path)]))


def test_huge_integer_in_vehicle_file_is_a_usage_error(capsys, tmp_path):
    path = tmp_path / "big.yaml"
    path.write_text(PRESET_TEXT.replace("{value: 40384.0,", "{value: " + "9" * 400 + ","), encoding="utf-8")
    assert_usage_error(*run(capsys, ["params", "--vehicle", str(path)]))


def test_no_arguments_gives_a_meaningful_message(capsys):
    code, out, err = run(capsys, [])
    assert "Usage" in out
    if code != 0:
        line = err.strip()
        assert not re.match(r".*: error:\s+\(see --help\)$", line), line


@pytest.mark.parametrize("command", ["windows", "risk-map"])
def test_windows_and_risk_map_refuse_zero_workers(capsys, tmp_path, command):
    out_dir = tmp_path / "report"
    assert_usage_error(*run(capsys, [command, "--out", str(out_dir), "--workers", "0"]))
    assert not out_dir.exists()

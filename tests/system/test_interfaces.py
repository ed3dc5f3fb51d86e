"""The interfaces a user and a successor rely on: the public API, help at 80 columns, the README's
command lines, the checks of .ci/run and pre-commit.

The README's command lines are extracted from its fenced ``bash`` blocks; each must parse as written
(every option exists, every choice is valid), and the cheap ones are run in a scratch folder that
holds the repository's configs and data.
"""

from __future__ import annotations

import ast
import re
import shlex
import subprocess
import sys
import tomllib
from pathlib import Path

import pandas as pd
import pytest
import typer.main
import yaml
from click.testing import CliRunner

import wheelmaint
from wheelmaint.cli.app import _expand_multi_value_options, app

REPO = Path(__file__).resolve().parents[2]
README = (REPO / "README.md").read_text(encoding="utf-8")
GROUP = typer.main.get_command(app)

# --- the public API ----------------------------------------------------------------------------------

#: What planner scripts may import from ``wheelmaint``. A change here is a change of the public API:
#: say so in the CHANGELOG.
PUBLIC_API = [
    "CurveSource",
    "Fleet",
    "FleetPlan",
    "FixedFrequency",
    "FrequencyFit",
    "GrowthAtlas",
    "GrowthCurve",
    "HopfBand",
    "InputError",
    "Measurements",
    "ModelError",
    "RiskMap",
    "RiskThresholds",
    "SpeedProfile",
    "Stage",
    "VehicleParameters",
    "WearResult",
    "WearSettings",
    "compute_windows",
    "fit_frequency",
    "fixed_frequency",
    "hopf_band",
    "list_presets",
    "load_atlas",
    "load_fleet",
    "load_vehicle",
    "plan_fleet",
    "read_measurements",
    "risk_map",
    "run_wear",
    "synthetic_campaign",
    "write_csv",
    "write_measurements",
    "write_plan",
]


def test_the_public_api_is_locked():
    assert wheelmaint.__all__ == sorted(PUBLIC_API) + ["__version__"]


@pytest.mark.parametrize("name", PUBLIC_API)
def test_every_public_name_resolves_and_is_documented(name):
    obj = getattr(wheelmaint, name)
    doc = obj.__doc__ or ""
    assert len(doc.strip()) > 20, f"{name} has no docstring"
    if callable(obj) and not isinstance(obj, type):
        # functions say what they return or what they do to their arguments, with units where they take any
        assert "Returns" in doc or "return" in doc.lower() or "write" in doc.lower() or "read" in doc.lower(), name


def test_table_like_results_have_to_frame():
    for name in ("FleetPlan", "RiskMap", "GrowthAtlas", "Measurements", "WearResult"):
        assert callable(getattr(getattr(wheelmaint, name), "to_frame", None)), name


def test_the_version_has_one_source():
    pyproject = (REPO / "pyproject.toml").read_text(encoding="utf-8")
    assert 'version = { attr = "wheelmaint.__version__" }' in pyproject
    assert re.search(r"^## \[" + re.escape(wheelmaint.__version__) + r"\]", (REPO / "CHANGELOG.md").read_text(), re.M)
    result = CliRunner().invoke(GROUP, ["--version"])
    assert result.exit_code == 0 and result.output.strip().endswith(wheelmaint.__version__)


@pytest.mark.parametrize("script", sorted((REPO / "examples").glob("*.py")), ids=lambda p: p.name)
def test_examples_use_only_the_public_api(script):
    tree = ast.parse(script.read_text(encoding="utf-8"))
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and (node.module or "").startswith("wheelmaint"):
            assert node.module == "wheelmaint", f"{script.name}:{node.lineno} imports {node.module}"
            assert all(alias.name in wheelmaint.__all__ for alias in node.names), script.name
        if isinstance(node, ast.Import):
            for alias in node.names:
                assert alias.name == "wheelmaint" or not alias.name.startswith("wheelmaint."), script.name
        if isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name) and node.value.id == "wm":
            assert node.attr in wheelmaint.__all__, f"{script.name}:{node.lineno} uses wm.{node.attr}"


# --- help at 80 columns --------------------------------------------------------------------------------


def _commands(group, path: tuple[str, ...] = ()):
    """Every command and group (typer's commands are not instances of click's classes: test by shape)."""
    yield path, group
    for name, command in group.commands.items():
        if hasattr(command, "commands"):
            yield from _commands(command, (*path, name))
        else:
            yield (*path, name), command


COMMAND_PATHS = [path for path, _ in _commands(GROUP)]


@pytest.mark.parametrize("path", COMMAND_PATHS, ids=lambda p: " ".join(p) or "wheelmaint")
def test_help_at_80_columns_shows_every_option_whole(path):
    command = GROUP
    for name in path:
        command = command.commands[name]
    result = CliRunner().invoke(GROUP, [*path, "--help"], terminal_width=80)
    assert result.exit_code == 0, result.output
    text = result.output
    too_wide = [line for line in text.splitlines() if len(line) > 80]
    assert not too_wide, too_wide
    options = [param for param in command.params if param.param_type_name == "option"]
    assert options or hasattr(command, "commands"), f"{' '.join(path)}: no option checked"
    for param in options:
        for name in param.opts + param.secondary_opts:
            # the whole name, bounded by something that is not part of a name
            assert re.search(rf"(?<![\w-]){re.escape(name)}(?![\w-])", text), f"{' '.join(path)}: {name}"
    assert "<bool>" not in text and "BOOLEAN" not in text
    assert len(command.help or "") > 30, "every command says what it does"


def test_params_prints_keys_that_can_be_copied_into_set():
    result = CliRunner().invoke(GROUP, ["params"], terminal_width=80)
    assert result.exit_code == 0
    for key in ("car_body_mass_kg", "lateral_damping_kNs_per_m", "fastener_stiffness_MN_per_m"):
        assert re.search(rf"(?<![\w]){key}(?![\w])", result.output), key
    as_csv = CliRunner().invoke(GROUP, ["params", "--csv"])
    assert as_csv.output.splitlines()[0].startswith("key,value")


# --- the README's command lines --------------------------------------------------------------------------


def readme_command_lines() -> list[tuple[int, list[str]]]:
    """(README line, argv after `wheelmaint`) of every wheelmaint command in a ```bash block."""
    out, in_block, pending, start = [], False, "", 0
    for number, line in enumerate(README.splitlines(), start=1):
        if line.startswith("```"):
            in_block = line.strip() in ("```bash", "```sh", "```console")
            continue
        if not in_block:
            continue
        text = pending + line.split(" #")[0] if not line.lstrip().startswith("#") else pending
        if text.rstrip().endswith("\\"):
            pending, start = text.rstrip()[:-1] + " ", start or number
            continue
        pending, first = "", start or number
        start = 0
        for part in re.split(r"&&|;", text):
            words = shlex.split(part)
            for i, word in enumerate(words):
                if word in ("wheelmaint", ".venv/bin/wheelmaint"):
                    out.append((first, words[i + 1 :]))
                    break
    return out


COMMAND_LINES = readme_command_lines()


def test_the_readme_has_command_lines_for_every_command():
    used = {argv[0] for _, argv in COMMAND_LINES if argv and not argv[0].startswith("-")}
    assert used >= set(GROUP.commands), set(GROUP.commands) - used


def _parse(argv: list[str]) -> None:
    """Parse a command line down to its (sub)command's own options, as the CLI does before running it."""
    argv = _expand_multi_value_options([a for a in argv if a != "--debug"])  # what main() does first
    ctx = GROUP.make_context("wheelmaint", argv, resilient_parsing=False)
    command = GROUP
    while hasattr(command, "commands") and (ctx._protected_args or ctx.args):
        name, command, rest = command.resolve_command(ctx, [*ctx._protected_args, *ctx.args])
        ctx = command.make_context(name, rest, parent=ctx)


def _is_usage_error(exc: BaseException) -> bool:
    return any(cls.__name__ == "UsageError" for cls in type(exc).__mro__)  # typer vendors its own click


@pytest.mark.parametrize("argv", [["plan", "x.yaml", "--bogus-option", "3"], ["windows", "--wear-law", "x"], ["nope"]])
def test_the_parse_check_refuses_what_the_cli_refuses(argv):
    with pytest.raises(Exception) as caught:  # noqa: PT011 - the vendored click's classes, matched by name
        _parse(argv)
    assert _is_usage_error(caught.value)


@pytest.mark.parametrize("line, argv", COMMAND_LINES, ids=[f"README:{n}" for n, _ in COMMAND_LINES])
def test_every_readme_command_line_parses(line, argv, monkeypatch):
    monkeypatch.chdir(REPO)  # the README's paths are relative to the repository
    try:
        _parse(list(argv))
    except Exception as exc:  # noqa: BLE001 - --help and --version end in click's or typer's Exit
        if _is_usage_error(exc):
            pytest.fail(f"README line {line}: wheelmaint {shlex.join(argv)}: {exc.format_message()}")
        if type(exc).__name__ != "Exit":
            raise


#: Commands cheap enough to run as written (each a few seconds with the shipped atlas). A what-if
#: (--set) plan measures new growth curves, and "my-..." files are the reader's own: parsed only.
CHEAP = {"params", "frequency", "plan", "atlas", "windows", "fit-frequency"}


def _runs_cheaply(argv: list[str]) -> bool:
    return (
        bool(argv)
        and argv[0] in CHEAP
        and "build" not in argv
        and "--set" not in argv
        and not any(a.startswith("my-") for a in argv)
    )


RUN_LINES = [(n, a) for n, a in COMMAND_LINES if _runs_cheaply(a)]


@pytest.fixture(scope="module")
def scratch(tmp_path_factory):
    folder = tmp_path_factory.mktemp("readme")
    for name in ("configs", "data", "examples", "wheelmaint"):
        (folder / name).symlink_to(REPO / name)
    return folder


@pytest.mark.integration
@pytest.mark.parametrize("line, argv", RUN_LINES, ids=[f"README:{n}" for n, _ in RUN_LINES])
def test_cheap_readme_command_lines_run_as_written(line, argv, scratch):
    result = subprocess.run(
        [sys.executable, "-m", "wheelmaint", *argv], cwd=scratch, capture_output=True, text=True, timeout=300
    )
    assert result.returncode == 0, f"README line {line}: {result.stderr}"
    assert "Traceback" not in result.stderr


# --- the checks ------------------------------------------------------------------------------------------


def test_ci_runs_the_readme_test_command_and_the_same_checks_as_pre_commit():
    ci = (REPO / ".ci" / "run").read_text(encoding="utf-8")
    test_command = next(
        line.strip() for line in README.splitlines() if "pytest" in line and line.strip().startswith("python3")
    )
    assert test_command in ci.splitlines(), "the README's test command is .ci/run's"
    # the default selection (addopts) leaves the slow, integration and browser tests out; CI runs them all
    addopts = tomllib.loads((REPO / "pyproject.toml").read_text(encoding="utf-8"))["tool"]["pytest"]["ini_options"]
    assert "-m 'not slow and not integration and not browser'" in addopts["addopts"]
    assert test_command.endswith('pytest -m "" -n 2'), "CI clears the default selection"
    hooks = yaml.safe_load((REPO / ".pre-commit-config.yaml").read_text(encoding="utf-8"))["repos"][0]["hooks"]
    for hook in hooks:
        assert hook["entry"] in ci, hook["entry"]


# --- the console -----------------------------------------------------------------------------------------


@pytest.mark.integration
def test_the_plan_console_at_80_columns_never_cuts_an_id(tmp_path):
    env = {**__import__("os").environ, "COLUMNS": "80"}
    result = subprocess.run(
        [sys.executable, "-m", "wheelmaint", "plan", str(REPO / "configs" / "fleet-example.yaml"), "--out",
         str(tmp_path / "report")],
        capture_output=True, text=True, timeout=300, env=env, cwd=tmp_path,
    )  # fmt: skip
    assert result.returncode == 0, result.stderr
    lines = result.stdout.splitlines()
    assert max(len(line) for line in lines) <= 80
    assert "…" not in result.stdout  # nothing cut with an ellipsis
    shown = re.findall(r"^- (\S+): ", result.stdout, re.M)
    ids = set(pd.read_csv(tmp_path / "report" / "plan.csv")["wheelset_id"])
    assert shown and set(shown) <= ids, shown
    assert re.search(r"Needs action first: \d+ of \d+ \(every row, with its reason, in plan.csv\)", result.stdout)
    # every f2 is labelled with its level
    assert re.search(r"300 km/h: 586\.\d\d Hz, 250 km/h: 586\.\d\d Hz", " ".join(lines))
    for header in ("diameter", "[mm]", "[um]", "[km/h]"):
        assert header in result.stdout, header


def _python_blocks() -> list[tuple[int, str]]:
    blocks, current, start = [], None, 0
    for number, line in enumerate(README.splitlines(), start=1):
        if line.strip() == "```python":
            current, start = [], number
        elif line.startswith("```") and current is not None:
            blocks.append((start, "\n".join(current)))
            current = None
        elif current is not None:
            current.append(line)
    return blocks


@pytest.mark.integration
@pytest.mark.parametrize("line, code", _python_blocks(), ids=[f"README:{n}" for n, _ in _python_blocks()])
def test_the_readme_python_runs_as_written(line, code, scratch, monkeypatch):
    monkeypatch.chdir(scratch)
    exec(compile(code, f"README.md:{line}", "exec"), {})

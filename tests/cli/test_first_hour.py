"""A new user's first hour: help that starts with the planning commands and says each summary
whole, help texts that name only their command's inputs, and browser tests that find Chromium and
say how to get it. (The README run line by line in a fresh shell: tests/system/test_readme_shell.py.)"""

from __future__ import annotations

import re

import pytest
import typer.main
from browsers import enable_command, find_chromium, launch_args, skip_reason
from click.testing import CliRunner

from wheelmaint.cli.app import COMMANDS, app

GROUP = typer.main.get_command(app)


def help_text(*path: str) -> str:
    result = CliRunner().invoke(GROUP, [*path, "--help"], terminal_width=80)
    assert result.exit_code == 0, result.output
    return result.output


def sections(text: str) -> dict[str, list[str]]:
    """Heading -> the lines under it, of a help text."""
    out: dict[str, list[str]] = {}
    current = None
    for line in text.splitlines():
        if line and not line.startswith(" ") and line.endswith(":"):
            current = line[:-1]
            out[current] = []
        elif current and line.strip():
            out[current].append(line)
    return out


def test_wheelmaint_help_lists_the_planning_commands_first():
    text = help_text()
    headings = [h for h in sections(text) if h not in ("Usage", "Options")]
    assert headings[0] == "Planning" and headings == [panel for panel, _ in COMMANDS]
    planning = [line.split()[0] for line in sections(text)["Planning"]]
    assert planning == ["plan", "fit-frequency", "windows"]
    listed = [line.split()[0] for h in headings for line in sections(text)[h] if not line.startswith("    ")]
    assert sorted(listed) == sorted(GROUP.commands), "every command once, under a heading"
    assert "Start with `wheelmaint plan" in " ".join(text.split())


def test_every_summary_is_whole_on_one_line_at_80_columns():
    text = help_text()
    for panel, commands in COMMANDS:
        lines = sections(text)[panel]
        for name, summary in commands.items():
            assert len(summary) <= 60, f"{name}: {len(summary)} characters"
            row = next(line for line in lines if line.split()[0] == name)
            assert row.split(None, 1)[1] == summary, name  # not cut, not wrapped
    for path, group in (((), GROUP), (("atlas",), GROUP.commands["atlas"])):
        body = " ".join(" ".join(lines) for h, lines in sections(help_text(*path)).items() if h not in ("Options",))
        assert "..." not in body, path
        if path:  # a sub-group's summaries are its commands' first paragraphs, wrapped, never cut
            for name, command in group.commands.items():
                first = " ".join(command.help.split("\n\n")[0].split())
                assert first in " ".join(body.split()), name


def _takes_a_fleet_file(command) -> bool:
    return any(p.name == "fleet_file" for p in command.params)


def _leaf_commands(group, path=()):
    for name, command in group.commands.items():
        if hasattr(command, "commands"):
            yield from _leaf_commands(command, (*path, name))
        else:
            yield (*path, name), command


@pytest.mark.parametrize(
    "path, command", list(_leaf_commands(GROUP)), ids=lambda v: " ".join(v) if isinstance(v, tuple) else ""
)
def test_help_names_only_inputs_the_command_takes(path, command):
    """fit-frequency, windows ... read no fleet file: their help must not send the reader to one."""
    text = " ".join(help_text(*path).split())
    if not _takes_a_fleet_file(command):
        for phrase in ("the fleet file's", "csv_dialect", "a fleet file's"):
            assert phrase not in text, f"{' '.join(path)} --help mentions {phrase!r}"


# --- the browser tests' Chromium ----------------------------------------------------------------------


@pytest.mark.parametrize("uid, sandboxed", [(0, False), (1000, True)])
def test_no_sandbox_is_passed_only_as_root(monkeypatch, uid, sandboxed):
    monkeypatch.setattr("os.geteuid", lambda: uid)
    assert ("--no-sandbox" not in launch_args()) is sandboxed
    assert "--headless" in launch_args()


def test_the_chromium_named_in_the_environment_wins_and_a_wrong_one_is_said(monkeypatch, tmp_path):
    fake = tmp_path / "my-chromium"
    fake.write_text("#!/bin/sh\n")
    monkeypatch.setenv("WHEELMAINT_CHROMIUM", str(fake))
    assert find_chromium() == str(fake)
    monkeypatch.setenv("WHEELMAINT_CHROMIUM", str(tmp_path / "missing"))
    assert find_chromium() is None
    assert "WHEELMAINT_CHROMIUM" in skip_reason()


@pytest.mark.parametrize("uid, apt, command", [(0, True, "apt-get install -y chromium"), (1000, True, "playwright")])
def test_the_skip_reason_names_the_one_command_that_enables_the_tests(monkeypatch, uid, apt, command):
    monkeypatch.delenv("WHEELMAINT_CHROMIUM", raising=False)
    monkeypatch.setattr("os.geteuid", lambda: uid)
    monkeypatch.setattr("shutil.which", lambda name: "/usr/bin/apt-get" if apt and name == "apt-get" else None)
    assert command in enable_command()
    assert re.search(rf"`[^`]*{re.escape(command)}[^`]*` enables these tests", skip_reason())

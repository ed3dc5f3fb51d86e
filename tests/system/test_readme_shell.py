"""The README pasted line by line, as a new user does, into a fresh shell.

A copy of the repository (its tracked files, no ``.venv``) gets every command line of the README's
``bash`` blocks, in order, in one new ``bash`` with an empty environment but a minimal PATH and a
new HOME: whatever a line needs (the environment, its activation) must come from an earlier line
of the README. Each line's exit code is recorded; all must be 0.

A few lines are too long for a test and are not run as written (:data:`NOT_RUN`, each with the
reason); in their place the shell checks that their command exists there (``wheelmaint CMD
--help``), so they too must be reachable with only what the README has said. The set-up lines and
``plan`` (but a what-if), ``fit-frequency``, ``windows``, ``params``, ``calibrate``, ``atlas show`` and
``--version`` always run.

``WHEELMAINT_README_TRANSCRIPT=FILE`` keeps the transcript of the run.
"""

from __future__ import annotations

import os
import re
import shlex
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

pytestmark = [pytest.mark.slow, pytest.mark.integration]

REPO = Path(__file__).resolve().parents[2]
MARK = "@@wheelmaint-readme-line"

#: Lines not run as written, and why: by pattern of the line, then by wheelmaint command.
NOT_RUN_LINES = (
    (r"\bmy-atlas\.sqlite\b", "reads the atlas that the build above, not run, would have written"),
    (r"\bpytest\b", "the test suite itself (this test is part of it)"),
    (r"^\s*dask ", "starts a Dask cluster in the background"),
)
NOT_RUN_COMMANDS = {
    "atlas build": "an atlas build measures thousands of points (the shipped one took 42 minutes)",
    "reproduce": "runs the paper's figures: minutes (tests/reproduce/test_reproduce.py checks it)",
    "wear": "a wear simulation: minutes on 2 busy cores",
    "bifurcation": "time-domain runs at 16 speeds: minutes",
    "stability": "a model run of about half a minute on 2 busy cores (tests/cli/test_cli_commands.py runs it)",
    "risk-map": "a model run of about half a minute on 2 busy cores (tests/cli/test_cli_commands.py runs it)",
    "frequency": "compiles the integration kernels: one to two minutes from a fresh install",
}
WHAT_IF = "a what-if vehicle has no atlas: every growth curve is measured, minutes"


def readme_lines(readme: str) -> list[tuple[int, str]]:
    """(line number, text) of every command line in the README's bash blocks, continuations joined."""
    out, in_block, pending, first = [], False, "", 0
    for number, line in enumerate(readme.splitlines(), start=1):
        if line.startswith("```"):
            in_block = line.strip() in ("```bash", "```sh")
            continue
        if not in_block or not line.strip() or line.lstrip().startswith("#"):
            continue
        if line.rstrip().endswith("\\"):
            pending, first = pending + line.rstrip()[:-1] + " ", first or number
            continue
        out.append((first or number, pending + line))
        pending, first = "", 0
    return out


def command_of(line: str) -> tuple[str | None, list[str]]:
    """The wheelmaint (sub)command of a line ("plan", "atlas show", ...) and its words after it."""
    try:
        words = shlex.split(line.split(" #")[0])
    except ValueError:
        return None, []
    if "wheelmaint" not in words:
        return None, []
    rest = words[words.index("wheelmaint") + 1 :]
    names = [w for w in rest if not w.startswith("-")][:2]
    if not names:
        return None, rest
    return (" ".join(names) if names[0] == "atlas" else names[0]), rest


def not_run_reason(line: str) -> str | None:
    """Why a README line is not run as written, or None when it is run."""
    command, rest = command_of(line)
    if command == "atlas build":
        return NOT_RUN_COMMANDS[command]
    for pattern, reason in NOT_RUN_LINES:
        if re.search(pattern, line):
            return reason
    if command == "plan" and "--set" in rest:
        return WHAT_IF
    return NOT_RUN_COMMANDS.get(command or "")


def stand_in(line: str) -> str:
    """For a line not run: check that its wheelmaint (sub)command exists in this shell."""
    command, _ = command_of(line)
    return "true" if command is None else f"wheelmaint {command} --help > /dev/null"


def shell_script(lines: list[tuple[int, str]]) -> str:
    body = []
    for number, line in lines:
        reason = not_run_reason(line)
        body.append(f"echo '{MARK} {number} start'")
        if reason:
            body.append(f"echo {shlex.quote(f'(not run as written: {reason})')}")
            body.append(stand_in(line))
        else:
            body.append(line)
        body.append(f'echo "{MARK} {number} rc=$?"')
    return "\n".join(body) + "\n"


def fresh_copy(target: Path) -> None:
    files = subprocess.run(
        ["git", "ls-files", "-z", "--cached", "--others", "--exclude-standard"],
        cwd=REPO,
        capture_output=True,
        check=True,
    ).stdout.split(b"\0")
    for name in filter(None, (f.decode() for f in files)):
        source = REPO / name
        if source.is_file():
            (target / name).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(source, target / name)


def test_the_parser_finds_the_set_up_and_marks_only_long_lines_not_run():
    lines = readme_lines((REPO / "README.md").read_text(encoding="utf-8"))
    texts = [t for _, t in lines]
    assert any("python3 -m venv .venv" in t for t in texts)
    assert ". .venv/bin/activate" in texts, "the README activates the environment before plain `wheelmaint`"
    first_plain = next(i for i, t in enumerate(texts) if re.match(r"\s*wheelmaint ", t))
    assert texts.index(". .venv/bin/activate") < first_plain
    run = [t for t in texts if not not_run_reason(t)]
    for command in ("plan", "fit-frequency", "windows", "params", "calibrate", "atlas show", "--version"):
        assert any(re.search(rf"\bwheelmaint {re.escape(command)}\b", t) for t in run), command
    assert not_run_reason("wheelmaint reproduce --out x") and not_run_reason("wheelmaint plan f.yaml --set a=1")
    assert "42 minutes" in not_run_reason("wheelmaint atlas build --out my-atlas.sqlite")
    assert "would have written" in not_run_reason("wheelmaint atlas show my-atlas.sqlite")
    assert (
        stand_in("wheelmaint atlas build --vehicle v.yaml --out a.sqlite")
        == "wheelmaint atlas build --help > /dev/null"
    )


@pytest.mark.integration
@pytest.mark.skipif(shutil.which("git") is None or shutil.which("bash") is None, reason="needs git and bash")
def test_every_readme_line_runs_in_a_fresh_shell(tmp_path):
    lines = readme_lines((REPO / "README.md").read_text(encoding="utf-8"))
    work = tmp_path / "wheelmaint"
    work.mkdir()
    fresh_copy(work)
    (tmp_path / "readme.sh").write_text(shell_script(lines))
    home = tmp_path / "home"
    home.mkdir()
    python_dir = str(Path(sys.executable).resolve().parent) if not shutil.which("python3") else ""
    env = {
        "HOME": str(home),
        "PATH": os.pathsep.join(p for p in (python_dir, "/usr/local/bin", "/usr/bin", "/bin") if p),
        "LANG": "C.UTF-8",
        "TERM": "dumb",
        # the pip configuration of this machine (an index mirror, a proxy), if any: not the project's state
        **{k: v for k, v in os.environ.items() if k.startswith("PIP_") or k.lower().endswith("_proxy")},
    }
    pip_cache = Path(os.environ.get("PIP_CACHE_DIR", Path.home() / ".cache" / "pip"))
    if pip_cache.is_dir():  # the wheels this machine has already downloaded: minutes less, same install
        env["PIP_CACHE_DIR"] = str(pip_cache)
    result = subprocess.run(
        ["bash", "--noprofile", "--norc", str(tmp_path / "readme.sh")],
        cwd=work,
        env=env,
        capture_output=True,
        text=True,
        timeout=3000,
        stdin=subprocess.DEVNULL,
    )
    transcript = result.stdout + result.stderr
    if os.environ.get("WHEELMAINT_README_TRANSCRIPT"):
        Path(os.environ["WHEELMAINT_README_TRANSCRIPT"]).write_text(transcript)
    codes = dict(re.findall(rf"{MARK} (\d+) rc=(\d+)", result.stdout))
    assert len(codes) == len(lines), f"the shell stopped early:\n{transcript[-3000:]}"
    failed = {int(n): int(rc) for n, rc in codes.items() if rc != "0"}
    assert not failed, f"README lines that failed (line: exit code) {failed}\n{result.stderr[-3000:]}"
    assert "command not found" not in transcript
    assert (work / "wheelmaint-report" / "plan.csv").is_file()

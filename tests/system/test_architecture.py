"""The import rule of docs/architecture.md: every module imports only its own package and lower floors.

The table of floors is read from docs/architecture.md itself, so the page and the test cannot drift
apart. Imports inside functions count.
"""

from __future__ import annotations

import ast
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
PACKAGE = ROOT / "wheelmaint"
PAGE = ROOT / "docs" / "architecture.md"


def floors() -> dict[str, int]:
    """First-level package or top-level module -> floor, from the table of docs/architecture.md."""
    table: dict[str, int] = {}
    for line in PAGE.read_text(encoding="utf-8").splitlines():
        m = re.match(r"^\|\s*(\d+)\s*\|([^|]+)\|", line)
        if m:
            for name in re.findall(r"`([\w.]+)`", m.group(2)):
                table[name] = int(m.group(1))
    return table


def unit_of(module: str) -> str:
    """``wheelmaint.fleet.loader`` -> ``fleet``; ``wheelmaint.parameters`` -> ``parameters``; root -> ''."""
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else ""


def module_name(path: Path) -> str:
    parts = list(path.relative_to(ROOT).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def imports(source: str, module: str, is_package: bool) -> list[tuple[int, str, list[str]]]:
    """(line, absolute module, names) of every wheelmaint import in ``source``, at any depth."""
    base = module.split(".") if is_package else module.split(".")[:-1]
    found = []
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Import):
            found += [(node.lineno, a.name, []) for a in node.names if a.name.split(".")[0] == "wheelmaint"]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                anchor = base[: len(base) - node.level + 1]
                target = ".".join([*anchor, node.module] if node.module else anchor)
            else:
                target = node.module or ""
            if target.split(".")[0] == "wheelmaint":
                found.append((node.lineno, target, [a.name for a in node.names]))
    return found


def violations(source: str, module: str, is_package: bool, table: dict[str, int]) -> list[str]:
    """Every import of ``source`` (the module ``module``) that breaks the rule, as 'module:line: why'."""
    own = unit_of(module)
    out = []
    for line, target, names in imports(source, module, is_package):
        unit = unit_of(target)
        if unit == "":
            # the package root: __version__ only, or a submodule named in the import (from .. import io)
            others = [n for n in names if n != "__version__" and n not in table]
            if others or not names:
                out.append(f"{module}:{line}: imports the package root for {others or 'everything'}")
            for n in names:
                if n in table and n != own and table[n] >= table.get(own, -1):
                    out.append(f"{module}:{line}: {own} (floor {table.get(own)}) imports {n} (floor {table[n]})")
            continue
        if unit == own:
            continue
        if unit not in table:
            out.append(f"{module}:{line}: imports {target}, which docs/architecture.md does not place")
        elif own in table and table[unit] >= table[own]:
            out.append(f"{module}:{line}: {own} (floor {table[own]}) imports {target} (floor {table[unit]})")
    return out


def test_every_package_and_top_level_module_has_a_floor():
    table = floors()
    units = {
        p.stem if p.is_file() else p.name
        for p in PACKAGE.iterdir()
        if p.suffix == ".py" or (p / "__init__.py").is_file()
    }
    units.discard("__init__")
    assert units - set(table) == set(), "place these in the table of docs/architecture.md"
    assert set(table) - units == set(), "the table of docs/architecture.md names what does not exist"


def test_no_module_imports_its_own_floor_or_above():
    table = floors()
    problems = []
    for path in sorted(PACKAGE.rglob("*.py")):
        problems += violations(path.read_text(encoding="utf-8"), module_name(path), path.name == "__init__.py", table)
    assert problems == []


@pytest.mark.parametrize(
    ("source", "module", "expect"),
    [
        ("from ..planning.planner import plan_fleet\n", "wheelmaint.calibration.fitting", "calibration (floor 10)"),
        ("def f():\n    from ..report import writer\n", "wheelmaint.planning.planner", "planning (floor 11)"),
        ("import wheelmaint.cli.app\n", "wheelmaint.io.tables", "io (floor 2)"),
        ("from .. import plan_fleet\n", "wheelmaint.fleet.loader", "package root"),
        ("from ..fleet.speed import SpeedProfile\n", "wheelmaint.fleet.loader", None),
        ("from .. import __version__\n", "wheelmaint.io.manifest", None),
        ("from ..wear.curves import GrowthCurve\n", "wheelmaint.planning.windows", None),
    ],
)
def test_the_checker_flags_an_upward_import_and_passes_a_downward_one(source, module, expect):
    found = violations(source, module, False, floors())
    if expect is None:
        assert found == []
    else:
        assert len(found) == 1 and expect in found[0]

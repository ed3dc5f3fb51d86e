"""Structure figures of the package, for the before/after note of the architecture issue (24).

Run from the repository root::

    .venv/bin/python tools/arch_figures.py            # lines, largest file/function, import cycles
    .venv/bin/python tools/arch_figures.py --mypy     # ... and mypy errors over the whole package
    .venv/bin/python tools/arch_figures.py --tests    # ... and the test count per file (pytest --collect-only)

What it counts
--------------
- lines per package: physical lines of the ``.py`` files of each first-level package of ``wheelmaint``
  (each top-level module counts as its own entry);
- the largest file, and the largest function outside the numba kernels (functions decorated with a
  ``*jit`` decorator, and ``model/kernel.py``, the integrator's generated stages, are left out);
- import cycles: strongly connected components of the module import graph, imports inside functions
  included (``from .x import y`` counts as importing module ``x.y`` when that is a module, else ``x``);
  and cycles of the graph between first-level packages.
"""

from __future__ import annotations

import argparse
import ast
import re
import subprocess
import sys
from collections import defaultdict
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "wheelmaint"
KERNEL_FILES = {"model/kernel.py", "_stages.py"}


def module_name(path: Path) -> str:
    rel = path.relative_to(ROOT).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "__init__":
        parts = parts[:-1]
    return ".".join(parts)


def modules() -> dict[str, Path]:
    return {module_name(p): p for p in sorted(PACKAGE.rglob("*.py")) if ".venv" not in p.parts}


def first_level(mod: str) -> str:
    """The first-level package of a module; a top-level module is its own node (``parameters``)."""
    parts = mod.split(".")
    if len(parts) == 1:
        return "__init__"
    return parts[1]


def imports_of(mod: str, path: Path, known: dict[str, Path]) -> set[str]:
    tree = ast.parse(path.read_text(encoding="utf-8"))
    is_pkg = path.name == "__init__.py"
    base = mod.split(".") if is_pkg else mod.split(".")[:-1]
    found: set[str] = set()

    def resolve(name: str) -> str | None:
        while name and name not in known:
            name = name.rpartition(".")[0]
        return name or None

    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for alias in node.names:
                if alias.name.startswith("wheelmaint"):
                    target = resolve(alias.name)
                    if target:
                        found.add(target)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                anchor = base[: len(base) - (node.level - 1)] if node.level > 1 else base
                full = ".".join([*anchor, node.module] if node.module else anchor)
            else:
                full = node.module or ""
            if not full.startswith("wheelmaint"):
                continue
            for alias in node.names:
                candidate = f"{full}.{alias.name}"
                target = candidate if candidate in known else resolve(full)
                if target:
                    found.add(target)
    found.discard(mod)
    return found


def strongly_connected(graph: dict[str, set[str]]) -> list[list[str]]:
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    out: list[list[str]] = []
    counter = [0]
    sys.setrecursionlimit(10000)

    def visit(v: str) -> None:
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on_stack.add(v)
        for w in graph.get(v, ()):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return out


def is_jit(node: ast.AST) -> bool:
    for dec in getattr(node, "decorator_list", []):
        text = ast.unparse(dec)
        if "jit" in text:
            return True
    return False


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--mypy", action="store_true", help="also count mypy errors over the whole package")
    parser.add_argument("--tests", action="store_true", help="also count tests per file (pytest --collect-only)")
    args = parser.parse_args()

    known = modules()
    lines: dict[str, int] = defaultdict(int)
    files: dict[str, int] = defaultdict(int)
    largest_file = ("", 0)
    largest_fn = ("", 0)
    for mod, path in known.items():
        text = path.read_text(encoding="utf-8")
        n = text.count("\n")
        lines[first_level(mod)] += n
        files[first_level(mod)] += 1
        rel = str(path.relative_to(PACKAGE))
        if n > largest_file[1]:
            largest_file = (rel, n)
        if rel in KERNEL_FILES:
            continue
        for node in ast.walk(ast.parse(text)):
            if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef) and not is_jit(node):
                length = (node.end_lineno or node.lineno) - node.lineno + 1
                if length > largest_fn[1]:
                    largest_fn = (f"{rel}:{node.lineno} {node.name}", length)
    total = sum(lines.values())
    print("## lines per package")
    for pkg in sorted(lines, key=lambda p: -lines[p]):
        print(f"{pkg:14s} {lines[pkg]:6d} lines {files[pkg]:3d} files {100 * lines[pkg] / total:5.1f} %")
    print(f"{'total':14s} {total:6d} lines {sum(files.values()):3d} files")
    print(f"largest file: {largest_file[0]} ({largest_file[1]} lines)")
    print(f"largest function outside the kernels: {largest_fn[0]} ({largest_fn[1]} lines)")

    graph = {mod: imports_of(mod, path, known) for mod, path in known.items()}
    cycles = strongly_connected(graph)
    print(f"## import cycles between modules (strongly connected components): {len(cycles)}")
    for comp in cycles:
        print("  " + " <-> ".join(comp))
    pkg_graph: dict[str, set[str]] = defaultdict(set)
    for mod, targets in graph.items():
        for t in targets:
            a, b = first_level(mod), first_level(t)
            if a != b:
                pkg_graph[a].add(b)
    pkg_cycles = strongly_connected(dict(pkg_graph))
    print(f"## import cycles between first-level packages: {len(pkg_cycles)}")
    for comp in pkg_cycles:
        print("  " + " <-> ".join(comp))

    if args.mypy:
        run = subprocess.run(
            [sys.executable, "-m", "mypy", "wheelmaint"], cwd=ROOT, capture_output=True, text=True, check=False
        )
        summary = run.stdout.strip().splitlines()[-1] if run.stdout.strip() else run.stderr.strip()
        print(f"## mypy over the whole package: {summary}")
    if args.tests:
        run = subprocess.run(
            [sys.executable, "-m", "pytest", "--collect-only", "-q", "-p", "no:xdist", "-m", ""],
            cwd=ROOT,
            capture_output=True,
            text=True,
            check=False,
        )
        per_file: dict[str, int] = defaultdict(int)
        for line in run.stdout.splitlines():
            m = re.match(r"^(tests/[^:]+\.py)(?:::|: (\d+)$)", line)  # -q lists ids; -qq, "file: count"
            if m:
                per_file[m.group(1)] += int(m.group(2)) if m.group(2) else 1
        print(f"## tests per file: {sum(per_file.values())} tests in {len(per_file)} files")
        for name in sorted(per_file):
            print(f"{per_file[name]:5d} {name}")


if __name__ == "__main__":
    main()

"""Benchmark: the start-up of ``wheelmaint plan`` and the fixed cost of ``plan_fleet``, this tree against
another checkout, side by side.

Issue 23, round 6. Run: ``.venv/bin/python bench/startup.py [--other DIR] [--repeat N] [--sizes 1000,10000]``
(about 3 minutes on a quiet 2-core machine). ``--other`` is a checkout of the code to compare with (for
example ``git worktree add /tmp/before main``, or ``git archive main | tar -x -C /tmp/before``);
without it only this tree is measured.

* **Start-up**: a fresh interpreter that imports what ``wheelmaint plan`` imports before it reads the
  fleet (the command modules, the planner, the report writer), then reports which heavy packages it
  loaded (numba, scipy.optimize, scipy.special, dask, matplotlib). CPU (user + sys of the child,
  ``wait4``) and wall, best of ``--repeat``, the two trees alternated. Target: **well under 1 s** (wall,
  quiet machine).
* **plan_fleet**: the generated fleets of ``bench/plan.py`` (structured, 1,000 and 10,000 wheelsets), in
  a fresh process per tree and size: a first ``plan_fleet`` call (the lazy imports and the atlas read
  included) and a second one, each CPU (``time.process_time``) and wall. The fixed cost is estimated
  as ``(10 t_1k - t_10k) / 9`` (second calls): what a plan of no wheelsets would cost if the rest grew
  linearly with them. Target: ``plan_fleet`` at 1,000 wheelsets well under 1 s beyond the fleet's own work.

Each tree runs with its own code (its folder first on ``sys.path``) and the same growth cache, so both
read the shipped atlas; the load average is printed with every line (a shared machine skews the wall
times; CPU is the figure to compare).
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PYTHON = sys.executable
HEAVY = ("numba", "scipy.optimize", "scipy.special", "dask", "matplotlib", "pandas")

_IMPORTS = """
import sys
sys.path.insert(0, {tree!r})
import wheelmaint
assert wheelmaint.__file__.startswith({tree!r}), wheelmaint.__file__
import wheelmaint.cli.app, wheelmaint.cli.plan_commands, wheelmaint.planning.planner, wheelmaint.report.writer
print(",".join(m for m in {heavy!r} if m in sys.modules))
"""

_PLAN = """
import importlib.util, json, sys, time
sys.path.insert(0, {tree!r})
import wheelmaint
assert wheelmaint.__file__.startswith({tree!r}), wheelmaint.__file__
spec = importlib.util.spec_from_file_location("bench_plan", {bench!r})
bench = importlib.util.module_from_spec(spec)
spec.loader.exec_module(bench)
fleet = bench.make_fleet({n})
from wheelmaint.planning.planner import plan_fleet
out = {{}}
for call in ("first", "second"):
    cpu, wall = time.process_time(), time.perf_counter()
    plan_fleet(fleet)
    out[call] = [time.process_time() - cpu, time.perf_counter() - wall]
print(json.dumps(out))
"""


def _load() -> str:
    return "/".join(f"{x:.1f}" for x in os.getloadavg())


def _child(code: str) -> tuple[float, float, str]:
    """(CPU s, wall s, stdout) of ``python -c code`` run outside any tree (no checkout first on the path)."""
    start = time.perf_counter()
    proc = subprocess.Popen([PYTHON, "-c", code], cwd="/", stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    _, status, usage = os.wait4(proc.pid, 0)
    wall = time.perf_counter() - start
    out = proc.stdout.read() if proc.stdout else ""
    if os.waitstatus_to_exitcode(status) != 0:
        raise RuntimeError(proc.stderr.read() if proc.stderr else "child failed")
    return usage.ru_utime + usage.ru_stime, wall, out.strip()


def startup(trees: dict[str, Path], repeat: int) -> None:
    print(f"Start-up (imports of `wheelmaint plan` before the fleet is read), best of {repeat}; load {_load()}")
    best: dict[str, tuple[float, float, str]] = {}
    for _ in range(repeat):
        for name, tree in trees.items():
            cpu, wall, heavy = _child(_IMPORTS.format(tree=str(tree), heavy=HEAVY))
            if name not in best or cpu < best[name][0]:
                best[name] = (cpu, wall, heavy)
    for name, (cpu, wall, heavy) in best.items():
        print(f"  {name:<8} cpu {cpu:5.2f} s  wall {wall:5.2f} s  loaded: {heavy or '-'}  (load {_load()})")
    if len(best) == 2:
        (a, x), (b, y) = best.items()
        print(f"  {b} / {a}: cpu {y[0] / x[0]:.2f}x, wall {y[1] / x[1]:.2f}x")


def plans(trees: dict[str, Path], sizes: list[int]) -> None:
    print(f"plan_fleet, structured generated fleets, a fresh process per tree and size; load {_load()}")
    print(f"  {'tree':<8}{'wheelsets':>10}{'first cpu':>11}{'first wall':>11}{'second cpu':>11}{'second wall':>12}")
    results: dict[tuple[str, int], dict] = {}
    for n in sizes:
        for name, tree in trees.items():
            _, _, out = _child(_PLAN.format(tree=str(tree), bench=str(ROOT / "bench" / "plan.py"), n=n))
            r = json.loads(out.splitlines()[-1])
            results[name, n] = r
            print(
                f"  {name:<8}{n:>10,}{r['first'][0]:>11.2f}{r['first'][1]:>11.2f}{r['second'][0]:>11.2f}"
                f"{r['second'][1]:>12.2f}  (load {_load()})",
                flush=True,
            )
    if 1000 in sizes and 10000 in sizes:
        for name in trees:
            small, large = results[name, 1000]["second"][0], results[name, 10000]["second"][0]
            fixed = (10 * small - large) / 9
            print(f"  {name}: fixed cost (10 x t_1k - t_10k) / 9, CPU of the second calls: {fixed:.2f} s")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--other", type=Path, help="a checkout to compare with (measured as 'other')")
    parser.add_argument("--repeat", type=int, default=5, help="start-up runs per tree (the best is shown)")
    parser.add_argument("--sizes", type=lambda t: [int(x) for x in t.split(",")], default=[1000, 10000])
    args = parser.parse_args()
    trees = ({"other": args.other.resolve()} if args.other else {}) | {"this": ROOT}
    startup(trees, args.repeat)
    plans(trees, args.sizes)


if __name__ == "__main__":
    main()

"""Benchmark: what each output of a plan costs, on one plan, without planning it again (issue 23, round 5).

* **Fleets.** ``bench/plan.py``'s part-0 fleets (``write_fleet_file``): N wheelsets, **structured**
  (trainsets of 32) or **unstructured** (every wheelset its own trainset), the example fleet's settings.
* **The plan** is made once per fleet (``load_fleet`` + ``plan_fleet``) and pickled into ``--cache``
  (default: a folder in the system's temporary directory), so later runs, and runs of another checkout
  (``PYTHONPATH=OTHER/checkout``), time the writers on the very same ``FleetPlan``.
* **Timed**, each once in this order, CPU (``time.process_time``: user + sys of this process) and wall:
  plan.csv, risk.csv, the other five CSVs together, the life chart, plan.html (``plan_html``), plan.xlsx
  (``plan_workbook``), then ``write_plan`` as the command runs it (the workbook in its worker process:
  its CPU, from ``RUSAGE_CHILDREN``, is added). The load average is printed: the machine is shared.
* **load_fleet** of the fleet file is timed too (issue 23, round 6: measure it, speed it up if it costs
  over about 1 s at 100,000 wheelsets).
* **Side by side** (issue 23, round 6): ``--against DIR`` (another checkout of wheelmaint, e.g. the
  round's base from ``git worktree add`` or ``git archive``) times every output of each fleet with that
  tree and with this one, in child processes run one after the other, ``--repeat`` times, so both see the
  same load.
* **Target (issue 23, rounds 5 and 6): every output of a 100,000-wheelset plan in about 5 s (wall) on 2
  cores, in both groupings.**

Run: ``.venv/bin/python bench/outputs.py --sizes 10000,100000`` (planning 100,000 wheelsets once takes
a minute or more per grouping; later runs read the pickle);
``.venv/bin/python bench/outputs.py --sizes 100000 --against ../base`` for before and after.
"""

from __future__ import annotations

import argparse
import importlib.util
import os
import pickle
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

# This folder, first on sys.path when run as a script, holds html.py, which would shadow the standard
# library's html module: it is taken off, and bench/plan.py (its fleets) is loaded by path.
sys.path[:] = [p for p in sys.path if Path(p or ".").resolve() != Path(__file__).resolve().parent]
_spec = importlib.util.spec_from_file_location("plan_bench", Path(__file__).resolve().parent / "plan.py")
assert _spec is not None and _spec.loader is not None
plan_bench = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(plan_bench)


def _plan(n: int, grouping: str, cache: Path):
    path = cache / f"{n}-{grouping}.pkl"
    if not path.exists():
        from wheelmaint.fleet.loader import load_fleet
        from wheelmaint.planning.planner import plan_fleet

        fleet = load_fleet(plan_bench.write_fleet_file(n, grouping, cache / f"{n}-{grouping}"))
        path.write_bytes(pickle.dumps(plan_fleet(fleet), protocol=pickle.HIGHEST_PROTOCOL))
    return pickle.loads(path.read_bytes())


def _load_time(n: int, grouping: str, cache: Path) -> tuple[float, float]:
    """(CPU [s], wall [s]) of ``load_fleet`` on the fleet file of ``_plan``."""
    from wheelmaint.fleet.loader import load_fleet

    path = plan_bench.write_fleet_file(n, grouping, cache / f"{n}-{grouping}")
    cpu, wall, _ = _timed(lambda: load_fleet(path))
    return cpu, wall


def _timed(fn):
    wall, cpu = time.perf_counter(), time.process_time()
    out = fn()
    return time.process_time() - cpu, time.perf_counter() - wall, out


def time_outputs(result) -> dict[str, tuple[float, float]]:
    """(CPU [s], wall [s]) of each output of ``result`` (module docstring)."""
    from wheelmaint.io.tables import csv_text
    from wheelmaint.report.page import plan_html
    from wheelmaint.report.workbook import plan_workbook
    from wheelmaint.report.writer import _life_chart, write_plan

    dialect = result.fleet.csv_dialect
    others = (result.windows, result.trainsets, result.visits, result.turnings, result.value)
    with tempfile.TemporaryDirectory(prefix="wheelmaint-bench-outputs-") as tmp:
        rows = {
            "plan.csv": _timed(lambda: csv_text(result.plan, dialect=dialect)),
            "risk.csv": _timed(lambda: csv_text(result.risk, dialect=dialect)),
            "other CSVs": _timed(lambda: [csv_text(t, dialect=dialect) for t in others if len(t.columns)]),
            "chart": _timed(lambda: _life_chart(result, Path(tmp) / "chart.png")),
        }
        chart = rows["chart"][2]
        rows["plan.html"] = _timed(lambda: plan_html(result, chart_png=chart))
        rows["plan.xlsx"] = _timed(lambda: plan_workbook(result))
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpu, wall, _ = _timed(lambda: write_plan(result, Path(tmp) / "report"))
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        worker = after.ru_utime + after.ru_stime - before.ru_utime - before.ru_stime
        rows["write_plan"] = (cpu + worker, wall, None)
    return {name: (cpu, wall) for name, (cpu, wall, _) in rows.items()}


def _row(n: int, grouping: str, cache: Path) -> str:
    rows = {"load_fleet": _load_time(n, grouping, cache)} | time_outputs(_plan(n, grouping, cache))
    return "; ".join(f"{k} {cpu:.2f} CPU-s ({wall:.2f} s wall)" for k, (cpu, wall) in rows.items())


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", type=lambda t: [int(x) for x in t.split(",")], default=[10_000, 100_000])
    parser.add_argument("--grouping", choices=("both",) + plan_bench.GROUPINGS, default="both")
    parser.add_argument("--cache", type=Path, default=Path(tempfile.gettempdir()) / "wheelmaint-bench-outputs")
    parser.add_argument("--against", type=Path, help="another checkout: time it and this tree side by side")
    parser.add_argument("--repeat", type=int, default=1, help="with --against: runs of each tree, alternated")
    parser.add_argument("--child", action="store_true", help=argparse.SUPPRESS)
    args = parser.parse_args()
    args.cache.mkdir(parents=True, exist_ok=True)
    groupings = plan_bench.GROUPINGS if args.grouping == "both" else (args.grouping,)
    for n in args.sizes:
        for grouping in groupings:
            if args.child:
                print(_row(n, grouping, args.cache), flush=True)
                continue
            _plan(n, grouping, args.cache)  # planned once, with this tree, before any timing
            trees = [("this tree", None)] if args.against is None else [("before", args.against), ("after", None)]
            for _ in range(args.repeat):
                for label, tree in trees:
                    env = dict(os.environ)
                    if tree is not None:
                        env["PYTHONPATH"] = str(tree.resolve())
                    cmd = [sys.executable, __file__, "--child", "--sizes", str(n), "--grouping", grouping]
                    out = subprocess.run(cmd + ["--cache", str(args.cache)], env=env, capture_output=True, text=True)
                    if out.returncode:
                        raise SystemExit(f"{label}: {out.stderr}")
                    load = os.getloadavg()[0]
                    print(f"{n:,} {grouping}, {label} (load {load:.1f}): {out.stdout.strip()}", flush=True)


if __name__ == "__main__":
    main()

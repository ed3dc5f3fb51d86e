"""Benchmark: the fast atlas build and the what-if plan, this tree against another checkout, side by side.

Issue 26, round 7 (speed). Run: ``.venv/bin/python bench/fast_build.py --other DIR [--case build|full|whatif|point]
[--repeat N]``. ``--other`` is a checkout of the code to compare with (for example ``git worktree add
--detach /tmp/before main``); without it only this tree is measured. Cases:

* ``build`` (default): ``wheelmaint atlas build --method fast --from-kmh 300 --to-kmh 310 --workers 2``
  into a new temporary file: 2 of the CRH3 grid's 24 speeds, 580 points (about 1 minute per tree on 2
  quiet cores). The two trees' growth tables are compared column by column (largest difference).
* ``full``: the whole CRH3 grid, ``wheelmaint atlas build --method fast --workers 2`` (24 speeds, 6,960
  points; about 3-4 minutes per tree on 2 quiet cores): issue 26's "whole grid in under 3 minutes"
  figure. Each tree's table is compared, every value column, with the other's and with the shipped
  ``crh3-atlas.sqlite`` (which the fast method built): identical figures show that a speed-up changed
  no number.
* ``point``: one DOP853 growth point (the wear-run fallback's measurement) at n - m = 0.0025 and 0.004
  (2,400 and 1,500 revolutions per seeded run), CPU of the point alone, per tree.
* ``whatif``: ``wheelmaint plan configs/fleet-example.yaml --set lateral_damping_kNs_per_m=80 --atlas
  fast --out DIR`` cold (a new, empty ``WHEELMAINT_CACHE_DIR``: no cached growth point, no cached
  fingerprint verdict). The two trees' output files are compared byte for byte.

Each run is a fresh process of the tree's own code (its folder first on ``sys.path``) with this
interpreter; before timing, each tree compiles (or loads) its kernels once in a warm-up process, so the
figures are of a user's second and later commands, not of numba's compilation after a source change.
Printed per run: wall [s], CPU [s] (user + sys of the command and its worker processes, from
``wait4``) and the load average at its start; the trees alternate run by run, so they share the
machine's load. On a shared machine judge by CPU.
"""

from __future__ import annotations

import argparse
import os
import sqlite3
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PYTHON = sys.executable

_RUN = """
import sys
sys.path.insert(0, {tree!r})
import wheelmaint
assert wheelmaint.__file__.startswith({tree!r}), wheelmaint.__file__
from wheelmaint.cli import main
main({argv!r})
"""

_WARM = """
import sys
sys.path.insert(0, {tree!r})
import wheelmaint
from wheelmaint.analysis.stability import stability_at
from wheelmaint.model.kinematics import diameter_for_order
from wheelmaint.wear.fastgrowth import fast_growth
from wheelmaint.wear.growth import GrowthSettings, measure_growth
vehicle = wheelmaint.load_vehicle("crh3")
speed = 300.0 / 3.6
f2 = stability_at(vehicle, speed).frequency_hz
short = GrowthSettings(min_revolutions=3, max_revolutions=3)
measure_growth(vehicle, speed, vehicle.diameter, None, short, use_cache=False)
fast_growth(vehicle, speed, float(diameter_for_order(vehicle, speed, 20.1, f2)), 20)
"""

_POINT = """
import sys, time
sys.path.insert(0, {tree!r})
import wheelmaint
assert wheelmaint.__file__.startswith({tree!r}), wheelmaint.__file__
from wheelmaint.analysis.stability import stability_at
from wheelmaint.model.kinematics import diameter_for_order
from wheelmaint.wear.growth import GrowthSettings, measure_growth
vehicle = wheelmaint.load_vehicle("crh3")
speed = 300.0 / 3.6
f2 = stability_at(vehicle, speed).frequency_hz
short = GrowthSettings(min_revolutions=3, max_revolutions=3)
measure_growth(vehicle, speed, vehicle.diameter, 20, short, use_cache=False)
diameter = float(diameter_for_order(vehicle, speed, 20 + {detuning!r}, f2))
cpu = time.process_time()
point = measure_growth(vehicle, speed, diameter, 20, use_cache=False)
print(f"{{time.process_time() - cpu:.3f}} {{point.efolds_per_mm!r}} {{point.revolutions}}")
"""

BUILD = ["atlas", "build", "--method", "fast", "--from-kmh", "300", "--to-kmh", "310", "--workers", "2"]
FULL = ["atlas", "build", "--method", "fast", "--workers", "2"]
SHIPPED = ROOT / "wheelmaint" / "presets" / "crh3-atlas.sqlite"
#: The growth table's value columns, compared (the key is speed, law, family, class and detuning).
VALUES = (
    "detuning", "order", "diameter_mm", "order_ratio", "model_frequency_hz", "in_band", "resolved",
    "efolds_per_mm", "phase_rad_per_mm", "seed_free_um_per_mm", "revolutions", "radial_wear_um",
)  # fmt: skip
WHATIF = ["plan", "configs/fleet-example.yaml", "--set", "lateral_damping_kNs_per_m=80", "--atlas", "fast"]


def _timed(code: str, env: dict[str, str], cwd: Path) -> tuple[float, float, int]:
    """(wall [s], CPU [s] of the process and the children it waited for, exit code)."""
    started = time.perf_counter()
    process = subprocess.Popen([PYTHON, "-c", code], cwd=cwd, env=env, stdout=subprocess.DEVNULL)
    _, status, usage = os.wait4(process.pid, 0)
    process.returncode = os.waitstatus_to_exitcode(status)
    return time.perf_counter() - started, usage.ru_utime + usage.ru_stime, process.returncode


def _table(path: Path) -> dict[tuple, tuple]:
    with sqlite3.connect(path) as connection:
        columns = ", ".join(f'"{name}"' for name in VALUES)
        rows = connection.execute(
            f"SELECT speed_kmh, wear_law, family, coincident, nominal_detuning, {columns} FROM growth"
        ).fetchall()
    return {tuple(row[:5]): tuple(row[5:]) for row in rows}


def _compare_tables(a: Path, b: Path) -> str:
    """How the growth tables of two atlas files differ: every value column of every point."""
    ta, tb = _table(a), _table(b)
    if ta.keys() != tb.keys():
        return f"different points: {len(ta)} against {len(tb)}"
    differing = {name: 0 for name in VALUES}
    worst = {name: 0.0 for name in VALUES}
    for key, values in ta.items():
        for name, x, y in zip(VALUES, values, tb[key], strict=True):
            if x == y or (x is None and y is None) or (x != x and y != y):  # NaN against NaN is the same
                continue
            differing[name] += 1
            if x is not None and y is not None and x == x and y == y:  # neither NULL nor NaN
                worst[name] = max(worst[name], abs(x - y))
    changed = [f"{name} at {count} (largest {worst[name]:.3g})" for name, count in differing.items() if count]
    return f"{len(ta)} points, " + ("every value identical" if not changed else "differing: " + "; ".join(changed))


def _compare_dirs(a: Path, b: Path) -> str:
    files_a = sorted(p.relative_to(a) for p in a.rglob("*") if p.is_file())
    files_b = sorted(p.relative_to(b) for p in b.rglob("*") if p.is_file())
    if files_a != files_b:
        return f"different files: {[str(p) for p in files_a]} against {[str(p) for p in files_b]}"
    differing = [str(p) for p in files_a if (a / p).read_bytes() != (b / p).read_bytes()]
    return f"{len(files_a)} files, " + (f"differing: {', '.join(differing)}" if differing else "all byte-identical")


def _points(trees: dict[str, Path], env: dict[str, str], repeat: int) -> None:
    """One DOP853 growth point (CRH3, 300 km/h, family 1, order 20, paper law, today's GrowthSettings) at
    two detunings per tree, in a fresh process each, CPU of the point alone (``time.process_time``)."""
    for detuning in (0.0025, 0.004):
        for run in range(repeat):
            for name, tree in trees.items():
                load = os.getloadavg()[0]
                output = subprocess.run(
                    [PYTHON, "-c", _POINT.format(tree=str(tree), detuning=detuning)],
                    cwd=tree, env=env, capture_output=True, text=True, check=True,
                ).stdout.split()  # fmt: skip
                cpu, growth, revolutions = float(output[0]), float(output[1]), int(output[2])
                print(
                    f"point n - m = {detuning}, run {run + 1}, {name}: {cpu:.3f} s CPU, {revolutions} revolutions "
                    f"per run, {growth:+.6f} e-folds/mm, load {load:.1f}",
                    flush=True,
                )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--other", type=Path, help="a checkout to compare with")
    parser.add_argument("--case", choices=("build", "full", "whatif", "point"), default="build")
    parser.add_argument("--repeat", type=int, default=1, help="runs per tree (alternated)")
    args = parser.parse_args()
    trees = {"this tree": ROOT}
    if args.other:
        trees = {"other": args.other.resolve(), **trees}
    scratch = Path(tempfile.mkdtemp(prefix="fast-build-bench-"))
    env = dict(os.environ)
    for name, tree in trees.items():
        wall, cpu, code = _timed(_WARM.format(tree=str(tree)), env, tree)
        print(f"warm-up {name}: {wall:.1f} s wall, {cpu:.1f} s CPU (exit {code})", flush=True)
    if args.case == "point":
        _points(trees, env, args.repeat)
        return
    outputs: dict[str, Path] = {}
    for run in range(args.repeat):
        for name, tree in trees.items():
            out = scratch / f"{name.replace(' ', '-')}-{run}"
            run_env = dict(env)
            if args.case in ("build", "full"):
                argv = [*(BUILD if args.case == "build" else FULL), "--out", str(out.with_suffix(".sqlite"))]
                outputs[name] = out.with_suffix(".sqlite")
            else:
                run_env["WHEELMAINT_CACHE_DIR"] = tempfile.mkdtemp(prefix="cache-", dir=scratch)
                argv = [*WHATIF, "--out", str(out)]
                outputs[name] = out
            load = os.getloadavg()[0]
            wall, cpu, code = _timed(_RUN.format(tree=str(tree), argv=argv), run_env, tree)
            line = f"{args.case} run {run + 1}, {name}: {wall:6.1f} s wall, {cpu:6.1f} s CPU, load {load:.1f}"
            print(f"{line} (exit {code})", flush=True)
    if len(outputs) == 2:
        a, b = outputs.values()
        print("outputs:", _compare_dirs(a, b) if args.case == "whatif" else _compare_tables(a, b))
    if args.case == "full":
        for name, out in outputs.items():
            print(f"{name} against the shipped atlas:", _compare_tables(out, SHIPPED))


if __name__ == "__main__":
    main()

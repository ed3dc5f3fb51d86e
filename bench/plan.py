"""Benchmark: fleet planning (``plan_fleet``) at 1,000 / 10,000 / 100,000 wheelsets, and cold first plans.

Part 1, planning at scale. Fleets are built in memory from the shipped example fleet
(``configs/fleet-example.yaml``: CRH3, levels 300 and 250 km/h, +-1 km/h, 920 -> 830 mm, a
200,000 km turning cycle with bogie and car limits, f2 the model's with its 1 % uncertainty, so
every risk is a probability over 41 f2 scenarios) with ``dataclasses.replace(fleet,
wheelsets=...)``: trainsets of 8 cars x 4 wheelsets (100,000 wheelsets: 3,125 trainsets), each
trainset at one level with its own point of the wheel life (mean diameter uniform over 835-920 mm,
wheelsets within +-1.2 mm of it, rounded to 0.1 mm) and its own km since turning (0-195,000, +-3,000
per wheelset); seeded, so every run plans the same fleets. The plan includes the turning decision of
every wheelset, the unscheduled turnings, the value comparison with routine turning (both policies
simulated over the remaining life) and the campaign note.

* Growth comes from the shipped atlas: no model run. Each process checks that its growth cache
  ($WHEELMAINT_CACHE_DIR, pointed at an empty directory) stays empty.
* Each size runs in a fresh subprocess (``python bench/plan.py --child N``). Timed: the first
  ``plan_fleet(fleet)`` call in that process (what a user's script pays) and a second call.
  Peak memory: ``getrusage(RUSAGE_SELF).ru_maxrss`` after the first call (the whole process:
  interpreter, libraries, fleet and plan), with the same figure before the call. The load averages
  at the start and end of each timed process are printed, since a shared machine skews the times.
* **Target for 100,000 wheelsets: under 10 s and under 1 GB** (first call; peak RSS). PASS/MISS.

Part 2, cold first plans of the README example, exactly as a user runs them: a subprocess
``.venv/bin/wheelmaint plan configs/fleet-example.yaml --out <tmp>`` from the project root with
``WHEELMAINT_CACHE_DIR`` and ``WHEELMAINT_NUMBA_CACHE_DIR`` pointing to new empty temporary
directories (``NUMBA_CACHE_DIR`` removed from its environment), timed end to end:

* with the shipped atlas (the README's main command on a fresh machine). **Target: under 20 s.**
* with ``--atlas none``: every growth curve measured now (families n, 2n, 3n at both levels, with the
  numba compile). **Target: under 60 s.**
* then each again on the same caches (warm). **Target for the warm plan: under 5 s.**

Run: ``.venv/bin/python bench/plan.py`` (``--part scale`` or ``--part cold`` for one part;
``--part planning --sizes 10000,100000 --before DIR [--repeat K]``: ``plan_fleet`` alone, CPU and wall
seconds, this tree beside another checkout's, each case in fresh processes; ``--profile N [--grouping
unstructured]`` instead: cProfile of one plan_fleet call on an N-wheelset fleet, read from a fleet file
as the command reads it).
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import os
import resource
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import pandas as pd

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE = ROOT / "configs" / "fleet-example.yaml"
WHEELMAINT = ROOT / ".venv" / "bin" / "wheelmaint"
SIZES = (1_000, 10_000, 100_000)
SEED = 20261201
DIAMETER_RANGE_MM = (835.0, 920.0)
KM_RANGE = (0, 195_000)
TARGET_N = 100_000
TARGET_S = 10.0
TARGET_BYTES = 1 << 30  # 1 GB (GiB)
COLD_TARGET_S = 20.0  # shipped atlas: the README main command on a fresh machine
COLD_MEASURED_TARGET_S = 60.0  # --atlas none: every curve measured
WARM_TARGET_S = 5.0


CARS, AXLES = 8, 4


def make_fleet(n: int, base=None):
    """The example fleet with ``n`` generated wheelsets in trainsets of 32 (deterministic: seeded per size)."""
    from wheelmaint.fleet.loader import load_fleet

    base = load_fleet(EXAMPLE) if base is None else base
    rng = np.random.default_rng([SEED, n])
    levels = np.array(base.speed_levels_kmh, dtype=float)
    per_trainset = CARS * AXLES
    trainsets = -(-n // per_trainset)
    t = np.arange(n) // per_trainset
    car = (np.arange(n) % per_trainset) // AXLES + 1
    axle = np.arange(n) % AXLES + 1
    mean_mm = rng.uniform(*DIAMETER_RANGE_MM, trainsets)
    km = rng.integers(*KM_RANGE, trainsets, endpoint=True)
    ids = [f"T{a:05d}-{b:02d}-{c}" for a, b, c in zip(t, car, axle, strict=True)]
    wheelsets = pd.DataFrame(
        {
            "id": ids,
            "diameter_mm": np.round(np.minimum(920.0, mean_mm[t] + rng.normal(0.0, 1.2, n)), 1),
            "speed_kmh": rng.choice(levels, trainsets)[t],
            "km_since_reprofile": np.maximum(0, km[t] + rng.integers(-3000, 3000, n)).astype(float),
            "trainset": [f"T{a:05d}" for a in t],
            "car": [f"T{a:05d}/{b:02d}" for a, b in zip(t, car, strict=True)],
            "bogie": [f"T{a:05d}/{b:02d}/{(c - 1) // 2 + 1}" for a, b, c in zip(t, car, axle, strict=True)],
        }
    )
    assert wheelsets["id"].is_unique and np.isin(wheelsets["speed_kmh"], levels).all()
    return dataclasses.replace(base, wheelsets=wheelsets)


def _maxrss_bytes(who=resource.RUSAGE_SELF) -> int:
    return resource.getrusage(who).ru_maxrss * 1024  # Linux: kilobytes


def _model_points() -> int:
    """Growth points measured into the on-disk cache (0 when the atlas served every curve)."""
    from wheelmaint.wear.growth import cache_dir

    folder = cache_dir() / "growth"  # not the linearised model's answers or the fingerprint verdicts beside it
    return sum(1 for p in folder.rglob("*") if p.is_file()) if folder.exists() else 0


def _load() -> str:
    return "/".join(f"{x:.1f}" for x in os.getloadavg())


def child(n: int, trace: bool) -> None:
    """One planning job in this (fresh) process; prints one JSON line."""
    t0 = time.perf_counter()
    from wheelmaint.planning.planner import plan_fleet

    fleet = make_fleet(n)
    setup_s = time.perf_counter() - t0
    out = {"n": n, "trainsets": int(fleet.wheelsets["trainset"].nunique()), "setup_s": setup_s, "load_before": _load()}
    points = _model_points()
    if trace:
        import tracemalloc

        tracemalloc.start()
        start = time.perf_counter()
        result = plan_fleet(fleet)
        out["traced_s"] = time.perf_counter() - start
        out["traced_current"], out["traced_peak"] = tracemalloc.get_traced_memory()
        tracemalloc.stop()
    else:
        out["rss_before"] = _maxrss_bytes()
        start = time.perf_counter()
        result = plan_fleet(fleet)
        out["first_s"] = time.perf_counter() - start
        out["rss_peak"] = _maxrss_bytes()
        del result
        start = time.perf_counter()
        result = plan_fleet(fleet)
        out["second_s"] = time.perf_counter() - start
    assert len(result.plan) == n and len(result.risk) == n * len(fleet.speed_levels_kmh)
    # a trainset is never split across levels
    assert (result.plan.groupby("trainset")["recommended_speed_kmh"].nunique() <= 1).all()
    out["new_model_points"] = _model_points() - points
    out["load_after"] = _load()
    out["actions"] = {str(k): int(v) for k, v in result.plan["recommended_action"].value_counts().items()}
    print(json.dumps(out))


def run_child(n: int, trace: bool = False) -> dict:
    """One fresh planning process with an empty growth cache (the atlas must serve every curve)."""
    cmd = [sys.executable, str(Path(__file__).resolve()), "--child", str(n)] + (["--trace"] if trace else [])
    with tempfile.TemporaryDirectory(prefix="wheelmaint-bench-cache-") as cache:
        env = {**os.environ, "WHEELMAINT_CACHE_DIR": cache}
        proc = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, env=env)
    if proc.returncode != 0:
        raise RuntimeError(f"child {n} failed ({proc.returncode}):\n{proc.stdout}\n{proc.stderr}")
    return json.loads(proc.stdout.strip().splitlines()[-1])


def grouped_fleet(n: int, grouping: str):
    """The fleet of :func:`make_fleet` as the command reads it: written as a fleet file
    (:func:`write_fleet_file`; "unstructured": no trainset, car or bogie columns) and loaded."""
    from wheelmaint.fleet.loader import load_fleet

    with tempfile.TemporaryDirectory(prefix="wheelmaint-bench-fleet-") as tmp:
        return load_fleet(write_fleet_file(n, grouping, Path(tmp)))


def profile(n: int, grouping: str) -> None:
    import cProfile
    import pstats

    from wheelmaint.planning.planner import plan_fleet

    fleet = grouped_fleet(n, grouping)
    plan_fleet(fleet)  # warm: lazy imports
    profiler = cProfile.Profile()
    start, cpu = time.perf_counter(), time.process_time()
    profiler.runcall(plan_fleet, fleet)
    print(
        f"plan_fleet, {n:,} wheelsets {grouping}, under cProfile: {time.perf_counter() - start:.2f} s wall, "
        f"{time.process_time() - cpu:.2f} s CPU, load {_load()}"
    )
    stats = pstats.Stats(profiler)
    stats.sort_stats("cumulative").print_stats(30)
    stats.sort_stats("tottime").print_stats(20)


def planning_child(n: int, grouping: str) -> None:
    """``plan_fleet`` alone in this (fresh) process: one untimed plan of a 1,000-wheelset fleet of the
    same grouping (lazy imports, the atlas curves' caches), then the CPU and wall time of one plan of
    the ``n``-wheelset fleet; prints one JSON line."""
    import wheelmaint
    from wheelmaint.planning.planner import plan_fleet

    plan_fleet(grouped_fleet(1_000, grouping))
    fleet = grouped_fleet(n, grouping)
    load = _load()
    wall, cpu = time.perf_counter(), time.process_time()
    plan_fleet(fleet)
    out = {"cpu": time.process_time() - cpu, "wall": time.perf_counter() - wall, "load": f"{load} -> {_load()}"}
    print(json.dumps(out | {"tree": str(Path(wheelmaint.__file__).parents[1])}))


def planning_part(sizes, groupings, before: Path | None, repeat: int = 1) -> None:
    """``plan_fleet`` alone, CPU and wall seconds, at each size and grouping; with ``before`` (another
    checkout's root, e.g. a ``git worktree`` of the round's base), that tree's and this one's side by
    side, each in a fresh process, alternated (``repeat`` times)."""
    trees = ([("before", before)] if before else []) + [("after", ROOT)]
    print(f"plan_fleet alone (one call after a warm-up plan; {os.cpu_count()} CPUs; load {_load()})")
    heads = "".join(f"{f'{name} CPU':>12}{f'{name} wall':>12}" for name, _ in trees)
    print(f"{'case':<24}" + heads + "   load avg (before -> after each call)")
    for n in sizes:
        for grouping in groupings:
            for _ in range(repeat):
                cells, loads = [], []
                for _, tree in trees:
                    r = _planning_run(n, grouping, Path(tree))
                    cells.append(f"{r['cpu']:>12.2f}{r['wall']:>12.2f}")
                    loads.append(r["load"])
                print(f"{f'{n:,} {grouping}':<24}" + "".join(cells) + "   " + "; ".join(loads), flush=True)


def _planning_run(n: int, grouping: str, tree: Path) -> dict:
    """One ``--planning-child`` process with ``tree`` first on the path: its JSON line."""
    env = {**os.environ, "PYTHONPATH": str(tree)}
    cmd = [sys.executable, str(Path(__file__).resolve()), "--planning-child", str(n), "--grouping", grouping]
    proc = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, env=env)
    if proc.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} failed:\n{proc.stderr}")
    r = json.loads(proc.stdout.strip().splitlines()[-1])
    assert Path(r["tree"]).resolve() == tree.resolve(), r["tree"]
    return r


def _mb(b: float) -> str:
    return f"{b / 2**20:,.0f} MB"


def scale_part() -> tuple[bool, str]:
    from wheelmaint.fleet.loader import load_fleet

    example = load_fleet(EXAMPLE)
    print(
        f"Part 1: plan_fleet at scale (example fleet settings: levels {list(example.speed_levels_kmh)} km/h, "
        f"{example.speed_profile.label}, {example.new_diameter_mm:g} -> {example.limit_diameter_mm:g} mm, "
        f"turning every {example.turning.interval_km:,.0f} km; trainsets of {CARS * AXLES} wheelsets; seed {SEED}); "
        "growth from the shipped atlas, each size in a fresh process\n",
        flush=True,
    )
    header = (
        f"{'wheelsets':>10}{'trainsets':>10}{'1st call [s]':>14}{'2nd call [s]':>14}{'peak RSS':>11}"
        f"{'RSS before':>12}{'tracemalloc peak':>18}{'(traced run [s])':>18}{'atlas only':>12}"
        f"  {'load avg before -> after'}"
    )
    print(header)
    rows = {}
    for n in SIZES:
        r = run_child(n)
        traced = run_child(n, trace=True)
        r.update({k: v for k, v in traced.items() if k.startswith("traced")})
        r["atlas_only"] = "yes" if r["new_model_points"] == 0 and traced["new_model_points"] == 0 else "NO"
        rows[n] = r
        print(
            f"{n:>10,}{r['trainsets']:>10,}{r['first_s']:>14.2f}{r['second_s']:>14.2f}{_mb(r['rss_peak']):>11}"
            f"{_mb(r['rss_before']):>12}{_mb(r['traced_peak']):>18}{r['traced_s']:>18.2f}{r['atlas_only']:>12}"
            f"  {r['load_before']} -> {r['load_after']}",
            flush=True,
        )
    print(
        "peak RSS: ru_maxrss of the planning process after the 1st call (interpreter and libraries included); "
        "RSS before: the same before the call;\ntracemalloc peak: Python-level allocations during the plan_fleet "
        "call alone (separate fresh process); atlas only: no growth point was measured;\n"
        f"load avg: 1/5/15-minute load averages at the start and end of the timed process ({os.cpu_count()} CPUs)."
    )
    for n in SIZES:
        print(f"  actions at {n:,}: {rows[n]['actions']}")
    r = rows[TARGET_N]
    ok = r["first_s"] < TARGET_S and r["rss_peak"] < TARGET_BYTES and r["atlas_only"] == "yes"
    verdict = (
        f"{'PASS' if ok else 'MISS'}: {TARGET_N:,} wheelsets ({r['trainsets']:,} trainsets) planned with turning "
        f"decisions and probabilistic risk in {r['first_s']:.2f} s "
        f"(target < {TARGET_S:g} s: {'ok' if r['first_s'] < TARGET_S else 'MISSED'}) with peak RSS "
        f"{_mb(r['rss_peak'])} (target < {_mb(TARGET_BYTES)}: {'ok' if r['rss_peak'] < TARGET_BYTES else 'MISSED'})"
    )
    print(verdict + "\n", flush=True)
    return ok, verdict


def _cli_plan(env: dict, out: Path, extra: list[str]) -> float:
    cmd = [str(WHEELMAINT), "plan", str(EXAMPLE.relative_to(ROOT)), "--out", str(out), *extra]
    start = time.perf_counter()
    proc = subprocess.run(cmd, cwd=ROOT, env=env, capture_output=True, text=True)
    wall = time.perf_counter() - start
    if proc.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} failed ({proc.returncode}):\n{proc.stdout}\n{proc.stderr}")
    return wall


def _count_files(path: Path) -> int:
    return sum(1 for p in path.rglob("*") if p.is_file()) if path.exists() else 0


def _cold_and_warm(label: str, extra: list[str], target_s: float) -> tuple[bool, str]:
    tmp = Path(tempfile.mkdtemp(prefix="wheelmaint-bench-plan-"))
    try:
        model_cache, numba_cache = tmp / "model-cache", tmp / "numba-cache"
        model_cache.mkdir()
        numba_cache.mkdir()
        env = {k: v for k, v in os.environ.items() if k != "NUMBA_CACHE_DIR"}
        env.update(WHEELMAINT_CACHE_DIR=str(model_cache), WHEELMAINT_NUMBA_CACHE_DIR=str(numba_cache))
        load_cold = _load()
        cold_s = _cli_plan(env, tmp / "report-cold", extra)
        cold_files = (_count_files(model_cache), _count_files(numba_cache))
        load_warm = _load()
        warm_s = _cli_plan(env, tmp / "report-warm", extra)
        load_end = _load()
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    print(
        f"  {label}: cold {cold_s:6.2f} s ({cold_files[0]} growth points measured, {cold_files[1]} numba cache "
        f"files; load {load_cold} -> {load_warm}); warm {warm_s:5.2f} s (load -> {load_end})",
        flush=True,
    )
    ok = cold_s < target_s and warm_s < WARM_TARGET_S
    return ok, (
        f"{'PASS' if ok else 'MISS'}: {label}: cold {cold_s:.2f} s (target < {target_s:g} s), "
        f"warm {warm_s:.2f} s (target < {WARM_TARGET_S:g} s)"
    )


def cold_part() -> tuple[bool, str]:
    print(
        f"Part 2: the README example from empty caches: {WHEELMAINT.relative_to(ROOT)} plan "
        f"{EXAMPLE.relative_to(ROOT)} --out <tmp>, {os.cpu_count()} CPUs visible",
        flush=True,
    )
    shipped = _cold_and_warm("shipped atlas", [], COLD_TARGET_S)
    measured = _cold_and_warm("--atlas none (every curve measured)", ["--atlas", "none"], COLD_MEASURED_TARGET_S)
    for _, verdict in (shipped, measured):
        print(verdict, flush=True)
    return shipped[0] and measured[0], shipped[1] + "\n  " + measured[1]


# --- part 0: the whole command, stage by stage -------------------------------------------------------

GROUPINGS = ("structured", "unstructured")
#: Targets of the whole command (warm, 2 cores): seconds by size, and peak RSS at 100,000 wheelsets.
COMMAND_TARGET_S = {10_000: 5.0, 100_000: 20.0}
COMMAND_TARGET_BYTES = int(1.5 * 2**30)
#: The stages the command logs (WHEELMAINT_STAGE_LOG), in the order of the table; "publish/other" is the
#: rest of "write" (staging, the rename into place), "start" the rest of the wall time (interpreter
#: start, imports, argument parsing, exit).
FILE_STAGES = (
    "plan.csv",
    "risk.csv",
    "windows.csv",
    "trainsets.csv",
    "value.csv",
    "manifest.json",
    "life_chart.png",
    "plan.html",
    "plan.xlsx",
)


def wheelset_table(n: int, grouping: str) -> pd.DataFrame:
    """The wheelsets of :func:`make_fleet` as a fleet CSV's columns; "unstructured" drops trainset, car
    and bogie, so every wheelset is its own trainset (the fleet file's documented default)."""
    frame = make_fleet(n).wheelsets
    structure = frame["trainset"].to_numpy()
    table = pd.DataFrame(
        {
            "id": frame["id"],
            "diameter_mm": frame["diameter_mm"],
            "speed_kmh": frame["speed_kmh"],
            "km_since_reprofile": frame["km_since_reprofile"].astype(int),
        }
    )
    if grouping == "structured":
        table["trainset"] = structure
        table["car"] = [c.split("/")[1] for c in frame["car"]]
        table["bogie"] = [b.split("/")[2] for b in frame["bogie"]]
    return table


def write_fleet_file(n: int, grouping: str, folder: Path) -> Path:
    """A fleet file (the example's settings, its structure section and inline wheelsets removed) with
    the ``n`` wheelsets in a CSV beside it."""
    folder.mkdir(parents=True, exist_ok=True)
    wheelset_table(n, grouping).to_csv(folder / "wheelsets.csv", index=False, lineterminator="\n")
    lines, skip = [], False
    for line in EXAMPLE.read_text(encoding="utf-8").splitlines():
        if line.startswith("wheelsets:"):
            break
        if line.startswith("structure:"):
            skip = True
            continue
        if skip and line.startswith(" "):
            continue
        skip = False
        lines.append(line)
    text = "\n".join(lines).replace("vehicle: crh3", "vehicle: crh3") + "\nwheelsets_csv: wheelsets.csv\n"
    path = folder / "fleet.yaml"
    path.write_text(text, encoding="utf-8")
    return path


def run_command(fleet: Path, out: Path, env: dict, extra: list[str] | None = None, program: Path = WHEELMAINT) -> dict:
    """One ``wheelmaint plan FLEET --out OUT`` process: wall time, peak RSS (wait4) and its stage log."""
    log = out.parent / f"{out.name}.stages.jsonl"
    log.unlink(missing_ok=True)
    cmd = [str(program), "plan", str(fleet), "--out", str(out), *(extra or [])]
    start = time.perf_counter()
    with open(out.parent / f"{out.name}.console.txt", "w") as console_out:
        proc = subprocess.Popen(
            cmd,
            cwd=ROOT,
            env={**env, "WHEELMAINT_STAGE_LOG": str(log), "COLUMNS": "160"},
            stdout=console_out,
            stderr=subprocess.PIPE,
        )
        _, status, usage = os.wait4(proc.pid, 0)
    wall = time.perf_counter() - start
    stderr = proc.stderr.read().decode() if proc.stderr else ""
    if os.waitstatus_to_exitcode(status) != 0:
        raise RuntimeError(f"{' '.join(cmd)} failed ({status}):\n{stderr}")
    stages: dict[str, float] = {}
    for line in log.read_text().splitlines():
        item = json.loads(line)
        stages[item["stage"]] = stages.get(item["stage"], 0.0) + item["s"]
    files = sum(stages.get(name, 0.0) for name in FILE_STAGES)
    stages["publish/other"] = stages.get("write", 0.0) - files
    stages["start"] = wall - sum(stages.get(k, 0.0) for k in ("load", "plan", "write", "console", "publish"))
    cpu = usage.ru_utime + usage.ru_stime  # the process's CPU time: what the command costs whatever the load
    return {"wall": wall, "cpu": cpu, "rss": usage.ru_maxrss * 1024, "stages": stages}


def _command_env(tmp: Path) -> dict:
    env = {k: v for k, v in os.environ.items() if k != "NUMBA_CACHE_DIR"}
    for name, var in (
        ("model-cache", "WHEELMAINT_CACHE_DIR"),
        ("numba-cache", "WHEELMAINT_NUMBA_CACHE_DIR"),
        ("mpl-cache", "MPLCONFIGDIR"),
    ):
        (tmp / name).mkdir(exist_ok=True)
        env[var] = str(tmp / name)
    return env


_COLUMNS = ("wall", "cpu", "start", "load", "plan") + FILE_STAGES + ("publish/other", "console", "publish")


def command_part(sizes, groupings, cold: bool = True, program: Path = WHEELMAINT) -> tuple[bool, str]:
    """The whole command at each size and grouping: a cold run (empty caches) and a warm one. Without
    the cold run, one untimed plan of the README example warms the fresh caches first (matplotlib's font
    cache above all), so "warm" is warm either way."""
    print(
        f"Part 0: the whole command, {program} plan FLEET --out DIR, each stage timed "
        f"(WHEELMAINT_STAGE_LOG); {os.cpu_count()} CPUs; load {_load()}",
        flush=True,
    )
    short = {n: n for n in _COLUMNS} | {
        "trainsets.csv": "trainsets",
        "windows.csv": "windows",
        "value.csv": "value",
        "manifest.json": "manifest",
        "life_chart.png": "chart.png",
        "publish/other": "write/oth",
        "publish": "fsync+mv",
    }
    header = f"{'case':<22}{'run':>5}" + "".join(f"{short[c][:9]:>10}" for c in _COLUMNS) + f"{'peak RSS':>10}"
    print(header + "   [s]", flush=True)
    verdicts, ok_all = [], True
    for n in sizes:
        for grouping in groupings:
            tmp = Path(tempfile.mkdtemp(prefix="wheelmaint-bench-command-"))
            try:
                fleet = write_fleet_file(n, grouping, tmp / "fleet")
                env = _command_env(tmp)
                runs = (["cold"] if cold else []) + ["warm"]
                if not cold:
                    run_command(EXAMPLE, tmp / "warm-up", env, program=program)
                for run in runs:
                    r = run_command(fleet, tmp / f"report-{run}", env, program=program)
                    cells = "".join(
                        f"{r['stages'].get(c, r[c] if c in ('wall', 'cpu') else 0.0):>10.2f}" for c in _COLUMNS
                    )
                    print(f"{f'{n:,} {grouping}':<22}{run:>5}{cells}{_mb(r['rss']):>10}  load {_load()}", flush=True)
                    if run == "warm":
                        beyond = r["wall"] - r["stages"]["plan"] - r["stages"]["load"] - r["stages"]["start"]
                        target = COMMAND_TARGET_S.get(n)
                        ok = (target is None or r["wall"] < target) and beyond <= r["stages"]["plan"]
                        if n == TARGET_N:
                            ok = ok and r["rss"] < COMMAND_TARGET_BYTES
                        ok_all &= ok
                        verdicts.append(
                            f"{'PASS' if ok else 'MISS'}: {n:,} {grouping}, warm: {r['wall']:.2f} s"
                            + (f" (target < {target:g} s)" if target else "")
                            + f", beyond planning {beyond:.2f} s against planning {r['stages']['plan']:.2f} s"
                            + f", peak RSS {_mb(r['rss'])}"
                            + (f" (target < {_mb(COMMAND_TARGET_BYTES)})" if n == TARGET_N else "")
                        )
            finally:
                shutil.rmtree(tmp, ignore_errors=True)
    print("\n".join(verdicts) + "\n", flush=True)
    return ok_all, "\n  ".join(verdicts)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--child", type=int, help=argparse.SUPPRESS)
    parser.add_argument("--trace", action="store_true", help=argparse.SUPPRESS)
    parser.add_argument("--planning-child", type=int, help=argparse.SUPPRESS)
    parser.add_argument(
        "--before",
        type=Path,
        help="part planning: another checkout's root (its wheelmaint timed beside this one's)",
    )
    parser.add_argument("--repeat", type=int, default=1, help="part planning: pairs per case")
    parser.add_argument("--profile", type=int, metavar="N", help="cProfile one plan_fleet on an N-wheelset fleet")
    parser.add_argument(
        "--part",
        choices=("all", "command", "scale", "cold", "planning"),
        default="all",
        help="run only part 0 (the whole command), part 1 (plan_fleet at scale), part 2 (cold README example) "
        "or 'planning' (plan_fleet alone, CPU, beside --before's)",
    )
    parser.add_argument(
        "--sizes",
        type=lambda t: [int(x) for x in t.split(",")],
        default=list(SIZES),
        help="part 0: sizes, e.g. 1000,10000",
    )
    parser.add_argument(
        "--grouping",
        choices=("both",) + GROUPINGS,
        default="both",
        help="part 0: which fleets (--profile: the fleet; both: structured)",
    )
    parser.add_argument("--warm-only", action="store_true", help="part 0: skip the cold runs")
    parser.add_argument(
        "--program",
        type=Path,
        default=WHEELMAINT,
        help="part 0: the wheelmaint executable to time (e.g. another checkout's)",
    )
    args = parser.parse_args()
    if args.child:
        return child(args.child, args.trace)
    groupings = GROUPINGS if args.grouping == "both" else (args.grouping,)
    if args.planning_child:
        return planning_child(args.planning_child, groupings[0])
    if args.part == "planning":
        return planning_part(args.sizes, groupings, args.before, args.repeat)
    if args.profile:
        return profile(args.profile, "structured" if args.grouping == "both" else args.grouping)
    start = time.perf_counter()
    verdicts = []
    if args.part in ("all", "command"):
        verdicts.append(command_part(args.sizes, groupings, cold=not args.warm_only, program=args.program)[1])
    if args.part in ("all", "scale"):
        verdicts.append(scale_part()[1])
    if args.part in ("all", "cold"):
        verdicts.append(cold_part()[1])
    print(f"\nsummary ({time.perf_counter() - start:.0f} s in all):\n  " + "\n  ".join(verdicts))


if __name__ == "__main__":
    main()

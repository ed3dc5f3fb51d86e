"""Smoke benchmark for CI: the whole ``wheelmaint plan`` at 10,000 wheelsets must stay within 3x its
recorded wall time.

Builds the structured 10,000-wheelset fleet of ``bench/plan.py`` (313 trainsets of 32 wheelsets, the
example fleet's settings, seeded) in a temporary folder, runs ``wheelmaint plan`` on the README
example once to warm the caches (not timed), then times one ``wheelmaint plan FLEET --out DIR`` process
end to end. Fails (exit 1) when the wall time exceeds ``FACTOR`` x the figure recorded in
``bench/smoke_plan.json``; a quadratic step (a per-trainset loop over the whole fleet, say) costs far
more than 3x at this size, while the run-to-run spread of a shared machine stays well inside it.

Run: ``.venv/bin/python bench/smoke_plan.py`` (about 10-30 s); ``--record`` rewrites the recorded figure
with this run's time (do that on a quiet machine, and commit it).
"""

from __future__ import annotations

import argparse
import datetime as dt
import json
import os
import shutil
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

import plan as bench_plan  # noqa: E402  (bench/plan.py: the fleet generator and the timed command)

RECORD = Path(__file__).resolve().with_suffix(".json")
N, GROUPING = 10_000, "structured"
FACTOR = 3.0


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--record", action="store_true", help="write this run's time as the recorded figure")
    args = parser.parse_args()
    tmp = Path(tempfile.mkdtemp(prefix="wheelmaint-smoke-"))
    try:
        env = bench_plan._command_env(tmp)
        fleet = bench_plan.write_fleet_file(N, GROUPING, tmp / "fleet")
        bench_plan.run_command(bench_plan.EXAMPLE, tmp / "warm-up", env)
        run = bench_plan.run_command(fleet, tmp / "report", env)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    wall = run["wall"]
    stages = ", ".join(f"{k} {v:.2f}" for k, v in run["stages"].items() if k != "write")
    print(f"wheelmaint plan, {N:,} wheelsets ({GROUPING}): {wall:.2f} s wall, peak RSS {run['rss'] / 2**20:,.0f} MB")
    print(f"  stages [s]: {stages}; load average {bench_plan._load()}")
    if args.record:
        RECORD.write_text(
            json.dumps(
                {
                    "wheelsets": N,
                    "grouping": GROUPING,
                    "wall_s": round(wall, 2),
                    "recorded": dt.date.today().isoformat(),
                    "cpus": os.cpu_count(),
                    "load_average": bench_plan._load(),
                },
                indent=2,
            )
            + "\n"
        )
        print(f"recorded {wall:.2f} s in {RECORD.name}")
        return 0
    recorded = json.loads(RECORD.read_text())["wall_s"]
    limit = FACTOR * recorded
    ok = wall <= limit
    verdict = "PASS" if ok else "FAIL"
    print(f"{verdict}: {wall:.2f} s against {FACTOR:g} x the recorded {recorded:.2f} s = {limit:.2f} s")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())

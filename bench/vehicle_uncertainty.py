"""Benchmark: what vehicle uncertainty (issue 26, item 4) costs a plan, side by side in one process.

Plans ``configs/fleet-example-csv.yaml`` (the example fleet) and ``configs/fleet-example-uncertain.yaml``
(the same fleet with ``vehicle_uncertainty: {lateral_damping_kNs_per_m: {sd_percent: 10}}``) one after
the other in this process (numba warm for both: the first plan is run once before the timing), and
prints:

* the wall time of each plan and their ratio;
* the time of the vehicle scenarios' curves alone (``with_vehicle_scenarios``: the linear-response
  solver's curves of the vehicle and of each node, at every level), per parameter set, and per
  uncertain parameter (two new sets each, plus the vehicle's own fast curves once per plan);
* the decomposition's fleet summary (the plan's note).

The wear runs the fast solver falls back to within 0.01 of an integer are cached on disk: with ``--cold``
the run uses an empty cache directory of its own (``WHEELMAINT_CACHE_DIR``), the cost a first plan of a
new parameter set pays; without it, what a rerun pays.

Run from the project root: ``.venv/bin/python bench/vehicle_uncertainty.py [--cold]`` (about 1 min warm;
several minutes cold on 2 cores).
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cold", action="store_true", help="use an empty growth cache (a first plan's cost)")
    args = parser.parse_args()
    if args.cold:
        os.environ["WHEELMAINT_CACHE_DIR"] = tempfile.mkdtemp(prefix="wheelmaint-cold-")
    from wheelmaint.fleet.loader import load_fleet
    from wheelmaint.planning import planner, vehicle_scenarios
    from wheelmaint.planning.planner import plan_fleet

    plain = load_fleet(ROOT / "configs" / "fleet-example-csv.yaml")
    uncertain = load_fleet(ROOT / "configs" / "fleet-example-uncertain.yaml")
    plan_fleet(plain, value=False)  # numba and the atlas warm for both timings
    spent: list[float] = []
    inner = vehicle_scenarios.with_vehicle_scenarios

    def timed(*a, **kw):
        start = time.perf_counter()
        out = inner(*a, **kw)
        spent.append(time.perf_counter() - start)
        return out

    planner.with_vehicle_scenarios = timed  # type: ignore[assignment]
    start = time.perf_counter()
    plan_fleet(plain, value=False)
    t_plain = time.perf_counter() - start
    start = time.perf_counter()
    result = plan_fleet(uncertain, value=False)
    t_uncertain = time.perf_counter() - start
    curves_s = spent[-1]
    k = len(uncertain.vehicle_uncertainty)
    new_sets = 2 * k + 1  # the vehicle's own fast curves, and two nodes per parameter
    print(f"cache: {'empty (cold)' if args.cold else 'as found (warm)'}; levels {list(uncertain.speed_levels_kmh)}")
    print(f"plan without vehicle_uncertainty: {t_plain:7.1f} s")
    print(f"plan with {k} uncertain parameter(s): {t_uncertain:7.1f} s  (ratio {t_uncertain / t_plain:.1f}x)")
    per_set = curves_s / new_sets
    print(f"  vehicle scenarios' curves: {curves_s:.1f} s for {new_sets} fast curve sets ({per_set:.1f} s per set;")
    print(f"  an uncertain parameter adds two sets: {2 * per_set:.1f} s)")
    for note in result.notes:
        if note.startswith("Vehicle uncertainty"):
            print("  " + note)
    sys.stdout.flush()


if __name__ == "__main__":
    main()

"""Turning policies compared out of sample: routine, rule and life-optimal, on futures drawn from the belief.

For each level of a fleet file the plan's own evaluation (``plan_fleet``) gives the growth curves, the
belief in f2 and the high-risk windows. Three policies decide, at each scheduled turning, the target of
a wheel from its diameter then:

- **routine**: the routine cut;
- **rule**: today's planner's turning rule, one wheel at a time (the largest target at or below the
  routine one whose next interval stays out of the high-risk windows, ``turning.best_targets``);
- **optimal**: the life-optimal programme (``planning/optimal.py``), solved on the evaluation's 41 f2
  scenarios, the lathe roughness and the wear-rate spread each on three Gauss-Hermite nodes;
- **guarded**: the plan's ``policy: optimal`` (``planning/policy.py``): the optimum's targets only
  where the predicted saving clears the guard, the routine cut elsewhere.

Each policy then runs whole wheel lives in futures it was not solved on: f2 drawn from the belief's
normal distribution (not its 41 nodes; the growth recomputed at each draw), each wheel's natural wear
rate scaled by a lognormal factor (sd 15 %), the lathe roughness after each turning lognormal around
0.5 um (sd 5 dB, the fit's prior). The polygon grows with the drawn f2's growth along the diameter; a
polygon reaching the hard limit forces a turning at once (a visit, the routine cut), which restarts the
interval. Reported per policy: the cost per km of a life [EUR per wheelset-km] and its parts, km per
life, mm turned off per 10,000 km, forced visits per life, km with a polygon above the exposure
amplitude per 10,000 km, and the largest polygon; the mean and the 5-95 % range over the futures.
This is a wheel-level comparison: bogie and car limits, lathe capacity and rosters are not simulated.

Run: ``.venv/bin/python bench/policies.py [FLEET.yaml ...] [--futures 400] [--seed 1]`` (about a minute
per fleet). Default: both example fleets.
"""

from __future__ import annotations

import sys
from pathlib import Path

# run as a script, this folder comes first on the path, and bench/html.py would shadow the standard
# library's html (which matplotlib and others import)
sys.path[:] = [p for p in sys.path if Path(p or ".").resolve() != Path(__file__).resolve().parent]

import argparse  # noqa: E402
import dataclasses  # noqa: E402
import math  # noqa: E402
from dataclasses import dataclass  # noqa: E402

import numpy as np  # noqa: E402

from wheelmaint.fleet.costs import Costs  # noqa: E402
from wheelmaint.fleet.diameter_growth import family_growth_scenarios  # noqa: E402
from wheelmaint.fleet.loader import load_fleet  # noqa: E402
from wheelmaint.planning.optimal import fixed_policy_life, routine_life, solve_life_policy  # noqa: E402
from wheelmaint.planning.pareto import pareto_front  # noqa: E402
from wheelmaint.planning.planner import plan_fleet  # noqa: E402
from wheelmaint.planning.policy import (  # noqa: E402
    ROUGHNESS_SD_DB,
    ROUGHNESS_UM,
    WEAR_RATE_SD,
    level_policy,
    life_problem,
    rule_target,
)
from wheelmaint.planning.turning import best_targets  # noqa: E402
from wheelmaint.plots import plot_pareto_front  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
FLEETS = [ROOT / "configs" / "fleet-example.yaml", ROOT / "configs" / "fleet-example-calibrated.yaml"]
STEPS_PER_INTERVAL = 200


@dataclass
class Life:
    cost_eur: float = 0.0
    km: float = 0.0
    cut_mm: float = 0.0
    forced: int = 0
    exposure_km: float = 0.0
    max_um: float = 0.0


def simulate_life(decide, grid, cumulative, *, new_mm, limit_mm, drop_per_km, interval_km, cut_mm, costs, rng):
    """One wheel's life in one future: ``cumulative`` (K, G) is the drawn f2's growth integral per family."""
    life, d = Life(), new_mm
    steps = np.arange(1, STEPS_PER_INTERVAL + 1) / STEPS_PER_INTERVAL
    hard, exposure = math.log(costs.polygon_hard_limit_um), math.log(costs.polygon_exposure_um)
    remaining_km = interval_km
    while True:
        km = remaining_km * steps
        diameters = d - drop_per_km * km
        gained = np.max([np.interp(d, grid, c) - np.interp(diameters, grid, c) for c in cumulative], axis=0)
        log_amplitude = math.log(_roughness(rng)) + gained
        at_hard = np.flatnonzero(log_amplitude >= hard)
        stop = at_hard[0] if at_hard.size else steps.size - 1
        run_km = km[stop]
        life.max_um = max(life.max_um, float(np.exp(log_amplitude[: stop + 1].max())))
        life.exposure_km += float(np.count_nonzero(log_amplitude[: stop + 1] > exposure)) * remaining_km / steps.size
        life.km += run_km
        worn = drop_per_km * run_km
        life.cost_eur += costs.diameter_eur_per_mm * worn
        d -= worn
        if at_hard.size and d - cut_mm - drop_per_km * interval_km >= limit_mm:
            # forced turning at once: a visit and the routine cut; the next interval starts from it
            life.forced += 1
            life.cut_mm += cut_mm
            life.cost_eur += costs.lathe_visit_eur + costs.wheelset_turning_eur + costs.diameter_eur_per_mm * cut_mm
            d -= cut_mm
            remaining_km = interval_km
            continue
        if at_hard.size:  # too near the limit for a forced turning: the wheel is replaced now
            target = math.nan
        else:
            target = decide(d)
        if not np.isfinite(target) or target - drop_per_km * interval_km < limit_mm - 1e-9:
            life.cost_eur += costs.replacement_eur + costs.diameter_eur_per_mm * (d - limit_mm)
            life.cost_eur += costs.polygon_eur_per_km * life.exposure_km
            return life
        life.cut_mm += d - target
        life.cost_eur += costs.wheelset_turning_eur + costs.diameter_eur_per_mm * (d - target)
        d, remaining_km = target, interval_km


def _roughness(rng) -> float:
    return ROUGHNESS_UM * 10.0 ** (rng.normal(0.0, ROUGHNESS_SD_DB) / 20.0)


def in_model(fleet, evaluation, costs: Costs) -> dict:
    """The three policies in the programme's own model, at the fleet's wear rate."""
    polygon, rules = life_problem(fleet, evaluation, costs)
    drop = rules.interval_drop_mm
    return {
        "routine": routine_life(polygon, rules, costs),
        "rule": fixed_policy_life(polygon, rules, costs, rule_target(fleet, evaluation, drop)),
        "optimal": solve_life_policy(polygon, rules, costs),
    }


def compare_level(fleet, evaluation, *, futures: int, seed: int, costs: Costs):
    turning = fleet.turning
    drop_per_km = 2.0 * fleet.radius_loss_mm_per_10k_km / 1e4
    cut = turning.cut_mm
    # the optimal policy knows the fleet's wear rate and its spread, not each wheel's own rate
    optimal = solve_life_policy(*life_problem(fleet, evaluation, costs), costs)
    # the plan's policy: the optimum where its predicted saving clears the guard, else the routine cut
    forbidden = level_policy(dataclasses.replace(fleet, policy="optimal", costs=costs), evaluation).forbidden_mm
    limit, interval_drop = fleet.limit_diameter_mm, drop_per_km * turning.interval_km

    def guarded(pre: float) -> float:
        own = float(best_targets(np.array([pre - cut]), forbidden)[0])
        return own if own - interval_drop >= limit else pre - cut

    rng = np.random.default_rng(seed)
    sd = float(np.sqrt(np.sum(evaluation.weights * np.array([s.f2_offset_hz for s in evaluation.scenarios]) ** 2)))
    draws = evaluation.nominal_hz + rng.normal(0.0, sd, futures)
    profile = fleet.profile_for(evaluation.speed_kmh)
    per_family = [
        family_growth_scenarios(evaluation.vehicle, fg.curves, evaluation.grid_mm, draws, profile=profile)[1]
        for fg in evaluation.nominal
    ]
    names = ("routine", "rule", "optimal", "guarded")
    results: dict[str, list] = {name: [] for name in names}
    for i in range(futures):
        cumulative = [c[i] for c in per_family]
        wear_factor = math.exp(rng.normal(0.0, WEAR_RATE_SD))
        decisions = {
            "routine": lambda pre: pre - cut,
            "rule": rule_target(fleet, evaluation, drop_per_km * wear_factor * turning.interval_km),
            "optimal": lambda pre: float(optimal.next_target_mm(np.array([pre]))[0]),
            "guarded": guarded,
        }
        s = int(rng.integers(0, 2**32))  # common random numbers: each policy meets the same lathe roughness
        for name in names:
            results[name].append(
                simulate_life(
                    decisions[name],
                    evaluation.grid_mm,
                    cumulative,
                    new_mm=fleet.new_diameter_mm,
                    limit_mm=fleet.limit_diameter_mm,
                    drop_per_km=drop_per_km * wear_factor,
                    interval_km=turning.interval_km,
                    cut_mm=cut,
                    costs=costs,
                    rng=np.random.default_rng(s),
                )  # fmt: skip
            )
    return results


def _row(name: str, lives: list[Life]) -> str:
    def stat(values, fmt):
        v = np.asarray(values, dtype=float)
        lo, hi = np.percentile(v, [5, 95])
        return f"{fmt.format(v.mean())} ({fmt.format(lo)}-{fmt.format(hi)})"

    rate = [lf.cost_eur / lf.km * 1e3 for lf in lives]
    return " | ".join(
        [
            name,
            stat(rate, "{:.3f}"),
            stat([lf.km / 1e3 for lf in lives], "{:,.0f}"),
            stat([lf.cut_mm / lf.km * 1e4 for lf in lives], "{:.2f}"),
            stat([lf.forced for lf in lives], "{:.2f}"),
            stat([lf.exposure_km / lf.km * 1e4 for lf in lives], "{:.0f}"),
            stat([lf.max_um for lf in lives], "{:.1f}"),
        ]
    )


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("fleets", nargs="*", type=Path, default=FLEETS)
    parser.add_argument("--futures", type=int, default=400)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--pareto", type=Path, help="also write the Pareto figure (PNG) of the first fleet's levels")
    parser.add_argument("--model-only", action="store_true", help="skip the out-of-sample simulation")
    args = parser.parse_args(argv)
    fronts: list = []
    header = (
        "| policy | EUR per 1,000 wheelset-km | km per life [1,000 km] | mm cut per 10,000 km | forced visits per "
        "life | km above 10 um per 10,000 km | largest polygon [um] |"
    )
    for path in args.fleets:
        fleet = load_fleet(path)
        costs = fleet.costs  # the fleet file's prices (costs:), the defaults of Costs where it states none
        plan = plan_fleet(fleet, value=False)
        for level, evaluation in plan.evaluations.items():
            model = in_model(fleet, evaluation, costs)
            if args.pareto is not None and path == args.fleets[0]:
                fronts.append(pareto_front(fleet, evaluation))  # the plan's own front (planning/pareto.py)
            print(f"\n### {path.name}, {level:g} km/h")
            print("In the programme's own model (the fleet's wear rate):")
            print("| policy | EUR per 1,000 wheelset-km | km per life [1,000 km] | km above 10 um per 10,000 km |")
            print("| --- | ---: | ---: | ---: |")
            for name, lp in model.items():
                print(f"| {name} | {lp.rate_eur_per_km * 1e3:.4f} | {lp.km[0] / 1e3:,.0f} | "
                      f"{lp.exposure_km[0] / lp.km[0] * 1e4:.1f} |")  # fmt: skip
            if args.model_only:
                continue
            results = compare_level(fleet, evaluation, futures=args.futures, seed=args.seed, costs=costs)
            print(f"\nOut of sample ({args.futures} futures; mean and 5-95 %):")
            print(header)
            print("| --- | ---: | ---: | ---: | ---: | ---: | ---: |")
            for name, lives in results.items():
                print("| " + _row(name, lives) + " |")
            # the fleet's cost per km is a ratio of sums (renewal reward), not the mean of each life's ratio
            mean = {n: sum(lf.cost_eur for lf in lv) / sum(lf.km for lf in lv) for n, lv in results.items()}
            for name in ("optimal", "guarded"):
                rates = np.array([lf.cost_eur / lf.km for lf in results[name]])
                paired = rates - np.array([lf.cost_eur / lf.km for lf in results["rule"]])
                se = paired.std() / len(paired) ** 0.5
                verdict = "PASS" if mean[name] <= mean["rule"] + 1e-12 else "MISS"
                print(
                    f"{name} against rule: {(mean[name] / mean['rule'] - 1) * 100:+.1f} % expected cost per km "
                    f"(paired difference per life {paired.mean() * 1e3:+.4f} +- {se * 1e3:.4f} "
                    f"EUR per 1,000 km, {name} better in "
                    f"{np.mean(paired < 0) * 100:.0f} % of futures): {verdict} (target: not worse)"
                )
    if fronts:
        plot_pareto_front(fronts, args.pareto)
        print(f"\nPareto figure: {args.pareto}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

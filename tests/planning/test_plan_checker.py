"""An independent checker of a written plan: it rebuilds every wheelset's diameter path from plan.csv
alone (the diameter now, the natural wear of the diameter and the events the columns state) and checks
what a depot may never break, then that turnings.csv lists the same events.

It does not import the planner: it reads the CSVs as a depot's script would, with the depot's rules
(the worn-out limit, the routine cut, the bogie and car limits) given as numbers. Tolerances: the CSVs
round diameters to 0.01 mm and km to 1 km, so a rebuilt diameter may differ from a stated one by
0.005 mm per rounded figure plus 1 km of wear; 0.012 mm covers both, with 0.025 mm for a difference
of two rounded diameters (a bogie or car spread).

It runs on both example fleets (the shipped atlas) and on generated fleets unlike them (the synthetic
atlas): single-car trainsets, bogies of one or two wheelsets only, wheels near the limit, no structure
columns, many trainsets sharing a small lathe.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

ROOT = Path(__file__).resolve().parents[2]
_MM = 0.012  # one rounded diameter and 1 km of wear [mm]
_SPREAD_MM = 0.025  # the difference of two rounded diameters [mm]
_KINDS = ("replace", "unscheduled turning", "scheduled turning")
_EVENT = re.compile(
    r"(\d+) km (?:(replace) at ([\d.]+) mm|(unscheduled turning|scheduled turning) ([\d.]+)>([\d.]+) mm)"
)


@dataclass(frozen=True)
class Rules:
    """The depot's rules the checker holds a plan to [mm]."""

    limit_mm: float
    cut_mm: float
    bogie_mm: float
    car_mm: float


def _read(path: Path) -> pd.DataFrame:
    text = ["wheelset_id", "trainset", "car", "bogie", "path", "kind"]
    head = pd.read_csv(path, nrows=0).columns
    return pd.read_csv(path, dtype={c: str for c in text if c in head}, keep_default_na=False, na_values=[""])


def _events_of(row) -> list[tuple[float, str, float, float]]:
    """(km, kind, from_mm, to_mm) of one plan.csv row: its ``path`` text where it has one, else the
    columns of its first unscheduled turning, next scheduled turning and replacement."""
    text = row["path"] if isinstance(row["path"], str) else ""
    if text:
        out = []
        for part in text.split("; "):
            m = _EVENT.fullmatch(part)
            assert m, f"{row['wheelset_id']}: path event {part!r} does not parse"
            if m.group(2):
                out.append((float(m.group(1)), "replace", float(m.group(3)), np.nan))
            else:
                out.append((float(m.group(1)), m.group(4), float(m.group(5)), float(m.group(6))))
        return out
    out = []
    if pd.notna(row["unscheduled_to_km"]):
        out.append(
            (
                row["unscheduled_to_km"],
                "unscheduled turning",
                row["diameter_at_unscheduled_mm"],
                row["unscheduled_turn_to_diameter_mm"],
            )
        )
    if pd.notna(row["turn_to_diameter_mm"]):
        out.append(
            (
                row["next_turning_km"],
                "scheduled turning",
                row["diameter_at_next_turning_mm"],
                row["turn_to_diameter_mm"],
            )
        )
    if pd.notna(row["replace_km"]):
        out.append((row["replace_km"], "replace", np.nan, np.nan))
    return sorted(out, key=lambda e: (e[0], _KINDS.index(e[1])))


def check_plan(out: Path, rules: Rules) -> list[str]:
    """Every problem of the plan in ``out`` (empty: none), from plan.csv alone, then turnings.csv."""
    plan = _read(out / "plan.csv")
    problems: list[str] = []
    rebuilt: list[tuple] = []
    # per trainset: km -> {wheel: diameter after the events at km, NaN once replaced}, and who was turned
    states: dict[str, list[tuple[str, str, str, float, float, list]]] = {}
    for row in plan.to_dict("records"):
        name = row["wheelset_id"]
        rate = row["diameter_wear_mm_per_10k_km"] / 1e4
        horizon = row["horizon_km"]
        d, at = float(row["diameter_mm"]), 0.0
        replaced = False
        events = _events_of(row)
        for km, kind, from_mm, to_mm in events:
            if replaced:
                problems.append(f"{name}: {kind} at {km:,.0f} km after its replacement")
                break
            expected = d - (km - at) * rate
            if np.isfinite(from_mm) and abs(expected - from_mm) > _MM:
                problems.append(f"{name}: {kind} at {km:,.0f} km from {from_mm} mm; the path is at {expected:.3f}")
            if km > 0 and expected < rules.limit_mm - _MM:
                problems.append(f"{name}: at {expected:.3f} mm, below the limit, at {km:,.0f} km before its {kind}")
            if kind == "replace":
                replaced = True
                rebuilt.append((name, kind, round(km), round(expected, 2), np.nan))
                continue
            if to_mm < rules.limit_mm - _MM:
                problems.append(f"{name}: turned to {to_mm} mm, below the limit")
            if expected - to_mm < rules.cut_mm - _MM:
                problems.append(f"{name}: cut {expected - to_mm:.3f} mm at {km:,.0f} km, less than the routine")
            rebuilt.append((name, kind, round(km), round(expected, 2), round(to_mm, 2)))
            d, at = to_mm, km
        if not replaced:
            end = d - (horizon - at) * rate
            if end < rules.limit_mm - _MM:
                problems.append(f"{name}: at {end:.3f} mm, below the limit, by the end of the horizon, not replaced")
            if pd.notna(row["diameter_at_horizon_mm"]) and abs(end - row["diameter_at_horizon_mm"]) > _MM:
                problems.append(f"{name}: ends at {row['diameter_at_horizon_mm']} mm; the path ends at {end:.3f}")
        states.setdefault(row["trainset"], []).append(
            (name, str(row["car"]), str(row["bogie"]), float(row["diameter_mm"]), rate, events)
        )
    for trainset, wheels in states.items():
        problems += _group_problems(trainset, wheels, rules)
    turnings = _read(out / "turnings.csv")
    listed = sorted(
        (r["wheelset_id"], r["kind"], round(r["at_km"]), round(r["from_diameter_mm"], 2), r["to_diameter_mm"])
        for r in turnings.to_dict("records")
    )
    mine = sorted(rebuilt, key=lambda e: e[:4])
    if len(listed) != len(mine):
        problems.append(f"turnings.csv lists {len(listed)} events; plan.csv states {len(mine)}")
    for a, b in zip(listed, mine, strict=False):
        same = a[:3] == b[:3] and abs(a[3] - b[3]) <= _MM and (np.isnan(b[4]) == pd.isna(a[4]))
        if same and not np.isnan(b[4]):
            same = abs(a[4] - b[4]) <= _MM
        if not same:
            problems.append(f"turnings.csv {a} against plan.csv {b}")
            break
    return problems


def _group_problems(trainset: str, wheels: list, rules: Rules) -> list[str]:
    """After every event km of a trainset, the wheels in service of each bogie and car that holds a
    wheel turned then are within the limits."""
    kms = sorted({e[0] for w in wheels for e in w[5] if e[1] != "replace"})
    problems = []
    for km in kms:
        now, turned, out = [], [], []
        for *_, d0, rate, events in wheels:
            d, at, gone, hit = d0, 0.0, False, False
            for e_km, kind, _, to_mm in events:
                if e_km > km:
                    break
                if kind == "replace":
                    gone = True
                    break
                d, at, hit = to_mm, e_km, hit or e_km == km
            now.append(d - (km - at) * rate)
            turned.append(hit)
            out.append(gone)
        frame = pd.DataFrame(
            {"car": [w[1] for w in wheels], "bogie": [w[2] for w in wheels], "d": now, "hit": turned, "out": out}
        )
        live = frame[~frame["out"]]
        for column, limit in (("bogie", rules.bogie_mm), ("car", rules.car_mm)):
            g = live.groupby(column)
            spread = g["d"].max() - g["d"].min()
            touched = g["hit"].any()
            wide = spread[touched & (spread > limit + _SPREAD_MM)]
            for label, width in wide.items():
                problems.append(f"{trainset} {column} {label}: {width:.3f} mm apart after {km:,.0f} km (limit {limit})")
    return problems


def _plan_into(fleet_path: Path, out: Path, outputs=("csv",)):
    from wheelmaint.fleet.loader import load_fleet
    from wheelmaint.planning.planner import plan_fleet
    from wheelmaint.report.writer import write_plan

    fleet = load_fleet(fleet_path)
    result = plan_fleet(fleet, value=False)
    write_plan(result, out, outputs=outputs)
    t = fleet.turning
    return result, Rules(fleet.limit_diameter_mm, t.cut_mm, t.bogie_difference_mm, t.car_difference_mm)


@pytest.mark.slow
@pytest.mark.parametrize("name", ["fleet-example.yaml", "fleet-example-csv.yaml"])
def test_the_checker_passes_both_example_fleets(name, tmp_path):
    result, rules = _plan_into(ROOT / "configs" / name, tmp_path / "plan")
    assert check_plan(tmp_path / "plan", rules) == []
    assert len(result.turnings) > 0  # the examples do turn wheels within the horizon


def test_the_checker_finds_a_broken_history(tmp_path):
    """The checker can fail: a plan.csv whose scheduled turning starts from a diameter its path never
    reaches, or whose turning leaves a bogie 5 mm apart, is caught."""
    rows = pd.DataFrame(
        {
            "wheelset_id": ["A-1", "A-2"],
            "trainset": ["A", "A"],
            "car": ["A/1", "A/1"],
            "bogie": ["A/1/1", "A/1/1"],
            "diameter_mm": [919.5, 919.5],
            "diameter_wear_mm_per_10k_km": [0.1, 0.1],
            "horizon_km": [100_000.0, 100_000.0],
            "path": ["", ""],
            "unscheduled_to_km": [12_750.0, np.nan],
            "diameter_at_unscheduled_mm": [919.37, np.nan],
            "unscheduled_turn_to_diameter_mm": [914.47, np.nan],
            "turn_to_diameter_mm": [912.75, np.nan],
            "next_turning_km": [50_000.0, 50_000.0],
            "diameter_at_next_turning_mm": [915.75, np.nan],  # as if the unscheduled turning had not happened
            "replace_km": [np.nan, np.nan],
            "diameter_at_horizon_mm": [912.25, 918.5],
        }
    )
    rows.to_csv(tmp_path / "plan.csv", index=False)
    pd.DataFrame(columns=["wheelset_id", "kind", "at_km", "from_diameter_mm", "to_diameter_mm"]).to_csv(
        tmp_path / "turnings.csv", index=False
    )
    problems = check_plan(tmp_path, Rules(830.0, 3.0, 2.0, 4.0))
    assert any("scheduled turning at 50,000 km from 915.75" in p for p in problems)
    assert any("bogie A/1/1" in p for p in problems)
    assert any("turnings.csv lists 0 events" in p for p in problems)


@st.composite
def odd_fleets(draw):
    """A fleet unlike the examples, as (fleet file text, wheelset CSV text)."""
    layout = draw(st.sampled_from(["single-car", "two-wheelset bogies", "no structure", "many small trainsets"]))
    trainsets = draw(st.integers(1, 3)) if layout != "many small trainsets" else draw(st.integers(6, 14))
    near_limit = draw(st.booleans())
    capacity = draw(st.sampled_from([1, 2, 16]))
    horizon = draw(st.sampled_from([100_000, 450_000]))
    seed = draw(st.integers(0, 2**16))
    rng = np.random.default_rng(seed)
    rows = []
    for t in range(trainsets):
        level = rng.uniform(830.2, 834.0) if near_limit else rng.uniform(831.0, 919.0)
        km = int(rng.uniform(0, 199_000))
        cars = 1 if layout in ("single-car", "many small trainsets") else int(rng.integers(1, 4))
        per_car = 2 if layout == "many small trainsets" else 4
        for c in range(cars):
            for axle in range(per_car):
                d = min(level + rng.uniform(-1.5, 1.5), 919.9)
                bogie = f"{c}-{axle // 2}" if layout != "single-car" or axle < 2 else f"{c}-{axle}"
                rows.append((f"T{t:02d}-{c}-{axle}", d, km, f"T{t:02d}", str(c), bogie))
    frame = pd.DataFrame(rows, columns=["id", "diameter_mm", "km_since_reprofile", "trainset", "car", "bogie"])
    frame["speed_kmh"] = 300
    if layout == "no structure":
        frame = frame.drop(columns=["trainset", "car", "bogie"])
    elif draw(st.booleans()):
        frame = frame.drop(columns=["bogie"])  # bogies unknown: each wheelset its own
    fleet = (
        "vehicle: crh3\natlas: ATLAS\nspeed_levels_kmh: [300, 250]\nspeed_variation_kmh: 1.0\n"
        "wheel: {new_diameter_mm: 920, limit_diameter_mm: 830}\n"
        "wear: {radius_loss_mm_per_10k_km: 0.05, km_per_day: 2500, start_date: 2026-12-01}\n"
        f"turning: {{interval_km: 200000, cut_mm: 3.0, lathe_wheelsets_per_visit: {capacity}}}\n"
        f"planning: {{horizon_km: {horizon}}}\n"
        "wheelsets_csv: wheelsets.csv\n"
    )
    return fleet, frame.to_csv(index=False)


@pytest.mark.slow
@pytest.mark.parametrize("policy", ["rule", "optimal", "routine"])  # issue 25: every policy keeps the invariants
@settings(
    max_examples=5,  # per policy: 15 plans in all (10 before the policies, each plan 10-60 s on 2 loaded cores)
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture],
)
@given(case=odd_fleets())
def test_the_checker_passes_generated_fleets_unlike_the_examples(synthetic_atlas, tmp_path_factory, case, policy):
    fleet_text, csv_text = case
    folder = tmp_path_factory.mktemp("odd-fleet")
    (folder / "wheelsets.csv").write_text(csv_text)
    (folder / "fleet.yaml").write_text(fleet_text.replace("ATLAS", str(synthetic_atlas.path)) + f"policy: {policy}\n")
    _, rules = _plan_into(folder / "fleet.yaml", folder / "plan")
    assert check_plan(folder / "plan", rules) == []

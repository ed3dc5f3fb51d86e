"""Any fleet that loads must plan: generated fleet files through load -> plan -> write, and the CLI's
exit-code contract.

Every generated fleet either fails at load with an InputError, or plans with every output column
finite or empty by rule (never NaN by accident) and every reason non-empty. Growth comes from a
synthetic atlas (analytic curves over the real kinematics and Hopf band, conftest.synthetic_atlas),
so each plan takes about a second.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from wheelmaint.errors import InputError
from wheelmaint.fleet.loader import load_fleet
from wheelmaint.planning.planner import ACTIONS, plan_fleet
from wheelmaint.report.writer import write_plan

EXAMPLES = int(
    __import__("os").environ.get("WHEELMAINT_PIPELINE_EXAMPLES", 40)
)  # the closing note quotes this count and the test's time


@st.composite
def fleet_texts(draw):
    levels = draw(st.lists(st.sampled_from([20, 60, 100, 150, 200, 250, 300, 350, 400, 450]), min_size=1, max_size=3,
                           unique=True))  # fmt: skip
    new = draw(st.sampled_from([920.0, 917.0, 900.0, 1000.0, 1500.0]))
    limit = draw(st.sampled_from([830.0, 914.0, 899.0, 300.0, new - 0.5, new - 200.0]))
    lines = ["vehicle: crh3", "atlas: ATLAS", f"speed_levels_kmh: [{', '.join(map(str, levels))}]"]
    if draw(st.booleans()):
        lines.append(f"speed_variation_kmh: {draw(st.sampled_from([0, 0.5, 1, 3]))}")
    lines.append(f"wheel: {{new_diameter_mm: {new}, limit_diameter_mm: {limit}}}")
    wear = [f"radius_loss_mm_per_10k_km: {draw(st.sampled_from([0.001, 0.05, 1.0]))}"]
    if draw(st.booleans()):
        wear += ["km_per_day: 2500", "start_date: 2026-12-01"]
    wear.append(f"law: {draw(st.sampled_from(['paper', 'energy']))}")
    lines.append("wear: {" + ", ".join(wear) + "}")
    if draw(st.booleans()):
        lines.append(f"turning: {{interval_km: {draw(st.sampled_from([5000, 200000, 2000000]))}, "
                     f"cut_mm: {draw(st.sampled_from([0.1, 3.0, 30.0]))}, "
                     f"bogie_difference_mm: {draw(st.sampled_from([0, 2, 50]))}}}")  # fmt: skip
    structured = draw(st.booleans())
    if structured:
        lines.append("structure: {id_pattern: '(?P<trainset>T[0-9])-(?P<car>[0-9])-(?P<axle>[0-9])'}")
    if draw(st.booleans()):
        lines.append(f"risk: {{high_probability: {draw(st.sampled_from([0.01, 0.2, 1.0]))}}}")
    if draw(st.booleans()):
        lines.append(f"planning: {{horizon_km: {draw(st.sampled_from([1000, 100000, 5000000]))}}}")
    if draw(st.booleans()):
        f2 = draw(st.sampled_from([470.0, 586.2, 700.0]))
        lines.append(f"fixed_frequency_hz: {{value: {f2}, sd_hz: {draw(st.sampled_from([0, 0.5, 6]))}}}")
    n = draw(st.integers(1, 9))
    lines.append("wheelsets:")
    # at most one wheelset far outside the life per fleet: a 300 mm wheel in a 920 mm fleet makes the
    # evaluation grid span 600 mm (slow, and one is enough to test it); 1500 mm is above new: refused
    outlier = draw(st.sampled_from([None, None, None, 300.0, 1500.0, new + 2.0]))
    for i in range(n):
        choices = [limit, limit + 0.01, new, 0.5 * (new + limit), 905.0, limit - 3.0]
        d = outlier if (i == 0 and outlier is not None) else draw(st.sampled_from(choices))
        ident = f"T{i % 3}-{i // 3}-{i % 4 + 1}" if structured else f"W{i}"
        km = draw(st.sampled_from([0, 1, 150000, 5000000]))
        lines.append(f"  - {{id: {ident}, diameter_mm: {d}, speed_kmh: {draw(st.sampled_from(levels))}, "
                     f"km_since_reprofile: {km}}}")  # fmt: skip
    return "\n".join(lines) + "\n"


def _no_scheduled_turning(p):
    """No scheduled turning within the horizon: it lies beyond it, or the wheel is replaced by then."""
    return (p["next_turning_km"] >= p["horizon_km"]) | p["replace_km"].notna()


def _not(action):
    return lambda p: p["recommended_action"] != action


MAY_BE_EMPTY = {
    "recommended_speed_kmh": lambda p: p["recommended_action"] == "replace",
    "turn_to_diameter_mm": _no_scheduled_turning,
    "cut_mm": _no_scheduled_turning,
    "diameter_at_next_turning_mm": lambda p: p["replace_km"] < p["next_turning_km"],
    "p_high": lambda p: p["diameter_mm"] <= p["_limit"],
    "current_growth_efolds_per_mm": lambda p: p["worst_family"] == 0,
    "visit": _not("unscheduled turning"),
    "unscheduled_from_km": _not("unscheduled turning"),
    "unscheduled_to_km": _not("unscheduled turning"),
    "diameter_at_unscheduled_mm": _not("unscheduled turning"),
    "unscheduled_turn_to_diameter_mm": _not("unscheduled turning"),
    "unscheduled_cut_mm": _not("unscheduled turning"),
    # a wheel turned as a bogie or car mate has no due km of its own
    "unscheduled_due_km": lambda p: p["unscheduled_trigger"].isin(["", "bogie mate", "car mate"]),
    "peak_p_high_before_turning": lambda p: p["unscheduled_trigger"] != "window",
    "replace_from_km": lambda p: p["replace_km"].isna() & (p["recommended_action"] != "replace"),
    "replace_km": _not("replace"),
    "diameter_at_horizon_mm": lambda p: p["replace_km"].notna(),
    "next_window_order": lambda p: p["next_window_to_mm"].isna(),
    "next_window_family": lambda p: p["next_window_to_mm"].isna(),
    "next_window_from_mm": lambda p: p["next_window_to_mm"].isna(),
    "next_window_to_mm": lambda p: p["next_window_to_mm"].isna(),
    "km_to_next_window": lambda p: p["next_window_to_mm"].isna(),
}


def _check_plan(result) -> None:
    fleet = result.fleet
    plan = result.plan.assign(
        _limit=fleet.limit_diameter_mm,
        _cut=fleet.turning.cut_mm,
        _drop_per_km=2.0 * fleet.radius_loss_mm_per_10k_km / 1e4,
    )
    kinds = plan["recommended_action"].map(lambda a: "turn at next scheduled turning" if a.startswith("turn at") else a)
    assert set(kinds) <= set(ACTIONS)
    assert (plan["reason"].str.len() > 10).all()
    for column in plan.columns:
        values = plan[column]
        if column.startswith("_") or not pd.api.types.is_numeric_dtype(values) or values.dtype == bool:
            continue
        empty = ~np.isfinite(values.to_numpy(dtype=float))
        if column in MAY_BE_EMPTY:
            allowed = np.asarray(MAY_BE_EMPTY[column](plan), dtype=bool)
            assert not (empty & ~allowed).any(), (column, plan.loc[empty & ~allowed, ["wheelset_id", "diameter_mm"]])
        else:
            assert not empty.any(), column
    trainsets = result.trainsets
    assert np.isfinite(plan["action_km"].to_numpy(dtype=float)).all()  # never infinite, never missing
    for table in (result.risk, trainsets.drop(columns=["next_turning_km"]), result.value):
        numeric = table.select_dtypes("number")
        skip = [c for c in numeric if c.startswith(("growth_", "p_high", "efolds_over"))]
        assert np.isfinite(numeric.drop(columns=skip).to_numpy(dtype=float)).all()
    for column in ("window_from_mm", "window_to_mm", "window_width_mm", "km_to_wear_through"):
        assert np.isfinite(result.windows[column].to_numpy(dtype=float)).all()


@settings(max_examples=EXAMPLES, deadline=None, suppress_health_check=[HealthCheck.too_slow,
          HealthCheck.function_scoped_fixture])  # fmt: skip
@pytest.mark.slow
@given(text=fleet_texts())
def test_any_fleet_that_loads_plans_and_writes(text, synthetic_atlas, tmp_path_factory):
    folder = tmp_path_factory.mktemp("pipeline")
    path = folder / "fleet.yaml"
    path.write_text(text.replace("ATLAS", str(synthetic_atlas.path)))
    try:
        fleet = load_fleet(path)
    except InputError as exc:
        assert "\n" not in str(exc) and str(path) in str(exc)
        return
    result = plan_fleet(fleet)
    _check_plan(result)
    written = write_plan(result, folder / "report", figure=len(fleet.wheelsets) % 3 == 0)
    assert {p.name for p in written} >= {"plan.csv", "risk.csv", "windows.csv", "trainsets.csv", "manifest.json"}


@pytest.mark.slow
def test_a_life_with_no_integer_order_plans(synthetic_atlas, tmp_path):
    """920 -> 917 mm at 300 km/h holds no integer order: the windows table is empty, the plan still runs."""
    path = tmp_path / "narrow.yaml"
    path.write_text(f"vehicle: crh3\natlas: {synthetic_atlas.path}\nspeed_levels_kmh: [300]\n"
                    "fixed_frequency_hz: {value: 586.2, sd_hz: 0}\n"
                    "wheel: {new_diameter_mm: 920, limit_diameter_mm: 917}\nwear: {radius_loss_mm_per_10k_km: 0.05}\n"
                    "wheelsets:\n  - {id: A, diameter_mm: 918.5, speed_kmh: 300, km_since_reprofile: 0}\n")  # fmt: skip
    result = plan_fleet(load_fleet(path))
    _check_plan(result)
    assert math.isfinite(result.plan["efolds_over_horizon"].iloc[0])
    write_plan(result, tmp_path / "report")


@pytest.mark.parametrize(
    "text, fragment",
    [
        ("fixed_frequency_hz: 5000\n", "not plausible"),
        ("wheelsets_csv: /dev/zero\n", "not a regular file"),
        ("speed_levels_kmh: [300]\nspeed_levels_kmh: [250]\n", "given twice"),
    ],
)
def test_physically_meaningless_or_unsafe_input_is_refused_at_load(tmp_path, text, fragment):
    base = (
        "vehicle: crh3\nspeed_levels_kmh: [300]\nwheel: {new_diameter_mm: 920, limit_diameter_mm: 830}\n"
        "wear: {radius_loss_mm_per_10k_km: 0.05}\n"
        "wheelsets:\n  - {id: A, diameter_mm: 900, speed_kmh: 300, km_since_reprofile: 0}\n"
    )
    if text.startswith("speed_levels_kmh"):
        body = base.replace("speed_levels_kmh: [300]\n", text)
    elif text.startswith("wheelsets_csv"):
        body = base.split("wheelsets:")[0] + text
    else:
        body = text + base
    path = tmp_path / "fleet.yaml"
    path.write_text(body)
    with pytest.raises(InputError, match=fragment):
        load_fleet(path)

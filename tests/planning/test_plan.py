"""Fleet planning: per-trainset levels, turning decisions around the cycle, risk = windows, the value."""

from __future__ import annotations

import dataclasses
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from wheelmaint.fleet.loader import load_fleet
from wheelmaint.planning.planner import ACTIONS, Action, FleetPlan, plan_fleet
from wheelmaint.report.writer import write_plan

ROOT = Path(__file__).resolve().parents[2]
EXAMPLE = ROOT / "configs" / "fleet-example.yaml"


def _known_f2(tmp_path_factory, sd: float = 0.0) -> Path:
    """The example fleet with f2 known (measured 586.2 Hz, sd ``sd``): sharp windows to plan around."""
    text = EXAMPLE.read_text().replace(
        "vehicle: crh3 ", f"fixed_frequency_hz: {{value: 586.2, sd_hz: {sd}}}\nvehicle: crh3 "
    )
    path = tmp_path_factory.mktemp("fleet") / "fleet.yaml"
    path.write_text(text.replace("../data/", str(ROOT / "data") + "/"))
    return path


@pytest.fixture(scope="module")
def example(tmp_path_factory):
    return plan_fleet(load_fleet(_known_f2(tmp_path_factory)))


@pytest.fixture(scope="module")
def uncertain():
    return plan_fleet(load_fleet(EXAMPLE), value=False)


@pytest.fixture(scope="module")
def calibrated():
    """The example fleet with f2 fitted to its roundness campaign: unscheduled turnings and high risks occur."""
    return plan_fleet(load_fleet(ROOT / "configs" / "fleet-example-calibrated.yaml"), value=False)


def test_every_action_is_one_of_the_five(example):
    kinds = {
        a if not a.startswith("turn at next scheduled turning") else "turn at next scheduled turning"
        for a in example.plan["recommended_action"]
    }
    assert kinds <= set(ACTIONS)
    assert sum(example.action_counts().values()) == len(example.plan) == 192
    assert example.plan["reason"].str.len().min() > 40


def test_a_plan_is_frozen_and_built_by_keyword(calibrated):
    with pytest.raises(dataclasses.FrozenInstanceError):
        calibrated.notes = ()  # type: ignore[misc]
    assert isinstance(calibrated.notes, tuple)
    with pytest.raises(TypeError):
        FleetPlan(calibrated.fleet, calibrated.risk)  # type: ignore[misc]
    changed = dataclasses.replace(calibrated, notes=("one note",))
    assert changed.notes == ("one note",) and calibrated.notes != changed.notes
    assert changed.plan is calibrated.plan


def test_the_plan_keeps_each_action_as_an_enum_matching_its_text(calibrated):
    actions = calibrated.actions
    assert list(actions.index) == list(calibrated.plan.index)
    assert all(isinstance(a, Action) for a in actions)
    texts = calibrated.plan["recommended_action"]
    assert all(t == a.text(d) for t, a, d in zip(texts, actions, calibrated.plan["turn_to_diameter_mm"], strict=True))
    counts = calibrated.action_counts()
    assert counts[Action.UNSCHEDULED] == int((texts == "unscheduled turning").sum()) > 0
    assert sum(counts.values()) == len(texts)


def test_a_trainset_is_never_split(example):
    live = example.plan[example.plan["recommended_action"] != "replace"]
    assert (live.groupby("trainset")["recommended_speed_kmh"].nunique() == 1).all()
    replaced = example.plan[example.plan["recommended_action"] == "replace"]
    assert replaced["recommended_speed_kmh"].isna().all()  # a replaced wheelset carries no speed
    assert set(example.trainsets["trainset"]) == set(example.plan["trainset"])
    assert example.trainsets["reason"].str.len().min() > 30


def test_the_diameter_difference_limits_are_never_violated(example):
    fleet = example.fleet
    turned = example.plan[example.plan["turn_to_diameter_mm"].notna()]
    for column, limit in (("bogie", fleet.turning.bogie_difference_mm), ("car", fleet.turning.car_difference_mm)):
        spread = turned.groupby(column)["turn_to_diameter_mm"].agg(lambda s: s.max() - s.min())
        assert (spread <= limit + 1e-6).all(), spread.max()


def _forbidden_hit(example, row) -> bool:
    """Whether the interval after the scheduled turning runs into a high-risk window of the row's level."""
    evaluation = example.evaluations[row["recommended_speed_kmh"]]
    drop = example.fleet.turning.interval_km * 2 * example.fleet.radius_loss_mm_per_10k_km / 1e4
    top, bottom = row["turn_to_diameter_mm"], row["turn_to_diameter_mm"] - drop
    return any(lo < top and hi > bottom for lo, hi in evaluation.high_intervals())


def test_the_target_avoids_the_next_window_when_a_cut_within_the_limits_can(example):
    plan = example.plan.dropna(subset=["turn_to_diameter_mm"])
    for _, row in plan.iterrows():
        if _forbidden_hit(example, row):
            assert "no target above the limit" in row["reason"], row["wheelset_id"]
    assert (plan["cut_mm"] >= example.fleet.turning.cut_mm - 1e-9).all()
    deeper = plan[plan["recommended_action"].str.startswith("turn at next scheduled turning")]
    assert (deeper["extra_cut_mm"] > 0).all()
    # with f2 known, moving CR3-002 and CR3-004 to 250 km/h costs no deeper turning, where keeping 300 km/h
    # needs deeper turnings: the level choice weighs mm, so no deeper turning is left (issue 21). Since issue
    # 26, round 7 (family 1's figures next to the integer twice the round-6 atlas's, so its windows wider) one
    # wheelset of CR3-002 (908.1 mm) is high at 250 km/h and is turned unscheduled by the routine cut
    moved = example.trainsets[example.trainsets["recommended_speed_kmh"] != example.trainsets["current_speed_kmh"]]
    assert (moved["deeper_turnings"] == 0).all()
    assert set(moved["extra_cut_mm"]) <= {0.0, example.fleet.turning.cut_mm}


@pytest.mark.parametrize("which", ["example", "calibrated"])
def test_an_unscheduled_turning_comes_only_before_a_window(request, which):
    result = request.getfixturevalue(which)
    plan = result.plan
    reached = 0
    for _, row in plan.iterrows():
        evaluation = result.evaluations.get(row["recommended_speed_kmh"])
        if evaluation is None or row["recommended_action"] == "replace":
            continue
        d = row["diameter_mm"]
        reached_before_turning = any(
            lo < d and hi > row["diameter_at_next_turning_mm"] for lo, hi in evaluation.high_intervals()
        )
        assert (row["recommended_action"] == "unscheduled turning") == reached_before_turning, row["wheelset_id"]
        if reached_before_turning:
            reached += 1
            assert 0 <= row["unscheduled_from_km"] <= row["unscheduled_to_km"] < row["next_turning_km"]
    if which == "calibrated":
        assert reached > 0  # the case under test occurs


def test_replace_comes_when_the_next_cut_would_cross_the_limit(example):
    fleet = example.fleet
    plan = example.plan
    crosses = (plan["diameter_mm"] <= fleet.limit_diameter_mm) | (
        plan["diameter_mm"]
        - plan["next_turning_km"].fillna(0) * 2 * fleet.radius_loss_mm_per_10k_km / 1e4
        - fleet.turning.cut_mm
        < fleet.limit_diameter_mm
    )
    assert ((plan["recommended_action"] == "replace") == crosses).all()
    assert plan.loc[plan["recommended_action"] == "replace", "reason"].str.contains("replace").all()


@pytest.mark.parametrize("which", ["example", "uncertain", "calibrated"])
def test_the_risk_matches_the_windows(request, which):
    """Every wheelset inside a high-risk window of its level is rated high, and none outside is. (With the
    model's uncertain f2 no diameter reaches the high probability: only the second half applies.)"""
    result = request.getfixturevalue(which)
    risk, windows = result.risk, result.windows
    any_inside = False
    for level in result.fleet.speed_levels_kmh:
        rows = risk[risk["speed_kmh"] == level]
        high = windows[(windows["speed_kmh"] == level) & (windows["risk"] == "high")]
        d = rows["diameter_mm"].to_numpy()
        inside = np.zeros(d.size, dtype=bool)
        for lo, hi in zip(high["window_from_mm"], high["window_to_mm"], strict=True):
            inside |= (d >= lo) & (d < hi)
        assert ((rows["risk"] == "high").to_numpy() == inside).all()
        any_inside |= bool(inside.any())
    assert any_inside == (which != "uncertain")


def test_with_f2_known_the_probabilities_are_certainties(example):
    assert set(np.unique(example.risk["p_high_now"])) <= {0.0, 1.0}
    assert example.belief.sd_hz == 0


def test_with_the_model_uncertainty_the_plan_says_a_campaign_would_sharpen_it(uncertain):
    assert uncertain.belief.sd_hz == pytest.approx(0.01 * 586.2, rel=0.01)
    assert any("roundness campaign" in note for note in uncertain.notes)
    p = uncertain.risk["p_high"].dropna()
    assert ((p > 0) & (p < 1)).any()  # genuinely uncertain somewhere
    assert uncertain.risk["efolds_over_horizon_p05"].le(uncertain.risk["efolds_over_horizon_p95"]).all()


def test_the_plan_is_worth_it_against_a_window_blind_routine(example):
    value = example.value.set_index("policy")
    assert list(value.index) == ["plan", "routine"]
    assert value.loc["plan", "efolds_in_windows"] < value.loc["routine", "efolds_in_windows"]
    assert value.loc["plan", "max_amplitude_at_turning_um"] <= value.loc["routine", "max_amplitude_at_turning_um"]
    assert value.loc["plan", "turnings"] > 0 and value.loc["routine", "km_run_total"] > 0
    # avoiding windows costs diameter: the plan turns off at least as much
    assert value.loc["plan", "diameter_turned_off_mm"] >= value.loc["routine", "diameter_turned_off_mm"] - 1e-6


def test_written_report_is_complete_deterministic_and_spreadsheet_safe(example, tmp_path):
    first = write_plan(example, tmp_path / "a", figure=False, command_line=["wheelmaint", "plan"])
    write_plan(example, tmp_path / "b", figure=False, command_line=["wheelmaint", "plan"])
    names = sorted(p.name for p in first)
    assert names == [
        "manifest.json",
        "plan.csv",
        "plan.html",
        "plan.xlsx",
        "risk.csv",
        "trainsets.csv",
        "turnings.csv",
        "value.csv",
        "visits.csv",
        "windows.csv",
    ]
    for name in names:
        assert (tmp_path / "a" / name).read_bytes() == (tmp_path / "b" / name).read_bytes()
    manifest = json.loads((tmp_path / "a" / "manifest.json").read_text())
    assert manifest["wear_law"] == "paper" and manifest["parameter_set_hash"] == example.fleet.vehicle.digest()
    plan = pd.read_csv(tmp_path / "a" / "plan.csv")
    assert plan["diameter_mm"].map(lambda x: round(x, 2) == x).all()  # rounded to 0.01 mm
    assert plan["next_turning_km"].dropna().map(lambda km: float(km).is_integer()).all()  # to 1 km


def _cli(args, cwd):
    exe = Path(sys.executable).with_name("wheelmaint")
    return subprocess.run([str(exe), *args], capture_output=True, text=True, cwd=cwd, timeout=600)


@pytest.mark.integration
def test_plan_command_writes_the_report_and_json_gives_the_rows(tmp_path):
    out = tmp_path / "report"
    done = _cli(["plan", str(EXAMPLE), "--out", str(out), "--json"], tmp_path)
    assert done.returncode == 0, done.stderr
    payload = json.loads(done.stdout)
    assert len(payload["plan"]) == 192 and payload["summary"]["wheelsets"] == 192
    written = pd.read_csv(out / "plan.csv")
    kinds = written["recommended_action"].str.replace(
        r"^turn at next scheduled turning.*", "turn at next scheduled turning", regex=True
    )
    assert payload["summary"]["actions"] == {a: int((kinds == a).sum()) for a in ACTIONS}
    assert {"life_chart.png", "plan.csv", "trainsets.csv", "value.csv"} <= {p.name for p in out.iterdir()}

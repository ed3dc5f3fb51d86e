"""The linear-response growth solver (issue 26): Floquet structure, the 1/delta phase pull near an
integer, and agreement with converged time-domain measurements (bench/growth-reference.csv)."""

from __future__ import annotations

from contextlib import contextmanager
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from wheelmaint.analysis.stability import stability_at
from wheelmaint.model.kinematics import diameter_for_order
from wheelmaint.units import kmh_to_ms
from wheelmaint.wear import fastgrowth
from wheelmaint.wear.fastgrowth import FastGrowthSettings, cached_orbit, fast_growth, limit_cycle_orbit

ROOT = Path(__file__).resolve().parents[2]
REFERENCE = ROOT / "bench" / "growth-reference.csv"
#: (km/h, law, family, coincident, k n - m) of the reference points the linearisation does not hold
KNOWN_MISSES: list[tuple] = []
V300 = kmh_to_ms(300.0)
NO_FALLBACK = FastGrowthSettings(fallback_detuning=0.0, coincident_2n_fallback_detuning=0.0)


def test_orbit_is_a_stable_limit_cycle_with_a_unit_floquet_multiplier(crh3):
    orbit = cached_orbit(crh3, V300, "paper")
    multipliers = orbit.floquet_multipliers
    # the phase direction of an autonomous periodic orbit has multiplier 1; the rest are inside the unit circle
    assert np.min(np.abs(multipliers - 1.0)) < 1e-6
    others = multipliers[np.argsort(np.abs(multipliers - 1.0))[1:]]
    assert np.all(np.abs(others) < 1.0)
    # the limit cycle oscillates near the linear eigenvalue's frequency (a nonlinear shift of < 0.1 %)
    assert orbit.frequency_hz == pytest.approx(stability_at(crh3, V300).frequency_hz, rel=1e-3)


@pytest.mark.parametrize("law", ["paper", "energy"])
def test_the_looser_chord_shooting_moves_the_growth_by_less_than_1e_4(crh3, law):
    # the shooting's tolerance (1e-6 of each state's amplitude, chord Newton) against a tight 1e-10:
    # the period map closes to the tolerance, and the growth of each family barely moves
    tight = FastGrowthSettings(newton_tolerance=1e-10)
    a = limit_cycle_orbit(crh3, V300, crh3.diameter, law)
    b = limit_cycle_orbit(crh3, V300, crh3.diameter, law, tight)
    assert a.period_s == pytest.approx(b.period_s, rel=1e-7)
    for diameter, family in ((0.90, 1), (0.88, 2), (0.86, 3)):
        loose = fast_growth(crh3, V300, diameter, family=family, wear_law=law, orbit=a, settings=NO_FALLBACK)
        exact = fast_growth(crh3, V300, diameter, family=family, wear_law=law, orbit=b, settings=NO_FALLBACK)
        assert loose.efolds_per_mm == pytest.approx(exact.efolds_per_mm, abs=1e-4)


def test_orbit_does_not_depend_on_the_diameter(crh3):
    a = limit_cycle_orbit(crh3, V300, 0.90, "paper")
    b = limit_cycle_orbit(crh3, V300, 0.84, "paper")
    assert a.period_s == pytest.approx(b.period_s, rel=1e-12)
    assert a.mean_depth_m == pytest.approx(b.mean_depth_m, rel=1e-9)


def _odd_part_times_detuning(vehicle, order: int, detuning: float) -> float:
    f2 = stability_at(vehicle, V300).frequency_hz
    rates = []
    for sign in (1.0, -1.0):
        diameter = float(diameter_for_order(vehicle, V300, order + sign * detuning, f2))
        rates.append(fast_growth(vehicle, V300, diameter, order, settings=NO_FALLBACK).efolds_per_mm)
    return 0.5 * (rates[0] - rates[1]) * detuning


def test_phase_pull_grows_as_one_over_detuning_near_the_integer(crh3):
    # the resonant (phase-pull) part of family 1 is odd in delta and ~ A / delta as delta -> 0
    near = _odd_part_times_detuning(crh3, 19, 0.005)
    nearer = _odd_part_times_detuning(crh3, 19, 0.0025)
    assert near > 0.0
    assert nearer == pytest.approx(near, rel=0.05)


def test_below_the_fallback_detuning_the_time_domain_measures(crh3, monkeypatch):
    called = []

    def fake(vehicle, speed_ms, diameter_m, order, settings, *, family, use_cache):
        called.append((order, family, settings.wear_law))
        return "time-domain"

    monkeypatch.setattr(fastgrowth, "measure_growth", fake)
    f2 = stability_at(crh3, V300).frequency_hz
    diameter = float(diameter_for_order(crh3, V300, 19.002, f2))
    assert fast_growth(crh3, V300, diameter, 19, wear_law="energy") == "time-domain"
    assert called == [(19, 1, "energy")]


def test_the_fallback_band_is_narrower_than_round_4s_except_for_coincident_2n():
    rule = FastGrowthSettings()
    # family 1 and the between class linearise from |k n - m| = 0.005 (the grid point itself, float
    # noise included), closer to the integer the wear runs measure
    assert not rule.falls_back(1, 19, 0.005 - 1e-14)
    assert not rule.falls_back(2, 39, -0.0075)
    assert not rule.falls_back(3, 57, 0.005)
    assert rule.falls_back(1, 19, 0.0049)
    assert rule.falls_back(2, 39, -0.0025)
    # family 3 is linearised at every detuning, both classes (round 6)
    assert not rule.falls_back(3, 58, -0.0025)
    assert not rule.falls_back(3, 57, 0.0025)
    assert not rule.falls_back(3, 57, 0.0)
    # the coincident points of family 2 (even orders) fall back up to 0.01 (round 6: the coincident band)
    assert rule.falls_back(2, 38, 0.0075)
    assert rule.falls_back(2, 38, -0.0099)
    assert not rule.falls_back(2, 38, 0.01)
    assert not rule.falls_back(2, 39, 0.0075)


def _reference_file() -> pd.DataFrame:
    """bench/growth-reference.csv: converged wear runs only (never this code), at points of the atlas grid."""
    return pd.read_csv(REFERENCE, comment="#")


def test_the_reference_file_states_how_it_was_made_and_covers_the_grid():
    import json

    header = {}
    for line in REFERENCE.read_text().splitlines():
        if not line.startswith("# "):
            break
        key, _, value = line[2:].partition(": ")
        header[key] = value
    assert "wear runs only" in header["what"] and "never by the fast solver" in header["what"]
    settings = json.loads(header["settings"])
    assert settings["time_step_s"] == 1e-4 and settings["radial_wear_um"] == 10.75 and settings["seed_um"] == 1.0
    assert all(c.startswith("bench/convergence.py --write-reference") for c in json.loads(header["commands"]))
    table = _reference_file()
    assert 150 <= len(table) <= 250 and table["reference_efolds_per_mm"].notna().all()
    assert set(table["stratum"]) == {"far", "edge", "fallback"} and set(table["wear_law"]) == {"paper", "energy"}
    assert table["speed_kmh"].nunique() == 23 and (table["revolutions"] >= 300).all()
    assert not table.duplicated(["speed_kmh", "wear_law", "family", "coincident", "nominal_detuning"]).any()


@pytest.mark.slow  # about 180 points at 23 speeds: a shooting per speed and law, a few seconds of one core
def test_the_linearised_points_agree_with_the_converged_reference_file(crh3):
    # every point of the reference file the solver linearises (the far field and next to the fallback band,
    # every family, class, law and speed): within the tolerance (10 % or 0.3 e-folds/mm; 20 % or 0.3
    # inside |k n - m| = 0.01, round 5) and of the reference's risk class (0 and 2 e-folds/mm)
    rule = FastGrowthSettings()
    table = _reference_file()
    keys = zip(table["family"], table["order"], table["detuning"], strict=True)
    rows = table[[not rule.falls_back(k, m, d) for k, m, d in keys]]
    assert len(rows) >= 150 and set(rows["family"]) == {1, 2, 3} and rows["speed_kmh"].nunique() == 23
    misses = []
    for row in rows.itertuples(index=False):
        where = (crh3, kmh_to_ms(row.speed_kmh), row.diameter_mm / 1e3, int(row.order))
        fast = fast_growth(*where, family=int(row.family), wear_law=row.wear_law)
        assert fast.revolutions == 0  # the linearisation, not a wear run
        assert fast.detuning == pytest.approx(row.detuning, abs=1e-8)  # the file's 10 significant digits
        ref = row.reference_efolds_per_mm
        relative = 0.1 if abs(row.detuning) >= 0.01 else 0.2
        same_class = np.searchsorted([0.0, 2.0], fast.efolds_per_mm) == np.searchsorted([0.0, 2.0], ref)
        if abs(fast.efolds_per_mm - ref) > max(0.3, relative * abs(ref)) or not same_class:
            misses.append((row.speed_kmh, row.wear_law, row.family, row.coincident, round(row.detuning, 4)))
    assert misses == KNOWN_MISSES


def test_many_points_keep_their_order_and_send_only_the_near_integer_ones_to_the_wear_runs(crh3, monkeypatch):
    f2 = stability_at(crh3, V300).frequency_hz
    points = [(V300, float(diameter_for_order(crh3, V300, 19 + d, f2)), 19, 1) for d in (0.1, 0.003, -0.05)]
    sent = []

    @contextmanager
    def fake_many(vehicle, chosen, settings, *, workers):
        sent.extend(chosen)
        yield lambda progress: ["time-domain"] * len(chosen)

    monkeypatch.setattr(fastgrowth, "started_growth_many", fake_many)
    results = fastgrowth.fast_growth_many(crh3, points)
    assert sent == [points[1]]
    assert results[1] == "time-domain"
    for i in (0, 2):
        alone = fast_growth(crh3, V300, points[i][1], 19)
        assert (results[i].efolds_per_mm, results[i].phase_rad_per_mm) == (alone.efolds_per_mm, alone.phase_rad_per_mm)


def test_the_wear_run_points_go_longest_first_and_come_back_in_order(crh3, monkeypatch):
    # the fallback points are sent to the workers by descending run length (6 beats of 1/|k n - m|),
    # so two workers finish together; each result returns to its own point
    f2 = stability_at(crh3, V300).frequency_hz
    detunings = (0.009, -0.0025, 0.005, -0.0075)  # family 2's coincident order 38: all wear runs
    points = [(V300, float(diameter_for_order(crh3, V300, (38 + d) / 2, f2)), 38, 2) for d in detunings]
    sent = []

    @contextmanager
    def fake_many(vehicle, chosen, settings, *, workers):
        sent.extend(chosen)
        yield lambda progress: [("measured", point) for point in chosen]

    monkeypatch.setattr(fastgrowth, "started_growth_many", fake_many)
    results = fastgrowth.fast_growth_many(crh3, points)
    assert sent == [points[1], points[2], points[3], points[0]]
    assert results == [("measured", point) for point in points]


def test_the_wear_runs_start_before_the_linearised_points_are_computed(crh3, monkeypatch):
    # issue 26, round 7: the workers run the wear runs while this process computes the linearised points
    f2 = stability_at(crh3, V300).frequency_hz
    points = [(V300, float(diameter_for_order(crh3, V300, 19 + d, f2)), 19, 1) for d in (0.003, 0.1, -0.05)]
    events = []
    linearised = fastgrowth.fast_growth

    @contextmanager
    def fake_many(vehicle, chosen, settings, *, workers):
        events.append("wear runs started")
        yield lambda progress: events.append("collected") or ["time-domain"] * len(chosen)

    def recording(*args, **kwargs):
        events.append("linearised")
        return linearised(*args, **kwargs)

    monkeypatch.setattr(fastgrowth, "started_growth_many", fake_many)
    monkeypatch.setattr(fastgrowth, "fast_growth", recording)
    results = fastgrowth.fast_growth_many(crh3, points)
    assert events == ["wear runs started", "linearised", "linearised", "collected"]
    assert results[0] == "time-domain" and results[1].revolutions == 0

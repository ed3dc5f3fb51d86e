"""The linear-response growth solver (issue 26): Floquet structure, the 1/delta phase pull near an
integer, and agreement with the shipped atlas's time-domain measurements."""

from __future__ import annotations

import sqlite3
from contextlib import contextmanager
from pathlib import Path

import numpy as np
import pytest

from wheelmaint.analysis.stability import stability_at
from wheelmaint.model.kinematics import diameter_for_order
from wheelmaint.units import kmh_to_ms
from wheelmaint.wear import fastgrowth
from wheelmaint.wear.fastgrowth import FastGrowthSettings, cached_orbit, fast_growth, limit_cycle_orbit

ROOT = Path(__file__).resolve().parents[2]
ATLAS = ROOT / "wheelmaint" / "presets" / "crh3-atlas.sqlite"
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


@pytest.mark.parametrize("speed_kmh", [250.0, 300.0])
def test_inside_0_01_the_linearised_points_agree_with_the_atlas(crh3, speed_kmh):
    # the band the fast solver took over from the wear runs (|k n - m| = 0.005 and 0.0075, every
    # family and class it linearises, both laws): within 20 % or 0.3 e-folds/mm of the atlas's
    # time-domain figure and on the same side of the example fleet's thresholds (0 and 2 per mm)
    rule = FastGrowthSettings()
    with sqlite3.connect(ATLAS) as connection:
        rows = connection.execute(
            'SELECT wear_law, family, diameter_mm, "order", detuning, efolds_per_mm FROM growth WHERE speed_kmh = ? '
            "AND in_band = 1 AND resolved = 1 AND ABS(nominal_detuning) IN (0.005, 0.0075)",
            (speed_kmh,),
        ).fetchall()
    linearised = [row for row in rows if not rule.falls_back(row[1], row[3], row[4])]
    assert len(linearised) == 32  # 2 laws x 4 detunings x 4 curves (k = 1; 2 between; 3 both)
    for law, family, diameter_mm, order, detuning, atlas in linearised:
        fast = fast_growth(crh3, kmh_to_ms(speed_kmh), diameter_mm / 1e3, order, family=family, wear_law=law)
        assert fast.revolutions == 0  # the linearisation, not a wear run
        assert fast.efolds_per_mm == pytest.approx(atlas, abs=max(0.3, 0.2 * abs(atlas))), (law, family, detuning)
        assert np.searchsorted([0.0, 2.0], fast.efolds_per_mm) == np.searchsorted([0.0, 2.0], atlas)


@pytest.mark.parametrize("speed_kmh", [250.0, 300.0])
def test_family_3_next_to_the_integer_agrees_with_the_atlas(crh3, speed_kmh):
    # family 3 at |3 n - m| = 0.0025, both classes and laws, linearised since round 6: within 1.5
    # e-folds/mm of the atlas's wear runs (the largest over the 24 speeds is 1.37) and of its risk class
    with sqlite3.connect(ATLAS) as connection:
        rows = connection.execute(
            'SELECT wear_law, diameter_mm, "order", detuning, efolds_per_mm FROM growth WHERE speed_kmh = ? '
            "AND family = 3 AND in_band = 1 AND resolved = 1 AND ABS(nominal_detuning) = 0.0025",
            (speed_kmh,),
        ).fetchall()
    assert len(rows) == 8  # 2 laws x 2 classes x 2 signs
    for law, diameter_mm, order, detuning, atlas in rows:
        fast = fast_growth(crh3, kmh_to_ms(speed_kmh), diameter_mm / 1e3, order, family=3, wear_law=law)
        assert fast.revolutions == 0, (law, order, detuning)  # the linearisation, not a wear run
        assert fast.efolds_per_mm == pytest.approx(atlas, abs=1.5), (law, order, detuning)
        assert np.searchsorted([0.0, 2.0], fast.efolds_per_mm) == np.searchsorted([0.0, 2.0], atlas)


def _atlas_rows(speed_kmh: float, family: int, detunings: tuple[float, ...]) -> list[tuple]:
    with sqlite3.connect(ATLAS) as connection:
        marks = ",".join("?" * len(detunings))
        return connection.execute(
            'SELECT wear_law, diameter_mm, "order", detuning, efolds_per_mm FROM growth WHERE speed_kmh = ? '
            f"AND family = ? AND coincident = 1 AND nominal_detuning IN ({marks})",
            (speed_kmh, family, *detunings),
        ).fetchall()


@pytest.mark.parametrize("speed_kmh", [250.0, 300.0])
@pytest.mark.parametrize("family", [1, 2, 3])
def test_growth_agrees_with_the_shipped_atlas(crh3, speed_kmh, family):
    # the atlas was measured by time-domain wear runs, not by this code: the tolerance is
    # 10 % or 0.3 e-folds per mm, whichever is larger, for |k n - m| >= 0.01
    rows = _atlas_rows(speed_kmh, family, (-0.25, -0.05, 0.02, 0.2))
    assert len(rows) == 8
    for law, diameter_mm, order, detuning, atlas in rows:
        fast = fast_growth(crh3, kmh_to_ms(speed_kmh), diameter_mm / 1e3, order, family=family, wear_law=law)
        assert fast.detuning == pytest.approx(detuning, abs=1e-6)
        assert fast.efolds_per_mm == pytest.approx(atlas, abs=max(0.3, 0.1 * abs(atlas))), (law, detuning)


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

"""Integer-division windows: centres of every family, the Hopf band, speed averaging, window edges."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.testing import assert_allclose

from wheelmaint.fleet.defaults import RiskThresholds
from wheelmaint.fleet.diameter_growth import family_growth
from wheelmaint.fleet.speed import SpeedProfile
from wheelmaint.model.kinematics import diameter_for_order
from wheelmaint.planning.windows import life_windows, window_sensitivity, windows_table
from wheelmaint.wear.curves import DELTA_GRID, GrowthCurve, group_curves, growth_curves, reference_orders
from wheelmaint.wear.growth import GrowthSettings

# a coarse, fast measurement: enough for the arithmetic of centres and classes (the physics of the
# curves is checked in test_families.py and by the shipped atlas)
COARSE = (-0.1, -0.02, 0.005, 0.02, 0.1)
FAST = GrowthSettings(min_revolutions=60, max_revolutions=240, radial_wear_um=10.0)


@pytest.fixture(scope="module")
def coarse_curves(crh3):
    return growth_curves(crh3, [300 / 3.6, 400 / 3.6], detunings=COARSE, settings=FAST, workers=1)


def at_speed(curves, kmh):
    return [c for c in curves if math.isclose(c.speed_kmh, kmh)]


@pytest.mark.slow
def test_every_family_has_its_integer_division_centres(crh3, coarse_curves):
    table = windows_table(life_windows(crh3, at_speed(coarse_curves, 300.0)))
    f2 = at_speed(coarse_curves, 300.0)[0].model_frequency_hz
    v = 300 / 3.6
    for k in (1, 2, 3):
        rows = table[table["family"] == k]
        expected = sorted(
            m for m in range(1, 200) if 830.0 <= m * v / (k * math.pi * f2 * math.cos(crh3.psi)) * 1e3 <= 920.0
        )
        assert sorted(set(rows["order"])) == expected
        centres = rows.drop_duplicates("order").set_index("order")["centre_diameter_mm"]
        assert_allclose(
            centres[expected], [m * v / (k * math.pi * f2 * math.cos(crh3.psi)) * 1e3 for m in expected], rtol=1e-12
        )
    assert sorted(set(table.loc[table["family"] == 1, "order"])) == [19, 20]


def test_measured_fixed_frequency_moves_the_centres(crh3, coarse_curves):
    table = windows_table(life_windows(crh3, at_speed(coarse_curves, 300.0), fixed_frequency_hz=579.7))
    first = table[(table["family"] == 1) & table["centre_diameter_mm"].between(830, 920)].drop_duplicates("order")
    # the paper's 915.1 mm (n = 20) and 869.4 mm (n = 19) at 300 km/h imply f2 = 579.7 Hz
    assert_allclose(sorted(first["centre_diameter_mm"]), [869.4, 915.1], atol=0.1)


def test_speed_outside_the_hopf_band_says_no_vibration(crh3, coarse_curves):
    table = windows_table(life_windows(crh3, at_speed(coarse_curves, 400.0)))
    assert len(table) > 0
    assert table["status"].str.contains("no self-excited vibration").all()
    assert table["window_from_mm"].isna().all()
    assert (table["risk"] == "low").all()


def test_window_table_carries_what_it_was_made_with(crh3, coarse_curves):
    profile = SpeedProfile.uniform(0.5)
    thresholds = RiskThresholds(high_efolds_per_mm=3.0, medium_efolds_per_mm=0.5)
    table = windows_table(
        life_windows(crh3, at_speed(coarse_curves, 300.0), profile=profile, threshold_efolds_per_mm=0.5),
        thresholds=thresholds,
        wear_law="paper",
        profile=profile,
    )
    assert (table["speed_profile"] == "uniform +-0.5 km/h").all()
    assert (table["threshold_efolds_per_mm"] == 0.5).all() and (table["high_risk_efolds_per_mm"] == 3.0).all()
    assert (table["wear_law"] == "paper").all()
    grown = table.dropna(subset=["window_from_mm"])
    assert (grown["peak_growth_efolds_per_mm"] > 0.5).all()
    assert ((grown["risk"] == "high") == (grown["peak_growth_efolds_per_mm"] >= 3.0)).all()


def test_window_width_and_km_to_wear_through(crh3, coarse_curves):
    rate = 0.05
    table = windows_table(life_windows(crh3, at_speed(coarse_curves, 300.0), radial_wear_mm_per_10k_km=rate))
    has = table.dropna(subset=["window_from_mm"])
    assert len(has) > 0
    assert_allclose(has["km_to_wear_through"], has["window_width_mm"] / (2 * rate) * 1e4, rtol=1e-9)
    assert (has["window_to_mm"] > has["window_from_mm"]).all()


def test_windows_are_where_the_evaluated_growth_exceeds_the_threshold(crh3, coarse_curves):
    """The windows are the runs of g_eff > threshold of the same evaluation the plan uses."""
    grid = np.arange(815.0, 935.0, 0.005)
    for group in group_curves(at_speed(coarse_curves, 300.0)):
        fg = family_growth(crh3, group, grid)
        found = [w for w in life_windows(crh3, group) if w.has_window]
        for w in found:
            inside = (grid > w.from_mm + 0.01) & (grid < w.to_mm - 0.01)
            assert (fg.growth[inside] > 0).all()
            for edge in (w.from_mm, w.to_mm):
                near = np.abs(grid - edge) < 0.0051
                assert np.nanmin(fg.growth[near]) <= 1e-9 <= np.nanmax(fg.growth[near]) + 1e-9 or edge in (
                    grid[0],
                    grid[-1],
                )


def test_speed_variation_never_raises_the_peak_growth(crh3, coarse_curves):
    """Averaging over a speed band can move or widen a window but never raises its peak growth."""
    grid = np.arange(815.0, 935.0, 0.005)
    group = group_curves(at_speed(coarse_curves, 300.0))[0]
    peaks = [
        np.nanmax(family_growth(crh3, group, grid, profile=SpeedProfile.uniform(dv)).growth) for dv in (0, 0.2, 1, 3)
    ]
    assert all(later <= earlier + 1e-9 for earlier, later in zip(peaks, peaks[1:], strict=False))


def test_sensitivity_table_covers_laws_and_speed_variations(crh3, coarse_curves):
    curves = at_speed(coarse_curves, 300.0)
    table = window_sensitivity(crh3, {"paper": curves}, variations_kmh=(0.0, 1.0))
    assert set(table["speed_variation_kmh"]) == {0.0, 1.0}
    assert set(table["wear_law"]) == {"paper"}


def _curve(values, family=1, coincident=True):
    detunings = np.array([-0.3, -0.05, -0.01, 0.01, 0.05, 0.3])
    return GrowthCurve(
        80.0,
        20,
        586.0,
        True,
        detunings,
        np.asarray(values, dtype=float),
        [],
        family,
        "paper",
        True,
        "measured",
        coincident,
    )


@settings(max_examples=60, deadline=None)
@given(st.lists(st.floats(-20, 20), min_size=6, max_size=6), st.floats(0.0, 3.0), st.integers(5, 60))
def test_speed_averaged_growth_is_a_mean_of_the_curve(values, half_width_kmh, order):
    curve = _curve(values)
    profile = SpeedProfile.uniform(half_width_kmh)
    g = curve.averaged(*profile.detuning_shifts(order, 300.0))
    assert np.all(g >= min(values) - 1e-9) and np.all(g <= max(values) + 1e-9)
    if half_width_kmh == 0:
        assert_allclose(g, curve.growth(DELTA_GRID))


def test_speed_average_shifts_the_right_way():
    """A train faster than the level sees a lower k n: the detuning of order m falls by m dv / v."""
    curve = _curve([0, 0, 0, 10, 0, 0])  # grows only near delta = +0.01
    faster = SpeedProfile.histogram([300.9], [301.1], [1.0], level_kmh=300.0)  # all running at +1 km/h
    g = curve.averaged(*faster.detuning_shifts(20, 300.0))
    shift = 20 * (300.0 / 301.0 - 1.0)  # about -0.0664
    peak = DELTA_GRID[np.argmax(g)]
    assert peak == pytest.approx(0.01 - shift, abs=5e-3)  # the bin spreads the shift by +-0.007


def test_classes_of_the_higher_families():
    """k = 2, 3 are measured at an order divisible by k (n near an integer) and at one between."""
    assert reference_orders(1, 19.35) == [(19, True)]
    (c2, yes2), (b2, no2) = reference_orders(2, 19.35)
    assert (c2, yes2, no2) == (38, True, False) and b2 % 2 == 1 and abs(b2 - 38.7) < 1
    (c3, _), (b3, _) = reference_orders(3, 19.35)
    assert c3 == 57 and b3 % 3 != 0
    curve = _curve([0] * 6, family=2, coincident=False)
    assert curve.serves(39) and not curve.serves(40)


def test_orders_above_the_profile_filter_do_not_grow(crh3):
    """At 150 km/h 3n is above order 100: the contact patch smooths it, nothing is measured."""
    curves = growth_curves(crh3, [150 / 3.6], detunings=(0.01,), settings=FAST, families=(3,), workers=1)
    assert all(not c.resolved for c in curves)
    table = windows_table(life_windows(crh3, curves))
    assert table["status"].str.contains("profile filter").all()


def test_the_paper_law_window_at_300_kmh_starts_at_the_integer_and_is_millimetres_wide(crh3):
    """The issue's check: order 20 at 300 km/h under eq. 19, f2 = 586.2 Hz, constant speed."""
    from wheelmaint.atlas.store import curves_for

    found = curves_for(crh3, [300.0], wear_law="paper")
    table = windows_table(life_windows(crh3, found.curves, fixed_frequency_hz=586.2))
    window = table[(table["family"] == 1) & (table["order"] == 20)].dropna(subset=["window_from_mm"]).iloc[0]
    d20 = diameter_for_order(crh3, 300 / 3.6, 20, 586.2) * 1e3
    assert abs(window["window_from_mm"] - d20) < 0.1
    assert window["window_width_mm"] > 1.0

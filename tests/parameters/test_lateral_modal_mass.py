"""The lateral modal mass my: its own parameter, its two readings, and what it does to the model."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from wheelmaint.analysis.calibration import PAPER_KY_RANGE
from wheelmaint.analysis.stability import _bristle_partials, hopf_band, stability_at, steady_sliding_equilibrium
from wheelmaint.model.equations import rhs
from wheelmaint.model.state import YW_DOT, RunConditions, pack_parameters
from wheelmaint.parameters import load_vehicle
from wheelmaint.units import kmh_to_ms

REPO = Path(__file__).resolve().parents[2]
PRESET_TEXT = (REPO / "configs" / "crh3.yaml").read_text(encoding="utf-8")


@pytest.fixture(scope="module")
def table1():
    return load_vehicle("crh3")


@pytest.fixture(scope="module")
def modal():
    return load_vehicle("crh3-modal")


def test_default_is_the_table1_reading_and_keeps_the_digest(table1, tmp_path):
    # the digest of a set whose modal mass equals the wheelset mass is the one it had before the parameter
    # existed (the shipped atlas is keyed by it): the same text without the entry loads to the same set
    assert table1.my == table1.mw == 1627.0
    lines = [line for line in PRESET_TEXT.splitlines() if "lateral_modal_mass_kg:" not in line]
    old_file = tmp_path / "old.yaml"
    old_file.write_text("\n".join(lines) + "\n", encoding="utf-8")
    old = load_vehicle(old_file)
    assert old.my == old.mw
    assert old.digest() == table1.digest() == "db14685a73c07a9a"
    assert old.provenance["lateral_modal_mass_kg"]["source"] == "Table 1"


def test_digest_covers_the_modal_mass_when_it_differs(table1):
    assert table1.with_overrides({"lateral_modal_mass_kg": 400.0}).digest() != table1.digest()
    # the wheelset mass does not carry the lateral mass with it
    heavier = table1.with_overrides({"wheelset_mass_kg": 2000.0})
    assert heavier.my == 1627.0 and heavier.digest() != table1.digest()


def test_the_lateral_equation_uses_my_and_the_others_mw(table1):
    # rhs at a state with only a lateral velocity and displacement: the lateral acceleration is divided by my
    run = RunConditions(speed_ms=kmh_to_ms(300.0))
    profile = np.zeros(720)
    x = np.zeros(11)
    x[8], x[YW_DOT] = 1e-6, 1e-3
    light = table1.with_overrides({"lateral_modal_mass_kg": 406.75})
    a_heavy = rhs(0.0, x, pack_parameters(table1, run), profile)
    a_light = rhs(0.0, x, pack_parameters(light, run), profile)
    assert a_light[YW_DOT] == pytest.approx(4.0 * a_heavy[YW_DOT], rel=1e-12)
    for i in range(11):
        if i != YW_DOT:
            assert a_light[i] == a_heavy[i]


def test_modal_preset_is_the_calibration_under_325_kg(table1, modal):
    # same f2, band, cy and psi (to the 7 calibrated digits); ky = my (2 pi f2)^2 inside the paper's sweep
    assert modal.my == 325.0
    assert modal.cy == pytest.approx(table1.cy, rel=1e-6)
    assert modal.psi == pytest.approx(table1.psi, rel=1e-6)
    assert PAPER_KY_RANGE[0] <= modal.ky <= PAPER_KY_RANGE[1]
    assert not PAPER_KY_RANGE[0] <= table1.ky <= PAPER_KY_RANGE[1]
    # omega^2 = (ky - sigma0 g_w - ...) / my: the bristle terms do not scale with my, ~0.04 % of ky/my at 325 kg
    assert modal.ky / modal.my == pytest.approx(table1.ky / table1.my, rel=1e-3)
    a, b = hopf_band(table1), hopf_band(modal)
    assert a is not None and b is not None
    assert b.lower_beta == pytest.approx(a.lower_beta, abs=1e-4)
    assert b.upper_beta == pytest.approx(a.upper_beta, abs=1e-4)
    assert b.frequency_at_peak_hz == pytest.approx(586.2, abs=0.01)


@settings(max_examples=25, deadline=None)
@given(st.floats(200.0, 360.0), st.floats(150.0, 1627.0))
def test_linear_growth_rate_is_the_negative_damping_over_2my(speed_kmh, my):
    # analytic limit of the lateral cubic: with a slow bristle pole (|g_s| << omega) the growth rate of the
    # f2 pair is (sigma1 g_w - cy) / (2 my) (the damping balance that sets the band, over twice the mass)
    base = load_vehicle("crh3")
    omega2 = base.ky / base.my
    vehicle = base.with_overrides({"lateral_modal_mass_kg": my}).replace(ky=omega2 * my)
    v = kmh_to_ms(speed_kmh)
    g_s, g_w, _ = _bristle_partials(vehicle, steady_sliding_equilibrium(vehicle, v))
    expected = (vehicle.sigma1 * g_w - vehicle.cy) / (2.0 * my)
    got = stability_at(vehicle, v).growth_rate
    # the bristle corrections are of order |g_s| / omega and sigma0 / ky, a few per cent of the rate
    assert got == pytest.approx(expected, rel=0.05, abs=0.05 * abs(vehicle.sigma1 * g_w) / (2 * my))
    assert math.isfinite(got)

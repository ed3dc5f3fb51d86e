"""The reading of the lateral modal mass estimated from a campaign (issue 28, item 3): the detuning stretch of
Table 1's curves, profiled jointly with f2, with its 90 % interval and the modal mass it corresponds to."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from wheelmaint.atlas.store import CurveSet
from wheelmaint.calibration import readings
from wheelmaint.calibration.fitting import CHI2_HALF
from wheelmaint.calibration.readings import (
    GROWTH_MAPS,
    STRETCH_MAP_MAX_RMS_RATIO,
    TABLE1_MASS_KG,
    GrowthMap,
    stretch_profile,
    stretch_to_modal_mass_kg,
    stretched_curves,
)
from wheelmaint.errors import InputError
from wheelmaint.units import kmh_to_ms
from wheelmaint.wear.curves import GrowthCurve

DETUNINGS = np.array([-0.35, -0.2, -0.1, -0.05, -0.02, -0.01, 0.0, 0.01, 0.02, 0.05, 0.1, 0.2, 0.35, 0.5])


def _curve_set(speed_kmh: float = 300.0) -> CurveSet:
    """A resonance-like curve: peak 40 e-folds/mm at delta = 0.01, negative beyond |delta| ~ 0.1."""
    g = 40.0 * np.exp(-(((DETUNINGS - 0.01) / 0.04) ** 2)) - 5.0
    curve = GrowthCurve(kmh_to_ms(speed_kmh), 20, 586.2, True, DETUNINGS, g, family=1)
    return CurveSet([curve], [speed_kmh], [], None, "test")


def test_the_mass_of_a_stretch_passes_through_both_measured_readings():
    for g in GROWTH_MAPS:
        assert stretch_to_modal_mass_kg(1.0, g.speed_kmh) == pytest.approx(TABLE1_MASS_KG, rel=1e-12)
        assert stretch_to_modal_mass_kg(g.stretch, g.speed_kmh) == pytest.approx(g.lateral_modal_mass_kg, rel=1e-9)
    assert stretch_to_modal_mass_kg(2.0) > stretch_to_modal_mass_kg(3.0)  # a wider window is a lighter mode


def test_stretch_one_is_the_reference_curve():
    base = _curve_set()
    same = stretched_curves(base, 1.0).curves[0]
    at = np.linspace(-0.5, 0.49, 199)
    assert np.allclose(same.growth(at), base.curves[0].growth(at), atol=1e-12)


@settings(max_examples=40, deadline=None)
@given(st.floats(0.7, 8.0), st.floats(-0.06, 0.06))
def test_a_stretched_curve_is_the_reference_widened_and_scaled(stretch, delta):
    """g_s(s delta) = s^q g(delta), q = ln A / ln s_modal of the level's map (the law the estimate assumes)."""
    base = _curve_set()
    g = GROWTH_MAPS[0]
    q = math.log(g.amplitude) / math.log(g.stretch)
    stretched = stretched_curves(base, stretch).curves[0]
    expected = stretch**q * float(base.curves[0].growth(delta))
    assert float(stretched.growth(stretch * delta)) == pytest.approx(expected, rel=1e-9, abs=1e-9)


#: The round-6 atlases' maps (43 um per run), on which the stretch described the modal reading
ROUND6_MAPS = (
    GrowthMap("crh3-modal", 325.0, 300.0, 1, 3.63, 1.28, 9.13, 1.36, 20.33),
    GrowthMap("crh3-modal", 325.0, 250.0, 1, 3.30, 1.20, 11.28, 1.28, 20.72),
)


def test_a_stretch_identifies_a_mass_only_where_it_beats_a_plain_scale_clearly():
    assert all(g.stretch_describes_reading for g in ROUND6_MAPS)  # rms ratios 0.45 and 0.54
    # the shipped atlases' maps: the stretch barely beats a plain amplitude scale (ratios 0.85-0.90)
    assert not any(g.stretch_describes_reading for g in GROWTH_MAPS)
    edge = GrowthMap("x", 325.0, 300.0, 1, 2.0, 1.0, STRETCH_MAP_MAX_RMS_RATIO * 20.0, 1.0, 20.0)
    above = GrowthMap("x", 325.0, 300.0, 1, 2.0, 1.0, 12.1, 1.0, 20.0)
    assert edge.stretch_describes_reading and not above.stretch_describes_reading


def test_no_mass_is_given_where_the_stretch_does_not_describe_the_reading():
    grid = np.arange(578.0, 584.0, 0.05)
    found = stretch_profile(_curve_set(), lambda s, c: -20.0 * math.log(s / 2.0) ** 2 - (grid - 581.0) ** 2, grid,
                            TABLE1_MASS_KG)  # fmt: skip
    assert found.estimate == pytest.approx(2.0, rel=0.01) and not found.has_mass
    block = found.as_dict()
    assert block["lateral_modal_mass_kg"] is None and block["lateral_modal_mass_interval_90_kg"] is None
    assert "no detuning stretch maps the crh3-modal reading" in block["mass_from_stretch"]


@pytest.mark.parametrize("truth", [1.0, 2.2, 3.6])
def test_the_profile_finds_the_stretch_and_its_interval(truth, monkeypatch):
    monkeypatch.setattr(readings, "GROWTH_MAPS", ROUND6_MAPS)  # maps under which the stretch gives a mass
    """On ln L = -a (ln s - ln s0)^2 - b (f2 - 581)^2 the estimate is s0 and the 90 % interval
    ln s0 +- sqrt(CHI2_HALF / a) (analytic), at the f2 of the ridge."""
    grid = np.arange(578.0, 584.0, 0.05)
    a = 20.0

    def ln_likelihood(stretch, curves):
        assert curves.curves[0].source.endswith(f"stretched x {stretch:.3g}")
        return -a * (math.log(stretch) - math.log(truth)) ** 2 - 3.0 * (grid - 581.0) ** 2

    found = stretch_profile(_curve_set(), ln_likelihood, grid, TABLE1_MASS_KG)
    half = math.sqrt(CHI2_HALF / a)
    assert found.estimate == pytest.approx(truth, rel=0.01)
    assert found.interval[0] == pytest.approx(truth * math.exp(-half), rel=0.02) or found.at_edge
    assert found.interval[1] == pytest.approx(truth * math.exp(half), rel=0.02)
    assert found.fixed_frequency_hz == pytest.approx(581.0, abs=0.03)
    low_mass, high_mass = found.modal_mass_interval_kg
    assert low_mass < found.modal_mass_kg < high_mass
    block = found.as_dict()
    assert block["interval_90"][0] <= block["estimate"] <= block["interval_90"][1]


def test_the_estimate_needs_the_table1_reference():
    with pytest.raises(InputError, match="1627 kg"):
        stretch_profile(_curve_set(), lambda s, c: np.zeros(3), np.arange(3.0), 325.0)

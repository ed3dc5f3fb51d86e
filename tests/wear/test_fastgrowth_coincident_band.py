"""The coincident band of family 2 (issue 26, round 6): where the fast solver hands family 2's even
orders to the wear runs, checked against the converged time-domain reference, not the atlas.

Reference figures: ``bench/validate_fastgrowth.py --coincident-band`` (wear runs at a quarter of the
atlas's step and half its wear per run, ``bench/convergence.py``'s ``REFERENCE``); bench/README.md and
docs/decisions.md, "Issue 26, round 6: the coincident band".
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from wheelmaint.units import kmh_to_ms
from wheelmaint.wear.fastgrowth import COINCIDENT_2N_FALLBACK_DETUNING, FastGrowthSettings, fast_growth
from wheelmaint.wear.growth import measure_growth

THRESHOLDS_EFOLDS_PER_MM = [0.0, 2.0]  # the example fleet's medium and high risk thresholds

# (km/h, law, order, 2n - m, diameter mm, reference e-folds/mm): coincident points of family 2 at the
# band's edge, where the round-6 atlas (2.36 and 0.57) is outside the tolerance of the reference
EDGE_POINTS = [
    (190.0, "paper", 62, 0.01, 888.580257, 4.366),
    (300.0, "paper", 38, 0.01, 859.964266, 1.310),
]
# one step inside the edge, 2n - m = +0.0075: the linearisation 4.66 is 16 % below the reference, outside
# the 10 % (one of the 9 such points of the 92 at 0.0075), so the band does not come down to 0.0075
INSIDE_POINT = (250.0, "paper", 46, 0.0075, 867.437746, 5.5755)


def _tolerance(reference: float) -> float:
    """The issue's tolerance: 10 % or 0.3 e-folds/mm, whichever is larger."""
    return max(0.3, 0.1 * abs(reference))


def _atlas(vehicle, round6, speed_kmh: float, law: str, order: int, diameter_mm: float) -> float:
    """The round-6 atlas's figure: its wear runs at its settings ``round6`` (a fast build ships since round 7)."""
    settings = replace(round6, wear_law=law)
    point = measure_growth(vehicle, kmh_to_ms(speed_kmh), diameter_mm / 1e3, order, settings, family=2, use_cache=False)
    return point.efolds_per_mm


def test_the_band_edge_is_0_01_and_the_grid_point_on_it_is_linearised():
    rule = FastGrowthSettings()
    assert COINCIDENT_2N_FALLBACK_DETUNING == 0.01
    assert not rule.falls_back(2, 38, 0.01)
    assert not rule.falls_back(2, 38, -0.01 + 1e-14)  # the grid's own point, float noise included
    assert rule.falls_back(2, 38, 0.0075)
    assert rule.falls_back(2, 38, -0.0099)
    assert not rule.falls_back(2, 39, 0.0075)  # odd orders of family 2 follow the 0.005 of the others


@pytest.mark.slow  # a wear-run point each: about 2 s of one core
@pytest.mark.parametrize(("speed_kmh", "law", "order", "detuning", "diameter_mm", "reference"), EDGE_POINTS)
def test_on_the_edge_the_linearisation_holds_against_the_reference_where_the_atlas_does_not(
    crh3, round6_atlas, speed_kmh, law, order, detuning, diameter_mm, reference
):
    point = fast_growth(crh3, kmh_to_ms(speed_kmh), diameter_mm / 1e3, order, family=2, wear_law=law)
    assert point.revolutions == 0  # linearised with the default band, not a wear run
    assert point.detuning == pytest.approx(detuning, abs=1e-6)
    assert point.efolds_per_mm == pytest.approx(reference, abs=_tolerance(reference))
    same_class = np.searchsorted(THRESHOLDS_EFOLDS_PER_MM, [point.efolds_per_mm, reference])
    assert same_class[0] == same_class[1]
    atlas = _atlas(crh3, round6_atlas, speed_kmh, law, order, diameter_mm)
    assert abs(atlas - reference) > _tolerance(reference)


def test_one_step_inside_the_edge_the_linearisation_leaves_the_tolerance(crh3):
    speed_kmh, law, order, detuning, diameter_mm, reference = INSIDE_POINT
    assert FastGrowthSettings().falls_back(2, order, detuning)
    linear = FastGrowthSettings(fallback_detuning=0.0, coincident_2n_fallback_detuning=0.0)
    point = fast_growth(crh3, kmh_to_ms(speed_kmh), diameter_mm / 1e3, order, family=2, wear_law=law, settings=linear)
    assert point.revolutions == 0
    assert abs(point.efolds_per_mm - reference) > _tolerance(reference)
    assert abs(point.efolds_per_mm - reference) < 0.2 * abs(reference)  # 16 %: the same class, but outside 10 %

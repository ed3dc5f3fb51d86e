"""family_growth_scenarios (every f2 scenario at once, the plan's evaluation) against family_growth at each
f2 alone: row for row the same growth and cumulative e-folds, bit for bit, for every family and class of
the shipped atlas's curves under a speed profile."""

from __future__ import annotations

import numpy as np
import pytest

from wheelmaint.atlas.reader import curves_for
from wheelmaint.fleet.diameter_growth import family_growth, family_growth_scenarios
from wheelmaint.fleet.speed import constant_speed
from wheelmaint.planning.evaluation import planning_grid
from wheelmaint.wear.curves import group_curves


@pytest.fixture(scope="module")
def atlas_groups(crh3):
    found = curves_for(crh3, [300.0], wear_law="paper", atlas="shipped")
    assert found.from_atlas == [300.0]
    return group_curves(found.at(300.0))


@pytest.mark.parametrize("family_index", [0, 1, 2])
def test_every_scenario_row_is_family_growth_at_its_f2(crh3, atlas_groups, family_index):
    curves = atlas_groups[family_index]
    grid = planning_grid(830.0, 920.0)[::7]  # every 7th point: ~3,000 points, a few orders of each family
    model_hz = curves[0].model_frequency_hz
    frequencies = model_hz * (1.0 + np.array([-0.02, -0.005, 0.0, 0.011, 0.03]))
    growth, cumulative = family_growth_scenarios(crh3, curves, grid, frequencies, profile=constant_speed())
    assert growth.shape == cumulative.shape == (frequencies.size, grid.size)
    for row, f in enumerate(frequencies):
        alone = family_growth(crh3, curves, grid, profile=constant_speed(), fixed_frequency_hz=float(f))
        np.testing.assert_array_equal(growth[row], alone.growth)
        np.testing.assert_array_equal(cumulative[row], alone.cumulative_efolds)
    assert np.isfinite(growth).any()  # the families grow somewhere on the grid at 300 km/h

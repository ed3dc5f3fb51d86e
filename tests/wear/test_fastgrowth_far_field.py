"""The fast solver away from the integer against time-domain runs more converged than the round-6 atlas
(issue 26, round 6): where the two disagreed at |k n - m| >= 0.01, the atlas was the one off.

The round-6 atlas was a time-domain build at ``round6_atlas`` (DOP853 at 4e-4 s, 43 um of wear per run);
since round 7 the shipped atlas is built by the fast solver, so these tests measure the wear runs at the
round-6 settings themselves (fixture ``round6_atlas``; the same figures: the wear-run code reproduces that
atlas's fingerprint).
Figures from ``bench/convergence.py --far-field`` (docs/model.md, "Fast growth from the linearised
limit cycle"; bench/README.md, "Issue 26, round 6: away from the integer").
"""

from __future__ import annotations

from dataclasses import replace

import pytest

from wheelmaint.units import kmh_to_ms
from wheelmaint.wear.evolution import _steps_per_revolution
from wheelmaint.wear.fastgrowth import FastGrowthSettings, fast_growth
from wheelmaint.wear.growth import measure_growth

NO_FALLBACK = FastGrowthSettings(fallback_detuning=0.0, coincident_2n_fallback_detuning=0.0)
# 230 km/h, energy law, family 3 (between), order 76: two neighbouring points of the atlas grid, either
# side of the diameter where the atlas's DOP853 step (4e-4 s, dividing a revolution) goes from 108 to 109
# steps per revolution
V230 = kmh_to_ms(230.0)
BEFORE_STEP_MM, AFTER_STEP_MM = 878.521006, 878.636646


def _atlas_growth(vehicle, round6, speed_kmh: float, law: str, family: int, order: int, diameter_mm: float) -> float:
    """The round-6 atlas's figure: its wear runs at its settings ``round6``."""
    settings = replace(round6, wear_law=law)
    point = measure_growth(
        vehicle, kmh_to_ms(speed_kmh), diameter_mm / 1e3, order, settings, family=family, use_cache=False
    )
    return point.efolds_per_mm


def _fast(vehicle, speed_ms: float, diameter_mm: float, order: int, family: int, law: str) -> float:
    point = fast_growth(vehicle, speed_ms, diameter_mm / 1e3, order, family=family, wear_law=law, settings=NO_FALLBACK)
    return point.efolds_per_mm


@pytest.mark.slow  # two wear-run points: about 3 s of one core
def test_the_family_3_offset_is_the_atlas_step_count_not_the_physics(crh3, round6_atlas):
    # the two points are 0.12 mm apart (k n - m = -0.03 and -0.02); the growth of a far-field point
    # barely moves over that, and the fast solver's does not; the atlas's jumps by 0.83 e-folds/mm
    # exactly where its step count per revolution changes
    steps = [
        _steps_per_revolution(crh3.replace(diameter=d / 1e3), V230, 4e-4)[0] for d in (BEFORE_STEP_MM, AFTER_STEP_MM)
    ]
    assert steps == [108, 109]
    fast = [_fast(crh3, V230, d, 76, 3, "energy") for d in (BEFORE_STEP_MM, AFTER_STEP_MM)]
    atlas = [_atlas_growth(crh3, round6_atlas, 230.0, "energy", 3, 76, d) for d in (BEFORE_STEP_MM, AFTER_STEP_MM)]
    assert fast[1] == pytest.approx(fast[0], rel=0.01)
    assert atlas[0] == pytest.approx(fast[0], rel=0.01)  # before the step the atlas agrees (-1.460 / -1.464)
    assert atlas[1] - atlas[0] < -0.5  # after it, -2.287


@pytest.mark.slow
def test_family_3_far_from_the_integer_matches_wear_runs_at_a_quarter_of_the_step(crh3, round6_atlas):
    # where the atlas jumped, a quarter of its step (432 steps per revolution) gives the fast figure:
    # -1.464 against -1.470 (the atlas: -2.287); the tolerance is the 10 % cut to 2 %
    settings = replace(round6_atlas, wear_law="energy", time_step_s=1e-4)
    refined = measure_growth(crh3, V230, AFTER_STEP_MM / 1e3, 76, settings, family=3, use_cache=False)
    fast = _fast(crh3, V230, AFTER_STEP_MM, 76, 3, "energy")
    assert fast == pytest.approx(refined.efolds_per_mm, rel=0.02)
    assert _atlas_growth(crh3, round6_atlas, 230.0, "energy", 3, 76, AFTER_STEP_MM) < refined.efolds_per_mm - 0.5


@pytest.mark.slow
def test_family_2_coincident_next_to_the_band_matches_wear_runs_of_half_the_wear(crh3, round6_atlas):
    # 160 km/h, energy law, order 72 = 2 x 36 at 2 n - m = -0.01 (the fundamental at n - 36 = -0.005
    # grows ~34 e-folds/mm there): the atlas's 43 um per run gives -19.4, half of it -9.59, the fast
    # solver -9.57; the figure depends on the wear per run, so the atlas's is outside the linear range
    v160, diameter_m = kmh_to_ms(160.0), 868.719017e-3
    atlas_settings = replace(round6_atlas, wear_law="energy")
    half = replace(atlas_settings, radial_wear_um=atlas_settings.radial_wear_um / 2)
    full_wear = measure_growth(crh3, v160, diameter_m, 72, atlas_settings, family=2, use_cache=False)
    half_wear = measure_growth(crh3, v160, diameter_m, 72, half, family=2, use_cache=False)
    fast = _fast(crh3, v160, diameter_m * 1e3, 72, 2, "energy")
    assert fast == pytest.approx(half_wear.efolds_per_mm, rel=0.05)
    assert abs(full_wear.efolds_per_mm - half_wear.efolds_per_mm) > 0.5 * abs(half_wear.efolds_per_mm)

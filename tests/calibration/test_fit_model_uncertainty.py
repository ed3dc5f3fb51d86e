"""The f2 fit's model uncertainty (issue 20, round 4): the reading of the lateral modal mass weighed in the
interval, and each wheelset's tread-wear-rate spread estimated jointly with f2.

Campaigns come from ``wheelmaint.calibration.campaign`` (the model's own growth along each wear path): a
crh3-modal campaign (lateral modal mass 325 kg, the modal atlas's curves) fitted under Table 1's reading
(1,627 kg), and campaigns whose wheelsets wear at their own rates. The rule that widens the interval is
checked on its own by property tests (milliseconds); the whole fits take 10-30 s each on a shared core.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from wheelmaint.atlas.store import shipped_atlas
from wheelmaint.calibration.campaign import synthetic_campaign
from wheelmaint.calibration.fitting import DECISIVE_LIKELIHOOD_RATIO, fit_frequency
from wheelmaint.calibration.measurements import Measurements
from wheelmaint.calibration.reading_check import reading_interval
from wheelmaint.fleet.speed import SpeedProfile
from wheelmaint.parameters import load_vehicle

PROFILE = SpeedProfile.uniform(1.0)
DECISIVE = math.log(DECISIVE_LIKELIHOOD_RATIO)


@pytest.fixture(scope="module")
def atlases():
    crh3, modal = load_vehicle("crh3"), load_vehicle("crh3-modal")
    found = shipped_atlas(crh3), shipped_atlas(modal)
    if None in found:
        pytest.skip("needs both shipped atlases")
    return crh3, modal, found[0], found[1]


# --- the rule that widens the interval for the other reading ------------------------------------------------------

half = st.floats(0.01, 2.0)
hz = st.floats(560.0, 610.0)


@given(value=hz, below=half, above=half, other=hz, other_half=st.tuples(half, half), ratio=st.floats(-400, 400))
def test_the_interval_covers_a_reading_the_data_do_not_exclude(value, below, above, other, other_half, ratio):
    fitted = (value, value - below, value + above)
    other_profile = (other - other_half[0], other + other_half[1])
    widened, excluded, covers = reading_interval(fitted, other, other_profile, ratio)
    assert excluded == (ratio <= -DECISIVE)
    # the other reading's own interval: its best f2 with the fit's half-widths, and its profile interval
    assert covers[0] <= min(other - below, other_profile[0]) + 1e-9
    assert covers[1] >= max(other + above, other_profile[1]) - 1e-9
    if excluded:
        assert widened is None
    else:  # widened to both readings' intervals, never narrowed
        low, high = widened if widened is not None else fitted[1:]
        assert low <= min(fitted[1], covers[0]) + 1e-9 and high >= max(fitted[2], covers[1]) - 1e-9
        assert low >= min(fitted[1], covers[0]) - 1e-9 and high <= max(fitted[2], covers[1]) + 1e-9


# --- a campaign grown under the modal reading, fitted under Table 1's ---------------------------------------------


@pytest.mark.slow
@pytest.mark.parametrize(("truth_hz", "levels"), [(593.9, (300.0,)), (576.5, (250.0, 300.0))])
def test_a_campaign_of_the_other_reading_widens_the_interval_to_cover_it(atlases, truth_hz, levels):
    """Grown with the crh3-modal curves, fitted with crh3's: the data prefer the modal reading decisively, the
    interval covers that reading's f2 and the truth, and is at least as wide as without the weighing."""
    crh3, modal, atlas, modal_atlas = atlases
    campaign = synthetic_campaign(
        modal, wheelsets=100, true_f2_hz=truth_hz, levels_kmh=levels, profile=PROFILE, atlas=modal_atlas, seed=5
    )
    fit = fit_frequency(campaign, crh3, atlas=atlas, profile=PROFILE, compare_laws=False, check=False)
    block = fit.reading
    assert block["weighed"] and block["other_reading"] == "crh3-modal" and block["other_lateral_modal_mass_kg"] == 325
    assert block["ln_likelihood_ratio_other_to_vehicle"] >= DECISIVE and not block["other_excluded"]
    assert "prefer 'crh3-modal' decisively" in block["verdict"]
    low, high = block["other_interval_hz"]
    assert fit.low_hz <= low + 1e-3 and fit.high_hz >= high - 1e-3
    assert fit.low_hz <= truth_hz <= fit.high_hz
    assert abs(block["other_fixed_frequency_hz"] - truth_hz) < 0.3  # the modal reading's own f2, near the truth
    alone = fit_frequency(
        campaign, crh3, atlas=atlas, profile=PROFILE, compare_laws=False, check=False, weigh_readings=False
    )
    assert alone.reading == {"weighed": False, "reason": "not asked for"}
    assert fit.low_hz <= alone.low_hz + 1e-9 and fit.high_hz >= alone.high_hz - 1e-9
    assert fit.value_hz == alone.value_hz  # the estimate stays the vehicle's own reading's


@pytest.mark.slow
def test_a_campaign_of_the_vehicles_reading_excludes_the_other(atlases):
    """Grown and fitted with crh3's curves: the modal reading is excluded and the interval is not widened."""
    crh3, _, atlas, _ = atlases
    campaign = synthetic_campaign(crh3, wheelsets=150, true_f2_hz=583.0, profile=PROFILE, atlas=atlas, seed=7)
    fit = fit_frequency(campaign, crh3, atlas=atlas, profile=PROFILE, compare_laws=False)
    assert fit.reading["other_excluded"] and not fit.reading["widened"]
    assert fit.reading["ln_likelihood_ratio_other_to_vehicle"] <= -DECISIVE
    assert not fit.interval["reading_widened"] and fit.low_hz <= 583.0 <= fit.high_hz


@pytest.mark.slow  # the only default test of the two readings' atlases, about 6 s of CPU (issue 24)
def test_a_vehicle_that_is_not_a_stated_reading_is_not_weighed(atlases):
    from wheelmaint.calibration.reading_check import other_reading

    crh3, modal, _, _ = atlases
    assert other_reading(crh3).name == "crh3-modal" and other_reading(modal).name == "crh3"
    from dataclasses import replace

    assert other_reading(replace(crh3, name="my-emu")) is None


# --- each wheelset's tread-wear rate ------------------------------------------------------------------------------


def _with_wear_rate_spread(campaign: Measurements, spread: float, seed: int) -> Measurements:
    """The campaign as if each wheelset wore at its own rate q (1 + spread z): the km reported is the km the
    nominal rate would need for the wear it had, K / (1 + spread z), so the fitter's path at the nominal rate
    is off by the wheelset's own factor."""
    rng = np.random.default_rng(seed)
    frame = campaign.frame.copy()
    factor = np.clip(1.0 + spread * rng.normal(0.0, 1.0, len(frame)), 0.3, None)
    frame["km_since_reprofile"] = np.round(frame["km_since_reprofile"].to_numpy(dtype=float) / factor)
    return Measurements(frame, campaign.amplitudes_db, campaign.units, None)


@pytest.mark.slow
def test_the_wear_rate_spread_is_estimated_with_its_interval(atlases):
    """A campaign whose wheelsets wear at rates 30 % apart: the spread's 90 % interval excludes 0 and f2 is
    covered; the same campaign at the nominal rate: the interval contains 0 (within the grid's resolution)."""
    crh3, _, atlas, _ = atlases
    grown = synthetic_campaign(crh3, wheelsets=200, true_f2_hz=584.0, profile=PROFILE, atlas=atlas, seed=11)
    spread = fit_frequency(
        _with_wear_rate_spread(grown, 0.3, 3), crh3, atlas=atlas, profile=PROFILE, compare_laws=False,
        weigh_readings=False,
    )  # fmt: skip
    found = spread.wear_rate_spread
    assert not found.get("fixed") and found["prior"] == [0.0, 0.45] and len(found["spreads"]) > 1
    assert found["low"] <= found["value"] <= found["high"] and found["low"] > 0.05, found
    assert spread.observation.wear_rate_spread == found["value"]
    assert spread.low_hz <= 584.0 <= spread.high_hz
    nominal = fit_frequency(grown, crh3, atlas=atlas, profile=PROFILE, compare_laws=False, weigh_readings=False)
    assert nominal.wear_rate_spread["low"] <= 0.1, nominal.wear_rate_spread
    assert nominal.low_hz <= 584.0 <= nominal.high_hz

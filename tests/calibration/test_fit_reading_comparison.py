"""fit-frequency --compare-reading: the campaign decides between the two readings of the lateral modal
mass (issue 28, item 3). The example campaign was made under Table 1's mass (preset crh3), the modal
one under 325 kg (preset crh3-modal); each must prefer its own reading decisively (ln LR > ln 100), and the
reading estimated from each must lie near the one it was made with."""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest

from wheelmaint.cli.app import main

REPO = Path(__file__).resolve().parents[2]


@pytest.mark.slow
@pytest.mark.integration
@pytest.mark.parametrize(
    ("campaign", "made_with"),
    [("example-measurements.csv", "crh3"), ("example-measurements-modal.csv", "crh3-modal")],
)
def test_each_campaign_prefers_the_reading_it_was_made_with(tmp_path, campaign, made_with):
    out = tmp_path / "fit"
    argv = ["fit-frequency", str(REPO / "data" / campaign), "--speed-variation-kmh", "1"]
    with pytest.raises(SystemExit) as info:
        main([*argv, "--compare-reading", "crh3-modal", "--out", str(out)])
    assert info.value.code == 0
    block = json.loads((out / "fit.json").read_text())["reading_comparison"]
    assert block["preferred"] == made_with
    other = "crh3" if made_with == "crh3-modal" else "crh3-modal"
    ratio = block["ln_likelihood"][made_with] - block["ln_likelihood"][other]
    assert ratio > math.log(block["decisive_ratio"])
    assert abs(block["best_fixed_frequency_hz"][made_with] - 581.0) < 0.5  # both campaigns: true f2 581 Hz
    # the reading estimated (the detuning stretch of Table 1's curves, profiled with f2): Table 1's campaign
    # contains stretch 1 in its 90 % interval. Issue 26, round 7: on the rebuilt atlases no stretch maps the
    # modal reading onto Table 1's (GROWTH_MAPS), so the stretch is not turned into a mass for either campaign
    # (a campaign made under 325 kg came out at about 1,540 kg: a confidently wrong mass), and says why
    estimate = block["stretch_estimate"]
    low, high = estimate["interval_90"]
    assert low <= estimate["estimate"] <= high and not estimate["interval_reaches_grid_edge"]
    if made_with == "crh3":
        assert low <= 1.0 <= high
    assert estimate["lateral_modal_mass_kg"] is None and estimate["lateral_modal_mass_interval_90_kg"] is None
    assert "no detuning stretch maps" in estimate["mass_from_stretch"]

"""The size of a planned campaign (calibration.fit_checks.check_planned_campaign), checked before the fit."""

from __future__ import annotations

import pytest

from wheelmaint.calibration.fit_checks import MAX_PLANNED_WHEELSETS, check_planned_campaign
from wheelmaint.errors import InputError


def test_a_planned_campaign_is_1_to_a_million_wheelsets():
    check_planned_campaign(None)
    check_planned_campaign(1)
    check_planned_campaign(MAX_PLANNED_WHEELSETS)
    for bad in (0, MAX_PLANNED_WHEELSETS + 1):
        with pytest.raises(InputError, match=r"^--plan-campaign must be 1\.\.1,000,000 wheelsets"):
            check_planned_campaign(bad)

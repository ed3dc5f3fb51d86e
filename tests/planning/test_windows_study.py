"""The windows command's library call: its settings are the keywords of compute_windows."""

from __future__ import annotations

import inspect

from wheelmaint.fleet.defaults import RiskThresholds
from wheelmaint.fleet.speed import SpeedProfile
from wheelmaint.planning.windows_study import WindowsSettings
from wheelmaint.planning.windows_table import compute_windows


def test_the_settings_are_compute_windows_keywords_and_pass_on_uncopied():
    settings = WindowsSettings(
        profile=SpeedProfile.uniform(5.0),
        thresholds=RiskThresholds(),
        new_diameter_mm=920.0,
        limit_diameter_mm=830.0,
        radial_wear_mm_per_10k_km=0.05,
        fixed_frequency_hz=590.0,
    )
    keywords = settings.keywords()
    parameters = inspect.signature(compute_windows).parameters
    assert set(keywords) <= set(parameters)
    assert all(parameters[name].kind is inspect.Parameter.KEYWORD_ONLY for name in keywords)
    # what is left to the study: where the curves come from (one CurveSource: atlas, workers, progress)
    assert set(parameters) - set(keywords) == {"vehicle", "speeds_kmh", "source"}
    assert keywords["profile"] is settings.profile and keywords["thresholds"] is settings.thresholds
    assert keywords["fixed_frequency_hz"] == 590.0 and keywords["wear_law"] == "paper"

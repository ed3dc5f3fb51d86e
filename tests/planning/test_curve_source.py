"""CurveSource: the atlas choice, workers and progress a planning study passes on as one argument."""

from __future__ import annotations

import dataclasses
import inspect

import numpy as np
import pytest

from wheelmaint.atlas.store import curves_for
from wheelmaint.planning import curve_source
from wheelmaint.planning.curve_source import CurveSource
from wheelmaint.planning.riskmap import risk_map
from wheelmaint.planning.windows_study import windows_study
from wheelmaint.planning.windows_table import compute_windows


def test_the_source_is_frozen_and_defaults_to_the_shipped_atlas_on_all_cores():
    source = CurveSource()
    assert (source.atlas, source.workers, source.progress) == ("shipped", None, None)
    with pytest.raises(dataclasses.FrozenInstanceError):
        source.workers = 2  # type: ignore[misc]


def test_curves_passes_atlas_workers_and_progress_on_to_curves_for(monkeypatch):
    seen: dict = {}

    def fake_curves_for(vehicle, speeds_kmh, **keywords):
        seen.update(keywords, vehicle=vehicle, speeds_kmh=speeds_kmh)
        return "curves"

    monkeypatch.setattr(curve_source, "curves_for", fake_curves_for)

    def progress(done: int, total: int) -> None:
        pass

    source = CurveSource(atlas=None, workers=3, progress=progress)
    assert source.curves("vehicle", [300.0], wear_law="energy", reference_diameter_m=0.875) == "curves"
    assert seen == {
        "vehicle": "vehicle",
        "speeds_kmh": [300.0],
        "wear_law": "energy",
        "atlas": None,
        "settings": None,
        "reference_diameter_m": 0.875,
        "workers": 3,
        "progress": progress,
    }


def test_curves_from_the_shipped_atlas_are_curves_for_the_same(crh3):
    ours = CurveSource().curves(crh3, [300.0], wear_law="paper", reference_diameter_m=0.875)
    theirs = curves_for(crh3, [300.0], wear_law="paper", atlas="shipped", reference_diameter_m=0.875)
    assert ours.note == theirs.note and ours.curves
    for c, d in zip(ours.curves, theirs.curves, strict=True):
        assert (c.family, c.order, c.source) == (d.family, d.order, d.source)
        np.testing.assert_array_equal(c.efolds_per_mm, d.efolds_per_mm)


@pytest.mark.parametrize(
    ("atlas", "expected"), [("shipped", "shipped"), ("fast", "shipped"), ("some.sqlite", "shipped"), (None, None)]
)
def test_a_compared_vehicle_reads_its_own_shipped_atlas_unless_the_study_measures(atlas, expected):
    source = CurveSource(atlas=atlas, workers=2)
    other = source.for_other_vehicle()
    assert other.atlas == expected and other.workers == 2 and other.progress is source.progress


@pytest.mark.parametrize("function", [risk_map, compute_windows, windows_study])
def test_the_studies_take_one_source_not_its_three_parts(function):
    parameters = inspect.signature(function).parameters
    assert parameters["source"].kind is inspect.Parameter.KEYWORD_ONLY
    assert parameters["source"].default == CurveSource()
    assert not {"atlas", "workers", "progress"} & set(parameters)

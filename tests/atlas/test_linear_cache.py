"""The linearised model's answers a plan from an atlas reads, cached on disk (wheelmaint.atlas.linear):
bit for bit what the model computes, keyed so that another parameter set or model version never reads
them, and a plan from the atlas's import chain without numba or scipy.optimize."""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from wheelmaint.analysis.stability import hopf_band, stability_at
from wheelmaint.atlas import linear
from wheelmaint.units import kmh_to_ms

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture
def fresh_cache(tmp_path, monkeypatch):
    """An empty cache directory and no answers remembered by this process."""
    monkeypatch.setenv("WHEELMAINT_CACHE_DIR", str(tmp_path))
    monkeypatch.setattr(linear, "_MEMORY", {})
    return tmp_path


def _forget(monkeypatch) -> None:
    """As a new process: only the files on disk remain."""
    monkeypatch.setattr(linear, "_MEMORY", {})


def _same_float(a: float, b: float) -> bool:
    return (math.isnan(a) and math.isnan(b)) or a == b


def test_the_hopf_band_is_the_models_bit_for_bit_computed_and_read_back(crh3, fresh_cache, monkeypatch):
    expected = hopf_band(crh3)
    assert expected is not None
    computed = linear.cached_hopf_band(crh3)
    files = list((fresh_cache / "linear").rglob("*.json"))
    assert len(files) == 1
    _forget(monkeypatch)
    read = linear.cached_hopf_band(crh3)
    for band in (computed, read):
        assert band == expected  # every field equal: the same bits, not within a tolerance


@settings(max_examples=15, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(speed_kmh=st.floats(min_value=20.0, max_value=450.0), diameter_mm=st.floats(min_value=830.0, max_value=920.0))
def test_the_lateral_mode_is_stability_at_bit_for_bit(crh3, fresh_cache, monkeypatch, speed_kmh, diameter_mm):
    wheel = crh3.replace(diameter=diameter_mm / 1e3)
    speed = kmh_to_ms(speed_kmh)
    result = stability_at(wheel, speed)
    first = linear.cached_lateral_mode(wheel, speed)
    _forget(monkeypatch)
    again = linear.cached_lateral_mode(wheel, speed)
    for frequency_hz, growth_rate in (first, again):
        assert _same_float(frequency_hz, result.frequency_hz)
        assert _same_float(growth_rate, result.growth_rate)


def test_another_parameter_set_never_reads_the_answer_of_one(crh3, fresh_cache):
    speed = kmh_to_ms(300.0)
    linear.cached_lateral_mode(crh3, speed)
    stiffer = crh3.replace(ky=crh3.ky * 1.3)
    assert linear.cached_lateral_mode(stiffer, speed) == (
        stability_at(stiffer, speed).frequency_hz,
        stability_at(stiffer, speed).growth_rate,
    )
    assert linear.cached_lateral_mode(stiffer, speed) != linear.cached_lateral_mode(crh3, speed)


def test_another_model_version_recomputes_rather_than_reading_the_cache(crh3, fresh_cache, monkeypatch):
    speed = kmh_to_ms(300.0)
    linear.cached_lateral_mode(crh3, speed)
    (path,) = (fresh_cache / "linear").rglob("*.json")
    entries = json.loads(path.read_text())
    entries[f"lateral_mode {speed!r}"] = [1.0, 2.0]  # what an older model would have left
    path.write_text(json.dumps(entries))
    _forget(monkeypatch)
    assert linear.cached_lateral_mode(crh3, speed) == (1.0, 2.0)  # this model version reads its own file
    from wheelmaint.wear import fingerprint

    monkeypatch.setattr(fingerprint, "model_version", lambda: "another-version")
    _forget(monkeypatch)
    result = stability_at(crh3, speed)
    assert linear.cached_lateral_mode(crh3, speed) == (result.frequency_hz, result.growth_rate)


@pytest.mark.parametrize("content", ["", "{not json", "[1, 2]"])
def test_a_damaged_cache_file_is_computed_again(crh3, fresh_cache, monkeypatch, content):
    linear.cached_hopf_band(crh3)
    (path,) = (fresh_cache / "linear").rglob("*.json")
    path.write_text(content)
    _forget(monkeypatch)
    assert linear.cached_hopf_band(crh3) == hopf_band(crh3)


def test_a_cache_that_cannot_be_written_still_answers(crh3, tmp_path, monkeypatch):
    blocker = tmp_path / "file"
    blocker.write_text("a file where the cache folder would be")
    monkeypatch.setenv("WHEELMAINT_CACHE_DIR", str(blocker))
    monkeypatch.setattr(linear, "_MEMORY", {})
    assert linear.cached_hopf_band(crh3) == hopf_band(crh3)


@pytest.mark.integration
def test_the_plan_commands_import_chain_loads_neither_numba_nor_scipy_optimize():
    """What ``wheelmaint plan`` imports before it reads the fleet (the planner, the report writer, the command)
    and what a plan from an atlas reads from the model (settings, curves, the band's type): no numba, no
    scipy.optimize, no Dask, no matplotlib (imported by the chart, when it is drawn)."""
    code = (
        "import sys\n"
        "import wheelmaint.cli.app, wheelmaint.cli.plan_commands, wheelmaint.planning.planner\n"
        "import wheelmaint.report.writer, wheelmaint.atlas.store, wheelmaint.laws.names\n"
        "from wheelmaint.wear.growth import GrowthSettings\n"
        "from wheelmaint.wear.evolution import WearSettings\n"
        "GrowthSettings(), WearSettings()\n"
        "heavy = [m for m in ('numba', 'scipy.optimize', 'dask', 'matplotlib') if m in sys.modules]\n"
        "print(','.join(heavy))\n"
    )
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, check=True)
    assert out.stdout.strip() == ""

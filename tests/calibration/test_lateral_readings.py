"""The readings of the lateral modal mass in a plan (risk.lateral_reading_weights) and the growth map."""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from conftest import synthetic_growth_table
from hypothesis import given, settings
from hypothesis import strategies as st

from wheelmaint.atlas import reader as atlas_reader
from wheelmaint.atlas.store import load_atlas, write_atlas
from wheelmaint.calibration.readings import GROWTH_MAPS, fit_growth_map
from wheelmaint.errors import InputError
from wheelmaint.fleet.loader import load_fleet
from wheelmaint.parameters import load_vehicle
from wheelmaint.planning.planner import plan_fleet

PRESETS = Path(__file__).resolve().parents[2] / "wheelmaint" / "presets"
STRETCH = 4.0  # the synthetic modal reading: the Table 1 shape 4 times wider in detuning

FLEET = """\
vehicle: crh3
atlas: ATLAS
speed_levels_kmh: [300]
fixed_frequency_hz: {value: 586.2, sd_hz: 0}
wheel: {new_diameter_mm: 920, limit_diameter_mm: 830}
wear: {radius_loss_mm_per_10k_km: 0.05}
risk: {lateral_reading_weights: WEIGHTS}
wheelsets:
  - {id: A-1, diameter_mm: 915.6, speed_kmh: 300, km_since_reprofile: 85000}
  - {id: A-2, diameter_mm: 870.0, speed_kmh: 300, km_since_reprofile: 1000}
"""


@pytest.fixture(scope="module")
def atlases(tmp_path_factory):
    """Synthetic atlases of both readings at 300 km/h (analytic curves; the modal one STRETCH times wider)."""
    folder = tmp_path_factory.mktemp("reading-atlases")
    table1, modal = load_vehicle("crh3"), load_vehicle("crh3-modal")
    a = write_atlas(folder / "crh3.sqlite", table1, synthetic_growth_table(table1, [300.0], laws=("paper",)))
    wide = synthetic_growth_table(modal, [300.0], laws=("paper",))
    shape = {1: (20.0, 0.05, 0.05), 2: (6.0, 0.01, 0.01), 3: (0.0, 0.0, 0.01)}
    for family, (peak, centre, width) in shape.items():
        rows = (wide["family"] == family) & np.isfinite(wide["efolds_per_mm"])
        d = wide.loc[rows, "nominal_detuning"]
        wide.loc[rows, "efolds_per_mm"] = peak * np.exp(-(((d - STRETCH * centre) / (STRETCH * width)) ** 2)) - 2.0
    b = write_atlas(folder / "crh3-modal-atlas.sqlite", modal, wide)
    return a, b


def _fleet(tmp_path, atlases, monkeypatch, weights: str):
    monkeypatch.setattr(atlas_reader, "_shipped_paths", lambda: [atlases[1].path])
    path = tmp_path / "fleet.yaml"
    path.write_text(FLEET.replace("ATLAS", str(atlases[0].path)).replace("WEIGHTS", weights))
    return path


def test_probabilities_integrate_over_the_readings(tmp_path, atlases, monkeypatch):
    # law of total probability: with weights 0.3 / 0.7 the probability of high growth at every diameter is
    # 0.3 x (Table 1 alone) + 0.7 x (modal alone)
    mixed = plan_fleet(load_fleet(_fleet(tmp_path, atlases, monkeypatch, "{crh3: 0.3, crh3-modal: 0.7}")), value=False)
    alone = plan_fleet(load_fleet(_fleet(tmp_path, atlases, monkeypatch, "{crh3: 1}")), value=False)
    modal_fleet = tmp_path / "modal.yaml"
    modal_fleet.write_text(
        FLEET.replace("vehicle: crh3", "vehicle: crh3-modal")
        .replace("ATLAS", str(atlases[1].path))
        .replace("risk: {lateral_reading_weights: WEIGHTS}\n", "")
    )
    modal = plan_fleet(load_fleet(modal_fleet), value=False)
    e_mixed, e_alone, e_modal = (r.evaluations[300.0] for r in (mixed, alone, modal))
    expected = 0.3 * e_alone.p_high_now + 0.7 * e_modal.p_high_now
    assert e_mixed.p_high_now == pytest.approx(expected, abs=1e-9)
    assert {s.reading for s in e_mixed.scenarios} == {"", "crh3-modal"}
    # the reading adds width: every window's share from it lies in [0, width], and the wider reading adds some
    w = mixed.windows
    assert (
        (w["width_from_lateral_readings_mm"] >= 0)
        & (w["width_from_lateral_readings_mm"] <= w["window_width_mm"] + 1e-9)
    ).all()
    assert w["width_from_lateral_readings_mm"].max() > 1.0
    assert (alone.windows["width_from_lateral_readings_mm"] == 0).all()


@pytest.mark.parametrize(
    "weights, pattern",
    [
        ("{crh3: 0, crh3-modal: 1}", r"must give the fleet's vehicle 'crh3' a weight above zero"),
        ("{crh3: 1, crh9: 1}", r"lateral_reading_weights.*unknown vehicle preset 'crh9'"),
        ("{crh3: 1, crh3-modal: -1}", r"risk.lateral_reading_weights.crh3-modal must be >= 0|must be > 0"),
        ("{crh3: 1, OTHER: 1}", r"differs from the fleet's vehicle 'crh3' in wheel_load_kN"),
    ],
)
def test_a_bad_reading_is_one_line_naming_the_field(tmp_path, atlases, monkeypatch, weights, pattern):
    other = tmp_path / "heavier.yaml"
    text = Path(load_vehicle("crh3").origin).read_text(encoding="utf-8")
    text = text.replace("wheel_load_kN: {value: 80.0", "wheel_load_kN: {value: 90.0")
    other.write_text(text.replace("name: crh3", "name: heavier"))
    path = _fleet(tmp_path, atlases, monkeypatch, weights.replace("OTHER", str(other)))
    with pytest.raises(InputError) as info:
        load_fleet(path)
    message = str(info.value)
    assert "\n" not in message and str(path) in message
    assert re.search(pattern, message), message


@settings(max_examples=30, deadline=None)
@given(st.floats(1.5, 6.0), st.floats(0.5, 2.0))
def test_the_growth_map_recovers_a_stretch_and_an_amplitude(stretch, amplitude):
    # a Table-1-like curve (negative below the integer, a narrow positive band above it), stretched and scaled
    d_ref = np.linspace(-0.5, 0.5, 401)
    g_ref = 20.0 * np.exp(-(((d_ref - 0.03) / 0.03) ** 2)) - 10.0 * np.exp(-(((d_ref + 0.03) / 0.03) ** 2)) - 1.0
    d = np.array([-0.1, -0.03, -0.01, 0.01, 0.02, 0.03, 0.05, 0.1, 0.15, 0.2])
    g = amplitude * np.interp(d / stretch, d_ref, g_ref)
    s, a, rms, plain, plain_rms = fit_growth_map(d_ref, g_ref, d, g)
    assert s == pytest.approx(stretch, abs=0.02)
    assert a == pytest.approx(amplitude, rel=0.02)
    assert rms < 0.05 * amplitude * 20.0
    assert plain_rms >= rms


@pytest.mark.slow
@pytest.mark.parametrize("truth", ["crh3", "crh3-modal"])
def test_a_campaign_prefers_the_reading_it_was_made_under(atlases, truth):
    # a synthetic campaign grown by one reading's curves: the other reading's curves explain it worse,
    # decisively, whichever reading made it; f2 comes out the same under both (the width identifies my)
    from wheelmaint.calibration.campaign import synthetic_campaign
    from wheelmaint.calibration.readings import reading_log_likelihoods
    from wheelmaint.fleet.speed import SpeedProfile

    paths = {"crh3": atlases[0].path, "crh3-modal": atlases[1].path}
    readings = {name: load_vehicle(name) for name in paths}
    campaign = synthetic_campaign(
        readings[truth], wheelsets=150, levels_kmh=(300.0,), atlas=paths[truth], seed=7, true_f2_hz=584.0
    )
    result = reading_log_likelihoods(campaign, readings, profile=SpeedProfile.uniform(1.0), atlas=paths)
    assert result.preferred == truth
    assert abs(result.ln_likelihood_ratio["crh3-modal"]) >= np.log(100.0)
    assert result.best_fixed_frequency_hz["crh3"] == pytest.approx(584.0, abs=1.5)
    assert result.as_dict()["wheelsets"] == result.wheelsets > 100


@pytest.mark.parametrize("recorded", GROWTH_MAPS, ids=lambda m: f"{m.reading}-{m.speed_kmh:g}")
def test_the_recorded_growth_maps_are_those_of_the_shipped_atlases(recorded):
    # the two shipped atlases' tables (read directly: the figures are data, whichever code reads them)
    reference = load_atlas(PRESETS / "crh3-atlas.sqlite").table
    other = load_atlas(PRESETS / f"{recorded.reading}-atlas.sqlite").table

    def curve(table):
        at = table[
            (table["speed_kmh"] == recorded.speed_kmh)
            & (table["wear_law"] == "paper")
            & (table["family"] == recorded.family)
        ].sort_values("nominal_detuning")
        return at["detuning"].to_numpy(), at["efolds_per_mm"].to_numpy()

    s, a, rms, plain, plain_rms = fit_growth_map(*curve(reference), *curve(other))
    assert (s, a, rms, plain, plain_rms) == pytest.approx(
        (recorded.stretch, recorded.amplitude, recorded.rms_efolds_per_mm, recorded.amplitude_only,
         recorded.amplitude_only_rms_efolds_per_mm), abs=0.006
    )  # fmt: skip
    assert load_vehicle(recorded.reading).my == recorded.lateral_modal_mass_kg


@pytest.mark.slow  # about 3 s of CPU: the windows of two readings (issue 24: the default run under 90 s)
def test_windows_command_compares_the_readings_side_by_side(atlases, monkeypatch, capsys, tmp_path):
    from wheelmaint.cli.app import main

    monkeypatch.setattr(atlas_reader, "_shipped_paths", lambda: [atlases[1].path])
    out = tmp_path / "w"
    argv = ["windows", "--speed-kmh", "300", "--fixed-frequency-hz", "586.2", "--atlas", str(atlases[0].path)]
    with pytest.raises(SystemExit) as info:
        main(argv + ["--compare-vehicle", "crh3-modal", "--no-sensitivity", "--out", str(out), "--json"])
    assert info.value.code == 0, capsys.readouterr().err
    table = pd.read_csv(out / "windows_by_reading.csv")
    assert set(zip(table["vehicle"], table["reading_rank"], strict=True)) == {("crh3", 0), ("crh3-modal", 1)}
    assert set(table["lateral_modal_mass_kg"]) == {1627.0, 325.0}
    own = pd.read_csv(out / "windows.csv")
    assert len(table[table["vehicle"] == "crh3"]) == len(own)
    width = table.groupby("vehicle")["window_width_mm"].sum()
    assert width["crh3-modal"] > 2.0 * width["crh3"]  # the wider synthetic reading
    payload = json.loads(capsys.readouterr().out)
    assert len(payload["windows_by_reading"]) == len(table)


# --- one ratio between readings (round 8): the comparison and the fit's own weighing are one statistic ---------


def _small_campaign(atlas_path, vehicle):
    from wheelmaint.calibration.campaign import synthetic_campaign

    return synthetic_campaign(vehicle, wheelsets=60, levels_kmh=(300.0,), atlas=atlas_path, seed=3, true_f2_hz=584.0)


@pytest.fixture(scope="module")
def scaled_atlas(atlases, tmp_path_factory):
    """Table 1's synthetic curves times 0.8: a reading that differs from Table 1's by a growth amplitude alone."""
    table1 = load_vehicle("crh3")
    table = load_atlas(atlases[0].path).table.copy()
    table["efolds_per_mm"] = 0.8 * table["efolds_per_mm"]
    return write_atlas(tmp_path_factory.mktemp("scaled") / "scaled.sqlite", table1, table)


@pytest.mark.slow
def test_a_reading_that_is_a_growth_amplitude_apart_is_not_told_apart(atlases, scaled_atlas):
    # analytic limit: the growth scale is profiled, so curves 0.8 x Table 1's (the scale 1.25 x the fit's, on
    # the profiled scale grid) explain the campaign as well as Table 1's: ln LR 0 to within the scale grid's
    # pilot choice. Holding the other reading's scale at the first's fit (the comparison before round 8) gave
    # it a large deficit; a reading of another width (the synthetic modal one) stays decisively apart
    from wheelmaint.calibration.readings import reading_log_likelihoods
    from wheelmaint.fleet.speed import SpeedProfile

    crh3 = load_vehicle("crh3")
    campaign = _small_campaign(atlases[0].path, crh3)
    readings = {"crh3": crh3, "scaled": crh3, "crh3-modal": load_vehicle("crh3-modal")}
    paths = {"crh3": atlases[0].path, "scaled": scaled_atlas.path, "crh3-modal": atlases[1].path}
    result = reading_log_likelihoods(campaign, readings, profile=SpeedProfile.uniform(1.0), atlas=paths, estimate=False)
    assert abs(result.ln_likelihood_ratio["scaled"]) < 0.5
    assert result.best_fixed_frequency_hz["scaled"] == result.best_fixed_frequency_hz["crh3"]
    assert result.ln_likelihood_ratio["crh3-modal"] <= -np.log(100.0)


@pytest.mark.slow
def test_the_comparison_is_the_fits_own_weighing(atlases, monkeypatch):
    # the fit weighs the campaign under the other stated reading itself (fit.reading); the comparison computed
    # on its own (no fit given) must give the same ratio and f2, and given the fit it reuses the fit's numbers
    from wheelmaint.calibration.fitting import fit_frequency
    from wheelmaint.calibration.readings import reading_log_likelihoods
    from wheelmaint.fleet.speed import SpeedProfile

    monkeypatch.setattr(atlas_reader, "_shipped_paths", lambda: [atlases[1].path])
    crh3, modal = load_vehicle("crh3"), load_vehicle("crh3-modal")
    campaign = _small_campaign(atlases[1].path, modal)
    profile = SpeedProfile.uniform(1.0)
    fit = fit_frequency(campaign, crh3, atlas=atlases[0].path, profile=profile, compare_laws=False, check=False)
    weighed = fit.reading
    assert weighed["weighed"] and weighed["other_reading"] == "crh3-modal"
    readings = {"crh3": crh3, "crh3-modal": modal}
    paths = {"crh3": atlases[0].path, "crh3-modal": "shipped"}
    alone = reading_log_likelihoods(campaign, readings, profile=profile, atlas=paths, estimate=False)
    assert alone.ln_likelihood_ratio["crh3-modal"] == pytest.approx(
        weighed["ln_likelihood_ratio_other_to_vehicle"], abs=1e-3
    )
    assert alone.best_fixed_frequency_hz["crh3-modal"] == pytest.approx(weighed["other_fixed_frequency_hz"], abs=1e-9)
    reused = reading_log_likelihoods(campaign, readings, profile=profile, atlas=paths, estimate=False, fit=fit)
    block = reused.as_dict()
    assert block["ln_likelihood_ratio_to_first"]["crh3-modal"] == weighed["ln_likelihood_ratio_other_to_vehicle"]
    assert block["ln_likelihood"]["crh3"] == alone.as_dict()["ln_likelihood"]["crh3"]
    assert block["preferred"] == alone.preferred == "crh3-modal"


def test_a_fit_made_for_another_question_is_refused(crh3):
    """reading_log_likelihoods reuses the figures of a fit passed to it: only a fit of the same wear law, tread
    wear and first reading may be reused."""
    import dataclasses

    from wheelmaint.calibration.fit_result import FrequencyFit
    from wheelmaint.calibration.readings import _check_fit_matches
    from wheelmaint.errors import InputError

    empty = pd.DataFrame()
    fit = FrequencyFit(
        586.0, 585.0, 587.0, 0.6, 586.2, "paper", empty, empty, empty, reading={"vehicle_reading": "crh3"}
    )
    _check_fit_matches(fit, crh3, "paper", fit.radius_loss_mm_per_10k_km)  # the same question: accepted
    with pytest.raises(InputError, match="under the 'paper' wear law, not 'energy'"):
        _check_fit_matches(fit, crh3, "energy", fit.radius_loss_mm_per_10k_km)
    with pytest.raises(InputError, match="mm of tread wear per 10,000 km"):
        _check_fit_matches(fit, crh3, "paper", 2 * fit.radius_loss_mm_per_10k_km)
    with pytest.raises(InputError, match="made under 'crh3', not the first reading 'other'"):
        _check_fit_matches(fit, dataclasses.replace(crh3, name="other"), "paper", fit.radius_loss_mm_per_10k_km)

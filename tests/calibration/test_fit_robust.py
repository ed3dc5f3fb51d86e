"""The f2 fit on campaigns it was not made with: the observation model estimated from the data, the
interval's parts, the refusals of campaigns without signal, the checks the fit makes of itself.

Unit tests of :mod:`wheelmaint.calibration.observation` and :mod:`wheelmaint.calibration.fit_checks` run on
arrays drawn here (seconds). The whole-fit tests use the shipped atlas (skipped without it); the
robustness against an independent generator is ``bench/fit_robust.py``'s.
"""

from __future__ import annotations

import json
from dataclasses import replace
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from wheelmaint.atlas.store import shipped_atlas
from wheelmaint.calibration.fit_checks import (
    bootstrap_frequencies,
    campaign_sizing,
    growth_scale_summary,
    planned_half_width_hz,
    predictive_check,
    profile_shape,
)
from wheelmaint.calibration.fitting import fit_frequency
from wheelmaint.calibration.measurements import Measurements, read_measurements
from wheelmaint.calibration.observation import PRIORS, ObservationModel, estimate_observation
from wheelmaint.cli.app import main
from wheelmaint.errors import InputError
from wheelmaint.fleet.speed import SpeedProfile

ROOT = Path(__file__).resolve().parents[2]
EXAMPLE = ROOT / "data" / "example-measurements.csv"


def _efolds(rng: np.random.Generator, rows: int = 400, orders: int = 40):
    """E and drawdown like a campaign's: most orders quiet, a few grown, some grown and worn back."""
    efolds = np.zeros((rows, orders))
    drawdown = np.zeros((rows, orders))
    grown = rng.random((rows, orders)) < 0.08
    efolds[grown] = rng.uniform(-3.0, 6.0, grown.sum())
    worn = grown & (rng.random((rows, orders)) < 0.3)
    drawdown[worn] = rng.uniform(0.0, 2.0, worn.sum())
    return efolds, drawdown


# --- the observation model's estimate ---------------------------------------------------------------------------


@pytest.mark.parametrize(
    "truth",
    [
        ObservationModel(roughness_mean_db=-12.0, noise_sd_db=1.0, floor_db=-22.0, growth_scale=0.8),
        ObservationModel(roughness_mean_db=0.0, roughness_sd_db=3.0, noise_sd_db=3.0, floor_db=-8.0, growth_scale=1.2),
    ],
)
def test_the_estimate_recovers_the_model_that_drew_the_amplitudes(truth):
    """Amplitudes drawn from the likelihood itself at known e-folds: the estimate, started from the package's
    defaults, recovers roughness level and noise to 0.3 dB, the floor to 1 dB and the growth scale to 0.06, and
    each within 4 of its own standard errors."""
    rng = np.random.default_rng(7)
    efolds, drawdown = _efolds(rng)
    y = np.round(truth.predictive(efolds, drawdown, rng), 1)
    found, report = estimate_observation(y, efolds, drawdown, ObservationModel())
    assert abs(found.roughness_mean_db - truth.roughness_mean_db) < 0.3
    assert abs(found.noise_sd_db - truth.noise_sd_db) < 0.3
    assert abs(found.floor_db - truth.floor_db) < 1.0
    assert abs(found.growth_scale - truth.growth_scale) < 0.06
    for name in ("roughness_mean_db", "growth_scale"):
        entry = report["parameters"][name]
        assert entry["sd"] is not None and abs(entry["value"] - getattr(truth, name)) < 4.0 * entry["sd"] + 0.01
    assert report["parameters"]["floor_db"]["prior"] == list(PRIORS["floor_db"][:2])


def test_an_estimate_stays_within_its_prior_and_says_when_it_sits_on_a_bound():
    """Amplitudes with no outliers at all: the outlier share goes to its prior's lower bound and says so."""
    rng = np.random.default_rng(2)
    efolds, drawdown = _efolds(rng, rows=200)
    y = ObservationModel(outlier_fraction=1e-9).predictive(efolds, drawdown, rng)
    found, report = estimate_observation(y, efolds, drawdown, ObservationModel(), errors=False)
    low, high, _ = PRIORS["outlier_fraction"]
    assert low <= found.outlier_fraction <= high
    assert report["parameters"]["outlier_fraction"]["at_bound"]


@settings(max_examples=25, deadline=None)
@given(scale=st.floats(0.5, 2.0), efolds=st.floats(-4.0, 8.0))
def test_the_growth_scale_multiplies_the_efolds(scale, efolds):
    """ln p(y | E) with growth scale s is ln p(y | s E) with scale 1: the scale is a multiplier on the curves."""
    y = np.linspace(-40.0, 50.0, 181)
    scaled = ObservationModel(growth_scale=scale).log_likelihood(y, efolds, 0.5)
    plain = ObservationModel().log_likelihood(y, scale * efolds, scale * 0.5)
    np.testing.assert_allclose(scaled, plain, rtol=1e-12, atol=1e-12)


# --- the fit's own checks ---------------------------------------------------------------------------------------


def _bumps(grid: np.ndarray, centres: list[float], wheelsets: int, width: float = 0.3) -> np.ndarray:
    """(1 x wheelsets x f2) ln L: wheelset i peaks at centres[i % len(centres)] with curvature 1 / width^2."""
    rows = [-0.5 * ((grid - centres[i % len(centres)]) / width) ** 2 for i in range(wheelsets)]
    return np.array(rows)[None, :, :]


def test_the_bootstrap_of_one_peak_is_smooth_and_of_two_is_multimodal():
    grid = np.round(np.arange(575.0, 585.0, 0.05), 3)
    one = _bumps(grid, [580.0], 200)
    boot, _ = bootstrap_frequencies(one, grid)
    ll = one[0].sum(axis=0)
    assert profile_shape(grid, ll, boot, (579.9, 580.1), 580.0)["verdict"] == "smooth"
    # two sub-fleets, equally many, each wheelset's ln L bounded below (an outlier share): the maximum jumps
    two = np.log(0.05 + np.exp(_bumps(grid, [578.0, 582.0], 200)))
    boot, _ = bootstrap_frequencies(two, grid)
    ll = two[0].sum(axis=0)
    shape = profile_shape(grid, ll, boot, (579.9, 580.1), float(grid[np.argmax(ll)]))
    assert shape["verdict"] == "multimodal" and len(shape["bootstrap_clusters"]) >= 2


def test_the_bootstrap_spread_matches_the_spread_of_the_wheelsets_peaks():
    """Wheelsets whose peaks scatter by 1 Hz about 580 Hz (a misspecified model): each profile is 0.3 Hz wide,
    but the estimate's sd is 1 / sqrt(400) Hz = 0.05 Hz, which the bootstrap finds (within 30 %)."""
    rng = np.random.default_rng(4)
    grid = np.round(np.arange(575.0, 585.0, 0.01), 3)
    centres = list(580.0 + rng.normal(0.0, 1.0, 400))
    boot, _ = bootstrap_frequencies(_bumps(grid, centres, 400), grid)
    assert 0.035 < float(np.std(boot)) < 0.065


def test_the_growth_scale_profile_gives_its_chi_squared_interval():
    scales = np.linspace(0.6, 1.4, 17)
    ll = -0.5 * ((scales - 1.0) / 0.1) ** 2  # sd 0.1: 90 % interval 1 +- 0.1645
    found = growth_scale_summary(scales, ll, 0.5 * 1.6448536**2)
    assert found["value"] == pytest.approx(1.0)
    assert found["low"] == pytest.approx(1.0 - 0.1645, abs=0.01) and found["high"] == pytest.approx(1.1645, abs=0.01)
    assert not found["at_scan_edge"]


def test_campaign_sizing_follows_one_over_root_n_and_stops_at_the_systematic_part():
    info = pd.DataFrame({"speed_kmh": [300.0] * 100, "diameter_mm": np.linspace(840, 910, 100), "information": 1.0})
    sizing = campaign_sizing(100, 0.6, 0.2, info, targets_hz=(0.1, 0.3))
    unreachable, reachable = sizing["targets"]
    assert not unreachable["reachable"]
    assert reachable["wheelsets_like_these"] == int(np.ceil(100 * 0.6**2 / (0.3**2 - 0.2**2)))
    planned = planned_half_width_hz(sizing, reachable["wheelsets_like_these"])
    assert planned["half_width_like_these_hz"] == pytest.approx(0.3, abs=0.005)
    assert planned_half_width_hz(sizing, 10**6)["half_width_like_these_hz"] == pytest.approx(0.2, abs=0.005)


def test_the_predictive_check_of_the_models_own_draws_lands_in_its_band():
    rng = np.random.default_rng(9)
    efolds, drawdown = _efolds(rng, rows=300, orders=30)
    model = ObservationModel()
    y = model.predictive(efolds, drawdown, rng)
    speeds = np.where(np.arange(300) % 2 == 0, 300.0, 250.0)
    table, summary = predictive_check(model, y, efolds, drawdown, speeds)
    assert len(table) == 60 and summary["cells"] == 60
    assert summary["share_outside"] <= 0.3  # 10 % expected
    biased = predictive_check(model, y + 3.0, efolds, drawdown, speeds)[1]  # a 3 dB calibration error
    assert biased["share_outside"] > 0.8


# --- refusals of campaigns without signal --------------------------------------------------------------------------


@pytest.fixture(scope="module")
def atlas(crh3):
    found = shipped_atlas(crh3)
    if found is None:
        pytest.skip("needs the shipped atlas")
    return found


def _like_example(amplitudes: np.ndarray) -> Measurements:
    example = read_measurements(EXAMPLE)
    frame = example.frame.copy()
    return Measurements(frame, amplitudes, example.units, None)


def _fit(crh3, atlas, measurements, **options):
    return fit_frequency(
        measurements, crh3, atlas=atlas, profile=SpeedProfile.uniform(1.0), compare_laws=False, **options
    )


@pytest.mark.slow
def test_pure_lathe_roughness_is_refused_as_no_signal(crh3, atlas):
    rng = np.random.default_rng(1)
    shape = read_measurements(EXAMPLE).amplitudes_db.shape
    with pytest.raises(InputError, match="no signal to fit f2"):
        _fit(crh3, atlas, _like_example(np.round(rng.normal(-6.0, 5.0, shape), 1)))


def test_a_campaign_with_every_amplitude_equal_is_refused(crh3, atlas):
    shape = read_measurements(EXAMPLE).amplitudes_db.shape
    with pytest.raises(InputError, match="no signal to fit f2: every amplitude is the same"):
        _fit(crh3, atlas, _like_example(np.full(shape, -6.0)))


@pytest.mark.slow
def test_a_campaign_read_at_the_floor_is_refused(crh3, atlas):
    """A device whose floor (+10 dB re 1 um) hides every polygon: only the floor and its noise are read."""
    rng = np.random.default_rng(3)
    shape = read_measurements(EXAMPLE).amplitudes_db.shape
    with pytest.raises(InputError, match="no signal to fit f2"):
        _fit(crh3, atlas, _like_example(np.round(10.0 + rng.normal(0.0, 1.0, shape), 1)))


@pytest.mark.slow
@pytest.mark.integration
def test_a_plan_whose_campaign_fit_is_refused_is_refused(tmp_path, capsys):
    """fixed_frequency_from naming a campaign without signal: the plan exits 2 with the fit's reason."""
    rng = np.random.default_rng(5)
    example = read_measurements(EXAMPLE)
    campaign = tmp_path / "noise.csv"
    table = example.file_table()
    orders = [c for c in table.columns if c.startswith("order_")]
    table[orders] = np.round(rng.normal(-6.0, 5.0, (len(table), len(orders))), 1)
    table.to_csv(campaign, index=False)
    fleet = (ROOT / "configs" / "fleet-example-calibrated.yaml").read_text(encoding="utf-8")
    fleet = fleet.replace("../data/example-measurements.csv", str(campaign))
    for name in ("../data/fleet-example-wheelsets.csv",):
        fleet = fleet.replace(name, str(ROOT / "data" / "fleet-example-wheelsets.csv"))
    path = tmp_path / "fleet.yaml"
    path.write_text(fleet, encoding="utf-8")
    with pytest.raises(SystemExit) as info:
        main(["plan", str(path), "--out", str(tmp_path / "report")])
    assert info.value.code == 2
    assert "no signal to fit f2" in capsys.readouterr().err
    assert not (tmp_path / "report").exists()


# --- the example campaign ------------------------------------------------------------------------------------------


@pytest.mark.slow
@pytest.mark.integration
def test_the_example_campaign_reports_estimates_checks_and_sizing(tmp_path, capsys):
    """The shipped campaign (true f2 581 Hz): 581 Hz in the interval, every estimate with its prior, the growth
    scale with its interval, the predictive check per level and order, and the campaign's sizing."""
    out = tmp_path / "fit"
    with pytest.raises(SystemExit) as info:
        main(["fit-frequency", str(EXAMPLE), "--speed-variation-kmh", "1", "--out", str(out), "--json",
              "--plan-campaign", "600"])  # fmt: skip
    assert info.value.code in (0, None)
    result = json.loads(capsys.readouterr().out)
    assert result["fixed_frequency_low_hz"] <= 581.0 <= result["fixed_frequency_high_hz"]
    assert result["fixed_frequency_high_hz"] - result["fixed_frequency_low_hz"] < 1.0
    for name, entry in result["observation_estimates"]["parameters"].items():
        low, high = entry["prior"]
        assert low <= entry["value"] <= high, name
    scale = result["growth_scale"]
    assert scale["low"] <= scale["value"] <= scale["high"] and 0.6 < scale["value"] < 1.4
    assert result["profile_shape"]["verdict"] in ("smooth", "rugged")
    assert result["signal"]["ln_likelihood_ratio_to_no_growth"] > 100
    ppc = pd.read_csv(out / "predictive_check.csv")
    assert set(ppc["speed_kmh"]) == {250.0, 300.0} and ppc["order"].max() == 60
    assert result["predictive_check"]["share_outside"] < 0.3
    assert result["campaign_sizing"]["targets"][1]["half_width_hz"] == 0.3
    planned = result["campaign_sizing"]["planned"]
    assert planned["wheelsets"] == 600 and planned["half_width_like_these_hz"] < (
        result["fixed_frequency_high_hz"] - result["fixed_frequency_low_hz"]
    )
    assert (out / "fit.json").exists()


def test_fixed_growth_scale_is_held(crh3, atlas):
    """growth_scale given: held, not estimated (what ln_likelihood_at_growth_scale uses)."""
    example = read_measurements(EXAMPLE)
    result = _fit(crh3, atlas, example, growth_scale=1.1, check=False)
    assert result.growth_scale.get("fixed") and result.observation.growth_scale == 1.1
    assert "growth_scale" not in result.estimates["parameters"]
    assert replace(result.observation, growth_scale=1.0).growth_scale == 1.0


# --- the device's runout export ------------------------------------------------------------------------------------


def _runout_rows(ident: str, radius: np.ndarray, angles: np.ndarray) -> list[str]:
    return [f"{ident},2026-03-02,870.0,300,120000,{a:.4f},{r:.6f}" for a, r in zip(angles, radius, strict=True)]


def _write_runout(path: Path, rows: list[str]) -> Path:
    header = "wheelset_id,measured_on,diameter_mm,speed_kmh,km_since_reprofile,angle_deg,radius_um"
    path.write_text("\n".join([header, *rows]) + "\n", encoding="utf-8")
    return path


@settings(max_examples=20, deadline=None)
@given(
    order=st.integers(1, 40),
    amplitude=st.floats(0.01, 200.0),
    phase=st.floats(0.0, 6.28),
    samples=st.sampled_from([128, 180, 360, 1024]),
)
def test_the_fft_gives_the_peak_amplitude_of_each_order(order, amplitude, phase, samples):
    """r = 5 um eccentricity-free offset + a cos(k theta + phi) + 0.1 um at order 3: order k reads 20 log10 a."""
    from wheelmaint.calibration.runout import order_amplitudes_db

    theta = 2.0 * np.pi * np.arange(samples) / samples
    r = 5.0 + amplitude * np.cos(order * theta + phase) + (0.1 * np.cos(3 * theta) if order != 3 else 0.0)
    db = order_amplitudes_db(r)
    assert db.size == samples // 2 - 1
    assert db[order - 1] == pytest.approx(20.0 * np.log10(amplitude), abs=1e-6)
    if order != 3:
        assert db[2] == pytest.approx(-20.0, abs=1e-6)


def test_a_runout_export_is_read_as_measurements(tmp_path):
    from wheelmaint.calibration.runout import read_runout

    theta = np.arange(360) * 1.0
    rows = []
    for i, k in enumerate((20, 22)):
        rows += _runout_rows(f"W{i}", 3.0 * np.cos(np.radians(k * theta)), theta)
    found = read_runout(_write_runout(tmp_path / "runout.csv", rows))
    assert len(found) == 2 and found.n_orders == 179
    assert found.amplitudes_db[0, 19] == pytest.approx(20.0 * np.log10(3.0), abs=0.01)
    assert found.amplitudes_db[1, 21] == pytest.approx(20.0 * np.log10(3.0), abs=0.01)
    assert list(found.lines) == [2, 362]


@pytest.mark.parametrize(
    ("change", "message"),
    [
        (lambda a: np.delete(a, 100), r"runout.csv:\d+: angle_deg: .* not equally spaced over 360 deg \(359 samples"),
        (lambda a: np.where(a == 100.0, 100.5, a), r"runout.csv:\d+: angle_deg: .* this one at 100.5 deg"),
        (lambda a: a[:30], r"30 samples, at least 42 equally spaced are needed"),
    ],
)
def test_uneven_or_missing_samples_are_refused_with_a_reason(tmp_path, change, message):
    from wheelmaint.calibration.runout import read_runout

    theta = change(np.arange(360) * 1.0)
    path = _write_runout(tmp_path / "runout.csv", _runout_rows("W0", np.cos(np.radians(20 * theta)), theta))
    with pytest.raises(InputError, match=message):
        read_runout(path)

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
    modes = result["observation_estimates"]["floor_mode"]
    assert modes["preferred"] in ("hard", "power") and set(modes["ln_likelihood"]) == {"hard", "power"}
    assert result["observation_model"]["floor_mode"] == modes["preferred"]
    spread = result["wear_rate_spread"]
    assert spread["prior"] == [0.0, 0.45] and spread["low"] <= spread["value"] <= spread["high"]
    nuisance = result["interval"]["nuisance_profile"]
    assert nuisance["applied"] and min(nuisance["ln_likelihood_gain"]) >= 0.0
    proper, partial = nuisance["proper_profile_interval_hz"], nuisance["partial_profile_interval_hz"]
    assert proper[0] <= partial[0] + 0.05 and proper[1] >= partial[1] - 0.05  # re-optimising never narrows much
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


@pytest.mark.slow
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


# --- the floor's two modes ---------------------------------------------------------------------------------------


@settings(max_examples=25, deadline=None)
@given(
    mean=st.floats(-25.0, 15.0),
    floor=st.floats(-30.0, 0.0),
    roughness_sd=st.floats(1.0, 8.0),
    noise=st.floats(0.3, 4.0),
    efolds=st.floats(0.0, 3.0),
)
def test_the_power_floor_likelihood_is_a_density(mean, floor, roughness_sd, noise, efolds):
    """The delta-method likelihood of a floor that adds power integrates to 1 (each part keeps its probability,
    as the hard floor's does) over -80..+80 dB, and its mean is that of draws from the device within 0.5 dB
    (the linearisation's error, largest near the floor with a wide roughness spread), for any roughness,
    floor, noise and growth."""
    model = ObservationModel(
        roughness_mean_db=mean,
        roughness_sd_db=roughness_sd,
        noise_sd_db=noise,
        floor_db=floor,
        saturation_db=50.0,  # above every mean here: the saturation's own spread is another matter
        outlier_fraction=1e-9,
        outlier_low_db=-80.0,
        outlier_high_db=80.0,
        floor_mode="power",
    )
    y = np.arange(-80.0, 80.0, 0.01)
    density = np.exp(model.log_likelihood(y, efolds, 0.0))
    assert float(density.sum() * 0.01) == pytest.approx(1.0, abs=1e-3)
    drawn = model.sample(np.full(20_000, efolds), np.zeros(20_000), np.random.default_rng(1))
    assert float((density * y).sum() * 0.01) == pytest.approx(float(drawn.mean()), abs=0.5)
    hard = float(np.exp(replace(model, floor_mode="hard").log_likelihood(y, efolds, 0.0)).sum() * 0.01)
    assert hard == pytest.approx(1.0, abs=1e-3)


def test_the_power_floor_reads_the_sum_of_powers():
    """r(x) = 10 log10(10^(x/10) + 10^(F/10)): 3.01 dB above the floor at the floor, x far above it."""
    from wheelmaint.calibration.observation import power_floor_reading_db

    assert power_floor_reading_db(-10.0, -10.0) == pytest.approx(-10.0 + 10.0 * np.log10(2.0), abs=1e-9)
    assert power_floor_reading_db(30.0, -10.0) == pytest.approx(30.0, abs=1e-3)
    assert power_floor_reading_db(-60.0, -10.0) == pytest.approx(-10.0, abs=1e-4)


@pytest.mark.parametrize("mode", ["hard", "power"])
def test_the_floor_mode_the_data_were_drawn_with_is_preferred(mode):
    """Amplitudes drawn near a -5 dB floor under one mode: estimate_observation with choose_floor_mode prefers
    that mode decisively and recovers the floor to 1.5 dB."""

    rng = np.random.default_rng(11)
    efolds, drawdown = _efolds(rng, rows=300)
    truth = ObservationModel(roughness_mean_db=-6.0, floor_db=-5.0, noise_sd_db=1.0, floor_mode=mode)
    y = np.round(truth.sample(efolds, drawdown, rng), 1)
    free = ("roughness_mean_db", "roughness_sd_db", "noise_sd_db", "floor_db", "growth_scale")
    model, report = estimate_observation(
        y, efolds, drawdown, ObservationModel(), free=free, errors=False, choose_floor_mode=True
    )
    modes = report["floor_mode"]
    assert modes["preferred"] == mode and model.floor_mode == mode
    assert modes["decisive"] and modes["ln_likelihood_ratio"] > np.log(100.0)
    assert model.floor_db == pytest.approx(-5.0, abs=1.5)


# --- the one-row-of-N export and the campaign reader ------------------------------------------------------------


def _write_sample_rows(path: Path, radii: np.ndarray, *, first: int = 0, blank: tuple[int, int] | None = None) -> Path:
    n = radii.shape[1]
    header = "wheelset_id,measured_on,diameter_mm,speed_kmh,km_since_reprofile," + ",".join(
        f"radius_{j}_um" for j in range(first, first + n)
    )
    lines = [header]
    for i, row in enumerate(radii):
        cells = [f"{r:.6f}" for r in row]
        if blank is not None and blank[0] == i:
            cells[blank[1]] = ""
        lines.append(f"W{i},2026-03-02,{870.0 + i},300,120000," + ",".join(cells))
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


@settings(max_examples=15, deadline=None)
@given(
    orders=st.lists(st.integers(1, 60), min_size=1, max_size=4, unique=True),
    amplitude=st.floats(0.05, 100.0),
    samples=st.sampled_from([128, 200, 360, 512]),
    first=st.sampled_from([0, 1]),
)
def test_one_row_of_samples_gives_the_orders_by_the_same_fft(tmp_path_factory, orders, amplitude, samples, first):
    """Each row is a profile of known orders (amplitude a, 2a, ...): order k reads 20 log10 of its amplitude, the
    same as the long export of the same samples; the other orders read the -60 dB bottom of the range."""
    from wheelmaint.calibration.runout import read_campaign, read_runout

    theta = 2.0 * np.pi * np.arange(samples) / samples
    radii = np.array([
        sum((j + 1) * amplitude * np.cos(k * theta + 0.3 * j + i) for j, k in enumerate(orders)) + 10.0
        for i in range(2)
    ])  # fmt: skip
    folder = tmp_path_factory.mktemp("rows")
    found = read_campaign(_write_sample_rows(folder / "rows.csv", radii, first=first))
    assert found.n_orders == samples // 2 - 1 and list(found.lines) == [2, 3]
    for j, k in enumerate(orders):
        assert found.amplitudes_db[:, k - 1] == pytest.approx(20.0 * np.log10((j + 1) * amplitude), abs=0.01)
    quiet = [k for k in range(1, 61) if k not in orders]
    assert np.all(found.amplitudes_db[:, np.asarray(quiet) - 1] <= max(-60.0, 20.0 * np.log10(amplitude) - 100.0))
    angles = np.degrees(theta)
    rows = _runout_rows("W0", radii[0], angles)
    long = read_runout(_write_runout(folder / "long.csv", rows))
    assert long.amplitudes_db[0] == pytest.approx(found.amplitudes_db[0], abs=0.011)


@pytest.mark.parametrize(
    ("make", "message"),
    [
        (lambda p, r: _write_sample_rows(p, r, blank=(1, 17)), r"rows.csv:3: radius_17_um: sample is missing"),
        (lambda p, r: _write_sample_rows(p, r[:, :30]), r"rows.csv:1: radius_0_um: 30 samples, at least 42"),
        (lambda p, r: _write_sample_rows(p, r, first=2), r"rows.csv:1: radius_2_um: .* numbered from radius_0_um"),
    ],
)
def test_a_one_row_export_with_missing_samples_is_refused(tmp_path, make, message):
    from wheelmaint.calibration.runout import read_campaign

    theta = 2.0 * np.pi * np.arange(180) / 180
    radii = np.array([np.cos(20 * theta), np.cos(22 * theta)])
    with pytest.raises(InputError, match=message):
        read_campaign(make(tmp_path / "rows.csv", radii))


def test_a_gap_in_the_sample_numbering_is_refused(tmp_path):
    from wheelmaint.calibration.runout import read_campaign

    path = _write_sample_rows(tmp_path / "rows.csv", np.ones((2, 100)))
    text = path.read_text(encoding="utf-8").replace("radius_50_um", "radius_150_um")
    path.write_text(text, encoding="utf-8")
    with pytest.raises(InputError, match=r"rows.csv:1: radius_50_um: missing column"):
        read_campaign(path)


def test_the_campaign_reader_reads_order_columns_as_they_are():
    from wheelmaint.calibration.runout import read_campaign

    direct, read = read_measurements(EXAMPLE), read_campaign(EXAMPLE)
    assert np.array_equal(direct.amplitudes_db, read.amplitudes_db) and list(direct.lines) == list(read.lines)


def _as_sample_rows(campaign: Measurements, path: Path, samples: int = 122) -> Path:
    """A campaign's order amplitudes written as the device's one-row export: radii sum_k a_k cos(k theta + phi_k)."""
    rng = np.random.default_rng(2)
    theta = 2.0 * np.pi * np.arange(samples) / samples
    orders = np.arange(1, campaign.n_orders + 1)
    amplitude = 10.0 ** (campaign.amplitudes_db / 20.0)
    phases = rng.uniform(0.0, 2.0 * np.pi, amplitude.shape)
    radii = np.einsum("wk,wkj->wj", amplitude, np.cos(orders[None, :, None] * theta + phases[:, :, None]))
    table = campaign.file_table()
    meta = table[[c for c in table.columns if not c.startswith("order_")]].reset_index(drop=True)
    columns = pd.DataFrame(np.round(radii, 5), columns=[f"radius_{j}_um" for j in range(samples)])
    pd.concat([meta, columns], axis=1).to_csv(path, index=False)
    return path


def _plan_fleet(tmp_path: Path, campaign: Path) -> Path:
    fleet = (ROOT / "configs" / "fleet-example-calibrated.yaml").read_text(encoding="utf-8")
    fleet = fleet.replace("../data/example-measurements.csv", str(campaign))
    fleet = fleet.replace("../data/fleet-example-wheelsets.csv", str(ROOT / "data" / "fleet-example-wheelsets.csv"))
    path = tmp_path / "fleet.yaml"
    path.write_text(fleet, encoding="utf-8")
    return path


@pytest.mark.slow
@pytest.mark.integration
def test_a_plan_reads_its_campaign_from_the_devices_one_row_export(tmp_path, capsys):
    """fixed_frequency_from naming the example campaign as the one-row export: the plan's f2 is the fit of the
    order columns (the same orders, to 0.01 dB)."""
    campaign = _as_sample_rows(read_measurements(EXAMPLE), tmp_path / "rows.csv")
    from wheelmaint.calibration.runout import read_campaign

    found = read_campaign(campaign)
    assert np.abs(found.amplitudes_db - read_measurements(EXAMPLE).amplitudes_db).max() < 0.02
    with pytest.raises(SystemExit) as info:
        main(["plan", str(_plan_fleet(tmp_path, campaign)), "--out", str(tmp_path / "report"), "--json"])
    assert info.value.code in (0, None)
    out = json.loads(capsys.readouterr().out)
    text = json.dumps(out)
    assert "fitted from rows.csv" in text and len(found) == len(read_measurements(EXAMPLE))


@pytest.mark.slow
@pytest.mark.integration
def test_a_plan_whose_runout_campaign_fit_is_refused_is_refused(tmp_path, capsys):
    """fixed_frequency_from naming a long runout export of pure lathe noise: exit 2 with the fit's reason."""
    rng = np.random.default_rng(8)
    example = read_measurements(EXAMPLE)
    noise = Measurements.from_arrays(
        example.ids, example.diameters_mm, example.speeds_kmh, example.km_since_reprofile,
        np.round(rng.normal(-6.0, 5.0, example.amplitudes_db.shape), 1),
    )  # fmt: skip
    rows_file = _as_sample_rows(noise, tmp_path / "rows.csv")
    table = pd.read_csv(rows_file)
    samples = [c for c in table.columns if c.startswith("radius_")]
    long = table.melt(
        id_vars=[c for c in table.columns if c not in samples], value_vars=samples, value_name="radius_um"
    )
    long["angle_deg"] = long.pop("variable").str.extract(r"(\d+)", expand=False).astype(int) * 360.0 / len(samples)
    long = long.drop(columns=["measured_on"]) if long["measured_on"].isna().all() else long
    campaign = tmp_path / "runout.csv"
    long.to_csv(campaign, index=False)
    with pytest.raises(SystemExit) as info:
        main(["plan", str(_plan_fleet(tmp_path, campaign)), "--out", str(tmp_path / "report")])
    assert info.value.code == 2
    assert "no signal to fit f2" in capsys.readouterr().err
    assert not (tmp_path / "report").exists()

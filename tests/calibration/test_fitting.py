"""The f2 fit: recovery of a true f2 that is not the model's, refusals, the likelihood, the command.

Campaigns come from ``wheelmaint.calibration.campaign`` (as ``examples/make_measurements.py``:
the model's own growth along each wear path, lathe roughness, saturation, noise, floor and
outliers). The growth curves come from the shipped CRH3 atlas where it covers 250 and 300 km/h
under both laws, else from a small atlas built once for this module with cut-down growth
settings (the curves are cruder, but campaign and fit share them, which is what these tests
need). Measured on 2 shared cores: the module runs in about 30-40 s, most of it building the
small atlas.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from numpy.testing import assert_allclose

from wheelmaint.atlas.store import build_atlas, curves_for, shipped_atlas
from wheelmaint.calibration.fitting import (
    DB_PER_NEPER,
    FrequencyScan,
    ObservationModel,
    WearPaths,
    fit_frequency,
    resolve_atlas,
)
from wheelmaint.calibration.measurements import Measurements
from wheelmaint.cli.app import main
from wheelmaint.errors import InputError
from wheelmaint.fleet.diameter_growth import family_growth
from wheelmaint.fleet.speed import SpeedProfile
from wheelmaint.laws.wear import WEAR_LAWS
from wheelmaint.wear.growth import GrowthSettings

ROOT = Path(__file__).resolve().parents[2]
FAST = GrowthSettings(min_revolutions=60, max_revolutions=240, radial_wear_um=10.0)
DETUNINGS = (-0.15, -0.03, -0.01, -0.0025, 0.0025, 0.01, 0.05, 0.15, 0.3)
LEVELS = (250.0, 300.0)
TRUE_F2_HZ = 581.0
#: How closely the synthetic trains hold their level (fit with the same profile).
PROFILE = SpeedProfile.uniform(1.0)


from wheelmaint.calibration import campaign as make  # noqa: E402  (the generator of examples/make_measurements.py)


@pytest.fixture(scope="module")
def atlas(crh3, tmp_path_factory):
    shipped = shipped_atlas(crh3)
    if shipped is not None and all(shipped.covers(v, law) for v in LEVELS for law in WEAR_LAWS):
        return shipped
    path = tmp_path_factory.mktemp("fit-atlas") / "small.sqlite"
    return build_atlas(
        crh3, path, LEVELS, families=(1, 2), detunings=DETUNINGS, settings=FAST, workers=1, convergence=False
    )


def campaign(crh3, atlas, **options) -> Measurements:
    options = {"true_f2_hz": TRUE_F2_HZ, "profile": PROFILE, "atlas": atlas, **options}
    return make.synthetic_campaign(crh3, **options)


def fit(crh3, atlas, measurements, **options):
    return fit_frequency(measurements, crh3, **{"atlas": atlas, "profile": PROFILE, **options})


@pytest.fixture(scope="module")
def example(crh3, atlas):
    return campaign(crh3, atlas, wheelsets=300)


@pytest.fixture(scope="module")
def example_fit(crh3, atlas, example):
    return fit(crh3, atlas, example)


# --- recovery --------------------------------------------------------------------------------------------------------


@pytest.mark.slow
def test_the_fit_recovers_a_true_f2_that_is_not_the_models(example_fit):
    """Synthetic campaign of 300 wheelsets at 300 and 250 km/h, true f2 581 Hz (the model's is 586.2 Hz)."""
    result = example_fit
    assert abs(result.model_frequency_hz - 586.2) < 0.2
    assert abs(result.value_hz - TRUE_F2_HZ) <= 0.5
    assert result.low_hz <= TRUE_F2_HZ <= result.high_hz
    assert result.refusal is None and result.alias is None
    assert result.sd_hz == pytest.approx((result.high_hz - result.low_hz) / 3.29, rel=1e-3)
    assert len(result.used) == 300 and len(result.rejected) == 0
    # the profile table: units in the headers, the interval marked
    profile = result.profile
    assert list(profile.columns[:2]) == ["fixed_frequency_hz", "ln_likelihood_paper"]
    assert_allclose(np.diff(profile["fixed_frequency_hz"]), 0.05, atol=1e-9)
    inside = profile[profile["in_interval_90"]]
    assert inside["fixed_frequency_hz"].min() >= result.low_hz - 1e-9
    assert profile["ln_likelihood_ratio_to_best"].max() == 0.0


@pytest.mark.slow  # the only default test of example_fit, whose fit is over 10 s of CPU (issue 24)
def test_the_campaign_generated_under_the_paper_law_is_explained_better_by_it(example_fit):
    comparison = example_fit.law_comparison
    assert comparison["compared"] is True
    assert comparison["better_wear_law"] == "paper" and comparison["ln_likelihood_ratio"] > math.log(100)
    assert "ln_likelihood_energy" in example_fit.profile.columns


@pytest.mark.slow
def test_wheelsets_with_no_polygon_carry_information(crh3, atlas, example):
    """Only the wheelsets whose spectrum has no order above 10 dB: they still rule out the model's f2."""
    quiet = np.flatnonzero(example.amplitudes_db.max(axis=1) < 10.0)
    assert len(quiet) > 100
    result = fit(crh3, atlas, example.select(quiet), check=False, compare_laws=False)
    profile = result.profile.set_index("fixed_frequency_hz")["ln_likelihood_ratio_to_best"]
    at_truth = float(np.interp(TRUE_F2_HZ, profile.index, profile.to_numpy()))
    at_model = float(np.interp(586.2, profile.index, profile.to_numpy()))
    assert at_truth > -3.0 and at_model < -20.0


@pytest.mark.slow
def test_outliers_cannot_dominate(crh3, atlas, example, example_fit):
    """A tenth of the wheelsets get a 35 dB spike at a random order, two get wholly random spectra."""
    rng = np.random.default_rng(5)
    spoilt = example.amplitudes_db.copy()
    rows = rng.choice(len(spoilt), 30, replace=False)
    spoilt[rows, rng.integers(5, 40, rows.size)] = 35.0
    spoilt[rows[:2]] = rng.uniform(-20.0, 40.0, (2, spoilt.shape[1]))
    m = Measurements(example.frame, spoilt, example.units, None)
    result = fit(crh3, atlas, m, compare_laws=False)
    assert abs(result.value_hz - TRUE_F2_HZ) <= 0.5
    assert abs(result.value_hz - example_fit.value_hz) <= 0.2


@pytest.mark.slow
def test_repeated_and_uninformative_rows_are_reported_not_used(crh3, atlas, example):
    """An earlier measurement of a wheelset is superseded; a wheelset with no running says nothing."""
    frame = example.frame.copy()
    earlier = frame.iloc[[0]].copy()
    earlier["km_since_reprofile"] = frame["km_since_reprofile"].iloc[0] / 2
    earlier["measured_on"] = frame["measured_on"].iloc[0] - pd.Timedelta(days=30)
    fresh = frame.iloc[[1]].copy()
    fresh["wheelset_id"], fresh["km_since_reprofile"] = "NEW-1", 0.0
    rows = pd.concat([earlier, frame, fresh], ignore_index=True)
    rows["line"] = np.arange(2, len(rows) + 2)
    amplitudes = np.vstack([example.amplitudes_db[:1], example.amplitudes_db, example.amplitudes_db[1:2]])
    result = fit(crh3, atlas, Measurements(rows, amplitudes, example.units, None), compare_laws=False)
    reasons = dict(zip(result.rejected["line"], result.rejected["reason"], strict=True))
    assert set(reasons) == {2, len(rows) + 1}
    assert reasons[2].startswith("superseded by the later measurement on line 3")
    assert reasons[len(rows) + 1].startswith("no running since reprofiling")
    assert len(result.used) == 300


# --- refusals --------------------------------------------------------------------------------------------------------


def test_a_campaign_too_small_is_refused(crh3, atlas):
    with pytest.raises(InputError, match="too few usable wheelsets to fit f2: 12, at least 20"):
        fit(crh3, atlas, campaign(crh3, atlas, wheelsets=12))


@pytest.mark.slow
def test_a_campaign_too_noisy_is_refused(crh3, atlas):
    noisy = campaign(crh3, atlas, wheelsets=150, observation=ObservationModel(noise_sd_db=15.0))
    with pytest.raises(InputError, match=r"too noisy to fit f2: .* 1[3-7]\.\d dB of measurement noise"):
        fit(crh3, atlas, noisy, compare_laws=False)


@pytest.mark.slow
def test_a_campaign_that_does_not_single_out_f2_is_refused(crh3, atlas):
    """Forty wheelsets, 5,000-8,000 km since reprofiling: the wear paths are too short to tell."""
    short = campaign(crh3, atlas, wheelsets=40, max_km=8_000.0)
    with pytest.raises(InputError, match="do not single out one f2|no signal to fit f2"):
        fit(crh3, atlas, short, compare_laws=False)


def _join(*parts: Measurements) -> Measurements:
    frame = pd.concat([p.frame for p in parts], ignore_index=True)
    frame["wheelset_id"] = [f"W-{i}" for i in range(len(frame))]
    frame["line"] = np.arange(2, len(frame) + 2)
    return Measurements(frame, np.vstack([p.amplitudes_db for p in parts]), parts[0].units, None)


@pytest.mark.slow
def test_aliasing_is_refused_naming_both_values(crh3, atlas):
    """Two sub-fleets whose f2 differ (575 and 590 Hz, e.g. two wheelset types measured together), balanced
    so that neither explains the data better: the wheelsets of the 590 Hz sub-fleet are taken, strongest
    first, until the two f2 explain the data alike (from each wheelset's own likelihood profile)."""
    a = campaign(crh3, atlas, wheelsets=60, true_f2_hz=575.0, seed=1)
    b = campaign(crh3, atlas, wheelsets=120, true_f2_hz=590.0, seed=2)
    first = fit(crh3, atlas, _join(a, b), check=False, compare_laws=False, estimate=False)
    grid = first.profile["fixed_frequency_hz"].to_numpy()
    ll = first.wheelset_ln_likelihood

    def peak(f0: float) -> int:  # the best f2 within 1.5 Hz of f0
        near = np.flatnonzero(np.abs(grid - f0) < 1.5)
        return int(near[np.argmax(ll[:, near].sum(axis=0))])

    for_b = ll[:, peak(590.0)] - ll[:, peak(575.0)]  # > 0: the wheelset prefers 590 Hz
    balance, chosen = float(for_b[:60].sum()), []
    for row in np.argsort(-for_b[60:]) + 60:  # add the 590 Hz wheelsets until the balance crosses zero
        if balance >= 0:
            break
        balance += for_b[row]
        chosen.append(int(row))
    rest = [r for r in range(60, 180) if r not in chosen]
    while abs(balance) > 1.0 and rest:  # fine-tune with the least decisive remaining wheelsets
        row = min(rest, key=lambda r: abs(balance + for_b[r]))
        if abs(balance + for_b[row]) >= abs(balance):
            break
        balance += for_b[row]
        rest.remove(row)
        chosen.append(row)
    m = _join(a, b.select(np.array(chosen) - 60))
    result = fit(crh3, atlas, m, check=False, compare_laws=False, estimate=False)
    assert result.alias is not None and result.alias["likelihood_ratio"] < 100, (balance, result.alias)
    values = sorted([result.value_hz, result.alias["fixed_frequency_hz"]])
    assert abs(values[0] - 575.0) < 1.5 and abs(values[1] - 590.0) < 1.5
    with pytest.raises(InputError) as info:
        fit(crh3, atlas, m, compare_laws=False, estimate=False)
    message = str(info.value)
    assert "aliased" in message and "likelihood ratio" in message
    with pytest.raises(InputError, match="aliased|multi-modal"):  # with the observation model estimated too
        fit(crh3, atlas, m, compare_laws=False)
    assert f"{result.value_hz:.2f} Hz" in message and f"{result.alias['fixed_frequency_hz']:.2f} Hz" in message


# --- the model inside the fit ----------------------------------------------------------------------------------------


@pytest.mark.parametrize(("speed_kmh", "start_mm", "km", "profile"), [
    (300.0, 872.4, 150_000.0, SpeedProfile.uniform(0.0)),
    (300.0, 905.0, 60_000.0, SpeedProfile.uniform(1.0)),
    (250.0, 851.3, 200_000.0, SpeedProfile.uniform(1.0)),
])  # fmt: skip
def test_efolds_from_the_antiderivative_match_the_integral_along_the_path(
    crh3, atlas, speed_kmh, start_mm, km, profile
):
    """E_m = (c/2)(G(delta0) - G(delta1)) against diameter_growth.family_growth's integral of g over the radius."""
    chosen, settings = resolve_atlas(atlas)
    curves = curves_for(crh3, [speed_kmh], wear_law="paper", atlas=chosen, settings=settings)
    end_mm = start_mm - 2 * 0.05 * km / 1e4
    paths = WearPaths(crh3, curves, [speed_kmh], [end_mm], [km], 80, (581.0, 581.0), profile=profile)
    efolds, _ = paths.efolds(581.0)
    grid = np.linspace(end_mm, start_mm, 40_001)
    for k in (1, 2):
        group = [c for c in curves.at(speed_kmh) if c.family == k]
        fg = family_growth(crh3, group, grid, profile=profile, fixed_frequency_hz=581.0)
        for m in np.unique(fg.orders):
            inside = fg.orders == m
            g = np.where(inside, np.nan_to_num(fg.growth), 0.0)
            expected = np.trapezoid(g, grid) / 2.0  # dr = dD / 2
            assert efolds[0, m - 1] == pytest.approx(expected, rel=2e-3, abs=2e-3), (k, m)


def test_saturation_holds_along_the_path():
    """A polygon that saturated and was then worn away decays from the cap (the drawdown)."""
    model = ObservationModel(noise_sd_db=0.5, saturation_sd_db=0.5, outlier_fraction=1e-6)
    # grew past the cap, then lost 2 e-folds: it reads S - 2 x 8.69 dB = 12.6 dB, not min(-6 + 3 x 8.69, S) = 20 dB
    y = np.linspace(-40.0, 60.0, 4001)
    peak = y[np.argmax(model.log_likelihood(y, 3.0, 2.0))]
    assert peak == pytest.approx(model.saturation_db - 2.0 * DB_PER_NEPER, abs=0.1)
    # worn away below the floor after saturating: it reads the floor
    assert y[np.argmax(model.log_likelihood(y, 3.0, 10.0))] == pytest.approx(model.floor_db, abs=0.1)


@pytest.mark.parametrize(
    ("efolds", "drawdown"), [(0.0, 0.0), (3.0, 0.0), (8.0, 0.0), (-4.0, 0.0), (5.0, 2.0), (5.0, 9.0)]
)
def test_the_likelihood_of_an_amplitude_is_a_density(efolds, drawdown):
    model = ObservationModel()
    y = np.linspace(-120.0, 120.0, 48_001)
    total = np.trapezoid(np.exp(model.log_likelihood(y, efolds, drawdown)), y)
    assert total == pytest.approx(1.0, abs=2e-3)


def test_samples_follow_the_likelihood():
    """The model's own samples (no outliers) have the mean of the likelihood's density, to 0.5 dB: the
    likelihood's hard floor and fixed cap stand for the samples' power-sum floor (which lifts the
    lathe roughness by 0.3 dB on average) and their spread cap."""
    model = ObservationModel(outlier_fraction=1e-9)
    rng = np.random.default_rng(3)
    for efolds in (0.0, 2.5, 6.0):
        samples = model.sample(np.full(20_000, efolds), np.zeros(20_000), rng)
        y = np.linspace(-80.0, 80.0, 32_001)
        density = np.exp(model.log_likelihood(y, efolds, 0.0))
        mean = np.trapezoid(y * density, y)
        assert samples.mean() == pytest.approx(mean, abs=0.5)


def test_the_scan_is_the_models_f2_plus_minus_five_percent():
    grid = FrequencyScan().grid(586.2)
    assert grid[0] == pytest.approx(556.9, abs=0.05) and grid[-1] == pytest.approx(615.5, abs=0.05)
    assert_allclose(np.diff(grid), 0.05)


# --- the command -----------------------------------------------------------------------------------------------------


@pytest.mark.integration
@pytest.mark.slow
def test_the_command_writes_the_profile_the_figure_and_fit_json(crh3, atlas, example, tmp_path, capsys):
    path = tmp_path / "m.csv"
    make.write_measurements(example, path, unit="um")
    out = tmp_path / "report"
    with pytest.raises(SystemExit) as info:
        main(["fit-frequency", str(path), "--atlas", str(atlas.path), "--speed-variation-kmh", "1", "--out", str(out),
              "--json"])  # fmt: skip
    stdout, stderr = capsys.readouterr()
    assert info.value.code in (0, None), stderr
    payload = json.loads(stdout)
    for key in ("fixed_frequency_hz", "fixed_frequency_low_hz", "fixed_frequency_high_hz", "measurements_used",
                "rejected", "law_comparison"):  # fmt: skip
        assert key in payload
    assert abs(payload["fixed_frequency_hz"] - TRUE_F2_HZ) <= 0.5 and payload["measurements_used"] == 300
    assert payload["law_comparison"]["better_wear_law"] == "paper"
    names = sorted(p.name for p in out.iterdir())
    assert names == [
        "fit.json",
        "likelihood_profile.csv",
        "likelihood_profile.png",
        "manifest.json",
        "predictive_check.csv",
    ]
    assert json.loads((out / "fit.json").read_text())["fixed_frequency_hz"] == payload["fixed_frequency_hz"]
    header = (out / "likelihood_profile.csv").read_text().splitlines()[0]
    assert header.startswith("fixed_frequency_hz,ln_likelihood_paper,")


@pytest.mark.integration
@pytest.mark.slow
def test_a_refused_fit_exits_2_and_writes_nothing(crh3, atlas, tmp_path, capsys):
    path = tmp_path / "small.csv"
    make.write_measurements(campaign(crh3, atlas, wheelsets=40, max_km=8_000.0), path)
    out = tmp_path / "report"
    with pytest.raises(SystemExit) as info:
        main(["fit-frequency", str(path), "--atlas", str(atlas.path), "--speed-variation-kmh", "1", "--out", str(out)])
    stdout, stderr = capsys.readouterr()
    assert info.value.code == 2 and stdout == ""
    assert stderr.count("\n") == 1 and ("do not single out one f2" in stderr or "no signal to fit f2" in stderr)
    assert not out.exists()


@pytest.mark.slow
def test_a_semicolon_campaign_is_fitted_with_the_eu_dialect(crh3, atlas, example, tmp_path, capsys):
    path = tmp_path / "eu.csv"
    make.write_measurements(example, path, dialect="eu")
    assert ";" in path.read_text().splitlines()[0]
    out = tmp_path / "report"
    argv = ["fit-frequency", str(path), "--atlas", str(atlas.path), "--speed-variation-kmh", "1", "--out", str(out)]
    with pytest.raises(SystemExit) as info:
        main([*argv, "--csv-dialect", "eu", "--json"])
    stdout, stderr = capsys.readouterr()
    assert info.value.code in (0, None), stderr
    assert abs(json.loads(stdout)["fixed_frequency_hz"] - TRUE_F2_HZ) <= 0.5
    assert ";" in (out / "likelihood_profile.csv").read_text().splitlines()[0]  # written in the dialect read


@pytest.mark.slow
def test_the_shipped_example_campaign(crh3):
    """data/example-measurements.csv is what examples/make_measurements.py writes: 300 wheelsets, 60 orders.
    With the shipped atlas it fits to the true 581 Hz."""
    from wheelmaint.calibration.measurements import read_measurements

    m = read_measurements(ROOT / "data" / "example-measurements.csv")
    assert len(m) == 300 and m.n_orders == 60 and set(m.speeds_kmh) == {250.0, 300.0}
    shipped = shipped_atlas(crh3)
    if shipped is None or not all(shipped.covers(v, "paper") for v in LEVELS):
        pytest.skip("no shipped atlas: the fit would measure the growth curves (minutes)")
    result = fit_frequency(m, crh3, atlas="shipped", profile=PROFILE)
    assert abs(result.value_hz - TRUE_F2_HZ) <= 0.5 and result.low_hz <= TRUE_F2_HZ <= result.high_hz


@pytest.mark.slow
def test_a_profile_per_level_as_the_fleet_file_gives_them(crh3, atlas, example, example_fit):
    per_level = fit(crh3, atlas, example, compare_laws=False, profile={250.0: PROFILE, 300.0: PROFILE})
    assert_allclose(per_level.profile["ln_likelihood_paper"], example_fit.profile["ln_likelihood_paper"])
    assert per_level.speed_profile == PROFILE.label
    mixed = fit(crh3, atlas, example, check=False, compare_laws=False, profile={300.0: PROFILE})
    assert mixed.speed_profile == "250 km/h constant speed (+-0 km/h); 300 km/h uniform +-1 km/h"


def test_the_interval_alias_and_width_rules_on_known_profiles():
    """A parabola gives the chi-squared interval; a second peak within a ratio of 100 is an alias; a wide one is
    refused (these rules read only the profile)."""
    from wheelmaint.calibration import fitting

    grid = FrequencyScan().grid(586.2)
    curvature = 50.0  # ln L = -curvature (f - 581)^2: sd 0.1 Hz
    ll = -curvature * (grid - 581.0) ** 2
    best, low, high, alias = fitting._summarise(grid, ll)
    half = math.sqrt(2.706 / (2 * curvature))
    assert grid[best] == 581.0 and alias is None
    assert low == pytest.approx(581.0 - half, abs=0.01) and high == pytest.approx(581.0 + half, abs=0.01)
    second = np.maximum(ll, -3.0 - curvature * (grid - 596.0) ** 2)  # 20x less likely, 15 Hz away
    _, _, _, alias = fitting._summarise(grid, second)
    assert alias["fixed_frequency_hz"] == 596.0 and alias["likelihood_ratio"] == pytest.approx(math.exp(3.0), rel=1e-3)
    ripple = ll + 0.5 * (np.arange(grid.size) % 2)  # jagged within one mode: not an alias
    assert fitting._summarise(grid, ripple)[3] is None
    wide = -0.02 * (grid - 585.0) ** 2  # sd 5 Hz
    best, low, high, alias = fitting._summarise(grid, wide)
    result = fitting.FrequencyFit(
        float(grid[best]), low, high, (high - low) / 3.29, 586.2, "paper", pd.DataFrame(), pd.DataFrame(),
        pd.DataFrame(columns=["line", "wheelset_id", "reason"]),
    )  # fmt: skip
    assert "do not single out one f2: its 90 % interval" in fitting._refusal(result, grid, 100)

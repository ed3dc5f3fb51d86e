"""The commands end to end through the console entry point: files, units in headers, JSON."""

from __future__ import annotations

import json

import pandas as pd
import pytest

from wheelmaint.cli.app import main


def run(capsys, argv):
    with pytest.raises(SystemExit) as info:
        main(argv)
    out, err = capsys.readouterr()
    return info.value.code, out, err


@pytest.mark.slow
def test_frequency_json_and_spectrum(capsys, tmp_path):
    code, out, err = run(capsys, ["frequency", "--speed-kmh", "300", "--json", "--out", str(tmp_path)])
    assert code == 0, err
    payload = json.loads(out)
    assert payload["in_hopf_band"] is True
    assert payload["fixed_frequency_eigenvalue_hz"] == pytest.approx(586.2, abs=1.0)
    assert payload["fixed_frequency_simulated_hz"] == pytest.approx(586.2, abs=1.0)
    lines = payload["spectrum_lines_um"]
    assert lines["f2_um"] > 100 * lines["3f1_um"] > 0  # the self-excited line dominates the forced ones
    assert list(pd.read_csv(tmp_path / "spectrum.csv").columns) == ["frequency_hz", "amplitude_um"]
    assert (tmp_path / "spectrum.png").stat().st_size > 0


@pytest.mark.slow
def test_wear_command_writes_profile_spectrum_and_growth(capsys, tmp_path):
    code, out, err = run(
        capsys, ["wear", "--speed-kmh", "300", "--revolutions", "20", "--out", str(tmp_path), "--json"]
    )
    assert code == 0, err
    summary = json.loads(out)
    assert summary["service_km_represented"] == pytest.approx(20 * 1e4 * 3.14159265 * 0.92 / 1e3, rel=1e-6)
    spectrum = pd.read_csv(tmp_path / "order_spectrum.csv")
    assert list(spectrum.columns) == ["stage", "order", "amplitude_um", "amplitude_db_re_1um"]
    growth = pd.read_csv(tmp_path / "growth.csv")
    assert len(growth) == 21 and "service_km" in growth and "order20_um" in growth
    assert {"profile.csv", "wear_profile_polar.png", "wear_order_spectrum.png", "wear_growth.png"} <= {
        p.name for p in tmp_path.iterdir()
    }


def test_wear_stage_syntax_errors(capsys, tmp_path):
    code, _, err = run(capsys, ["wear", "--stage", "300", "--out", str(tmp_path / "x")])
    assert code == 2 and "SPEED_KMH:REVOLUTIONS" in err and err.count("\n") == 1
    assert not (tmp_path / "x").exists()


@pytest.mark.slow
def test_stability_and_bifurcation_commands(capsys, tmp_path):
    code, out, err = run(capsys, ["stability", "--out", str(tmp_path / "s"), "--json"])
    assert code == 0, err
    assert json.loads(out)["hopf_band"]["lower_beta"] == pytest.approx(0.6, abs=0.02)
    assert {"growth_rate.csv", "critical_p0.csv", "critical_xi.csv", "stability.png", "manifest.json"} == {
        p.name for p in (tmp_path / "s").iterdir()
    }
    code, out, err = run(
        capsys,
        [
            "bifurcation",
            "--from-kmh",
            "100",
            "--to-kmh",
            "140",
            "--step-kmh",
            "20",
            "--duration-s",
            "1",
            "--max-duration-s",
            "3",
            "--workers",
            "1",
            "--out",
            str(tmp_path / "b"),
        ],
    )
    assert code == 0, err
    table = pd.read_csv(tmp_path / "b" / "bifurcation.csv")
    assert list(table["speed_kmh"]) == [100.0, 120.0, 140.0]
    assert list(table["self_excited"]) == [False, True, True]


@pytest.mark.slow  # over 10 s of CPU (issue 24: the default run under 90 s on 2 cores)
def test_calibrate_command_round_trip(capsys, tmp_path):
    target = tmp_path / "mine.yaml"
    code, out, err = run(capsys, ["calibrate", "--fixed-frequency-hz", "580", "--output", str(target)])
    assert code == 0, err
    code, out, err = run(capsys, ["frequency", "--vehicle", str(target), "--speed-kmh", "250", "--json"])
    assert json.loads(out)["fixed_frequency_eigenvalue_hz"] == pytest.approx(580.0, abs=0.1)


@pytest.mark.integration
def test_windows_and_risk_map_commands(capsys, tmp_path):
    argv = ["windows", "--speed-kmh", "300", "400", "--fixed-frequency-hz", "586.2", "--out", str(tmp_path / "w")]
    code, out, err = run(capsys, argv + ["--json"])
    assert code == 0, err
    payload = json.loads(out)
    rows = pd.read_csv(tmp_path / "w" / "windows.csv")
    assert set(rows["speed_kmh"]) == {300.0}  # 400 km/h is above the Hopf band: no vibration, no window
    assert len(payload["windows"]) == len(rows) and payload["wear_law"] == "paper"
    assert (rows["speed_profile"] == "constant speed (+-0 km/h)").all() and (rows["fixed_frequency_sd_hz"] == 0).all()
    assert {"life_chart.png", "growth_vs_detuning.png", "growth_vs_detuning.csv", "window_sensitivity.csv"} <= {
        p.name for p in (tmp_path / "w").iterdir()
    }
    curves = pd.read_csv(tmp_path / "w" / "growth_vs_detuning.csv")  # the curves behind the windows, from the atlas
    at_300 = curves[curves["speed_kmh"] == 300.0]
    assert set(at_300["family"]) == {1, 2, 3} and (at_300["source"] == "atlas").all()
    assert at_300["growth_efolds_per_mm"].notna().all() and at_300["growth_efolds_per_mm"].max() > 2.0
    code, out, err = run(
        capsys,
        [
            "risk-map",
            "--from-kmh",
            "300",
            "--to-kmh",
            "300",
            "--speeds",
            "1",
            "--step-mm",
            "1",
            "--out",
            str(tmp_path / "r"),
        ],
    )
    assert code == 0, err
    table = pd.read_csv(tmp_path / "r" / "risk_map.csv")
    assert len(table) == 91
    assert list(table.columns) == [
        "speed_kmh",
        "diameter_mm",
        "order_ratio",
        "nearest_order",
        "detuning",
        "in_hopf_band",
        "growth_family1_efolds_per_mm",
        "growth_family2_efolds_per_mm",
        "growth_family3_efolds_per_mm",
        "worst_family",
        "worst_order",
        "growth_efolds_per_mm",
        "status",
    ]

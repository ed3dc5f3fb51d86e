"""Hardening: a corpus of bad inputs, numerical failure, safe and deterministic outputs.

Every bad input gets one line on stderr and exit code 2 (1 for a model failure), never a
traceback, and never a report.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from wheelmaint.cli.app import main

CORPUS = Path(__file__).resolve().parents[1] / "corpus"
SUPPORT_FILES = {"vehicle-negative-mass.yaml"}  # a vehicle file that a fleet case points at
FLEET_CASES = sorted(p.name for p in (CORPUS / "fleet").glob("*.yaml") if p.name not in SUPPORT_FILES)
VEHICLE_CASES = sorted(p.name for p in (CORPUS / "vehicle").glob("*.yaml"))
ARGUMENT_CASES = [
    ["plan"],
    ["plan", str(CORPUS / "fleet" / "does-not-exist.yaml")],
    ["plan", str(CORPUS)],
    ["plan", str(CORPUS / "fleet" / "duplicate-id.yaml"), "--workers", "0"],
    ["frequency", "--speed-kmh", "0"],
    ["frequency", "--speed-kmh", "-300"],
    ["frequency", "--speed-kmh", "nan"],
    ["frequency", "--speed-kmh", "inf"],
    ["frequency", "--speed-kmh", "1e999"],
    ["frequency", "--speed-kmh", "fast"],
    ["frequency", "--vehicle", "crh2"],
    ["frequency", "--set", "lateral_stiffnes_MN_per_m=1"],
    ["frequency", "--set", "lateral_stiffness_MN_per_m"],
    ["frequency", "--set", "lateral_stiffness_MN_per_m=-1"],
    ["frequency", "--set", "lateral_stiffness_MN_per_m=1e400"],
    ["frequency", "--no-such-option"],
    ["wear", "--out", "{out}"],
    ["wear", "--speed-kmh", "300", "--revolutions", "0", "--out", "{out}"],
    ["wear", "--stage", "300:x", "--out", "{out}"],
    ["wear", "--stage", "-300:10", "--out", "{out}"],
    ["wear", "--speed-kmh", "300", "--acceleration", "0", "--out", "{out}"],
    ["wear", "--speed-kmh", "300", "--formulation", "magic", "--out", "{out}"],
    ["windows", "--speed-kmh", "-300", "--out", "{out}"],
    ["windows", "--speed-kmh", "300", "--limit-diameter-mm", "950", "--out", "{out}"],
    ["risk-map", "--from-kmh", "300", "--to-kmh", "200", "--out", "{out}"],
    ["bifurcation", "--step-kmh", "0", "--out", "{out}"],
    ["stability", "--from-kmh", "300", "--to-kmh", "100", "--out", "{out}"],
    ["calibrate", "--output", "{out}", "--lower-beta", "2.5", "--upper-beta", "1.0"],
]


def run(capsys, argv):
    with pytest.raises(SystemExit) as info:
        main(argv)
    out, err = capsys.readouterr()
    return info.value.code, out, err


def assert_one_line_error(code, out, err, expected_code=2):
    assert code == expected_code, (code, out, err)
    assert "Traceback" not in out + err
    assert err.count("\n") == 1 and err.strip(), err


def test_corpus_size():
    # the closing note quotes this count
    assert len(FLEET_CASES) + len(VEHICLE_CASES) + len(ARGUMENT_CASES) >= 80


@pytest.mark.parametrize("case", FLEET_CASES)
def test_bad_fleet_files(capsys, tmp_path, case):
    out_dir = tmp_path / "report"
    code, out, err = run(capsys, ["plan", str(CORPUS / "fleet" / case), "--out", str(out_dir)])
    assert_one_line_error(code, out, err)
    assert case.split(".")[0] in err or str(CORPUS) in err or "/dev/zero" in err  # names the file at fault
    assert not out_dir.exists()


@pytest.mark.parametrize("case", VEHICLE_CASES)
def test_bad_vehicle_files(capsys, case):
    path = CORPUS / "vehicle" / case
    code, out, err = run(capsys, ["params", "--vehicle", str(path)])
    assert_one_line_error(code, out, err)
    assert str(path) in err


@pytest.mark.parametrize("argv", ARGUMENT_CASES, ids=lambda a: " ".join(a)[:60])
def test_bad_arguments(capsys, tmp_path, argv):
    out_dir = tmp_path / "report"
    code, out, err = run(capsys, [a.replace("{out}", str(out_dir)) for a in argv])
    assert_one_line_error(code, out, err)
    assert not out_dir.exists()


@pytest.mark.slow
def test_a_million_row_wheelset_csv_loads(tmp_path):
    from wheelmaint.fleet.loader import load_fleet

    n = 1_000_000
    rng = np.random.default_rng(1)
    frame = pd.DataFrame(
        {
            "id": [f"W{i:07d}" for i in range(n)],
            "diameter_mm": np.round(rng.uniform(830, 920, n), 1),
            "speed_kmh": np.where(rng.random(n) < 0.5, 300, 250),
            "km_since_reprofile": 0,
        }
    )
    frame.to_csv(tmp_path / "big.csv", index=False)
    (tmp_path / "fleet.yaml").write_text(
        (CORPUS / "fleet" / "csv-empty.yaml").read_text().replace("wheelsets-empty.csv", "big.csv")
    )
    fleet = load_fleet(tmp_path / "fleet.yaml")
    assert len(fleet.wheelsets) == n


def test_model_failure_is_one_line_with_exit_1_and_no_report(capsys, tmp_path):
    out_dir = tmp_path / "report"
    code, out, err = run(
        capsys,
        [
            "wear",
            "--speed-kmh",
            "300",
            "--revolutions",
            "5",
            "--set",
            "wheel_load_kN=1",
            "--set",
            "initial_polygon_amplitude_um=300",
            "--out",
            str(out_dir),
        ],
    )
    assert_one_line_error(code, out, err, expected_code=1)
    assert "300.0 km/h" in err and "crh3" in err
    assert not out_dir.exists()


@pytest.mark.slow
def test_loss_of_contact_is_reported(crh3):
    from wheelmaint.analysis.timedomain import simulate
    from wheelmaint.errors import ModelError

    light = crh3.replace(p0=2e3, a0=150e-6)
    with pytest.raises(ModelError, match="lost contact|diverged|excursion"):
        simulate(light, 300 / 3.6, 0.3)


def _default_interrupt() -> None:
    # A child inherits an ignored SIGINT, and a test process may have one: a shell without job control
    # starts a background job (`pytest &` in a script) with SIGINT ignored, and every process below it
    # inherits that (no test leaves it so: tests/conftest.py checks each one). A Ctrl-C from a terminal
    # reaches a process whose SIGINT is the default, which is what these tests are about.
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def _cli(args, env=None, **kw):
    exe = Path(sys.executable).with_name("wheelmaint")
    return subprocess.Popen(
        [str(exe), *args],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env={**os.environ, **(env or {})},
        preexec_fn=_default_interrupt,  # noqa: PLW1509 - one signal call between fork and exec
        **kw,
    )


def _wait_for_a_growth_point(process, cache: Path, timeout_s: float = 240.0) -> None:
    """Wait until the run has measured a growth point (its cache holds a file), so the signal lands while
    the model runs, not during start-up or the first compilation of the kernels (a loaded CI machine can
    spend more than the 6 s this test used to wait there)."""
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        assert process.poll() is None, process.communicate()
        if cache.exists() and any(p.is_file() for p in cache.rglob("*")):
            return
        time.sleep(0.2)
    pytest.fail("the run measured no growth point within 240 s")


@pytest.mark.integration
@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
def test_an_interrupted_run_leaves_the_previous_report_intact(tmp_path, sig):
    out_dir = tmp_path / "report"
    out_dir.mkdir()
    previous = {name: f"previous {name}\n".encode() for name in ("plan.csv", "risk.csv", "windows.csv")}
    previous["manifest.json"] = b'{"wheelmaint_version": "previous"}\n'  # a report folder, which a run may replace
    for name, data in previous.items():
        (out_dir / name).write_bytes(data)
    fresh_cache = tmp_path / "cache"  # with no atlas, forces the model to run, so there is time to interrupt
    process = _cli(
        ["plan", str(CORPUS.parents[1] / "configs" / "fleet-example.yaml"), "--out", str(out_dir), "--atlas", "none"],
        env={"WHEELMAINT_CACHE_DIR": str(fresh_cache)},
    )
    _wait_for_a_growth_point(process, fresh_cache)
    process.send_signal(sig)
    out, err = process.communicate(timeout=120)
    assert process.returncode == 130, err
    assert "Traceback" not in err
    assert sorted(p.name for p in out_dir.iterdir()) == sorted(previous)  # no staging folder, no partial file
    for name, data in previous.items():
        assert (out_dir / name).read_bytes() == data


@pytest.mark.slow
def test_nothing_is_written_outside_the_report_directory(capsys, tmp_path):
    before = set(tmp_path.iterdir())
    code, out, err = run(capsys, ["wear", "--speed-kmh", "300", "--revolutions", "5", "--out", str(tmp_path / "r")])
    assert code == 0, err
    assert set(tmp_path.iterdir()) - before == {tmp_path / "r"}


def test_csv_cells_are_neutralised_and_numbers_have_the_stated_precision():
    from wheelmaint.io.tables import csv_text

    text = csv_text(pd.DataFrame({"id": ["=cmd|' /C calc'!A0", "+1", "-2", "@x", "ok"], "value_mm": [np.pi] * 5}))
    lines = text.splitlines()
    assert (
        lines[1].startswith("'=")
        and lines[2].startswith("'+")
        and lines[3].startswith("'-")
        and lines[4].startswith("'@")
    )
    assert lines[5] == "ok,3.14"  # a diameter column: 0.01 mm
    other = csv_text(pd.DataFrame({"value": [np.pi], "growth_efolds_per_mm": [np.pi], "distance_km": [1234.56]}))
    assert other.splitlines()[1] == "3.1415927,3.14,1235"  # 8 significant digits, 3 significant, 1 km


def test_growth_measurements_do_not_depend_on_the_worker_count(crh3):
    from wheelmaint.wear.growth import GrowthSettings, measure_growth_many

    points = [(300 / 3.6, d, None) for d in (0.9040, 0.9055, 0.9100)]
    fast = GrowthSettings(min_revolutions=60, max_revolutions=60, radial_wear_um=10.0)
    one = measure_growth_many(crh3, points, fast, workers=1, use_cache=False)
    two = measure_growth_many(crh3, points, fast, workers=2, use_cache=False)
    assert one == two

"""The growth atlas: round trip, interpolation, resumable builds, a Dask cluster, the shipped file, bad files."""

from __future__ import annotations

import json
import shutil
import sqlite3
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from numpy.testing import assert_allclose

from wheelmaint.atlas.store import (
    GROWTH_COLUMNS,
    atlas_points,
    build_atlas,
    curves_for,
    load_atlas,
    model_version,
    shipped_atlas,
)
from wheelmaint.errors import InputError, ModelError
from wheelmaint.units import kmh_to_ms
from wheelmaint.wear.curves import growth_curves
from wheelmaint.wear.fastgrowth import fast_growth
from wheelmaint.wear.growth import GrowthSettings, measure_growth

FAST = GrowthSettings(min_revolutions=60, max_revolutions=240, radial_wear_um=10.0)
DETUNINGS = (-0.02, 0.005, 0.05)
SPEEDS = (290.0, 310.0)


def _build(vehicle, out, **options):
    options = {
        "wear_laws": ("paper",),
        "families": (1,),
        "detunings": DETUNINGS,
        "settings": FAST,
        "workers": 1,
        "convergence": False,
        **options,
    }
    return build_atlas(vehicle, out, SPEEDS, **options)


@pytest.fixture(scope="module")
def small_atlas(crh3, tmp_path_factory):
    return _build(crh3, tmp_path_factory.mktemp("atlas") / "small.sqlite")


@pytest.mark.slow
def test_atlas_round_trips_and_pandas_reads_it(crh3, small_atlas):
    again = load_atlas(small_atlas.path)
    assert list(again.table.columns) == list(GROWTH_COLUMNS)
    assert len(again.table) == 2 * 3  # speeds x detunings (family 1 has one class)
    pd.testing.assert_frame_equal(again.table, small_atlas.table)
    with sqlite3.connect(small_atlas.path) as connection:  # the documented format: plain SQLite
        direct = pd.read_sql("SELECT * FROM growth", connection)
    assert len(direct) == len(again.table)
    meta = again.meta
    assert meta["parameter_set_hash"] == crh3.digest() and meta["model_version"] == model_version()
    assert meta["complete"] is True and meta["grid"]["detunings"] == list(DETUNINGS)
    # every stored value is the measurement itself
    point = atlas_points(crh3, [290.0], ["paper"], families=(1,), detunings=(0.005,))[0]
    measured = measure_growth(crh3, kmh_to_ms(290.0), point.diameter_m, point.order, FAST, use_cache=False)
    row = again.table[(again.table["speed_kmh"] == 290.0) & (again.table["nominal_detuning"] == 0.005)].iloc[0]
    assert row["efolds_per_mm"] == measured.efolds_per_mm
    assert row["seed_free_um_per_mm"] == measured.seed_free_um_per_mm


def test_interpolation_between_grid_speeds_matches_a_direct_measurement(crh3, small_atlas):
    """At 300 km/h, midway between the grid speeds 290 and 310, against curves measured there."""
    interpolated = small_atlas.curves(300.0, "paper", crh3)[0]
    direct = growth_curves(
        crh3,
        [kmh_to_ms(300.0)],
        detunings=DETUNINGS,
        settings=FAST,
        families=(1,),
        workers=1,
        reference_diameter_m=0.875,
    )[0]
    assert interpolated.order == direct.order
    scale = np.max(np.abs(direct.efolds_per_mm))
    # linear interpolation in speed: within 15 % of the curve's scale (measured: a few per cent)
    assert_allclose(interpolated.efolds_per_mm, direct.efolds_per_mm, atol=0.15 * scale)
    assert interpolated.source == "atlas"


@pytest.mark.slow
def test_an_interrupted_build_resumes_to_the_same_table(crh3, small_atlas, tmp_path):
    out = tmp_path / "resumed.sqlite"

    def stop_after_two(done, total):
        if done >= 2:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        _build(crh3, out, progress=stop_after_two)
    partial = load_atlas(out, allow_incomplete=True)
    assert 2 <= len(partial.table) < 6 and not partial.complete
    with pytest.raises(InputError, match="unfinished"):
        load_atlas(out)
    resumed = _build(crh3, out)
    pd.testing.assert_frame_equal(load_atlas(out).table, small_atlas.table)
    assert resumed.complete


@pytest.mark.slow
def test_the_convergence_record_covers_every_family_and_class(crh3, tmp_path):
    atlas = build_atlas(
        crh3,
        tmp_path / "c.sqlite",
        (310.0,),
        wear_laws=("paper",),
        families=(1, 2),
        detunings=(-0.02,),
        settings=FAST,
        workers=1,
        convergence=True,
    )
    record = pd.DataFrame(atlas.meta["convergence"])
    assert sorted(zip(record["family"], record["coincident"], strict=True)) == sorted(
        [(1, True), (2, True), (2, False)] * 2
    )
    assert set(record["variant"]) == {"beats x2", "wear x2"}
    base = atlas.table.set_index(["family", "coincident"])["efolds_per_mm"]
    for _, row in record.iterrows():  # the record's base figure is the atlas's own point
        assert row["efolds_per_mm"] == base[(row["family"], int(row["coincident"]))]
        assert row["difference"] == pytest.approx(row["variant_efolds_per_mm"] - row["efolds_per_mm"])


@pytest.mark.integration
def test_a_local_dask_cluster_builds_the_same_atlas_bit_for_bit(crh3, small_atlas, tmp_path):
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1", dashboard_address="127.0.0.1:0"
    ) as cluster:
        on_cluster = _build(crh3, tmp_path / "cluster.sqlite", scheduler=cluster.scheduler_address)
    pd.testing.assert_frame_equal(on_cluster.table, small_atlas.table, check_exact=True)


@pytest.mark.integration
@pytest.mark.parametrize(
    ("scheduler", "message"),
    [
        ("tcp://127.0.0.1:9", "cannot reach the Dask scheduler"),  # nothing listens: refused at once
        ("tcp://127.0.0.1", "not an address like tcp://HOST:PORT"),
        ("tcp://127.0.0.1:99999", "not an address like tcp://HOST:PORT"),
    ],
)
def test_an_unreachable_scheduler_is_an_input_error(crh3, tmp_path, scheduler, message):
    pytest.importorskip("distributed")
    with pytest.raises(InputError, match=message):
        _build(crh3, tmp_path / "x.sqlite", scheduler=scheduler)
    assert not (tmp_path / "x.sqlite").exists()  # refused before the atlas file is created


def test_curves_come_from_the_atlas_where_it_covers_and_are_measured_elsewhere(crh3, small_atlas):
    found = curves_for(crh3, [300.0], wear_law="paper", atlas=small_atlas, settings=FAST)
    assert found.from_atlas == [300.0] and found.measured == []
    assert "atlas" in found.note
    other = crh3.with_overrides({"lateral_damping_kNs_per_m": 70.0})
    with pytest.raises(InputError, match="parameter set"):
        curves_for(other, [300.0], wear_law="paper", atlas=small_atlas, settings=FAST)
    with pytest.raises(InputError, match="other growth settings"):
        curves_for(crh3, [300.0], wear_law="paper", atlas=small_atlas)


@pytest.mark.parametrize(
    "damage", ["missing", "truncated", "garbage", "edited", "other-model", "other-behaviour", "directory"]
)
def test_a_bad_atlas_file_is_one_clear_input_error(small_atlas, tmp_path, damage):
    path = tmp_path / "bad.sqlite"
    if damage == "missing":
        pass
    elif damage == "directory":
        path.mkdir()
    elif damage == "truncated":
        data = small_atlas.path.read_bytes()
        path.write_bytes(data[: len(data) // 2])
    elif damage == "garbage":
        path.write_bytes(b"SQLite format 3\x00" + b"\x13" * 5000)
    else:
        shutil.copy(small_atlas.path, path)
        with sqlite3.connect(path) as connection:
            if damage == "edited":
                connection.execute("UPDATE growth SET efolds_per_mm = efolds_per_mm + 1")
            else:  # built by other code: without a fingerprint, or with one this code does not reproduce
                connection.execute("UPDATE meta SET value = ? WHERE key = 'model_version'", (json.dumps("0" * 16),))
                stored = connection.execute("SELECT value FROM meta WHERE key = 'fingerprint'").fetchone()[0]
                fingerprint = json.loads(stored)
                fingerprint["verified_model_versions"] = ["0" * 16]
                fingerprint["probes"][0]["values"]["f2_hz"] *= 1.0 + 1e-6
                if damage == "other-model":
                    connection.execute("DELETE FROM meta WHERE key = 'fingerprint'")
                else:
                    update = "UPDATE meta SET value = ? WHERE key = 'fingerprint'"
                    connection.execute(update, (json.dumps(fingerprint),))
    vehicle = atlas_vehicle(small_atlas)
    with pytest.raises(InputError) as info:  # where a plan reads it: an atlas from another model is refused there
        curves_for(vehicle, [SPEEDS[0]], wear_law="paper", atlas=load_atlas(path), settings=FAST)
    assert "\n" not in str(info.value)
    if damage == "other-model":
        assert "model version" in str(info.value) and "no fingerprint" in str(info.value)
    if damage == "other-behaviour":
        assert "does not reproduce the atlas's fingerprint" in str(info.value) and "f2_hz" in str(info.value)


def atlas_vehicle(atlas):
    from wheelmaint.parameters import load_vehicle

    return load_vehicle("crh3")


@pytest.mark.integration
def test_the_cli_refuses_a_bad_atlas_with_exit_2(tmp_path):
    bad = tmp_path / "bad.sqlite"
    bad.write_text("not an atlas\n")
    exe = Path(sys.executable).with_name("wheelmaint")
    done = subprocess.run([str(exe), "atlas", "show", str(bad)], capture_output=True, text=True, timeout=120)
    assert done.returncode == 2
    assert "Traceback" not in done.stderr and len(done.stderr.strip().splitlines()) == 1


@pytest.mark.integration
def test_a_lost_cluster_mid_run_keeps_what_was_finished(crh3, tmp_path):
    distributed = pytest.importorskip("distributed")
    out = tmp_path / "lost.sqlite"
    cluster = distributed.LocalCluster(
        n_workers=1, threads_per_worker=1, processes=True, host="127.0.0.1", dashboard_address="127.0.0.1:0"
    )

    def close_after_one(done, total):
        if done >= 1:
            cluster.close()

    try:
        with pytest.raises(ModelError):
            _build(crh3, out, scheduler=cluster.scheduler_address, progress=close_after_one)
    finally:
        cluster.close()
    kept = load_atlas(out, allow_incomplete=True)
    assert len(kept.table) >= 1


@pytest.mark.slow  # over 10 s of CPU (issue 24: the default run under 90 s on 2 cores)
def test_the_shipped_atlas_agrees_with_a_fresh_measurement(crh3):
    """Regenerate a sample of the shipped CRH3 atlas's points with the current code: equal to the bit."""
    atlas = shipped_atlas(crh3)
    assert atlas is not None, "no shipped atlas matches the CRH3 parameter set and this model version"
    assert atlas.complete
    table = atlas.table
    rng = np.random.default_rng(20261216)
    sample = table[table["in_band"] == 1].iloc[rng.choice(int((table["in_band"] == 1).sum()), size=3, replace=False)]
    fast = atlas.meta.get("build_method") == "fast"
    if fast:  # and one of the points its build measured by wear runs (the shortest: 800 revolutions)
        runs = table[table["revolutions"] > 0]
        sample = pd.concat([sample, runs[runs["revolutions"] == runs["revolutions"].min()].iloc[[0]]])
    for _, row in sample.iterrows():
        settings = GrowthSettings(**atlas.meta["settings"], wear_law=row["wear_law"])
        where = (crh3, kmh_to_ms(row["speed_kmh"]), row["diameter_mm"] / 1e3, int(row["order"]))
        if fast:  # the way it was built: the linear-response solver, wear runs inside its fallback band
            measured = fast_growth(*where, family=int(row["family"]), growth_settings=settings, use_cache=False)
        else:
            measured = measure_growth(*where, settings, family=int(row["family"]), use_cache=False)
        assert measured.efolds_per_mm == pytest.approx(row["efolds_per_mm"], rel=1e-9, abs=1e-9), dict(row)
    covered = atlas.speeds_kmh("paper")
    assert covered[0] <= 150.0 and covered[-1] >= 380.0
    assert set(atlas.wear_laws) == {"paper", "energy"}


@pytest.mark.slow  # about 4 s of CPU: a build (issue 24: the default run under 90 s on 2 cores)
def test_a_fast_build_records_its_method_and_agrees_with_the_shipped_atlas(crh3, tmp_path):
    # issue 26: the linear-response solver fills the grid; the shipped atlas (wear runs) is the reference
    detunings = (-0.05, 0.05, 0.2)
    atlas = build_atlas(
        crh3, tmp_path / "fast.sqlite", (300.0,), wear_laws=("paper",), families=(1,), detunings=detunings,
        workers=1, method="fast",
    )  # fmt: skip
    assert atlas.meta["build_method"] == "fast"
    shipped = shipped_atlas(crh3)
    assert shipped is not None
    # since issue 26, round 7 the shipped atlas is itself a fast build: the same figures to the bit (its
    # agreement with wear runs is judged against bench/growth-reference.csv, tests/wear/test_fastgrowth.py)
    assert shipped.meta["build_method"] == "fast"
    reference = shipped.table[(shipped.table["speed_kmh"] == 300.0) & (shipped.table["wear_law"] == "paper")]
    for row in atlas.table.itertuples():
        match = reference[(reference["family"] == row.family) & (reference["nominal_detuning"] == row.nominal_detuning)]
        expected = float(match[match["coincident"] == row.coincident]["efolds_per_mm"].iloc[0])
        assert row.efolds_per_mm == pytest.approx(expected, rel=1e-9, abs=1e-9)
    with pytest.raises(InputError, match="build method"):  # resuming it by wear runs would mix the two
        build_atlas(crh3, tmp_path / "fast.sqlite", (300.0,), wear_laws=("paper",), families=(1,),
                    detunings=detunings, workers=1, convergence=False)  # fmt: skip
    with pytest.raises(InputError, match="build method must be one of"):
        build_atlas(crh3, tmp_path / "x.sqlite", (300.0,), method="harmonic")

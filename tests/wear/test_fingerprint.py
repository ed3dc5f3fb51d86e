"""The behavioural model fingerprint: what it probes, its tolerances, the cached verdict, recording, the CI check."""

from __future__ import annotations

import dataclasses
import json
import math
import shutil
import sqlite3
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest
from hypothesis import given
from hypothesis import strategies as st

from wheelmaint.atlas import validity as validity_module
from wheelmaint.atlas.reader import _shipped_paths
from wheelmaint.atlas.store import build_atlas, check_fingerprint, load_atlas, record_fingerprint
from wheelmaint.errors import ModelError
from wheelmaint.wear import fingerprint as fp
from wheelmaint.wear.growth import GrowthSettings

FAST = GrowthSettings(min_revolutions=60, max_revolutions=240, radial_wear_um=10.0)


@pytest.fixture(scope="module")
def small(crh3, tmp_path_factory):
    """A complete two-speed atlas of family n under the paper law (its build records the fingerprint)."""
    out = tmp_path_factory.mktemp("fingerprint") / "small.sqlite"
    return build_atlas(
        crh3, out, (290.0, 310.0), wear_laws=("paper",), families=(1,), detunings=(-0.02, 0.005, 0.05),
        settings=FAST, workers=1, convergence=False,
    )  # fmt: skip


@pytest.fixture
def fresh_verdicts(tmp_path, monkeypatch):
    """An empty verdict cache, on disk and in the process."""
    monkeypatch.setenv("WHEELMAINT_CACHE_DIR", str(tmp_path / "cache"))
    fp._VERDICTS.clear()
    yield tmp_path / "cache" / "fingerprint"
    fp._VERDICTS.clear()


def _shipped():
    return load_atlas(_shipped_paths()[0])


#: The growth probes of an atlas, by how it was built: its wear runs, or the linear-response solver
_GROWTH_KINDS = ("growth", "fast_growth")


def test_the_shipped_fingerprint_probes_every_family_class_and_law_on_both_sides_of_the_integer():
    atlas = _shipped()
    probes = atlas.meta["fingerprint"]["probes"]
    fast = atlas.meta.get("build_method") == "fast"
    side = [p for p in probes if p["probe"] == ("fast_growth" if fast else "growth")]
    combos = {(p["wear_law"], p["family"], p["coincident"], p["nominal_detuning"] > 0) for p in side}
    classes = [(1, True), (2, True), (2, False), (3, True), (3, False)]
    assert combos == {(law, k, c, side) for law in ("paper", "energy") for k, c in classes for side in (False, True)}
    assert len({p["speed_kmh"] for p in side}) == 2 and 12 <= len(side) <= 24
    assert all(abs(p["nominal_detuning"]) >= 0.02 for p in side)
    linear = [p for p in probes if p["probe"] == "linear"]
    assert any(p["values"]["growth_rate_per_s"] < 0 for p in linear)  # a speed outside the band
    kinds = {"linear", "band", "growth", "cycle"} | ({"fast_growth"} if fast else set())
    assert {p["probe"] for p in probes} == kinds
    if fast:  # the wear runs of its fallback band: family 2's coincident orders, both sides, both laws
        runs = [p for p in probes if p["probe"] == "growth"]
        assert {(p["wear_law"], p["family"], p["coincident"], p["nominal_detuning"]) for p in runs} == {
            ("paper", 2, True, -0.0075),
            ("energy", 2, True, 0.0075),
        }
        rows = atlas.table.set_index(["speed_kmh", "wear_law", "family", "coincident", "nominal_detuning"])
        for p in runs:  # each on a row the build measured by wear runs
            assert rows.loc[(p["speed_kmh"], p["wear_law"], 2, 1, p["nominal_detuning"]), "revolutions"] > 0
    assert atlas.meta["fingerprint"]["tolerances"]["efolds_per_mm"] == {"rtol": 1e-6, "atol": 1e-6}


def test_the_shipped_fingerprint_holds_the_atlas_own_values_where_its_points_coincide():
    atlas = _shipped()
    probes = atlas.meta["fingerprint"]["probes"]
    assert fp.compare_with_table(probes, atlas.table) == []
    for probe in (p for p in probes if p["probe"] in _GROWTH_KINDS):  # the very numbers of the table, to the bit
        row = atlas.table[
            (atlas.table["speed_kmh"] == probe["speed_kmh"])
            & (atlas.table["wear_law"] == probe["wear_law"])
            & (atlas.table["family"] == probe["family"])
            & (atlas.table["coincident"] == int(probe["coincident"]))
            & (atlas.table["nominal_detuning"] == probe["nominal_detuning"])
        ].iloc[0]
        assert probe["values"]["efolds_per_mm"] == row["efolds_per_mm"]
        seed_free = probe["values"]["seed_free_um_per_mm"]  # NaN for a linearised point (not computed)
        assert seed_free == row["seed_free_um_per_mm"] or (
            math.isnan(seed_free) and pd.isna(row["seed_free_um_per_mm"])
        )


@given(
    value=st.floats(-1e3, 1e3, allow_nan=False),
    fraction=st.floats(0.0, 0.99),
    quantity=st.sampled_from(sorted(fp.TOLERANCES)),
)
def test_a_value_passes_within_its_tolerance_and_fails_outside(value, fraction, quantity):
    rtol, atol = fp.TOLERANCES[quantity]
    allowed = atol + rtol * abs(value)
    recorded = [{"probe": "band", "values": {quantity: value}}]
    inside = [{"probe": "band", "values": {quantity: value + fraction * allowed}}]
    outside = [{"probe": "band", "values": {quantity: value + 1.01 * allowed + 1e-300}}]
    assert fp.compare_probes(recorded, inside) == []
    if value + 1.01 * allowed != value:  # representable
        assert len(fp.compare_probes(recorded, outside)) == 1
    nan = [{"probe": "band", "values": {quantity: math.nan}}]
    assert fp.compare_probes(nan, nan) == [] and len(fp.compare_probes(recorded, nan)) == 1


def test_stated_tolerances_rule_over_the_code_defaults():
    recorded = [{"probe": "band", "values": {"lower_kmh": 100.0}}]
    moved = [{"probe": "band", "values": {"lower_kmh": 100.001}}]
    assert len(fp.compare_probes(recorded, moved)) == 1
    assert fp.compare_probes(recorded, moved, {"lower_kmh": {"rtol": 0.0, "atol": 0.01}}) == []


@pytest.mark.slow
def test_a_refactor_that_keeps_behaviour_costs_one_probe_run_then_nothing(crh3, small, fresh_verdicts, monkeypatch):
    runs = []
    real = fp.measure_probes
    monkeypatch.setattr(fp, "measure_probes", lambda *a, **k: runs.append(1) or real(*a, **k))
    assert small.matches(crh3, FAST) is None and runs == []  # built by this very code: no probe
    monkeypatch.setattr(fp, "model_version", lambda: "f" * 16)  # the physics sources were edited
    assert fp.fingerprint_summary(small.meta)["valid_for_this_wheelmaint"] is None  # not known yet
    assert small.matches(crh3, FAST) is None and len(runs) == 1
    assert small.matches(crh3, FAST) is None and len(runs) == 1  # the process remembers
    fp._VERDICTS.clear()
    assert small.matches(crh3, FAST) is None and len(runs) == 1  # so does the cache dir
    assert len(list(fresh_verdicts.glob("*.json"))) == 1
    assert fp.fingerprint_summary(small.meta)["valid_for_this_wheelmaint"] is True
    monkeypatch.setattr(fp, "model_version", lambda: "e" * 16)  # another edit: probed again
    assert small.matches(crh3, FAST) is None and len(runs) == 2


def test_changed_behaviour_is_refused_and_the_refusal_is_cached(crh3, small, fresh_verdicts, monkeypatch, tmp_path):
    copy = tmp_path / "copy.sqlite"
    shutil.copy(small.path, copy)
    monkeypatch.setattr(fp, "model_version", lambda: "f" * 16)
    real = fp.measure_probes

    def drifted(*args, **kwargs):  # code whose growth moved by 1e-5: ten times the tolerance
        out = real(*args, **kwargs)
        for probe in out:
            if probe["probe"] == "growth":
                probe["values"]["efolds_per_mm"] *= 1.0 + 1e-5
        return out

    monkeypatch.setattr(fp, "measure_probes", drifted)
    problem = load_atlas(copy).matches(crh3, FAST)
    assert problem and "does not reproduce the atlas's fingerprint" in problem and "efolds_per_mm" in problem
    assert "\n" not in problem and "rebuild" in problem
    monkeypatch.setattr(fp, "measure_probes", real)
    fp._VERDICTS.clear()
    assert load_atlas(copy).matches(crh3, FAST) == problem  # from the cache dir, without a probe run
    assert fp.fingerprint_summary(load_atlas(copy).meta)["valid_for_this_wheelmaint"] is False


@pytest.mark.slow  # a small fast build and its probe: about 15 s of one core
def test_a_fast_atlas_is_probed_by_its_own_solver_and_its_wear_runs(crh3, tmp_path, fresh_verdicts, monkeypatch):
    # issue 26, round 7: the shipped atlas is built by the linear-response solver; its fingerprint holds
    # that solver's figures at the side points and wear runs where the build ran them (the fallback band)
    atlas = build_atlas(
        crh3, tmp_path / "fast.sqlite", (290.0, 310.0), wear_laws=("paper",), families=(1, 2),
        detunings=(-0.03, -0.0075, 0.0075, 0.03), settings=FAST, workers=1, method="fast",
    )  # fmt: skip
    probes = atlas.meta["fingerprint"]["probes"]
    runs = [p for p in probes if p["probe"] == "growth"]
    assert {(p["family"], p["coincident"], p["nominal_detuning"]) for p in runs} == {
        (2, True, -0.0075),
        (2, True, 0.0075),
    }
    assert len([p for p in probes if p["probe"] == "fast_growth"]) == 6  # 1, 2c, 2b on both sides
    assert fp.compare_with_table(probes, atlas.table) == []
    table = atlas.table.set_index(["speed_kmh", "family", "coincident", "nominal_detuning"])
    for p in probes:
        if p["probe"] in _GROWTH_KINDS:  # a wear-run probe sits on a wear-run row, a fast one on a linearised row
            revolutions = table.loc[
                (p["speed_kmh"], p["family"], int(p["coincident"]), p["nominal_detuning"]), "revolutions"
            ]
            assert (revolutions > 0) == (p["probe"] == "growth")
    assert check_fingerprint(atlas.path, crh3) == []
    real = fp.measure_probes

    def drifted(*args, **kwargs):  # a fast solver whose growth moved by 1e-5: ten times the tolerance
        out = real(*args, **kwargs)
        for probe in out:
            if probe["probe"] == "fast_growth":
                probe["values"]["efolds_per_mm"] *= 1.0 + 1e-5
        return out

    monkeypatch.setattr(fp, "model_version", lambda: "f" * 16)
    monkeypatch.setattr(fp, "measure_probes", drifted)
    problem = load_atlas(atlas.path).matches(crh3, FAST)
    assert problem and "fast_growth" in problem and "efolds_per_mm" in problem


def test_recording_keeps_the_table_and_refuses_code_that_does_not_reproduce_it(crh3, small, tmp_path, monkeypatch):
    copy = tmp_path / "copy.sqlite"
    shutil.copy(small.path, copy)
    with sqlite3.connect(copy) as connection:
        connection.execute("DELETE FROM meta WHERE key = 'fingerprint'")
    before = load_atlas(copy)
    recorded = record_fingerprint(copy, crh3)
    after = load_atlas(copy)
    pd.testing.assert_frame_equal(after.table, before.table)
    assert after.meta["table_sha256"] == before.meta["table_sha256"]
    assert (
        after.meta["fingerprint"]
        == recorded
        == small.meta["fingerprint"] | {"recorded_with": recorded["recorded_with"]}
    )
    assert fp.compare_with_table(recorded["probes"], after.table) == []
    assert recorded["verified_model_versions"] == [fp.model_version()]
    # a second record with other (behaviour-preserving) code keeps the values and adds the version
    monkeypatch.setattr(validity_module, "model_version", lambda: "0" * 16)
    again = record_fingerprint(copy, crh3)
    assert again["probes"] == recorded["probes"] and set(again["verified_model_versions"]) == {
        "0" * 16,
        fp.model_version(),
    }
    # code that does not reproduce the table's own points: refused, the file untouched
    real = validity_module.measure_probes

    def drifted(*args, **kwargs):
        out = real(*args, **kwargs)
        out[-2]["values"]["seed_free_um_per_mm"] *= 1.0 + 1e-4
        return out

    monkeypatch.setattr(validity_module, "measure_probes", drifted)
    with sqlite3.connect(copy) as connection:
        connection.execute("DELETE FROM meta WHERE key = 'fingerprint'")
    data = copy.read_bytes()
    with pytest.raises(ModelError, match="does not reproduce the atlas .*seed_free_um_per_mm.*rebuild"):
        record_fingerprint(copy, crh3)
    assert copy.read_bytes() == data


@pytest.mark.integration
def test_the_cli_records_and_checks_a_fingerprint(small, tmp_path):
    exe = str(Path(sys.executable).with_name("wheelmaint"))
    copy = tmp_path / "copy.sqlite"
    shutil.copy(small.path, copy)
    done = subprocess.run(
        [exe, "atlas", "fingerprint", "--check", str(copy)], capture_output=True, text=True, timeout=300
    )
    assert done.returncode == 0, done.stderr
    assert "reproduces the atlas's fingerprint" in " ".join(done.stdout.split())
    with sqlite3.connect(copy) as connection:  # a fingerprint no code reproduces
        stored = json.loads(connection.execute("SELECT value FROM meta WHERE key = 'fingerprint'").fetchone()[0])
        stored["probes"][0]["values"]["f2_hz"] += 1.0
        connection.execute("UPDATE meta SET value = ? WHERE key = 'fingerprint'", (json.dumps(stored),))
    done = subprocess.run(
        [exe, "atlas", "fingerprint", "--check", str(copy)], capture_output=True, text=True, timeout=300
    )
    assert done.returncode == 1 and "Traceback" not in done.stderr
    assert len(done.stderr.strip().splitlines()) == 1 and "f2_hz" in done.stderr
    done = subprocess.run([exe, "atlas", "fingerprint", str(tmp_path / "none.sqlite")], capture_output=True, text=True)
    assert done.returncode == 2 and len(done.stderr.strip().splitlines()) == 1


@pytest.mark.slow
def test_the_shipped_atlas_reproduces_its_fingerprint(crh3):
    """The CI check: this code reproduces the shipped atlas's probe (about 10 s of one core)."""
    path = _shipped_paths()[0]
    assert check_fingerprint(path, crh3) == []


#: A perturbation of each parameter the probe must catch: 1e-4 relative ("a little": a term of the model
#: scaled by 1.0001), 1e-4 absolute [SI] where the value is 0, one more for the initial polygon's order.
_PERTURBATION = 1e-4
#: Parameters that do not act on the growth per mm of radial wear the atlas holds, and why. For these the
#: test requires that no probe moves by 1e-3 of its tolerance: should one start acting, it fails.
_NOT_ACTING = {
    "rho": "the wear coefficient is calibrated to the natural wear rate: k / rho cancels",
    "kw_mild": "the wear coefficient is calibrated to the natural wear rate",
    "bw": "a scale of the wear work, cancelled by the calibration",
    "kw_severe": "the wear work stays below the severe-wear threshold at the probe points",
    "ww_threshold": "the wear work stays below the severe-wear threshold at the probe points",
    "max_operating_speed": "a service limit on the fleet file's speed levels, not a model parameter",
}


@pytest.mark.slow
@pytest.mark.parametrize("attr", [f.name for f in dataclasses.fields(fp.VehicleParameters) if f.type == "float"])
def test_the_probe_catches_a_small_change_of_every_parameter_that_acts(crh3, attr):
    shipped = _shipped()
    fingerprint = shipped.meta["fingerprint"]
    settings = GrowthSettings(**shipped.meta["settings"])
    value = getattr(crh3, attr)
    changed_value = value + 1.0 if attr == "n0" else (value * (1 + _PERTURBATION) if value else _PERTURBATION)
    changed = dataclasses.replace(crh3, **{attr: changed_value})
    tight = {k: {"rtol": 1e-3 * t["rtol"], "atol": 1e-3 * t["atol"]} for k, t in fingerprint["tolerances"].items()}
    # the cheap probes first, then the growth points one by one until one moves (for a parameter that
    # does not act, every third growth point is enough to show it: both laws, families and sides)
    probes = sorted(fingerprint["probes"], key=lambda p: p["probe"] in _GROWTH_KINDS)
    if attr in _NOT_ACTING:
        growth = [p for p in probes if p["probe"] in _GROWTH_KINDS]
        probes = [p for p in probes if p["probe"] not in _GROWTH_KINDS] + growth[::3]
    # the linear-response solver's figures (a fast atlas's probe) pass through a shooting to 1e-6 and central
    # differences: a scale that cancels moves them by up to ~1e-7 relative (3 % of the tolerance), not to the
    # bit; a tenth of the tolerance still catches any parameter that acts (they move the probe by far more)
    loose = {k: {"rtol": 100 * t["rtol"], "atol": 100 * t["atol"]} for k, t in tight.items()}
    for probe in probes:
        measured = fp.measure_probes(changed, settings, [probe])
        if attr in _NOT_ACTING:
            allowed = loose if probe["probe"] == "fast_growth" else tight
            assert fp.compare_probes([probe], measured, allowed) == [], f"{attr} acts now: {_NOT_ACTING[attr]}?"
        elif fp.compare_probes([probe], measured, fingerprint["tolerances"]):
            return
    if attr not in _NOT_ACTING:
        pytest.fail(f"no probe moves when {attr} changes from {value!r} to {changed_value!r}")

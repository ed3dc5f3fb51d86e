"""Seeded wear runs side by side (issue 26, round 7): ``run_wear_many``, ``integrate_runs`` and
``measure_growth_laws`` compute what the single runs compute, bit for bit, so batching is a speed change only."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from wheelmaint.errors import InputError
from wheelmaint.model.kernel import KERNELS, METHOD_CODES, integrate_runs
from wheelmaint.model.profile import polygon_profile
from wheelmaint.model.state import RunConditions, pack_parameters
from wheelmaint.wear.evolution import Stage, _steps_per_revolution, run_wear, run_wear_many
from wheelmaint.wear.growth import GrowthSettings, measure_growth, measure_growth_laws

SPEED_MS = 300.0 / 3.6


@pytest.mark.parametrize("method", ["dop853", "rk4"])
def test_integrate_runs_is_each_run_alone_bit_for_bit(spun_up_at_300_kmh, method):
    wheel, settings, x0 = spun_up_at_300_kmh
    n, dt = _steps_per_revolution(wheel, SPEED_MS, 4e-4 if method == "dop853" else 4e-5)
    profiles = np.array([polygon_profile(20, a) for a in (1e-6, -1e-6, 3e-6)])
    packed = np.array([pack_parameters(wheel, RunConditions(SPEED_MS, wear_scale=s)) for s in (1e3, 2e3, 0.0)])
    starts = np.array([x0, x0 * 1.01, x0])
    ends = np.empty_like(starts)
    wears = np.zeros(profiles.shape)
    done = np.zeros(3, dtype=np.int64)
    fz = np.zeros(3)
    lost = np.zeros(3, dtype=np.int64)
    integrate_runs(starts, ends, dt, n, packed, profiles, wears, METHOD_CODES[method], done, fz, lost)
    for r in range(3):
        alone = np.zeros(profiles.shape[1])
        traj, steps, fz_r, lost_r = KERNELS[method](starts[r], 0.0, dt, n, packed[r], profiles[r], n, alone)
        assert np.array_equal(ends[r], traj[-1])
        assert np.array_equal(wears[r], alone)
        assert (done[r], fz[r], lost[r]) == (steps, fz_r, lost_r)


def test_run_wear_many_is_run_wear_from_the_same_start(spun_up_at_300_kmh):
    wheel, settings, x0 = spun_up_at_300_kmh
    stages = [Stage(SPEED_MS, 12), Stage(250.0 / 3.6, 8)]
    profiles = [polygon_profile(20, 1e-6), polygon_profile(20, -1e-6), polygon_profile(33, 2e-6)]
    together = run_wear_many(wheel, stages, profiles, settings=settings, start_state=x0)
    assert len(together) == len(profiles)
    for profile, run in zip(profiles, together, strict=True):
        alone = run_wear(wheel, stages, initial_profile=profile, settings=settings, start_state=x0)
        assert np.array_equal(run.spectra, alone.spectra)
        assert np.array_equal(run.mean_wear_m, alone.mean_wear_m)
        assert np.array_equal(run.profile, alone.profile)
        assert np.array_equal(run.state, alone.state)
        assert run.calibration_factor == alone.calibration_factor
        assert run.min_fz == alone.min_fz
        assert all(np.array_equal(a, b) for a, b in zip(run.stage_profiles, alone.stage_profiles, strict=True))
        assert np.array_equal(run.stage_of_revolution, alone.stage_of_revolution)


def test_run_wear_many_without_profiles_is_empty(spun_up_at_300_kmh):
    wheel, settings, x0 = spun_up_at_300_kmh
    assert run_wear_many(wheel, [Stage(SPEED_MS, 1)], [], settings=settings, start_state=x0) == []


def test_runs_of_both_wear_laws_side_by_side_are_each_law_alone(spun_up_at_300_kmh):
    wheel, settings, x0 = spun_up_at_300_kmh
    stages = [Stage(SPEED_MS, 10)]
    profiles = [polygon_profile(20, 1e-6), polygon_profile(20, -1e-6)]
    together = run_wear_many(wheel, stages, profiles, settings=settings, start_state=x0, wear_laws=["energy", "paper"])
    for profile, run, law in zip(profiles, together, ["energy", "paper"], strict=True):
        own = replace(settings, wear_law=law)
        alone = run_wear(wheel, stages, initial_profile=profile, settings=own, start_state=x0)
        assert run.settings.wear_law == law
        assert np.array_equal(run.spectra, alone.spectra)
        assert np.array_equal(run.mean_wear_m, alone.mean_wear_m)
    with pytest.raises(InputError, match="wear law"):
        run_wear_many(wheel, stages, profiles, settings=settings, start_state=x0, wear_laws=["paper"])
    with pytest.raises(InputError, match="wear law"):
        run_wear_many(wheel, stages, profiles, settings=settings, start_state=x0, wear_laws=["paper", "archard"])


def test_a_point_under_both_laws_is_each_law_measured_alone(crh3):
    short = GrowthSettings(min_revolutions=15, max_revolutions=15)
    diameter = crh3.diameter - 0.01
    both = measure_growth_laws(crh3, SPEED_MS, diameter, None, short, ["paper", "energy"], family=2, use_cache=False)
    for law, point in zip(["paper", "energy"], both, strict=True):
        alone = measure_growth(crh3, SPEED_MS, diameter, None, replace(short, wear_law=law), family=2, use_cache=False)
        assert point == alone
    assert both[0].efolds_per_mm != both[1].efolds_per_mm  # the laws do differ

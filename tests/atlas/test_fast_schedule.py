"""The fast build's schedule (issue 26, round 7): the wear-run points first, longest first, a grid point's
wear laws in one job, then one job per speed and wear law for the linearised points; every point exactly
once, whatever the subset to build; a job of both laws gives each point what it gets alone."""

from __future__ import annotations

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from wheelmaint.atlas.fast import fast_jobs, measure_point_fast, measure_points_fast
from wheelmaint.atlas.points import atlas_points
from wheelmaint.wear.fastgrowth import FastGrowthSettings
from wheelmaint.wear.growth import GrowthSettings

SETTINGS = GrowthSettings()
FAST = FastGrowthSettings()


@pytest.fixture(scope="module")
def grid(crh3):
    return atlas_points(crh3, (250.0, 300.0), ("paper", "energy"))


def _falls_back(point) -> bool:
    return FAST.falls_back(point.family, point.order, point.nominal_detuning)


def _check(jobs, points):
    keys = [p.key for _, group, _ in jobs for p in group]
    assert sorted(keys) == sorted(p.key for p in points)  # every point once
    timed = [group for _, group, _ in jobs if _falls_back(group[0])]
    for group in timed:  # one grid point, its wear laws together
        assert len({p.key[:1] + p.key[2:] for p in group}) == 1
        assert len({p.wear_law for p in group}) == len(group)
        assert len({(p.order, p.diameter_m) for p in group}) == 1
    assert [group for _, group, _ in jobs[: len(timed)]] == timed  # the wear runs come first
    lengths = [SETTINGS.revolutions_for(group[0].nominal_detuning) for group in timed]
    assert lengths == sorted(lengths, reverse=True)  # longest first
    for _, group, _ in jobs[len(timed) :]:
        assert len({(p.speed_kmh, p.wear_law) for p in group}) == 1  # one limit cycle per job
        assert not any(_falls_back(p) for p in group)


def test_the_grid_schedule(crh3, grid):
    jobs = fast_jobs(crh3, grid, SETTINGS)
    _check(jobs, grid)
    timed = [group for _, group, _ in jobs if _falls_back(group[0])]
    assert timed and all(len(group) == 2 for group in timed)  # both laws of every wear-run point
    assert len(jobs) == len(timed) + 4  # two speeds x two laws of linearised points


@settings(max_examples=40, deadline=None)
@given(st.data())
def test_any_subset_is_scheduled_once(crh3, grid, data):
    chosen = data.draw(st.lists(st.sampled_from(grid), unique_by=lambda p: p.key))
    _check(fast_jobs(crh3, chosen, SETTINGS), chosen)


def test_a_wear_run_job_of_both_laws_gives_each_point_what_it_gets_alone(crh3, grid):
    short = GrowthSettings(min_revolutions=20, max_revolutions=20)  # the figures, not their convergence
    group = next(group for _, group, _ in fast_jobs(crh3, grid, short) if len(group) == 2)
    together = measure_points_fast((crh3, group, short))
    for point, (key, measured) in zip(group, together, strict=True):
        assert key == point.key
        alone = measure_point_fast(crh3, point, short)
        assert measured == alone
        assert measured.revolutions == 20 and math.isfinite(measured.efolds_per_mm)

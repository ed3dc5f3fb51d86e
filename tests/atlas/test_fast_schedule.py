"""The fast build's schedule (issue 26, round 7): the wear-run points first, longest first, then one job per
speed and wear law for the linearised points; every point exactly once, whatever the subset to build."""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from wheelmaint.atlas.fast import fast_jobs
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
    assert all(len(group) == 1 for group in timed)
    assert [group for _, group, _ in jobs[: len(timed)]] == timed  # the wear runs come first
    lengths = [SETTINGS.revolutions_for(group[0].nominal_detuning) for group in timed]
    assert lengths == sorted(lengths, reverse=True)  # longest first
    for _, group, _ in jobs[len(timed) :]:
        assert len({(p.speed_kmh, p.wear_law) for p in group}) == 1  # one limit cycle per job
        assert not any(_falls_back(p) for p in group)


def test_the_grid_schedule(crh3, grid):
    jobs = fast_jobs(crh3, grid, SETTINGS)
    _check(jobs, grid)
    timed = sum(1 for _, group, _ in jobs if len(group) == 1)
    assert 0 < timed < len(grid)
    assert len(jobs) == timed + 4  # two speeds x two laws of linearised points


@settings(max_examples=40, deadline=None)
@given(st.data())
def test_any_subset_is_scheduled_once(crh3, grid, data):
    chosen = data.draw(st.lists(st.sampled_from(grid), unique_by=lambda p: p.key))
    _check(fast_jobs(crh3, chosen, SETTINGS), chosen)

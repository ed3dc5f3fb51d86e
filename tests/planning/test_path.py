"""The turning path (wheelmaint.planning.path): the invariants a depot may never break, on generated
fleets, and the lathe visits, checked against the rules of the module docstring."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from wheelmaint.planning.path import PathRules, TurningEvents, plan_paths
from wheelmaint.planning.path_check import check_invariants

RULES = PathRules(
    drop_per_km=1e-5,  # 0.05 mm of radius per 10,000 km
    interval_km=200_000.0,
    cut_mm=3.0,
    bogie_limit_mm=2.0,
    car_limit_mm=4.0,
    limit_mm=830.0,
    margin_mm=0.2,
    horizon_km=100_000.0,
    unscheduled_window_km=20_000.0,
    lathe_wheelsets_per_visit=16,
)


def _fleet(trainsets: int, cars: int, seed: int, low_mm: float, high_mm: float, spread_mm: float):
    """Trainsets of ``cars`` 4-axle cars (2 bogies of 2 axles), diameters around a per-trainset level."""
    rng = np.random.default_rng(seed)
    names, car, bogie, d, next_km = [], [], [], [], []
    for t in range(trainsets):
        level = rng.uniform(low_mm, high_mm)
        km = rng.uniform(0.0, 200_000.0)
        for c in range(cars):
            for axle in range(4):
                names.append(f"T{t}")
                car.append(f"T{t}-{c}")
                bogie.append(f"T{t}-{c}-{axle // 2}")
                d.append(level + rng.uniform(-spread_mm, spread_mm))
                next_km.append(km)
    return np.array(names), np.array(bogie), np.array(car), np.array(d), np.array(next_km)


windows = st.lists(st.tuples(st.floats(831.0, 918.0), st.floats(0.05, 2.5)), min_size=0, max_size=6).map(
    lambda pairs: np.array([(a, a + w) for a, w in pairs], dtype=float).reshape(-1, 2)
)


@settings(max_examples=60, deadline=None)
@given(
    trainsets=st.integers(1, 4),
    cars=st.integers(1, 3),
    seed=st.integers(0, 10_000),
    band=st.tuples(st.floats(826.0, 915.0), st.floats(0.0, 8.0)),
    spread=st.floats(0.0, 2.5),
    high=windows,
    capacity=st.integers(1, 40),
    horizon=st.sampled_from([50_000.0, 100_000.0, 450_000.0]),
)
def test_the_invariants_hold_on_generated_fleets(trainsets, cars, seed, band, spread, high, capacity, horizon):
    """No wheel below the limit before its replacement; bogies and cars within their limits after every
    event; one history per wheel; every visit's range in every member's own range."""
    rules = PathRules(**{**RULES.__dict__, "lathe_wheelsets_per_visit": capacity, "horizon_km": horizon})
    names, bogie, car, d, next_km = _fleet(trainsets, cars, seed, band[0], band[0] + band[1], spread)
    paths = plan_paths(d, names, bogie, car, next_km, high, rules)
    assert check_invariants(paths, d, names, bogie, car, rules) == []
    for number, v in enumerate(paths.visits):
        own = [e for e in paths.events if e.visit == number and np.isfinite(e.due_km)]
        assert own  # a visit comes because a wheel is due
        assert v.shifts == -(-len(v.rows) // capacity)  # a visit over capacity takes consecutive shifts
    # a trainset never has two visits at one km: the second would be the first's next shift
    starts = [(v.trainset, round(v.to_km, 6)) for v in paths.visits]
    assert len(starts) == len(set(starts))
    # a wheel that is due is turned or replaced at or before its due km
    for e in paths.events:
        if np.isfinite(e.due_km):
            assert e.km <= e.due_km + 1e-6


def test_a_wheel_crossing_the_limit_before_its_turning_is_replaced_at_a_visit_before_it_crosses():
    names, bogie, car = np.array(["T"] * 4), np.array(["b1", "b1", "b2", "b2"]), np.array(["c"] * 4)
    d = np.array([830.1, 831.0, 831.2, 830.9])  # 830.1 mm reaches 830 mm after 10,000 km
    paths = plan_paths(d, names, bogie, car, np.full(4, 18_000.0), np.empty((0, 2)), RULES)
    first = paths.replacement[0]
    assert first.km <= 10_000.0 + 1e-6 and first.trigger == "limit" and first.visit == 0
    assert paths.visits[0].to_km == pytest.approx(10_000.0)
    assert check_invariants(paths, d, names, bogie, car, RULES) == []


def test_turning_one_wheel_turns_the_bogie_mate_the_limit_requires():
    """A wheel due into a window is turned 3 mm down; its bogie mate, 1.5 mm above it, would be 4.5 mm
    apart: it is turned too, as a bogie mate, and the pair ends within 2 mm."""
    names, bogie, car = np.array(["T"] * 4), np.array(["b1", "b1", "b2", "b2"]), np.array(["c"] * 4)
    d = np.array([910.0, 911.5, 911.0, 911.2])
    high = np.array([[909.0, 909.8]])  # wheel 0 meets it at once
    paths = plan_paths(d, names, bogie, car, np.full(4, 150_000.0), high, RULES)
    kinds = {e.row: (e.kind, e.trigger) for e in paths.events if e.km == 0.0}
    assert kinds[0] == ("unscheduled turning", "window")
    assert kinds[1] == ("unscheduled turning", "bogie mate")
    after = {e.row: e.to_mm for e in paths.events if e.km == 0.0}
    assert abs(after[0] - after[1]) <= 2.0 + 1e-9
    assert check_invariants(paths, d, names, bogie, car, RULES) == []


def test_a_trainsets_due_wheels_come_to_one_visit_and_the_next_turning_follows_from_it():
    """Wheels due within the unscheduled range of the first are turned at one visit; the scheduled
    turning starts from the diameter the visit left (one history per wheelset)."""
    n = 8
    names = np.array(["T"] * n)
    car = np.array([f"c{i // 4}" for i in range(n)])
    bogie = np.array([f"b{i // 2}" for i in range(n)])
    d = np.array([905.0, 905.1, 905.05, 905.12, 905.08, 905.02, 905.11, 905.04])
    high = np.array([[903.5, 904.5]])  # entered after about 50,000-62,000 km
    paths = plan_paths(d, names, bogie, car, np.full(n, 90_000.0), high, RULES)
    assert len(paths.visits) == 1
    visit = paths.visits[0]
    assert set(visit.rows) == set(range(n))
    assert visit.from_km <= visit.to_km
    for row in range(n):
        u, s = paths.first_unscheduled[row], paths.first_scheduled[row]
        assert s.from_mm == pytest.approx(u.to_mm - (s.km - u.km) * RULES.drop_per_km)
    assert check_invariants(paths, d, names, bogie, car, RULES) == []


def test_work_beyond_the_capacity_is_one_visit_over_consecutive_shifts():
    """8 wheels due at once with 3 a shift: one visit of 3 shifts at one km (not 3 visits on one day),
    every wheel inside its own range."""
    n = 8
    names, car, bogie = (
        np.array(["T"] * n),
        np.array([f"c{i}" for i in range(n)]),
        np.array([f"b{i}" for i in range(n)]),
    )
    d = np.full(n, 905.0)
    rules = PathRules(**{**RULES.__dict__, "lathe_wheelsets_per_visit": 3})
    paths = plan_paths(d, names, bogie, car, np.full(n, 90_000.0), np.array([[904.0, 904.5]]), rules)
    assert [(len(v.rows), v.shifts) for v in paths.visits] == [(8, 3)]
    assert check_invariants(paths, d, names, bogie, car, rules) == []


def test_check_invariants_finds_a_wheel_left_below_the_limit():
    names, bogie, car = np.array(["T"]), np.array(["b"]), np.array(["c"])
    d = np.array([830.5])
    paths = plan_paths(d, names, bogie, car, np.array([500_000.0]), np.empty((0, 2)), RULES)
    assert paths.replacement  # replaced before it crosses
    broken = type(paths)(
        TurningEvents.empty(), (), paths.segments, paths.replaced_km, paths.end_mm, paths.unturned_entry_mm,
        paths.unturned_window, paths.scheduled_km,
    )  # fmt: skip
    assert any("below the limit" in p for p in check_invariants(broken, d, names, bogie, car, RULES))


@settings(max_examples=30, deadline=None)
@given(
    trainsets=st.integers(2, 5),
    seed=st.integers(0, 10_000),
    band=st.tuples(st.floats(830.5, 915.0), st.floats(0.0, 8.0)),
    high=windows,
    horizon=st.sampled_from([100_000.0, 900_000.0]),
)
def test_trainsets_planned_together_have_the_paths_they_have_alone(trainsets, seed, band, high, horizon):
    """Trainsets run in one batch (and leave it when one comes due off its schedule) get the events,
    visits and wear segments each gets planned on its own."""
    rules = PathRules(**{**RULES.__dict__, "horizon_km": horizon})
    names, bogie, car, d, next_km = _fleet(trainsets, 2, seed, band[0], band[0] + band[1], 1.0)
    together = plan_paths(d, names, bogie, car, next_km, high, rules)

    def key(e, rows):
        return (rows[e.row], e.kind, round(e.km, 6), round(e.from_mm, 9), e.trigger)

    alone, visits = [], []
    for name in np.unique(names):
        rows = np.flatnonzero(names == name)
        paths = plan_paths(d[rows], names[rows], bogie[rows], car[rows], next_km[rows], high, rules)
        alone += [key(e, rows) for e in paths.events]
        visits += [(v.trainset, round(v.to_km, 6), len(v.rows)) for v in paths.visits]
        for (u1, l1), (u2, l2) in zip(together.segments, paths.segments, strict=False):
            np.testing.assert_allclose(u1[rows], u2)
            np.testing.assert_allclose(l1[rows], l2)
    assert sorted(key(e, np.arange(d.size)) for e in together.events) == sorted(alone)
    assert sorted((v.trainset, round(v.to_km, 6), len(v.rows)) for v in together.visits) == sorted(visits)
    assert check_invariants(together, d, names, bogie, car, rules) == []


@settings(max_examples=30, deadline=None)
@given(seed=st.integers(0, 10_000), shift=st.floats(0.01, 3.0), pick=st.integers(0, 10_000))
def test_check_invariants_finds_a_broken_history_and_a_bogie_out_of_its_limit(seed, shift, pick):
    """An event moved off its wheel's path breaks the one history; a turned wheel left ``bogie_limit_mm``
    + 1 mm above its bogie mate breaks the bogie limit (the check runs over all events at once)."""
    names, bogie, car, d, next_km = _fleet(3, 2, seed, 880.0, 900.0, 0.5)
    paths = plan_paths(d, names, bogie, car, next_km, np.empty((0, 2)), RULES)
    assert check_invariants(paths, d, names, bogie, car, RULES) == []
    turned = [i for i, e in enumerate(paths.events) if e.kind != "replace"]
    assume(turned)
    i = turned[pick % len(turned)]
    e = paths.events[i]

    def with_event(new):
        events = paths.events.view()
        return replace(paths, events=TurningEvents.of(events[:i] + (new,) + events[i + 1 :]))

    moved = check_invariants(with_event(e._replace(from_mm=e.from_mm + shift)), d, names, bogie, car, RULES)
    assert any(f"row {e.row}: " in p and "starts from" in p for p in moved)
    mates = [j for j in range(d.size) if bogie[j] == bogie[e.row] and j != e.row]
    assume(mates and not any(ev.kind == "replace" and ev.row in mates for ev in paths.events))
    # the mates are within the limit of it after the event: lifted by twice the limit + 1 mm, it is not
    lifted = e._replace(to_mm=e.to_mm + 2 * RULES.bogie_limit_mm + 1.0)
    problems = check_invariants(with_event(lifted), d, names, bogie, car, RULES)
    assert any(p.startswith(f"bogie {bogie[e.row]}:") and f"{e.km:,.0f} km" in p for p in problems)


@settings(max_examples=20, deadline=None)
@given(seed=st.integers(0, 10_000), high=windows)
def test_event_columns_and_their_public_view_agree(seed, high):
    """The events' columns (what the planner reads) and their TurningEvent view (one object per event)
    hold the same events, and each wheelset's first event of a kind is the one its position names."""
    names, bogie, car, d, next_km = _fleet(3, 2, seed, 835.0, 905.0, 1.0)
    paths = plan_paths(d, names, bogie, car, next_km, high, RULES)
    view = paths.events.view()
    assert len(view) == len(paths.events) == len(list(paths.events))
    again = TurningEvents.of(view)
    for name in ("row", "kind", "visit", "trigger"):
        np.testing.assert_array_equal(getattr(again, name), getattr(paths.events, name))
    for name in ("km", "from_mm", "to_mm", "due_km"):
        np.testing.assert_array_equal(getattr(again, name), getattr(paths.events, name))
    for kind, at in (("unscheduled turning", paths.first_unscheduled_at), ("replace", paths.replacement_at)):
        first = {}
        for e in view:
            if e.kind == kind:
                first.setdefault(e.row, e)
        assert {row: view[i] for row, i in enumerate(at.tolist()) if i >= 0} == first

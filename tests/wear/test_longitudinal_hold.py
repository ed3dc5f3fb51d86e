"""The longitudinal mode held (issue 26, round 8): ``RunConditions(longitudinal=False)``.

Row 4 of eq. (1) and the creep law (eqs. 2-3) drive xw, and nothing reads xw or Fx: not the vertical
rows, not the lateral creep force, not either wear law. Holding the mode must therefore leave every
other state, the booked wear and the growth figures exactly as the full model computes them.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from wheelmaint.model.equations import rhs
from wheelmaint.model.kernel import KERNELS
from wheelmaint.model.profile import polygon_profile
from wheelmaint.model.state import N_STATES, XW, XW_DOT, RunConditions, pack_parameters
from wheelmaint.wear.evolution import Stage, _steps_per_revolution, run_wear
from wheelmaint.wear.growth import GrowthSettings, measure_growth

SPEED_MS = 300.0 / 3.6
OTHERS = [i for i in range(N_STATES) if i not in (XW, XW_DOT)]


@settings(max_examples=60, deadline=None)
@given(
    state=st.lists(st.floats(-1e-3, 1e-3), min_size=N_STATES, max_size=N_STATES),
    t=st.floats(0.0, 0.1),
    law=st.sampled_from(["paper", "energy"]),
)
def test_held_mode_changes_no_other_derivative(crh3, state, t, law):
    x = np.array(state)
    profile = polygon_profile(20, 2e-6)
    full = rhs(t, x, pack_parameters(crh3, RunConditions(SPEED_MS, wear_law=law)), profile)
    held = rhs(t, x, pack_parameters(crh3, RunConditions(SPEED_MS, wear_law=law, longitudinal=False)), profile)
    assert np.array_equal(full[OTHERS], held[OTHERS])
    assert held[XW] == 0.0 and held[XW_DOT] == 0.0


@pytest.mark.parametrize("method", ["dop853", "rk4"])
def test_kernels_give_the_other_states_and_the_wear_bit_for_bit(spun_up_at_300_kmh, method):
    wheel, _, x0 = spun_up_at_300_kmh
    n, dt = _steps_per_revolution(wheel, SPEED_MS, 4e-4 if method == "dop853" else 4e-5)
    profile = polygon_profile(20, 1e-6)
    runs = {}
    for longitudinal in (True, False):
        p = pack_parameters(wheel, RunConditions(SPEED_MS, wear_scale=1e3, longitudinal=longitudinal))
        wear = np.zeros(profile.size)
        traj, done, min_fz, lost = KERNELS[method](x0, 0.0, dt, 3 * n, p, profile, n, wear)
        runs[longitudinal] = (traj, done, min_fz, lost, wear)
    (full, *full_counts, full_wear), (held, *held_counts, held_wear) = runs[True], runs[False]
    assert np.array_equal(full[:, OTHERS], held[:, OTHERS])
    assert np.array_equal(full_wear, held_wear)
    assert full_counts == held_counts
    assert np.all(held[:, [XW, XW_DOT]] == x0[[XW, XW_DOT]])  # held where it started
    assert not np.all(full[:, [XW, XW_DOT]] == x0[[XW, XW_DOT]])  # the full model moves it


def test_wear_run_spectra_are_those_of_the_full_model(spun_up_at_300_kmh):
    wheel, settings, x0 = spun_up_at_300_kmh
    stages = [Stage(SPEED_MS, 6)]
    full = run_wear(wheel, stages, initial_profile=polygon_profile(20, 1e-6), settings=settings, start_state=x0)
    held_settings = replace(settings, longitudinal=False)
    held = run_wear(wheel, stages, initial_profile=polygon_profile(20, 1e-6), settings=held_settings, start_state=x0)
    assert np.array_equal(full.spectra, held.spectra)
    assert np.array_equal(full.mean_wear_m, held.mean_wear_m)
    assert np.array_equal(full.profile, held.profile)
    assert np.array_equal(full.state[OTHERS], held.state[OTHERS])


def test_growth_runs_hold_it_and_measure_what_the_full_model_measures(crh3, monkeypatch):
    from wheelmaint.wear import growth

    short = GrowthSettings(min_revolutions=40, max_revolutions=40)
    assert short.wear_settings(40, crh3.diameter, hold_longitudinal=True).longitudinal is False
    assert short.wear_settings(40, crh3.diameter, hold_longitudinal=False).longitudinal is True
    diameter = crh3.diameter * 0.97
    held = measure_growth(crh3, SPEED_MS, diameter, 20, short, use_cache=False)
    monkeypatch.setattr(growth, "longitudinal_mode_damped", lambda vehicle, speed: False)  # integrate it
    full = measure_growth(crh3, SPEED_MS, diameter, 20, short, use_cache=False)
    assert held == full


def test_the_mode_is_held_only_where_it_is_damped(crh3, monkeypatch):
    from wheelmaint.analysis.stability import LONGITUDINAL_BLOCK, jacobian, longitudinal_mode_damped
    from wheelmaint.wear import growth

    assert longitudinal_mode_damped(crh3, SPEED_MS)
    # undamped: no viscous damping and a creep law falling at the steady creepage (b and d swapped)
    undamped = crh3.replace(cx=0.0, creep_b=crh3.creep_d, creep_d=crh3.creep_b)
    assert not longitudinal_mode_damped(undamped, SPEED_MS)
    block = jacobian(undamped, SPEED_MS)[LONGITUDINAL_BLOCK, LONGITUDINAL_BLOCK]
    assert block[1, 1] > 0.0  # negative damping: cx + P0 mu_x' < 0
    seen = []
    original = growth.run_wear_many

    def spy(*args, settings, **kwargs):
        seen.append(settings.longitudinal)
        return original(*args, settings=settings, **kwargs)

    monkeypatch.setattr(growth, "run_wear_many", spy)
    short = GrowthSettings(min_revolutions=3, max_revolutions=3)
    measure_growth(crh3, SPEED_MS, crh3.diameter * 0.97, 20, short, use_cache=False)
    monkeypatch.setattr(growth, "longitudinal_mode_damped", lambda vehicle, speed: False)
    measure_growth(crh3, SPEED_MS, crh3.diameter * 0.97, 20, short, use_cache=False)
    assert seen == [False, True]  # held where the mode is damped, integrated where it is not

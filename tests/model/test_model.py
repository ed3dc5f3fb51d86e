"""The coupled model: analytic Jacobian, kernel accuracy and convergence, the two integrators."""

from __future__ import annotations

import numpy as np
from numpy.testing import assert_allclose

from wheelmaint.analysis.stability import jacobian, steady_sliding_equilibrium
from wheelmaint.analysis.timedomain import initial_state, simulate, simulate_reference
from wheelmaint.model.equations import rhs
from wheelmaint.model.profile import order_spectrum, polygon_profile, profile_value_and_slope
from wheelmaint.model.state import RunConditions, pack_parameters

SPEED = 300 / 3.6


def test_equilibrium_is_a_fixed_point_of_the_rhs(crh3_round):
    eq = steady_sliding_equilibrium(crh3_round, SPEED)
    p = pack_parameters(crh3_round, RunConditions(SPEED))
    dx = rhs(0.0, eq.state, p, np.zeros(720))
    scale = np.array([1e-3, 1.0] * 5 + [1e-3])
    assert np.max(np.abs(dx) * scale) < 1e-9


def test_analytic_jacobian_matches_finite_differences(crh3_round):
    eq = steady_sliding_equilibrium(crh3_round, SPEED)
    p = pack_parameters(crh3_round, RunConditions(SPEED))
    profile = np.zeros(720)
    J = jacobian(crh3_round, SPEED)
    fd = np.empty_like(J)
    steps = np.array([1e-9, 1e-7] * 5 + [1e-9])
    for j, h in enumerate(steps):
        up, down = eq.state.copy(), eq.state.copy()
        up[j] += h
        down[j] -= h
        fd[:, j] = (rhs(0.0, up, p, profile) - rhs(0.0, down, p, profile)) / (2 * h)
    # central differences: truncation ~h^2, round-off ~eps/h relative to the largest entries
    assert_allclose(J, fd, rtol=1e-5, atol=1e-6 * np.abs(J).max())


def test_profile_interpolation_of_a_polygon():
    profile = polygon_profile(3, 10e-6, 0.3)
    theta = np.linspace(0, 2 * np.pi, 97)
    values = np.array([profile_value_and_slope(profile, t) for t in theta])
    assert_allclose(values[:, 0], 10e-6 * np.sin(3 * theta + 0.3), atol=1e-11)
    assert_allclose(values[:, 1], 30e-6 * np.cos(3 * theta + 0.3), atol=1e-8)  # cubic Hermite slope: 3e-4 relative


def test_order_spectrum_of_a_pure_polygon_is_a_single_line():
    spectrum = order_spectrum(polygon_profile(20, 5e-6), max_order=40)
    assert_allclose(spectrum[19], 5e-6, rtol=1e-12)
    assert np.delete(spectrum, 19).max() < 1e-18


def _developed_state(vehicle):
    return simulate(vehicle, SPEED, 1.5, x0=initial_state(vehicle, SPEED, 0.3)).states[-1]


def test_kernel_converges_at_fourth_order(crh3):
    x0 = _developed_state(crh3)
    reference = simulate(crh3, SPEED, 0.02, dt=1.25e-6, x0=x0, record_stride=1).states[-1]
    errors = []
    for dt in (2e-5, 1e-5, 5e-6):  # asymptotic range; at 8e-5 (omega dt = 0.3) the order is not yet 4
        end = simulate(crh3, SPEED, 0.02, dt=dt, x0=x0, record_stride=1).states[-1]
        errors.append(abs(end[9] - reference[9]))
    orders = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert np.all(orders > 3.7), orders  # RK4: 4


def test_kernel_agrees_with_solve_ivp(crh3):
    """Both paths integrate the same right-hand side; RK45 at rtol 1e-9 is the referee."""
    x0 = _developed_state(crh3)
    duration = 0.05
    kernel = simulate(crh3, SPEED, duration, dt=2e-5, x0=x0, record_stride=5)
    ref = simulate_reference(crh3, SPEED, duration, method="DOP853", rtol=1e-10, x0=x0, t_eval=kernel.t)
    assert ref.success
    y_kernel, y_ref = kernel.states[:, 8], ref.y[8]
    amplitude = np.ptp(y_ref)
    # RK4 at omega*dt = 0.074 drifts in phase by ~(omega dt)^4/120 per radian: 2e-5 over these 29 cycles
    assert np.max(np.abs(y_kernel - y_ref)) < 1e-4 * amplitude


def test_no_lateral_vibration_without_a_kick_outside_forcing(crh3_round):
    """From exact steady sliding with a round, balanced wheel nothing moves (below the band)."""
    eq = steady_sliding_equilibrium(crh3_round, 80 / 3.6)
    result = simulate(crh3_round, 80 / 3.6, 0.2, x0=eq.state)
    assert np.ptp(result.states[:, 9]) < 1e-12

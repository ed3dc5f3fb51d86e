"""The high-order kernel (fixed-step DOP853) against its tableau, its nominal order and the RK4 kernel."""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose, assert_array_equal

from wheelmaint.analysis.timedomain import initial_profile, initial_state, simulate
from wheelmaint.model import kernel
from wheelmaint.model.kernel import DIVERGENCE_LIMIT, METHOD_ORDER, integrate, integrate_high_order
from wheelmaint.model.state import RunConditions, pack_parameters
from wheelmaint.wear.evolution import _steps_per_revolution

SPEED = 300 / 3.6
METHODS = (integrate, integrate_high_order)


def _developed_state(vehicle):
    return simulate(vehicle, SPEED, 1.5, x0=initial_state(vehicle, SPEED, 0.3)).states[-1].copy()


def _run(method, vehicle, x0, dt, duration, sample, wear_scale=0.0, wear=None):
    """States every ``sample`` seconds (a multiple of dt) and the kernel's other outputs."""
    stride = int(round(sample / dt))
    assert abs(stride * dt - sample) < 1e-9 * sample
    p = pack_parameters(vehicle, RunConditions(SPEED, wear_scale=wear_scale))
    wear = np.zeros(1) if wear is None else wear
    return method(x0, 0.0, dt, int(round(duration / dt)), p, initial_profile(vehicle), stride, wear)


def test_tableau_is_scipys_dop853_and_satisfies_the_quadrature_conditions():
    from scipy.integrate._ivp import dop853_coefficients as scipy_dop853

    stages = scipy_dop853.N_STAGES
    assert_array_equal(kernel._DOP853_A, scipy_dop853.A[:stages, :stages])
    assert_array_equal(kernel._DOP853_B, scipy_dop853.B)
    assert_array_equal(kernel._DOP853_C, scipy_dop853.C[:stages])
    assert_allclose(kernel._DOP853_A.sum(axis=1), kernel._DOP853_C, atol=1e-14)  # stage times are consistent
    assert np.all(np.triu(kernel._DOP853_A) == 0.0)  # explicit
    b, c = kernel._DOP853_B, kernel._DOP853_C
    for q in range(1, 9):  # bushy-tree conditions of order 1..8: sum b c^(q-1) = 1/q
        assert b @ c ** (q - 1) == pytest.approx(1.0 / q, abs=1e-13), q


def test_high_order_kernel_converges_at_eighth_order(crh3):
    """Observed order between dt = 2e-4, 1e-4, 5e-5 s (omega2 dt = 0.74 ... 0.18) against dt = 6.25e-6 s.

    The wheel is round here (the 1 um unbalance still forces it). With the initial polygon the
    profile's Catmull-Rom interpolation is only C1: the contact excitation's rate has a kink at
    every grid point (20,700 per second at 300 km/h), and the error of any method stops falling
    at ~1e-9 of the response (order ~2 below that; at dt = 1e-4 s the 8th order is already lost).
    """
    vehicle = crh3.replace(a0=0.0)
    x0 = _developed_state(vehicle)
    duration, sample = 0.02, 2e-4
    reference = _run(integrate_high_order, vehicle, x0, 6.25e-6, duration, sample)[0]
    dts = np.array([2e-4, 1e-4, 5e-5])
    errors = []
    for dt in dts:
        traj, done, _, _ = _run(integrate_high_order, vehicle, x0, dt, duration, sample)
        assert done == int(round(duration / dt))
        errors.append(np.max(np.abs(traj[:, 8] - reference[:, 8])) / np.ptp(reference[:, 8]))
    errors = np.array(errors)
    orders = np.log(errors[:-1] / errors[1:]) / np.log(dts[:-1] / dts[1:])
    assert errors[-1] > 1e-13, errors  # still above round-off, so the orders are measured
    assert np.all(np.abs(orders - METHOD_ORDER["integrate_high_order"]) < 1.0), (orders, errors)


def test_high_order_kernel_agrees_with_rk4_at_small_dt(crh3):
    x0 = _developed_state(crh3)
    rk4, done4, fz4, lost4 = _run(integrate, crh3, x0, 5e-6, 0.05, 1e-4)
    high, done8, fz8, lost8 = _run(integrate_high_order, crh3, x0, 5e-6, 0.05, 1e-4)
    assert done4 == done8 == 10000
    assert rk4.shape == high.shape == (501, 11)
    assert lost4 == lost8 == 0
    assert fz8 == pytest.approx(fz4, rel=1e-9)
    # RK4's own error at omega2 dt = 0.018 over these 29 cycles: ~9e-8 of the lateral response
    # (states 8-10), ~1e-9 of the vertical and longitudinal ones
    span = np.ptp(high, axis=0)
    assert np.all(np.max(np.abs(high - rk4), axis=0) < 1e-6 * span), np.max(np.abs(high - rk4), axis=0) / span


def test_rk4_booking_converges_at_first_order_to_the_high_order_booking(crh3):
    """One revolution with wear on (wear scale 1, as wheelmaint.wear.evolution calibrates). RK4 books
    the depth at the start of each step (a left-point rule, first order in dt); DOP853 integrates it
    through the step (tests/model/test_wear_booking.py). At the wear run's own step (2e-5 s) and half of it,
    RK4's booking approaches DOP853's at first order: the difference halves with the step."""
    x0 = _developed_state(crh3)
    n, dt = _steps_per_revolution(crh3, SPEED, 2e-5)  # the RK4 wear step before DOP853 became the default
    p = pack_parameters(crh3, RunConditions(SPEED, wear_scale=1.0))
    profile = initial_profile(crh3)
    high = np.zeros(profile.size)
    traj, done, _, _ = integrate_high_order(x0, 0.0, dt, n, p, profile, n, high)
    assert done == n and traj.shape == (2, 11)
    differences = []
    for subdivision in (1, 2):
        rk4 = np.zeros(profile.size)
        integrate(x0, 0.0, dt / subdivision, n * subdivision, p, profile, n * subdivision, rk4)
        assert np.count_nonzero(rk4) == np.count_nonzero(high) == profile.size  # a revolution covers the grid
        assert rk4.sum() == pytest.approx(high.sum(), rel=1e-4 / subdivision, abs=0.0)
        differences.append(np.max(np.abs(rk4 - high)))
    assert differences[0] < 0.05 * np.ptp(high)
    assert differences[0] / differences[1] == pytest.approx(2.0, rel=0.1)


def test_high_order_step_is_scipys_dop853_step(crh3):
    """One DOP853 step by hand with scipy's tableau (the kernel writes the stage sums out)."""
    from scipy.integrate._ivp import dop853_coefficients as scipy_dop853

    from wheelmaint.model.equations import rhs

    x0 = _developed_state(crh3)
    p = pack_parameters(crh3, RunConditions(SPEED))
    profile = initial_profile(crh3)
    dt, t = 3e-4, 0.01
    stages = scipy_dop853.N_STAGES
    a, b, c = scipy_dop853.A[:stages, :stages], scipy_dop853.B, scipy_dop853.C[:stages]
    k = np.zeros((stages, 11))
    for s in range(stages):
        k[s] = rhs(t + c[s] * dt, x0 + dt * (a[s, :s] @ k[:s]), p, profile)
    expected = x0 + dt * (b @ k)
    traj = integrate_high_order(x0, t, dt, 1, p, profile, 1, np.zeros(1))[0]
    assert_allclose(traj[1], expected, rtol=1e-12, atol=1e-18)


def test_no_wear_is_booked_without_a_wear_scale(crh3):
    x0 = _developed_state(crh3)
    wear = np.zeros(720)
    _run(integrate_high_order, crh3, x0, 1e-4, 0.01, 1e-4, wear_scale=0.0, wear=wear)
    assert not wear.any()


@pytest.mark.parametrize("method", METHODS)
def test_divergence_stops_both_methods_alike(crh3, method):
    x0 = _developed_state(crh3)
    # a state outside the limit is taken as divergence after the first step
    start = x0.copy()
    start[6] = DIVERGENCE_LIMIT * 1.5
    traj, done, min_fz, lost = _run(method, crh3, start, 1e-4, 0.01, 2e-4)
    assert done == 0 and traj.shape == (1, 11)
    assert_array_equal(traj[0], start)
    assert np.isfinite(min_fz)
    # NaN in, nothing recorded beyond the start
    start = x0.copy()
    start[8] = np.nan
    traj, done, _, _ = _run(method, crh3, start, 1e-4, 0.01, 2e-4)
    assert done == 0 and traj.shape == (1, 11)
    # a finite run records every stride, the start included
    traj, done, _, _ = _run(method, crh3, x0, 1e-4, 0.01, 3e-4)
    assert done == 100 and traj.shape == (100 // 3 + 1, 11)
    assert_array_equal(traj[0], x0)


def test_rk4_result_does_not_depend_on_the_shared_driver(crh3):
    """integrate is RK4 step for step: one step by hand from the developed state."""
    from wheelmaint.model.equations import rhs

    x0 = _developed_state(crh3)
    p = pack_parameters(crh3, RunConditions(SPEED))
    profile = initial_profile(crh3)
    dt, t = 2e-5, 0.0
    k1 = rhs(t, x0, p, profile)
    k2 = rhs(t + 0.5 * dt, x0 + 0.5 * dt * k1, p, profile)
    k3 = rhs(t + 0.5 * dt, x0 + 0.5 * dt * k2, p, profile)
    k4 = rhs(t + dt, x0 + dt * k3, p, profile)
    expected = x0 + dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
    traj = integrate(x0, t, dt, 1, p, profile, 1, np.zeros(1))[0]
    assert_allclose(traj[1], expected, rtol=1e-13, atol=1e-18)


@pytest.mark.parametrize("method", METHODS, ids=lambda m: m.__name__)
def test_a_kernel_returns_a_named_integration_that_unpacks_as_before(crh3, method):
    """integrate's result names its four parts, and is still the tuple callers unpack."""
    from wheelmaint.model.kernel import Integration

    x0 = initial_state(crh3, SPEED, 0.3)
    dt, steps, stride = 2e-5, 40, 10
    result = _run(method, crh3, x0, dt, steps * dt, stride * dt)
    assert isinstance(result, Integration) and result._fields == (
        "trajectory",
        "steps_done",
        "min_fz",
        "contact_lost_steps",
    )
    trajectory, done, min_fz, lost = result
    assert trajectory is result.trajectory and result.trajectory.shape == (steps // stride + 1, x0.size)
    assert_array_equal(result.trajectory[0], x0)
    assert done == result.steps_done == steps and lost == result.contact_lost_steps == 0
    assert min_fz == result.min_fz and min_fz > 0.0


def test_a_zero_record_stride_is_refused_not_run(crh3):
    """Under numba's numpy error model an integer division by zero gives 0: the kernel refuses the stride
    (it would otherwise write past its trajectory buffer), and ``simulate`` says so as an input error."""
    import numpy as np

    from wheelmaint.analysis.timedomain import initial_state, simulate
    from wheelmaint.errors import InputError
    from wheelmaint.model.kernel import KERNELS
    from wheelmaint.model.state import RunConditions, pack_parameters

    speed = 300.0 / 3.6
    p = pack_parameters(crh3, RunConditions(speed))
    for integrator in KERNELS.values():
        with pytest.raises(ValueError, match="record_stride must be >= 1"):
            integrator(initial_state(crh3, speed), 0.0, 1e-4, 10, p, np.zeros(720), 0, np.zeros(1))
    worn = pack_parameters(crh3, RunConditions(speed, wear_scale=1.0))
    with pytest.raises(ValueError, match="wear accumulator"):
        KERNELS["dop853"](initial_state(crh3, speed), 0.0, 1e-4, 10, worn, np.zeros(720), 5, np.zeros(0))
    with pytest.raises(InputError, match="record_stride must be a whole number of steps >= 1, got 0"):
        simulate(crh3, speed, 1e-3, dt=1e-4, record_stride=0)

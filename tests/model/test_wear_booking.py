"""Wear booking of the DOP853 kernel (the depth integrated through each step) against analytic limits.

RK4 books the depth at the start of each step over the arc of the step (a left-point rule: the
deposit lags by half a step, first order in dt). DOP853 books the L2 projection of the depth
through the step onto cubics, with the projection's moments from the step's own quadrature
(:mod:`wheelmaint.model.kernel`). The references here are analytic, or RK4 at steps small enough
to be extrapolated to dt -> 0 (Richardson, first order).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

from wheelmaint.analysis.stability import steady_sliding_equilibrium
from wheelmaint.analysis.timedomain import initial_state, simulate
from wheelmaint.model import kernel
from wheelmaint.model.kernel import KERNELS, integrate, integrate_high_order
from wheelmaint.model.kinematics import diameter_for_order
from wheelmaint.model.profile import polygon_profile
from wheelmaint.model.state import N_PACKED, P_OMEGA, P_THETA0, RunConditions, pack_parameters
from wheelmaint.wear.evolution import Stage, WearSettings, _steps_per_revolution, profile_spectrum, run_wear
from wheelmaint.wear.growth import GrowthSettings, measure_growth

SPEED = 300 / 3.6
POINTS = 720


def _spectrum(wear):
    c = np.fft.rfft(wear) / wear.size
    c[1:] *= 2.0
    return c


def _book_function(depth_of_u, steps, theta0=0.0, points=POINTS):
    """Book one revolution with :func:`kernel._deposit_wear_cubic`, the depth given as a function of
    the contact's position u [grid cells] and evaluated at the stage times, as the kernel does."""
    omega = 2.0 * math.pi  # one revolution per second; only omega dt matters
    p = np.zeros(N_PACKED)
    p[P_OMEGA], p[P_THETA0] = omega, theta0
    dt = 1.0 / steps
    wear = np.zeros(points)
    depth = np.zeros(kernel._DOP853_STAGES)
    for step in range(steps):
        t = step * dt
        for s in range(kernel._DOP853_STAGES):
            if kernel._DOP853_B[s] != 0.0:
                u = (theta0 + omega * (t + kernel._DOP853_C[s] * dt)) / (2.0 * math.pi) * points
                depth[s] = depth_of_u(u)
        kernel._deposit_wear_cubic(t, depth, p, wear, dt)
    return wear


@pytest.mark.parametrize("steps", [7, 70, 87, 174, 868, 5001])
def test_constant_depth_books_exactly_uniform_wear_whatever_the_step(steps):
    """0.14 to 103 grid cells per step, from an angle off the grid: uniform to rounding (no ripple)."""
    wear = _book_function(lambda u: 3.0e-7, steps, theta0=0.123)
    assert_allclose(wear, 3.0e-7, rtol=1e-12, atol=0.0)


@pytest.mark.parametrize(
    "order, steps, tolerance, alias_tolerance",
    [(20, 87, 1e-5, 2e-4), (40, 87, 1e-3, 3e-4), (60, 87, 1e-2, 3e-3), (97, 174, 3e-3, 1e-3)],
)
def test_sinusoidal_depth_is_booked_at_its_order_with_the_right_amplitude_and_phase(
    order, steps, tolerance, alias_tolerance
):
    """depth(u) = 1 + 0.3 sin(kappa u), kappa = 2 pi m / N: the exact deposit on the hat basis is
    1 + 0.3 sinc^2(kappa / 2) sin(kappa j) at node j. 87 steps per revolution is 8.3 cells per step
    (DOP853 at 4e-4 s at 300 km/h), so the wave turns by 1.44 rad per step at order 20 (family 1:
    f2 at 4e-4 s, at any speed), 2.9 rad at order 40 (2 f2), 4.3 rad at order 60 (3 f2); order 97
    at 174 steps also turns by 2.9 rad. Measured errors of the booked order: 1.1e-6, 2.5e-4,
    5.2e-3, 1.1e-3, falling as (phase per step)^8 (the deposit's error at its own order is second
    order in the cubic's error). A left-point rule (RK4's booking) would be off in phase by half
    the phase per step: 0.72 rad at order 20 here, 0.074 rad for RK4 at 4e-5 s. The cubic's error
    also books aliases at orders m +- k x steps; within the orders a wear run keeps (1..100) they
    stay below ``alias_tolerance`` of the booked wave (measured 4.6e-5, 6.8e-5, ~1e-3, 3.6e-4)."""
    kappa = 2.0 * math.pi * order / POINTS
    wear = _book_function(lambda u: 1.0 + 0.3 * math.sin(kappa * u), steps, theta0=0.4)
    booked = 0.3 * (math.sin(kappa / 2) / (kappa / 2)) ** 2
    expected = 1.0 + booked * np.sin(kappa * np.arange(POINTS))
    c, c_expected = _spectrum(wear), _spectrum(expected)
    assert abs(c[order] - c_expected[order]) < tolerance * abs(c_expected[order])
    assert abs(c[0] - 1.0) < 1e-12  # the mean is exact
    others = np.abs(c[1:101])
    others[order - 1] = 0.0
    assert others.max() < alias_tolerance * booked


def test_projection_matrix_recovers_cubics_and_projects_quartics():
    """The moments come from the step's quadrature (exact to degree 7): a cubic in time is recovered
    exactly, and s^4 is projected as the exact L2 projection onto cubics would."""
    m = kernel._WEAR_FROM_STAGES
    c = kernel._DOP853_C
    for power in range(4):
        expected = np.zeros(4)
        expected[power] = 1.0
        assert_allclose(m @ c**power, expected, atol=1e-12)
    # exact L2 projection of s^4 on [0, 1] onto cubics, by Gauss-Legendre quadrature
    x, w = np.polynomial.legendre.leggauss(10)
    s, w = 0.5 * (x + 1.0), 0.5 * w
    vandermonde = np.vander(s, 4, increasing=True)
    gram = vandermonde.T @ (w[:, None] * vandermonde)
    exact = np.linalg.solve(gram, vandermonde.T @ (w * s**4))
    assert_allclose(m @ c**4, exact, atol=1e-12)
    assert abs(m[0].sum() - 1.0) < 1e-13
    assert np.all(np.abs(m[1:].sum(axis=1)) < 1e-12)
    assert np.all(m[:, kernel._DOP853_B == 0.0] == 0.0)  # only the stages that carry quadrature weight


@pytest.mark.parametrize("target_dt", [4e-5, 2e-4, 4e-4, 1e-3])
def test_steady_sliding_books_uniform_wear(crh3, target_dt):
    """Steady sliding on a round wheel: constant creep force, so constant depth per passage; a
    revolution of the DOP853 kernel books it uniform to rounding (measured 2e-13 to 4e-13) at any
    step dividing the revolution, 0.8 to 21 cells per step."""
    vehicle = crh3.replace(a0=0.0, ew=0.0)
    x0 = steady_sliding_equilibrium(vehicle, SPEED).state
    p = pack_parameters(vehicle, RunConditions(SPEED, wear_scale=1.0, theta0=0.37))
    n, dt = _steps_per_revolution(vehicle, SPEED, target_dt)
    wear = np.zeros(POINTS)
    integrate_high_order(x0, 0.0, dt, n, p, np.zeros(POINTS), n, wear)
    assert wear.mean() > 0
    assert np.ptp(wear) < 1e-11 * wear.mean()


@pytest.fixture(scope="module")
def limit_cycle_revolution(crh3):
    """A developed limit cycle at 300 km/h on a seeded profile (orders 20 and 41), with the RK4 booking
    of one revolution at dt ~ 1e-6 and 5e-7 s extrapolated to dt -> 0."""
    x0 = simulate(crh3, SPEED, 1.5, x0=initial_state(crh3, SPEED, 0.3)).states[-1].copy()
    profile = polygon_profile(20, 1e-6) + polygon_profile(41, 0.5e-6)
    p = pack_parameters(crh3, RunConditions(SPEED, wear_scale=1.0))
    booked = []
    for target in (1e-6, 5e-7):
        n, dt = _steps_per_revolution(crh3, SPEED, target)
        wear = np.zeros(POINTS)
        integrate(x0, 0.0, dt, n, p, profile, n, wear)
        booked.append(wear)
    reference = 2.0 * booked[1] - booked[0]
    return x0, profile, p, reference, booked[1]


def test_booked_revolution_equals_the_time_integral_of_the_depth(crh3, limit_cycle_revolution):
    """DOP853 at 4e-4 s (8.3 cells per step) against RK4 at dt -> 0: the total over a revolution
    (= the time integral of the depth rate x the cells swept per second) to 2e-5 (measured 1.1e-5,
    the trajectory's own error at that step), the booked orders 20 and 41 to 1e-3 (measured
    6e-5 and 4e-4), cell by cell after the order-100 filter to 3e-3 of the pattern's range
    (measured 1.3e-3). RK4's left-point booking at 4e-5 s is off by 7 % at order 20, 15 % at
    order 41 and 4.4e-2 cell by cell."""
    x0, profile, p, reference, rk4_fine = limit_cycle_revolution
    n, dt = _steps_per_revolution(crh3, SPEED, 4e-4)
    wear = np.zeros(POINTS)
    integrate_high_order(x0, 0.0, dt, n, p, profile, n, wear)
    assert wear.sum() == pytest.approx(reference.sum(), rel=2e-5)
    assert rk4_fine.sum() == pytest.approx(reference.sum(), rel=1e-5)  # the reference is converged
    c, c_ref = _spectrum(wear), _spectrum(reference)
    for order in (20, 41):
        assert abs(c[order] - c_ref[order]) < 1e-3 * abs(c_ref[order]), order
    # and after the wear run's low-pass filter (order 100), cell by cell
    low = np.fft.rfft(wear - reference)
    low[101:] = 0.0
    assert np.max(np.abs(np.fft.irfft(low, n=POINTS))) < 3e-3 * np.ptp(reference)


def test_method_setting_chooses_the_kernel(crh3):
    assert KERNELS == {"rk4": integrate, "dop853": integrate_high_order}
    with pytest.raises(Exception, match="integration method"):
        WearSettings(method="euler").check()
    settings = GrowthSettings(method="dop853", time_step_s=4e-4).wear_settings(
        300, crh3.diameter, hold_longitudinal=True
    )
    assert (settings.method, settings.time_step_s) == ("dop853", 4e-4)
    result = run_wear(crh3, [Stage(SPEED, 3)], settings=WearSettings(method="dop853", time_step_s=4e-4))
    assert result.revolutions == 3 and result.total_removed_m > 0
    assert np.all(np.isfinite(result.spectra)) and profile_spectrum(result.profile).shape == (101,)


def test_growth_with_dop853_agrees_with_converged_rk4(crh3):
    """A short growth measurement (20 revolutions per run) at detuning n - m = 0.05, where RK4's
    first-order booking error is largest: DOP853 at 4e-4 s within 2 % of RK4 extrapolated to
    dt -> 0 from 1e-5 and 5e-6 s (measured +0.2 %; RK4 at the growth default 4e-5 s is 14 % low)."""
    from wheelmaint.analysis.stability import stability_at

    f2 = stability_at(crh3, SPEED).frequency_hz
    diameter = diameter_for_order(crh3, SPEED, 20.05, f2)
    short = {"min_revolutions": 20, "max_revolutions": 20, "radial_wear_um": 10.0}

    def growth(method, dt):
        settings = GrowthSettings(method=method, time_step_s=dt, **short)
        return measure_growth(crh3, SPEED, diameter, 20, settings, use_cache=False).efolds_per_mm

    reference = 2.0 * growth("rk4", 5e-6) - growth("rk4", 1e-5)
    assert growth("dop853", 4e-4) == pytest.approx(reference, rel=0.02)

"""Contact laws against the paper's equations (2)-(5), (16)-(19) and their analytic properties."""

from __future__ import annotations

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st
from numpy.testing import assert_allclose

from wheelmaint.laws import (
    longitudinal_friction_coefficient,
    longitudinal_friction_slope,
    lugre_bristle_rate,
    lugre_force,
    stribeck_friction_coefficient,
    stribeck_friction_slope,
    vertical_contact_force,
    wear_depth_per_passage,
    wear_work_density,
)
from wheelmaint.laws.wear import WEAR_LAW_ENERGY, WEAR_LAW_PAPER

A, B, C, D = 0.53, 0.43, 0.53, 8.64  # Section 2.2
MU_S, MU_M, VS, PHI = 0.25, 0.5, 0.2, 0.9  # Section 4
speeds = st.floats(min_value=-50.0, max_value=50.0, allow_nan=False)


def test_longitudinal_law_matches_eq2_for_positive_creepage():
    v = 0.1
    assert_allclose(
        longitudinal_friction_coefficient(v, A, B, C, D), A * math.exp(-B * v) - C * math.exp(-D * v), rtol=1e-14
    )


@given(speeds)
def test_longitudinal_law_is_odd_and_bounded(v):
    mu = longitudinal_friction_coefficient(v, A, B, C, D)
    assert mu == pytest.approx(-longitudinal_friction_coefficient(-v, A, B, C, D), abs=1e-15)
    assert abs(mu) <= max(A, C)  # |Fx| <= max(mu_x) Fz


def test_longitudinal_law_is_continuous_at_zero():
    assert abs(longitudinal_friction_coefficient(1e-12, A, B, C, D)) < 1e-10
    assert abs(longitudinal_friction_coefficient(-1e-12, A, B, C, D)) < 1e-10


@given(st.floats(min_value=1e-4, max_value=5.0))
def test_longitudinal_slope_matches_finite_difference(v):
    h = 1e-7
    fd = (
        longitudinal_friction_coefficient(v + h, A, B, C, D) - longitudinal_friction_coefficient(v - h, A, B, C, D)
    ) / (2 * h)
    assert_allclose(longitudinal_friction_slope(v, A, B, C, D), fd, rtol=1e-5, atol=1e-7)


def test_stribeck_curve_limits():
    assert_allclose(stribeck_friction_coefficient(0.0, MU_S, MU_M, VS, PHI), MU_M)  # static limit
    assert_allclose(stribeck_friction_coefficient(100.0, MU_S, MU_M, VS, PHI), MU_S, atol=1e-12)  # sliding limit
    assert_allclose(stribeck_friction_coefficient(VS, MU_S, MU_M, VS, PHI), MU_S + (MU_M - MU_S) / math.e)


@given(speeds)
def test_stribeck_curve_is_even_and_between_limits(v):
    mu = stribeck_friction_coefficient(v, MU_S, MU_M, VS, PHI)
    assert MU_S <= mu <= MU_M
    assert mu == stribeck_friction_coefficient(-v, MU_S, MU_M, VS, PHI)


@given(st.floats(min_value=1e-3, max_value=5.0))
def test_stribeck_slope_matches_finite_difference_and_falls(v):
    h = 1e-7
    fd = (
        stribeck_friction_coefficient(v + h, MU_S, MU_M, VS, PHI)
        - stribeck_friction_coefficient(v - h, MU_S, MU_M, VS, PHI)
    ) / (2 * h)
    slope = stribeck_friction_slope(v, MU_S, MU_M, VS, PHI)
    assert_allclose(slope, fd, rtol=1e-5, atol=1e-9)
    assert slope < 0  # the falling curve that feeds the lateral mode


def test_lugre_steady_state_force_equals_stribeck_force():
    """ds/dt = 0 gives s = Fvr/sigma0 sign(v) and Fy = mu_y Fz (eq. 4 in steady sliding)."""
    sigma0, sigma1, fz, v = 4.05e6, 3.33e5, 80e3, 0.3
    fvr = stribeck_friction_coefficient(v, MU_S, MU_M, VS, PHI) * fz
    s = fvr / sigma0
    assert abs(lugre_bristle_rate(s, v, fvr, sigma0)) < 1e-15
    assert_allclose(lugre_force(s, 0.0, sigma0, sigma1), fvr)


@given(st.floats(min_value=-0.02, max_value=0.02), st.floats(min_value=-3, max_value=3))
def test_lugre_bristle_relaxes_toward_steady_deflection(s, v):
    """Wherever the bristle is, its rate points toward the steady deflection Fvr/sigma0 sign(v)
    (eq. 3: ds/dt = v - sigma0 |v| s / Fvr), so |Fy| stays bounded. At v = 0 the bristle is frozen."""
    sigma0, fvr = 4.05e6, 2.0e4
    steady = math.copysign(fvr / sigma0, v) if v != 0 else 0.0
    rate = lugre_bristle_rate(s, v, fvr, sigma0)
    assert rate * (s - steady) <= 1e-12 * max(1.0, abs(v))
    if v == 0:
        assert rate == 0.0
    else:
        assert_allclose(rate, sigma0 * abs(v) / fvr * (steady - s), rtol=1e-9, atol=1e-15)


def test_vertical_force_eq5_and_sign_convention():
    p0, kr, cr = 80e3, 25e6, 15e3
    assert vertical_contact_force(0.0, 0.0, 0.0, 0.0, p0, kr, cr) == p0
    # wheel pressed down (zw > 0, down positive) raises the force by kR zw
    assert_allclose(vertical_contact_force(1e-5, 0.0, 0.0, 0.0, p0, kr, cr), p0 + kr * 1e-5)
    # a worn spot r < 0 has excitation z0 = -r > 0 and lowers the force
    worn_radius = -1e-5
    assert vertical_contact_force(0.0, 0.0, -worn_radius, 0.0, p0, kr, cr) < p0


def test_wear_depth_regimes_eq17():
    rho = 7800.0
    low, high = 1e6, 5e6
    assert_allclose(wear_depth_per_passage(low, 3e-9, 2e-8, 4e6, rho), 3e-9 * low / rho)
    assert_allclose(wear_depth_per_passage(high, 3e-9, 2e-8, 4e6, rho), 2e-8 * high / rho)


@given(st.floats(-1e5, 1e5), st.floats(-5, 5), st.floats(1, 120))
def test_wear_depth_never_negative_and_zero_without_force(fy, vry, speed):
    for form in (WEAR_LAW_ENERGY, WEAR_LAW_PAPER):
        ww = wear_work_density(fy, vry, speed, 0.02, form)
        assert wear_depth_per_passage(ww, 3e-9, 2e-8, 4e6, 7800.0) >= 0.0
        assert wear_work_density(0.0, vry, speed, 0.02, form) == 0.0


def test_wear_work_forms():
    fy, vry, v, bw = 2e4, 0.4, 80.0, 0.02
    assert_allclose(wear_work_density(fy, vry, v, bw, WEAR_LAW_PAPER), fy / bw)  # eq. 19 as printed
    assert_allclose(wear_work_density(fy, vry, v, bw, WEAR_LAW_ENERGY), fy * vry / (bw * v))

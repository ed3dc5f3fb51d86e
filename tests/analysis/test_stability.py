"""Linear stability, Hopf band and fixed frequency against the paper's reported results.

Reference values: Dong & Cao (2024), Section 4: Hopf band 0.6 < beta < 2.1 at P0 = 80 kN
(Figures 3a, 4a) and a fixed frequency f2 = 586.2 Hz independent of speed (Figure 4b).
"""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose

from wheelmaint.analysis.frequency import fixed_frequency
from wheelmaint.analysis.stability import (
    LATERAL_BLOCK,
    LONGITUDINAL_BLOCK,
    VERTICAL_BLOCK,
    hopf_band,
    jacobian,
    lateral_characteristic_coefficients,
    routh_hurwitz,
    stability_at,
)
from wheelmaint.analysis.timedomain import limit_cycle
from wheelmaint.parameters import KN, MN

PAPER_F2_HZ = 586.2
PAPER_LOWER_BETA, PAPER_UPPER_BETA = 0.6, 2.1
SAMPLE_SPEEDS_KMH = (60.0, 100.0, 150.0, 250.0, 300.0, 350.0, 400.0, 500.0)


@pytest.fixture(scope="module")
def band(crh3):
    return hopf_band(crh3)


def test_band_edges_match_the_paper(band):
    assert band.lower_beta == pytest.approx(PAPER_LOWER_BETA, abs=0.02)
    assert band.upper_beta == pytest.approx(PAPER_UPPER_BETA, abs=0.02)


def test_band_edges_are_where_the_growth_rate_crosses_zero(crh3, band):
    for edge in (band.lower_ms, band.upper_ms):
        assert abs(stability_at(crh3, edge).growth_rate) < 1e-6


@pytest.mark.parametrize("speed_kmh", SAMPLE_SPEEDS_KMH)
def test_routh_hurwitz_agrees_with_eigenvalues(crh3, speed_kmh):
    result = stability_at(crh3, speed_kmh / 3.6)
    assert result.stable_by_routh_hurwitz == result.stable_by_eigenvalues


@pytest.mark.parametrize("speed_kmh", SAMPLE_SPEEDS_KMH)
def test_lateral_cubic_is_the_characteristic_polynomial_of_its_block(crh3, speed_kmh):
    J = jacobian(crh3, speed_kmh / 3.6)
    expected = np.poly(J[LATERAL_BLOCK, LATERAL_BLOCK])[1:]
    assert_allclose(lateral_characteristic_coefficients(crh3, speed_kmh / 3.6), expected, rtol=1e-9)


def test_jacobian_is_block_triangular_and_only_the_lateral_block_can_be_unstable(crh3):
    J = jacobian(crh3, 300 / 3.6)
    assert np.all(J[VERTICAL_BLOCK, 6:] == 0.0)  # vertical does not see longitudinal or lateral states
    assert np.all(J[LONGITUDINAL_BLOCK, 8:] == 0.0)
    assert np.all(J[LATERAL_BLOCK, 6:8] == 0.0)
    for block in (VERTICAL_BLOCK, LONGITUDINAL_BLOCK):
        assert np.linalg.eigvals(J[block, block]).real.max() < 0
    union = np.concatenate([np.linalg.eigvals(J[b, b]) for b in (VERTICAL_BLOCK, LONGITUDINAL_BLOCK, LATERAL_BLOCK)])
    assert_allclose(np.sort_complex(union), np.sort_complex(np.linalg.eigvals(J)), rtol=1e-8)


def test_routh_hurwitz_on_known_polynomials():
    assert routh_hurwitz((6.0, 11.0, 6.0))[0]  # (l+1)(l+2)(l+3)
    assert not routh_hurwitz((-1.0, 4.0, -4.0))[0]  # (l-1)(l^2+4)... roots with Re >= 0
    assert not routh_hurwitz((1.0, 1.0, 1.0))[0]  # a1 a2 = a3: a pair on the imaginary axis


def test_fixed_frequency_by_eigenvalues_matches_the_paper(crh3, band):
    assert stability_at(crh3, band.peak_speed_ms).frequency_hz == pytest.approx(PAPER_F2_HZ, abs=1.0)


def test_fixed_frequency_is_speed_independent_across_the_band(crh3, band):
    speeds = np.linspace(band.lower_ms, band.upper_ms, 12)[1:-1]
    frequencies = np.array([stability_at(crh3, v).frequency_hz for v in speeds])
    assert np.ptp(frequencies) < 1.0  # within +-0.5 Hz
    assert_allclose(frequencies, PAPER_F2_HZ, atol=1.0)


@pytest.mark.slow
def test_fixed_frequency_by_simulation_matches_eigenvalues(crh3):
    simulated = [fixed_frequency(crh3, v / 3.6).simulated_hz for v in (150.0, 250.0, 350.0)]
    assert_allclose(simulated, PAPER_F2_HZ, atol=1.0)
    assert np.ptp(simulated) < 1.0


def test_fixed_frequency_rises_with_lateral_stiffness(crh3):
    frequencies = [stability_at(crh3.replace(ky=crh3.ky * f), 250 / 3.6).frequency_hz for f in (0.8, 1.0, 1.2)]
    assert frequencies[0] < frequencies[1] < frequencies[2]
    # and it is essentially the lateral wheelset mode, sqrt(ky/mw)/(2 pi)
    assert_allclose(frequencies[1], np.sqrt(crh3.ky / crh3.mw) / (2 * np.pi), rtol=2e-3)


@pytest.mark.parametrize(
    "attr, values",
    [
        ("k1", [7 * KN, 70 * KN, 700 * KN, 7000 * KN]),  # Section 4.2.3
        ("c1", [5 * KN, 20 * KN, 50 * KN]),
        ("kr", [0.2 * MN, 2 * MN, 20 * MN, 200 * MN]),  # Section 4.2.4
        ("cr", [5 * KN, 20 * KN, 40 * KN]),
    ],
)
def test_suspension_and_rail_hardly_change_the_fixed_frequency(crh3, attr, values):
    frequencies = [stability_at(crh3.replace(**{attr: v}), 1.6 * 50.0).frequency_hz for v in values]
    assert np.ptp(frequencies) / np.mean(frequencies) < 0.005


@pytest.mark.parametrize(
    "speed_kmh, expected",
    [
        pytest.param(90.0, False, marks=pytest.mark.slow),  # the slowest settling: over 10 s of CPU
        (150.0, True),
        (300.0, True),
        (420.0, False),
    ],
)
def test_time_domain_verdict_agrees_with_linear_stability(crh3, speed_kmh, expected):
    cycle = limit_cycle(crh3, speed_kmh / 3.6, kick_fraction=0.05)
    assert cycle.self_excited is expected
    assert (stability_at(crh3, speed_kmh / 3.6).growth_rate > 0) is expected


@pytest.mark.slow
def test_onset_is_supercritical(crh3, band):
    """Amplitude^2 grows linearly with distance past the lower edge (supercritical Hopf)."""
    offsets_kmh = np.array([2.0, 4.0, 6.0])
    amplitudes = np.array(
        [
            limit_cycle(crh3, band.lower_ms + d / 3.6, duration_s=12.0, max_duration_s=12.0).amplitude_m
            for d in offsets_kmh
        ]
    )
    slope, intercept = np.polyfit(offsets_kmh, amplitudes**2, 1)
    residual = amplitudes**2 - (slope * offsets_kmh + intercept)
    assert slope > 0
    assert np.max(np.abs(residual)) < 0.03 * amplitudes[-1] ** 2
    assert abs(intercept / slope) < 0.5  # the line extrapolates to zero amplitude at the edge (within 0.5 km/h)


def test_the_speeds_in_km_h_and_beta_are_read_from_the_speeds_in_m_s(crh3, band):
    """HopfBand's and AtSpeed's derived speeds (units.SpeedIn): km/h is m/s x 3.6, beta is v / 50 m/s
    (Section 4.1), to rounding; read-only, and documented on the class."""
    import dataclasses

    from wheelmaint.analysis.stability import HopfBand

    assert_allclose([band.lower_kmh, band.upper_kmh], [3.6 * band.lower_ms, 3.6 * band.upper_ms], rtol=1e-14)
    assert_allclose([band.lower_beta, band.upper_beta], [band.lower_ms / 50.0, band.upper_ms / 50.0], rtol=1e-14)
    result = stability_at(crh3, 75.0)
    assert_allclose((result.speed_kmh, result.beta), (270.0, 1.5), rtol=1e-14)
    with pytest.raises(AttributeError):
        band.lower_kmh = 1.0
    assert "km/h" in (HopfBand.lower_kmh.__doc__ or "")
    assert "lower_kmh" not in {f.name for f in dataclasses.fields(HopfBand)}

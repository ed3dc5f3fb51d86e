"""The wheel's circumferential profile: radius deviation r(theta) on a periodic grid.

r > 0 is more material (larger radius). Values between grid points come from periodic
Catmull-Rom (cubic Hermite) interpolation, which is C1, so the contact excitation and its rate
(eq. 5) are continuous.
"""

from __future__ import annotations

import math

import numpy as np

from .._jit import njit
from .defaults import DEFAULT_PROFILE_POINTS

__all__ = [
    "DEFAULT_PROFILE_POINTS",
    "polygon_profile",
    "turn_fraction",
    "profile_value_and_slope",
    "profile_spectrum",
    "order_spectrum",
]


def polygon_profile(
    order: int, amplitude_m: float, phase_rad: float = 0.0, n_points: int = DEFAULT_PROFILE_POINTS
) -> np.ndarray:
    """Radius deviation of a pure polygon, r(theta) = A sin(n theta + phase). [m]

    This is the initial polygon of eq. (5), z0 = A0 sin(n0 omega t + phi0), written as radius:
    with z0 = -r, the polygon's phase is shifted by pi, which only relabels phi0.
    """
    theta = 2.0 * math.pi * np.arange(n_points) / n_points
    if order <= 0 or amplitude_m == 0.0:
        return np.zeros(n_points)
    return amplitude_m * np.sin(order * theta + phase_rad)


@njit(inline="always")
def turn_fraction(turns: float) -> float:
    """The value of ``turns % 1.0``, bit for bit, without the float modulo [-]: the one home of this trick for
    the profile interpolation and the kernels' wear deposit (1.0 only by rounding, for a tiny negative turns)."""
    return turns - math.floor(turns)


@njit
def profile_value_and_slope(profile: np.ndarray, theta: float) -> tuple[float, float]:
    """r(theta) [m] and dr/dtheta [m/rad] by periodic Catmull-Rom interpolation."""
    n = profile.shape[0]
    # (theta / 2 pi) % 1.0 and the neighbours' indices modulo n, written without the float and integer
    # modulo (bit for bit the same values: x - floor(x) is exact; 0 <= j < n): ~5 ns of the ~17 ns a
    # call took, 12 calls per DOP853 step (issue 26, round 7)
    u = turn_fraction(theta / (2.0 * math.pi)) * n
    j = int(u)
    if j >= n:
        j = n - 1
    t = u - j
    p0 = profile[j - 1 if j > 0 else n - 1]
    p1 = profile[j]
    p2 = profile[j + 1 if j + 1 < n else j + 1 - n]
    p3 = profile[j + 2 if j + 2 < n else j + 2 - n]
    t2 = t * t
    t3 = t2 * t
    value = 0.5 * (
        2.0 * p1 + (-p0 + p2) * t + (2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3) * t2 + (-p0 + 3.0 * p1 - 3.0 * p2 + p3) * t3
    )
    dvalue_dt = 0.5 * (
        (-p0 + p2) + 2.0 * (2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3) * t + 3.0 * (-p0 + 3.0 * p1 - 3.0 * p2 + p3) * t2
    )
    return value, dvalue_dt * n / (2.0 * math.pi)


def profile_spectrum(profile: np.ndarray, max_order: int = 100) -> np.ndarray:
    """Complex peak-amplitude Fourier coefficients of orders 0..max_order of a profile. [m]

    r(theta) = c_0 + sum_m |c_m| cos(m theta + arg c_m), so |c_m| is the amplitude of order m, the
    way wheel roundness is reported (per harmonic order). The one home of the profile spectrum.
    """
    c = np.fft.rfft(profile) / profile.size
    c[1:] *= 2.0
    out = np.zeros(max_order + 1, dtype=complex)
    out[: min(c.size, max_order + 1)] = c[: max_order + 1]
    return out


def order_spectrum(profile: np.ndarray, max_order: int = 100) -> np.ndarray:
    """Amplitude of each harmonic order 1..max_order of a profile (peak amplitude). [m]"""
    return np.abs(profile_spectrum(profile, max_order)[1:])

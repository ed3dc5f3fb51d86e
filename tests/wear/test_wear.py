"""Wear evolution (Sections 3 and 5): integer division, speed stages, invariants, calibration."""

from __future__ import annotations

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

from wheelmaint.analysis.frequency import fixed_frequency
from wheelmaint.laws.wear import WEAR_LAW_PAPER, wear_depth_per_passage, wear_work_density
from wheelmaint.model.equations import contact_state
from wheelmaint.model.kernel import integrate
from wheelmaint.model.profile import polygon_profile
from wheelmaint.model.state import RunConditions, pack_parameters
from wheelmaint.wear.evolution import (
    Stage,
    WearSettings,
    _steps_per_revolution,
    profile_spectrum,
    run_wear,
    service_wear_per_revolution_m,
    spin_up,
)

REVOLUTIONS = 200


def speed_for_order(vehicle, order: float, near_kmh: float) -> float:
    """Speed [m/s] at which n = f2/f1 equals ``order``, with f2 of the simulated limit cycle there."""
    speed = near_kmh / 3.6
    for _ in range(2):
        f2 = fixed_frequency(vehicle, speed, duration_s=3.0).simulated_hz
        speed = f2 * math.pi * vehicle.diameter * math.cos(vehicle.psi) / order
    return speed


@pytest.fixture(scope="module")
def integer_speeds(crh3):
    return {n: speed_for_order(crh3, n, 300.0 * 20.0 / n) for n in (18.0, 19.5, 20.0, 22.0, 22.5)}


def test_integer_speed_accumulates_and_half_integer_does_not(crh3, integer_speeds):
    at_integer = run_wear(crh3, [Stage(integer_speeds[20.0], REVOLUTIONS)])
    at_half = run_wear(crh3, [Stage(integer_speeds[19.5], REVOLUTIONS)])
    grown = at_integer.amplitudes_m[-1, 20]
    assert grown > 10 * max(at_half.amplitudes_m[-1, 19], at_half.amplitudes_m[-1, 20])
    # the grown order is the leading one apart from the initial 3rd-order polygon (and its 2n overtone)
    others = np.delete(at_integer.amplitudes_m[-1, 4:40], 20 - 4)
    assert grown > others.max()


def test_speed_stages_follow_integer_division(crh3, integer_speeds):
    """Figure 10: an 18th order formed first; then n = 22 grows a 22nd order and n = 22.5 grows none.

    (18 and 22 are chosen apart from 18 +- 3, the side bands of the initial 3rd-order polygon.)
    """
    first = Stage(integer_speeds[18.0], REVOLUTIONS)
    to_integer = run_wear(crh3, [first, Stage(integer_speeds[22.0], REVOLUTIONS)])
    to_half = run_wear(crh3, [first, Stage(integer_speeds[22.5], REVOLUTIONS)])
    assert to_integer.amplitudes_m[REVOLUTIONS, 18] > 10 * to_integer.amplitudes_m[REVOLUTIONS, 22]
    # at n = 22 (a lower speed) the 22nd order grows; at n = 22.5 neither neighbour does
    assert to_integer.amplitudes_m[-1, 22] > 10 * to_integer.amplitudes_m[REVOLUTIONS, 22]
    new_half = max(to_half.amplitudes_m[-1, 22], to_half.amplitudes_m[-1, 23])
    assert to_integer.amplitudes_m[-1, 22] > 10 * new_half


def test_no_polygon_growth_without_self_excited_vibration(crh3):
    """Below the Hopf band the creep force is steady: wear is uniform except where the polygon modulates Fz."""
    result = run_wear(crh3.replace(a0=0.0, ew=0.0), [Stage(80 / 3.6, 100)])
    assert result.total_removed_m > 0
    # uniform to 1e-4 of the worn depth (the remnant is the decaying start-up kick);
    # at an integer speed inside the band the grown order reaches ~3 % of it
    assert result.amplitudes_m[-1, 1:].max() < 1e-4 * result.total_removed_m


def test_wear_is_never_negative_and_mean_wear_grows(crh3, integer_speeds):
    result = run_wear(crh3, [Stage(integer_speeds[20.0], 50)])
    assert np.all(np.diff(result.mean_wear_m) > 0)


def test_booked_wear_equals_the_integrated_depth_per_passage(crh3):
    """The cloud-in-cell deposit conserves material: sum over the grid = integral of eq. (19) over a revolution."""
    speed = 300 / 3.6
    settings = WearSettings(method="rk4", time_step_s=2e-5)  # the RK4 booking is the one checked here
    x0 = spin_up(crh3, speed, np.zeros(720), WearSettings(method="rk4", time_step_s=2e-5))
    p = pack_parameters(crh3, RunConditions(speed, wear_scale=1.0))
    n, dt = _steps_per_revolution(crh3, speed, settings.time_step_s)
    booked = np.zeros(720)
    traj, *_ = integrate(x0, 0.0, dt, n, p, np.zeros(720), 1, booked)
    depth = []
    for k in range(n):
        fz, fx, fy, vrx, vry, sdot = contact_state(k * dt, traj[k], p, np.zeros(720))
        ww = wear_work_density(fy, vry, speed, crh3.bw, WEAR_LAW_PAPER)
        depth.append(wear_depth_per_passage(ww, crh3.kw_mild, crh3.kw_severe, crh3.ww_threshold, crh3.rho))
    # each step sweeps omega dt / (2 pi) of the circumference
    assert_allclose(booked.sum() / 720, np.mean(depth), rtol=1e-12)


def test_pure_polygon_profile_has_a_single_order_line():
    c = np.abs(profile_spectrum(polygon_profile(17, 3e-6, 1.0)))
    assert_allclose(c[17], 3e-6, rtol=1e-12)
    assert np.delete(c, 17).max() < 1e-18


def test_wear_coefficient_is_calibrated_to_the_natural_wear_rate(crh3):
    rate = 0.05  # mm of radius per 10,000 km
    result = run_wear(
        crh3, [Stage(300 / 3.6, 20)], settings=WearSettings(acceleration=1.0, wear_rate_mm_per_10k_km=rate)
    )
    per_revolution = result.total_removed_m / result.revolutions
    assert_allclose(per_revolution, service_wear_per_revolution_m(rate, crh3.diameter), rtol=0.02)


def test_mean_wear_scales_with_the_acceleration_factor(crh3):
    runs = [run_wear(crh3, [Stage(300 / 3.6, 20)], settings=WearSettings(acceleration=a)) for a in (1e3, 4e3)]
    assert_allclose(runs[1].total_removed_m / runs[0].total_removed_m, 4.0, rtol=0.02)


def test_bad_wear_inputs_are_input_errors(crh3):
    from wheelmaint.errors import InputError

    with pytest.raises(InputError):
        run_wear(crh3, [Stage(-1.0, 10)])
    with pytest.raises(InputError):
        run_wear(crh3, [Stage(80.0, 0)])
    with pytest.raises(InputError):
        run_wear(crh3, [Stage(80.0, 10)], settings=WearSettings(acceleration=0.0))


def test_a_wear_result_as_a_table_holds_its_spectra_and_stages(crh3):
    result = run_wear(crh3, [Stage(300 / 3.6, 3), Stage(250 / 3.6, 2)], settings=WearSettings(acceleration=2e4))
    frame = result.to_frame()
    assert len(frame) == (result.revolutions + 1) * 100
    assert list(frame.columns) == [
        "revolution", "stage", "speed_kmh", "mean_wear_um", "order", "amplitude_um", "phase_rad"
    ]  # fmt: skip
    at = frame.set_index(["revolution", "order"])
    n0 = int(crh3.n0)
    for k in range(result.revolutions + 1):
        assert at.loc[(k, n0), "amplitude_um"] == pytest.approx(abs(result.spectra[k, n0]) * 1e6, rel=1e-14)
        assert at.loc[(k, n0), "phase_rad"] == pytest.approx(np.angle(result.spectra[k, n0]), rel=1e-14)
        assert at.loc[(k, 1), "mean_wear_um"] == result.mean_wear_m[k] * 1e6
    assert list(frame.groupby("revolution")["stage"].first()) == [0, 0, 0, 0, 1, 1]
    assert_allclose(frame.groupby("stage")["speed_kmh"].first(), [300.0, 250.0])

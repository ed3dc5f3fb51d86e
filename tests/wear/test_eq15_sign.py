"""Eq. 15's sign: wear removes radius. With the paper's printed sign the growth of an order flips, so its
window moves to the other side of its integer (docs/model.md, "Eq. 15 in a consistent sign")."""

from __future__ import annotations

import math

import numpy as np
import pytest

from wheelmaint.analysis.stability import stability_at
from wheelmaint.laws.contact import vertical_contact_force
from wheelmaint.model.kinematics import diameter_for_order
from wheelmaint.model.profile import polygon_profile
from wheelmaint.parameters import load_vehicle
from wheelmaint.units import kmh_to_ms
from wheelmaint.wear import evolution
from wheelmaint.wear.evolution import Stage, run_wear, spin_up
from wheelmaint.wear.growth import GrowthSettings

ORDER = 19
SPEED_MS = kmh_to_ms(300.0)


def test_a_radius_bump_raises_the_contact_force():
    # eq. 5 with z0 = -r: more radius at the contact presses the wheel into the rail
    kr, cr, p0 = 25e6, 15e3, 80e3
    bump = 10e-6
    assert vertical_contact_force(0.0, 0.0, -bump, 0.0, p0, kr, cr) == pytest.approx(p0 + kr * bump)
    assert vertical_contact_force(0.0, 0.0, +bump, 0.0, p0, kr, cr) < p0


def _growth(delta: float, printed: bool, monkeypatch) -> float:
    """The seeded +-a growth of order 19 at family-1 detuning ``delta`` [e-folds per mm of radial wear].

    ``printed``: eq. 15 with the paper's sign, the booked depth added to the radius. The wear run passes
    ``profile - booked`` to its low-pass filter once per revolution; the emulation keeps the profile of the
    revolution before and hands the filter ``profile + booked`` instead (the product has no such switch).
    """
    vehicle = load_vehicle("crh3")
    f2 = stability_at(vehicle.replace(diameter=0.86), SPEED_MS).frequency_hz
    diameter = float(diameter_for_order(vehicle, SPEED_MS, ORDER + delta, f2))
    wheel = vehicle.replace(diameter=diameter, a0=0.0)
    settings = GrowthSettings(min_revolutions=60)  # 6 beats at |delta| = 0.1
    revolutions = settings.revolutions_for(delta)
    wear = settings.wear_settings(revolutions, diameter, hold_longitudinal=True)
    x0 = spin_up(wheel, SPEED_MS, np.zeros(wear.profile_points), wear)
    runs = []
    for sign in (1.0, -1.0):
        seed = polygon_profile(ORDER, sign * 1e-6)
        if printed:
            state = {"profile": seed - seed.mean()}
            low_pass = evolution._low_pass

            def flipped(worn, max_order, state=state, low_pass=low_pass):
                booked = state["profile"] - worn
                out = low_pass(state["profile"] + booked, max_order)
                state["profile"] = out[0]
                return out

            monkeypatch.setattr(evolution, "_low_pass", flipped)
        runs.append(
            run_wear(wheel, [Stage(SPEED_MS, revolutions)], initial_profile=seed, settings=wear, start_state=x0)
        )
        monkeypatch.undo()
    odd = 0.5 * (runs[0].spectra[:, ORDER] - runs[1].spectra[:, ORDER])
    worn_mm = 0.5 * (runs[0].total_removed_m + runs[1].total_removed_m) * 1e3  # uniform wear: the same either way
    return math.log(abs(odd[-1]) / abs(odd[0])) / worn_mm


def test_printed_sign_mirrors_the_window_to_the_other_side_of_the_integer(monkeypatch):
    # consistent sign: order 19 grows just above n = 19 (its window) and is worn away just below it
    above, below = _growth(+0.1, False, monkeypatch), _growth(-0.1, False, monkeypatch)
    assert above > 0.5 and below < -0.5
    # printed sign: the wear adds what it should remove, so the linear growth changes sign (to within
    # 10 %: the seeds' second-order effect on the limit cycle does not flip) and the window is below n = 19
    above_p, below_p = _growth(+0.1, True, monkeypatch), _growth(-0.1, True, monkeypatch)
    assert above_p == pytest.approx(-above, rel=0.1)
    assert below_p == pytest.approx(-below, rel=0.1)
    assert below_p > 0.5 and above_p < -0.5

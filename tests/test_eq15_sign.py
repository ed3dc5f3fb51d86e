"""Eq. 15's sign: wear removes radius. With the paper's printed sign the growth of an order flips, so its
window moves to the other side of its integer (docs/model.md, "Eq. 15 in a consistent sign")."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from wheelmaint.analysis.stability import stability_at
from wheelmaint.laws.contact import vertical_contact_force
from wheelmaint.model.kinematics import diameter_for_order
from wheelmaint.model.profile import polygon_profile
from wheelmaint.parameters import load_vehicle
from wheelmaint.units import kmh_to_ms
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


def _growth(delta: float, printed: bool) -> float:
    """The seeded +-a growth of order 19 at family-1 detuning ``delta`` [e-folds per mm of radial wear]."""
    vehicle = load_vehicle("crh3")
    f2 = stability_at(vehicle.replace(diameter=0.86), SPEED_MS).frequency_hz
    diameter = float(diameter_for_order(vehicle, SPEED_MS, ORDER + delta, f2))
    wheel = vehicle.replace(diameter=diameter, a0=0.0)
    settings = GrowthSettings(min_revolutions=60)  # 6 beats at |delta| = 0.1
    revolutions = settings.revolutions_for(delta)
    wear = dataclasses.replace(settings.wear_settings(revolutions, diameter), printed_eq15_sign=printed)
    x0 = spin_up(wheel, SPEED_MS, np.zeros(wear.profile_points), wear)
    runs = [
        run_wear(
            wheel,
            [Stage(SPEED_MS, revolutions)],
            initial_profile=polygon_profile(ORDER, s * 1e-6),
            settings=wear,
            start_state=x0,
        )
        for s in (1.0, -1.0)
    ]
    odd = 0.5 * (runs[0].spectra[:, ORDER] - runs[1].spectra[:, ORDER])
    worn_mm = 0.5 * (runs[0].total_removed_m + runs[1].total_removed_m) * 1e3
    return math.log(abs(odd[-1]) / abs(odd[0])) / worn_mm


def test_printed_sign_mirrors_the_window_to_the_other_side_of_the_integer():
    # consistent sign: order 19 grows just above n = 19 (its window) and is worn away just below it
    above, below = _growth(+0.1, printed=False), _growth(-0.1, printed=False)
    assert above > 0.5 and below < -0.5
    # printed sign: the wear adds what it should remove, so the linear growth changes sign (to within
    # 10 %: the seeds' second-order effect on the limit cycle does not flip) and the window is below n = 19
    above_p, below_p = _growth(+0.1, printed=True), _growth(-0.1, printed=True)
    assert above_p == pytest.approx(-above, rel=0.1)
    assert below_p == pytest.approx(-below, rel=0.1)
    assert below_p > 0.5 and above_p < -0.5

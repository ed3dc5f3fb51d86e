"""Calibration of the parameters the paper does not give, to the results it reports.

The paper gives no lateral stiffness ky or damping cy that reproduce its own results: with a
lateral modal mass equal to the wheelset mass (1627 kg, Table 1) its ky sweep (2250-6570 MN/m)
gives lateral frequencies of 190-320 Hz, not the reported f2 = 586.2 Hz; a modal mass of
166-484 kg puts 586.2 Hz inside the sweep (docs/decisions.md). wheelmaint calibrates under
the vehicle's ``lateral_modal_mass_kg``, reproducibly:

- ``lateral_stiffness_MN_per_m`` (ky) to the fixed frequency f2: the lateral eigenvalue pair's
  frequency at the fastest-growing speed of the Hopf band;
- ``lateral_damping_kNs_per_m`` (cy) and ``yaw_angle_deg`` (psi) to the Hopf band edges
  beta1, beta2. In the linearised lateral block the speed enters only through the creepage
  velocity vry0 = v tan(psi) (Stribeck curve vs v/vs, and the bristle rate sigma0 |vry0| / Fz):
  the band's *position* is set by tan(psi)/vs and its *width* by cy/sigma1. vs and psi are
  nearly interchangeable; wheelmaint keeps Section 4's vs = 0.2 m/s (a material property of
  the friction pair) and moves psi, the paper's lumped "effective relative yaw angle".

The shipped ``configs/crh3.yaml`` is exactly what :func:`calibrate` writes for the default targets.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import fsolve

from ..errors import InputError, ModelError
from ..parameters import DEG, KN, MN, VehicleParameters
from .stability import hopf_band, stability_at

__all__ = ["CalibrationTargets", "CalibrationResult", "calibrate", "CALIBRATED_KEYS", "PAPER_KY_RANGE", "ky_range_note"]

CALIBRATED_KEYS = ("lateral_stiffness_MN_per_m", "lateral_damping_kNs_per_m", "yaw_angle_deg")
#: Significant digits written for calibrated values (rounding changes f2 by < 1e-4 Hz).
CALIBRATED_DIGITS = 7


@dataclass(frozen=True)
class CalibrationTargets:
    """What the calibration aims at: f2 [Hz] and the band edges in beta at the vehicle's P0."""

    fixed_frequency_hz: float = 586.2
    lower_beta: float = 0.6
    upper_beta: float = 2.1

    def check(self) -> None:
        if not (self.fixed_frequency_hz > 0 and math.isfinite(self.fixed_frequency_hz)):
            raise InputError(f"target fixed frequency must be > 0 Hz, got {self.fixed_frequency_hz}")
        if not (0 < self.lower_beta < self.upper_beta):
            raise InputError(
                f"target band edges must satisfy 0 < lower < upper, got {self.lower_beta}, {self.upper_beta}"
            )


@dataclass(frozen=True)
class CalibrationResult:
    vehicle: VehicleParameters
    targets: CalibrationTargets
    achieved_frequency_hz: float
    achieved_lower_beta: float
    achieved_upper_beta: float
    iterations: int


#: The lateral stiffness range the paper sweeps (Section 4.2.2). [N/m]
PAPER_KY_RANGE = (2250.0 * MN, 6570.0 * MN)


def ky_range_note(vehicle: VehicleParameters) -> str:
    """What the paper's ky sweep gives under ``vehicle``'s lateral modal mass, for the ky note.

    Parameters
    ----------
    vehicle : VehicleParameters
        Its ``my`` (lateral modal mass) sets the undamped frequencies sqrt(ky / my) / 2 pi.

    Returns
    -------
    str
        E.g. "the paper's ky range 2250-6570 MN/m gives only 190-320 Hz with my = 1627 kg".
    """
    lo, hi = (math.sqrt(k / vehicle.my) / (2.0 * math.pi) for k in PAPER_KY_RANGE)
    inside = PAPER_KY_RANGE[0] <= vehicle.ky <= PAPER_KY_RANGE[1]
    verdict = "inside it" if inside else "outside it"
    return (
        f"the paper's ky range {PAPER_KY_RANGE[0] / MN:.0f}-{PAPER_KY_RANGE[1] / MN:.0f} MN/m gives "
        f"{lo:.0f}-{hi:.0f} Hz with lateral_modal_mass_kg = {vehicle.my:g}; this ky is {verdict}"
    )


def _round(value: float, digits: int = CALIBRATED_DIGITS) -> float:
    return float(f"{value:.{digits}g}")


def _band_edges(vehicle: VehicleParameters) -> tuple[float, float]:
    band = hopf_band(vehicle, search_from_kmh=5.0, search_to_kmh=3000.0)
    if band is None:
        return (float("nan"), float("nan"))
    return band.lower_beta, band.upper_beta


def _solve_band(vehicle: VehicleParameters, targets: CalibrationTargets) -> VehicleParameters:
    def residual(u: np.ndarray) -> np.ndarray:
        cy, psi = math.exp(u[0]), u[1] * DEG
        if not (0 < psi < 5 * DEG):
            return np.array([1e3, 1e3])
        try:
            lo, hi = _band_edges(vehicle.replace(cy=cy, psi=psi))
        except ModelError:
            return np.array([1e3, 1e3])
        if not math.isfinite(lo):
            return np.array([1e2, -1e2])
        return np.array([math.log(lo / targets.lower_beta), math.log(hi / targets.upper_beta)])

    u0 = np.array([math.log(max(vehicle.cy, 1.0)), vehicle.psi / DEG])
    solution, info, status, message = fsolve(residual, u0, full_output=True, xtol=1e-12)
    if status != 1 or np.max(np.abs(info["fvec"])) > 1e-6:
        raise ModelError(f"calibration of the Hopf band did not converge: {message.strip()}")
    return vehicle.replace(cy=_round(math.exp(solution[0]) / KN) * KN, psi=_round(solution[1]) * DEG)


def _peak_frequency(vehicle: VehicleParameters) -> float:
    band = hopf_band(vehicle, search_from_kmh=5.0, search_to_kmh=3000.0)
    if band is None:
        raise ModelError("the calibrated vehicle has no unstable band; cannot read the fixed frequency")
    return float(stability_at(vehicle, band.peak_speed_ms).frequency_hz)


def calibrate(
    vehicle: VehicleParameters, targets: CalibrationTargets = CalibrationTargets(), *, max_iterations: int = 20
) -> CalibrationResult:
    """Calibrate ky, cy and psi of ``vehicle`` to ``targets`` (see the module docstring).

    ky and (cy, psi) interact only weakly, so they are solved in turn until ky stops changing.
    Values are rounded to 7 significant digits so that the result is reproducible as text.
    """
    targets.check()
    current = vehicle
    for iteration in range(1, max_iterations + 1):
        current = _solve_band(current, targets)
        frequency = _peak_frequency(current)
        ky = _round(current.ky * (targets.fixed_frequency_hz / frequency) ** 2 / MN) * MN
        if ky == current.ky:
            iterations = iteration
            break
        current = current.replace(ky=ky)
    else:
        raise ModelError("calibration did not settle within the iteration limit")
    lower, upper = _band_edges(current)
    frequency = _peak_frequency(current)
    provenance = dict(current.provenance)
    provenance["lateral_stiffness_MN_per_m"] = {
        "source": "calibrated",
        "note": f"to f2 = {targets.fixed_frequency_hz:g} Hz (lateral eigenvalue pair at the band's peak growth); "
        + ky_range_note(current),
    }
    provenance["lateral_damping_kNs_per_m"] = {
        "source": "calibrated",
        "note": f"with yaw_angle_deg, to the Hopf band edges beta = {targets.lower_beta:g} and {targets.upper_beta:g} "
        f"at P0 = {current.p0 / KN:g} kN; sets the band width through cy/sigma1",
    }
    provenance["yaw_angle_deg"] = {
        "source": "calibrated",
        "note": "with lateral_damping_kNs_per_m, to the band edges; sets the band position through tan(psi)/vs "
        "(Section 4 gives 0.3 deg; vs kept at 0.2 m/s)",
    }
    header = dict(current.header)
    header["calibration"] = {
        "produced_by": (
            f"wheelmaint calibrate --fixed-frequency-hz {targets.fixed_frequency_hz:g} "
            f"--lower-beta {targets.lower_beta:g} --upper-beta {targets.upper_beta:g}"
            + ("" if current.my == current.mw else f" --set lateral_modal_mass_kg={current.my:g}")
        ),
        "targets": {
            "fixed_frequency_hz": float(targets.fixed_frequency_hz),
            "lower_beta": float(targets.lower_beta),
            "upper_beta": float(targets.upper_beta),
        },
        "achieved": {
            "fixed_frequency_hz": round(float(frequency), 4),
            "lower_beta": round(float(lower), 5),
            "upper_beta": round(float(upper), 5),
        },
    }
    current = dataclasses.replace(current, provenance=provenance, header=header)
    return CalibrationResult(current, targets, frequency, lower, upper, iterations)

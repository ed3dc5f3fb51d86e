"""The vehicle parameter schema: every key of a vehicle file with its SI attribute, unit scale, bounds,
what it describes and what it affects, and the sources a value may cite.

:data:`PARAMETER_SPECS` is the one table; :mod:`wheelmaint.parameters` validates a vehicle file against
it and holds the values (:class:`~wheelmaint.parameters.VehicleParameters`).

Reference: Dong, Y.; Cao, S. Lubricants 2024, 12, 313, doi:10.3390/lubricants12090313.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

__all__ = [
    "MN",
    "KN",
    "DEG",
    "ParamSpec",
    "PARAMETER_SPECS",
    "SPEC_BY_KEY",
    "SPEC_BY_ATTR",
    "LATERAL_MODAL_MASS_KEY",
    "SERVICE_KEYS",
    "VALID_SOURCES",
]

MN = 1e6
KN = 1e3
DEG = math.pi / 180.0


@dataclass(frozen=True)
class ParamSpec:
    """One entry of the parameter schema.

    ``key`` is the YAML key (unit in the name); ``attr`` the SI attribute of
    :class:`VehicleParameters`; ``scale`` converts the YAML value to SI (``si = value * scale``).
    Bounds are on the YAML value; ``None`` means unbounded.
    """

    key: str
    attr: str
    scale: float
    description: str
    affects: str
    lower: float | None = None
    upper: float | None = None
    lower_inclusive: bool = False
    upper_inclusive: bool = False
    integer: bool = False

    def check(self, value: Any) -> str | None:
        """Return a problem description for a YAML value, or None when it is acceptable."""
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            return f"must be a number, got {type(value).__name__} {value!r}"
        try:
            finite = math.isfinite(value)
        except OverflowError:  # an integer too large for a float
            return f"is out of range ({len(str(value))}-digit number)"
        if not finite:
            return f"must be finite, got {value!r}"
        if self.integer and float(value) != int(value):
            return f"must be a whole number, got {value!r}"
        if self.lower is not None:
            if value < self.lower or (value == self.lower and not self.lower_inclusive):
                op = ">=" if self.lower_inclusive else ">"
                return f"must be {op} {self.lower:g}, got {value!r}"
        if self.upper is not None:
            if value > self.upper or (value == self.upper and not self.upper_inclusive):
                op = "<=" if self.upper_inclusive else "<"
                return f"must be {op} {self.upper:g}, got {value!r}"
        return None


def _positive(key, attr, scale, description, affects, upper=None):
    return ParamSpec(key, attr, scale, description, affects, lower=0.0, upper=upper)


def _non_negative(key, attr, scale, description, affects, upper=None):
    return ParamSpec(
        key,
        attr,
        scale,
        description,
        affects,
        lower=0.0,
        lower_inclusive=True,
        upper=upper,
        upper_inclusive=upper is not None,
    )


PARAMETER_SPECS: tuple[ParamSpec, ...] = (
    _positive("car_body_mass_kg", "mb", 1.0, "1/8 car body mass mb", "vertical dynamics", 1e7),
    _positive("frame_mass_kg", "mf", 1.0, "1/4 bogie frame mass mf", "vertical dynamics", 1e6),
    _positive("wheelset_mass_kg", "mw", 1.0, "1/2 wheelset mass mw", "vertical and longitudinal wheelset modes", 1e5),
    _positive(
        "lateral_modal_mass_kg",
        "my",
        1.0,
        "modal mass my of the lateral wheelset mode at f2",
        "fixed frequency f2 (with ky), growth rate and window width",
        1e5,
    ),
    _positive("secondary_stiffness_MN_per_m", "k2", MN, "secondary vertical stiffness k2", "vertical dynamics", 1e4),
    _non_negative("secondary_damping_kNs_per_m", "c2", KN, "secondary vertical damping c2", "vertical dynamics", 1e5),
    _positive("primary_stiffness_MN_per_m", "k1", MN, "primary vertical stiffness k1", "vertical dynamics", 1e4),
    _non_negative("primary_damping_kNs_per_m", "c1", KN, "primary vertical damping c1", "vertical dynamics", 1e5),
    _positive(
        "wheel_diameter_mm", "diameter", 1e-3, "wheel rolling diameter D", "rotation frequency, polygon order", 5000.0
    ),
    _positive("wheel_load_kN", "p0", KN, "static wheel load P0", "contact force, creep forces", 1e4),
    _positive("fastener_stiffness_MN_per_m", "kr", MN, "rail fastener vertical stiffness kR", "contact force", 1e6),
    _non_negative("fastener_damping_kNs_per_m", "cr", KN, "rail fastener vertical damping cR", "contact force", 1e5),
    _non_negative("mass_eccentricity_um", "ew", 1e-6, "wheelset mass eccentricity ew", "f1 forcing", 1e5),
    _positive(
        "longitudinal_stiffness_MN_per_m",
        "kx",
        MN,
        "wheelset longitudinal equivalent stiffness kx",
        "longitudinal mode only",
        1e6,
    ),
    _non_negative(
        "longitudinal_damping_kNs_per_m",
        "cx",
        KN,
        "wheelset longitudinal equivalent damping cx",
        "longitudinal mode only",
        1e5,
    ),
    _positive(
        "lateral_stiffness_MN_per_m", "ky", MN, "wheelset lateral equivalent stiffness ky", "fixed frequency f2", 1e7
    ),
    _non_negative(
        "lateral_damping_kNs_per_m", "cy", KN, "wheelset lateral equivalent damping cy", "Hopf band width", 1e5
    ),
    ParamSpec(
        "yaw_angle_deg",
        "psi",
        DEG,
        "effective relative yaw angle psi",
        "lateral creep velocity, Hopf band position",
        lower=0.0,
        upper=5.0,
    ),
    _positive(
        "creep_a", "creep_a", 1.0, "longitudinal creep law coefficient a (eq. 2)", "longitudinal creep force", 10.0
    ),
    _positive(
        "creep_b_s_per_m",
        "creep_b",
        1.0,
        "longitudinal creep law coefficient b (eq. 2)",
        "longitudinal creep force",
        1e4,
    ),
    _positive(
        "creep_c", "creep_c", 1.0, "longitudinal creep law coefficient c (eq. 2)", "longitudinal creep force", 10.0
    ),
    _positive(
        "creep_d_s_per_m",
        "creep_d",
        1.0,
        "longitudinal creep law coefficient d (eq. 2)",
        "longitudinal creep force",
        1e4,
    ),
    _positive(
        "lugre_stiffness_N_per_m", "sigma0", 1.0, "LuGre bristle stiffness sigma0 (eq. 4)", "lateral creep force", 1e12
    ),
    _non_negative(
        "lugre_damping_Ns_per_m",
        "sigma1",
        1.0,
        "LuGre bristle damping sigma1 (eq. 4)",
        "negative damping of the lateral mode",
        1e10,
    ),
    _positive("stribeck_velocity_m_per_s", "vs", 1.0, "Stribeck velocity vs (eq. 4)", "Hopf band position", 100.0),
    _positive("stribeck_exponent", "phi", 1.0, "Stribeck exponent phi (eq. 4)", "Hopf band shape", 10.0),
    _positive(
        "max_static_friction",
        "mu_m",
        1.0,
        "maximum static friction coefficient mu_m (eq. 4)",
        "lateral creep force",
        2.0,
    ),
    _positive("sliding_friction", "mu_s", 1.0, "sliding friction coefficient mu_s (eq. 4)", "lateral creep force", 2.0),
    ParamSpec(
        "initial_polygon_order",
        "n0",
        1.0,
        "order n0 of the initial polygon (eq. 5)",
        "initial vertical excitation",
        lower=0.0,
        lower_inclusive=True,
        upper=200.0,
        upper_inclusive=True,
        integer=True,
    ),
    _non_negative(
        "initial_polygon_amplitude_um",
        "a0",
        1e-6,
        "amplitude A0 of the initial polygon (eq. 5)",
        "initial vertical excitation",
        5000.0,
    ),
    ParamSpec(
        "initial_polygon_phase_deg",
        "phi0",
        DEG,
        "phase phi0 of the initial polygon (eq. 5)",
        "initial vertical excitation",
        lower=-360.0,
        upper=360.0,
        lower_inclusive=True,
        upper_inclusive=True,
    ),
    _positive("wheel_density_kg_per_m3", "rho", 1.0, "wheel steel density rho (eq. 19)", "wear depth", 30000.0),
    _positive("wear_band_width_mm", "bw", 1e-3, "average width bw of the wear zone (eq. 19)", "wear depth", 1000.0),
    _positive(
        "wear_coefficient_mild_kg_per_J",
        "kw_mild",
        1.0,
        "wear-work coefficient Kw, mild regime (eq. 17)",
        "wear depth",
        1.0,
    ),
    _positive(
        "wear_coefficient_severe_kg_per_J",
        "kw_severe",
        1.0,
        "wear-work coefficient Kw, severe regime (eq. 17)",
        "wear depth",
        1.0,
    ),
    _positive(
        "wear_work_threshold_J_per_m2",
        "ww_threshold",
        1.0,
        "wear-work density between the Kw regimes (eq. 17)",
        "wear depth",
        1e12,
    ),
)

SPEC_BY_KEY: dict[str, ParamSpec] = {spec.key: spec for spec in PARAMETER_SPECS}
#: The YAML key of the lateral modal mass. A vehicle file without it takes the wheelset mass (the
#: Table 1 reading, see docs/decisions.md), the meaning such files had.
LATERAL_MODAL_MASS_KEY = "lateral_modal_mass_kg"
SPEC_BY_ATTR: dict[str, ParamSpec] = {spec.attr: spec for spec in PARAMETER_SPECS}
#: The vehicle file's ``service`` section: limits of the vehicle in service that are not model
#: parameters. They never enter :meth:`VehicleParameters.digest` nor the model, so a growth atlas stays
#: keyed by the physics alone. Each key maps to (lowest, highest) plausible value in its YAML unit.
SERVICE_KEYS: dict[str, tuple[float, float]] = {"max_operating_speed_kmh": (20.0, 600.0)}
VALID_SOURCES = (
    "Table 1",
    "Section 2.1",
    "Section 2.2",
    "Section 3",
    "Section 4",
    "calibrated",
    "assumed",
    "literature",
)

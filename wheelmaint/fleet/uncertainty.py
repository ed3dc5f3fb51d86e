"""The fleet file's ``vehicle_uncertainty:`` and its quadrature (issue 26, item 4).

``vehicle_uncertainty: {lateral_damping_kNs_per_m: {sd_percent: 10}}`` states that a vehicle
parameter (a key of the vehicle file, as ``--set`` takes it) is known to a standard deviation of
``sd_percent`` of its value. The plan then integrates its risk over that parameter as well as over
f2 and the speed (:mod:`wheelmaint.planning.vehicle_scenarios`).

**The quadrature** (docs/decisions.md, "Issue 26, item 4"). Each parameter is normal about the
vehicle's value, truncated symmetrically at :data:`TRUNCATION_SD` standard deviations (nearer where
the parameter's own bound in :data:`~wheelmaint.parameters.PARAMETER_SPECS` is nearer), so every
node is a physical vehicle. Each parameter gets the three-point Gauss rule of that truncated normal
(nodes 0 and +-a, a^2 = m4 / m2, weight m2^2 / (2 m4) each side: exact for polynomials of degree 5
in the parameter). The parameters are combined one at a time (a star: the vehicle's own values, and
each parameter moved to its two nodes with the others at nominal), so k parameters cost 2k + 1
parameter sets; the centre weight is 1 - sum of the side weights, which must stay positive: at most
:data:`MAX_PARAMETERS` parameters.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Any

from ..errors import InputError
from ..io.yamlio import YamlDocument
from ..parameters import PARAMETER_SPECS, SPEC_BY_KEY, VehicleParameters

__all__ = [
    "MAX_SD_PERCENT",
    "MAX_PARAMETERS",
    "TRUNCATION_SD",
    "NOT_UNCERTAIN",
    "UNCERTAIN_KEYS",
    "VehicleNode",
    "gauss_truncated_normal",
    "vehicle_nodes",
    "parse_vehicle_uncertainty",
    "vehicle_uncertainty_schema",
    "check_vehicle_uncertainty",
]

#: The largest standard deviation a parameter may be given [% of its value]: a parameter known no
#: better than this is not a vehicle with an uncertainty but an unknown vehicle (calibrate it, or plan
#: the candidates as readings); at 30 % the outer nodes sit at +-50 % of the value.
MAX_SD_PERCENT = 30.0
#: The most parameters one plan takes: with three the star's centre weight falls below zero.
MAX_PARAMETERS = 2
#: The normal of each parameter is truncated at this many standard deviations (0.27 % of its mass beyond).
TRUNCATION_SD = 3.0
#: Vehicle-file keys that are not uncertain parameters of the plan, each with why.
_INITIAL = "the initial polygon of eq. 5 is not part of the growth computation (round wheel)"
_LONGITUDINAL = "the longitudinal mode does not feed the lateral one (block-triangular Jacobian)"
NOT_UNCERTAIN: dict[str, str] = {
    "wheel_diameter_mm": "the plan takes each wheelset's own diameter",
    "mass_eccentricity_um": "the growth is computed on the autonomous limit cycle (ew = 0, docs/model.md)",
    "initial_polygon_order": _INITIAL,
    "initial_polygon_amplitude_um": _INITIAL,
    "initial_polygon_phase_deg": _INITIAL,
    "longitudinal_stiffness_MN_per_m": _LONGITUDINAL,
    "longitudinal_damping_kNs_per_m": _LONGITUDINAL,
    "wheel_density_kg_per_m3": "it scales the wear depth and the mean wear alike: growth per mm does not change",
}
#: The vehicle-file keys ``vehicle_uncertainty`` accepts: every key ``--set`` takes but :data:`NOT_UNCERTAIN`.
UNCERTAIN_KEYS = tuple(s.key for s in PARAMETER_SPECS if s.key not in NOT_UNCERTAIN)


@dataclass(frozen=True)
class VehicleNode:
    """One parameter set of the quadrature: ``key`` moved to ``value`` (YAML unit; "" for the
    vehicle's own values), ``offset_sd`` standard deviations from its value, with probability
    ``weight``; ``name`` labels it in the plan ("" for the vehicle's own values)."""

    name: str
    key: str
    offset_sd: float
    value: float
    weight: float
    vehicle: VehicleParameters


def gauss_truncated_normal(c: float) -> tuple[float, float]:
    """The three-point Gauss rule of the standard normal truncated to [-c, c]: (a, w), nodes 0 and
    +-a, weight w at each of +-a and 1 - 2 w at 0 (exact for polynomials of degree 5).

    With m2, m4 the truncated normal's second and fourth moments, a^2 = m4 / m2 and w = m2^2 / (2 m4);
    c -> infinity gives the Gauss-Hermite rule (a = sqrt 3, w = 1/6).
    """
    if not c > 0:
        raise ValueError("the truncation must be positive")
    pdf = math.exp(-0.5 * c * c) / math.sqrt(2.0 * math.pi)
    mass = math.erf(c / math.sqrt(2.0))
    m2 = 1.0 - 2.0 * c * pdf / mass
    m4 = 3.0 * m2 - 2.0 * c**3 * pdf / mass
    return math.sqrt(m4 / m2), m2 * m2 / (2.0 * m4)


def _truncation(spec_key: str, nominal: float, sd: float) -> float:
    """Standard deviations to the truncation: TRUNCATION_SD, or less where the parameter's bound is nearer."""
    spec = SPEC_BY_KEY[spec_key]
    room = [TRUNCATION_SD]
    for bound in (spec.lower, spec.upper):
        if bound is not None:
            room.append(abs(nominal - bound) / sd * (1.0 - 1e-9))  # strictly inside an open bound
    return min(room)


def vehicle_nodes(vehicle: VehicleParameters, sd_percent: dict[str, float]) -> list[VehicleNode]:
    """The parameter sets of the quadrature (module docstring), the vehicle's own values first.

    Raises :class:`~wheelmaint.errors.InputError` (naming the parameter) where a parameter's value is
    0 (no percentage of it), at its bound, or where a node is not a valid vehicle.
    """
    sides: list[VehicleNode] = []
    for key, percent in sd_percent.items():
        nominal = vehicle.value_in_yaml_units(key)
        sd = abs(nominal) * percent / 100.0
        if not sd > 0:
            raise InputError(f"{key}: the vehicle's value is {nominal:g}, so sd_percent of it is no spread")
        c = _truncation(key, nominal, sd)
        if not c > 0.05:
            raise InputError(f"{key}: the vehicle's value {nominal:g} lies at the parameter's bound")
        a, w = gauss_truncated_normal(c)
        for sign in (-1.0, 1.0):
            value = nominal + sign * a * sd
            try:
                moved = vehicle.with_overrides({key: value}, origin="vehicle_uncertainty")
            except InputError as exc:
                raise InputError(
                    f"{key}: the node at {sign * a:+.2f} sd ({value:g}) is not a valid vehicle: {exc}"
                ) from None
            name = f"{key} {sign * a:+.2f} sd"
            sides.append(VehicleNode(name, key, sign * a, value, w, replace(moved, name=f"{vehicle.name} ({name})")))
    centre = 1.0 - sum(n.weight for n in sides)
    if not centre > 0:
        raise InputError(
            f"at most {MAX_PARAMETERS} uncertain parameters: the quadrature's centre weight is {centre:.3f}"
        )
    own = VehicleNode("", "", 0.0, math.nan, centre, vehicle)
    return [own, *sides]


def parse_vehicle_uncertainty(
    doc: YamlDocument, value: Any, path: tuple = ("vehicle_uncertainty",)
) -> dict[str, float]:
    """``vehicle_uncertainty:`` as {vehicle-file key: sd_percent}; every problem names file, line and field."""
    from .schema import as_mapping, check_keys, number, suggest

    if value is None:
        return {}
    mapping = as_mapping(doc, value, *path)
    out: dict[str, float] = {}
    for key, spec in mapping.items():
        where, name = doc.where(*path, key), ".".join(map(str, (*path, key)))
        if key in NOT_UNCERTAIN:
            raise InputError(f"{where}: {name} cannot be uncertain in a plan: {NOT_UNCERTAIN[key]}")
        if key not in UNCERTAIN_KEYS:
            raise InputError(f"{where}: unknown vehicle parameter '{name}'{suggest(key, UNCERTAIN_KEYS)}")
        item = as_mapping(doc, spec, *path, key)
        check_keys(doc, item, ["sd_percent"], *path, key)
        if "sd_percent" not in item:
            raise InputError(f"{where}: {name} needs sd_percent (its standard deviation in % of its value)")
        sd = number(doc, item["sd_percent"], *path, key, "sd_percent")
        if sd > MAX_SD_PERCENT:
            raise InputError(
                f"{doc.where(*path, key, 'sd_percent')}: {name}.sd_percent must be in (0, {MAX_SD_PERCENT:g}] "
                f"(a parameter known no better is an unknown vehicle: calibrate it), got {sd:g}"
            )
        out[str(key)] = sd
    if len(out) > MAX_PARAMETERS:
        raise InputError(
            f"{doc.where(*path)}: {path[0]} gives {len(out)} parameters; at most {MAX_PARAMETERS} "
            "(the quadrature's weights must stay positive; docs/decisions.md, 'Issue 26, item 4')"
        )
    return out


def vehicle_uncertainty_schema() -> dict[str, Any]:
    """The JSON Schema of ``vehicle_uncertainty``: one property per :data:`UNCERTAIN_KEYS` key."""
    item = {
        "type": "object",
        "required": ["sd_percent"],
        "additionalProperties": False,
        "properties": {"sd_percent": {"type": "number", "exclusiveMinimum": 0, "maximum": MAX_SD_PERCENT,
                                      "description": "Standard deviation [% of the vehicle's value]."}},
    }  # fmt: skip
    props = {k: {**item, "description": f"{SPEC_BY_KEY[k].description} (affects {SPEC_BY_KEY[k].affects})"}
             for k in UNCERTAIN_KEYS}  # fmt: skip
    return {"type": ["object", "null"], "maxProperties": MAX_PARAMETERS, "additionalProperties": False,
            "properties": props}  # fmt: skip


def check_vehicle_uncertainty(
    doc: YamlDocument, spec: dict[str, float], vehicle: VehicleParameters, readings: dict[str, VehicleParameters]
) -> None:
    """The checks that need the vehicle: a node that is no valid vehicle, and the readings of the
    lateral modal mass (one way of stating the lateral parameters' uncertainty per plan)."""
    if not spec:
        return
    if readings:
        raise InputError(
            f"{doc.where('vehicle_uncertainty')}: give vehicle_uncertainty or risk.lateral_reading_weights, not "
            "both (the plan combines one of them with f2 and the speed)"
        )
    try:
        vehicle_nodes(vehicle, spec)
    except InputError as exc:
        key = next((k for k in spec if str(exc).startswith(k)), None)
        where = doc.where("vehicle_uncertainty", key) if key else doc.where("vehicle_uncertainty")
        raise InputError(f"{where}: vehicle_uncertainty.{exc}") from None

"""The vehicle parameter schema: every key of a vehicle file with its SI attribute, unit scale, bounds,
what it describes and what it affects, and the sources a value may cite.

The keys are a declarative table, package data beside this module (``parameter_specs.toml``: one
entry per key with named fields ``attr``, ``unit``, ``above``/``at_least``, ``below``/``at_most``,
``integer``, ``description``, ``affects``), read once at import into :data:`PARAMETER_SPECS`;
:mod:`wheelmaint.parameters` validates a vehicle file against it and holds the values
(:class:`~wheelmaint.parameters.VehicleParameters`).

Reference: Dong, Y.; Cao, S. Lubricants 2024, 12, 313, doi:10.3390/lubricants12090313.
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass
from pathlib import Path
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
    "UNIT_SCALES",
    "SPECS_TABLE",
    "specs_from_table",
]

MN = 1e6
KN = 1e3
DEG = math.pi / 180.0


@dataclass(frozen=True)
class ParamSpec:
    """One entry of the parameter schema.

    ``key`` is the YAML key (unit in the name); ``attr`` the SI attribute of
    :class:`VehicleParameters`; ``scale`` converts the YAML value to SI (``si = value * scale``).
    Bounds are on the YAML value; ``None`` means unbounded. Built from the table's rows
    (:func:`specs_from_table`).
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


#: The unit of a YAML value (the table's ``unit``) to its SI scale: ``si = value * scale``.
UNIT_SCALES: dict[str, float] = {
    "1": 1.0,
    "kg": 1.0,
    "kN": KN,
    "MN/m": MN,
    "kN s/m": KN,
    "N/m": 1.0,
    "N s/m": 1.0,
    "s/m": 1.0,
    "m/s": 1.0,
    "mm": 1e-3,
    "um": 1e-6,
    "deg": DEG,
    "kg/m3": 1.0,
    "kg/J": 1.0,
    "J/m2": 1.0,
}
#: The table's file, package data beside this module.
SPECS_TABLE = "parameter_specs.toml"
_TEXT_FIELDS = ("attr", "unit", "description", "affects")
_BOUND_FIELDS = {"above": (False, False), "at_least": (False, True), "below": (True, False), "at_most": (True, True)}


def specs_from_table(table: dict[str, Any], origin: str = SPECS_TABLE) -> tuple[ParamSpec, ...]:
    """The :class:`ParamSpec` rows of a parameter table (:data:`SPECS_TABLE`, read by ``tomllib``).

    Parameters
    ----------
    table : dict
        One entry per YAML key, in the order of the file: ``attr``, ``unit`` (a key of
        :data:`UNIT_SCALES`), ``description`` and ``affects`` (text); at most one lower bound
        (``above``: excluded, ``at_least``: included) and one upper bound (``below``, ``at_most``);
        ``integer`` (true: a whole number).
    origin : str
        The table's name in error messages.

    Returns
    -------
    tuple of ParamSpec
        One spec per key, in the table's order.

    Raises
    ------
    ValueError
        For a malformed entry, naming ``origin``, the key and the field.
    """
    specs = []
    for key, entry in table.items():
        where = f"{origin}: [{key}]"
        if not isinstance(entry, dict):
            raise ValueError(f"{where}: must be a table of fields, got {type(entry).__name__} {entry!r}")
        unknown = set(entry) - {*_TEXT_FIELDS, *_BOUND_FIELDS, "integer"}
        missing = [name for name in _TEXT_FIELDS if not isinstance(entry.get(name), str)]
        if unknown or missing:
            raise ValueError(f"{where}: unknown field(s) {sorted(unknown)}, missing text field(s) {missing}")
        if entry["unit"] not in UNIT_SCALES:
            raise ValueError(f"{where}: unit '{entry['unit']}' is not one of {', '.join(UNIT_SCALES)}")
        if not isinstance(entry.get("integer", False), bool):
            raise ValueError(f"{where}: integer must be true or false")
        bounds: dict[str, Any] = {}
        for name, (upper, inclusive) in _BOUND_FIELDS.items():
            if name in entry:
                side = "upper" if upper else "lower"
                value = entry[name]
                if side in bounds or isinstance(value, bool) or not isinstance(value, (int, float)):
                    raise ValueError(f"{where}: {name} must be a number, and the only {side} bound")
                try:
                    finite = math.isfinite(value)
                except OverflowError:  # an integer too large for a float
                    finite = False
                if not finite:
                    raise ValueError(f"{where}: {name} must be finite (leave the bound out for none), got {value}")
                bounds[side] = float(value)
                bounds[f"{side}_inclusive"] = inclusive
        closed = bounds.get("lower_inclusive") and bounds.get("upper_inclusive")  # a one-point range is a range
        if (
            "lower" in bounds
            and "upper" in bounds
            and not (bounds["lower"] <= bounds["upper"] if closed else bounds["lower"] < bounds["upper"])
        ):
            raise ValueError(f"{where}: the lower bound {bounds['lower']:g} is not below the upper {bounds['upper']:g}")
        specs.append(
            ParamSpec(
                key=key,
                attr=entry["attr"],
                scale=UNIT_SCALES[entry["unit"]],
                description=entry["description"],
                affects=entry["affects"],
                integer=entry.get("integer", False),
                **bounds,
            )
        )
    attrs = [spec.attr for spec in specs]
    if len(set(attrs)) != len(attrs):
        raise ValueError(f"{origin}: an attr names two keys: {sorted(a for a in set(attrs) if attrs.count(a) > 1)}")
    return tuple(specs)


with Path(__file__).with_name(SPECS_TABLE).open("rb") as _file:
    #: The vehicle parameter schema, one :class:`ParamSpec` per key in the order wheelmaint writes them
    #: (the table :data:`SPECS_TABLE`).
    PARAMETER_SPECS: tuple[ParamSpec, ...] = specs_from_table(tomllib.load(_file))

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

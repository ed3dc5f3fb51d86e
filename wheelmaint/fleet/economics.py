"""The fleet file's economics: its prices (``costs:``), its turning policy (``policy:``) and the route
demand of its speed levels (``speed_levels_kmh`` as a mapping).

- ``costs:`` a mapping of :class:`~wheelmaint.fleet.costs.Costs` fields, each name with its unit
  (``lathe_visit_eur: 4000``); a price not given keeps its default; an unknown name or a bad value is
  refused with ``file:line: field``.
- ``policy:`` one of :data:`POLICIES`: ``rule`` (the default: today's window-avoiding rule, which
  keeps every plan made before prices existed unchanged), ``optimal`` (the life-optimal targets of
  ``planning/optimal.py`` where their predicted saving clears the guard) or ``routine`` (the routine
  cut, blind to the high-risk windows: what a depot does without the model).
- ``speed_levels_kmh:`` either the list of levels (``[300, 250]``: each trainset may be planned at any
  of them) or a mapping of each level to the trainsets its routes need
  (``{300: {trainsets: 4}, 250: {trainsets: 2}}``): the plan then fills every level by a
  minimum-cost assignment (``planning/roster.py``).
"""

from __future__ import annotations

from dataclasses import fields
from typing import Any

from ..errors import InputError
from ..io.yamlio import YamlDocument
from .costs import COST_UNITS, Costs

__all__ = [
    "POLICIES",
    "DEMAND_SCHEMA",
    "DEFAULT_POLICY",
    "costs_from_mapping",
    "costs_schema",
    "policy_from_value",
    "speed_levels",
    "levels_and_demand",
    "route_demand_of",
    "check_demand",
]

#: The turning policies a fleet file may choose.
POLICIES = ("rule", "optimal", "routine")
#: The policy of a fleet file that names none: the rule keeps plans made before prices existed
#: byte-identical, and its windows are the plan's safety reading (docs/decisions.md, issue 25).
DEFAULT_POLICY = "rule"
_DEMAND_KEYS = ("trainsets",)
#: ``speed_levels_kmh`` as a mapping: each level [km/h] with the trainsets its routes need (issue 25).
DEMAND_SCHEMA: dict[str, Any] = {
    "type": "object",
    "minProperties": 1,
    "propertyNames": {"pattern": "^[0-9]+([.][0-9]+)?$"},
    "additionalProperties": {
        "type": "object",
        "required": ["trainsets"],
        "additionalProperties": False,
        "properties": {"trainsets": {"type": "integer", "minimum": 0}},
    },
}

# The checks come from fleet/schema.py, which lists these keys in its table and so imports this module:
# they are imported where they are used, not at the top.


def costs_from_mapping(doc: YamlDocument, value: Any, path: tuple = ("costs",)) -> Costs:
    """The fleet file's ``costs:`` as :class:`Costs` (missing: the defaults)."""
    from .schema import as_mapping, check_keys, number

    given = as_mapping(doc, value, *path)
    check_keys(doc, given, tuple(f.name for f in fields(Costs)), *path)
    prices = {key: number(doc, v, *path, key, sign="nonnegative") for key, v in given.items()}
    try:
        return Costs(**prices)
    except ValueError as exc:  # the one rule between two prices
        raise InputError(f"{doc.where(*path, 'polygon_hard_limit_um')}: costs: {exc}") from None


def costs_schema() -> dict[str, Any]:
    """The JSON Schema of ``costs:`` (each price with its unit and default)."""
    return {
        "type": ["object", "null"],
        "additionalProperties": False,
        "properties": {
            f.name: {"type": "number", "minimum": 0, "default": f.default, "description": COST_UNITS[f.name]}
            for f in fields(Costs)
        },
    }


def policy_from_value(doc: YamlDocument, value: Any, path: tuple = ("policy",)) -> str:
    """The fleet file's ``policy:`` (missing: :data:`DEFAULT_POLICY`)."""
    if value is None:
        return DEFAULT_POLICY
    if not isinstance(value, str) or value.strip().lower() not in POLICIES:
        raise InputError(f"{doc.where(*path)}: policy must be one of {', '.join(POLICIES)}, got {value!r}")
    return value.strip().lower()


def speed_levels(doc: YamlDocument, levels: Any, path: tuple = ("speed_levels_kmh",)) -> tuple[float, ...]:
    """The speed levels [km/h] of ``speed_levels_kmh``: a list, or a mapping of each level to its route demand."""
    from .schema import SPEED_KMH, number

    if isinstance(levels, dict) and levels:
        return levels_and_demand(doc, levels, path)[0]
    if not isinstance(levels, list) or not levels:
        raise InputError(f"{doc.where(*path)}: speed_levels_kmh must be a non-empty list of speeds, e.g. [300, 250]")
    values = tuple(number(doc, v, *path, i) for i, v in enumerate(levels))
    for i, v in enumerate(values):
        SPEED_KMH.check(doc.where(*path, i), f"speed_levels_kmh.{i}", v)
    if len(set(values)) != len(values):
        raise InputError(f"{doc.where(*path)}: speed_levels_kmh lists a level twice")
    return values


def levels_and_demand(
    doc: YamlDocument, value: dict, path: tuple = ("speed_levels_kmh",)
) -> tuple[tuple[float, ...], dict[float, int]]:
    """The speed levels [km/h] of ``speed_levels_kmh`` written as a mapping, and the trainsets each needs."""
    from .schema import SPEED_KMH, check_keys

    levels: list[float] = []
    demand: dict[float, int] = {}
    for key, spec in value.items():
        where = doc.where(*path, str(key))
        level = _level_key(where, key)
        SPEED_KMH.check(where, f"speed_levels_kmh.{key}", level)
        if level in demand:
            raise InputError(f"{where}: speed_levels_kmh lists {level:g} km/h twice")
        if not isinstance(spec, dict) or "trainsets" not in spec:
            raise InputError(f"{where}: speed_levels_kmh.{key} must be a mapping like {{trainsets: 4}}")
        check_keys(doc, spec, _DEMAND_KEYS, *path, str(key))
        count = spec["trainsets"]
        if isinstance(count, bool) or not isinstance(count, int) or count < 0:
            raise InputError(
                f"{doc.where(*path, str(key), 'trainsets')}: speed_levels_kmh.{key}.trainsets "
                f"must be a whole number >= 0, got {count!r}"
            )
        levels.append(level)
        demand[level] = count
    return tuple(levels), demand


def route_demand_of(doc: YamlDocument) -> dict[float, int] | None:
    """Each level's route demand [trainsets] where the file writes ``speed_levels_kmh`` as a mapping
    (None: the list form, a free choice of level)."""
    value = doc.data.get("speed_levels_kmh")
    return levels_and_demand(doc, value)[1] if isinstance(value, dict) and value else None


def check_demand(doc: YamlDocument, demand: dict[float, int] | None, trainsets: int) -> None:
    """Refuse a route demand that does not add up to the fleet's trainsets."""
    if demand is None:
        return
    total = sum(demand.values())
    if total != trainsets:
        raise InputError(
            f"{doc.where('speed_levels_kmh')}: speed_levels_kmh: the levels need {total} trainsets "
            f"({', '.join(f'{lv:g} km/h: {n}' for lv, n in demand.items())}), the fleet has {trainsets}; "
            "name a reserve as a level of its own"
        )


def _level_key(where: str, key: Any) -> float:
    if isinstance(key, bool) or not isinstance(key, int | float):
        raise InputError(f"{where}: speed_levels_kmh: a level must be a speed in km/h, got {key!r}")
    level = float(key)
    if not level > 0.0 or level != level or level == float("inf"):
        raise InputError(f"{where}: speed_levels_kmh: a level must be a speed > 0 km/h, got {key!r}")
    return level

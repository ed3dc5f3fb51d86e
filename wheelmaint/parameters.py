"""Vehicle parameter sets: validation, presets and what-if overrides (the schema: :mod:`.parameter_specs`).

A parameter set is data (``configs/*.yaml``): every entry carries its value, the unit in the key
name, its source (``Table 1``, ``Section 4``, ``calibrated``, ``assumed``, ``literature``) and a
one-line note. :class:`VehicleParameters` holds the values in SI units.

Reference: Dong, Y.; Cao, S. Lubricants 2024, 12, 313, doi:10.3390/lubricants12090313.
"""

from __future__ import annotations

import dataclasses
import difflib
import hashlib
import json
import math
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Any

from .errors import InputError
from .parameter_specs import (
    DEG,
    KN,
    LATERAL_MODAL_MASS_KEY,
    MN,
    PARAMETER_SPECS,
    SERVICE_KEYS,
    SPEC_BY_ATTR,
    SPEC_BY_KEY,
    VALID_SOURCES,
    ParamSpec,
)
from .units import KMH

__all__ = [
    "ParamSpec",
    "PARAMETER_SPECS",
    "VehicleParameters",
    "load_vehicle",
    "list_presets",
    "parse_overrides",
    "vehicle_to_yaml_dict",
    "vehicle_to_yaml_text",
    "SERVICE_KEYS",
    # the schema, whose home is wheelmaint.parameter_specs, named here too for the modules that read it
    "MN",
    "KN",
    "DEG",
    "SPEC_BY_KEY",
    "SPEC_BY_ATTR",
    "LATERAL_MODAL_MASS_KEY",
    "VALID_SOURCES",
]


@dataclass(frozen=True)
class VehicleParameters:
    """A validated parameter set in SI units. See :data:`PARAMETER_SPECS` for meaning and units.

    ``provenance`` maps each YAML key to ``{"source": ..., "note": ...}``; ``name`` labels the set.
    """

    mb: float
    mf: float
    mw: float
    my: float
    k2: float
    c2: float
    k1: float
    c1: float
    diameter: float
    p0: float
    kr: float
    cr: float
    ew: float
    kx: float
    cx: float
    ky: float
    cy: float
    psi: float
    creep_a: float
    creep_b: float
    creep_c: float
    creep_d: float
    sigma0: float
    sigma1: float
    vs: float
    phi: float
    mu_m: float
    mu_s: float
    n0: float
    a0: float
    phi0: float
    rho: float
    bw: float
    kw_mild: float
    kw_severe: float
    ww_threshold: float
    name: str = "custom"
    provenance: Mapping[str, Mapping[str, str]] = field(default_factory=dict, compare=False, hash=False)
    origin: str = ""
    header: Mapping[str, Any] = field(default_factory=dict, compare=False, hash=False)
    #: The highest speed the vehicle may run at in service [m/s] (the vehicle file's
    #: ``service.max_operating_speed_kmh``; NaN: not stated). A service limit, not a model parameter:
    #: it is not in :meth:`digest`.
    max_operating_speed: float = field(default=math.nan, compare=False, hash=False)

    @property
    def radius(self) -> float:
        """Wheel rolling radius R = D/2. [m]"""
        return 0.5 * self.diameter

    def value_in_yaml_units(self, key: str) -> float:
        spec = SPEC_BY_KEY[key]
        return getattr(self, spec.attr) / spec.scale

    def yaml_values(self) -> dict[str, float]:
        """All parameter values in the units of their YAML keys."""
        return {spec.key: _tidy(getattr(self, spec.attr) / spec.scale) for spec in PARAMETER_SPECS}

    def replace(self, **si_values: float) -> VehicleParameters:
        """A copy with some SI attributes replaced (validated)."""
        changes: dict[str, Any] = dict(si_values)
        new = dataclasses.replace(self, **changes)
        for attr in si_values:
            spec = SPEC_BY_ATTR[attr]
            problem = spec.check(getattr(new, attr) / spec.scale)
            if problem:
                raise InputError(f"{spec.key}: {problem}")
        _check_cross_fields(new, where=self.origin or "parameters")
        return new

    def with_overrides(self, overrides: Mapping[str, float], *, origin: str = "--set") -> VehicleParameters:
        """A copy with YAML-keyed values replaced, as ``--set KEY=VALUE`` does."""
        si: dict[str, Any] = {}
        for key, value in overrides.items():
            spec = _spec_or_suggest(key, origin)
            problem = spec.check(value)
            if problem:
                raise InputError(f"{origin} {key}: {problem}")
            si[spec.attr] = float(value) * spec.scale
        new = dataclasses.replace(self, **si)
        _check_cross_fields(new, where=origin)
        return new

    def digest(self) -> str:
        """Short SHA-256 of the parameter values: the cache and manifest key of a parameter set.

        The ``service`` limits (the maximum operating speed) are not model parameters and never enter
        it. The lateral modal mass enters only when it differs from the wheelset mass (the Table 1
        reading, which every parameter set had before the modal mass was its own parameter), so
        the key of such a set, and of the atlases built for it, is what it was.
        """
        values = self.yaml_values()
        if self.my == self.mw:
            del values[LATERAL_MODAL_MASS_KEY]
        payload = json.dumps(values, sort_keys=True).encode()
        return hashlib.sha256(payload).hexdigest()[:16]


def _tidy(value: float) -> float:
    """Round off float noise from unit scaling (e.g. 2.0800000000000001 -> 2.08)."""
    if value == 0 or not math.isfinite(value):
        return value
    return float(f"{value:.12g}")


def _spec_or_suggest(key: str, where: str) -> ParamSpec:
    spec = SPEC_BY_KEY.get(key)
    if spec is None:
        near = difflib.get_close_matches(key, SPEC_BY_KEY, n=1, cutoff=0.5)
        hint = f" (did you mean '{near[0]}'?)" if near else ""
        raise InputError(f"{where}: unknown parameter '{key}'{hint}")
    return spec


def _check_cross_fields(p: VehicleParameters, where: str) -> None:
    if p.mu_s > p.mu_m:
        raise InputError(f"{where}: sliding_friction ({p.mu_s:g}) must not exceed max_static_friction ({p.mu_m:g})")
    if p.kw_severe < p.kw_mild:
        raise InputError(f"{where}: wear_coefficient_severe_kg_per_J must be >= wear_coefficient_mild_kg_per_J")


def parse_overrides(items: Iterable[str], *, origin: str = "--set") -> dict[str, float]:
    """Parse ``KEY=VALUE`` strings; the key must be a parameter key, the value a number."""
    result: dict[str, float] = {}
    for item in items:
        if "=" not in item:
            raise InputError(f"{origin} '{item}': expected KEY=VALUE, e.g. lateral_damping_kNs_per_m=50")
        key, _, text = item.partition("=")
        key = key.strip()
        spec = _spec_or_suggest(key, f"{origin} {key}")
        try:
            value = float(text)
        except ValueError:
            raise InputError(f"{origin} {key}: value '{text}' is not a number") from None
        problem = spec.check(value)
        if problem:
            raise InputError(f"{origin} {key}: {problem}")
        result[key] = value
    return result


def list_presets() -> list[str]:
    """The parameter sets shipped with wheelmaint.

    Returns
    -------
    list of str
        Preset names, sorted (``crh3``), each usable as ``load_vehicle(name)`` or ``--vehicle NAME``.
    """
    folder = resources.files("wheelmaint") / "presets"
    return sorted(p.name[:-5] for p in folder.iterdir() if p.name.endswith(".yaml"))


def _preset_path(name: str) -> Path:
    return Path(str(resources.files("wheelmaint") / "presets" / f"{name}.yaml"))


def load_vehicle(source: str | Path | VehicleParameters = "crh3") -> VehicleParameters:
    """Load a vehicle parameter set from a preset name or a YAML path, validated.

    Parameters
    ----------
    source : str, Path or VehicleParameters
        A preset name (:func:`list_presets`), a vehicle YAML (every key with its unit, as
        ``wheelmaint calibrate`` writes), or a parameter set (returned as it is).

    Returns
    -------
    VehicleParameters
        SI values inside (kg, N/m, N s/m, m, rad), with each parameter's source and note.

    Raises
    ------
    InputError
        For every problem, with ``file:line: key: problem``.
    """
    if isinstance(source, VehicleParameters):
        return source
    text = str(source)
    path = Path(text)
    if not text.endswith((".yaml", ".yml")) and not path.exists():
        presets = list_presets()
        if text not in presets:
            near = difflib.get_close_matches(text, presets, n=1)
            hint = f" (did you mean '{near[0]}'?)" if near else f"; presets: {', '.join(presets)}"
            raise InputError(f"unknown vehicle preset '{text}'{hint}")
        path = _preset_path(text)
    from .io.yamlio import load_yaml

    doc = load_yaml(path, what="vehicle file")
    return _vehicle_from_document(doc)


def _vehicle_from_document(doc) -> VehicleParameters:
    data = doc.data
    if not isinstance(data, dict):
        raise InputError(f"{doc.path}: vehicle file must be a mapping with a 'parameters' section")
    allowed_top = {"name", "description", "reference", "calibration", "service", "parameters"}
    for key in data:
        if key not in allowed_top:
            near = difflib.get_close_matches(str(key), allowed_top, n=1)
            hint = f" (did you mean '{near[0]}'?)" if near else ""
            raise InputError(f"{doc.where(key)}: unknown top-level key '{key}'{hint}")
    params = data.get("parameters")
    if not isinstance(params, dict):
        raise InputError(f"{doc.where('parameters')}: 'parameters' must be a mapping of parameter entries")
    values: dict[str, float] = {}
    provenance: dict[str, dict[str, str]] = {}
    for key, entry in params.items():
        where = doc.where("parameters", key)
        spec = _spec_or_suggest(str(key), where)
        if isinstance(entry, dict):
            unknown = set(entry) - {"value", "source", "note"}
            if unknown:
                raise InputError(f"{where}: {key}: unknown field(s) {sorted(unknown)}; allowed: value, source, note")
            if "value" not in entry:
                raise InputError(f"{where}: {key}: missing 'value'")
            value = entry["value"]
            source = str(entry.get("source", "unspecified"))
            note = str(entry.get("note", ""))
        else:
            value, source, note = entry, "unspecified", ""
        problem = spec.check(value)
        if problem:
            raise InputError(f"{where}: {key}: {problem}")
        values[spec.attr] = float(value) * spec.scale
        provenance[spec.key] = {"source": source, "note": note}
    if "my" not in values and "mw" in values:
        values["my"] = values["mw"]
        provenance[LATERAL_MODAL_MASS_KEY] = {
            "source": "Table 1",
            "note": "not in the file: the Table 1 reading, the lateral modal mass equals wheelset_mass_kg",
        }
    missing = [spec.key for spec in PARAMETER_SPECS if spec.attr not in values]
    if missing:
        raise InputError(f"{doc.where('parameters')}: missing parameter(s): {', '.join(missing)}")
    header = {k: data[k] for k in ("description", "reference", "calibration", "service") if k in data}
    vehicle = VehicleParameters(
        **values,
        name=str(data.get("name", doc.path.stem)),
        provenance=provenance,
        origin=str(doc.path),
        header=header,
        max_operating_speed=_service_speed(doc, data.get("service")),
    )
    _check_cross_fields(vehicle, where=str(doc.path))
    return vehicle


def _service_speed(doc, service: Any) -> float:
    """The maximum operating speed [m/s] of a vehicle file's ``service`` section (NaN: not stated)."""
    if service is None:
        return math.nan
    if not isinstance(service, dict):
        raise InputError(f"{doc.where('service')}: 'service' must be a mapping, e.g. max_operating_speed_kmh: 350")
    for key in service:
        if key not in SERVICE_KEYS:
            near = difflib.get_close_matches(str(key), SERVICE_KEYS, n=1)
            hint = f" (did you mean '{near[0]}'?)" if near else f"; allowed: {', '.join(SERVICE_KEYS)}"
            raise InputError(f"{doc.where('service', key)}: service.{key}: unknown key{hint}")
    key = "max_operating_speed_kmh"
    if key not in service:
        return math.nan
    entry = service[key]
    where = doc.where("service", key)
    if isinstance(entry, dict):
        unknown = set(entry) - {"value", "source", "note"}
        if unknown:
            allowed = "allowed: value, source, note"
            raise InputError(f"{where}: service.{key}: unknown field(s) {sorted(unknown)}; {allowed}")
        if "value" not in entry:
            raise InputError(f"{where}: service.{key}: missing 'value'")
        entry = entry["value"]
    low, high = SERVICE_KEYS[key]
    if isinstance(entry, bool) or not isinstance(entry, (int, float)) or not math.isfinite(entry):
        raise InputError(f"{where}: service.{key}: must be a number of km/h, got {entry!r}")
    if not low <= entry <= high:
        raise InputError(f"{where}: service.{key}: must be within {low:g}-{high:g} km/h, got {entry:g}")
    return float(entry) * KMH


def vehicle_to_yaml_dict(vehicle: VehicleParameters) -> dict[str, Any]:
    """The YAML structure of a parameter set (values in the units of the keys)."""
    entries = {}
    for spec in PARAMETER_SPECS:
        prov = vehicle.provenance.get(spec.key, {})
        value = _tidy(getattr(vehicle, spec.attr) / spec.scale)
        if spec.integer:
            value = int(value)
        entries[spec.key] = {"value": value, "source": prov.get("source", "unspecified"), "note": prov.get("note", "")}
    out: dict[str, Any] = {"name": vehicle.name}
    out.update({k: v for k, v in vehicle.header.items()})
    out["parameters"] = entries
    return out


def vehicle_to_yaml_text(vehicle: VehicleParameters) -> str:
    """The vehicle file as text: header blocks, then one flow-style line per parameter."""
    import yaml

    data = vehicle_to_yaml_dict(vehicle)
    entries = data.pop("parameters")
    service = data.pop("service", None)
    lines = [
        "# wheelmaint vehicle parameter set. Units are in the key names; every entry names its source",
        "# (Table 1 / Section N of Dong & Cao 2024, calibrated, assumed, literature) and what it is.",
        "# Calibrated entries are rewritten by `wheelmaint calibrate`; edit the others freely.",
    ]
    lines.append(
        yaml.safe_dump(data, sort_keys=False, default_flow_style=False, width=1000, allow_unicode=True).rstrip()
    )
    if isinstance(service, dict):
        lines.append("service:")
        for key, entry in service.items():
            flow = yaml.safe_dump(entry, sort_keys=False, default_flow_style=True, width=10000, allow_unicode=True)
            lines.append(f"  {key}: {flow.strip()}")
    lines.append("parameters:")
    for key, entry in entries.items():
        flow = yaml.safe_dump(entry, sort_keys=False, default_flow_style=True, width=10000, allow_unicode=True).strip()
        lines.append(f"  {key}: {flow}")
    return "\n".join(lines) + "\n"

"""Vehicle parameter sets: schema, validation, presets and what-if overrides.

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

"""The fleet file: what a depot hands in (YAML, with wheelsets inline and/or in a CSV).

Every problem is an :class:`~wheelmaint.errors.InputError` naming the file, the line and the
field. Each key's kind, default, unit, range and reason are one table,
:data:`~wheelmaint.fleet.schema.FLEET_KEYS`, read by one validator
(:func:`~wheelmaint.fleet.schema.read_section`): numbers are checked as numbers (finite, positive
where they must be) and for physical plausibility (each key's :class:`~wheelmaint.ranges.Range`),
each range with its reason in the message. This module adds what needs more than one key: the vehicle
(its f2, its maximum speed), the wheel life, the speed profiles of the levels, the wheelsets
(:mod:`~wheelmaint.fleet.wheelsets`) and the trainsets the turning cycle names. A diameter outside the
wheel life is *not* an input error: the plan reports it (at or below the limit: replace).

Sections (README, "Fleet file"): vehicle, atlas, fixed frequency (value, value with its standard
deviation, or fitted from a roundness campaign), speed levels and how speed is held (uniform band
or speed profiles), wheel life, wear, turning cycle, fleet structure (trainset, car, bogie from
columns or from the id), risk thresholds, planning horizon, and the wheelsets.
"""

from __future__ import annotations

import datetime as dt
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import pandas as pd

from ..errors import InputError
from ..io.yamlio import YamlDocument, load_yaml
from ..laws.names import DEFAULT_WEAR_LAW
from ..parameters import VehicleParameters, load_vehicle
from ..units import ms_to_kmh
from . import economics, uncertainty
from .costs import Costs
from .defaults import (
    BOGIE_DIFFERENCE_MM,
    CAR_DIFFERENCE_MM,
    HORIZON_KM,
    LATHE_WHEELSETS_PER_VISIT,
    LIMIT_DIAMETER_MM,
    NEW_DIAMETER_MM,
    RADIUS_LOSS_MM_PER_10K_KM,
    REPROFILE_MARGIN_MM,
    ROUTINE_CUT_MM,
    SPEED_VARIATION_KMH,
    TURNING_INTERVAL_KM,
    UNSCHEDULED_WINDOW_KM,
    VISIT_EQUIVALENT_MM,
    RiskThresholds,
)
from .schema import (
    F2_RELATIVE,
    FLEET_KEYS,
    WHEEL_LIFE_MM,
    Key,
    Kind,
    as_mapping,
    check_keys,
    number,
    read_section,
    resolve_path,
    suggest,
)
from .speed import SpeedProfile, read_speed_histogram
from .wheelsets import (
    MAX_CSV_BYTES,
    NUMBER_FIELDS,
    STRUCTURE_COLUMNS,
    WHEELSET_COLUMNS,
    check_wheelsets,
    fleet_structure,
    inline_wheelsets,
    structure_label,
    table_wheelsets,
)

__all__ = [
    "Fleet",
    "TurningCycle",
    "FrequencyInput",
    "load_fleet",
    "WHEELSET_COLUMNS",
    "STRUCTURE_COLUMNS",
    "MAX_CSV_BYTES",
    "OUTPUTS",
    "parse_outputs",
    "structure_label",
]

#: The report outputs `wheelmaint plan` can write ("csv": plan, visits, turnings, risk, windows, trainsets, value.csv;
#: "html": plan.html; "xlsx": plan.xlsx; "png": life_chart.png); manifest.json is always written.
OUTPUTS = ("csv", "html", "xlsx", "png")
_TOP = Key("fleet file", Kind.SECTION, "The fleet file.", keys=FLEET_KEYS)  # for :meth:`Key.named`


@dataclass(frozen=True)
class TurningCycle:
    """The routine turning cycle.

    interval_km: routine turning interval [km]; cut_mm: diameter a routine turning removes, at
    least [mm]; next_km / next_date: per trainset, the km from now to (or the date of) the next
    scheduled turning (otherwise interval_km - km_since_reprofile of its most-run wheelset);
    bogie_difference_mm / car_difference_mm: the largest diameter differences allowed within a
    bogie and within a car after a turning [mm]; unscheduled_window_km: how long before the last
    safe km an unscheduled turning may be done [km]; lathe_wheelsets_per_visit: the most wheelsets
    one lathe shift of an off-schedule visit turns or replaces (more take consecutive shifts);
    visit_equivalent_mm: what the level choice counts one off-routine visit as [mm of diameter].
    """

    interval_km: float = TURNING_INTERVAL_KM
    cut_mm: float = ROUTINE_CUT_MM
    next_km: dict[str, float] = field(default_factory=dict)
    next_date: dict[str, dt.date] = field(default_factory=dict)
    bogie_difference_mm: float = BOGIE_DIFFERENCE_MM
    car_difference_mm: float = CAR_DIFFERENCE_MM
    unscheduled_window_km: float = UNSCHEDULED_WINDOW_KM
    lathe_wheelsets_per_visit: int = LATHE_WHEELSETS_PER_VISIT
    visit_equivalent_mm: float = VISIT_EQUIVALENT_MM


@dataclass(frozen=True)
class FrequencyInput:
    """What the fleet file says about the fixed frequency f2.

    value_hz: a measured f2 (None: the model's); sd_hz: its standard deviation (None: the stated
    model uncertainty, :data:`~wheelmaint.fleet.defaults.F2_MODEL_UNCERTAINTY` of f2); from_csv:
    a roundness campaign to fit f2 from when the plan runs.
    """

    value_hz: float | None = None
    sd_hz: float | None = None
    from_csv: Path | None = None

    @property
    def source(self) -> str:
        if self.from_csv is not None:
            return f"fitted from {self.from_csv.name}"
        return "measured" if self.value_hz is not None else "model"


@dataclass
class Fleet:
    """A validated fleet file. ``wheelsets`` has the columns id, diameter_mm, speed_kmh,
    km_since_reprofile, trainset, car, bogie, then any extra columns of the input (carried through
    to the reports). ``car`` and ``bogie`` are keys: tuples of the names they are made of,
    (trainset, car) and (trainset, car, bogie), or (trainset,) for a trainset without cars and (id,)
    for a wheelset without a bogie; :func:`structure_label` writes them as text for the reports."""

    path: Path
    vehicle: VehicleParameters
    speed_levels_kmh: tuple[float, ...]
    wheelsets: pd.DataFrame
    new_diameter_mm: float = NEW_DIAMETER_MM
    limit_diameter_mm: float = LIMIT_DIAMETER_MM
    radius_loss_mm_per_10k_km: float = RADIUS_LOSS_MM_PER_10K_KM
    speed_variation_kmh: float = SPEED_VARIATION_KMH
    frequency: FrequencyInput = field(default_factory=FrequencyInput)
    km_per_day: float | None = None
    start_date: dt.date | None = None
    risk: RiskThresholds = field(default_factory=RiskThresholds)
    horizon_km: float = HORIZON_KM
    reprofile_margin_mm: float = REPROFILE_MARGIN_MM
    input_files: tuple[Path, ...] = ()  # every file the fleet was read from (the manifest hashes them)
    wear_law: str = DEFAULT_WEAR_LAW
    #: the growth atlas to answer from: "shipped" (the one shipped for this parameter set, if any),
    #: a path, None (measure every curve) or "fast" (compute every curve by the linear-response solver)
    atlas: str | Path | None = "shipped"
    turning: TurningCycle = field(default_factory=TurningCycle)
    speed_profiles: dict[float, SpeedProfile] = field(default_factory=dict)
    measurements_csv: Path | None = None
    csv_dialect: str = "standard"
    #: the report outputs to write (:data:`OUTPUTS`; the fleet file's ``outputs``, default all)
    outputs: tuple[str, ...] = OUTPUTS
    structure_source: str = "columns"
    extra_columns: tuple[str, ...] = ()
    #: the parameter sets of risk.lateral_reading_weights by name (the fleet's own vehicle among them)
    lateral_readings: dict[str, VehicleParameters] = field(default_factory=dict)
    #: the fleet file's wheelset_defaults, and how many wheelsets took each (the plan notes them)
    wheelset_defaults: dict[str, float] = field(default_factory=dict)
    defaulted: dict[str, int] = field(default_factory=dict)
    #: issue 25 (fleet/economics.py): the prices, the turning policy, and each level's route demand
    costs: Costs = field(default_factory=Costs)
    policy: str = "rule"
    level_demand: dict[float, int] | None = None
    #: issue 26, item 4 (fleet/uncertainty.py): vehicle-file key -> its standard deviation [% of its value]
    vehicle_uncertainty: dict[str, float] = field(default_factory=dict)

    @property
    def fixed_frequency_hz(self) -> float | None:
        """The measured f2 [Hz] the file states, if any (fitted values are set by the planner)."""
        return self.frequency.value_hz

    @property
    def speed_profile(self) -> SpeedProfile:
        """The default speed profile (uniform +- speed_variation_kmh) for levels without their own."""
        return SpeedProfile.uniform(self.speed_variation_kmh)

    def diameter_drop_per_km(self) -> float:
        """Diameter natural wear removes per km [mm/km] (twice the radius loss)."""
        return 2.0 * self.radius_loss_mm_per_10k_km / 1e4

    def horizon_radial_wear_mm(self) -> float:
        """Radial wear over the plan's horizon [mm]: a growth rate [e-folds/mm] times this is the
        e-folds a polygon gains over the horizon (the risk thresholds' unit)."""
        return self.horizon_km * self.diameter_drop_per_km() / 2.0

    def horizon_high_efolds(self) -> float:
        """The e-folds over the horizon at which a polygon is high risk: the high threshold
        [e-folds/mm] times :meth:`horizon_radial_wear_mm` (what p_high counts)."""
        return self.risk.high_efolds_per_mm * self.horizon_radial_wear_mm()

    def profile_for(self, level_kmh: float) -> SpeedProfile:
        """How the running speed is distributed at ``level_kmh``."""
        return self.speed_profiles.get(float(level_kmh), self.speed_profile)


# --- the loader ----------------------------------------------------------------------------------


def _is_text_field(path: tuple) -> bool:
    """wheelsets[i].FIELD is text for every field but the numbers (ids are never numbers, dates or booleans)."""
    return len(path) == 3 and path[0] == "wheelsets" and path[2] not in NUMBER_FIELDS


def _has_text_keys(path: tuple) -> bool:
    """turning.next_km and turning.next_date are keyed by trainset names: text, as in the wheelsets."""
    return path in (("turning", "next_km"), ("turning", "next_date"))


def _read_file(path: Path, csv_dialect: str | None) -> tuple[YamlDocument, dict[str, Any]]:
    """The fleet file read and checked key by key against :data:`FLEET_KEYS` (defaults filled in)."""
    doc = load_yaml(path, what="fleet file", is_text=_is_text_field, keys_are_text=_has_text_keys)
    data = doc.data
    if not isinstance(data, dict):
        raise InputError(f"{path}: fleet file must be a mapping (vehicle, speed_levels_kmh, wheel, wear, wheelsets)")
    check_keys(doc, data, [k.name for k in FLEET_KEYS])
    for required in (k.name for k in FLEET_KEYS if k.required):
        if required not in data:
            raise InputError(f"{path}: missing key '{required}'")
    if not {"wheelsets", "wheelsets_csv", "wheelsets_xlsx"} & set(data):
        raise InputError(
            f"{path}: give 'wheelsets' (inline), 'wheelsets_csv' (a CSV file) or 'wheelsets_xlsx' (a workbook)"
        )
    values = read_section(doc, data, FLEET_KEYS)
    if csv_dialect is not None:
        values["csv_dialect"] = csv_dialect
    return doc, values


def load_fleet(path: str | Path, *, csv_dialect: str | None = None) -> Fleet:
    """Read and validate a fleet YAML (see the README, "Fleet file").

    Parameters
    ----------
    path : str or Path
        The fleet file.
    csv_dialect : str, optional
        "standard" or "eu": overrides the file's ``csv_dialect`` for the CSV files it names
        (wheelsets, measurements, speed histograms).

    Returns
    -------
    Fleet
        The validated fleet.
    """
    path = Path(path)
    doc, values = _read_file(path, csv_dialect)
    vehicle = _load_fleet_vehicle(doc, values["vehicle"])
    levels_kmh = values["speed_levels_kmh"]
    _check_max_speed(doc, levels_kmh, vehicle, _max_speed(doc, values.get("max_operating_speed_kmh"), vehicle))
    wheel, wear, planning = values["wheel"], values["wear"], values["planning"]
    _check_wheel_life(doc, wheel["new_diameter_mm"], wheel["limit_diameter_mm"])
    risk, readings = _risk(doc, values["risk"], vehicle)
    frequency = _frequency(doc, values, vehicle)
    inputs = [path]
    profiles = _speed_profiles(doc, doc.data.get("speed_profile"), levels_kmh, values["csv_dialect"], inputs)
    measurements = values.get("measurements_csv")
    if measurements is not None:
        inputs.append(measurements)
    defaults = values["wheelset_defaults"]
    wheelsets, source, turning = _wheelsets(doc, values, inputs)
    defaulted = {key: int(wheelsets[f"_default_{key}"].fillna(False).astype(bool).sum()) for key in defaults}
    wheelsets = wheelsets.drop(columns=[c for c in wheelsets.columns if c.startswith("_default_")])
    extra = tuple(c for c in wheelsets.columns if c not in WHEELSET_COLUMNS + STRUCTURE_COLUMNS + ("_where",))
    demand = economics.route_demand_of(doc)
    economics.check_demand(doc, demand, int(wheelsets["trainset"].nunique()))
    spread = values.get("vehicle_uncertainty") or {}
    uncertainty.check_vehicle_uncertainty(doc, spread, vehicle, readings)
    return Fleet(
        path=path,
        vehicle=vehicle,
        speed_levels_kmh=levels_kmh,
        wheelsets=wheelsets.drop(columns=["_where"]),
        new_diameter_mm=wheel["new_diameter_mm"],
        limit_diameter_mm=wheel["limit_diameter_mm"],
        radius_loss_mm_per_10k_km=wear["radius_loss_mm_per_10k_km"],
        speed_variation_kmh=values["speed_variation_kmh"],
        frequency=frequency,
        km_per_day=wear.get("km_per_day"),
        start_date=wear.get("start_date"),
        risk=risk,
        lateral_readings=readings,
        horizon_km=planning["horizon_km"],
        reprofile_margin_mm=planning["reprofile_margin_mm"],
        input_files=tuple(inputs),
        wear_law=str(wear["law"]),
        atlas=values["atlas"],
        turning=turning,
        speed_profiles=profiles,
        measurements_csv=measurements,
        csv_dialect=values["csv_dialect"],
        outputs=parse_outputs(values.get("outputs", list(OUTPUTS)), doc.where("outputs")),
        structure_source=source,
        extra_columns=extra,
        wheelset_defaults=defaults,
        defaulted=defaulted,
        costs=values.get("costs") or Costs(),
        policy=values.get("policy") or economics.DEFAULT_POLICY,
        level_demand=demand,
        vehicle_uncertainty=spread,
    )


def _wheelsets(doc: YamlDocument, values: dict[str, Any], inputs: list[Path]) -> tuple[pd.DataFrame, str, TurningCycle]:
    """The wheelsets of every source the file names, with their structure, checked against the levels, the
    wheel and the turning cycle's trainsets; the structure's source; the turning cycle."""
    defaults, dialect = values["wheelset_defaults"], values["csv_dialect"]
    frames: list[pd.DataFrame] = []
    if "wheelsets" in values:
        frames.append(inline_wheelsets(doc, values["wheelsets"], defaults))
    if "wheelsets_csv" in values:
        frames.append(table_wheelsets(values["wheelsets_csv"], dialect, defaults))
        inputs.append(values["wheelsets_csv"])
    if "wheelsets_xlsx" in values:
        resolved, sheet = _workbook_spec(doc, values["wheelsets_xlsx"])
        frames.append(table_wheelsets(resolved, dialect, defaults, sheet))
        inputs.append(resolved)
    wheelsets = pd.concat(frames, ignore_index=True) if len(frames) > 1 else frames[0]
    if wheelsets.empty:
        raise InputError(f"{doc.where('wheelsets')}: the fleet has no wheelsets")
    wheelsets, source = fleet_structure(doc, values["structure"], wheelsets)
    check_wheelsets(doc, wheelsets, values["speed_levels_kmh"], values["wheel"]["new_diameter_mm"])
    turning = _turning(doc, values["turning"])
    _check_turning_trainsets(doc, turning, wheelsets)
    return wheelsets, source, turning


def _workbook_spec(doc: YamlDocument, value: Any) -> tuple[Path, str | None]:
    """``wheelsets_xlsx: FILE`` or ``wheelsets_xlsx: {file: FILE, sheet: NAME}``."""
    if not isinstance(value, dict):
        return resolve_path(doc, value, "wheelsets_xlsx"), None
    keys = _TOP.named("wheelsets_xlsx").keys
    check_keys(doc, value, [k.name for k in keys], "wheelsets_xlsx")
    if "file" not in value:
        raise InputError(f"{doc.where('wheelsets_xlsx')}: wheelsets_xlsx needs 'file' (and optionally 'sheet')")
    sheet = value.get("sheet")
    if sheet is not None and (isinstance(sheet, bool) or not isinstance(sheet, str | int)):
        raise InputError(f"{doc.where('wheelsets_xlsx', 'sheet')}: wheelsets_xlsx.sheet must be a sheet name")
    workbook = read_section(doc, {"file": value["file"]}, keys, "wheelsets_xlsx")["file"]
    return workbook, None if sheet is None else str(sheet)


def parse_outputs(value: Any, where: str) -> tuple[str, ...]:
    """The report outputs chosen by ``value``: a list (or comma-separated text) of :data:`OUTPUTS`, or
    "all"; returned in the order of :data:`OUTPUTS`. ``where`` names the file and line (or option) in
    the error."""
    items = value.split(",") if isinstance(value, str) else value
    if not isinstance(items, list | tuple) or not items or not all(isinstance(v, str) for v in items):
        raise InputError(f"{where}: outputs must be a list of {', '.join(OUTPUTS)} (or 'all')")
    chosen = {v.strip().lower() for v in items}
    if "all" in chosen:
        return OUTPUTS
    unknown = sorted(chosen - set(OUTPUTS))
    if unknown:
        raise InputError(f"{where}: unknown output {unknown[0]!r}; outputs are {', '.join(OUTPUTS)} (or 'all')")
    return tuple(o for o in OUTPUTS if o in chosen)


def _max_speed(doc: YamlDocument, value: float | None, vehicle: VehicleParameters) -> tuple[float, str] | None:
    """The fleet's maximum operating speed [km/h] and its source (None: none stated).

    The vehicle file's ``service.max_operating_speed_kmh`` is the vehicle's; the fleet file's
    ``max_operating_speed_kmh`` (``value``, read by the schema) may state a lower one (a line's or an
    operator's limit), or one for a vehicle file that states none, never a higher one than the vehicle's."""
    top = vehicle.max_operating_speed
    own = round(float(ms_to_kmh(top)), 9) if math.isfinite(top) else None
    if value is None:
        return None if own is None else (own, f"the {vehicle.name} vehicle file's service.max_operating_speed_kmh")
    if own is not None and value > own + 1e-9:
        raise InputError(
            f"{doc.where('max_operating_speed_kmh')}: max_operating_speed_kmh = {value:g} km/h is above the "
            f"{vehicle.name} vehicle's maximum operating speed of {own:g} km/h (its vehicle file's "
            "service.max_operating_speed_kmh); the fleet file may only lower it"
        )
    return value, "the fleet file's max_operating_speed_kmh"


def _check_max_speed(doc: YamlDocument, levels_kmh, vehicle: VehicleParameters, top) -> None:
    """A level above the maximum operating speed is refused: the plan may not recommend it."""
    if top is None:
        return
    for i, level in enumerate(levels_kmh):
        if level > top[0] + 1e-9:
            raise InputError(
                f"{doc.where('speed_levels_kmh', i)}: speed_levels_kmh.{i} = {level:g} km/h is above the "
                f"{vehicle.name} maximum operating speed of {top[0]:g} km/h ({top[1]})"
            )


def _check_wheel_life(doc: YamlDocument, new_mm: float, limit_mm: float) -> None:
    if not limit_mm < new_mm:
        raise InputError(
            f"{doc.where('wheel', 'limit_diameter_mm')}: wheel.limit_diameter_mm ({limit_mm:g}) must be "
            f"below wheel.new_diameter_mm ({new_mm:g})"
        )
    WHEEL_LIFE_MM.check(doc.where("wheel", "limit_diameter_mm"), "the wheel life (new - limit, mm)", new_mm - limit_mm)


def _risk(doc: YamlDocument, data: dict, vehicle: VehicleParameters) -> tuple[RiskThresholds, dict]:
    """The risk section (read by the schema) as thresholds, with the readings of lateral_reading_weights."""
    if data["medium_efolds_per_mm"] > data["high_efolds_per_mm"]:
        raise InputError(f"{doc.where('risk')}: risk.medium_efolds_per_mm must not exceed risk.high_efolds_per_mm")
    weights = data.get("wear_law_weights")
    if weights is not None and not sum(weights.values()) > 0:
        raise InputError(f"{doc.where('risk', 'wear_law_weights')}: risk.wear_law_weights must not all be zero")
    reading_weights, readings = _reading_weights(doc, data.get("lateral_reading_weights"), vehicle)
    thresholds = RiskThresholds(
        high_efolds_per_mm=data["high_efolds_per_mm"],
        medium_efolds_per_mm=data["medium_efolds_per_mm"],
        reference_polygon_um=data["reference_polygon_um"],
        high_probability=data["high_probability"],
        measured_polygon_db=data["measured_polygon_db"],
        wear_law_weights=weights,
        lateral_reading_weights=reading_weights,
    )
    return thresholds, readings


#: What a reading of the lateral modal mass may change against the fleet's vehicle: the mass and the
#: parameters calibrated under it (ky to f2, cy and psi to the band; docs/decisions.md).
READING_KEYS = ("lateral_modal_mass_kg", "lateral_stiffness_MN_per_m", "lateral_damping_kNs_per_m", "yaw_angle_deg")


def _reading_weights(
    doc: YamlDocument, given: dict[str, float] | None, vehicle: VehicleParameters
) -> tuple[dict[str, float] | None, dict[str, VehicleParameters]]:
    """risk.lateral_reading_weights: {preset or vehicle file: weight} (weights read by the schema) ->
    (weights by parameter-set name, the parameter sets by name). Each must be the fleet's vehicle but
    for :data:`READING_KEYS`."""
    if given is None:
        return None, {}
    where = doc.where("risk", "lateral_reading_weights")
    weights: dict[str, float] = {}
    readings: dict[str, VehicleParameters] = {}
    own = vehicle.yaml_values()
    for text, weight in given.items():
        item = doc.where("risk", "lateral_reading_weights", text)
        try:
            reading = (
                vehicle
                if text == vehicle.name
                else load_vehicle(doc.path.parent / text if text.endswith((".yaml", ".yml")) else text)
            )
        except InputError as exc:
            raise InputError(f"{item}: risk.lateral_reading_weights: {exc}") from None
        other = reading.yaml_values()
        differ = [k for k in own if k not in READING_KEYS and own[k] != other[k]]
        if differ:
            raise InputError(
                f"{item}: risk.lateral_reading_weights: '{text}' differs from the fleet's vehicle '{vehicle.name}' in "
                f"{', '.join(differ)}; a reading may differ only in {', '.join(READING_KEYS)}"
            )
        name = vehicle.name if reading.digest() == vehicle.digest() else reading.name
        if name in weights:
            raise InputError(f"{item}: risk.lateral_reading_weights: '{name}' is given twice")
        weights[name] = weight
        readings[name] = reading
    if not weights.get(vehicle.name, 0.0) > 0:
        raise InputError(
            f"{where}: risk.lateral_reading_weights must give the fleet's vehicle '{vehicle.name}' a weight above "
            "zero (its curves are the plan's nominal scenario; set vehicle: to the reading you hold likeliest)"
        )
    return weights, readings


def _frequency(doc: YamlDocument, values: dict[str, Any], vehicle: VehicleParameters) -> FrequencyInput:
    given = values.get("fixed_frequency_hz")
    source = values.get("fixed_frequency_from")
    if given is not None and source is not None:
        raise InputError(
            f"{doc.where('fixed_frequency_from')}: give fixed_frequency_hz or fixed_frequency_from, not both"
        )
    if source is not None:
        return FrequencyInput(from_csv=source)
    if given is None:
        return FrequencyInput()
    sd = None
    if isinstance(given, dict):
        if "value" not in given:
            check_keys(doc, given, [k.name for k in _TOP.named("fixed_frequency_hz").keys], "fixed_frequency_hz")
            raise InputError(f"{doc.where('fixed_frequency_hz')}: fixed_frequency_hz needs a 'value' (and 'sd_hz')")
        spec = read_section(doc, given, _TOP.named("fixed_frequency_hz").keys, "fixed_frequency_hz")
        value, sd = spec["value"], spec.get("sd_hz")
        where = doc.where("fixed_frequency_hz", "value")
    else:
        value = number(doc, given, "fixed_frequency_hz")
        where = doc.where("fixed_frequency_hz")
    model = _model_f2(vehicle)
    if not F2_RELATIVE.scaled(model).contains(value):
        raise InputError(
            f"{where}: fixed_frequency_hz = {value:g} Hz is not plausible for '{vehicle.name}' (model "
            f"f2 {model:.1f} Hz; {F2_RELATIVE.why})"
        )
    return FrequencyInput(value_hz=value, sd_hz=sd)


def _model_f2(vehicle: VehicleParameters) -> float:
    from ..atlas.linear import cached_hopf_band, cached_lateral_mode

    band = cached_hopf_band(vehicle)
    speed = band.peak_speed_ms if band is not None else 83.33
    return cached_lateral_mode(vehicle, speed)[0]


def _turning(doc: YamlDocument, data: dict[str, Any]) -> TurningCycle:
    """The turning section (read by the schema) as a :class:`TurningCycle`."""
    both = set(data["next_km"]) & set(data["next_date"])
    if both:
        name = sorted(both)[0]
        raise InputError(f"{doc.where('turning', 'next_date', name)}: trainset '{name}' has both next_km and next_date")
    return TurningCycle(**data)


def _check_turning_trainsets(doc: YamlDocument, turning: TurningCycle, wheelsets: pd.DataFrame) -> None:
    known = set(wheelsets["trainset"])
    for key, mapping in (("next_km", turning.next_km), ("next_date", turning.next_date)):
        for name in mapping:
            if name not in known:
                raise InputError(
                    f"{doc.where('turning', key, name)}: turning.{key} names trainset '{name}', which has "
                    f"no wheelset{suggest(name, sorted(known))}"
                )


def _speed_profiles(doc, value, levels, dialect, inputs: list[Path]) -> dict[float, SpeedProfile]:
    """speed_profile: {LEVEL or 'default': {uniform_kmh | sd_kmh | histogram_csv}}."""
    if value is None:
        return {}
    data = as_mapping(doc, value, "speed_profile")
    out: dict[float, SpeedProfile] = {}
    default = None
    for key, spec in data.items():
        path = ("speed_profile", key)
        if key == "default":
            level = None
        else:
            level = number(doc, key, *path)
            if level not in levels:
                raise InputError(
                    f"{doc.where(*path)}: speed_profile {key} is not one of speed_levels_kmh {list(levels)}"
                )
        profile = _one_profile(doc, as_mapping(doc, spec, *path), path, level, dialect, inputs)
        if level is None:
            default = profile
        else:
            out[level] = profile
    if default is not None:
        for level in levels:
            out.setdefault(level, default)  # offsets are relative to the level: one profile serves every level
    return out


def _one_profile(doc, spec: dict, path, level, dialect, inputs: list[Path]) -> SpeedProfile:
    keys = _TOP.named("speed_profile").keys
    check_keys(doc, spec, [k.name for k in keys], *path)
    if len(spec) != 1:
        raise InputError(
            f"{doc.where(*path)}: {'.'.join(map(str, path))} needs exactly one of {', '.join(k.name for k in keys)}"
        )
    ((kind, raw),) = read_section(doc, spec, keys, *path).items()
    if kind == "histogram_csv":
        if level is None:
            raise InputError(f"{doc.where(*path, kind)}: a speed histogram belongs to one level, not 'default'")
        inputs.append(raw)
        return read_speed_histogram(raw, level, dialect)
    return SpeedProfile.uniform(raw) if kind == "uniform_kmh" else SpeedProfile.normal(raw)


def _load_fleet_vehicle(doc: YamlDocument, value: Any) -> VehicleParameters:
    if not isinstance(value, str):
        raise InputError(f"{doc.where('vehicle')}: vehicle must be a preset name or a vehicle YAML path")
    candidate = doc.path.parent / value
    try:
        return load_vehicle(candidate if value.endswith((".yaml", ".yml")) else value)
    except InputError as exc:
        raise InputError(f"{doc.where('vehicle')}: vehicle: {exc}") from None

"""The fleet file: what a depot hands in (YAML, with wheelsets inline and/or in a CSV).

Every problem is an :class:`~wheelmaint.errors.InputError` naming the file, the line and the
field. Values are checked twice: as numbers (finite, positive where they must be), and for
physical plausibility (:data:`PLAUSIBLE`), each range with its reason in the message. A diameter
outside the wheel life is *not* an input error: the plan reports it (at or below the limit:
replace).

Sections (README, "Fleet file"): vehicle, atlas, fixed frequency (value, value with its standard
deviation, or fitted from a roundness campaign), speed levels and how speed is held (uniform band
or speed profiles), wheel life, wear, turning cycle, fleet structure (trainset, car, bogie from
columns or from the id), risk thresholds, planning horizon, and the wheelsets.
"""

from __future__ import annotations

import datetime as dt
import difflib
import math
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from ..errors import InputError
from ..io.csvread import CSV_DIALECTS, CsvTable, parse_numbers, read_csv_table
from ..io.text import cell_problem, id_problem
from ..io.xlsxread import is_workbook, read_sheet_table
from ..io.yamlio import YamlDocument, load_yaml
from ..laws.wear import DEFAULT_WEAR_LAW, WEAR_LAWS
from ..parameters import VehicleParameters, load_vehicle
from ..units import ms_to_kmh
from .costs import Costs
from .defaults import (
    BOGIE_DIFFERENCE_MM,
    CAR_DIFFERENCE_MM,
    HIGH_PROBABILITY,
    HORIZON_KM,
    LATHE_WHEELSETS_PER_VISIT,
    LIMIT_DIAMETER_MM,
    MEASURED_POLYGON_DB,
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
from .speed import SpeedProfile

__all__ = [
    "Fleet",
    "TurningCycle",
    "FrequencyInput",
    "load_fleet",
    "WHEELSET_COLUMNS",
    "STRUCTURE_COLUMNS",
    "MAX_CSV_BYTES",
    "PLAUSIBLE",
    "structure_label",
]

WHEELSET_COLUMNS = ("id", "diameter_mm", "speed_kmh", "km_since_reprofile")
STRUCTURE_COLUMNS = ("trainset", "car", "bogie")
TOP_KEYS = (
    "name",
    "description",
    "vehicle",
    "atlas",
    "fixed_frequency_hz",
    "fixed_frequency_from",
    "measurements_csv",
    "speed_levels_kmh",
    "speed_variation_kmh",
    "speed_profile",
    "wheel",
    "wear",
    "turning",
    "structure",
    "risk",
    "planning",
    "csv_dialect",
    "outputs",
    "wheelsets",
    "wheelsets_csv",
    "wheelsets_xlsx",
    "wheelset_defaults",
    "max_operating_speed_kmh",
    "costs",  # issue 25: prices (fleet/economics.py)
    "policy",  # issue 25: rule | optimal | routine
)
#: The report outputs `wheelmaint plan` can write ("csv": plan, visits, turnings, risk, windows, trainsets, value.csv;
#: "html": plan.html; "xlsx": plan.xlsx; "png": life_chart.png); manifest.json is always written.
OUTPUTS = ("csv", "html", "xlsx", "png")
#: Wheelset fields a fleet file may give a fleet-wide default for (``wheelset_defaults``), where its
#: maintenance system really lacks them: the plan notes every wheelset that took it.
WHEELSET_DEFAULT_KEYS = ("km_since_reprofile",)
WHEEL_KEYS = ("new_diameter_mm", "limit_diameter_mm")
WEAR_KEYS = ("radius_loss_mm_per_10k_km", "km_per_day", "start_date", "law")
TURNING_KEYS = (
    "interval_km",
    "cut_mm",
    "next_km",
    "next_date",
    "bogie_difference_mm",
    "car_difference_mm",
    "unscheduled_window_km",
    "lathe_wheelsets_per_visit",
    "visit_equivalent_mm",
)
STRUCTURE_KEYS = ("id_pattern", "axles_per_bogie")
RISK_KEYS = (
    "high_efolds_per_mm",
    "medium_efolds_per_mm",
    "reference_polygon_um",
    "high_probability",
    "measured_polygon_db",
    "wear_law_weights",
    "lateral_reading_weights",
)
PLANNING_KEYS = ("horizon_km", "reprofile_margin_mm")
PROFILE_KEYS = ("uniform_kmh", "sd_kmh", "histogram_csv")
MAX_CSV_BYTES = 500_000_000

#: How far above wheel.new_diameter_mm a wheelset may be [mm]: a new wheel is within a few tenths of its
#: nominal diameter; 2 mm also leaves room for a nominal diameter rounded down in the fleet file.
NEW_WHEEL_TOLERANCE_MM = 2.0
#: Physically meaningful ranges: (low, high, why). A value outside is refused at load time.
PLAUSIBLE: dict[str, tuple[float, float, str]] = {
    "speed_kmh": (20.0, 450.0, "high-speed service runs between 20 and 450 km/h"),
    "diameter_mm": (300.0, 1500.0, "railway wheels are 300-1500 mm in diameter"),
    # wheels lose 60-90 mm of diameter over their life (CRH3: 920 -> 830); 200 mm leaves a wide margin
    "wheel_life_mm": (0.0, 200.0, "a wheel loses at most 200 mm of diameter between new and limit: no rim is thicker"),
    "radius_loss_mm_per_10k_km": (0.001, 1.0, "tread wear is 0.001-1 mm of radius per 10,000 km"),
    "cut_mm": (0.1, 30.0, "a turning removes 0.1-30 mm of diameter"),
    "interval_km": (5_000.0, 2_000_000.0, "wheels are turned every 5,000-2,000,000 km"),
    "horizon_km": (1_000.0, 5_000_000.0, "a plan looks 1,000-5,000,000 km ahead"),
    "km_per_day": (1.0, 10_000.0, "a trainset runs 1-10,000 km a day"),
    "km_since_reprofile": (0.0, 5_000_000.0, "at most 5,000,000 km since a turning"),
    "difference_mm": (0.0, 50.0, "diameter differences within a bogie or car of 0-50 mm"),
    "f2_relative": (0.8, 1.2, "a measured f2 within +-20 % of the model's, else the vehicle file is the wrong one"),
    "sd_hz": (0.0, 50.0, "an f2 standard deviation of 0-50 Hz"),
    "speed_sd_kmh": (0.0, 30.0, "a speed spread of 0-30 km/h about the level"),
}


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
    #: a path, or None (measure every curve)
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

    def profile_for(self, level_kmh: float) -> SpeedProfile:
        """How the running speed is distributed at ``level_kmh``."""
        return self.speed_profiles.get(float(level_kmh), self.speed_profile)


# --- helpers -------------------------------------------------------------------------------------


def _suggest(key: str, allowed) -> str:
    near = difflib.get_close_matches(str(key), list(allowed), n=1)
    return f" (did you mean '{near[0]}'?)" if near else f"; allowed: {', '.join(map(str, allowed))}"


_MOVED = {("wear", "reprofile_cut_mm"): "turning.cut_mm"}


def _check_keys(doc: YamlDocument, mapping: dict, allowed, *path) -> None:
    for key in mapping:
        if key not in allowed:
            dotted = ".".join(map(str, path + (key,)))
            moved = _MOVED.get(tuple(path) + (key,))
            hint = f" (it is now {moved})" if moved else _suggest(key, allowed)
            raise InputError(f"{doc.where(*path, key)}: unknown key '{dotted}'{hint}")


def _number(doc: YamlDocument, value: Any, *path, positive: bool = True, allow_zero: bool = False) -> float:
    name = ".".join(str(p) for p in path)
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise InputError(f"{doc.where(*path)}: {name} must be a number, got {value!r}")
    try:
        number = float(value)
    except OverflowError:
        raise InputError(f"{doc.where(*path)}: {name} is out of range") from None
    if not math.isfinite(number):
        raise InputError(f"{doc.where(*path)}: {name} must be finite, got {value!r}")
    if positive and not (number > 0 or (allow_zero and number == 0)):
        raise InputError(f"{doc.where(*path)}: {name} must be {'>= 0' if allow_zero else '> 0'}, got {value!r}")
    return number


def _plausible(where: str, name: str, value: float, kind: str, *, scale: float = 1.0) -> float:
    low, high, why = PLAUSIBLE[kind]
    if not (low * scale <= value <= high * scale):
        raise InputError(f"{where}: {name} = {value:g} is not plausible ({why})")
    return value


def _mapping(doc: YamlDocument, value: Any, *path) -> dict:
    if value is None:
        return {}
    if not isinstance(value, dict):
        raise InputError(f"{doc.where(*path)}: {'.'.join(map(str, path))} must be a mapping")
    return value


def _resolve(doc: YamlDocument, value: Any, *path) -> Path:
    if not isinstance(value, str) or not value.strip():
        raise InputError(f"{doc.where(*path)}: {'.'.join(map(str, path))} must be a file path")
    candidate = Path(value)
    return candidate if candidate.is_absolute() else (doc.path.parent / candidate).resolve()


def _date(doc: YamlDocument, value: Any, *path) -> dt.date:
    if isinstance(value, dt.datetime):
        return value.date()
    if isinstance(value, dt.date):
        return value
    try:
        return dt.date.fromisoformat(str(value))
    except ValueError:
        name = ".".join(map(str, path))
        raise InputError(f"{doc.where(*path)}: {name} must be a date like 2026-12-01, got {value!r}") from None


# --- the loader ----------------------------------------------------------------------------------

#: Inline wheelset fields read as numbers; every other field (id, trainset, car, bogie, a depot's own
#: columns) is text, read as the exact characters written.
_NUMBER_FIELDS = ("diameter_mm", "speed_kmh", "km_since_reprofile")


def _is_text_field(path: tuple) -> bool:
    """wheelsets[i].FIELD is text for every field but the numbers (ids are never numbers, dates or booleans)."""
    return len(path) == 3 and path[0] == "wheelsets" and path[2] not in _NUMBER_FIELDS


def _has_text_keys(path: tuple) -> bool:
    """turning.next_km and turning.next_date are keyed by trainset names: text, as in the wheelsets."""
    return path in (("turning", "next_km"), ("turning", "next_date"))


def load_fleet(path: str | Path, *, csv_dialect: str | None = None) -> Fleet:
    """Read and validate a fleet YAML (see the README, "Fleet file").

    ``csv_dialect`` ("standard" or "eu") overrides the file's ``csv_dialect`` for the CSV files it
    names (wheelsets, measurements, speed histograms).
    """
    path = Path(path)
    doc = load_yaml(path, what="fleet file", is_text=_is_text_field, keys_are_text=_has_text_keys)
    data = doc.data
    if not isinstance(data, dict):
        raise InputError(f"{path}: fleet file must be a mapping (vehicle, speed_levels_kmh, wheel, wear, wheelsets)")
    _check_keys(doc, data, TOP_KEYS)
    for required in ("speed_levels_kmh", "wheel", "wear"):
        if required not in data:
            raise InputError(f"{path}: missing key '{required}'")
    if not {"wheelsets", "wheelsets_csv", "wheelsets_xlsx"} & set(data):
        raise InputError(
            f"{path}: give 'wheelsets' (inline), 'wheelsets_csv' (a CSV file) or 'wheelsets_xlsx' (a workbook)"
        )
    dialect = csv_dialect or data.get("csv_dialect", "standard")
    if dialect not in CSV_DIALECTS:
        raise InputError(f"{doc.where('csv_dialect')}: csv_dialect must be one of {', '.join(CSV_DIALECTS)}")

    vehicle = _load_fleet_vehicle(doc, data.get("vehicle", "crh3"))
    from . import economics  # here, not at the top: economics reads with this module's helpers

    levels_kmh, demand = economics.levels_and_demand(doc, data["speed_levels_kmh"], _levels)
    max_speed = _max_speed(doc, data, vehicle)
    _check_max_speed(doc, levels_kmh, vehicle, max_speed)
    new_mm, limit_mm = _wheel(doc, _mapping(doc, data["wheel"], "wheel"))
    wear = _mapping(doc, data["wear"], "wear")
    _check_keys(doc, wear, WEAR_KEYS, "wear")
    if "radius_loss_mm_per_10k_km" not in wear:
        raise InputError(f"{doc.where('wear')}: missing key 'wear.radius_loss_mm_per_10k_km'")
    rate = _number(doc, wear["radius_loss_mm_per_10k_km"], "wear", "radius_loss_mm_per_10k_km")
    _plausible(
        doc.where("wear", "radius_loss_mm_per_10k_km"),
        "wear.radius_loss_mm_per_10k_km",
        rate,
        "radius_loss_mm_per_10k_km",
    )
    km_per_day = None
    if "km_per_day" in wear:
        km_per_day = _number(doc, wear["km_per_day"], "wear", "km_per_day")
        _plausible(doc.where("wear", "km_per_day"), "wear.km_per_day", km_per_day, "km_per_day")
    start = _date(doc, wear["start_date"], "wear", "start_date") if "start_date" in wear else None
    law = wear.get("law", DEFAULT_WEAR_LAW)
    if law not in WEAR_LAWS:
        raise InputError(f"{doc.where('wear', 'law')}: wear.law must be one of {', '.join(WEAR_LAWS)}, got {law!r}")

    risk, readings = _risk(doc, _mapping(doc, data.get("risk"), "risk"), vehicle)
    planning = _mapping(doc, data.get("planning"), "planning")
    _check_keys(doc, planning, PLANNING_KEYS, "planning")
    horizon = _number(doc, planning.get("horizon_km", HORIZON_KM), "planning", "horizon_km")
    _plausible(doc.where("planning", "horizon_km"), "planning.horizon_km", horizon, "horizon_km")
    margin = _number(
        doc,
        planning.get("reprofile_margin_mm", REPROFILE_MARGIN_MM),
        "planning",
        "reprofile_margin_mm",
        allow_zero=True,
    )
    variation = _number(
        doc, data.get("speed_variation_kmh", SPEED_VARIATION_KMH), "speed_variation_kmh", allow_zero=True
    )
    _plausible(doc.where("speed_variation_kmh"), "speed_variation_kmh", variation, "speed_sd_kmh")
    frequency = _frequency(doc, data, vehicle)
    turning = _turning(doc, _mapping(doc, data.get("turning"), "turning"))
    atlas = _atlas_choice(doc, data.get("atlas", "shipped"))
    inputs = [path]
    profiles = _speed_profiles(doc, data.get("speed_profile"), levels_kmh, dialect, inputs)
    measurements = _resolve(doc, data["measurements_csv"], "measurements_csv") if "measurements_csv" in data else None
    if measurements is not None:
        inputs.append(measurements)

    defaults = _wheelset_defaults(doc, data.get("wheelset_defaults"))
    frames: list[pd.DataFrame] = []
    if "wheelsets" in data:
        frames.append(_inline_wheelsets(doc, data["wheelsets"], defaults))
    if "wheelsets_csv" in data:
        resolved = _resolve(doc, data["wheelsets_csv"], "wheelsets_csv")
        frames.append(_csv_wheelsets(resolved, dialect, defaults))
        inputs.append(resolved)
    if "wheelsets_xlsx" in data:
        resolved, sheet = _workbook_spec(doc, data["wheelsets_xlsx"])
        frames.append(_csv_wheelsets(resolved, dialect, defaults, sheet))
        inputs.append(resolved)
    wheelsets = pd.concat(frames, ignore_index=True) if len(frames) > 1 else frames[0]
    if wheelsets.empty:
        raise InputError(f"{doc.where('wheelsets')}: the fleet has no wheelsets")
    structure = _mapping(doc, data.get("structure"), "structure")
    wheelsets, source = _structure(doc, structure, wheelsets)
    _check_wheelsets(doc, wheelsets, levels_kmh)
    _check_above_new(wheelsets, new_mm)
    defaulted = {key: int(wheelsets[f"_default_{key}"].fillna(False).astype(bool).sum()) for key in defaults}
    wheelsets = wheelsets.drop(columns=[c for c in wheelsets.columns if c.startswith("_default_")])
    extra = tuple(c for c in wheelsets.columns if c not in WHEELSET_COLUMNS + STRUCTURE_COLUMNS + ("_where",))
    wheelsets = wheelsets.drop(columns=["_where"])
    _check_turning_trainsets(doc, turning, wheelsets)
    economics.check_demand(doc, demand, int(wheelsets["trainset"].nunique()))
    return Fleet(
        path=path,
        vehicle=vehicle,
        speed_levels_kmh=levels_kmh,
        wheelsets=wheelsets,
        new_diameter_mm=new_mm,
        limit_diameter_mm=limit_mm,
        radius_loss_mm_per_10k_km=rate,
        speed_variation_kmh=variation,
        frequency=frequency,
        km_per_day=km_per_day,
        start_date=start,
        risk=risk,
        lateral_readings=readings,
        horizon_km=horizon,
        reprofile_margin_mm=margin,
        input_files=tuple(inputs),
        wear_law=str(law),
        atlas=atlas,
        turning=turning,
        speed_profiles=profiles,
        measurements_csv=measurements,
        csv_dialect=dialect,
        outputs=parse_outputs(data.get("outputs", list(OUTPUTS)), doc.where("outputs")),
        structure_source=source,
        extra_columns=extra,
        wheelset_defaults=defaults,
        defaulted=defaulted,
        costs=economics.costs_from_mapping(doc, data.get("costs")),
        policy=economics.policy_from_value(doc, data.get("policy")),
        level_demand=demand,
    )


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


def _levels(doc: YamlDocument, levels: Any) -> tuple[float, ...]:
    if not isinstance(levels, list) or not levels:
        raise InputError(
            f"{doc.where('speed_levels_kmh')}: speed_levels_kmh must be a non-empty list of speeds, e.g. [300, 250]"
        )
    values = tuple(_number(doc, v, "speed_levels_kmh", i) for i, v in enumerate(levels))
    for i, v in enumerate(values):
        _plausible(doc.where("speed_levels_kmh", i), f"speed_levels_kmh.{i}", v, "speed_kmh")
    if len(set(values)) != len(values):
        raise InputError(f"{doc.where('speed_levels_kmh')}: speed_levels_kmh lists a level twice")
    return values


def _max_speed(doc: YamlDocument, data: dict, vehicle: VehicleParameters) -> tuple[float, str] | None:
    """The fleet's maximum operating speed [km/h] and its source (None: none stated).

    The vehicle file's ``service.max_operating_speed_kmh`` is the vehicle's; the fleet file's
    ``max_operating_speed_kmh`` may state a lower one (a line's or an operator's limit), or one for a
    vehicle file that states none, never a higher one than the vehicle's."""
    top = vehicle.max_operating_speed
    own = round(float(ms_to_kmh(top)), 9) if math.isfinite(top) else None
    if "max_operating_speed_kmh" not in data:
        return None if own is None else (own, f"the {vehicle.name} vehicle file's service.max_operating_speed_kmh")
    where = doc.where("max_operating_speed_kmh")
    value = _number(doc, data["max_operating_speed_kmh"], "max_operating_speed_kmh")
    _plausible(where, "max_operating_speed_kmh", value, "speed_kmh")
    if own is not None and value > own + 1e-9:
        raise InputError(
            f"{where}: max_operating_speed_kmh = {value:g} km/h is above the {vehicle.name} vehicle's maximum "
            f"operating speed of {own:g} km/h (its vehicle file's service.max_operating_speed_kmh); the fleet "
            "file may only lower it"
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


def _wheel(doc: YamlDocument, wheel: dict) -> tuple[float, float]:
    _check_keys(doc, wheel, WHEEL_KEYS, "wheel")
    new_mm = _number(doc, wheel.get("new_diameter_mm", NEW_DIAMETER_MM), "wheel", "new_diameter_mm")
    limit_mm = _number(doc, wheel.get("limit_diameter_mm", LIMIT_DIAMETER_MM), "wheel", "limit_diameter_mm")
    for key, value in (("new_diameter_mm", new_mm), ("limit_diameter_mm", limit_mm)):
        _plausible(doc.where("wheel", key), f"wheel.{key}", value, "diameter_mm")
    if not limit_mm < new_mm:
        raise InputError(
            f"{doc.where('wheel', 'limit_diameter_mm')}: wheel.limit_diameter_mm ({limit_mm:g}) must be "
            f"below wheel.new_diameter_mm ({new_mm:g})"
        )
    _plausible(doc.where("wheel", "limit_diameter_mm"), "the wheel life (new - limit, mm)", new_mm - limit_mm,
               "wheel_life_mm")  # fmt: skip
    return new_mm, limit_mm


def _risk(doc: YamlDocument, data: dict, vehicle: VehicleParameters) -> tuple[RiskThresholds, dict]:
    _check_keys(doc, data, RISK_KEYS, "risk")
    defaults = RiskThresholds()
    high = _number(
        doc, data.get("high_efolds_per_mm", defaults.high_efolds_per_mm), "risk", "high_efolds_per_mm", positive=False
    )
    medium = _number(
        doc,
        data.get("medium_efolds_per_mm", defaults.medium_efolds_per_mm),
        "risk",
        "medium_efolds_per_mm",
        positive=False,
    )
    if medium > high:
        raise InputError(f"{doc.where('risk')}: risk.medium_efolds_per_mm must not exceed risk.high_efolds_per_mm")
    reference = _number(
        doc, data.get("reference_polygon_um", defaults.reference_polygon_um), "risk", "reference_polygon_um"
    )
    probability = _number(doc, data.get("high_probability", HIGH_PROBABILITY), "risk", "high_probability")
    if not 0 < probability <= 1:
        raise InputError(f"{doc.where('risk', 'high_probability')}: risk.high_probability must be in (0, 1]")
    measured_db = _number(
        doc, data.get("measured_polygon_db", MEASURED_POLYGON_DB), "risk", "measured_polygon_db", positive=False
    )
    weights = _law_weights(doc, data.get("wear_law_weights"))
    reading_weights, readings = _reading_weights(doc, data.get("lateral_reading_weights"), vehicle)
    return RiskThresholds(high, medium, reference, probability, measured_db, weights, reading_weights), readings


#: What a reading of the lateral modal mass may change against the fleet's vehicle: the mass and the
#: parameters calibrated under it (ky to f2, cy and psi to the band; docs/decisions.md).
READING_KEYS = ("lateral_modal_mass_kg", "lateral_stiffness_MN_per_m", "lateral_damping_kNs_per_m", "yaw_angle_deg")


def _reading_weights(
    doc: YamlDocument, value: Any, vehicle: VehicleParameters
) -> tuple[dict[str, float] | None, dict[str, VehicleParameters]]:
    """risk.lateral_reading_weights: {preset or vehicle file: weight} -> (weights by parameter-set name,
    the parameter sets by name). Each must be the fleet's vehicle but for :data:`READING_KEYS`."""
    if value is None:
        return None, {}
    where = doc.where("risk", "lateral_reading_weights")
    mapping = _mapping(doc, value, "risk", "lateral_reading_weights")
    weights: dict[str, float] = {}
    readings: dict[str, VehicleParameters] = {}
    own = vehicle.yaml_values()
    for key, w in mapping.items():
        item = doc.where("risk", "lateral_reading_weights", key)
        weight = _number(doc, w, "risk", "lateral_reading_weights", str(key), allow_zero=True)
        text = str(key)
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


def _law_weights(doc: YamlDocument, value: Any) -> dict[str, float] | None:
    if value is None:
        return None
    mapping = _mapping(doc, value, "risk", "wear_law_weights")
    _check_keys(doc, mapping, WEAR_LAWS, "risk", "wear_law_weights")
    weights = {law: _number(doc, w, "risk", "wear_law_weights", law, allow_zero=True) for law, w in mapping.items()}
    if not sum(weights.values()) > 0:
        raise InputError(f"{doc.where('risk', 'wear_law_weights')}: risk.wear_law_weights must not all be zero")
    return weights


def _frequency(doc: YamlDocument, data: dict, vehicle: VehicleParameters) -> FrequencyInput:
    given = data.get("fixed_frequency_hz")
    source = data.get("fixed_frequency_from")
    if given is not None and source is not None:
        raise InputError(
            f"{doc.where('fixed_frequency_from')}: give fixed_frequency_hz or fixed_frequency_from, not both"
        )
    if source is not None:
        return FrequencyInput(from_csv=_resolve(doc, source, "fixed_frequency_from"))
    if given is None:
        return FrequencyInput()
    sd = None
    if isinstance(given, dict):
        _check_keys(doc, given, ("value", "sd_hz"), "fixed_frequency_hz")
        if "value" not in given:
            raise InputError(f"{doc.where('fixed_frequency_hz')}: fixed_frequency_hz needs a 'value' (and 'sd_hz')")
        value = _number(doc, given["value"], "fixed_frequency_hz", "value")
        if "sd_hz" in given:
            sd = _number(doc, given["sd_hz"], "fixed_frequency_hz", "sd_hz", allow_zero=True)
            _plausible(doc.where("fixed_frequency_hz", "sd_hz"), "fixed_frequency_hz.sd_hz", sd, "sd_hz")
        where = doc.where("fixed_frequency_hz", "value")
    else:
        value = _number(doc, given, "fixed_frequency_hz")
        where = doc.where("fixed_frequency_hz")
    model = _model_f2(vehicle)
    low, high, why = PLAUSIBLE["f2_relative"]
    if not low * model <= value <= high * model:
        raise InputError(
            f"{where}: fixed_frequency_hz = {value:g} Hz is not plausible for '{vehicle.name}' (model "
            f"f2 {model:.1f} Hz; {why})"
        )
    return FrequencyInput(value_hz=value, sd_hz=sd)


def _model_f2(vehicle: VehicleParameters) -> float:
    from ..analysis.stability import hopf_band, stability_at

    band = hopf_band(vehicle)
    speed = band.peak_speed_ms if band is not None else 83.33
    return float(stability_at(vehicle, speed).frequency_hz)


def _turning(doc: YamlDocument, data: dict) -> TurningCycle:
    _check_keys(doc, data, TURNING_KEYS, "turning")
    interval = _number(doc, data.get("interval_km", TURNING_INTERVAL_KM), "turning", "interval_km")
    _plausible(doc.where("turning", "interval_km"), "turning.interval_km", interval, "interval_km")
    cut = _number(doc, data.get("cut_mm", ROUTINE_CUT_MM), "turning", "cut_mm")
    _plausible(doc.where("turning", "cut_mm"), "turning.cut_mm", cut, "cut_mm")
    diffs = {}
    for key, default in (("bogie_difference_mm", BOGIE_DIFFERENCE_MM), ("car_difference_mm", CAR_DIFFERENCE_MM)):
        diffs[key] = _number(doc, data.get(key, default), "turning", key, allow_zero=True)
        _plausible(doc.where("turning", key), f"turning.{key}", diffs[key], "difference_mm")
    window = _number(doc, data.get("unscheduled_window_km", UNSCHEDULED_WINDOW_KM), "turning", "unscheduled_window_km")
    next_km = {}
    for trainset, km in _mapping(doc, data.get("next_km"), "turning", "next_km").items():
        next_km[str(trainset)] = _number(doc, km, "turning", "next_km", trainset, allow_zero=True)
    next_date = {}
    for trainset, day in _mapping(doc, data.get("next_date"), "turning", "next_date").items():
        next_date[str(trainset)] = _date(doc, day, "turning", "next_date", trainset)
    both = set(next_km) & set(next_date)
    if both:
        name = sorted(both)[0]
        raise InputError(f"{doc.where('turning', 'next_date', name)}: trainset '{name}' has both next_km and next_date")
    capacity = _number(
        doc, data.get("lathe_wheelsets_per_visit", LATHE_WHEELSETS_PER_VISIT), "turning", "lathe_wheelsets_per_visit"
    )
    if capacity != int(capacity) or capacity > 10_000:
        raise InputError(
            f"{doc.where('turning', 'lathe_wheelsets_per_visit')}: turning.lathe_wheelsets_per_visit must be a whole "
            f"number of wheelsets (1-10,000), got {capacity:g}"
        )
    visit_mm = _number(
        doc, data.get("visit_equivalent_mm", VISIT_EQUIVALENT_MM), "turning", "visit_equivalent_mm", allow_zero=True
    )
    _plausible(doc.where("turning", "visit_equivalent_mm"), "turning.visit_equivalent_mm", visit_mm, "difference_mm")
    return TurningCycle(
        interval,
        cut,
        next_km,
        next_date,
        diffs["bogie_difference_mm"],
        diffs["car_difference_mm"],
        window,
        int(capacity),
        visit_mm,
    )


def _check_turning_trainsets(doc: YamlDocument, turning: TurningCycle, wheelsets: pd.DataFrame) -> None:
    known = set(wheelsets["trainset"])
    for key, mapping in (("next_km", turning.next_km), ("next_date", turning.next_date)):
        for name in mapping:
            if name not in known:
                raise InputError(
                    f"{doc.where('turning', key, name)}: turning.{key} names trainset '{name}', which has "
                    f"no wheelset{_suggest(name, sorted(known))}"
                )


def _atlas_choice(doc: YamlDocument, value: Any) -> str | Path | None:
    if value is None or value == "none":
        return None
    if value == "shipped":
        return value
    return _resolve(doc, value, "atlas")


def _speed_profiles(doc, value, levels, dialect, inputs: list[Path]) -> dict[float, SpeedProfile]:
    """speed_profile: {LEVEL or 'default': {uniform_kmh | sd_kmh | histogram_csv}}."""
    if value is None:
        return {}
    data = _mapping(doc, value, "speed_profile")
    out: dict[float, SpeedProfile] = {}
    default = None
    for key, spec in data.items():
        path = ("speed_profile", key)
        if key == "default":
            level = None
        else:
            level = _number(doc, key, *path)
            if level not in levels:
                raise InputError(
                    f"{doc.where(*path)}: speed_profile {key} is not one of speed_levels_kmh {list(levels)}"
                )
        profile = _one_profile(doc, _mapping(doc, spec, *path), path, level, dialect, inputs)
        if level is None:
            default = profile
        else:
            out[level] = profile
    if default is not None:
        for level in levels:
            out.setdefault(level, default)  # offsets are relative to the level: one profile serves every level
    return out


def _one_profile(doc, spec: dict, path, level, dialect, inputs: list[Path]) -> SpeedProfile:
    _check_keys(doc, spec, PROFILE_KEYS, *path)
    if len(spec) != 1:
        raise InputError(
            f"{doc.where(*path)}: {'.'.join(map(str, path))} needs exactly one of {', '.join(PROFILE_KEYS)}"
        )
    ((kind, raw),) = spec.items()
    if kind == "histogram_csv":
        if level is None:
            raise InputError(f"{doc.where(*path, kind)}: a speed histogram belongs to one level, not 'default'")
        csv_path = _resolve(doc, raw, *path, kind)
        inputs.append(csv_path)
        return read_speed_histogram(csv_path, level, dialect)
    width = _number(doc, raw, *path, kind, allow_zero=True)
    _plausible(doc.where(*path, kind), ".".join(map(str, path + (kind,))), width, "speed_sd_kmh")
    return SpeedProfile.uniform(width) if kind == "uniform_kmh" else SpeedProfile.normal(width)


def read_speed_histogram(path: Path, level_kmh: float, dialect: str = "standard") -> SpeedProfile:
    """A speed histogram CSV (columns from_kmh, to_kmh, share: the share of distance per bin)."""
    table = read_csv_table(
        path, what="speed histogram CSV", required=("from_kmh", "to_kmh", "share"), dialect=dialect, max_bytes=5_000_000
    )
    if not table.rows:
        raise InputError(f"{path}: speed histogram CSV has no bins")
    lo = parse_numbers(table, "from_kmh", minimum=0.0, allow_zero=False)
    hi = parse_numbers(table, "to_kmh", minimum=0.0, allow_zero=False)
    share = parse_numbers(table, "share", minimum=0.0)
    for i in range(len(lo)):
        if not hi[i] > lo[i]:
            raise InputError(f"{table.where(i)}: to_kmh ({hi[i]:g}) must be above from_kmh ({lo[i]:g})")
        if abs(0.5 * (lo[i] + hi[i]) - level_kmh) > 0.3 * level_kmh:
            raise InputError(
                f"{table.where(i)}: bin {lo[i]:g}-{hi[i]:g} km/h is not plausible for the "
                f"{level_kmh:g} km/h level (more than 30 % away)"
            )
    if not share.sum() > 0:
        raise InputError(f"{path}: the shares of the speed histogram sum to zero")
    return SpeedProfile.histogram(lo, hi, share, level_kmh, label=f"histogram {path.name}")


def _load_fleet_vehicle(doc: YamlDocument, value: Any) -> VehicleParameters:
    if not isinstance(value, str):
        raise InputError(f"{doc.where('vehicle')}: vehicle must be a preset name or a vehicle YAML path")
    candidate = doc.path.parent / value
    try:
        return load_vehicle(candidate if value.endswith((".yaml", ".yml")) else value)
    except InputError as exc:
        raise InputError(f"{doc.where('vehicle')}: vehicle: {exc}") from None


# --- wheelsets -----------------------------------------------------------------------------------


def _wheelset_defaults(doc: YamlDocument, value: Any) -> dict[str, float]:
    """``wheelset_defaults: {km_since_reprofile: N}``: what a wheelset that lacks the field takes."""
    data = _mapping(doc, value, "wheelset_defaults")
    _check_keys(doc, data, WHEELSET_DEFAULT_KEYS, "wheelset_defaults")
    out = {}
    for key, number in data.items():
        out[key] = _number(doc, number, "wheelset_defaults", key, allow_zero=True)
        _plausible(doc.where("wheelset_defaults", key), f"wheelset_defaults.{key}", out[key], key)
    return out


def _missing_hint(key: str) -> str:
    return f" (state it, or give the fleet file 'wheelset_defaults: {{{key}: ...}}' where it is really unknown)"


def _inline_wheelsets(doc: YamlDocument, items: Any, defaults: dict[str, float]) -> pd.DataFrame:
    if not isinstance(items, list):
        raise InputError(
            f"{doc.where('wheelsets')}: wheelsets must be a list of {{id, diameter_mm, speed_kmh, km_since_reprofile}}"
        )
    rows = []
    for i, item in enumerate(items):
        where = doc.where("wheelsets", i)
        if not isinstance(item, dict):
            raise InputError(f"{where}: wheelsets[{i}] must be a mapping with {', '.join(WHEELSET_COLUMNS)}")
        row = _wheelset_row(item, _locator(doc, i, item.get("id", f"#{i + 1}")), defaults)
        row["_where"] = where
        rows.append(row)
    return pd.DataFrame(rows)


def _locator(doc: YamlDocument, index: int, label: Any) -> Callable[[str], str]:
    """``file:line: wheelset 'id'`` of a field of the index-th inline wheelset."""

    def where(field_name: str) -> str:
        return f"{doc.where('wheelsets', index, field_name)}: wheelset '{label}'"

    return where


def _wheelset_row(item: dict, where: Callable[[str], str], defaults: dict[str, float]) -> dict:
    for key in item:
        if key not in _KNOWN_FIELDS:
            _refuse_near_miss(str(key), item, where)
    for key in ("id", "diameter_mm", "speed_kmh"):
        if key not in item or item[key] is None or item[key] == "":
            raise InputError(f"{where(key)}: missing field '{key}'")
    ident = item["id"]
    if not isinstance(ident, str):
        raise InputError(f"{where('id')}: id must be text, got {ident!r}")
    row: dict[str, Any] = {"id": ident.strip()}
    if not row["id"]:
        raise InputError(f"{where('id')}: id is empty")
    _check_text(where("id"), "id", row["id"])
    for key in defaults:
        row[f"_default_{key}"] = key not in item or item[key] is None or item[key] == ""
    for key, allow_zero in (("diameter_mm", False), ("speed_kmh", False), ("km_since_reprofile", True)):
        value = defaults[key] if key in defaults and row.get(f"_default_{key}") else item.get(key)
        if value is None or value == "":
            raise InputError(f"{where(key)}: missing field '{key}'{_missing_hint(key)}")
        if isinstance(value, str):
            try:
                value = float(value)
            except ValueError:
                raise InputError(f"{where(key)}: {key} must be a number, got {value!r}") from None
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise InputError(f"{where(key)}: {key} must be a number, got {value!r}")
        try:
            number = float(value)
        except OverflowError:
            raise InputError(f"{where(key)}: {key} is out of range") from None
        if not math.isfinite(number) or number < 0 or (number == 0 and not allow_zero):
            raise InputError(f"{where(key)}: {key} must be {'>= 0' if allow_zero else '> 0'}, got {value!r}")
        _plausible(where(key), key, number, key)
        row[key] = number
    for key, value in item.items():
        if key in row:
            continue
        if cell_problem(str(key)):
            raise InputError(f"{where(str(key))}: a field name {cell_problem(str(key))}")
        _refuse_near_miss(str(key), item, where)
        if isinstance(value, dict | list):
            raise InputError(f"{where(key)}: {key} must be a single value")
        row[str(key)] = "" if value is None else str(value)
        _check_text(where(key), str(key), row[str(key)])
    return row


def _check_text(where: str, column: str, value: str) -> None:
    """Refuse an id, trainset, car or bogie with a control, invisible or bidi character, and any cell
    with a control character a report cannot hold (:mod:`wheelmaint.io.text`)."""
    problem = id_problem(value) if column.lower() in _ID_FIELDS else cell_problem(value)
    if problem:
        raise InputError(f"{where}: {column} {problem}")


#: Known wheelset fields an extra field may not be a typo of.
_KNOWN_FIELDS = WHEELSET_COLUMNS + STRUCTURE_COLUMNS
#: The fields that name things: text with the rules of :func:`wheelmaint.io.text.id_problem`.
_ID_FIELDS = ("id",) + STRUCTURE_COLUMNS


def _refuse_near_miss(name: str, present, where: Callable[[str], str]) -> None:
    """An extra field is kept, unless it looks like a misspelt known field that is missing."""
    near = difflib.get_close_matches(name.lower(), [k for k in _KNOWN_FIELDS if k not in present], n=1, cutoff=0.8)
    if near:
        raise InputError(f"{where(name)}: unknown field '{name}' (did you mean '{near[0]}'?)")


def _workbook_spec(doc: YamlDocument, value: Any) -> tuple[Path, str | None]:
    """``wheelsets_xlsx: FILE`` or ``wheelsets_xlsx: {file: FILE, sheet: NAME}``."""
    if not isinstance(value, dict):
        return _resolve(doc, value, "wheelsets_xlsx"), None
    _check_keys(doc, value, ("file", "sheet"), "wheelsets_xlsx")
    if "file" not in value:
        raise InputError(f"{doc.where('wheelsets_xlsx')}: wheelsets_xlsx needs 'file' (and optionally 'sheet')")
    sheet = value.get("sheet")
    if sheet is not None and (isinstance(sheet, bool) or not isinstance(sheet, str | int)):
        raise InputError(f"{doc.where('wheelsets_xlsx', 'sheet')}: wheelsets_xlsx.sheet must be a sheet name")
    return _resolve(doc, value["file"], "wheelsets_xlsx", "file"), None if sheet is None else str(sheet)


def _wheelsets_table(path: Path, dialect: str, sheet: str | None) -> CsvTable:
    """The wheelset list as text cells: a CSV file, or a sheet of a workbook (by the file's ending)."""
    if not is_workbook(path):
        return read_csv_table(path, what="wheelsets CSV", dialect=dialect, max_bytes=MAX_CSV_BYTES)
    return read_sheet_table(
        path,
        what="wheelsets workbook",
        sheet=sheet,
        header_names=WHEELSET_COLUMNS[:3],
        dialect=dialect,
        max_bytes=MAX_CSV_BYTES,
    )


def _csv_wheelsets(path: Path, dialect: str, defaults: dict[str, float], sheet: str | None = None) -> pd.DataFrame:
    table = _wheelsets_table(path, dialect, sheet)
    for column in ("id", "diameter_mm", "speed_kmh"):
        if column not in table.columns:
            near = difflib.get_close_matches(column, table.columns, n=1, cutoff=0.8)  # never echo a whole header
            hint = f" (is '{table.original_names[near[0]]}' meant to be it?)" if near else ""
            raise InputError(f"{table.header_where()}: missing column '{column}'{hint}")
    ids = [c.strip() for c in table.column("id")]
    for i, ident in enumerate(ids):
        if not ident:
            raise InputError(f"{table.cell(i, 'id')}: id is empty")
    for column in table.columns:
        name_problem = cell_problem(table.original_names[column])
        if name_problem:
            raise InputError(f"{table.header_where()}: a column name {name_problem}")
        if column in WHEELSET_COLUMNS[1:]:
            continue
        for i, cell in enumerate(table.column(column)):
            _check_text(table.cell(i, column), table.original_names[column], cell)
    label = lambda i: f"wheelset '{ids[i]}'"  # noqa: E731
    out = pd.DataFrame({"id": ids})
    out["diameter_mm"] = parse_numbers(table, "diameter_mm", minimum=0.0, allow_zero=False, label=label)
    out["speed_kmh"] = parse_numbers(table, "speed_kmh", minimum=0.0, allow_zero=False, label=label)
    default = defaults.get("km_since_reprofile")
    if "km_since_reprofile" in table.columns:
        empty = np.array([c.strip() == "" for c in table.column("km_since_reprofile")], dtype=bool)
        if empty.any() and default is None:
            i = int(np.argmax(empty))
            raise InputError(
                f"{table.cell(i, 'km_since_reprofile')}: {label(i)}: "
                f"{table.original_names['km_since_reprofile']} is empty" + _missing_hint("km_since_reprofile")
            )
        out["km_since_reprofile"] = parse_numbers(
            table,
            "km_since_reprofile",
            minimum=0.0,
            allow_empty=True,
            empty_value=math.nan if default is None else default,
            label=label,
        )
    elif default is None:
        raise InputError(
            f"{table.header_where()}: missing column 'km_since_reprofile'" + _missing_hint("km_since_reprofile")
        )
    else:
        empty = np.ones(len(out), dtype=bool)
        out["km_since_reprofile"] = default
    if default is not None:
        out["_default_km_since_reprofile"] = empty
    for key in ("diameter_mm", "speed_kmh", "km_since_reprofile"):
        low, high, why = PLAUSIBLE[key]
        bad = ~((out[key] >= low) & (out[key] <= high))
        if bad.any():
            i = int(np.argmax(bad.to_numpy()))
            raise InputError(f"{table.cell(i, key)}: {label(i)}: {key} = {out[key].iloc[i]:g} is not plausible ({why})")
    for column in table.columns:
        if column not in WHEELSET_COLUMNS:
            _refuse_near_miss(
                table.original_names[column], table.columns, lambda name: f"{table.header_where()}: column {name}"
            )
            out[column] = table.column(column)
    out["_where"] = [table.where(i) for i in range(len(out))]
    return out


def _check_above_new(wheelsets: pd.DataFrame, new_mm: float) -> None:
    """A wheel cannot be larger than new: a diameter above it (beyond a new wheel's tolerance) is a typo
    (9.18 for 918, or the wrong vehicle's wheel) that would otherwise be planned from a life it never had."""
    above = wheelsets["diameter_mm"].to_numpy(dtype=float) > new_mm + NEW_WHEEL_TOLERANCE_MM
    if above.any():
        i = int(np.argmax(above))
        row = wheelsets.iloc[i]
        raise InputError(
            f"{row['_where']}: wheelset '{row['id']}': diameter_mm = {row['diameter_mm']:g} is above "
            f"wheel.new_diameter_mm ({new_mm:g}) by more than a new wheel's {NEW_WHEEL_TOLERANCE_MM:g} mm"
        )


# --- fleet structure: trainset, car, bogie -------------------------------------------------------


def _structure(doc: YamlDocument, structure: dict, wheelsets: pd.DataFrame) -> tuple[pd.DataFrame, str]:
    """Fill trainset, car and bogie from columns or from structure.id_pattern's named groups."""
    _check_keys(doc, structure, STRUCTURE_KEYS, "structure")
    axles = int(_number(doc, structure.get("axles_per_bogie", 2), "structure", "axles_per_bogie"))
    frame = wheelsets.copy()
    source = "columns"
    pattern_text = structure.get("id_pattern")
    if pattern_text is not None:
        if not isinstance(pattern_text, str):
            raise InputError(
                f"{doc.where('structure', 'id_pattern')}: structure.id_pattern must be a regular expression"
            )
        pattern = _compile_id_pattern(doc, pattern_text)
        groups = set(pattern.groupindex)
        if "trainset" not in groups:
            raise InputError(
                f"{doc.where('structure', 'id_pattern')}: structure.id_pattern needs a named group "
                "(?P<trainset>...), and may have car, bogie and axle"
            )
        parsed = []
        for ident, where in zip(frame["id"], frame["_where"], strict=True):
            match = pattern.fullmatch(str(ident))
            if match is None:
                raise InputError(
                    f"{where}: wheelset '{ident}': id does not match structure.id_pattern {pattern_text!r}"
                )
            parsed.append(match.groupdict())
        for name in ("trainset", "car", "bogie", "axle"):
            if name in groups:
                frame[name] = [p[name] or "" for p in parsed]
        if "bogie" not in groups and "axle" in groups:
            frame["bogie"] = [_bogie(p.get("car"), p["axle"], axles) for p in parsed]
        frame = frame.drop(columns=["axle"], errors="ignore")
        source = "id_pattern"
    for name in STRUCTURE_COLUMNS:
        if name not in frame:
            frame[name] = ""
        frame[name] = frame[name].fillna("").astype(str).str.strip()
    missing = frame["trainset"] == ""
    if missing.all():
        frame["trainset"] = frame["id"]  # no structure: every wheelset is its own trainset
        source = "none"
    elif missing.any():
        i = int(np.argmax(missing.to_numpy()))
        raise InputError(f"{frame['_where'].iloc[i]}: wheelset '{frame['id'].iloc[i]}': trainset is empty")
    cars = [(t,) if c == "" else (t, c) for t, c in zip(frame["trainset"], frame["car"], strict=True)]
    bogies = [(i,) if b == "" else car + (b,) for i, car, b in zip(frame["id"], cars, frame["bogie"], strict=True)]
    frame["car"] = pd.Series(cars, index=frame.index, dtype=object)
    frame["bogie"] = pd.Series(bogies, index=frame.index, dtype=object)
    ordered = list(WHEELSET_COLUMNS) + list(STRUCTURE_COLUMNS)
    return frame[ordered + [c for c in frame.columns if c not in ordered]], source


def _compile_id_pattern(doc: YamlDocument, text: str):
    """structure.id_pattern under RE2, which matches in time linear in the id whatever the pattern, so no
    pattern can hang the run (Python's re backtracks: ``(a+)+$`` takes minutes on 30 characters).
    RE2 has no backreferences or lookarounds; a pattern that needs them is refused."""
    import re2

    options = re2.Options()
    options.log_errors = False  # the message below is the one line on stderr
    try:
        return re2.compile(text, options=options)
    except re2.error as exc:
        reason = exc.args[0].decode(errors="replace") if exc.args and isinstance(exc.args[0], bytes) else str(exc)
        raise InputError(
            f"{doc.where('structure', 'id_pattern')}: structure.id_pattern is not a regular expression wheelmaint "
            f"runs ({reason}; backreferences and lookarounds are not supported)"
        ) from None


def structure_label(key: tuple) -> str:
    """A car or bogie key (the tuple of names it is made of) as the text the reports write: the names
    joined by "/", each "\\" written "\\\\" and each "/" written "\\/", so that no two keys read alike
    (trainset "A", car "B/C" is ``A/B\\/C``; trainset "A/B", car "C" is ``A\\/B/C``)."""
    return "/".join(name.replace("\\", "\\\\").replace("/", "\\/") for name in key)


def _bogie(car: str | None, axle: str, axles_per_bogie: int) -> str:
    try:
        return str((int(axle) - 1) // axles_per_bogie + 1)
    except ValueError:
        return axle


def _check_wheelsets(doc: YamlDocument, wheelsets: pd.DataFrame, levels_kmh) -> None:
    if wheelsets.empty:
        raise InputError(f"{doc.path}: the fleet has no wheelsets")
    duplicated = wheelsets["id"].duplicated()
    if duplicated.any():
        i = int(np.argmax(duplicated.to_numpy()))
        first = int(np.argmax((wheelsets["id"] == wheelsets["id"].iloc[i]).to_numpy()))
        raise InputError(
            f"{wheelsets['_where'].iloc[i]}: duplicate wheelset id '{wheelsets['id'].iloc[i]}' "
            f"(first at {wheelsets['_where'].iloc[first]})"
        )
    off_level = ~np.isin(wheelsets["speed_kmh"].to_numpy(), np.array(levels_kmh))
    if off_level.any():
        i = int(np.argmax(off_level))
        ident, speed = wheelsets["id"].iloc[i], wheelsets["speed_kmh"].iloc[i]
        raise InputError(
            f"{wheelsets['_where'].iloc[i]}: wheelset '{ident}': speed_kmh {speed:g} is not one of "
            f"speed_levels_kmh {list(levels_kmh)}"
        )

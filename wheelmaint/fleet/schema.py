"""The fleet file's keys as one table: for each key its kind, default, unit, range and reason, read by one
validator (:func:`read_section`) and exported as a JSON Schema (:func:`json_schema`, ``wheelmaint schema
fleet``) so that an editor's YAML language server checks a fleet file as it is typed.

The table is plain dataclass data (:class:`Key`), not a pydantic or msgspec model, chosen by load time
and by the error messages of five typical mistakes (docs/decisions.md, "Issue 24, item 3").

A key whose value needs more than the table can say (the wheelset list, which needs the wheelset
defaults; the speed profiles, which need the levels) is a ``CUSTOM`` key: the table gives its reason
and its JSON Schema, and either a ``parse`` function the validator calls, or nothing, and the loader
reads it with its context. A section another module owns (issue 25's ``costs:``) enters the table the
same way: one :class:`Key` with its parse function and its schema.
"""

from __future__ import annotations

import copy
import datetime as dt
import difflib
import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from enum import StrEnum
from pathlib import Path
from typing import Any

from ..errors import InputError
from ..io.csvread import CSV_DIALECTS
from ..io.yamlio import YamlDocument
from ..laws.names import DEFAULT_WEAR_LAW, WEAR_LAWS
from ..ranges import Range
from . import defaults as d
from . import economics, uncertainty

__all__ = [
    "Kind",
    "Key",
    "NO_DEFAULT",
    "Range",
    "SPEED_KMH",
    "DIAMETER_MM",
    "KM_SINCE_REPROFILE",
    "DIFFERENCE_MM",
    "SPEED_SPREAD_KMH",
    "WHEEL_LIFE_MM",
    "F2_RELATIVE",
    "FLEET_KEYS",
    "WHEELSET_FIELDS",
    "read_section",
    "read_value",
    "suggest",
    "resolve_path",
    "number",
    "checked_number",
    "check_keys",
    "as_mapping",
    "date",
    "key_schema",
    "json_schema",
]


class Kind(StrEnum):
    """What a key's value is."""

    NUMBER = "number"
    WHOLE = "whole number"
    TEXT = "text"
    CHOICE = "choice"
    DATE = "date"
    PATH = "path"
    SECTION = "section"  #: a mapping of the keys in ``Key.keys``
    MAP = "map"  #: a mapping of free (or ``Key.choices``) names to values of ``Key.item``
    CUSTOM = "custom"  #: read by ``Key.parse`` (or by the loader), schema in ``Key.schema``


class _NoDefault:
    def __repr__(self) -> str:
        return "NO_DEFAULT"


#: The default of a key that is absent from the result when absent from the file (the loader decides).
NO_DEFAULT: Any = _NoDefault()

#: The ranges several keys share (the kinds of number a fleet file holds); a range of one key only is
#: written in that key's row of the table below.
SPEED_KMH = Range(20.0, 450.0, "high-speed service runs between 20 and 450 km/h")
DIAMETER_MM = Range(300.0, 1500.0, "railway wheels are 300-1500 mm in diameter")
KM_SINCE_REPROFILE = Range(0.0, 5_000_000.0, "at most 5,000,000 km since a turning")
DIFFERENCE_MM = Range(0.0, 50.0, "diameter differences within a bogie or car of 0-50 mm")
SPEED_SPREAD_KMH = Range(0.0, 30.0, "a speed spread of 0-30 km/h about the level")

#: Keys that moved: (section, old key) -> where they are now.
MOVED = {("wear", "reprofile_cut_mm"): "turning.cut_mm"}


@dataclass(frozen=True)
class Key:
    """One key of the fleet file.

    Parameters
    ----------
    name : str
        The key as written in the file.
    kind : Kind
        What its value is.
    reason : str
        What it is and why (the JSON Schema's description; the README's comments say the same).
    unit : str
        The unit of a number ("" for none); it is also in the name (``_mm``, ``_kmh``).
    default : Any
        The value taken when the key is absent (:data:`NO_DEFAULT`: left out of the result).
    required : bool
        The file must give it.
    sign : str
        For numbers: "positive" (> 0), "nonnegative" (>= 0) or "any".
    plausible : Range | None
        For numbers: the physically plausible range the value must lie in.
    maximum : float | None
        For numbers: an upper bound of a closed interval ``(0, maximum]`` (a probability).
    whole : tuple[int, int] | None
        For whole numbers: the range (1-10,000 wheelsets).
    choices : tuple[str, ...]
        For choices: the allowed values; for maps: the allowed names (empty: any name).
    keys : tuple[Key, ...]
        For sections (and custom keys made of a mapping): the keys it may hold.
    item : Key | None
        For maps: the kind of each value.
    expects : str
        How a wrong value's message says what is expected ("a mapping", "a file path", ...).
    parse : callable, optional
        For custom keys: ``parse(doc, value, path) -> value``; None leaves the raw value to the loader.
    schema : dict | None
        For custom keys: their JSON Schema.
    """

    name: str
    kind: Kind
    reason: str
    unit: str = ""
    default: Any = NO_DEFAULT
    required: bool = False
    sign: str = "positive"
    plausible: Range | None = None
    maximum: float | None = None
    whole: tuple[int, int] | None = None
    choices: tuple[str, ...] = ()
    keys: tuple[Key, ...] = ()
    item: Key | None = None
    expects: str = ""
    parse: Callable[[YamlDocument, Any, tuple], Any] | None = None
    schema: dict[str, Any] | None = None

    def named(self, name: str) -> Key:
        """The :class:`Key` under ``keys`` called ``name``."""
        return next(k for k in self.keys if k.name == name)


def _dotted(path: tuple) -> str:
    return ".".join(map(str, path))


def suggest(key: str, allowed: Any) -> str:
    """`` (did you mean 'x'?)`` for the nearest allowed key, else the allowed keys."""
    near = difflib.get_close_matches(str(key), list(allowed), n=1)
    return f" (did you mean '{near[0]}'?)" if near else f"; allowed: {', '.join(map(str, allowed))}"


def check_keys(doc: YamlDocument, mapping: Mapping, allowed: Any, *path: Any) -> None:
    """Refuse a key of ``mapping`` (at ``path``) that is not ``allowed``, naming the nearest allowed one."""
    for key in mapping:
        if key not in allowed:
            moved = MOVED.get(tuple(path) + (key,))
            hint = f" (it is now {moved})" if moved else suggest(key, allowed)
            raise InputError(f"{doc.where(*path, key)}: unknown key '{_dotted(path + (key,))}'{hint}")


def as_mapping(doc: YamlDocument, value: Any, *path: Any) -> dict:
    """``value`` as a mapping (nothing written: empty), else a ``must be a mapping`` error."""
    if value is None:
        return {}
    if not isinstance(value, dict):
        raise InputError(f"{doc.where(*path)}: {_dotted(path)} must be a mapping")
    return value


def resolve_path(doc: YamlDocument, value: Any, *path: Any) -> Path:
    """A file path of the fleet file, relative to its folder."""
    if not isinstance(value, str) or not value.strip():
        raise InputError(f"{doc.where(*path)}: {_dotted(path)} must be a file path")
    candidate = Path(value)
    return candidate if candidate.is_absolute() else (doc.path.parent / candidate).resolve()


def number(doc: YamlDocument, value: Any, *path: Any, sign: str = "positive") -> float:
    """A finite number (``sign``: "positive", "nonnegative" or "any"), else an error naming ``path``."""
    return checked_number(doc.where(*path), _dotted(path), value, sign)


def checked_number(where: str, name: str, value: Any, sign: str = "positive") -> float:
    """:func:`number` for a value located by ``where`` (``file:line``) and called ``name`` in the message."""
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise InputError(f"{where}: {name} must be a number, got {value!r}")
    try:
        out = float(value)
    except OverflowError:
        raise InputError(f"{where}: {name} is out of range") from None
    if not math.isfinite(out):
        raise InputError(f"{where}: {name} must be finite, got {value!r}")
    if sign == "positive" and not out > 0:
        raise InputError(f"{where}: {name} must be > 0, got {value!r}")
    if sign == "nonnegative" and not out >= 0:
        raise InputError(f"{where}: {name} must be >= 0, got {value!r}")
    return out


def date(doc: YamlDocument, value: Any, *path: Any) -> dt.date:
    """A date (YAML's, or ISO text)."""
    if isinstance(value, dt.datetime):
        return value.date()
    if isinstance(value, dt.date):
        return value
    try:
        return dt.date.fromisoformat(str(value))
    except ValueError:
        raise InputError(f"{doc.where(*path)}: {_dotted(path)} must be a date like 2026-12-01, got {value!r}") from None


def _read_number(doc: YamlDocument, key: Key, value: Any, path: tuple) -> float | int:
    out = number(doc, value, *path, sign=key.sign)
    where, name = doc.where(*path), _dotted(path)
    if key.plausible is not None:
        key.plausible.check(where, name, out)
    if key.maximum is not None and out > key.maximum:
        raise InputError(f"{where}: {name} must be in (0, {key.maximum:g}]")
    if key.whole is not None:
        low, high = key.whole
        if out != int(out) or not low <= out <= high:
            raise InputError(f"{where}: {name} must be a whole number of {key.unit} ({low:,}-{high:,}), got {out:g}")
        return int(out)
    return out


def read_value(doc: YamlDocument, key: Key, value: Any, path: tuple) -> Any:
    """One value of the fleet file, checked against its :class:`Key` (``path``: where it is)."""
    if key.kind in (Kind.NUMBER, Kind.WHOLE):
        return _read_number(doc, key, value, path)
    if key.kind is Kind.TEXT:
        if value is None and key.default is NO_DEFAULT and not key.required:
            return None  # written but empty: as if absent
        if isinstance(value, dict | list) or value is None or (key.expects and not isinstance(value, str)):
            raise InputError(f"{doc.where(*path)}: {_dotted(path)} must be {key.expects or 'text'}")
        return value
    if key.kind is Kind.CHOICE:
        if value not in key.choices:
            raise InputError(
                f"{doc.where(*path)}: {_dotted(path)} must be one of {', '.join(key.choices)}, got {value!r}"
            )
        return value
    if key.kind is Kind.DATE:
        return date(doc, value, *path)
    if key.kind is Kind.PATH:
        return resolve_path(doc, value, *path)
    if key.kind is Kind.SECTION:
        return read_section(doc, as_mapping(doc, value, *path), key.keys, *path)
    if key.kind is Kind.MAP:
        if value is None and key.default is NO_DEFAULT:
            return None  # written but empty: as if absent
        return _read_map(doc, key, as_mapping(doc, value, *path), path)
    return value if key.parse is None else key.parse(doc, value, path)


def _read_map(doc: YamlDocument, key: Key, mapping: dict, path: tuple) -> dict:
    if key.choices:
        check_keys(doc, mapping, key.choices, *path)
    assert key.item is not None, key.name
    return {str(name): read_value(doc, key.item, value, path + (name,)) for name, value in mapping.items()}


def read_section(doc: YamlDocument, mapping: Mapping, keys: tuple[Key, ...], *path: Any) -> dict[str, Any]:
    """Check a mapping of the fleet file against its keys and return it with the defaults filled in.

    Unknown keys are refused with the nearest known one suggested; a missing required key is refused;
    every value is read by :func:`read_value`. A key without a default that is absent is left out.
    """
    check_keys(doc, mapping, [k.name for k in keys], *path)
    out: dict[str, Any] = {}
    for key in keys:
        if key.name in mapping:
            out[key.name] = read_value(doc, key, mapping[key.name], path + (key.name,))
        elif key.required:
            where = doc.where(*path) if path else str(doc.path)
            raise InputError(f"{where}: missing key '{_dotted(path + (key.name,))}'")
        elif key.kind is Kind.SECTION and key.default is not NO_DEFAULT:
            out[key.name] = read_section(doc, key.default, key.keys, *path, key.name)
        elif key.default is not NO_DEFAULT:
            out[key.name] = copy.copy(key.default)  # a fresh {} for each file
    return out


# --- the JSON Schema -----------------------------------------------------------------------------

#: Where the schema says it comes from (its ``$id``).
SCHEMA_ID = "https://wheelmaint.invalid/schema/fleet.schema.json"


def _figure(value: float) -> str:
    return f"{value:,.0f}" if value == int(value) else f"{value:g}"


def _describe(key: Key) -> str:
    """A key's reason with its unit, default and range, as the JSON Schema's description."""
    text = key.reason
    if key.unit:
        text += f" [{key.unit}]"
    if key.plausible is not None:
        text += f" Range {_figure(key.plausible.low)}-{_figure(key.plausible.high)}: {key.plausible.why}."
    if key.default is not NO_DEFAULT and key.kind not in (Kind.SECTION, Kind.MAP):
        shown = _figure(key.default) if isinstance(key.default, float | int) else key.default
        text += f" Default: {shown}."
    return text


def _number_schema(key: Key) -> dict[str, Any]:
    out: dict[str, Any] = {"type": "integer" if key.kind is Kind.WHOLE else "number"}
    if key.sign == "positive":
        out["exclusiveMinimum"] = 0
    elif key.sign == "nonnegative":
        out["minimum"] = 0
    if key.plausible is not None:
        if key.plausible.low > 0 or key.sign != "positive":
            out.pop("exclusiveMinimum", None)
            out["minimum"] = key.plausible.low
        out["maximum"] = key.plausible.high
    if key.maximum is not None:
        out["maximum"] = key.maximum
    if key.whole is not None:
        out["minimum"], out["maximum"] = key.whole
    return out


def _object_schema(keys: tuple[Key, ...], *, closed: bool = True) -> dict[str, Any]:
    out: dict[str, Any] = {"type": "object", "properties": {k.name: key_schema(k) for k in keys}}
    required = [k.name for k in keys if k.required]
    if required:
        out["required"] = required
    if closed:
        out["additionalProperties"] = False
    return out


def key_schema(key: Key) -> dict[str, Any]:
    """The JSON Schema (draft 2020-12) of one key's value, its description from :func:`_describe`."""
    if key.kind in (Kind.NUMBER, Kind.WHOLE):
        out = _number_schema(key)
    elif key.kind is Kind.TEXT:
        out = {"type": "string"} if key.expects else {"type": ["string", "number"]}
    elif key.kind is Kind.CHOICE:
        out = {"enum": list(key.choices)}
    elif key.kind is Kind.DATE:
        out = {"type": "string", "format": "date"}
    elif key.kind is Kind.PATH:
        out = dict(_PATH_SCHEMA)
    elif key.kind is Kind.SECTION:
        out = _object_schema(key.keys)
        out["type"] = ["object", "null"]
    elif key.kind is Kind.MAP:
        assert key.item is not None, key.name
        out = {"type": ["object", "null"], "additionalProperties": key_schema(key.item)}
        if key.choices:
            out["propertyNames"] = {"enum": list(key.choices)}
    else:
        out = dict(key.schema or {})
    if key.reason:
        out["description"] = _describe(key)
    return out


def json_schema() -> dict[str, Any]:
    """The fleet file as a JSON Schema (draft 2020-12), every key with its unit, range and reason.

    An editor's YAML language server checks a fleet file with it as it is typed (README, "Fleet file");
    what needs several keys or the vehicle is checked at load.

    Returns
    -------
    dict
        The schema, ready for :func:`json.dumps`.
    """
    top = _object_schema(FLEET_KEYS)
    return {
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "$id": SCHEMA_ID,
        "title": "wheelmaint fleet file",
        "description": "A fleet for `wheelmaint plan`: vehicle, speed levels, wheel life, wear, turning cycle, "
        "risk thresholds and the wheelsets (README, 'Fleet file'). Paths are relative to the fleet file.",
        **top,
        "anyOf": [{"required": [name]} for name in ("wheelsets", "wheelsets_csv", "wheelsets_xlsx")],
    }


# --- the table -----------------------------------------------------------------------------------


def _num(name: str, unit: str, reason: str, **kw: Any) -> Key:
    return Key(name, Kind.NUMBER, reason, unit, **kw)


_PATH_SCHEMA = {"type": "string", "minLength": 1}

# wheels lose 60-90 mm of diameter over their life (CRH3: 920 -> 830); 200 mm leaves a wide margin
#: The wheel life, new - limit diameter [mm]: a check across the two keys (the loader's).
WHEEL_LIFE_MM = Range(0.0, 200.0, "a wheel loses at most 200 mm of diameter between new and limit: no rim is thicker")
WHEEL_KEYS = (
    _num("new_diameter_mm", "mm", "Diameter of a new wheel.", default=d.NEW_DIAMETER_MM, plausible=DIAMETER_MM),
    _num("limit_diameter_mm", "mm", "Worn limit: a wheel at or below it is replaced.", default=d.LIMIT_DIAMETER_MM,
         plausible=DIAMETER_MM),
)  # fmt: skip
WEAR_KEYS = (
    _num("radius_loss_mm_per_10k_km", "mm per 10,000 km", "Natural tread wear: radius lost per 10,000 km "
         "(Chinese high-speed lines: 0.03-0.06).", required=True,
         plausible=Range(0.001, 1.0, "tread wear is 0.001-1 mm of radius per 10,000 km")),
    _num("km_per_day", "km/day", "Distance a trainset runs a day: turns km into dates.",
         plausible=Range(1.0, 10_000.0, "a trainset runs 1-10,000 km a day")),
    Key("start_date", Kind.DATE, "The date the plan starts from (with km_per_day, km become dates)."),
    Key("law", Kind.CHOICE, "Wear law: paper (eq. 19 of the paper) or energy (a sensitivity study).",
        default=DEFAULT_WEAR_LAW, choices=WEAR_LAWS),
)  # fmt: skip
TURNING_KEYS = (
    _num("interval_km", "km", "Routine turning interval (EMUs of this class: 150,000-250,000 km).",
         default=d.TURNING_INTERVAL_KM,
         plausible=Range(5_000.0, 2_000_000.0, "wheels are turned every 5,000-2,000,000 km")),
    _num("cut_mm", "mm", "Diameter a routine turning removes, at least.", default=d.ROUTINE_CUT_MM,
         plausible=Range(0.1, 30.0, "a turning removes 0.1-30 mm of diameter")),
    Key("next_km", Kind.MAP, "Per trainset: km from now to its next scheduled turning.", "km",
        default={}, item=_num("", "km", "", sign="nonnegative")),
    Key("next_date", Kind.MAP, "Per trainset: the date of its next scheduled turning.", default={},
        item=Key("", Kind.DATE, "")),
    _num("bogie_difference_mm", "mm", "Largest diameter difference within a bogie after a turning.",
         default=d.BOGIE_DIFFERENCE_MM, sign="nonnegative", plausible=DIFFERENCE_MM),
    _num("car_difference_mm", "mm", "Largest diameter difference within a car after a turning.",
         default=d.CAR_DIFFERENCE_MM, sign="nonnegative", plausible=DIFFERENCE_MM),
    _num("unscheduled_window_km", "km", "How long before the last safe km an unscheduled turning may be done.",
         default=d.UNSCHEDULED_WINDOW_KM),
    Key("lathe_wheelsets_per_visit", Kind.WHOLE, "The most wheelsets one lathe shift of a visit turns or "
        "replaces.", "wheelsets", default=d.LATHE_WHEELSETS_PER_VISIT, whole=(1, 10_000)),
    _num("visit_equivalent_mm", "mm", "What the level choice counts one off-routine visit as, in diameter.",
         default=d.VISIT_EQUIVALENT_MM, sign="nonnegative", plausible=DIFFERENCE_MM),
)  # fmt: skip
STRUCTURE_KEYS = (
    Key("id_pattern", Kind.TEXT, "A regular expression (RE2) with named groups trainset and optionally car, "
        "bogie, axle, read from each wheelset id.", expects="a regular expression"),
    Key("axles_per_bogie", Kind.WHOLE, "Axles per bogie: the bogie of an axle number.", "axles", default=2,
        whole=(1, 100)),
)  # fmt: skip
_WEIGHT = _num("", "", "", sign="nonnegative")
RISK_KEYS = (
    _num("high_efolds_per_mm", "e-folds per mm", "A polygon growing at least this fast is high risk.",
         default=d.RiskThresholds.high_efolds_per_mm, sign="any"),
    _num("medium_efolds_per_mm", "e-folds per mm", "A polygon growing faster than this is medium risk.",
         default=d.RiskThresholds.medium_efolds_per_mm, sign="any"),
    _num("reference_polygon_um", "um", "The polygon whose growth is stated in um per 10,000 km.",
         default=d.RiskThresholds.reference_polygon_um),
    _num("high_probability", "", "The plan acts from this probability of high-risk growth.",
         default=d.HIGH_PROBABILITY, maximum=1.0),
    _num("measured_polygon_db", "dB re 1 um", "A measured polygon at least this large is flagged.",
         default=d.MEASURED_POLYGON_DB, sign="any"),
    Key("wear_law_weights", Kind.MAP, "Weights over the wear laws for the probabilities (not all zero).",
        choices=WEAR_LAWS, item=_WEIGHT),
    Key("lateral_reading_weights", Kind.MAP, "Weights over readings of the lateral modal mass, by preset "
        "or vehicle file (the fleet's own vehicle above zero).", item=_WEIGHT),
)  # fmt: skip
PLANNING_KEYS = (
    _num("horizon_km", "km", "How far ahead the plan looks.", default=d.HORIZON_KM,
         plausible=Range(1_000.0, 5_000_000.0, "a plan looks 1,000-5,000,000 km ahead")),
    _num("reprofile_margin_mm", "mm", "Diameter kept between a window's lower edge and the turned diameter.",
         default=d.REPROFILE_MARGIN_MM, sign="nonnegative"),
)  # fmt: skip
PROFILE_KEYS = (
    _num("uniform_kmh", "km/h", "Speed spread evenly over level +- this.", sign="nonnegative",
         plausible=SPEED_SPREAD_KMH),
    _num("sd_kmh", "km/h", "Speed normally distributed about the level with this standard deviation.",
         sign="nonnegative", plausible=SPEED_SPREAD_KMH),
    Key("histogram_csv", Kind.PATH, "A CSV of from_kmh, to_kmh, share: measured shares of distance per speed "
        "bin (one level only)."),
)  # fmt: skip
#: A measured f2 relative to the model's: a check against the vehicle (the loader's).
F2_RELATIVE = Range(0.8, 1.2, "a measured f2 within +-20 % of the model's, else the vehicle file is the wrong one")
FREQUENCY_KEYS = (
    _num("value", "Hz", "The measured fixed frequency f2.", required=True),
    _num("sd_hz", "Hz", "Its standard deviation.", sign="nonnegative",
         plausible=Range(0.0, 50.0, "an f2 standard deviation of 0-50 Hz")),
)  # fmt: skip
WORKBOOK_KEYS = (
    Key("file", Kind.PATH, "The workbook (xlsx, xls or ods).", required=True),
    Key(
        "sheet",
        Kind.CUSTOM,
        "The sheet to read, by name or number (default: the first with the columns).",
        schema={"type": ["string", "integer"]},
    ),
)
WHEELSET_DEFAULT_KEYS = (
    _num("km_since_reprofile", "km", "What a wheelset without km_since_reprofile takes (only where the "
         "records really lack it: the plan notes every wheelset that took it).", sign="nonnegative",
         plausible=KM_SINCE_REPROFILE),
)  # fmt: skip
#: The wheelset fields (inline or CSV columns); any other field is carried through to the reports as text.
WHEELSET_FIELDS = (
    Key("id", Kind.TEXT, "The wheelset id, kept exactly as written.", required=True),
    _num("diameter_mm", "mm", "Wheel diameter now.", required=True, plausible=DIAMETER_MM),
    _num("speed_kmh", "km/h", "The speed level the wheelset runs at (one of speed_levels_kmh).", required=True,
         plausible=SPEED_KMH),
    _num("km_since_reprofile", "km", "Distance since its last turning.", sign="nonnegative",
         plausible=KM_SINCE_REPROFILE),
    Key("trainset", Kind.TEXT, "The trainset it belongs to (or structure.id_pattern)."),
    Key("car", Kind.TEXT, "Its car in the trainset."),
    Key("bogie", Kind.TEXT, "Its bogie in the car."),
)  # fmt: skip


def _wheelset_schema() -> dict[str, Any]:
    """A wheelset of the inline list: its numbers may also be written as text (read as the number)."""
    out = _object_schema(WHEELSET_FIELDS, closed=False)
    for key in WHEELSET_FIELDS:
        if key.kind is Kind.NUMBER:
            out["properties"][key.name]["type"] = ["number", "string"] if key.required else ["number", "string", "null"]
    return out


def _parse_atlas(doc: YamlDocument, value: Any, path: tuple) -> str | Path | None:
    if value is None or value == "none":
        return None
    if value in ("shipped", "fast"):
        return value
    return resolve_path(doc, value, *path)


#: The fleet file's keys. The loader reads the CUSTOM ones without a parse function with their context.
FLEET_KEYS: tuple[Key, ...] = (
    Key("name", Kind.TEXT, "The fleet's name (for the reader; not used by the plan)."),
    Key("description", Kind.TEXT, "What the fleet file describes (for the reader)."),
    Key("vehicle", Kind.TEXT, "A shipped preset (crh3, crh3-modal) or a vehicle YAML path relative to this "
        "file (wheelmaint calibrate writes one).", default="crh3", expects="a preset name or a vehicle YAML path"),
    Key("atlas", Kind.CUSTOM, "The growth atlas: shipped (the one for this vehicle), none (measure the growth "
        "now), fast (compute it now by the linear-response solver) or an atlas file.", default="shipped",
        parse=_parse_atlas, schema={"anyOf": [{"enum": ["shipped", "none", "fast"]}, _PATH_SCHEMA, {"type": "null"}]}),
    Key("fixed_frequency_hz", Kind.CUSTOM, "A measured fixed frequency f2, or {value, sd_hz} (a bare number "
        "means sd 0); within +-20 % of the model's.", "Hz", keys=FREQUENCY_KEYS,
        schema={"anyOf": [{"type": "number", "exclusiveMinimum": 0}, _object_schema(FREQUENCY_KEYS)]}),
    Key("fixed_frequency_from", Kind.PATH, "A roundness campaign CSV to fit f2 to when the plan runs "
        "(as fit-frequency); not with fixed_frequency_hz."),
    Key("measurements_csv", Kind.PATH, "A roundness campaign: wheelsets with a measured polygon at or above "
        "risk.measured_polygon_db are flagged."),
    Key("speed_levels_kmh", Kind.CUSTOM, "The speed levels the operator may choose from.", "km/h",
        required=True, parse=economics.speed_levels, schema={"anyOf": [{"type": "array", "minItems": 1,
        "uniqueItems": True, "items": {"type": "number", "minimum": SPEED_KMH.low,
        "maximum": SPEED_KMH.high}}, economics.DEMAND_SCHEMA]}),
    _num("speed_variation_kmh", "km/h", "Uniform +- band of speed about each level (0: the paper's constant "
         "speed).", default=d.SPEED_VARIATION_KMH, sign="nonnegative", plausible=SPEED_SPREAD_KMH),
    Key("speed_profile", Kind.CUSTOM, "Per level (or 'default'): exactly one of uniform_kmh, sd_kmh, "
        "histogram_csv.", keys=PROFILE_KEYS, schema={"type": ["object", "null"],
        "propertyNames": {"anyOf": [{"const": "default"}, {"pattern": "^[0-9]+([.][0-9]+)?$"}]},
        "additionalProperties": {**_object_schema(PROFILE_KEYS), "minProperties": 1, "maxProperties": 1}}),
    Key("wheel", Kind.SECTION, "The wheel life.", required=True, keys=WHEEL_KEYS),
    Key("wear", Kind.SECTION, "Natural tread wear and the calendar.", required=True, keys=WEAR_KEYS),
    Key("turning", Kind.SECTION, "The routine turning cycle.", default={}, keys=TURNING_KEYS),
    Key("structure", Kind.SECTION, "Trainset, car and bogie: from columns, or from the id.", default={},
        keys=STRUCTURE_KEYS),
    Key("risk", Kind.SECTION, "Risk thresholds.", default={}, keys=RISK_KEYS),
    Key("planning", Kind.SECTION, "The planning horizon.", default={}, keys=PLANNING_KEYS),
    Key("csv_dialect", Kind.CHOICE, "The CSV files' dialect: standard, or eu (semicolon, decimal comma).",
        default="standard", choices=CSV_DIALECTS),
    Key("outputs", Kind.CUSTOM, "Which report files to write: csv, html, xlsx, png, or all.",
        schema={"anyOf": [{"type": "array", "minItems": 1, "items": {"enum": ["csv", "html", "xlsx", "png", "all"]}},
                          {"type": "string"}]}),
    Key("wheelsets", Kind.CUSTOM, "The wheelsets inline (and/or wheelsets_csv, wheelsets_xlsx); any other "
        "field is carried through to the reports.", keys=WHEELSET_FIELDS,
        schema={"type": "array", "items": _wheelset_schema()}),
    Key("wheelsets_csv", Kind.PATH, "A CSV file of the wheelsets (the fields of 'wheelsets' as columns)."),
    Key("wheelsets_xlsx", Kind.CUSTOM, "A workbook of the wheelsets: a path, or {file, sheet}.",
        keys=WORKBOOK_KEYS, schema={"anyOf": [_PATH_SCHEMA, _object_schema(WORKBOOK_KEYS)]}),
    Key("wheelset_defaults", Kind.SECTION, "Fleet-wide values for wheelset fields the records really lack.",
        default={}, keys=WHEELSET_DEFAULT_KEYS),
    _num("max_operating_speed_kmh", "km/h", "A maximum operating speed below the vehicle file's (a line's or "
         "an operator's limit).", plausible=SPEED_KMH),
    Key("costs", Kind.CUSTOM, "The prices of the plan's decisions (EUR; each not given keeps its default).",
        parse=economics.costs_from_mapping, schema=economics.costs_schema()),
    Key("policy", Kind.CUSTOM, "Turning targets: rule (the default), optimal or routine (docs/decisions.md).",
        parse=economics.policy_from_value, schema={"anyOf": [{"enum": list(economics.POLICIES)}, {"type": "null"}]}),
    Key("vehicle_uncertainty", Kind.CUSTOM, "Vehicle parameters known to a standard deviation (% of the value): "
        "the plan integrates its risk over them too.", parse=uncertainty.parse_vehicle_uncertainty,
        schema=uncertainty.vehicle_uncertainty_schema()),
)  # fmt: skip

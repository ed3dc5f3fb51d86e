"""The wheelset list of a fleet file (inline, a CSV file or a workbook sheet) and the fleet structure
(trainset, car, bogie from columns or from the id), each problem an :class:`~wheelmaint.errors.InputError`
naming the file, the line (or cell) and the wheelset.

The fields and their ranges are :data:`~wheelmaint.fleet.schema.WHEELSET_FIELDS`; this module reads them
row by row (inline) or column by column (a table of text cells), which the key-by-key validator of the
schema does not do.
"""

from __future__ import annotations

import difflib
import math
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from ..errors import InputError
from ..io.csvread import CsvTable, parse_numbers, read_csv_table
from ..io.text import cell_problem, id_problem
from ..io.xlsxread import is_workbook, read_sheet_table
from ..io.yamlio import YamlDocument
from ..ranges import Range
from .schema import WHEELSET_FIELDS, checked_number

__all__ = [
    "WHEELSET_COLUMNS",
    "STRUCTURE_COLUMNS",
    "MAX_CSV_BYTES",
    "NEW_WHEEL_TOLERANCE_MM",
    "NUMBER_RANGES",
    "inline_wheelsets",
    "table_wheelsets",
    "fleet_structure",
    "check_wheelsets",
    "structure_label",
]

#: The wheelset columns every wheelset has (the first three required), then the structure columns.
WHEELSET_COLUMNS = tuple(k.name for k in WHEELSET_FIELDS[:4])
STRUCTURE_COLUMNS = tuple(k.name for k in WHEELSET_FIELDS[4:])
MAX_CSV_BYTES = 500_000_000
#: How far above wheel.new_diameter_mm a wheelset may be [mm]: a new wheel is within a few tenths of its
#: nominal diameter; 2 mm also leaves room for a nominal diameter rounded down in the fleet file.
NEW_WHEEL_TOLERANCE_MM = 2.0
#: Inline wheelset fields read as numbers; every other field (id, trainset, car, bogie, a depot's own
#: columns) is text, read as the exact characters written.
NUMBER_FIELDS = ("diameter_mm", "speed_kmh", "km_since_reprofile")
_NUMBER_SPECS = tuple(k for k in WHEELSET_FIELDS if k.name in NUMBER_FIELDS)
#: The plausible range of each number field (the schema's, by field name; a measurement campaign's too).
NUMBER_RANGES: dict[str, Range] = {k.name: k.plausible for k in _NUMBER_SPECS if k.plausible is not None}


def _missing_hint(key: str) -> str:
    return f" (state it, or give the fleet file 'wheelset_defaults: {{{key}: ...}}' where it is really unknown)"


def inline_wheelsets(doc: YamlDocument, items: Any, defaults: dict[str, float]) -> pd.DataFrame:
    """The fleet file's inline ``wheelsets`` list as a frame (one row a wheelset, ``_where`` its line).

    ``defaults`` is the file's ``wheelset_defaults``: a wheelset lacking such a field takes it, and the
    column ``_default_FIELD`` says which did.
    """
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
    for spec in _NUMBER_SPECS:
        key = spec.name
        value = defaults[key] if key in defaults and row.get(f"_default_{key}") else item.get(key)
        if value is None or value == "":
            raise InputError(f"{where(key)}: missing field '{key}'{_missing_hint(key)}")
        if isinstance(value, str):
            try:
                value = float(value)
            except ValueError:
                raise InputError(f"{where(key)}: {key} must be a number, got {value!r}") from None
        row[key] = NUMBER_RANGES[key].check(where(key), key, checked_number(where(key), key, value, spec.sign))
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


def table_wheelsets(path: Path, dialect: str, defaults: dict[str, float], sheet: str | None = None) -> pd.DataFrame:
    """The wheelsets of a CSV file or of a workbook's ``sheet`` (by the file's ending) as a frame, as
    :func:`inline_wheelsets` (``_where``: the row's file and line or cell)."""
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
    for key, plausible in NUMBER_RANGES.items():
        plausible.check_column(out[key].to_numpy(dtype=float), key, lambda i: f"{table.cell(i, key)}: {label(i)}")  # noqa: B023 (called here)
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


def fleet_structure(doc: YamlDocument, structure: dict, wheelsets: pd.DataFrame) -> tuple[pd.DataFrame, str]:
    """Fill trainset, car and bogie from columns or from structure.id_pattern's named groups.

    ``structure`` is the fleet file's ``structure`` section as :func:`~wheelmaint.fleet.schema.read_section`
    returns it. Returns the wheelsets with the columns trainset, car and bogie (car and bogie as keys,
    tuples of names) and where the structure came from ("columns", "id_pattern" or "none").
    """
    axles = structure["axles_per_bogie"]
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
    ids, trainsets, car_ids, bogie_ids = (frame[c].to_numpy(dtype=object).tolist() for c in ("id", *STRUCTURE_COLUMNS))
    cars = [(t,) if c == "" else (t, c) for t, c in zip(trainsets, car_ids, strict=True)]
    bogies = [(i,) if b == "" else car + (b,) for i, car, b in zip(ids, cars, bogie_ids, strict=True)]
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


def check_wheelsets(doc: YamlDocument, wheelsets: pd.DataFrame, levels_kmh: tuple[float, ...], new_mm: float) -> None:
    """Refuse an empty fleet, a duplicate id, a speed off the levels and a diameter above new."""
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
    _check_above_new(wheelsets, new_mm)

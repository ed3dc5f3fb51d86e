"""The atlas file: its SQLite schema, its meta table, reading and checking its growth table.

The file format is described in :mod:`wheelmaint.atlas.store`. Moved from there (issue 24).
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import math
import sqlite3
from collections.abc import Iterator
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from ..errors import InputError
from ..laws.names import WEAR_LAWS
from ..parameters import VehicleParameters
from ..ranges import Range
from ..wear.fingerprint import model_version
from ..wear.growth import FAMILIES, GrowthSettings

#: Version of the file layout (tables and columns), not of the physics.
ATLAS_FORMAT = 1


@dataclass(frozen=True)
class Column:
    """One column of the growth table: its SQL type, whether it may be NULL, and for a number the
    :class:`~wheelmaint.ranges.Range` it may hold (with the reason an error names). An INTEGER column must
    hold whole numbers; the TEXT column (``wear_law``) is checked against the wear laws."""

    name: str
    sql_type: str
    nullable: bool
    plausible: Range | None = None

    @property
    def sql(self) -> str:
        """The column's definition in the SQL schema."""
        return f'"{self.name}" {self.sql_type}' + ("" if self.nullable else " NOT NULL")


# the ranges several columns share
_FLAG = Range(0.0, 1.0, "0 or 1")
_DETUNING = Range(-1.0, 1.0, "a detuning within +-1 order")
#: The growth table, one row per column, in the file's order. Growth and phase are bounded by what the model
#: can produce (the shipped CRH3 atlas stays within 85 e-folds/mm and 74 rad/mm; 1,000 leaves a wide margin),
#: the rest by what the grid and the measurement are.
COLUMNS: tuple[Column, ...] = (
    Column("speed_kmh", "REAL", False, Range(1.0, 1000.0, "a grid speed of 1-1,000 km/h")),
    Column("wear_law", "TEXT", False),
    Column(
        "family",
        "INTEGER",
        False,
        Range(min(FAMILIES), max(FAMILIES), f"an order family {min(FAMILIES)}-{max(FAMILIES)}"),
    ),
    Column("coincident", "INTEGER", False, _FLAG),
    Column("nominal_detuning", "REAL", False, _DETUNING),
    Column("detuning", "REAL", True, _DETUNING),
    Column("order", "INTEGER", False, Range(1.0, 10_000.0, "a polygon order of 1-10,000")),
    Column("diameter_mm", "REAL", False, Range(100.0, 3000.0, "a wheel diameter of 100-3,000 mm")),
    Column("order_ratio", "REAL", True, Range(0.0, 10_000.0, "an order ratio of 0-10,000")),
    Column("model_frequency_hz", "REAL", False, Range(1e-3, 1e5, "a frequency of 0.001 Hz-100 kHz")),
    Column("in_band", "INTEGER", False, _FLAG),
    Column("resolved", "INTEGER", False, _FLAG),
    Column(
        "efolds_per_mm", "REAL", True, Range(-1000.0, 1000.0, "a growth the model can produce, |e-folds/mm| <= 1,000")
    ),
    Column("phase_rad_per_mm", "REAL", True, Range(-10_000.0, 10_000.0, "a phase drift of |rad/mm| <= 10,000")),
    Column("seed_free_um_per_mm", "REAL", True, Range(0.0, 1e6, "a seed-free amplitude of 0-1e6 um/mm")),
    Column("revolutions", "INTEGER", True, Range(0.0, 1e9, "0-1e9 revolutions")),
    Column("radial_wear_um", "REAL", True, Range(0.0, 1e6, "a radial wear of 0-1e6 um")),
)
GROWTH_COLUMNS = tuple(c.name for c in COLUMNS)
#: What each number column of the growth table may hold: (integer?, low, high, NULL allowed?, why), from
#: :data:`COLUMNS`.
ATLAS_RANGES: dict[str, tuple[bool, float, float, bool, str]] = {
    c.name: (c.sql_type == "INTEGER", c.plausible.low, c.plausible.high, c.nullable, c.plausible.why)
    for c in COLUMNS
    if c.plausible is not None
}


_KEY = ("speed_kmh", "wear_law", "family", "coincident", "nominal_detuning")


_SCHEMA = (
    "CREATE TABLE IF NOT EXISTS meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);\n"
    f"CREATE TABLE IF NOT EXISTS growth ({', '.join(c.sql for c in COLUMNS)}, PRIMARY KEY ({', '.join(_KEY)}));\n"
)


def _table_digest(table: pd.DataFrame) -> str:
    ordered = table.sort_values(list(_KEY)).reset_index(drop=True)[list(GROWTH_COLUMNS)]
    text = ordered.to_csv(index=False, float_format="%.17g", lineterminator="\n")
    return hashlib.sha256(text.encode()).hexdigest()


#: Files whose table matched its checksum in this process, by (path, mtime, size, checksum): the
#: check costs about 0.3 s on the shipped atlas and a planner script may load it many times.
_VERIFIED: set[tuple[str, int, int, str]] = set()


def _verified_key(path: Path, recorded: str | None) -> tuple[str, int, int, str]:
    stat = path.stat()
    return (str(path.resolve()), stat.st_mtime_ns, stat.st_size, str(recorded))


def _digest_matches(path: Path, table: pd.DataFrame, recorded: str | None) -> bool:
    key = _verified_key(path, recorded)
    if key in _VERIFIED:
        return True
    if _table_digest(table) != recorded:
        return False
    _VERIFIED.add(key)
    return True


def _mark_verified(path: Path, digest: str) -> None:
    """The file was just written with this digest: the next load need not hash it again."""
    _VERIFIED.add(_verified_key(path, digest))


@contextlib.contextmanager
def _connect(path: Path, *, create: bool = False) -> Iterator[sqlite3.Connection]:
    if not create:
        _check_regular_file(path)
    try:
        connection = sqlite3.connect(str(path), timeout=30.0)
    except sqlite3.Error as exc:
        raise InputError(f"{path}: cannot open the atlas: {exc}") from None
    try:
        yield connection
    finally:
        connection.close()


def _check_regular_file(path: Path) -> None:
    if not path.exists():
        raise InputError(f"{path}: atlas file not found")
    if not path.is_file():
        raise InputError(f"{path}: the atlas must be a regular file")
    with open(path, "rb") as handle:
        if handle.read(16) != b"SQLite format 3\x00":
            raise InputError(f"{path}: not a wheelmaint growth atlas (not an SQLite database file)")


def _read_meta(connection: sqlite3.Connection, path: Path) -> dict[str, Any]:
    try:
        rows = connection.execute("SELECT key, value FROM meta").fetchall()
    except sqlite3.DatabaseError as exc:
        raise InputError(f"{path}: the atlas file is damaged or truncated ({exc})") from None
    try:
        return {key: json.loads(value) for key, value in rows}
    except json.JSONDecodeError:
        raise InputError(f"{path}: the atlas provenance (table meta) is damaged") from None


def _write_meta(connection: sqlite3.Connection, meta: dict[str, Any]) -> None:
    connection.executemany(
        "INSERT OR REPLACE INTO meta (key, value) VALUES (?, ?)",
        [(key, json.dumps(value, sort_keys=True)) for key, value in meta.items()],
    )


def _check_values(path: Path, table: pd.DataFrame) -> None:
    """Refuse a growth table with a value of the wrong type, not finite, NULL where it may not be, or
    outside :data:`ATLAS_RANGES`, naming the first bad row (its SQLite rowid) and column."""
    rowids = table["_rowid"].to_numpy()

    def refuse(mask: np.ndarray, column: str, why: str) -> None:
        if mask.any():
            i = int(np.argmax(mask))
            value = table[column].iloc[i]
            value = value.item() if isinstance(value, np.generic) else value
            raise InputError(
                f"{path}: growth table row {int(rowids[i])}: {column} = {value!r} is not {why}; the atlas is "
                "damaged or edited (rebuild it with `wheelmaint atlas build`)"
            )

    laws = table["wear_law"]
    refuse(~laws.isin(list(WEAR_LAWS)).to_numpy(), "wear_law", f"a wear law ({', '.join(WEAR_LAWS)})")
    for column, (integer, low, high, nullable, why) in ATLAS_RANGES.items():
        raw = table[column]
        # a numeric column holds no text; only an object column is looked at value by value
        is_text = (
            np.zeros(len(raw), dtype=bool)
            if raw.dtype.kind in "biuf"
            else raw.map(lambda v: isinstance(v, str | bytes)).to_numpy(dtype=bool)
        )
        refuse(is_text, column, f"a number ({why})")
        values = pd.to_numeric(raw, errors="coerce").to_numpy(dtype=float)
        null = raw.isna().to_numpy()
        if not nullable:
            refuse(null, column, f"given (NULL; {why})")
        with np.errstate(invalid="ignore"):
            bad = ~null & ~(np.isfinite(values) & (values >= low) & (values <= high))
            if integer:
                bad |= ~null & np.isfinite(values) & (values != np.round(values))
        refuse(bad, column, why)


def _read_table(connection: sqlite3.Connection, path: Path) -> pd.DataFrame:
    try:
        table = pd.read_sql_query("SELECT rowid AS _rowid, * FROM growth", connection)
    except (sqlite3.DatabaseError, pd.errors.DatabaseError) as exc:
        raise InputError(f"{path}: the atlas file is damaged or truncated ({exc})") from None
    missing = [c for c in GROWTH_COLUMNS if c not in table.columns]
    if missing:
        raise InputError(f"{path}: the atlas table lacks the column(s) {', '.join(missing)}")
    _check_values(path, table)
    return table.sort_values(list(_KEY)).reset_index(drop=True)[list(GROWTH_COLUMNS)]


def _settings_key(settings: GrowthSettings) -> dict:
    key = asdict(settings)
    key.pop("wear_law", None)
    return key


def _insert(connection: sqlite3.Connection, row: dict, verb: str = "INSERT OR REPLACE") -> None:
    columns = ", ".join(f'"{c}"' for c in GROWTH_COLUMNS)
    marks = ", ".join("?" for _ in GROWTH_COLUMNS)
    values = [None if isinstance(row[c], float) and math.isnan(row[c]) else row[c] for c in GROWTH_COLUMNS]
    connection.execute(f"{verb} INTO growth ({columns}) VALUES ({marks})", values)


def _store(connection: sqlite3.Connection, row: dict) -> None:
    _insert(connection, row)
    connection.commit()  # one transaction per point: an interruption keeps every finished one


def _provenance(
    vehicle: VehicleParameters, settings: GrowthSettings, grid: dict, *, complete: bool, method: str = "time-domain"
) -> dict:
    """The atlas's record of what it was measured with (the file's meta table)."""
    return {
        "build_method": method,
        "format": ATLAS_FORMAT,
        "vehicle": vehicle.name,
        "parameter_set_hash": vehicle.digest(),
        "parameters": vehicle.yaml_values(),
        "model_version": model_version(),
        "settings": _settings_key(settings),
        "grid": grid,
        "complete": complete,
    }


def _version() -> str:
    from .. import __version__

    return __version__

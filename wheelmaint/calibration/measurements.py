"""The fleet measurement file: measured polygon spectra of wheelsets, one row per measurement.

Columns (README, "Measurement file"), names case-insensitive, in any order:

- ``wheelset_id``: the wheelset (several rows per wheelset are allowed: repeated measurements
  within one reprofiling interval);
- ``measured_on``: ISO date of the measurement (optional column; cells may be empty);
- ``diameter_mm``: wheel diameter at the measurement [mm];
- ``speed_kmh``: the speed level the wheelset has run at since its last reprofiling [km/h];
- ``km_since_reprofile``: running since that reprofiling [km];
- ``order_1_db`` ... ``order_N_db``: peak amplitude of polygon order k [dB re 1 um], N >= 20,
  every order 1..N present; ``order_k_um`` [um] may stand for ``order_k_db`` (20 log10 of it).

Other columns are carried along as text. The file is a spreadsheet CSV
(:func:`~wheelmaint.io.csvread.read_csv_table`: regular files only, size cap, UTF-8 with or
without BOM, CRLF or LF, blank rows skipped, semicolon files refused unless read with
``--csv-dialect eu``). Every problem is one :class:`~wheelmaint.errors.InputError` line naming
``file:line: column``: implausible or missing values (ranges of
:data:`~wheelmaint.fleet.wheelsets.NUMBER_RANGES`; amplitudes :data:`AMPLITUDE_RANGE_DB` and
:data:`AMPLITUDE_RANGE_UM`), missing, duplicated or misnamed order columns, and km since
reprofiling going backwards for one wheelset (in date order when every row of the wheelset has a
date, else in file order).
"""

from __future__ import annotations

import datetime as dt
import difflib
import re
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, overload

import numpy as np
import pandas as pd
from numpy.typing import ArrayLike

from ..errors import InputError
from ..fleet.loader import MAX_CSV_BYTES, Fleet
from ..fleet.wheelsets import NUMBER_RANGES
from ..io.csvread import CsvTable, parse_number, read_csv_table

__all__ = [
    "AMPLITUDE_RANGE_DB",
    "AMPLITUDE_RANGE_UM",
    "MEASUREMENT_COLUMNS",
    "MIN_ORDERS",
    "Measurements",
    "chronological_order",
    "read_measurements",
    "wheelsets_not_in_fleet",
]

#: Columns every measurement file has (``measured_on`` is optional).
MEASUREMENT_COLUMNS = ("wheelset_id", "diameter_mm", "speed_kmh", "km_since_reprofile")
_OPTIONAL = ("measured_on",)
#: Fewest polygon orders a spectrum must give (orders 1..20 cover order n of CRH-class wheels at 300 km/h).
MIN_ORDERS = 20
#: Plausible polygon amplitudes [dB re 1 um]: -60 dB is 1 nm, +60 dB 1 mm (a wheel that must be replaced).
AMPLITUDE_RANGE_DB = (-60.0, 60.0)
#: The same in um; an amplitude below 1 nm (including 0) is read as -60 dB.
AMPLITUDE_RANGE_UM = (0.0, 1000.0)
_ORDER_COLUMN = re.compile(r"order_0*([0-9]+)_(db|um)")


class _FrameColumn:
    """A column of :attr:`Measurements.frame` read as a numpy array of ``dtype`` (read-only, like a property)."""

    def __init__(self, column: str, dtype: Any, doc: str) -> None:
        self.column, self.dtype, self.__doc__ = column, dtype, doc

    @overload
    def __get__(self, obj: None, owner: type | None = None) -> _FrameColumn: ...
    @overload
    def __get__(self, obj: Measurements, owner: type | None = None) -> np.ndarray: ...
    def __get__(self, obj: Measurements | None, owner: type | None = None) -> _FrameColumn | np.ndarray:
        return self if obj is None else obj.frame[self.column].to_numpy(dtype=self.dtype)

    def __set__(self, obj: Measurements, value: Any) -> None:
        raise AttributeError(f"{self.column}: a column of the frame, read-only")


@dataclass
class Measurements:
    """A validated measurement file.

    ``frame``: one row per measurement, in file order, with the columns wheelset_id (str),
    measured_on (datetime64, NaT where not given), diameter_mm [mm], speed_kmh [km/h],
    km_since_reprofile [km], line (the row's line in the file), then any extra columns (text).
    ``amplitudes_db``: (rows x N) polygon amplitudes of orders 1..N [dB re 1 um].
    ``units``: per order, "db" or "um" as the file gave it. ``path``: the file (None when built
    from arrays).
    """

    frame: pd.DataFrame
    amplitudes_db: np.ndarray = field(repr=False)
    units: tuple[str, ...] = ()
    path: Path | None = None

    def __len__(self) -> int:
        return len(self.frame)

    def to_frame(self) -> pd.DataFrame:
        """The measurements as one table: ``frame`` with a column ``order_K_db`` per order [dB re 1 um]."""
        orders = pd.DataFrame(
            self.amplitudes_db,
            index=self.frame.index,
            columns=[f"order_{k}_db" for k in range(1, self.n_orders + 1)],
        )
        return pd.concat([self.frame, orders], axis=1)

    @property
    def n_orders(self) -> int:
        """N, the highest polygon order measured (orders 1..N)."""
        return int(self.amplitudes_db.shape[1])

    ids = _FrameColumn("wheelset_id", object, "Each row's wheelset id (str).")
    dates = _FrameColumn("measured_on", "datetime64[ns]", "Measurement dates (datetime64[ns], NaT where not given).")
    diameters_mm = _FrameColumn("diameter_mm", float, "Each row's wheel diameter [mm].")
    speeds_kmh = _FrameColumn("speed_kmh", float, "Each row's speed level [km/h].")
    km_since_reprofile = _FrameColumn("km_since_reprofile", float, "Each row's distance since its turning [km].")
    lines = _FrameColumn("line", int, "Each row's line in the file.")

    def where(self, row: int, column: str | None = None) -> str:
        """``file:line`` of row ``row`` (0-based), and the column, for messages."""
        origin = f"{self.path}:{self.lines[row]}" if self.path is not None else f"row {row + 1}"
        return origin + (f": {column}" if column else "")

    def file_table(self, unit: str = "db") -> pd.DataFrame:
        """The rows laid out as a measurement file: amplitudes in dB re 1 um (``unit="db"``) or um ("um")."""
        if unit not in ("db", "um"):
            raise InputError(f"amplitude unit must be 'db' or 'um', got {unit!r}")
        table = self.frame[["wheelset_id", "measured_on", *MEASUREMENT_COLUMNS[1:]]].copy()
        values = self.amplitudes_db if unit == "db" else 10.0 ** (self.amplitudes_db / 20.0)
        orders = pd.DataFrame(values, columns=[f"order_{k}_{unit}" for k in range(1, self.n_orders + 1)])
        return pd.concat([table.reset_index(drop=True), orders], axis=1)

    def select(self, rows: Sequence[int] | np.ndarray) -> Measurements:
        """The measurements of ``rows`` (indices), in that order."""
        index = np.asarray(rows, dtype=int)
        return Measurements(
            self.frame.iloc[index].reset_index(drop=True), self.amplitudes_db[index], self.units, self.path
        )

    @classmethod
    def from_arrays(
        cls,
        wheelset_ids: Sequence[str],
        diameters_mm: ArrayLike,
        speeds_kmh: ArrayLike,
        km_since_reprofile: ArrayLike,
        amplitudes_db: ArrayLike,
        *,
        measured_on: Sequence[dt.date | None] | None = None,
        path: Path | None = None,
        lines: Sequence[int] | None = None,
    ) -> Measurements:
        """Measurements built in Python (e.g. a synthetic campaign, or a runout export's orders), checked like
        a file's rows; ``path`` and ``lines`` (each row's line in it) locate a message."""
        amplitudes = np.asarray(amplitudes_db, dtype=float)
        ids = [str(i).strip() for i in wheelset_ids]
        rows = len(ids)
        if amplitudes.ndim != 2 or amplitudes.shape[0] != rows:
            raise InputError(f"amplitudes_db must be a (rows x orders) array with {rows} rows")
        dates = [None] * rows if measured_on is None else list(measured_on)
        frame = pd.DataFrame(
            {
                "wheelset_id": ids,
                "measured_on": pd.to_datetime(pd.Series(dates, dtype=object)),
                "diameter_mm": np.asarray(diameters_mm, dtype=float),
                "speed_kmh": np.asarray(speeds_kmh, dtype=float),
                "km_since_reprofile": np.asarray(km_since_reprofile, dtype=float),
                "line": np.arange(1, rows + 1) if lines is None else np.asarray(lines, dtype=int),
            }
        )
        out = cls(frame, amplitudes, ("db",) * amplitudes.shape[1], None if path is None else Path(path))
        _check_orders_count(amplitudes.shape[1], "amplitudes_db")
        where = lambda i, column=None: out.where(i, column)  # noqa: E731
        for i, ident in enumerate(ids):
            if not ident:
                raise InputError(f"{where(i, 'wheelset_id')}: wheelset_id is empty")
        for key in ("diameter_mm", "speed_kmh", "km_since_reprofile"):
            _check_plausible(frame[key].to_numpy(dtype=float), key, key, where, ids)
        low, high = AMPLITUDE_RANGE_DB
        for j in range(amplitudes.shape[1]):
            cells = [f"{a!r}" for a in amplitudes[:, j]]
            at = lambda i, j=j: out.where(i, f"order_{j + 1}_db")  # noqa: E731
            _check_amplitudes(amplitudes[:, j], cells, low, high, "dB re 1 um", j, at, ids)
        _check_chronology(out)
        return out


def read_measurements(path: str | Path, *, dialect: str = "standard") -> Measurements:
    """Read and check a measurement file (see the module docstring).

    Parameters
    ----------
    path
        The CSV file.
    dialect
        "standard" (comma, decimal point) or "eu" (semicolon, decimal comma).

    Returns
    -------
    Measurements
        One row per measurement, amplitudes in dB re 1 um.

    Raises
    ------
    InputError
        One line naming ``file:line: column`` for the first problem found.
    """
    table = read_csv_table(path, what="measurement file", dialect=dialect, max_bytes=MAX_CSV_BYTES)
    orders, units, order_columns = _order_columns(table)
    _check_header(table, set(order_columns))
    if not table.rows:
        raise InputError(f"{table.path}: the measurement file has a header but no measurements")
    ids = [cell.strip() for cell in table.column("wheelset_id")]
    where = table.where
    for i, ident in enumerate(ids):
        if not ident:
            raise InputError(f"{where(i, table.original_names['wheelset_id'])}: wheelset_id is empty")
    frame = pd.DataFrame({"wheelset_id": ids})
    frame["measured_on"] = _dates(table, ids)
    for key in ("diameter_mm", "speed_kmh", "km_since_reprofile"):
        values = _numbers(table, key, ids)
        _check_plausible(values, key, table.original_names[key], where, ids)
        frame[key] = values
    frame["line"] = np.asarray(table.lines, dtype=int)
    known = set(MEASUREMENT_COLUMNS) | set(_OPTIONAL) | set(order_columns)
    for column in table.columns:
        if column not in known:
            frame[column] = table.column(column)
    amplitudes = np.empty((len(ids), len(orders)))
    for j, column in enumerate(order_columns):
        amplitudes[:, j] = _amplitudes(table, column, units[j], j, ids)
    out = Measurements(frame, amplitudes, tuple(units), table.path)
    _check_chronology(out)
    return out


def wheelsets_not_in_fleet(measurements: Measurements, fleet: Fleet | Iterable[str]) -> list[str]:
    """Wheelset ids of ``measurements`` that ``fleet`` (a Fleet, or its ids) does not have, in file order.

    The planner warns about them: a measured wheelset that is not in the fleet is often a typing error.
    """
    known = set(fleet.wheelsets["id"].astype(str)) if isinstance(fleet, Fleet) else {str(i) for i in fleet}
    return list(dict.fromkeys(str(i) for i in measurements.ids if str(i) not in known))


# --- header -------------------------------------------------------------------------------------


def _order_columns(table: CsvTable) -> tuple[list[int], list[str], list[str]]:
    """Orders 1..N with their unit and column, in order; refuses gaps, duplicates and N < MIN_ORDERS."""
    found: dict[int, str] = {}
    for column in table.columns:
        match = _ORDER_COLUMN.fullmatch(column)
        if match is None:
            if column.startswith("order"):
                raise InputError(
                    f"{table.path}:1: {table.original_names[column]}: not an order column: name them "
                    "order_K_db (dB re 1 um) or order_K_um (um), K = 1, 2, ..."
                )
            continue
        order = int(match.group(1))
        name = table.original_names[column]
        if order < 1:
            raise InputError(f"{table.path}:1: {name}: polygon orders start at 1")
        if order in found:
            first = table.original_names[found[order]]
            raise InputError(f"{table.path}:1: {name}: order {order} is given twice ({first} and {name})")
        found[order] = column
    if not found:
        raise InputError(
            f"{table.path}:1: no order columns: give order_1_db ... order_N_db (dB re 1 um, N >= {MIN_ORDERS}) "
            "or order_K_um (um)"
        )
    top = max(found)
    missing = [k for k in range(1, top + 1) if k not in found]
    if missing:
        raise InputError(
            f"{table.path}:1: order_{missing[0]}_db: order {missing[0]} is missing: the order columns must run "
            f"1..N without gaps (found {len(found)} orders up to {top})"
        )
    _check_orders_count(top, f"{table.path}:1: order_{top + 1}_db")
    columns = [found[k] for k in range(1, top + 1)]
    units = [_ORDER_COLUMN.fullmatch(c).group(2) for c in columns]  # type: ignore[union-attr]
    return list(range(1, top + 1)), units, columns


def _check_orders_count(count: int, where: str) -> None:
    if count < MIN_ORDERS:
        raise InputError(
            f"{where}: the spectra give orders 1..{count}, at least 1..{MIN_ORDERS} are needed "
            f"(order n of CRH-class wheels is about 19-24)"
        )


def _check_header(table: CsvTable, order_columns: set[str]) -> None:
    for name in MEASUREMENT_COLUMNS:
        if name in table.columns:
            continue
        others = [c for c in table.columns if c not in order_columns]
        near = difflib.get_close_matches(name, others, n=1, cutoff=0.8)  # never echo a whole header
        hint = f" (is '{table.original_names[near[0]]}' meant to be it?)" if near else ""
        raise InputError(f"{table.path}:1: {name}: missing column '{name}'{hint}")


# --- cells --------------------------------------------------------------------------------------


def _label(ids: Sequence[str], i: int) -> str:
    return f"wheelset '{ids[i]}'"


def _numbers(table: CsvTable, key: str, ids: Sequence[str]) -> np.ndarray:
    cells = table.column(key)
    values = np.array([parse_number(c, table.dialect) for c in cells], dtype=float)
    bad = ~np.isfinite(values)
    if bad.any():
        i = int(np.argmax(bad))
        what = "is empty" if not cells[i] else f"must be a number, got {cells[i]!r}"
        raise InputError(f"{table.where(i, table.original_names[key])}: {_label(ids, i)}: {key} {what}")
    return values


def _check_plausible(values: np.ndarray, key: str, column: str, where: Callable, ids: Sequence[str]) -> None:
    NUMBER_RANGES[key].check_column(values, key, lambda i: f"{where(i, column)}: {_label(ids, i)}")


def _dates(table: CsvTable, ids: Sequence[str]) -> pd.Series:
    if "measured_on" not in table.columns:
        return pd.Series(pd.NaT, index=range(len(ids)), dtype="datetime64[ns]")
    out: list[dt.date | None] = []
    for i, cell in enumerate(table.column("measured_on")):
        if not cell:
            out.append(None)
            continue
        try:
            out.append(dt.date.fromisoformat(cell))
        except ValueError:
            raise InputError(
                f"{table.where(i, table.original_names['measured_on'])}: {_label(ids, i)}: measured_on must be an "
                f"ISO date like 2026-03-14, got {cell!r}"
            ) from None
    return pd.Series(pd.to_datetime(pd.Series(out, dtype=object)), dtype="datetime64[ns]")


def _amplitudes(table: CsvTable, column: str, unit: str, j: int, ids: Sequence[str]) -> np.ndarray:
    cells = table.column(column)
    values = np.array([parse_number(c, table.dialect) for c in cells], dtype=float)
    low, high = AMPLITUDE_RANGE_DB if unit == "db" else AMPLITUDE_RANGE_UM
    where = lambda i: table.where(i, table.original_names[column])  # noqa: E731
    _check_amplitudes(values, cells, low, high, "dB re 1 um" if unit == "db" else "um", j, where, ids)
    if unit == "um":
        with np.errstate(divide="ignore"):
            values = np.maximum(20.0 * np.log10(values), AMPLITUDE_RANGE_DB[0])
    return values


def _check_amplitudes(values, cells, low: float, high: float, unit: str, j: int, where, ids) -> None:
    """Amplitudes of order j + 1: finite numbers within [low, high] (one line naming the first bad cell).

    ``where(i)`` names row i and the order's column."""
    bad = ~(np.isfinite(values) & (values >= low) & (values <= high))
    if not bad.any():
        return
    i = int(np.argmax(bad))
    order = j + 1
    if not cells[i]:
        problem = "is empty: every order needs an amplitude"
    elif not np.isfinite(values[i]):
        problem = f"must be a finite number, got {cells[i]!r}"
    else:
        problem = f"{values[i]:g} {unit} is not plausible ({low:g} to {high:g} {unit})"
    raise InputError(f"{where(i)}: {_label(ids, i)}: order {order} amplitude {problem}")


def chronological_order(frame: pd.DataFrame) -> np.ndarray:
    """Row indices grouped by wheelset (in order of first appearance), each wheelset's rows oldest first.

    A wheelset's rows are in date order when every one of them has a date (ties in file order),
    else in file order.
    """
    ids = frame["wheelset_id"]
    first = pd.factorize(ids)[0]
    dates = frame["measured_on"]
    groups = dates.groupby(first)
    all_dated = (groups.transform("count") == groups.transform("size")).to_numpy()
    when = np.where(all_dated, dates.to_numpy(dtype="datetime64[ns]").astype(np.int64), 0)
    position = np.arange(len(frame))
    return np.lexsort((position, when, first))


def _check_chronology(measurements: Measurements) -> None:
    """km since reprofiling may not go backwards for one wheelset (date order when dated, else file order)."""
    frame = measurements.frame
    order = chronological_order(frame)
    ids = frame["wheelset_id"].to_numpy()[order]
    km = frame["km_since_reprofile"].to_numpy()[order]
    back = np.flatnonzero((ids[1:] == ids[:-1]) & (km[1:] < km[:-1]))
    if back.size:
        before, after = int(order[back[0]]), int(order[back[0] + 1])
        raise InputError(
            f"{measurements.where(after, 'km_since_reprofile')}: {_label(frame['wheelset_id'], after)}: "
            f"{km[back[0] + 1]:g} km since reprofiling after {km[back[0]]:g} km "
            f"({measurements.where(before)}{_date_text(frame, before)}): km cannot go backwards within "
            "one reprofiling interval (give a new interval a new wheelset_id)"
        )


def _date_text(frame: pd.DataFrame, row: int) -> str:
    date = frame["measured_on"].iloc[row]
    return "" if pd.isna(date) else f", measured on {date.date().isoformat()}"

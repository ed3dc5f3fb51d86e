"""CSV input as spreadsheets export it, and output as spreadsheets read it.

Every CSV wheelmaint reads (wheelsets, roundness measurements, speed histograms) goes through
:func:`read_csv_table`:

- only regular files are opened, up to a size cap; UTF-8 with or without a BOM; CRLF or LF;
- header names are matched case-insensitively (``ID`` is ``id``); a column given twice is refused;
- blank rows (every cell empty, as a spreadsheet's trailing rows are) are skipped;
- extra columns are kept (the caller carries them through to its outputs);
- two dialects: ``standard`` (comma, decimal point) and ``eu`` (semicolon, decimal comma, as a
  German or French Excel writes). A standard read of a semicolon file is refused with a message
  that names ``--csv-dialect eu``;
- every problem is an :class:`~wheelmaint.errors.InputError` naming the file, the line and the
  column.
"""

from __future__ import annotations

import csv
import difflib
import io
import math
import re
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..errors import InputError
from .yamlio import read_text_file

__all__ = ["CSV_DIALECTS", "CsvTable", "read_csv_table", "parse_number", "parse_numbers", "dialect_format"]

CSV_DIALECTS = ("standard", "eu")
_DECIMAL_COMMA = re.compile(r"^[-+]?\d+,\d+$")


@dataclass(frozen=True)
class _Dialect:
    delimiter: str
    decimal: str


_DIALECTS = {"standard": _Dialect(",", "."), "eu": _Dialect(";", ",")}


def dialect_format(dialect: str) -> _Dialect:
    """Delimiter and decimal mark of a dialect ("standard" or "eu")."""
    if dialect not in _DIALECTS:
        raise InputError(f"CSV dialect must be one of {', '.join(CSV_DIALECTS)}, got {dialect!r}")
    return _DIALECTS[dialect]


@dataclass
class CsvTable:
    """A read CSV: canonical column names (lower case, stripped), text cells, source line of each row."""

    path: Path
    columns: list[str]
    original_names: dict[str, str]
    rows: list[list[str]] = field(repr=False)
    lines: list[int] = field(repr=False)
    dialect: str = "standard"

    def column(self, name: str) -> list[str]:
        index = self.columns.index(name)
        return [row[index] if index < len(row) else "" for row in self.rows]

    def where(self, row: int, column: str | None = None) -> str:
        """``file:line`` (and the column) of data row ``row`` (0-based), for error messages."""
        return f"{self.path}:{self.lines[row]}" + (f": {column}" if column else "")

    def cell(self, row: int, column: str) -> str:
        """Where one cell of data row ``row`` is, for a message about that cell: ``file:line`` here
        (the message names the column itself); a workbook table gives ``file:sheet!C5``."""
        return f"{self.path}:{self.lines[row]}"

    def header_where(self) -> str:
        """Where the header is, for a message about a column: ``file:1`` (a workbook: ``file:sheet!A1``)."""
        return f"{self.path}:1"


def read_csv_table(
    path: str | Path,
    *,
    what: str,
    required: tuple[str, ...] = (),
    dialect: str = "standard",
    max_bytes: int = 500_000_000,
) -> CsvTable:
    """Read a CSV file a spreadsheet wrote (see the module docstring)."""
    path = Path(path)
    fmt = dialect_format(dialect)
    text = read_text_file(path, what=what, max_bytes=max_bytes)
    reader = csv.reader(io.StringIO(text, newline=""), delimiter=fmt.delimiter)
    try:
        header = next(reader)
    except StopIteration:
        raise InputError(f"{path}: {what} is empty") from None
    except csv.Error as exc:
        raise InputError(f"{path}:1: cannot read the header: {exc}") from None
    if dialect == "standard" and len(header) == 1 and ";" in header[0]:
        raise InputError(
            f"{path}:1: {what} is separated by semicolons (a European spreadsheet export); "
            "read it with --csv-dialect eu"
        )
    columns, original = canonical_header(header, lambda position: f"{path}:1")
    for name in required:
        if name not in columns:
            raise InputError(f"{path}:1: missing column '{name}' ({_header_hint(name, columns, original)})")
    rows, lines = [], []
    try:
        for row in reader:
            if all(not cell.strip() for cell in row):
                continue  # a blank row (spreadsheets often end with some)
            if len(row) > len(columns):
                raise InputError(
                    f"{path}:{reader.line_num}: {len(row)} cells, but the header names {len(columns)} columns"
                )
            rows.append([cell.strip() for cell in row] + [""] * (len(columns) - len(row)))
            lines.append(reader.line_num)
    except csv.Error as exc:
        raise InputError(f"{path}:{reader.line_num}: {exc}") from None
    return CsvTable(path, columns, original, rows, lines, dialect)


def _header_hint(name: str, columns: list[str], original: dict[str, str]) -> str:
    """What a missing-column message says of the header: its size, and a column that is nearly ``name``
    (a typo). The header itself is never echoed: a fleet may name a file that is not a CSV at all (a
    ``.env``, a key), and its first line must not reach a terminal or a log."""
    near = difflib.get_close_matches(name, columns, n=1, cutoff=0.8)
    if near:
        return f"is '{original[near[0]]}' meant to be it?"
    return f"the header has {len(columns)} column{'s' if len(columns) != 1 else ''}, none of them '{name}'"


def canonical_header(header: list[str], where: Callable[[int], str]) -> tuple[list[str], dict[str, str]]:
    """Lower-case, stripped column names and the names as written; ``where(j)`` locates column j (0-based)
    in the message refusing an empty or repeated name."""
    columns: list[str] = []
    original: dict[str, str] = {}
    for position, raw in enumerate(header):
        name = raw.strip().lower()
        if not name:
            raise InputError(f"{where(position)}: column {position + 1} has no name")
        if name in original:
            raise InputError(
                f"{where(position)}: column {position + 1} ('{raw.strip()}') has the name of column "
                f"{columns.index(name) + 1} "
                "(a column given twice)"
            )
        columns.append(name)
        original[name] = raw.strip()
    return columns, original


def parse_number(text: str, dialect: str = "standard") -> float:
    """One cell as a number (NaN when it is not one); ``eu`` reads a decimal comma."""
    cell = text.strip()
    if dialect == "eu":
        cell = cell.replace(" ", "").replace(".", "").replace(",", ".") if "," in cell else cell
    try:
        return float(cell)
    except ValueError:
        return math.nan


def parse_numbers(
    table: CsvTable,
    column: str,
    *,
    minimum: float | None = None,
    allow_zero: bool = True,
    allow_empty: bool = False,
    empty_value: float = math.nan,
    label: Callable[[int], str] | None = None,
) -> np.ndarray:
    """A column as floats; the first bad cell raises an InputError naming file, line, row id and column.

    ``minimum`` (exclusive unless ``allow_zero`` and it is 0) bounds the values; empty cells are
    ``empty_value`` when ``allow_empty``. ``label(row)`` names the row in the message (e.g. the id).
    """
    cells = table.column(column)
    values = np.array([parse_number(c, table.dialect) for c in cells], dtype=float)
    empty = np.array([c == "" for c in cells], dtype=bool)
    bad = ~np.isfinite(values)
    if allow_empty:
        values = np.where(empty, empty_value, values)
        bad &= ~empty
    if minimum is not None:
        below = values < minimum if allow_zero else values <= minimum
        bad |= below & ~(empty & allow_empty)
    if bad.any():
        i = int(np.argmax(bad))
        who = f" {label(i)}:" if label else ""
        need = "a number" if minimum is None else f"a number {'>=' if allow_zero else '>'} {minimum:g}"
        hint = ""
        if table.dialect == "standard" and _DECIMAL_COMMA.match(cells[i]):
            hint = " (a decimal comma: read the file with --csv-dialect eu, or csv_dialect: eu in the fleet file)"
        raise InputError(
            f"{table.cell(i, column)}:{who} {table.original_names[column]} must be {need}, got {cells[i]!r}{hint}"
        )
    return values

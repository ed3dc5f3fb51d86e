"""A worksheet read as the CSV reader reads a CSV: the wheelset list straight from a depot's workbook.

:func:`read_sheet_table` returns a :class:`~wheelmaint.io.csvread.CsvTable` whose cells are text,
so every rule and check of the CSV path applies unchanged. The workbook is read with
python-calamine (xlsx, xlsm, xlsb, xls and ods; chosen by ``bench/xlsx_read.py``). The
spreadsheet rules, beyond the CSV reader's (header names case-insensitive, extra columns kept,
blank rows skipped):

- **the header** is the first row that names every column in ``header_names`` (a title or notes
  row above it is passed over); without such a row in the first 50, the first non-empty row;
- **cells become text** the way the CSV path reads them: a real number as its shortest exact
  decimal (``917.6``; a whole number without ``.0``, so an id typed as 1001 stays ``1001``), a real
  date as ISO (``2026-03-04``; with its time if it has one), a number stored as text as it is
  (parsed by the CSV rules, so its decimal mark follows the dialect), TRUE/FALSE as written;
- **merged cells**: a cell merged over several rows (a trainset written once for its 32
  wheelsets) gives its value to every row of the range, in its first column; a row whose only
  content is one cell merged across columns (a group heading between trainsets) is skipped, as are
  empty rows;
- **every problem names** ``file:sheet!cell`` (``fleet.xlsx:Wheelsets!B7``).

The sheet is the one named, else the only one, else the first sheet with a header naming
``header_names``.
"""

from __future__ import annotations

import datetime as dt
import difflib
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ..errors import InputError
from .csvread import CsvTable, canonical_header, dialect_format
from .yamlio import check_regular_file

__all__ = ["WORKBOOK_SUFFIXES", "SheetTable", "is_workbook", "read_sheet_table", "cell_name"]

#: File name endings read as a workbook (everything calamine reads).
WORKBOOK_SUFFIXES = (".xlsx", ".xlsm", ".xlsb", ".xls", ".ods")
#: How far down a sheet the header is looked for.
HEADER_SEARCH_ROWS = 50


def is_workbook(path: str | Path) -> bool:
    """Whether ``path`` names a workbook (by its ending) rather than a CSV file."""
    return Path(path).suffix.lower() in WORKBOOK_SUFFIXES


def cell_name(row: int, column: int) -> str:
    """Excel's name of a cell from 0-based row and column: ``cell_name(4, 1) == "B5"``."""
    letters = ""
    column += 1
    while column:
        column, rest = divmod(column - 1, 26)
        letters = chr(ord("A") + rest) + letters
    return f"{letters}{row + 1}"


@dataclass
class SheetTable(CsvTable):
    """A worksheet as a :class:`CsvTable`; ``lines`` are sheet rows (1-based), locations are cells."""

    sheet: str = ""
    header_row: int = 1
    first_column: int = field(default=0, repr=False)

    def _cell(self, sheet_row: int, column: str | None) -> str:
        index = self.columns.index(column) if column in self.columns else 0
        return f"{self.path}:{self.sheet}!{cell_name(sheet_row - 1, self.first_column + index)}"

    def where(self, row: int, column: str | None = None) -> str:
        """``file:sheet!cell`` of data row ``row`` (its first cell, or the column's)."""
        return self._cell(self.lines[row], column) + (f": {column}" if column else "")

    def cell(self, row: int, column: str) -> str:
        """``file:sheet!C5``: the cell of ``column`` in data row ``row``."""
        return self._cell(self.lines[row], column)

    def header_where(self) -> str:
        """``file:sheet!A1``: the first cell of the header row."""
        return self._cell(self.header_row, None)


def read_sheet_table(
    path: str | Path,
    *,
    what: str,
    sheet: str | None = None,
    header_names: tuple[str, ...] = (),
    dialect: str = "standard",
    max_bytes: int = 500_000_000,
) -> SheetTable:
    """Read one worksheet of a workbook as text cells under the rules of the module docstring.

    Parameters
    ----------
    path : str or Path
        The workbook (.xlsx, .xlsm, .xlsb, .xls or .ods).
    what : str
        What the file is, for messages ("wheelsets workbook").
    sheet : str, optional
        The sheet's name (matched case-insensitively); default the first sheet whose header names
        every column in ``header_names``.
    header_names : tuple of str
        Lower-case column names that identify the header row.
    dialect : str
        "standard" or "eu": how numbers stored as text are parsed later (the decimal mark).
    max_bytes : int
        Largest workbook read.

    Returns
    -------
    SheetTable
        Canonical (lower-case) column names, the header as written, text cells, sheet row numbers.

    Raises
    ------
    InputError
        A missing, unreadable or encrypted workbook, a sheet not found, a header with an empty or
        repeated name, a row wider than its header; each naming ``file:sheet!cell`` where it can.
    """
    from python_calamine import load_workbook

    path = Path(path)
    dialect_format(dialect)
    check_regular_file(path, what=what, max_bytes=max_bytes)
    try:
        book = load_workbook(str(path))
    except Exception as exc:  # noqa: BLE001 - calamine raises its own types for zip, xml and password problems
        detail = " ".join(str(exc).split())[:200] or type(exc).__name__
        raise InputError(f"{path}: cannot read {what} as a workbook ({detail})") from None
    names = list(book.sheet_names)
    if not names:
        raise InputError(f"{path}: {what} has no sheets")
    if sheet is None and len(names) == 1:
        sheet = names[0]  # the only sheet: read it, and say what its header lacks
    if sheet is not None:
        chosen = next((n for n in names if n.strip().lower() == str(sheet).strip().lower()), None)
        if chosen is None:
            near = difflib.get_close_matches(str(sheet), names, n=1)
            hint = f" (did you mean '{near[0]}'?)" if near else ""
            raise InputError(f"{path}: no sheet '{sheet}' in {what}{hint}; its sheets: {', '.join(names)}")
        table = _table(path, chosen, _sheet_rows(book, path, chosen), what, header_names, dialect, strict=True)
        assert table is not None  # strict: a sheet without the header still gives its first row as one
        return table
    for name in names:
        table = _table(path, name, _sheet_rows(book, path, name), what, header_names, dialect, strict=False)
        if table is not None:
            return table
    wanted = ", ".join(header_names)
    raise InputError(
        f"{path}: no sheet of {what} has a header row with {wanted} (sheets: {', '.join(names)}); "
        "name the sheet with sheet: in the fleet file"
    )


@dataclass
class _Rows:
    cells: list[list[Any]]  # as calamine gives them, from the sheet's first used cell
    top: int  # 0-based sheet row of cells[0]
    left: int  # 0-based sheet column of cells[i][0]
    merged: list[tuple[tuple[int, int], tuple[int, int]]]  # ((row, col), (row, col)) sheet coordinates


def _sheet_rows(book, path: Path, name: str) -> _Rows:
    try:
        worksheet = book.get_sheet_by_name(name)
        cells = worksheet.to_python()
        top, left = worksheet.start or (0, 0)
        merged = list(worksheet.merged_cell_ranges or [])
    except Exception as exc:  # noqa: BLE001 - calamine's errors, one line
        detail = " ".join(str(exc).split())[:200] or type(exc).__name__
        raise InputError(f"{path}:{name}: cannot read the sheet ({detail})") from None
    return _Rows([list(r) for r in cells], int(top), int(left), merged)


def _text(value: Any) -> str:
    """One cell as the text a CSV export of it would hold."""
    if value is None:
        return ""
    if isinstance(value, bool):
        return "TRUE" if value else "FALSE"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if not math.isfinite(value):
            return repr(value)
        if value.is_integer() and abs(value) < 1e15:
            return str(int(value))
        return repr(value)
    if isinstance(value, dt.datetime):
        if value.time() == dt.time():
            return value.date().isoformat()
        return value.isoformat(sep=" ", timespec="seconds")
    if isinstance(value, dt.date | dt.time):
        return value.isoformat()
    if isinstance(value, dt.timedelta):
        return str(value)
    return str(value).strip()


def _table(
    path: Path, name: str, rows: _Rows, what: str, header_names: tuple[str, ...], dialect: str, *, strict: bool
) -> SheetTable | None:
    width = max((len(r) for r in rows.cells), default=0)
    text = [[_text(c) for c in r] + [""] * (width - len(r)) for r in rows.cells]
    heading_rows = _fill_merged(text, rows)
    header_at = _find_header(text, header_names)
    if header_at is None:
        if not strict:
            return None
        header_at = next((i for i, r in enumerate(text) if any(r)), None)
        if header_at is None:
            raise InputError(f"{path}:{name}: the sheet is empty ({what})")
    header = text[header_at]
    while header and not header[-1]:
        header = header[:-1]  # empty cells right of the header (formatting, or a note column's width)

    def at(i: int, j: int) -> str:
        return f"{path}:{name}!{cell_name(rows.top + i, rows.left + j)}"

    columns, original = canonical_header(header, lambda position: at(header_at, position))
    data, lines = [], []
    for i in range(header_at + 1, len(text)):
        row = text[i]
        if not any(row) or i in heading_rows:
            continue
        beyond = next((j for j in range(len(columns), len(row)) if row[j]), None)
        if beyond is not None:
            raise InputError(
                f"{at(i, beyond)}: {row[beyond]!r} stands right of the header's last column "
                f"('{original[columns[-1]]}'); give the column a name or clear the cell"
            )
        data.append(row[: len(columns)])
        lines.append(rows.top + i + 1)
    return SheetTable(
        path=path,
        columns=columns,
        original_names=original,
        rows=data,
        lines=lines,
        dialect=dialect,
        sheet=name,
        header_row=rows.top + header_at + 1,
        first_column=rows.left,
    )


def _fill_merged(text: list[list[str]], rows: _Rows) -> set[int]:
    """Give a value merged over several rows to each of them; return the rows that are only a heading."""
    headings = set()
    for (r0, c0), (r1, c1) in rows.merged:
        i0, i1, j0, j1 = r0 - rows.top, r1 - rows.top, c0 - rows.left, c1 - rows.left
        if not (0 <= i0 < len(text) and 0 <= j0 < len(text[i0])):
            continue
        value = text[i0][j0]
        if i1 > i0:
            for i in range(i0 + 1, min(i1, len(text) - 1) + 1):
                text[i][j0] = value
        if j1 > j0 and i1 == i0:
            others = [c for j, c in enumerate(text[i0]) if not j0 <= j <= j1 and c]
            if not others:
                headings.add(i0)
    return headings


def _find_header(text: list[list[str]], header_names: tuple[str, ...]) -> int | None:
    if not header_names:
        return next((i for i, r in enumerate(text) if any(r)), None)
    for i, row in enumerate(text[:HEADER_SEARCH_ROWS]):
        names = {c.strip().lower() for c in row}
        if all(n in names for n in header_names):
            return i
    return None

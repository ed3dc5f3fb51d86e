"""Excel workbooks of tables (xlsxwriter, streaming): one sheet per table, the values of the CSVs,
reproducible bytes.

Each sheet has its header row frozen and an auto-filter over the table; numbers are rounded exactly
as in the CSVs (:func:`~wheelmaint.io.tables.round_for_output`, then the CSVs' 8 significant digits
for columns no unit rule names); dates are real Excel dates (``yyyy-mm-dd``), missing values empty
cells. Text is always stored as text, never as a formula, so cells a spreadsheet would execute need
no quote character here (the CSVs add one). Cells of chosen columns are filled by their value
(e.g. risk "high" red).

Written row by row in xlsxwriter's constant-memory mode (each row goes to disk as it is written, so
memory does not grow with the table). Styles are made once per column kind and colour (a handful per
workbook), never per cell.

The same tables give the same bytes: the workbook's created and modified dates are the ``stamp``
passed in, and every member of the zip archive carries xlsxwriter's fixed time stamp (1980-01-01).
"""

from __future__ import annotations

import datetime as dt
import io
import math
from collections.abc import Callable, Mapping
from typing import Any

import numpy as np
import pandas as pd

from .tables import FLOAT_FORMAT, round_for_output

__all__ = ["workbook_bytes", "Fill", "excel_columns"]

#: Fill colour of a cell [RGB hex] from its text value (None: no fill).
Fill = Callable[[str], str | None]
_WIDTH_SAMPLE = 200  # rows read to size a column
_MAX_WIDTH = 60  # characters
_DATE_FORMAT = "yyyy-mm-dd"
_EPOCH = np.datetime64("1899-12-30", "D")  # Excel's serial day 0 (1900 date system, after 1900-03-01)


def _significant8(values: np.ndarray) -> np.ndarray:
    """``values`` as the CSVs print them (``%.8g``), back as floats; vectorised for large columns."""
    text = np.char.mod(FLOAT_FORMAT, values)
    return text.astype(float) + 0.0


def excel_columns(frame: pd.DataFrame) -> list[tuple[str, list[Any]]]:
    """The cells of ``frame`` column by column as (kind, values): kind "number" (float, None where not
    finite), "date" (Excel serial day numbers, None for NaT), "bool" or "text" (None where missing).

    Numbers are rounded like the CSVs (:func:`~wheelmaint.io.tables.round_for_output`, then 8
    significant digits).
    """
    rounded = round_for_output(frame)
    out: list[tuple[str, list[Any]]] = []
    for name in rounded.columns:
        series = rounded[name]
        if pd.api.types.is_datetime64_any_dtype(series):
            days = series.to_numpy(dtype="datetime64[D]")
            serial = (days - _EPOCH).astype(float)
            serial[np.isnat(days)] = np.nan
            out.append(("date", [None if math.isnan(v) else v for v in serial.tolist()]))
        elif pd.api.types.is_bool_dtype(series):
            out.append(("bool", [bool(v) for v in series.tolist()]))
        elif pd.api.types.is_integer_dtype(series):
            out.append(("number", [int(v) for v in series.tolist()]))
        elif pd.api.types.is_float_dtype(series):
            values = series.to_numpy(dtype=float)
            finite = np.isfinite(values)
            printed = np.where(finite, values, 0.0)
            printed[finite] = _significant8(values[finite])
            out.append(("number", [v if ok else None for v, ok in zip(printed.tolist(), finite.tolist(), strict=True)]))
        else:
            out.append(("text", [None if _missing(v) else _plain(v) for v in series.tolist()]))
    return out


def _plain(value):
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, pd.Timestamp):
        return value.date().isoformat()
    return value


def _missing(value) -> bool:
    return value is None or value is pd.NaT or (isinstance(value, float) and not math.isfinite(value))


def _width(name: str, values: list) -> float:
    texts = [name] + [str(v) for v in values[:_WIDTH_SAMPLE] if v is not None]
    return min(max(len(t) for t in texts) + 2, _MAX_WIDTH)


def _add_sheet(book, title: str, frame: pd.DataFrame, fills: Mapping[str, Fill], formats: dict) -> None:
    """One sheet: header, column widths, frozen header, auto-filter, then the rows in order."""
    sheet = book.add_worksheet(title)
    names = [str(c) for c in frame.columns]
    columns = excel_columns(frame)
    n_rows = len(frame)
    sheet.freeze_panes(1, 0)
    for j, (name, (kind, values)) in enumerate(zip(names, columns, strict=True)):
        sample = values[:_WIDTH_SAMPLE]
        if kind == "date":
            sample = ["yyyy-mm-dd"] if any(v is not None for v in sample) else []
        sheet.set_column(j, j, _width(name, sample))
    if names:
        sheet.autofilter(0, 0, n_rows, len(names) - 1)
    for j, name in enumerate(names):
        sheet.write_string(0, j, name, formats["bold"])
    # one writer per column: (method, values, format per value or one format); empty cells are skipped
    writers = []
    for j, (name, (kind, values)) in enumerate(zip(names, columns, strict=True)):
        if kind == "text":
            fill = fills.get(name)
            styles = None
            if fill is not None:
                colours = {v: fill(v) for v in dict.fromkeys(values) if isinstance(v, str)}
                styles = {v: _fill_format(book, formats, c) for v, c in colours.items() if c}
            values = [v if v is None or isinstance(v, str) else str(v) for v in values]
            writers.append((j, sheet.write_string, values, styles, None))
        elif kind == "date":
            writers.append((j, sheet.write_number, values, None, formats["date"]))
        elif kind == "bool":
            writers.append((j, sheet.write_boolean, values, None, None))
        else:
            writers.append((j, sheet.write_number, values, None, None))
    for i in range(n_rows):
        row = i + 1
        for j, write, values, styles, style in writers:
            value = values[i]
            if value is None:
                continue
            if styles is not None:
                write(row, j, value, styles.get(value))
            elif style is not None:
                write(row, j, value, style)
            else:
                write(row, j, value)


def _fill_format(book, formats: dict, colour: str):
    key = ("fill", colour)
    if key not in formats:
        formats[key] = book.add_format({"pattern": 1, "bg_color": f"#{colour}"})
    return formats[key]


def workbook_bytes(
    sheets: Mapping[str, pd.DataFrame],
    *,
    fills: Mapping[str, Fill] | None = None,
    stamp: dt.datetime = dt.datetime(1980, 1, 1),
    title: str = "",
    creator: str = "wheelmaint",
) -> bytes:
    """An .xlsx workbook with one sheet per table (module docstring).

    Parameters
    ----------
    sheets
        Sheet name -> table, in order.
    fills
        Column name -> function giving a cell's fill colour [RGB hex] from its text (None: no fill).
    stamp
        The workbook's created and modified date (naive, read as UTC).
    title, creator
        Document properties.

    Returns
    -------
    bytes
        The .xlsx file.
    """
    import xlsxwriter

    buffer = io.BytesIO()
    options = {
        "constant_memory": True,
        "strings_to_formulas": False,
        "strings_to_urls": False,
        "strings_to_numbers": False,
        "default_date_format": _DATE_FORMAT,
    }
    book = xlsxwriter.Workbook(buffer, options)
    book.set_properties({"title": title, "author": creator, "created": stamp})
    formats = {"bold": book.add_format({"bold": True}), "date": book.add_format({"num_format": _DATE_FORMAT})}
    for name, frame in sheets.items():
        _add_sheet(book, name, frame, fills or {}, formats)
    book.close()
    return buffer.getvalue()

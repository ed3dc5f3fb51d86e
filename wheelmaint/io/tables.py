"""CSV output rounded to what the numbers mean, safe for spreadsheets, in either CSV dialect.

Rounding (by the unit in the column name; the README states it once):

- diameters and other lengths in mm (``*_mm``): 0.01 mm;
- distances in km (``*_km``): 1 km; wear rates per 10,000 km: 6 significant digits in mm
  (``*_mm_per_10k_km``, so a path rebuilds from them), 3 in um (``*_um_per_10k_km``);
- growth (``*efolds*``, ``growth_*``) and amplitudes in um (``*_um``): 3 significant digits;
- probabilities (``p_*``): 0.001;
- frequencies (``*_hz``): 0.01 Hz; speeds (``*_kmh``): 0.1 km/h;
- anything else: 8 significant digits.

Text cells a spreadsheet would execute (=, +, -, @ ...), column headers included, are neutralised with
a leading quote. A cell holding the separator, a quote, CR or LF is quoted. Dates are written ISO
(2026-12-01). Line ends are LF; the same table gives the same bytes.
"""

from __future__ import annotations

import math
import os
from typing import Any

import numpy as np
import pandas as pd

from .csvread import dialect_format

__all__ = ["csv_text", "write_csv", "FLOAT_FORMAT", "float_texts", "neutralise_cell", "round_for_output", "records"]

#: Floats of columns no rule names are written with 8 significant digits.
FLOAT_FORMAT = "%.8g"
_FORMULA_START = ("=", "+", "-", "@", "\t", "\r")
_FORMULA_FIRST = frozenset(_FORMULA_START)


def neutralise_cell(value: Any) -> Any:
    """Prefix text a spreadsheet would execute (=, +, -, @ ...) with a quote character."""
    if isinstance(value, str) and value.startswith(_FORMULA_START):
        return "'" + value
    return value


def _significant(values: np.ndarray, digits: int) -> np.ndarray:
    with np.errstate(divide="ignore", invalid="ignore"):
        magnitude = np.floor(np.log10(np.abs(values)))
        scale = np.where(np.isfinite(magnitude), 10.0 ** (digits - 1 - magnitude), 1.0)
        return np.where(np.isfinite(values) & (values != 0), np.round(values * scale) / scale, values)


def _rule(column: str):
    name = column.lower()
    if name.endswith("_mm_per_10k_km"):  # a wear rate: precise enough that a path rebuilds from it
        return ("significant", 6)
    if name.endswith("_um_per_10k_km"):
        return ("significant", 3)
    if name.endswith("_mm"):
        return ("decimals", 2)
    if name.endswith("_km"):
        return ("decimals", 0)
    if "efolds" in name or name.startswith("growth_") or name.endswith("_um"):
        return ("significant", 3)
    if name.startswith("p_") or name.startswith("peak_p_") or name == "high_probability":
        return ("decimals", 3)
    if name.endswith("_hz"):
        return ("decimals", 2)
    if name.endswith("_kmh"):
        return ("decimals", 1)
    return None


def round_for_output(frame: pd.DataFrame) -> pd.DataFrame:
    """A copy with every float column rounded to what it means (module docstring)."""
    out = frame.copy()
    for column in out.columns:
        if not pd.api.types.is_float_dtype(out[column]):
            continue
        rule = _rule(str(column))
        if rule is None:
            continue
        kind, digits = rule
        values = out[column].to_numpy(dtype=float)
        rounded = np.round(values, digits) if kind == "decimals" else _significant(values, digits)
        out[column] = rounded + 0.0  # no negative zero
    return out


def csv_text(frame: pd.DataFrame, *, dialect: str = "standard", rounded: bool = True) -> str:
    """The CSV text of a table (module docstring); ``dialect`` "eu" writes semicolons and decimal commas.

    Built column by column: each column's cells become text at once (each distinct value formatted, quoted
    and neutralised once), then the rows are joined. The text is the one pandas' ``to_csv`` writes with
    this module's options (:func:`_csv_text_by_pandas`, which tables of other column types still take).
    """
    fmt = dialect_format(dialect)
    safe = round_for_output(frame) if rounded else frame
    columns = [_column_cells(safe[c], fmt.delimiter, fmt.decimal) for c in safe.columns] if safe.shape[1] > 1 else None
    if columns is None or any(c is None for c in columns):
        return _csv_text_by_pandas(safe, fmt.delimiter, fmt.decimal)
    header = fmt.delimiter.join(_quoted(neutralise_cell(str(name)), fmt.delimiter) for name in safe.columns)
    body = "\n".join(map(fmt.delimiter.join, zip(*columns, strict=True)))
    return header + "\n" + (body + "\n" if len(safe) else "")


def _quoted(text: str, delimiter: str) -> str:
    """A cell as Python's csv module writes it (minimal quoting, quotes doubled): quoted when it holds the
    delimiter, a quote, CR or LF."""
    if delimiter in text or '"' in text or "\n" in text or "\r" in text:
        return '"' + text.replace('"', '""') + '"'
    return text


def _column_cells(series: pd.Series, delimiter: str, decimal: str) -> list[str] | None:
    """The CSV cells of one column, as text (None for a column type only pandas' writer takes)."""
    if pd.api.types.is_datetime64_any_dtype(series):  # ISO dates: nothing to quote or neutralise
        return series.dt.strftime("%Y-%m-%d").where(series.notna(), "").tolist()
    if pd.api.types.is_float_dtype(series):
        return float_texts(series.to_numpy(dtype=float), decimal).tolist()  # digits and signs: never quoted
    if pd.api.types.is_bool_dtype(series) and series.dtype == bool:
        return np.where(series.to_numpy(), "True", "False").tolist()
    if pd.api.types.is_integer_dtype(series) and isinstance(series.dtype, np.dtype):
        return series.to_numpy().astype(str).tolist()
    if not (series.dtype == object or pd.api.types.is_string_dtype(series)):
        return None
    texts = series.to_numpy(dtype=object)
    if pd.api.types.infer_dtype(texts, skipna=True) not in ("string", "empty"):
        return None
    missing = pd.isna(texts)
    present = texts[~missing].tolist()
    # one search over the whole column for each character that needs a quote, and the cells' first
    # characters for a formula's (a substring search for NUL + character is ten times slower than these)
    joined = "\x00".join(present)
    formula = not _FORMULA_FIRST.isdisjoint({t[:1] for t in present})
    if not formula and '"' not in joined:
        # nothing to neutralise and no quote to double: a cell is quoted where it holds the delimiter, CR or
        # LF (as _quoted does), one test per cell, and a column of distinct texts (reasons) is not factorised
        if any(c in joined for c in (delimiter, "\r", "\n")):
            present = [f'"{t}"' if delimiter in t or "\n" in t or "\r" in t else t for t in present]
        if not missing.any():
            return present
        out = np.full(len(texts), "", dtype=object)
        out[~missing] = np.array(present, dtype=object)
        return out.tolist()
    codes, distinct = pd.factorize(texts, use_na_sentinel=True)
    cells = [_quoted(neutralise_cell(v), delimiter) for v in distinct.tolist()]
    return np.array(cells + [""], dtype=object)[codes].tolist()  # code -1 (missing): the last, ""


def _csv_text_by_pandas(safe: pd.DataFrame, delimiter: str, decimal: str) -> str:
    """:func:`csv_text` of an already rounded table through pandas' ``to_csv`` (the general, slower way)."""
    safe = safe.copy()
    for column in safe.columns:
        series = safe[column]
        if pd.api.types.is_datetime64_any_dtype(series):
            safe[column] = series.dt.strftime("%Y-%m-%d").where(series.notna(), "")
        elif series.dtype == object or pd.api.types.is_string_dtype(series):
            safe[column] = series.map(neutralise_cell)
        elif pd.api.types.is_float_dtype(series):
            safe[column] = float_texts(series.to_numpy(dtype=float), decimal)
    safe.columns = [neutralise_cell(str(name)) for name in safe.columns]  # headers are cells too
    # Python's csv module quotes a field that holds a character of the line terminator, but not a bare CR
    # when the terminator is LF (a CR from an old Mac Excel would then end the row in a reader). Written
    # with CRLF every field holding CR or LF is quoted; the row ends, which are the CRLFs outside quotes,
    # are then made LF again.
    text = safe.to_csv(index=False, float_format=FLOAT_FORMAT, lineterminator="\r\n", sep=delimiter, decimal=decimal)
    return _lf_row_ends(text)


def float_texts(values: np.ndarray, decimal: str = ".") -> np.ndarray:
    """``values`` as a CSV writes them: :data:`FLOAT_FORMAT`, ``decimal`` as the decimal mark, "" for NaN.

    Each distinct value is formatted once (a plan's columns repeat most of their values), so a column
    of 100,000 floats costs a few milliseconds; the text is the one pandas writes with
    ``float_format=FLOAT_FORMAT, decimal=decimal``.
    """
    out = np.full(values.shape, "", dtype=object)
    present = ~np.isnan(values)
    bits, inverse = np.unique(values[present].view(np.int64), return_inverse=True)  # -0.0 is not 0.0 here
    texts = [FLOAT_FORMAT % v for v in bits.view(float).tolist()]
    if decimal != ".":
        texts = [t.replace(".", decimal, 1) for t in texts]
    out[present] = np.array(texts, dtype=object)[inverse.reshape(-1)] if texts else out[present]
    return out


def _lf_row_ends(text: str) -> str:
    """CSV text with its row ends (CRLF outside quoted fields) written LF; quoted fields are kept as they
    are. Splitting at the quote character alternates outside and inside (a doubled quote inside a field
    gives an empty outside piece), so the pieces at even positions are the ones outside quotes."""
    pieces = text.split('"')
    pieces[::2] = [piece.replace("\r\n", "\n") for piece in pieces[::2]]
    return '"'.join(pieces)


def records(frame: pd.DataFrame) -> list[dict]:
    """Rows as JSON-ready dicts: rounded like the CSVs, NaN as None, dates ISO."""
    out = []
    for row in round_for_output(frame).to_dict("records"):
        clean = {}
        for key, value in row.items():
            if isinstance(value, pd.Timestamp):
                clean[key] = value.date().isoformat()
            elif value is pd.NaT or (isinstance(value, float) and not math.isfinite(value)):
                clean[key] = None
            elif isinstance(value, np.generic):
                clean[key] = value.item()
            else:
                clean[key] = value
        out.append(clean)
    return out


def write_csv(frame: pd.DataFrame, path: str | os.PathLike[str], *, dialect: str = "standard") -> None:
    """Write a table as wheelmaint writes its reports: rounded, spreadsheet-safe, atomically."""
    from pathlib import Path

    from .atomic import atomic_write_text

    atomic_write_text(Path(path), csv_text(frame, dialect=dialect))

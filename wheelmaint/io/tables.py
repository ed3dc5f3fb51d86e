"""CSV output at a stated precision, with spreadsheet-formula neutralisation."""

from __future__ import annotations

import pandas as pd

__all__ = ["csv_text", "FLOAT_FORMAT", "neutralise_cell"]

#: Every float in a wheelmaint CSV is written with 8 significant digits.
FLOAT_FORMAT = "%.8g"
_FORMULA_START = ("=", "+", "-", "@", "\t", "\r")


def neutralise_cell(value):
    """Prefix text a spreadsheet would execute (=, +, -, @ ...) with a quote character."""
    if isinstance(value, str) and value.startswith(_FORMULA_START):
        return "'" + value
    return value


def csv_text(frame: pd.DataFrame) -> str:
    """The CSV text of a table: floats at :data:`FLOAT_FORMAT`, text cells neutralised, LF line ends."""
    safe = frame.copy()
    for column in safe.columns:
        if safe[column].dtype == object or pd.api.types.is_string_dtype(safe[column]):
            safe[column] = safe[column].map(neutralise_cell)
    return safe.to_csv(index=False, float_format=FLOAT_FORMAT, lineterminator="\n")

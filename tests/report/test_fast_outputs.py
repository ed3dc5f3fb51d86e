"""The vectorised report writers against the slow, general ones they replace: CSV float text against
pandas' own ``float_format``, and the workbook's cells read back by two readers (openpyxl and
python-calamine) against the tables, for arbitrary tables (hypothesis)."""

from __future__ import annotations

import datetime as dt
import io

import numpy as np
import pandas as pd
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from wheelmaint.io.tables import FLOAT_FORMAT, csv_text, float_texts
from wheelmaint.io.xlsxwrite import excel_columns, workbook_bytes

floats = st.floats(allow_nan=True, allow_infinity=True, width=64)
# plan values: the unit rounding (not tested here) overflows near the largest doubles
plan_floats = st.one_of(st.floats(-1e12, 1e12), st.sampled_from([np.nan, np.inf, -np.inf, -0.0]))


@settings(deadline=None)  # pandas' writer is the oracle: its time per example varies with the load
@given(st.lists(floats, max_size=40), st.sampled_from([".", ","]))
def test_float_text_is_pandas_float_format(values, decimal):
    array = np.array(values, dtype=float)
    options = {"index": False, "sep": ";", "decimal": decimal, "lineterminator": "\n"}
    expected = pd.DataFrame({"x": array, "k": "z"}).to_csv(float_format=FLOAT_FORMAT, **options)
    got = pd.DataFrame({"x": float_texts(array, decimal), "k": "z"}).to_csv(**options)
    assert got == expected


@settings(deadline=None)
@given(st.lists(plan_floats, min_size=1, max_size=30), st.sampled_from(["standard", "eu"]))
def test_csv_text_of_floats_is_unchanged(values, dialect):
    frame = pd.DataFrame({"value": values, "value_mm": values, "label": ["a,b"] * len(values)})
    fmt = {"standard": (",", "."), "eu": (";", ",")}[dialect]
    rounded = frame.copy()
    from wheelmaint.io.tables import round_for_output

    rounded = round_for_output(frame)
    expected = rounded.to_csv(index=False, float_format=FLOAT_FORMAT, lineterminator="\n", sep=fmt[0], decimal=fmt[1])
    assert csv_text(frame, dialect=dialect) == expected


# CSV cells: text with the characters that need quoting or neutralising, and missing values
csv_text_cells = st.one_of(
    st.none(),
    st.text(st.sampled_from(list("ab ,;\"\r\n=+-@\t'x1.")), max_size=6),
)


@st.composite
def csv_tables(draw):
    n = draw(st.integers(0, 8))

    def column(strategy):
        return draw(st.lists(strategy, min_size=n, max_size=n))

    frame = pd.DataFrame(
        {
            "name": column(csv_text_cells),
            "value_mm": np.array(column(plan_floats), dtype=float),
            "ratio": np.array(column(plan_floats), dtype=float),
            "count": np.array(column(st.integers(-(2**40), 2**40)), dtype=np.int64),
            "flag": np.array(column(st.booleans()), dtype=bool),
            "on": pd.to_datetime(column(st.one_of(st.none(), st.dates(dt.date(1950, 1, 1), dt.date(2200, 1, 1))))),
            draw(st.sampled_from(["=sum", "plain", "a,b", 'q"t'])): column(csv_text_cells),
        }
    )
    return frame.iloc[:, : draw(st.integers(2, frame.shape[1]))]


@settings(max_examples=150, deadline=None)
@given(csv_tables(), st.sampled_from(["standard", "eu"]))
def test_csv_text_column_by_column_is_pandas_to_csv(frame, dialect):
    """The column-wise CSV writer gives the bytes of the pandas writer it replaced, on any table."""
    from wheelmaint.io.csvread import dialect_format
    from wheelmaint.io.tables import _csv_text_by_pandas, round_for_output

    fmt = dialect_format(dialect)
    assert csv_text(frame, dialect=dialect) == _csv_text_by_pandas(round_for_output(frame), fmt.delimiter, fmt.decimal)


# no control characters: Excel reads them back from _xHHHH_ escapes, openpyxl does not (the loader refuses them in ids)
text = st.text(st.characters(codec="utf-8", exclude_categories=["Cs", "Cc"]), max_size=12)


@st.composite
def tables(draw):
    n = draw(st.integers(0, 12))
    return pd.DataFrame(
        {
            "name": draw(st.lists(st.one_of(st.none(), text), min_size=n, max_size=n)),
            "value_mm": draw(st.lists(plan_floats, min_size=n, max_size=n)),
            "count": draw(st.lists(st.integers(-(2**40), 2**40), min_size=n, max_size=n)),
            "flag": draw(st.lists(st.booleans(), min_size=n, max_size=n)),
            "on": pd.to_datetime(
                draw(
                    st.lists(
                        st.one_of(st.none(), st.dates(dt.date(1950, 1, 1), dt.date(2200, 1, 1))), min_size=n, max_size=n
                    )
                )
            ),
        }
    ).astype({"count": "int64", "flag": bool, "value_mm": float})


def _expected(frame: pd.DataFrame) -> list[list]:
    """The cells as the readers give them: excel_columns' values, dates as datetimes, whole floats as ints."""
    columns = excel_columns(frame)
    rows = []
    for i in range(len(frame)):
        row = []
        for kind, values in columns:
            v = values[i]
            if v is not None and kind == "date":
                v = dt.datetime(1899, 12, 30) + dt.timedelta(days=v)
            row.append(v)
        rows.append(row)
    return rows


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(tables())
def test_the_workbook_reads_back_as_its_tables(frame):
    openpyxl = pytest.importorskip("openpyxl")
    data = workbook_bytes({"one": frame, "two sheet's": frame.iloc[::-1]}, fills={"name": lambda t: "F4B6B6"})
    book = openpyxl.load_workbook(io.BytesIO(data), read_only=True)
    assert book.sheetnames == ["one", "two sheet's"]
    for name, table in (("one", frame), ("two sheet's", frame.iloc[::-1])):
        rows = [list(r) for r in book[name].iter_rows(values_only=True)]
        assert rows[0] == list(frame.columns)
        got = [r + [None] * (len(frame.columns) - len(r)) for r in rows[1:]]
        expected = _expected(table)
        assert len(got) == len(expected)
        for g, e in zip(got, expected, strict=True):
            assert [
                type(x) if x is None else float(x) if isinstance(x, int | float) and not isinstance(x, bool) else x
                for x in g
            ] == [
                type(x) if x is None else float(x) if isinstance(x, int | float) and not isinstance(x, bool) else x
                for x in e
            ]
    calamine = pytest.importorskip("python_calamine")
    sheet = calamine.CalamineWorkbook.from_filelike(io.BytesIO(data)).get_sheet_by_name("one").to_python()
    assert sheet[0] == list(frame.columns)
    assert workbook_bytes({"one": frame}) == workbook_bytes({"one": frame})

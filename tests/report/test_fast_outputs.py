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


# texts with separators, CR and LF but no quote and no formula start: the quick quoting path (no factorising)
quoting_only_cells = st.one_of(st.none(), st.text(st.sampled_from(list("ab ,;\r\n.x1'")), max_size=8))


@settings(max_examples=150, deadline=None)
@given(st.lists(quoting_only_cells, min_size=1, max_size=12), st.sampled_from(["standard", "eu"]))
def test_csv_text_of_texts_needing_only_quotes_is_pandas_to_csv(cells, dialect):
    from wheelmaint.io.csvread import dialect_format
    from wheelmaint.io.tables import _csv_text_by_pandas, round_for_output

    frame = pd.DataFrame({"reason": cells, "id": [f"w{i}" for i in range(len(cells))]})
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


# --- issue 23, round 6: the workbook's text cells without a call per text, and its own zip writer ---------------

# any text: spaces at either end, markup characters, the join character '|', _xHHHH_ and control characters
cell_texts = st.text(st.sampled_from(list("ab \t\n&<>_x0D|\x01\x1f\uffff\u00a0é")), max_size=8)


@settings(max_examples=200, deadline=None)
@given(st.lists(cell_texts, unique=True, max_size=12), st.booleans())
def test_text_cells_made_at_once_are_the_cells_made_one_by_one(texts, coloured):
    from wheelmaint.io.xlsxwrite import _fill_style, _inline, _inline_tails

    def fill(text: str) -> str | None:
        return "F4B6B6" if "a" in text else None

    chosen = fill if coloured else None
    styles: dict[str, int] = {}
    expected = [_inline(t, _fill_style(chosen, t, styles)) for t in texts]
    assert _inline_tails(texts, chosen, {}) == expected


finite = st.one_of(st.floats(allow_nan=False, allow_infinity=False), st.sampled_from([0.0, 1e15, 1e16, 2.0**53]))


@settings(max_examples=100, deadline=None)
@given(st.lists(finite, max_size=20))
def test_number_cells_are_the_shortest_text_of_each_double(values):
    from wheelmaint.io.xlsxwrite import _number_text, _number_texts

    array = np.unique(np.array(values, dtype=float) + 0.0)  # as the writer hands them over: distinct, no -0.0
    assert _number_texts(array) == [_number_text(v) for v in array.tolist()]
    assert [float(t) for t in _number_texts(array)] == array.tolist()
    integers = np.array([-(2**40), 0, 7, 2**40], dtype=np.int64)
    assert _number_texts(integers) == [repr(v) for v in integers.tolist()]


def test_the_archive_is_a_zip_every_reader_checks():
    import zipfile

    from wheelmaint.io.xlsxwrite import _Archive

    archive = _Archive()
    archive.member("a.xml", "<a>é</a>")
    archive.member("xl/b.xml", (f"<r>{k}</r>" for k in range(20_000)))
    archive.member("empty.xml", "")
    data = archive.getvalue()
    with zipfile.ZipFile(io.BytesIO(data)) as book:
        assert book.testzip() is None  # every member's CRC
        assert book.namelist() == ["a.xml", "xl/b.xml", "empty.xml"]
        assert book.read("a.xml").decode() == "<a>é</a>"
        assert book.read("xl/b.xml").decode() == "".join(f"<r>{k}</r>" for k in range(20_000))
        assert book.read("empty.xml") == b""
        for info in book.infolist():
            assert info.date_time == (1980, 1, 1, 0, 0, 0) and info.external_attr == 0o600 << 16
            assert info.compress_type == zipfile.ZIP_DEFLATED
        assert book.getinfo("xl/b.xml").compress_size < book.getinfo("xl/b.xml").file_size / 4

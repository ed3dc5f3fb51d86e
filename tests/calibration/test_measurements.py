"""The measurement file: what loads, and every bad file refused with one line naming file:line: column.

Bad files go through the command line (``wheelmaint fit-frequency``): exit code 2, exactly one line on
stderr, nothing on stdout and no report directory. The parser never raises anything but InputError
(hypothesis).
"""

from __future__ import annotations

import re

import numpy as np
import pytest
from hypothesis import HealthCheck, Phase, find, given, settings
from hypothesis import strategies as st
from numpy.testing import assert_allclose

from wheelmaint.calibration import measurements as measurements_module
from wheelmaint.calibration.measurements import Measurements, read_measurements, wheelsets_not_in_fleet
from wheelmaint.cli.app import main
from wheelmaint.errors import InputError

N = 24
HEADER = "wheelset_id,measured_on,diameter_mm,speed_kmh,km_since_reprofile," + ",".join(
    f"order_{k}_db" for k in range(1, N + 1)
)


def row(ident="W-1", date="2026-03-02", diameter="880.5", speed="300", km="120000", amplitudes=None) -> str:
    values = amplitudes if amplitudes is not None else [f"{-6.0 + 0.1 * k:.1f}" for k in range(1, N + 1)]
    return ",".join([ident, date, diameter, speed, km, *values])


GOOD = "\n".join(
    [HEADER, row(), row("W-2", "2026-03-05", "861.2", "250", "40000"), row("W-1", "2026-04-01", km="150000")]
)


def write(tmp_path, text: str, name: str = "m.csv", encoding: str = "utf-8") -> str:
    path = tmp_path / name
    path.write_bytes(text.encode(encoding))
    return str(path)


def cli_error(capsys, tmp_path, path: str, *extra: str) -> str:
    """Run fit-frequency on a bad file: exit 2, one stderr line, nothing on stdout, no report. Returns the line."""
    out = tmp_path / "report"
    with pytest.raises(SystemExit) as info:
        main(["fit-frequency", path, "--out", str(out), *extra])
    stdout, stderr = capsys.readouterr()
    assert info.value.code == 2, (info.value.code, stdout, stderr)
    assert stdout == "" and "Traceback" not in stderr
    assert stderr.endswith("\n") and stderr.count("\n") == 1, stderr
    assert not out.exists()
    return stderr.rstrip("\n")


# --- what loads ------------------------------------------------------------------------------------------------------


def test_a_good_file_loads(tmp_path):
    m = read_measurements(write(tmp_path, GOOD + "\n\n,,,\n"))  # trailing blank rows are skipped
    assert len(m) == 3 and m.n_orders == N
    assert list(m.ids) == ["W-1", "W-2", "W-1"]
    assert list(m.lines) == [2, 3, 4]
    assert m.dates.dtype == np.dtype("datetime64[ns]") and str(m.dates[1])[:10] == "2026-03-05"
    assert_allclose(m.diameters_mm, [880.5, 861.2, 880.5])
    assert_allclose(m.speeds_kmh, [300, 250, 300])
    assert_allclose(m.km_since_reprofile, [120000, 40000, 150000])
    assert m.amplitudes_db.shape == (3, N)
    assert_allclose(m.amplitudes_db[0, :3], [-5.9, -5.8, -5.7])
    assert m.where(1, "diameter_mm").endswith("m.csv:3: diameter_mm")


def test_bom_crlf_and_upper_case_headers_are_accepted(tmp_path):
    plain = read_measurements(write(tmp_path, GOOD))
    text = "\ufeff" + GOOD.replace("wheelset_id", "Wheelset_ID").replace("order_3_db", "ORDER_3_dB")
    windows = read_measurements(write(tmp_path, text.replace("\n", "\r\n"), "windows.csv"))
    assert_allclose(windows.amplitudes_db, plain.amplitudes_db)
    assert list(windows.ids) == list(plain.ids) and list(windows.lines) == list(plain.lines)


def test_amplitudes_in_um_are_read_as_db(tmp_path):
    header = HEADER.replace("order_2_db", "order_2_um")
    values = ["-6.0", "10", *["-6.0"] * (N - 2)]
    m = read_measurements(write(tmp_path, "\n".join([header, row(amplitudes=values)])))
    assert m.units[1] == "um" and m.units[0] == "db"
    assert_allclose(m.amplitudes_db[0, 1], 20.0)  # 10 um = 20 dB re 1 um
    zero = read_measurements(write(tmp_path, "\n".join([header, row(amplitudes=["-6", "0", *["-6"] * (N - 2)])])))
    assert zero.amplitudes_db[0, 1] == -60.0  # below 1 nm reads as the range's floor


def test_optional_date_column_and_extra_columns(tmp_path):
    text = GOOD.replace("measured_on,", "").replace("2026-03-02,", "").replace("2026-03-05,", "")
    text = text.replace("2026-04-01,", "")
    text = "\n".join(line + (",note" if i == 0 else ",x") for i, line in enumerate(text.splitlines()))
    m = read_measurements(write(tmp_path, text))
    assert np.isnat(m.dates).all() and list(m.frame["note"]) == ["x", "x", "x"]


def test_the_eu_dialect_reads_semicolon_files(tmp_path):
    plain = read_measurements(write(tmp_path, GOOD))
    eu = GOOD.replace(",", ";").replace(".", ",")
    m = read_measurements(write(tmp_path, eu, "eu.csv"), dialect="eu")
    assert_allclose(m.amplitudes_db, plain.amplitudes_db)
    assert_allclose(m.diameters_mm, plain.diameters_mm)


def test_the_file_layout_round_trips(tmp_path):
    from wheelmaint.io.tables import csv_text

    m = read_measurements(write(tmp_path, GOOD))
    for unit in ("db", "um"):
        again = read_measurements(write(tmp_path, csv_text(m.file_table(unit)), f"again-{unit}.csv"))
        assert_allclose(again.amplitudes_db, m.amplitudes_db, atol=0.01)
        assert list(again.ids) == list(m.ids)


def test_wheelsets_not_in_a_fleet_are_listed_in_file_order(tmp_path):
    m = read_measurements(write(tmp_path, GOOD))
    assert wheelsets_not_in_fleet(m, ["W-2"]) == ["W-1"]
    assert wheelsets_not_in_fleet(m, ["W-1", "W-2", "W-3"]) == []


def test_from_arrays_checks_like_a_file():
    good = np.zeros((2, N))
    m = Measurements.from_arrays(["a", "b"], [880.0, 870.0], [300, 300], [1000, 2000], good)
    assert m.where(1) == "row 2" and m.n_orders == N
    with pytest.raises(InputError, match="row 2: order_5_db: wheelset 'b': order 5 amplitude 99 dB"):
        bad = good.copy()
        bad[1, 4] = 99.0
        Measurements.from_arrays(["a", "b"], [880.0, 870.0], [300, 300], [1000, 2000], bad)


# --- what is refused -------------------------------------------------------------------------------------------------


def _replace_cell(text: str, line: int, column: str, value: str) -> str:
    lines = text.splitlines()
    names = lines[0].split(",")
    cells = lines[line - 1].split(",")
    cells[names.index(column)] = value
    lines[line - 1] = ",".join(cells)
    return "\n".join(lines)


BAD_CELLS = [
    # (line, column, value, expected fragment of the message)
    (2, "order_7_db", "75", r"m\.csv:2: order_7_db: wheelset 'W-1': order 7 amplitude 75 dB re 1 um is not plausible"),
    (3, "order_1_db", "-61", r"m\.csv:3: order_1_db: .*order 1 amplitude -61 dB re 1 um is not plausible"),
    (2, "order_20_db", "nan", r"m\.csv:2: order_20_db: .*must be a finite number, got 'nan'"),
    (2, "order_20_db", "", r"m\.csv:2: order_20_db: .*order 20 amplitude is empty"),
    (4, "order_3_db", "big", r"m\.csv:4: order_3_db: .*must be a finite number, got 'big'"),
    (2, "diameter_mm", "8800", r"m\.csv:2: diameter_mm: wheelset 'W-1': diameter_mm = 8800 is not plausible"),
    (3, "speed_kmh", "600", r"m\.csv:3: speed_kmh: wheelset 'W-2': speed_kmh = 600 is not plausible"),
    (3, "km_since_reprofile", "-5", r"m\.csv:3: km_since_reprofile: .*km_since_reprofile = -5 is not plausible"),
    (3, "km_since_reprofile", "", r"m\.csv:3: km_since_reprofile: wheelset 'W-2': km_since_reprofile is empty"),
    (2, "diameter_mm", "inf", r"m\.csv:2: diameter_mm: .*diameter_mm must be a number, got 'inf'"),
    (2, "measured_on", "02/03/2026", r"m\.csv:2: measured_on: .*ISO date like 2026-03-14, got '02/03/2026'"),
    (3, "wheelset_id", " ", r"m\.csv:3: wheelset_id: wheelset_id is empty"),
]


@pytest.mark.parametrize(("line", "column", "value", "expected"), BAD_CELLS)
def test_bad_cells_are_one_line_naming_file_line_and_column(capsys, tmp_path, line, column, value, expected):
    message = cli_error(capsys, tmp_path, write(tmp_path, _replace_cell(GOOD, line, column, value)))
    assert re.search(expected, message), message


def test_um_amplitudes_out_of_range(capsys, tmp_path):
    header = HEADER.replace("order_2_db", "order_2_um")
    text = "\n".join([header, row(amplitudes=["-6", "1500", *["-6"] * (N - 2)])])
    message = cli_error(capsys, tmp_path, write(tmp_path, text))
    assert re.search(r"m\.csv:2: order_2_um: .*order 2 amplitude 1500 um is not plausible \(0 to 1000 um\)", message)


def _header_case(text_header: str, values: int = N) -> str:
    return "\n".join([text_header, row(amplitudes=["-6"] * values)])


BAD_HEADERS = [
    ("wheelset_id,measured_on,diameter_mm,speed_kmh,km_since_reprofile,note", 0, r"m\.csv:1: no order columns"),
    (HEADER.replace("order_20_db", "order_20_um,order_20_db"), N + 1,
     r"m\.csv:1: order_20_db: order 20 is given twice"),
    (HEADER + ",order_5_db", N + 1, r"m\.csv:1: column \d+ \('order_5_db'\) has the name of column \d+"),
    (HEADER.replace("order_7_db", "order_70_db"), N, r"m\.csv:1: order_7_db: order 7 is missing"),
    (HEADER.split(",order_20_db")[0], 19, r"m\.csv:1: order_20_db: the spectra give orders 1\.\.19, at least 1\.\.20"),
    (HEADER.replace("order_3_db", "order3_db"), N, r"m\.csv:1: order3_db: not an order column"),
    (HEADER.replace("order_3_db", "order_0_db"), N, r"m\.csv:1: order_0_db: polygon orders start at 1"),
    (HEADER.replace("diameter_mm", "diameter"), N,
     r"m\.csv:1: diameter_mm: missing column 'diameter_mm' \(is 'diameter'"),
    (HEADER.replace("km_since_reprofile", "km"), N, r"m\.csv:1: km_since_reprofile: missing column"),
]  # fmt: skip


@pytest.mark.parametrize(("header", "values", "expected"), BAD_HEADERS)
def test_bad_headers_are_one_line(capsys, tmp_path, header, values, expected):
    message = cli_error(capsys, tmp_path, write(tmp_path, _header_case(header, values)))
    assert re.search(expected, message), message


def test_km_going_backwards_is_refused_in_file_order_and_in_date_order(capsys, tmp_path):
    undated = "\n".join([HEADER, row(date="", km="150000"), row(date="", km="120000")])
    message = cli_error(capsys, tmp_path, write(tmp_path, undated))
    assert re.search(r"m\.csv:3: km_since_reprofile: wheelset 'W-1': 120000 km since reprofiling after 150000 km "
                     r"\(.*m\.csv:2\): km cannot go backwards", message), message  # fmt: skip
    # dated: the later date (line 2) has fewer km than the earlier one (line 3)
    dated = "\n".join([HEADER, row(date="2026-05-01", km="120000"), row(date="2026-03-01", km="150000")])
    message = cli_error(capsys, tmp_path, write(tmp_path, dated))
    assert re.search(r"m\.csv:2: km_since_reprofile: .*after 150000 km \(.*m\.csv:3, measured on 2026-03-01\)", message)
    # in date order the km do not go backwards: accepted although the file order is not chronological
    fine = "\n".join([HEADER, row(date="2026-05-01", km="150000"), row(date="2026-03-01", km="120000")])
    assert len(read_measurements(write(tmp_path, fine, "fine.csv"))) == 2


def test_semicolon_files_are_refused_naming_the_option_and_read_with_it(capsys, tmp_path):
    path = write(tmp_path, GOOD.replace(",", ";").replace(".", ","))
    message = cli_error(capsys, tmp_path, path)
    assert "semicolons" in message and "--csv-dialect eu" in message
    assert len(read_measurements(path, dialect="eu")) == 3


def test_files_that_are_not_measurement_files(capsys, tmp_path, monkeypatch):
    assert "not found" in cli_error(capsys, tmp_path, str(tmp_path / "missing.csv"))
    (tmp_path / "folder").mkdir()
    assert "is a directory" in cli_error(capsys, tmp_path, str(tmp_path / "folder"))
    binary = tmp_path / "binary.csv"
    binary.write_bytes(b"\x00\x01\x02")
    assert "binary data" in cli_error(capsys, tmp_path, str(binary))
    latin = write(tmp_path, GOOD.replace("W-2", "Wé-2"), "latin.csv", "latin-1")
    assert "not valid UTF-8" in cli_error(capsys, tmp_path, latin)
    assert "is empty" in cli_error(capsys, tmp_path, write(tmp_path, "", "empty.csv"))
    assert "no measurements" in cli_error(capsys, tmp_path, write(tmp_path, HEADER + "\n", "header.csv"))
    assert "cells, but the header names" in cli_error(capsys, tmp_path, write(tmp_path, GOOD + ",1,2", "long.csv"))
    monkeypatch.setattr(measurements_module, "MAX_CSV_BYTES", 200)
    assert "larger than the 200-byte limit" in cli_error(capsys, tmp_path, write(tmp_path, GOOD, "big.csv"))


# --- property: any text loads or is an InputError --------------------------------------------------------------------

_CELLS = st.one_of(
    st.sampled_from(["", "nan", "inf", "-6.5", "880", "300", "1e400", "2026-03-02", "x", '"a,b"', "0", "-61", "1,5"]),
    st.text(alphabet=st.characters(codec="utf-8", exclude_categories=("Cs",)), max_size=6),
)
_NAMES = st.sampled_from(
    ["wheelset_id", "measured_on", "diameter_mm", "speed_kmh", "km_since_reprofile", "order_1_db", "order_2_um",
     "order_20_db", "order_x_db", "ORDER_3_DB", "order_003_db", "note", ""]
)  # fmt: skip


_ORDER_DB = st.floats(-30.0, 30.0, allow_nan=False).map(lambda x: f"{x:.2f}")
_VALID = {
    "wheelset_id": st.just("W-0"),
    "diameter_mm": st.floats(830.0, 920.0).map(lambda x: f"{x:.1f}"),
    "speed_kmh": st.sampled_from(["300", "250"]),
    "km_since_reprofile": st.integers(0, 200_000).map(str),
}


@st.composite
def _csv_texts(draw) -> str:
    if draw(st.booleans()):  # the valid structure, cells mostly valid for their column
        names = ["wheelset_id", "diameter_mm", "speed_kmh", "km_since_reprofile"] + [
            f"order_{k}_db" for k in range(1, 21)
        ]
        names += draw(st.lists(_NAMES, max_size=2))
        columns = [_VALID.get(name, _ORDER_DB if name.startswith("order_") else _CELLS) for name in names]
        spoilt = draw(st.sets(st.integers(0, len(names) - 1), max_size=2))  # columns whose cells may be anything
        columns = [st.one_of(c, _CELLS) if i in spoilt else c for i, c in enumerate(columns)]
        rows = [list(r) for r in draw(st.lists(st.tuples(*columns), max_size=4))]
        if 0 not in spoilt:  # one wheelset per row (a wheelset measured again with km going back is refused)
            for i, row in enumerate(rows):
                row[0] = f"W-{i}"
    else:
        names = draw(st.lists(_NAMES, min_size=1, max_size=8))
        rows = draw(st.lists(st.lists(_CELLS, min_size=0, max_size=len(names) + 1), max_size=4))
    newline = draw(st.sampled_from(["\n", "\r\n"]))
    bom = draw(st.sampled_from(["", "\ufeff"]))
    separator = draw(st.sampled_from([",", ",", ";"]))
    return bom + newline.join(separator.join(r) for r in [names, *rows])


@pytest.mark.slow
@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(text=_csv_texts(), dialect=st.sampled_from(["standard", "eu"]))
def test_any_csv_text_loads_or_raises_input_error(tmp_path, text, dialect):
    path = tmp_path / "fuzz.csv"
    path.write_bytes(text.encode("utf-8"))
    try:
        m = read_measurements(path, dialect=dialect)
    except InputError as exc:
        assert str(exc) and "\n" not in str(exc)
        return
    assert m.n_orders >= 20 and np.isfinite(m.amplitudes_db).all() and len(m) >= 1


def test_the_fuzz_reaches_files_that_load(tmp_path):
    """The property above checks loaded files too: its strategy does produce some."""

    def loads(text: str) -> bool:
        path = tmp_path / "probe.csv"
        path.write_bytes(text.encode("utf-8"))
        try:
            return len(read_measurements(path)) >= 1
        except InputError:
            return False

    find(_csv_texts(), loads, settings=settings(max_examples=300, database=None, phases=[Phase.generate]))

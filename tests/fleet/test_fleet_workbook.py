"""The wheelset list straight from a workbook (``wheelsets_xlsx``, or ``wheelsets_csv`` naming an .xlsx).

The workbooks are written by xlsxwriter, another tool than the reader (python-calamine) and than the
project's own plan.xlsx writer (openpyxl), the way a maintenance system's export looks: a styled title
row above the header, header names in another case, numbers as real numbers and as text, formulas
with the values Excel stored, real dates, a trainset cell merged over its wheelsets, heading rows
merged across the sheet, empty rows. Every error must name ``file:sheet!cell``.
"""

from __future__ import annotations

import csv
import datetime as dt
import re
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from wheelmaint.errors import InputError
from wheelmaint.fleet.loader import load_fleet
from wheelmaint.io.xlsxread import cell_name, read_sheet_table

xlsxwriter = pytest.importorskip("xlsxwriter")

ROOT = Path(__file__).resolve().parents[2]
EXAMPLE_CSV = ROOT / "data" / "fleet-example-wheelsets.csv"
HEAD = """\
vehicle: crh3
speed_levels_kmh: [300, 250]
wheel: {new_diameter_mm: 920, limit_diameter_mm: 830}
wear: {radius_loss_mm_per_10k_km: 0.05, km_per_day: 2500, start_date: 2026-12-01}
structure:
  id_pattern: '(?P<trainset>CR3-[0-9]{3})-(?P<car>[0-9]{2})-(?P<axle>[0-9])'
  axles_per_bogie: 2
"""
PLAIN = HEAD.split("structure:")[0]  # ids free-form (no trainset-car-axle pattern)


def example_rows() -> list[dict[str, str]]:
    with EXAMPLE_CSV.open(newline="") as f:
        return list(csv.DictReader(f))


def write_depot_workbook(path: Path, rows: list[dict[str, str]]) -> dict[str, str]:
    """The example wheelsets as a depot's export; returns where (cell) each id sits."""
    book = xlsxwriter.Workbook(str(path))
    cover = book.add_worksheet("Cover")
    cover.write(0, 0, "Wheelset list, depot export")
    sheet = book.add_worksheet("Wheelsets")
    title = book.add_format({"bold": True, "font_size": 14, "bg_color": "#DDEBF7"})
    head = book.add_format({"bold": True, "border": 1})
    mm = book.add_format({"num_format": "0.0"})
    date = book.add_format({"num_format": "dd.mm.yyyy"})
    sheet.merge_range(0, 0, 0, 6, "CRH3 wheelsets, measured 2026-11-30", title)
    header = ["ID", "Diameter_MM", "Speed_kmh", "KM_since_reprofile", "Trainset", "last_turned", "Notes"]
    sheet.write_row(2, 0, header, head)
    cells: dict[str, str] = {}
    r = 3
    by_trainset: dict[str, list[dict[str, str]]] = {}
    for row in rows:
        by_trainset.setdefault(row["id"][:7], []).append(row)
    for k, (trainset, members) in enumerate(by_trainset.items()):
        sheet.merge_range(r, 0, r, 6, f"Trainset {trainset}", head)  # a group heading
        r += 1
        first = r
        for i, row in enumerate(members):
            sheet.write_string(r, 0, row["id"])
            diameter = float(row["diameter_mm"])
            if i % 5 == 1:
                sheet.write_string(r, 1, row["diameter_mm"])  # a number stored as text
            elif i % 5 == 2:
                # a formula, with the value Excel stored when it saved the workbook
                sheet.write_formula(r, 1, f"={diameter - 1}+1", mm, diameter)
            else:
                sheet.write_number(r, 1, diameter, mm)
            sheet.write_number(r, 2, float(row["speed_kmh"]))
            km = float(row["km_since_reprofile"])
            sheet.write_string(r, 3, row["km_since_reprofile"]) if i % 7 == 3 else sheet.write_number(r, 3, km)
            sheet.write_datetime(r, 5, dt.datetime(2026, 1, 1) + dt.timedelta(days=i + k), date)
            sheet.write_string(r, 6, "flat spot" if i == 0 else "")
            cells[row["id"]] = f"Wheelsets!A{r + 1}"
            r += 1
        sheet.merge_range(first, 4, r - 1, 4, trainset)  # the trainset written once for its wheelsets
        r += 1  # an empty row between trainsets
    book.close()
    return cells


@pytest.fixture(scope="module")
def depot_book(tmp_path_factory):
    folder = tmp_path_factory.mktemp("book")
    cells = write_depot_workbook(folder / "fleet.xlsx", example_rows())
    return folder, cells


def test_the_example_fleet_from_a_workbook_equals_the_csv(depot_book):
    folder, _ = depot_book
    (folder / "fleet.yaml").write_text(HEAD + "wheelsets_xlsx: {file: fleet.xlsx, sheet: wheelsets}\n")
    (folder / "fleet-csv.yaml").write_text(HEAD + f"wheelsets_csv: {EXAMPLE_CSV}\n")
    book = load_fleet(folder / "fleet.yaml").wheelsets
    ref = load_fleet(folder / "fleet-csv.yaml").wheelsets
    assert len(book) == len(ref) == 192
    shared = list(ref.columns)
    assert book[shared].equals(ref)  # numbers exact, whether stored as number, text or formula
    assert book["trainset"].tolist() == [i[:7] for i in ref["id"]]  # the merged cell fills its rows
    assert re.fullmatch(r"2026-\d\d-\d\d", book["last_turned"].iloc[0])  # a real date, as ISO
    assert book["notes"].iloc[0] == "flat spot"


def test_without_a_sheet_the_first_sheet_with_the_header_is_read(depot_book):
    folder, _ = depot_book
    (folder / "plain.yaml").write_text(HEAD + "wheelsets_csv: fleet.xlsx\n")  # wheelsets_csv accepts a workbook
    assert len(load_fleet(folder / "plain.yaml").wheelsets) == 192


@pytest.mark.slow
def test_a_workbook_fleet_plans_and_carries_its_columns_to_plan_csv(tmp_path):
    rows = example_rows()[:8]
    write_depot_workbook(tmp_path / "fleet.xlsx", rows)
    (tmp_path / "fleet.yaml").write_text(HEAD + "wheelsets_xlsx: fleet.xlsx\n")
    import wheelmaint as wm

    result = wm.plan_fleet(wm.load_fleet(tmp_path / "fleet.yaml"))
    wm.write_plan(result, tmp_path / "report")
    with (tmp_path / "report" / "plan.csv").open(newline="") as f:
        plan = list(csv.DictReader(f))
    assert len(plan) == 8
    assert {"last_turned", "notes"} <= set(plan[0])
    assert {r["notes"] for r in plan} == {"flat spot", ""}
    assert all(re.fullmatch(r"2026-\d\d-\d\d", r["last_turned"]) for r in plan)


def book_with(tmp_path, cells: dict[str, object], name="Sheet1") -> Path:
    """A one-sheet workbook with a wheelset header and the given cells (A1 names) on top."""
    path = tmp_path / "ws.xlsx"
    book = xlsxwriter.Workbook(str(path))
    sheet = book.add_worksheet(name)
    sheet.write_row(0, 0, ["id", "diameter_mm", "speed_kmh", "km_since_reprofile"])
    sheet.write_row(1, 0, ["B-1", 900.0, 300, 1000])
    for ref, value in cells.items():
        if value is None:
            sheet.write_blank(ref, None)
        else:
            sheet.write(ref, value)
    book.close()
    (tmp_path / "fleet.yaml").write_text(PLAIN + "wheelsets_xlsx: ws.xlsx\n")
    return tmp_path / "fleet.yaml"


def error_of(path: Path) -> str:
    with pytest.raises(InputError) as info:
        load_fleet(path)
    message = str(info.value)
    assert "\n" not in message
    return message


@pytest.mark.parametrize(
    "cells, pattern",
    [
        (
            {"A3": "B-2", "B3": "nine hundred", "C3": 300, "D3": 1000},
            r"ws\.xlsx:Sheet1!B3: wheelset 'B-2': diameter_mm must be",
        ),
        (
            {"A3": "B-2", "B3": "900,5", "C3": 300, "D3": 1000},
            r"ws\.xlsx:Sheet1!B3: .*'900,5' \(a decimal comma: .*csv-dialect eu",
        ),
        (
            {"A3": "B-2", "B3": 9000.0, "C3": 300, "D3": 1000},
            r"ws\.xlsx:Sheet1!B3: wheelset 'B-2': diameter_mm = 9000 is not",
        ),
        (
            {"A3": "B-2", "B3": 900.0, "C3": True, "D3": 1000},
            r"ws\.xlsx:Sheet1!C3: wheelset 'B-2': speed_kmh must be .*'TRUE'",
        ),
        ({"A3": None, "B3": 900.0, "C3": 300, "D3": 1000}, r"ws\.xlsx:Sheet1!A3: id is empty"),
        (
            {"A3": "B-2", "B3": 900.0, "C3": 300, "D3": 1000, "F3": "x"},
            r"ws\.xlsx:Sheet1!F3: 'x' stands right of the header",
        ),
        ({"B1": "Diameter"}, r"ws\.xlsx:Sheet1!A1: missing column 'diameter_mm' \(is 'Diameter' meant"),
        (
            {"E1": "Speed_KMH"},
            r"ws\.xlsx:Sheet1!E1: column 5 \('Speed_KMH'\) has the name of column 3 \(a column given twice\)",
        ),
        ({"A3": "B-1", "B3": 900.0, "C3": 300, "D3": 1000}, r"ws\.xlsx:Sheet1!A3.*duplicate wheelset id 'B-1'"),
    ],
)
def test_every_problem_names_file_sheet_and_cell(tmp_path, cells, pattern):
    assert re.search(pattern, error_of(book_with(tmp_path, cells))), error_of(book_with(tmp_path, cells))


def test_a_missing_sheet_or_a_file_that_is_no_workbook_is_one_line(tmp_path):
    book_with(tmp_path, {})
    (tmp_path / "fleet.yaml").write_text(PLAIN + "wheelsets_xlsx: {file: ws.xlsx, sheet: Sheet2}\n")
    message = error_of(tmp_path / "fleet.yaml")
    assert re.search(r"no sheet 'Sheet2' .*did you mean 'Sheet1'.*its sheets: Sheet1", message)
    (tmp_path / "bad.xlsx").write_text("id,diameter_mm\n")
    (tmp_path / "fleet.yaml").write_text(PLAIN + "wheelsets_xlsx: bad.xlsx\n")
    assert re.search(r"bad\.xlsx: cannot read wheelsets workbook as a workbook", error_of(tmp_path / "fleet.yaml"))
    (tmp_path / "fleet.yaml").write_text(PLAIN + "wheelsets_xlsx: {file: ws.xlsx, sheets: Sheet1}\n")
    assert "sheets" in error_of(tmp_path / "fleet.yaml")


def test_a_sheet_that_starts_away_from_a1_names_its_real_cells(tmp_path):
    path = tmp_path / "off.xlsx"
    book = xlsxwriter.Workbook(str(path))
    sheet = book.add_worksheet("List")
    sheet.write_row("C4", ["Id", "Diameter_mm", "Speed_kmh"])
    sheet.write_row("C5", ["B-1", 900.0, 300])
    sheet.write_row("C7", ["B-2", "x", 300])
    book.close()
    table = read_sheet_table(path, what="wheelsets workbook", header_names=("id",))
    assert table.sheet == "List" and table.columns == ["id", "diameter_mm", "speed_kmh"]
    assert [table.cell(i, "diameter_mm") for i in range(2)] == [f"{path}:List!D5", f"{path}:List!D7"]
    (tmp_path / "fleet.yaml").write_text(PLAIN + "wheelsets_xlsx: off.xlsx\n")
    assert error_of(tmp_path / "fleet.yaml").startswith(f"{path}:List!D7: wheelset 'B-2': Diameter_mm")


@pytest.mark.parametrize(
    "row, col, name", [(0, 0, "A1"), (4, 1, "B5"), (0, 25, "Z1"), (9, 26, "AA10"), (0, 701, "ZZ1")]
)
def test_cell_names_are_excels(row, col, name):
    assert cell_name(row, col) == name


@settings(max_examples=15, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(
    values=st.lists(
        st.tuples(
            st.floats(830, 920, allow_nan=False).map(lambda x: round(x, 2)),
            st.integers(0, 2_000_000),
            st.sampled_from(["number", "text", "formula"]),
        ),
        min_size=1,
        max_size=12,
    )
)
def test_numbers_read_back_exactly_however_they_are_stored(tmp_path, values):
    """Law: a diameter or km written as a number, as text or as a formula's stored value reads back equal."""
    path = tmp_path / "prop.xlsx"
    book = xlsxwriter.Workbook(str(path))
    sheet = book.add_worksheet("Wheelsets")
    sheet.write_row(0, 0, ["ID", "diameter_mm", "SPEED_KMH", "km_since_reprofile"])
    for i, (diameter, km, how) in enumerate(values, start=1):
        sheet.write_number(i, 0, 1000 + i)  # ids typed as numbers stay "1001", not "1001.0"
        if how == "number":
            sheet.write_number(i, 1, diameter)
            sheet.write_number(i, 3, km)
        elif how == "text":
            sheet.write_string(i, 1, repr(diameter))
            sheet.write_string(i, 3, str(km))
        else:
            sheet.write_formula(i, 1, f"={diameter}", None, diameter)
            sheet.write_formula(i, 3, f"={km}", None, km)
        sheet.write_number(i, 2, 300)
    book.close()
    (tmp_path / "prop.yaml").write_text(PLAIN + "wheelsets_xlsx: prop.xlsx\n")
    wheelsets = load_fleet(tmp_path / "prop.yaml").wheelsets
    assert wheelsets["id"].tolist() == [str(1000 + i) for i in range(1, len(values) + 1)]
    assert wheelsets["diameter_mm"].tolist() == [v[0] for v in values]
    assert wheelsets["km_since_reprofile"].tolist() == [float(v[1]) for v in values]

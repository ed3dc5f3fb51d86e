"""Which reader for the wheelset workbook: python-calamine, fastexcel or openpyxl, side by side.

Writes a 10,000-row wheelset sheet with xlsxwriter (another tool than the readers, with a styled
header, real numbers, dates and numbers stored as text), then reads every cell of it as Python
values with each reader, best of five, in one process. Run from the project root:

    .venv/bin/python bench/xlsx_read.py            # ~15 s; needs xlsxwriter, fastexcel (pip install)

Prints each reader's time and its ratio to python-calamine's.
"""

from __future__ import annotations

import datetime as dt
import sys
import tempfile
import time
from pathlib import Path

ROWS = 10_000


def write_book(path: Path) -> None:
    import xlsxwriter

    book = xlsxwriter.Workbook(str(path))
    sheet = book.add_worksheet("Wheelsets")
    bold = book.add_format({"bold": True, "bg_color": "#DDEBF7"})
    date = book.add_format({"num_format": "dd.mm.yyyy"})
    header = ["ID", "Diameter_mm", "Speed_kmh", "km_since_reprofile", "last_turned", "Notes"]
    sheet.write_row(0, 0, header, bold)
    start = dt.date(2026, 1, 1)
    for i in range(ROWS):
        row = i + 1
        sheet.write_string(row, 0, f"CR3-{i // 32:03d}-{i % 32:02d}")
        sheet.write_number(row, 1, 830.0 + (i * 0.37) % 90)
        sheet.write_string(row, 2, "300") if i % 7 == 0 else sheet.write_number(row, 2, 300 if i % 2 else 250)
        sheet.write_number(row, 3, (i * 137) % 200_000)
        sheet.write_datetime(row, 4, dt.datetime.combine(start + dt.timedelta(days=i % 300), dt.time()), date)
        sheet.write_string(row, 5, "checked" if i % 3 else "")
    book.close()


def read_calamine(path: Path) -> int:
    from python_calamine import load_workbook

    rows = load_workbook(str(path)).get_sheet_by_name("Wheelsets").to_python()
    return sum(len(r) for r in rows)


def read_fastexcel(path: Path) -> int:
    import fastexcel

    # fastexcel types each column from its cells: a column mixing numbers and text is read as text,
    # and the values reach Python only through Arrow (pyarrow)
    sheet = fastexcel.read_excel(str(path)).load_sheet("Wheelsets", header_row=None)
    rows = sheet.to_arrow().to_pylist()
    return sum(len(r) for r in rows)


def read_openpyxl(path: Path) -> int:
    import openpyxl

    book = openpyxl.load_workbook(str(path), read_only=True, data_only=True)
    rows = list(book["Wheelsets"].iter_rows(values_only=True))
    book.close()
    return sum(len(r) for r in rows)


def best_of(function, path: Path, runs: int = 5) -> float:
    times = []
    for _ in range(runs):
        t0 = time.perf_counter()
        function(path)
        times.append(time.perf_counter() - t0)
    return min(times)


def main() -> int:
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "wheelsets.xlsx"
        write_book(path)
        print(f"{ROWS} rows x 6 columns, {path.stat().st_size / 1e3:.0f} kB (written by xlsxwriter)")
        readers = {"python-calamine": read_calamine, "fastexcel": read_fastexcel, "openpyxl (read-only)": read_openpyxl}
        times = {}
        for name, function in readers.items():
            try:
                times[name] = best_of(function, path)
            except ImportError as exc:
                print(f"{name:22s} not installed ({exc})")
        base = times.get("python-calamine")
        for name, seconds in times.items():
            ratio = f"  {seconds / base:5.2f}x calamine" if base else ""
            print(f"{name:22s} {seconds * 1e3:8.1f} ms{ratio}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

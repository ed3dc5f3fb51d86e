"""plan.html and plan.xlsx of the example fleet: the workbook against the CSVs, the page without
JavaScript, and the page in a real browser (headless Chromium through Playwright: no console error,
no network request, counts, sorting and filtering against plan.csv, a wheelset's detail, the work
list, a screenshot for review).

The browser tests (marked ``browser``) find Chromium at the usual paths or Playwright's own
(``tests/browsers.py``), pass ``--no-sandbox`` only when run as root, and where none is found are
skipped with the one command that enables them. ``WHEELMAINT_HTML_REPORT_DIR`` puts the report (and
screenshot.png) in a folder of your choice instead of a temporary one.
"""

from __future__ import annotations

import dataclasses
import datetime as dt
import io
import json
import math
import os
import re
import struct
import time
from html.parser import HTMLParser
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from browsers import find_chromium, launch_args, skip_reason

from wheelmaint.fleet.loader import load_fleet
from wheelmaint.io.tables import neutralise_cell
from wheelmaint.planning.planner import ACTIONS, plan_fleet
from wheelmaint.report.page import STATIC_ROWS, MeasuredSpectrum, compact, page_data, plan_html, unpack_data
from wheelmaint.report.page_data import packed_data, page_block
from wheelmaint.report.summary import ACTION_COLOURS, RISK_COLOURS, action_kind, assumptions
from wheelmaint.report.workbook import plan_workbook
from wheelmaint.report.writer import write_plan

pytestmark = pytest.mark.integration  # whole reports, a headless browser

ROOT = Path(__file__).resolve().parents[2]
EXAMPLE = ROOT / "configs" / "fleet-example.yaml"
TABLES = ("plan", "visits", "turnings", "risk", "windows", "trainsets", "value")


# --- one plan and its report for the module ------------------------------------------------------


@pytest.fixture(scope="module")
def result():
    return plan_fleet(load_fleet(EXAMPLE))


@pytest.fixture(scope="module")
def report(result, tmp_path_factory) -> Path:
    chosen = os.environ.get("WHEELMAINT_HTML_REPORT_DIR")
    folder = Path(chosen) if chosen else tmp_path_factory.mktemp("report")
    write_plan(result, folder)
    return folder


@pytest.fixture(scope="module")
def plan_csv(report) -> pd.DataFrame:
    return pd.read_csv(report / "plan.csv", keep_default_na=False, dtype=str)


def _number(text: str) -> float:
    return float(text) if text != "" else math.nan


def _plan_numbers(plan_csv: pd.DataFrame) -> pd.DataFrame:
    """plan.csv with the columns the action table uses, typed; due km/date as the page defines them."""
    frame = plan_csv.copy()
    for column in ("diameter_mm", "next_turning_km", "unscheduled_to_km", "p_high", "current_speed_kmh"):
        frame[column] = frame[column].map(_number)
    unscheduled = frame["recommended_action"] == "unscheduled turning"
    frame["due_km"] = np.where(unscheduled, frame["unscheduled_to_km"], frame["next_turning_km"])
    frame["due_date"] = np.where(unscheduled, frame["unscheduled_to_date"], frame["next_turning_date"])
    now = ~np.isfinite(frame["due_km"])
    frame.loc[now, "due_km"] = 0.0
    frame.loc[now, "due_date"] = "2026-12-01"  # the example's start date: due now
    frame["kind"] = frame["recommended_action"].map(action_kind)
    return frame


def _urgency(frame: pd.DataFrame) -> list[str]:
    """Wheelset ids in the order the page lists them first: replacements due now and actions in a
    high-risk window now, then the lathe visits' wheelsets, then the other actions, then keep; each
    by the km the action is due (never infinite), action and id."""
    rank = frame["kind"].map({a: i for i, a in enumerate(ACTIONS)})
    soon = frame["action_km"].astype(float)
    acting = frame["kind"] != "keep"
    now = ((frame["kind"] == "replace") & (soon <= 0)) | (acting & (frame["current_risk"] == "high"))
    group = np.where(now, 0, np.where(frame["visit"].notna(), 1, np.where(acting, 2, 3)))
    ordered = frame.assign(_g=group, _r=rank, _s=soon).sort_values(["_g", "_s", "_r", "wheelset_id"])
    return list(ordered["wheelset_id"])


# --- plan.xlsx -----------------------------------------------------------------------------------


def _xlsx_text(value) -> str:
    """A workbook cell as the CSVs write it (for the comparison)."""
    if value is None:
        return ""
    if isinstance(value, dt.datetime):
        assert value.time() == dt.time(0), value
        return value.date().isoformat()
    if isinstance(value, bool):
        return str(value)
    return str(neutralise_cell(value)) if isinstance(value, str) else repr(value)


def _same_cell(csv_text: str, cell) -> bool:
    if isinstance(cell, int | float) and not isinstance(cell, bool):
        return float(csv_text) == float(cell)
    return csv_text == _xlsx_text(cell)


def test_the_workbook_has_the_values_of_the_csvs(report, result):
    from openpyxl import load_workbook

    book = load_workbook(report / "plan.xlsx", read_only=True)
    assert book.sheetnames == list(TABLES) + ["assumptions"]
    for name in TABLES:
        csv = pd.read_csv(report / f"{name}.csv", keep_default_na=False, dtype=str)
        rows = list(book[name].iter_rows(values_only=True))
        assert list(rows[0]) == list(csv.columns), name
        assert len(rows) - 1 == len(csv), name
        for i, (expected, got) in enumerate(zip(csv.itertuples(index=False), rows[1:], strict=True)):
            got = tuple(got) + (None,) * (len(csv.columns) - len(got))  # a row ends at its last filled cell
            bad = [(c, e, g) for c, e, g in zip(csv.columns, expected, got, strict=True) if not _same_cell(e, g)]
            assert not bad, f"{name} row {i + 2}: {bad[:3]}"
    sheet = list(book["assumptions"].iter_rows(values_only=True))
    expected = assumptions(result)
    assert list(sheet[0]) == ["item", "value"]
    assert [list(r) for r in sheet[1:]] == expected.values.tolist()
    items = dict(zip(expected["item"], expected["value"], strict=False))
    assert {"wheelmaint version", "numpy version", "pandas version", "wear law", "f2 from", "horizon [km]"} <= set(
        items
    )


def test_the_workbook_freezes_filters_colours_and_dates(report):
    from openpyxl import load_workbook

    book = load_workbook(report / "plan.xlsx")
    plan = book["plan"]
    header = [c.value for c in plan[1]]
    assert plan.freeze_panes == "A2"
    assert plan.auto_filter.ref == f"A1:{plan.cell(1, len(header)).column_letter}{plan.max_row}"
    assert all(c.font.b for c in plan[1])
    risk, action, date = (header.index(n) + 1 for n in ("current_risk", "recommended_action", "next_turning_date"))
    for row in range(2, plan.max_row + 1):
        cell = plan.cell(row, risk)
        assert cell.fill.fgColor.rgb[-6:] == RISK_COLOURS[cell.value], (row, cell.value)
        cell = plan.cell(row, action)
        colour = ACTION_COLOURS.get(action_kind(cell.value))
        assert (cell.fill.fgColor.rgb[-6:] if cell.fill.fill_type else None) == colour
        cell = plan.cell(row, date)
        assert cell.value is None or (cell.is_date and cell.number_format == "yyyy-mm-dd")
    assert isinstance(plan.cell(2, date).value, dt.datetime)  # a real date, not text
    for name in book.sheetnames:
        assert book[name].freeze_panes == "A2", name


def test_the_same_plan_gives_the_same_workbook_bytes(report, result):
    first = plan_workbook(result)
    assert first == plan_workbook(result) == (report / "plan.xlsx").read_bytes()
    from openpyxl import load_workbook

    props = load_workbook(io.BytesIO(first)).properties
    assert props.created == props.modified == dt.datetime(2026, 12, 1)  # the plan's start date


def test_the_workbook_stores_formula_like_text_as_text(result):
    from openpyxl import load_workbook

    plan = result.plan.copy()
    plan.loc[0, "wheelset_id"] = "=HYPERLINK(1)"
    data = plan_workbook(dataclasses.replace(result, plan=plan))
    cell = load_workbook(io.BytesIO(data))["plan"]["A2"]
    assert cell.value == "=HYPERLINK(1)" and cell.data_type == "s"


# --- plan.html without JavaScript ----------------------------------------------------------------


class _Tables(HTMLParser):
    """The tables of a page by id: rows of cell texts, and the data-count cells."""

    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.tables: dict[str, list[list[str]]] = {}
        self.counts: dict[str, str] = {}
        self.urls: list[str] = []
        self.scripts_with_src = 0
        self._table = None
        self._cell: list[str] | None = None
        self._count = None
        self._depth = 0

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        for key in ("src", "href", "action", "poster", "data"):
            if key in a and a[key] is not None:
                self.urls.append(a[key])
        if tag == "script" and "src" in a:
            self.scripts_with_src += 1
        if tag == "table" and a.get("id"):
            self._table = a["id"]
            self.tables[self._table] = []
        elif tag == "tr" and self._table:
            self.tables[self._table].append([])
        elif tag in ("td", "th") and self._table:
            self._cell = []
        if "data-count" in a:
            self._count = a["data-count"]
            self.counts[self._count] = ""

    def handle_endtag(self, tag):
        if tag in ("td", "th") and self._cell is not None and self._table:
            self.tables[self._table][-1].append("".join(self._cell).strip())
            self._cell = None
        elif tag == "table":
            self._table = None
        if tag in ("td", "span"):
            self._count = None

    def handle_data(self, data):
        if self._cell is not None:
            self._cell.append(data)
        if self._count:
            self.counts[self._count] += data


@pytest.fixture(scope="module")
def page(report) -> _Tables:
    parser = _Tables()
    parser.feed((report / "plan.html").read_text(encoding="utf-8"))
    parser.close()
    return parser


def test_the_page_holds_the_tables_without_javascript(page, report, plan_csv):
    frame = _plan_numbers(plan_csv)
    assert page.counts["wheelsets"] == f"{len(plan_csv):,}"
    for risk in ("high", "medium", "low"):
        assert int(page.counts[f"risk:{risk}"].replace(",", "")) == int((plan_csv["current_risk"] == risk).sum())
    for action in ACTIONS:
        assert int(page.counts[f"action:{action}"].replace(",", "")) == int((frame["kind"] == action).sum())
    actions = page.tables["wm-actions"]
    header, rows = actions[0], actions[1:]
    assert header[:4] == ["wheelset", "trainset", "car", "D [mm]"] and header[-1] == "reason"
    assert len(rows) == min(STATIC_ROWS, len(plan_csv))
    assert [r[0] for r in rows] == _urgency(frame)[: len(rows)]
    by_id = plan_csv.set_index("wheelset_id")
    for r in rows:
        assert float(r[3]) == float(by_id.loc[r[0], "diameter_mm"])
        assert r[-1] == by_id.loc[r[0], "reason"]
    windows = pd.read_csv(report / "windows.csv")
    table = page.tables["wm-windows"][1:]
    assert len(table) == len(windows)
    assert [float(r[5]) for r in table] == windows["window_from_mm"].tolist()
    assert len(page.tables["wm-trainsets"]) - 1 == len(pd.read_csv(report / "trainsets.csv"))
    assert {"wm-counts-risk", "wm-counts-action", "wm-assumptions", "wm-value"} <= set(page.tables)


def test_the_page_is_self_contained(page, report):
    text = (report / "plan.html").read_text(encoding="utf-8")
    assert page.scripts_with_src == 0
    assert all(u.startswith(("data:", "#")) for u in page.urls), [u for u in page.urls if not u.startswith("data")]
    assert "Content-Security-Policy" in text and "default-src 'none'" in text
    assert not re.search(r"url\(\s*['\"]?(?!data:)", text)  # no CSS url() but data:
    assert not re.search(r"@import|<link[^>]+stylesheet|<iframe|<object|<embed", text)
    assert "data:image/png;base64," in text  # the life chart, inline


def test_user_text_is_escaped_and_the_compact_data_is_lossless(result):
    plan = result.plan.copy()
    nasty = "</script><script>alert(1)</script>&<b>\"'"
    plan.loc[0, "wheelset_id"] = "X" + nasty
    plan.loc[0, "reason"] = "Reason " + nasty + ". Second. Third."
    text = plan_html(dataclasses.replace(result, plan=plan))
    assert "<script>alert(1)" not in text and "<b>" not in text
    assert text.count("<script") == 2  # the data and the page's own script
    data = page_data(dataclasses.replace(result, plan=plan))
    embedded = re.search(r'<script type="application/gzip\+base64" id="wm-data">(.*?)</script>', text, re.S).group(1)
    packed = unpack_data(embedded)
    assert packed == json.loads(json.dumps(compact(data)))
    # undo compact() as the script does, and compare with the plain rows
    cols = packed["cols"]
    for key, values in packed["dict"].items():
        for row in packed["rows"]:
            row[cols.index(key)] = values[row[cols.index(key)]]
    j = cols.index("reason")
    for row in packed["rows"]:
        row[j] = " ".join(packed["sentences"][k] for k in row[j])
    assert packed["rows"] == json.loads(json.dumps(data["rows"]))


# --- in a real browser -----------------------------------------------------------------------------


@pytest.fixture(scope="module")
def browser():
    sync_api = pytest.importorskip("playwright.sync_api", reason="playwright is not installed (pip install '.[test]')")
    executable = find_chromium()
    if executable is None:
        pytest.skip(skip_reason())
    with sync_api.sync_playwright() as p:
        chromium = p.chromium.launch(executable_path=executable, args=launch_args())
        yield chromium
        chromium.close()


class _Session:
    """A page of plan.html with every request routed (only the file itself is let through) and the
    console errors collected."""

    def __init__(self, browser, path: Path):
        self.url = path.resolve().as_uri()
        self.context = browser.new_context(viewport={"width": 1280, "height": 800})
        self.requests: list[str] = []
        self.errors: list[str] = []
        self.dialogs: list[str] = []
        self.context.route("**/*", self._route)
        self.page = self.context.new_page()
        self.page.on("console", lambda m: self.errors.append(m.text) if m.type == "error" else None)
        self.page.on("pageerror", lambda e: self.errors.append(str(e)))
        self.page.on("request", lambda r: self.requests.append(r.url))
        self.page.on("dialog", lambda d: (self.dialogs.append(d.message), d.dismiss()))
        self.page.goto(self.url)
        self.page.wait_for_selector("html[data-ready='1']", state="attached")

    def _route(self, route):
        self.requests.append(route.request.url)
        if route.request.url == self.url:
            route.continue_()
        else:
            route.abort()

    def until(self, expression: str, timeout_s: float = 10.0) -> None:
        """Wait until ``expression`` is true in the page (polled from here: the page's
        Content-Security-Policy forbids the eval that ``page.wait_for_function`` uses)."""
        deadline = time.monotonic() + timeout_s
        while not self.page.evaluate(expression):
            assert time.monotonic() < deadline, f"timed out waiting for {expression}"
            time.sleep(0.02)

    def ids(self) -> list[str]:
        return self.page.eval_on_selector_all("#wm-actions tbody tr th a", "els => els.map(e => e.textContent)")

    def matching(self) -> int:
        return int(self.page.get_attribute("#wm-status", "data-matching"))

    def close(self):
        self.context.close()


@pytest.fixture(scope="module")
def session(browser, report):
    s = _Session(browser, report / "plan.html")
    yield s
    s.close()


@pytest.mark.browser
def test_the_page_loads_without_errors_or_requests(session):
    session.page.wait_for_load_state("load")
    assert session.errors == []
    assert set(session.requests) == {session.url}  # nothing but the file itself was attempted


@pytest.mark.browser
def test_the_counts_on_the_page_are_those_of_plan_csv(session, plan_csv):
    frame = _plan_numbers(plan_csv)
    counts = session.page.eval_on_selector_all(
        "[data-count]", "els => Object.fromEntries(els.map(e => [e.dataset.count, e.textContent]))"
    )
    assert int(counts["wheelsets"].replace(",", "")) == len(plan_csv)
    assert int(counts["trainsets"]) == plan_csv["trainset"].nunique()
    for risk in ("high", "medium", "low"):
        assert int(counts[f"risk:{risk}"].replace(",", "")) == int((plan_csv["current_risk"] == risk).sum())
    for action in ACTIONS:
        assert int(counts[f"action:{action}"].replace(",", "")) == int((frame["kind"] == action).sum())
    assert session.matching() == len(plan_csv)
    assert session.ids() == _urgency(frame)[:50]  # the first page, most urgent first
    # every row the script unpacked (text columns by index, reasons from shared sentences) is plan.csv's
    unpacked = session.page.evaluate(
        "wheelmaint.view().map(id => [id, wheelmaint.row(id).car, wheelmaint.row(id).reason])"
    )
    expected = zip(plan_csv["wheelset_id"], plan_csv["car"], plan_csv["reason"], strict=True)
    assert sorted(map(tuple, unpacked)) == sorted(expected)


def _sorted_ids(frame: pd.DataFrame, column: str, ascending: bool) -> list[str]:
    """Ids sorted as the page sorts: by ``column`` (empty last either way), then by wheelset id."""
    present = frame[frame[column].notna() & (frame[column] != "")]
    absent = frame.drop(present.index).sort_values("wheelset_id")
    ordered = present.sort_values("wheelset_id").sort_values(column, ascending=ascending, kind="stable")
    return list(ordered["wheelset_id"]) + list(absent["wheelset_id"])


@pytest.mark.browser
def test_sorting_and_filtering_match_plan_csv(session, plan_csv):
    page = session.page
    frame = _plan_numbers(plan_csv)
    page.select_option("#wm-size", "250")
    trainset = sorted(frame["trainset"].unique())[1]
    # the form's reset clears the filters in a timeout: set one first, so that its clearing shows the reset ran
    page.select_option("#wm-f-trainset", trainset)
    page.click("#wm-reset")
    session.until("wheelmaint.state.key === null && wheelmaint.state.trainset === '' && wheelmaint.view().length > 0")
    # filter by trainset and risk, sort by diameter (ascending, then descending)
    page.select_option("#wm-f-trainset", trainset)
    page.select_option("#wm-f-risk", "medium")
    page.click("#wm-actions thead th[data-key='d'] button")
    chosen = frame[(frame["trainset"] == trainset) & (frame["current_risk"] == "medium")]
    assert session.matching() == len(chosen) > 0
    assert session.ids() == _sorted_ids(chosen, "diameter_mm", True)
    page.click("#wm-actions thead th[data-key='d'] button")
    assert session.ids() == _sorted_ids(chosen, "diameter_mm", False)
    assert page.get_attribute("#wm-actions thead th[data-key='d']", "aria-sort") == "descending"
    # a car of that trainset
    car = sorted(chosen["car"].unique())[0]
    page.select_option("#wm-f-car", car)
    assert session.ids() == _sorted_ids(chosen[chosen["car"] == car], "diameter_mm", False)
    # the whole fleet: action and due date
    page.click("#wm-reset")
    session.until("wheelmaint.state.key === null && wheelmaint.state.trainset === ''")
    page.select_option("#wm-f-action", "needs action")
    needs = frame[frame["kind"] != "keep"]
    assert session.matching() == len(needs) and set(session.ids()) == set(needs["wheelset_id"])
    page.select_option("#wm-f-action", "keep")
    page.fill("#wm-f-date", "2027-01-31")
    page.dispatch_event("#wm-f-date", "change")
    due = frame[(frame["kind"] == "keep") & (frame["due_date"] != "") & (frame["due_date"] <= "2027-01-31")]
    assert session.matching() == len(due) > 0
    page.click("#wm-actions thead th[data-key='due_date'] button")
    assert session.ids() == _sorted_ids(due, "due_date", True)[:250]
    # risk sorts by severity (high first), not alphabetically
    page.select_option("#wm-f-action", "")
    page.fill("#wm-f-date", "")
    page.dispatch_event("#wm-f-date", "change")
    page.click("#wm-actions thead th[data-key='risk'] button")
    severity = frame.assign(_risk=frame["current_risk"].map({"high": 0, "medium": 1, "low": 2}))
    assert session.ids() == _sorted_ids(severity, "_risk", True)[:250]
    # search: in ids and reasons
    page.click("#wm-reset")
    session.until("wheelmaint.state.key === null && wheelmaint.state.action === ''")
    page.fill("#wm-f-search", "replace the wheelset")
    session.until("wheelmaint.state.search === 'replace the wheelset'")
    hits = frame[frame["reason"].str.lower().str.contains("replace the wheelset", regex=False)]
    assert session.matching() == len(hits) > 0
    page.press("#wm-f-search", "Enter")  # no form submission, so no navigation
    page.fill("#wm-f-search", "")
    page.click("#wm-reset")
    assert session.errors == []
    assert set(session.requests) == {session.url}


@pytest.mark.browser
def test_a_wheelsets_detail_opens(session, plan_csv, result):
    page = session.page
    page.click("#wm-reset")
    session.until("wheelmaint.state.key === null")
    first = session.ids()[0]
    page.click(f"#wm-actions tbody tr[data-id='{first}'] th a")
    page.wait_for_selector("#detail:not([hidden]) svg")
    assert page.inner_text("#detail h2") == f"Wheelset {first}"
    svgs = page.eval_on_selector_all("#detail svg.wm-plot", "els => els.map(e => e.dataset.level)")
    assert svgs == [f"{lv:g}" for lv in result.evaluations]
    assert page.eval_on_selector_all("#detail svg path.wm-curve", "els => els.length") == len(svgs)
    reason = plan_csv.set_index("wheelset_id").loc[first, "reason"]
    assert page.inner_text("#detail .wm-reason-full") == reason
    assert "No measurement" in page.inner_text("#detail .wm-no-measurement")
    assert page.evaluate(f"wheelmaint.row({json.dumps(first)}).reason") == reason
    page.evaluate("location.hash = '#actions'")
    page.wait_for_selector("#detail", state="hidden")
    assert session.errors == []


@pytest.mark.browser
def test_the_print_style_makes_a_work_list_per_trainset(session, plan_csv):
    page = session.page
    page.click("#wm-reset")
    session.until(f"wheelmaint.view().length === {len(plan_csv)}")
    sections = page.evaluate("wheelmaint.buildWorklist()")
    assert sections == plan_csv["trainset"].nunique()
    page.emulate_media(media="print")
    try:
        style = page.eval_on_selector_all("#worklist section", "els => els.map(s => getComputedStyle(s).breakBefore)")
        assert style[0] != "page" and set(style[1:]) == {"page"}  # one trainset per page
        assert page.evaluate("getComputedStyle(document.querySelector('main')).display") == "none"
        rows = page.eval_on_selector_all("#worklist tbody tr:not(.wm-why)", "els => els.length")
        assert rows == len(plan_csv)
    finally:
        page.emulate_media(media="screen")
        page.evaluate("wheelmaint.clearWorklist()")


@pytest.mark.browser
def test_screenshot_for_review(session, report):
    page = session.page
    page.evaluate("location.hash = ''")
    page.evaluate("window.scrollTo(0, 0)")
    page.screenshot(path=str(report / "screenshot.png"))
    png = (report / "screenshot.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and struct.unpack(">II", png[16:24]) == (1280, 800)
    print(f"screenshot: {report / 'screenshot.png'}")


@pytest.mark.browser
def test_a_measured_spectrum_is_drawn_and_user_text_stays_text(browser, result, tmp_path):
    plan = result.plan.copy()
    nasty = "X</script><img src=x onerror=alert(1)>"
    plan.loc[0, "wheelset_id"] = nasty
    orders = list(range(1, 31))
    spectrum = MeasuredSpectrum(
        orders, [5.0 + (n == 20) * 18 for n in orders], [4.0] * 30, "test <device>", "2026-11-30"
    )
    path = tmp_path / "plan.html"
    path.write_text(plan_html(dataclasses.replace(result, plan=plan), measurements={nasty: spectrum}), encoding="utf-8")
    s = _Session(browser, path)
    try:
        s.page.evaluate(f"location.hash = '#ws=' + encodeURIComponent({json.dumps(nasty)})")
        s.page.wait_for_selector("#detail:not([hidden]) svg")
        assert s.page.inner_text("#detail h2") == f"Wheelset {nasty}"
        assert s.page.eval_on_selector_all("#detail svg rect.wm-bar", "els => els.length") == 30
        assert "test <device>" in s.page.inner_text("#detail")
        assert s.dialogs == [] and s.errors == []
        assert set(s.requests) == {s.url}
    finally:
        s.close()


def test_the_data_block_built_by_column_is_the_row_by_row_one(result):
    """plan.html's block, built column by column, is byte for byte packed_data(page_data(...)), also with
    reasons, text and missing values a plan rarely has (a shared sentence, quotes, an empty reason)."""
    plan = result.plan.copy()
    plan.loc[plan.index[:3], "reason"] = ["", 'Say "no". Then "yes".', 'Then "yes". Say "no".']
    plan.loc[plan.index[3], "car"] = None
    for case in (result, dataclasses.replace(result, plan=plan)):
        data, block = page_block(case, head=5)
        full = page_data(case)
        assert block == packed_data(full)
        assert data["rows"] == full["rows"][:5]


@pytest.mark.browser
def test_a_filter_of_many_ids_is_a_text_box(browser, report, plan_csv):
    """Past ``MAX_OPTIONS`` choices (500 on a page; 2 here, set before the script runs) the trainset and
    car filters are text boxes for an exact id, not lists: a fleet without structure has a trainset
    per wheelset, and 100,000 options take a browser seconds to lay out."""
    context = browser.new_context(viewport={"width": 1280, "height": 800})
    context.add_init_script("window.wheelmaintMaxOptions = 2")
    try:
        page = context.new_page()
        page.goto((report / "plan.html").resolve().as_uri())
        page.wait_for_selector("html[data-ready='1']", state="attached")
        assert page.eval_on_selector("#wm-f-trainset", "e => e.tagName") == "INPUT"
        trainset = sorted(plan_csv["trainset"].unique())[1]
        page.fill("#wm-f-trainset", trainset)
        page.dispatch_event("#wm-f-trainset", "change")
        chosen = plan_csv[plan_csv["trainset"] == trainset]
        assert int(page.get_attribute("#wm-status", "data-matching")) == len(chosen) > 0
        # the car filter follows the trainset: a text box while that trainset has more than 2 cars
        cars = sorted(chosen["car"].unique())
        tag = page.eval_on_selector("#wm-f-car", "e => e.tagName")
        assert tag == ("INPUT" if len(cars) > 2 else "SELECT")
        page.fill("#wm-f-car", cars[0]) if tag == "INPUT" else page.select_option("#wm-f-car", cars[0])
        page.dispatch_event("#wm-f-car", "change")
        in_car = chosen[chosen["car"] == cars[0]]
        assert int(page.get_attribute("#wm-status", "data-matching")) == len(in_car) > 0
        page.fill("#wm-f-trainset", "no-such-trainset")
        page.dispatch_event("#wm-f-trainset", "change")
        assert int(page.get_attribute("#wm-status", "data-matching")) == 0
    finally:
        context.close()

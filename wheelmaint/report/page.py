"""plan.html: a fleet plan as one self-contained page a depot planner opens offline.

The page holds the summary (counts by risk and by action, what the plan assumed), the life chart
(the PNG inline), the action table (most urgent first, each wheelset with its reason), a detail view
per wheelset (growth against diameter at each level near the wheel, drawn as SVG in the browser),
the windows, trainsets and value tables, and a print style that turns the action table into a work
list, one trainset per page.

Self-contained: CSS, script and figures are inline (data: URIs); a Content-Security-Policy forbids
every network request. Without JavaScript the tables are plain HTML (the action table its first
:data:`STATIC_ROWS` rows, with a note pointing to plan.csv); the script adds sorting, filtering,
search and paging over every wheelset, and draws a wheelset's detail on demand from compact JSON
embedded in the page (:mod:`wheelmaint.report.page_data`), so a 10,000-wheelset fleet stays a few MB.
"""

from __future__ import annotations

import base64
import html
import math
from collections.abc import Mapping, Sequence
from importlib import resources
from typing import Any

import numpy as np
import pandas as pd

from ..io.tables import round_for_output
from ..planning.planner import ACTIONS, Action, FleetPlan
from .page_data import TABLE_COLUMNS, MeasuredSpectrum, compact, packed_data, page_block, page_data, unpack_data
from .summary import (
    ACTION_COLOURS,
    RISK_COLOURS,
    RISKS,
    assumptions,
    risk_counts,
    trainsets_by_urgency,
)

__all__ = [
    "plan_html",
    "MeasuredSpectrum",
    "STATIC_ROWS",
    "TABLE_COLUMNS",
    "compact",
    "packed_data",
    "page_data",
    "unpack_data",
]

#: Rows of the action table written as plain HTML (what a reader without JavaScript sees).
STATIC_ROWS = 200
_CSP = (
    "default-src 'none'; img-src data:; style-src 'unsafe-inline'; script-src 'unsafe-inline'; "
    "connect-src 'none'; form-action 'none'; base-uri 'none'"
)


# --- static HTML ---------------------------------------------------------------------------------


def _e(value) -> str:
    return html.escape(str(value), quote=True)


def cell_text(kind: str, value: Any) -> str:
    """A cell of the action table as text (the script formats the same way): "-" where empty, km 0 "now"."""
    if value is None or value == "" or (isinstance(value, float) and not math.isfinite(value)):
        return "-"
    if kind == "mm":
        return f"{float(value):.2f}"
    if kind == "kmh":
        return f"{float(value):g}"
    if kind == "km":
        return "now" if float(value) <= 0 else f"{float(value):,.0f}"
    if kind == "p":
        return f"{float(value):.3f}"
    return str(value)


def _badge(kind: str, text: str, key: str | None = None) -> str:
    """A risk or action badge: its text, coloured by ``key`` (an action's kind; the text itself otherwise)."""
    slug = (text if key is None else key).replace(" ", "-")
    return f'<span class="wm-badge wm-{kind}-{_e(slug)}">{_e(text) or "-"}</span>'


def _static_cell(kind: str, value, key: str | None = None) -> str:
    text = cell_text(kind, value)
    if kind == "id":
        return f'<th scope="row"><a href="#ws={_e(_url_quote(text))}">{_e(text)}</a></th>'
    if kind in ("risk", "action"):
        return f'<td class="wm-badge-cell">{_badge(kind, text, key)}</td>'
    if kind == "reason":
        return f'<td class="wm-reason"><div title="{_e(text)}">{_e(text)}</div></td>'
    numeric = kind in ("mm", "kmh", "km", "p")
    return f'<td class="{"wm-num" if numeric else "wm-" + kind}">{_e(text)}</td>'


def _url_quote(text: str) -> str:
    from urllib.parse import quote

    return quote(text, safe="")


def _action_table(data: dict, total: int) -> str:
    keys = data["cols"]
    index = {k: keys.index(k) for k, _, _ in TABLE_COLUMNS}
    head = "".join(
        f'<th scope="col" data-key="{_e(k)}" data-kind="{_e(kind)}">{_e(label)}</th>'
        for k, label, kind in TABLE_COLUMNS
    )
    body = []
    for row in data["rows"][:STATIC_ROWS]:
        row_kind = row[keys.index("kind")]
        cells = "".join(
            _static_cell(kind, row[index[k]], row_kind if kind == "action" else None) for k, _, kind in TABLE_COLUMNS
        )
        body.append(f"<tr>{cells}</tr>")
    shown = min(total, STATIC_ROWS)
    note = (
        f'<p class="wm-nojs-note" id="wm-truncated">The first {shown:,} of {total:,} wheelsets, most urgent first. '
        "Every row, with every column, is in plan.csv and plan.xlsx; with JavaScript this table sorts, filters "
        "and pages through all of them.</p>"
        if total > shown
        else ""
    )
    return (
        f'<div class="wm-scroll"><table id="wm-actions" class="wm-table wm-actions"><caption>Wheelsets, most urgent '
        f"first ({total:,})</caption><thead><tr>{head}</tr></thead><tbody>{''.join(body)}</tbody></table></div>{note}"
    )


def _simple_table(table_id: str, caption: str, frame: pd.DataFrame, columns: Sequence[tuple[str, str]]) -> str:
    """A small table (all rows) that the script makes sortable; ``columns``: (column, header)."""
    if not len(frame.columns):
        return f'<p id="{_e(table_id)}">Not computed for this plan.</p>'
    rounded = round_for_output(frame)
    head = "".join(f'<th scope="col">{_e(label)}</th>' for _, label in columns)
    rows = []
    for _, r in rounded.iterrows():
        cells = []
        for column, _ in columns:
            value = r[column]
            if isinstance(value, pd.Timestamp) or value is pd.NaT:
                text = "" if pd.isna(value) else value.date().isoformat()
                cells.append(f"<td>{_e(text)}</td>")
            elif isinstance(value, int | float | np.number) and not isinstance(value, bool):
                finite = math.isfinite(float(value))
                text = people_number(value) if finite else ""
                data_v = f' data-v="{float(value)!r}"' if finite else ""
                cells.append(f'<td class="wm-num"{data_v}>{_e(text)}</td>')
            elif column == "risk":
                cells.append(f"<td>{_badge('risk', str(value))}</td>")
            else:
                cells.append(f"<td>{_e(value)}</td>")
        rows.append("<tr>" + "".join(cells) + "</tr>")
    return (
        f'<table id="{_e(table_id)}" class="wm-table wm-sortable"><caption>{_e(caption)}</caption>'
        f"<thead><tr>{head}</tr></thead><tbody>{''.join(rows)}</tbody></table>"
    )


_WINDOW_COLUMNS = (
    ("speed_kmh", "level [km/h]"),
    ("family", "family"),
    ("order", "order"),
    ("centre_diameter_mm", "centre [mm]"),
    ("centre_sd_mm", "centre sd [mm]"),
    ("window_from_mm", "from [mm]"),
    ("window_to_mm", "to [mm]"),
    ("window_width_mm", "width [mm]"),
    ("risk", "risk"),
    ("peak_growth_efolds_per_mm", "peak growth [e-folds/mm]"),
    ("peak_p_high", "peak p_high"),
    ("peak_p_growth", "peak p_growth"),
    ("efolds_gained_crossing", "e-folds crossing"),
    ("km_to_wear_through", "km to wear through [km]"),
)
_TRAINSET_COLUMNS = (
    ("trainset", "trainset"),
    ("wheelsets", "wheelsets"),
    ("current_speed_kmh", "now [km/h]"),
    ("recommended_speed_kmh", "run at [km/h]"),
    ("high_probability_wheelsets", "wheelsets at p_high"),
    ("off_routine_turnings", "off-routine turnings"),
    ("off_routine_visits", "off-routine visits"),
    ("unscheduled_turnings", "unscheduled"),
    ("deeper_turnings", "deeper"),
    ("replacements", "replacements"),
    ("next_turning_km", "next turning in [km]"),
    ("next_turning_date", "next turning"),
    ("reason", "reason"),
)
_VALUE_COLUMNS = (
    ("policy", "policy"),
    ("km_run_per_wheelset", "km per wheelset [km]"),
    ("diameter_turned_off_mm", "diameter turned off [mm]"),
    ("turnings", "turnings"),
    ("unscheduled_turnings", "unscheduled turnings"),
    ("efolds_in_windows", "e-folds in windows"),
    ("mean_amplitude_at_turning_um", "mean polygon at turning [um]"),
    ("max_amplitude_at_turning_um", "max polygon at turning [um]"),
    ("polygon_exposure_km", "km above the exposure polygon [km]"),  # issue 25: the plan in money
    ("cost_total_eur", "cost [EUR]"),
    ("cost_per_1000_wheelset_km_eur", "cost [EUR per 1,000 wheelset-km]"),
)


def people_number(value: Any) -> str:
    """A number as a person reads it: thousands separated, no exponent (2,038,932 not 2.03893e+06),
    at most 3 decimals (the tables are rounded as the CSVs before they get here)."""
    number = float(value)
    if isinstance(value, int | np.integer) or abs(number) >= 1000 or number == int(number):
        return f"{number:,.0f}"
    text = f"{number:,.3f}".rstrip("0").rstrip(".")
    return text if text not in ("-0", "") else "0"


_VISIT_COLUMNS = (
    ("visit", "visit"),
    ("trainset", "trainset"),
    ("from_date", "from"),
    ("to_date", "by"),
    ("from_km", "from [km]"),
    ("to_km", "by [km]"),
    ("wheelsets", "wheelsets"),
    ("turned", "turned"),
    ("replaced", "replaced"),
    ("total_cut_mm", "total cut [mm]"),
    ("wheelset_ids", "wheelsets at this visit"),
)
_WORK_COLUMNS = (
    ("wheelset_id", "wheelset"),
    ("trainset", "trainset"),
    ("recommended_action", "action"),
    ("visit", "visit"),
    ("action_date", "due by"),
    ("action_km", "due in [km]"),
    ("diameter_mm", "D now [mm]"),
)
#: Wheelsets listed on the first screen, under the visits (every one is in the action table below).
WORK_ROWS = 15


def _work(result: FleetPlan) -> str:
    """The first screen: the lathe visits off the schedule (visits.csv), soonest first, then the
    wheelsets in the order they are due (the first :data:`WORK_ROWS`)."""
    plan = result.plan.iloc[result.urgency_order()]
    acting = plan[plan["recommended_action"] != Action.KEEP].head(WORK_ROWS)
    visits = result.visits
    none = "<p>No lathe visit off the schedule over the horizon.</p>" if not len(visits) else ""
    return (
        '<section id="work"><h2>Work of the coming weeks</h2>'
        + (
            none
            or _simple_table(
                "wm-visits", "Lathe visits off the schedule, soonest first (visits.csv)", visits, _VISIT_COLUMNS
            )
        )
        + (
            _simple_table(
                "wm-work",
                f"The first {len(acting)} wheelsets to act on, most urgent first (all of them under Actions)",
                acting,
                _WORK_COLUMNS,
            )
            if len(acting)
            else "<p>No wheelset needs more than its routine turning.</p>"
        )
        + "</section>"
    )


def _count_table(table_id: str, caption: str, kind: str, counts: Mapping[str, int]) -> str:
    """A table of wheelsets per risk or action; each count cell has ``data-count="kind:value"``."""
    rows = "".join(
        f'<tr><th scope="row">{_badge(kind, key)}</th><td class="wm-num" data-count="{kind}:{_e(key)}">{n:,}</td></tr>'
        for key, n in counts.items()
    )
    head = f'<thead><tr><th scope="col">{kind}</th><th scope="col">wheelsets</th></tr></thead>'
    table = f'<table id="{table_id}" class="wm-table wm-counts"><caption>{caption}</caption>'
    return f"{table}{head}<tbody>{rows}</tbody></table>"


def _counts(result: FleetPlan, beside: str = "") -> str:
    """The counts by risk now and by action (``data-count`` cells), with ``beside`` next to them."""
    trainsets = result.plan["trainset"].nunique()
    return (
        f'<p class="wm-lead"><span data-count="wheelsets">{len(result.plan):,}</span> wheelsets in '
        f'<span data-count="trainsets">{trainsets:,}</span> trainsets.</p><div class="wm-cards">'
        + _count_table("wm-counts-risk", "Risk now", "risk", risk_counts(result.plan))
        + _count_table("wm-counts-action", "Actions", "action", result.action_counts())
        + f"{beside}</div>"
    )


def _assumptions(result: FleetPlan) -> str:
    rows = "".join(
        f'<tr><th scope="row">{_e(r.item)}</th><td>{_e(r.value)}</td></tr>' for r in assumptions(result).itertuples()
    )
    return (
        '<table id="wm-assumptions" class="wm-table wm-assumptions"><caption>What the plan assumed</caption>'
        f'<thead><tr><th scope="col">item</th><th scope="col">value</th></tr></thead><tbody>{rows}</tbody></table>'
    )


def _chart(chart_png: bytes | None) -> str:
    if not chart_png:
        return '<p id="wm-chart">No life chart in this report (written without figures).</p>'
    uri = "data:image/png;base64," + base64.b64encode(chart_png).decode("ascii")
    return (
        f'<figure id="wm-chart"><img src="{uri}" alt="Wheel life chart: the risk windows of every order family '
        'at each speed level against diameter, with the wheelsets coloured by action (life_chart.png)">'
        "<figcaption>Windows of the families n, 2n and 3n at each level (lanes), high risk red, medium amber; "
        "new diameter on the left, the worn-out limit dashed; wheelsets coloured by action.</figcaption></figure>"
    )


def _pareto_section(result: FleetPlan, pareto_png: bytes | None) -> str:
    """Issue 25: the trade of polygon exposure against diameter (pareto.png), where the policy is optimal."""
    if not pareto_png:
        return ""
    uri = "data:image/png;base64," + base64.b64encode(pareto_png).decode("ascii")
    return (
        '<section id="pareto"><h2>Polygon against wheel life</h2>'
        f'<figure id="wm-pareto"><img src="{uri}" alt="Pareto front: km with a polygon above '
        f'{result.fleet.costs.polygon_exposure_um:g} um against mm of diameter spent, per level (pareto.png)">'
        "<figcaption>For each level, the life-optimal turning targets as the price of polygon exposure rises "
        "(labels: EUR per wheelset-km), with the routine, the rule and the optimum at the fleet's price marked: "
        "no policy lies below and left of the front.</figcaption></figure></section>"
    )


def _asset(name: str) -> str:
    return (resources.files("wheelmaint.report") / "assets" / name).read_text(encoding="utf-8")


def _palette_css() -> str:
    """Badge colours from the shared palette (the same as plan.xlsx)."""
    rules = [f".wm-risk-{r}{{background:#{c}}}" for r, c in RISK_COLOURS.items()]
    rules += [f".wm-action-{a.replace(' ', '-')}{{background:#{c}}}" for a, c in ACTION_COLOURS.items()]
    return "\n".join(rules)


def _head(title: str) -> str:
    return (
        '<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8">'
        f'<meta http-equiv="Content-Security-Policy" content="{_CSP}">'
        '<meta name="viewport" content="width=device-width, initial-scale=1"><link rel="icon" href="data:,">'
        f"<title>{_e(title)}</title><style>{_asset('plan.css')}\n{_palette_css()}</style></head>"
    )


_NAV = (
    '<nav class="wm-nav"><a href="#work">Work</a> <a href="#summary">Summary</a> <a href="#chart">Life chart</a> '
    '<a href="#actions">Actions</a> <a href="#windows">Windows</a> <a href="#trainsets">Trainsets</a> '
    '<a href="#value">Value</a> <a href="#wm-assumptions">Assumptions</a></nav>'
)
_PAGER = (
    '<div class="wm-pager" hidden><button type="button" id="wm-prev">previous</button> '
    '<span id="wm-page"></span> <button type="button" id="wm-next">next</button> '
    '<label>rows per page <select id="wm-size"><option>25</option><option selected>50</option>'
    "<option>100</option><option>250</option></select></label></div>"
)
_NOSCRIPT = (
    "<noscript><p>Sorting, filtering, search and the wheelset detail need JavaScript; every number is in "
    "plan.csv and plan.xlsx.</p></noscript>"
)


def _tables(result: FleetPlan) -> str:
    """The windows, trainsets and value sections."""
    return (
        '<section id="windows"><h2>Windows</h2>'
        + _simple_table("wm-windows", "The risk windows of every level (windows.csv)", result.windows, _WINDOW_COLUMNS)
        + '</section><section id="trainsets"><h2>Trainsets</h2>'
        + _trainsets_section(result)
        + '</section><section id="value"><h2>Value</h2>'
        + _simple_table(
            "wm-value",
            "Remaining life: the plan's policy against a window-blind routine (value.csv)",
            result.value,
            _VALUE_COLUMNS,
        )
        + _saving(result)
        + "</section>"
    )


def _saving(result: FleetPlan) -> str:
    """Issue 25: what the plan's policy saves against the routine, in EUR (planning/value.py)."""
    from ..planning.value import saving_sentence

    sentence = saving_sentence(result.value, result.fleet) if "cost_total_eur" in result.value else ""
    return f"<p>{_e(sentence)}</p>" if sentence else ""


def _trainsets_section(result: FleetPlan) -> str:
    """The trainsets table: every trainset up to :data:`STATIC_ROWS`, else the first STATIC_ROWS most
    urgent first with a note (a fleet without structure has a trainset per wheelset: 100,000 rows of
    HTML would be most of the page; trainsets.csv holds every one)."""
    table = result.trainsets
    total = len(table)
    caption = "The speed level of each trainset, and why (trainsets.csv)"
    if total <= STATIC_ROWS or not len(table.columns):
        return _simple_table("wm-trainsets", caption, table, _TRAINSET_COLUMNS)
    shown = trainsets_by_urgency(result).head(STATIC_ROWS)
    caption = f"The first {STATIC_ROWS:,} of {total:,} trainsets, most urgent first, and why (trainsets.csv)"
    note = (
        f'<p class="wm-note" id="wm-trainsets-more">{total - STATIC_ROWS:,} more trainsets in trainsets.csv and '
        "plan.xlsx; the action table above filters every wheelset by trainset.</p>"
    )
    return _simple_table("wm-trainsets", caption, shown, _TRAINSET_COLUMNS) + note


def plan_html(
    result: FleetPlan,
    *,
    chart_png: bytes | None = None,
    measurements: Mapping[str, MeasuredSpectrum] | None = None,
    pareto_png: bytes | None = None,
    block: tuple[dict, str] | None = None,
) -> str:
    """The text of plan.html for ``result`` (module docstring).

    ``chart_png``: the life chart (life_chart.png's bytes) to inline; ``measurements``: measured
    spectra by wheelset id (none yet: every detail says "no measurement"); ``pareto_png``: the Pareto
    figure (pareto.png's bytes, issue 25), shown in a section of its own; ``block``: the page's data
    and data block, :func:`~wheelmaint.report.page_data.page_block` of ``result`` and ``measurements``
    with ``head=STATIC_ROWS``, if already made (the report writer makes it in a worker process).
    """
    from .. import __version__

    # the first rows: the static table
    data, block_text = block if block is not None else page_block(result, measurements, head=STATIC_ROWS)
    total = len(result.plan)
    fleet = result.fleet
    title = f"Wheel plan: {fleet.path.name}"
    as_of = f" as of {fleet.start_date.isoformat()}" if fleet.start_date else ""
    notes = "".join(f'<p class="wm-note">{_e(n)}</p>' for n in result.notes)
    parts = [
        _head(title),
        f'<body><header><h1>{_e(title)}</h1><p class="wm-meta">{total:,} wheelsets{_e(as_of)}; wheelmaint '
        f"{_e(__version__)}. The same tables: plan.csv, visits.csv, turnings.csv, risk.csv, windows.csv, "
        "trainsets.csv, value.csv and "
        "plan.xlsx beside this file.</p></header>",
        _NAV,
        f"<main>{_work(result)}",
        f'<section id="summary"><h2>Summary</h2>{_counts(result, _assumptions(result))}{notes}</section>',
        f'<section id="chart"><h2>Life chart</h2>{_chart(chart_png)}</section>',
        f'<section id="actions"><h2>Actions</h2>{_NOSCRIPT}{_controls(data)}{_action_table(data, total)}{_PAGER}',
        '</section><section id="detail" hidden aria-live="polite"></section>',
        _tables(result),
        _pareto_section(result, pareto_png),
        '</main><div id="worklist"></div>',
        f'<script type="application/gzip+base64" id="wm-data">{block_text}</script>',
        f"<script>{_asset('plan.js')}</script></body></html>",
    ]
    return "\n".join(parts) + "\n"


def _controls(data: dict) -> str:
    """The filters and the search box (hidden until the script runs: they need it)."""
    risks = "".join(f'<option value="{_e(r)}">{_e(r)}</option>' for r in RISKS)
    actions = "".join(f'<option value="{_e(a)}">{_e(a)}</option>' for a in ACTIONS)
    dated = (
        '<label>due by <input type="date" id="wm-f-date"></label>'
        if data["dated"]
        else '<span class="wm-muted">(no dates: the fleet file has no start date)</span>'
    )
    return (
        '<form class="wm-controls" id="wm-controls" hidden role="search">'
        '<label>search <input type="search" id="wm-f-search" placeholder="id, car, reason..."></label> '
        '<label>trainset <select id="wm-f-trainset"><option value="">all</option></select></label> '
        '<label>car <select id="wm-f-car"><option value="">all</option></select></label> '
        f'<label>risk now <select id="wm-f-risk"><option value="">all</option>{risks}</select></label> '
        '<label>action <select id="wm-f-action"><option value="">all</option>'
        f'<option value="needs action">needs action (not keep)</option>{actions}</select></label> '
        f'{dated} <button type="reset" id="wm-reset">reset</button> '
        '<button type="button" id="wm-print">print work list</button>'
        '<p id="wm-status" aria-live="polite"></p></form>'
    )

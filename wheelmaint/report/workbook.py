"""plan.xlsx: the tables of a plan report as one workbook a planner opens in a spreadsheet.

One sheet per table (plan, visits, turnings, risk, windows, trainsets, value, assumptions), the same values as the
CSVs (:mod:`wheelmaint.io.xlsxwrite`), risk and action cells coloured like plan.html.
"""

from __future__ import annotations

import datetime as dt

from ..io.xlsxwrite import workbook_bytes
from ..planning.planner import FleetPlan
from .summary import ACTION_COLOURS, RISK_COLOURS, assumptions

__all__ = ["plan_workbook", "SHEETS"]

#: The sheets of plan.xlsx, in order (a table without columns, e.g. value when not computed, is left out).
SHEETS = ("plan", "visits", "turnings", "risk", "windows", "trainsets", "value", "assumptions")
_RISK_COLUMNS = ("current_risk", "risk_at_recommended", "risk")


def _risk_fill(value: str) -> str | None:
    return RISK_COLOURS.get(value)


def plan_workbook(result: FleetPlan) -> bytes:
    """The bytes of plan.xlsx for ``result``: the same plan gives the same bytes (the workbook is dated
    the plan's start date, or 1980-01-01 without one)."""
    tables = {
        "plan": result.plan,
        "visits": result.visits,
        "turnings": result.turnings,
        "risk": result.risk,
        "windows": result.windows,
        "trainsets": result.trainsets,
        "value": result.value,
        "assumptions": assumptions(result),
    }
    # an action cell's colour is its kind's: the plan's Action of the wheelset, not read from the text
    texts = result.plan["recommended_action"].astype(str).to_numpy(dtype=object).tolist()
    kinds = dict(zip(texts, result.actions.astype(str).to_numpy(dtype=object).tolist(), strict=True))

    def action_fill(value: str) -> str | None:
        return ACTION_COLOURS.get(kinds.get(value, ""))

    fills = {name: _risk_fill for name in _RISK_COLUMNS} | {"recommended_action": action_fill}
    start = result.fleet.start_date
    stamp = dt.datetime(start.year, start.month, start.day) if start else dt.datetime(1980, 1, 1)
    return workbook_bytes(
        {name: table for name, table in tables.items() if len(table.columns)},
        fills=fills,
        stamp=stamp,
        title=f"wheelmaint plan: {result.fleet.path.name}",
    )

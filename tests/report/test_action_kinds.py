"""The report colours and draws each wheelset by its Action (``FleetPlan.actions``), never by parsing
the action text plan.csv shows: with the kinds changed and the texts left alone, the page's badges,
the workbook's fills and the life chart's input follow the kinds."""

from __future__ import annotations

import dataclasses
import io
import re
from pathlib import Path

import pandas as pd
import pytest

from wheelmaint.fleet.loader import load_fleet
from wheelmaint.planning.actions import ACTIONS, Action
from wheelmaint.planning.planner import plan_fleet
from wheelmaint.report.page import STATIC_ROWS, page_data, plan_html
from wheelmaint.report.summary import ACTION_COLOURS
from wheelmaint.report.workbook import plan_workbook

ROOT = Path(__file__).resolve().parents[2]
EXAMPLE = ROOT / "configs" / "fleet-example.yaml"


@pytest.fixture(scope="module")
def result():
    return plan_fleet(load_fleet(EXAMPLE), value=False)


@pytest.fixture(scope="module")
def relabelled(result):
    """The same plan with every wheelset's kind set to replace, its texts untouched."""
    actions = pd.Series([Action.REPLACE] * len(result.actions), index=result.actions.index, dtype=object)
    assert (result.plan["recommended_action"] != Action.REPLACE).any()  # the texts say otherwise
    return dataclasses.replace(result, actions=actions)


def test_the_page_data_carries_each_rows_kind_in_urgency_order(result):
    data = page_data(result)
    rows = pd.DataFrame(data["rows"], columns=data["cols"])
    assert set(rows["kind"]) <= set(ACTIONS)
    # a deeper turning's text names its target; its kind does not
    deeper = rows["kind"] == Action.DEEPER
    assert (rows.loc[deeper, "action"].str.startswith(Action.DEEPER.value + " to ")).all()
    assert (rows.loc[~deeper, "action"] == rows.loc[~deeper, "kind"]).all()
    assert sorted(rows["kind"]) == sorted(result.actions.astype(str))


def test_the_pages_badges_follow_the_kind_not_the_text(relabelled):
    page = plan_html(relabelled)
    table = page[page.index('id="wm-actions"') :]
    table = table[: table.index("</table>")]
    badges = re.findall(r'class="wm-badge wm-action-([a-z-]+)"', table)
    assert badges == ["replace"] * min(STATIC_ROWS, len(relabelled.plan))


def test_the_workbooks_action_fills_follow_the_kind_not_the_text(relabelled):
    from openpyxl import load_workbook

    sheet = load_workbook(io.BytesIO(plan_workbook(relabelled)))["plan"]
    column = [c.value for c in sheet[1]].index("recommended_action") + 1
    colours = {sheet.cell(row, column).fill.fgColor.rgb[-6:] for row in range(2, sheet.max_row + 1)}
    assert colours == {ACTION_COLOURS["replace"]}


def test_the_life_chart_refuses_action_text_and_draws_kinds(result, tmp_path):
    from wheelmaint.plots import plot_life_chart

    fleet = pd.DataFrame(
        {
            "speed_kmh": result.plan["recommended_speed_kmh"].fillna(result.plan["current_speed_kmh"]),
            "diameter_mm": result.plan["diameter_mm"],
            "action": result.actions.to_numpy(),
        }
    )
    args = (result.windows, tmp_path / "chart.png", result.fleet.new_diameter_mm, result.fleet.limit_diameter_mm)
    with pytest.raises(ValueError, match="not an action kind"):  # a text with a target diameter is not a kind
        plot_life_chart(*args, fleet=fleet.assign(action=Action.DEEPER.text(900.0)))
    plot_life_chart(*args, fleet=fleet)
    assert (tmp_path / "chart.png").stat().st_size > 0

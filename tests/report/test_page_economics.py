"""The page's issue-25 additions: the Pareto section (only with a figure) and the saving sentence."""

from __future__ import annotations

import base64
import html
from types import SimpleNamespace

import pandas as pd

from wheelmaint.fleet.costs import Costs
from wheelmaint.planning.value import saving_sentence
from wheelmaint.report.page import _pareto_section, _saving


def test_the_pareto_section_shows_the_figure_only_when_there_is_one():
    result = SimpleNamespace(fleet=SimpleNamespace(costs=Costs(polygon_exposure_um=12.0)))
    assert _pareto_section(result, None) == ""
    png = b"\x89PNG\r\n\x1a\nfake"
    section = _pareto_section(result, png)
    assert section.startswith('<section id="pareto">') and section.endswith("</section>")
    assert base64.b64encode(png).decode("ascii") in section
    assert "above 12 um" in section


def _value(plan_rate: float, routine_rate: float) -> pd.DataFrame:
    return pd.DataFrame(
        {
            "policy": ["plan", "routine"],
            "wheelsets": [10, 10],
            "km_run_per_wheelset": [2_000_000.0, 2_100_000.0],
            "cost_total_eur": [1.0, 1.0],
            "cost_per_1000_wheelset_km_eur": [plan_rate, routine_rate],
        }
    )


def test_the_saving_is_the_difference_of_the_costs_per_km_over_a_life_and_a_year():
    fleet = SimpleNamespace(policy="optimal", km_per_day=1000.0)
    text = saving_sentence(_value(4.0, 4.5), fleet)
    # 0.5 EUR per 1,000 km over 2,000,000 km = EUR 1,000 a life; 0.0005 x 1000 km x 365 x 10 = 1,825 a year
    assert "(optimal) saves EUR 1,000 per wheelset-life" in text
    assert "EUR 1,825 a year saved at 1,000 km a day" in text
    assert "costs EUR 1,000" in saving_sentence(_value(4.5, 4.0), fleet)
    result = SimpleNamespace(value=_value(4.0, 4.5), fleet=fleet)
    assert _saving(result) == f"<p>{html.escape(text, quote=True)}</p>"
    assert _saving(SimpleNamespace(value=pd.DataFrame(), fleet=fleet)) == ""

"""Figures a planner reads: the life chart and the risk map show what they claim, and nothing else.

The figure is captured before it is saved (``save_figure`` patched), so the tests read matplotlib's
artists: lines, patches, collections, legend texts and the colour bar.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from wheelmaint import plots


@pytest.fixture
def captured(monkeypatch):
    figures = []

    def keep(fig, path, dpi=130):
        figures.append(fig)

    monkeypatch.setattr(plots, "save_figure", keep)
    yield figures
    for fig in figures:
        plots.pyplot().close(fig)


def _windows() -> pd.DataFrame:
    return pd.DataFrame(
        {
            "speed_kmh": [300.0, 300.0, 300.0],
            "family": [1, 1, 2],
            "order": [20, 19, 39],
            "centre_diameter_mm": [905.0, 859.7, 882.4],
            "window_from_mm": [905.1, np.nan, 882.5],
            "window_to_mm": [906.9, np.nan, 882.9],
            "risk": ["high", "low", "medium"],
        }
    )


def _legend(fig) -> list[str]:
    return [t.get_text() for t in fig.axes[0].get_legend().get_texts()]


def test_life_chart_has_the_limit_line_points_above_windows_and_labels_for_flagged(captured, tmp_path):
    fleet = pd.DataFrame(
        {
            "speed_kmh": [300.0, 300.0],
            "diameter_mm": [906.0, 831.0],
            "action": ["unscheduled turning", "keep"],
            "wheelset_id": ["CR3-001-01-1", "CR3-001-01-2"],
            "flagged": [True, False],
        }
    )
    plots.plot_life_chart(_windows(), tmp_path / "life.png", 920.0, 830.0, fleet=fleet)
    ax = captured[0].axes[0]
    limit = [line for line in ax.get_lines() if np.allclose(line.get_xdata(), 830.0) and line.get_linestyle() == "--"]
    assert limit, "the worn-out limit is drawn"
    window_z = max(p.get_zorder() for p in ax.patches)
    dots_z = min(c.get_zorder() for c in ax.collections)
    assert dots_z > window_z, "wheelsets are drawn above the windows"
    assert "CR3-001-01-1" in [t.get_text() for t in ax.texts], "a flagged wheelset is labelled"
    assert "CR3-001-01-2" not in [t.get_text() for t in ax.texts]
    legend = _legend(captured[0])
    # only what occurs: both window risks, the two actions present, the limit; no 'reprofile', no 'replace'
    assert set(legend) == {
        "high-risk window",
        "medium-risk window",
        "wheelset: unscheduled turning",
        "wheelset: keep",
        "worn-out limit",
    }


def test_life_chart_without_wheelsets_lists_no_wheelset_kinds(captured, tmp_path):
    plots.plot_life_chart(_windows().iloc[:2], tmp_path / "life.png", 920.0, 830.0)
    assert set(_legend(captured[0])) == {"high-risk window", "worn-out limit"}


def test_risk_map_marks_no_vibration_and_not_computed_apart_from_zero_growth(captured, tmp_path):
    rows = []
    for speed, status in ((100.0, "no vibration"), (300.0, "measured"), (350.0, "not resolved")):
        for d in (900.0, 900.1, 900.2):
            growth = 0.0 if status == "measured" else np.nan
            rows.append({"speed_kmh": speed, "diameter_mm": d, "growth_efolds_per_mm": growth, "status": status})
    plots.plot_risk_map(pd.DataFrame(rows), tmp_path / "map.png")
    fig = captured[0]
    legend = _legend(fig)
    assert "no vibration (outside the Hopf band)" in legend
    assert "not computed (orders above the filter)" in legend
    hatched = [p for p in fig.axes[0].patches if p.get_hatch()]
    assert {"//", "xx"} <= {p.get_hatch() for p in hatched}, "the two kinds of missing growth have their own hatch"

    def covers(patch, speed: float) -> bool:
        box = patch.get_window_extent().transformed(fig.axes[0].transData.inverted())
        return box.y0 <= speed <= box.y1

    assert {p.get_hatch() for p in hatched if covers(p, 100.0)} == {"//"}
    assert {p.get_hatch() for p in hatched if covers(p, 350.0)} == {"xx"}
    assert not [p for p in hatched if covers(p, 300.0)], "zero growth is coloured, not hatched"
    colour_bar = [ax for ax in fig.axes if "e-folds per mm" in ax.get_ylabel()]
    assert colour_bar, "a colour bar in e-folds per mm"

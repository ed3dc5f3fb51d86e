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

    monkeypatch.setattr(plots.figure, "save_figure", keep)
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


def _density(ax):
    from matplotlib.patches import StepPatch

    return [p for p in ax.patches if isinstance(p, StepPatch)]


def test_life_chart_has_the_limit_line_wheelsets_above_windows_and_labels_for_flagged(captured, tmp_path):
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
    density = _density(ax)
    window_z = max(p.get_zorder() for p in ax.patches if p not in density)
    assert density and min(p.get_zorder() for p in density) > window_z, "wheelsets are drawn above the windows"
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


def test_life_chart_density_counts_every_wheelset_at_its_level(captured, tmp_path):
    """100,000 wheelsets are a density (wheelsets per bin, stacked by action), not 100,000 markers: the
    stacked bins of each level add up to the wheelsets drawn at that level, bin by bin (np.histogram)."""
    rng = np.random.default_rng(7)
    n = 100_000
    fleet = pd.DataFrame(
        {
            "speed_kmh": rng.choice([300.0, 250.0], n),
            "diameter_mm": np.round(rng.uniform(830.0, 920.0, n), 1),
            "action": rng.choice(["keep", "replace", "unscheduled turning"], n, p=[0.9, 0.05, 0.05]),
            "wheelset_id": [f"W{i:06d}" for i in range(n)],
            "flagged": np.zeros(n, dtype=bool),
        }
    )
    windows = pd.concat([_windows(), _windows().assign(speed_kmh=250.0)], ignore_index=True)
    plots.plot_life_chart(windows, tmp_path / "life.png", 920.0, 830.0, fleet=fleet)
    ax = captured[0].axes[0]
    density = _density(ax)
    assert len(density) <= 2 * 3, "one area per level and action, not one marker per wheelset"
    assert len(ax.collections) == 0
    edges = density[0].get_data().edges
    heights = {}
    for p in density:
        values, _, baseline = p.get_data()
        row = int(np.round(np.min(baseline) + 0.46))  # the band starts 0.46 below its level's row
        heights[row] = heights.get(row, 0) + (values - baseline)
    tallest = max(h.max() for h in heights.values())
    for row, level in enumerate([250.0, 300.0]):
        at = fleet[fleet["speed_kmh"] == level]["diameter_mm"].to_numpy()
        expected = np.histogram(np.clip(at, 827.0, 922.0 - 1e-9), edges)[0]
        scale = tallest / max(
            np.histogram(np.clip(fleet[fleet["speed_kmh"] == lv]["diameter_mm"], 827.0, 922.0 - 1e-9), edges)[0].max()
            for lv in (250.0, 300.0)
        )
        assert np.allclose(heights[row] / scale, expected, atol=1e-6), level


def test_life_chart_labels_each_flagged_trainset_without_overlap(captured, tmp_path):
    """Many flagged trainsets close together: every label drawn is clear of every other, at most
    max_labels, one per trainset, the most urgent (replace) first."""
    ids, trainsets, diameters, actions = [], [], [], []
    for t in range(40):
        for w in range(4):
            ids.append(f"CR3-{t:03d}-01-{w + 1}")
            trainsets.append(f"CR3-{t:03d}")
            diameters.append(880.0 + 0.2 * t)
            actions.append("replace" if t == 39 else "unscheduled turning")
    fleet = pd.DataFrame(
        {
            "speed_kmh": 300.0,
            "diameter_mm": diameters,
            "action": actions,
            "wheelset_id": ids,
            "trainset": trainsets,
            "flagged": True,
        }
    )
    plots.plot_life_chart(_windows(), tmp_path / "life.png", 920.0, 830.0, fleet=fleet, max_labels=12)
    fig = captured[0]
    ax = fig.axes[0]
    from matplotlib.text import Annotation

    labels = [t for t in ax.texts if isinstance(t, Annotation)]
    assert 1 < len(labels) <= 12
    assert labels[0].get_text() == "CR3-039 (4 flagged)", "the replace trainset is labelled first"
    assert len({t.get_text() for t in labels}) == len(labels)
    renderer = fig.canvas.get_renderer()
    boxes = [t.get_window_extent(renderer) for t in labels]
    for i, a in enumerate(boxes):
        for b in boxes[i + 1 :]:
            assert not a.overlaps(b)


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


def test_life_chart_order_labels_stay_inside_the_plot_and_do_not_overlap(captured, tmp_path):
    """Orders close together, some centred outside the diameter range, at two levels: every "n=" label
    drawn lies inside the axes, clear of the legend and of every other label."""
    orders = np.arange(14, 40)
    windows = pd.DataFrame(
        {
            "speed_kmh": np.repeat([300.0, 250.0], orders.size),
            "family": 1,
            "order": np.tile(orders, 2),
            "centre_diameter_mm": np.tile(np.linspace(800.0, 950.0, orders.size), 2),  # 6 mm apart, some outside
            "window_from_mm": np.nan,
            "window_to_mm": np.nan,
            "risk": "low",
        }
    )
    plots.plot_life_chart(windows, tmp_path / "life.png", 920.0, 830.0)
    fig = captured[0]
    ax = fig.axes[0]
    renderer = fig.canvas.get_renderer()
    labels = [t for t in ax.texts if t.get_text().startswith("n=")]
    assert len(labels) >= 4
    inside = ax.get_window_extent(renderer)
    boxes = [t.get_window_extent(renderer) for t in labels]
    legend = ax.get_legend().get_window_extent(renderer)
    for i, a in enumerate(boxes):
        assert inside.x0 <= a.x0 and a.x1 <= inside.x1 and inside.y0 <= a.y0 and a.y1 <= inside.y1
        assert not a.overlaps(legend)
        for b in boxes[i + 1 :]:
            assert not a.overlaps(b)

"""Figures of a plan: the wheel life chart, the risk map and the Pareto front of the turning policy."""

from __future__ import annotations

import warnings
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
import pandas as pd

from . import figure

if TYPE_CHECKING:
    from ..analysis.stability import HopfBand
    from ..planning.pareto import ParetoFront

__all__ = ["plot_life_chart", "plot_risk_map", "plot_pareto_front", "LIFE_CHART_BIN_MM"]


_ACTION_COLOURS = {
    "keep": "C0",
    "change speed level": "C1",
    "turn at next scheduled turning": "C2",
    "unscheduled turning": "C3",
    "replace": "k",
}
_FAMILY_LANE = {1: 0.2, 2: 0.0, 3: -0.2}


#: Bin width of the wheelset density on the life chart [mm of diameter].
LIFE_CHART_BIN_MM = 0.5
_DENSITY_BASE = -0.46  # the density band of a level row: from here ...
_DENSITY_HEIGHT = 0.17  # ... this high at the tallest bin (below the 3n lane at -0.2 +- 0.08)
_ORDER_LABEL = "wm-order-label"  # the gid of an order's label ("n=18") on the life chart
_LABEL_TIERS = (-0.27, -0.13, 0.07, 0.27)  # heights of the label rows within a level row


def plot_life_chart(
    table: pd.DataFrame,
    path: Path,
    new_mm: float,
    limit_mm: float,
    fleet: pd.DataFrame | None = None,
    max_labels: int = 12,
) -> None:
    """Wheel life chart: one row per speed level, a lane per order family, windows shaded by risk.

    Parameters
    ----------
    table
        The windows (windows.csv's columns speed_kmh, family, order, centre_diameter_mm,
        window_from_mm, window_to_mm, risk).
    path
        The PNG to write.
    new_mm, limit_mm
        New and worn-out diameters [mm].
    fleet
        Optional wheelsets: speed_kmh (the level each is drawn at: the plan's level for its
        trainset), diameter_mm and action (each wheelset's :class:`~wheelmaint.planning.actions.Action`,
        or its value: one of ``ACTIONS``, never the text ``plan.csv`` shows, which is not parsed
        back), and optionally wheelset_id, trainset and flagged. They are
        drawn as a density over diameter in each level's row (wheelsets per
        :data:`LIFE_CHART_BIN_MM` mm, stacked by action, the most urgent at the bottom), above the
        windows, so 100,000 wheelsets read as well as 100. Flagged wheelsets are labelled, one label
        per trainset (the wheelset id where a trainset is one wheelset), most urgent first, at most
        ``max_labels``; a label that would overlap another is left out.
    max_labels
        The most labels drawn.

    The legend lists only what the chart shows.
    """
    plt = figure.pyplot()
    levels = sorted(table["speed_kmh"].unique())
    if fleet is not None and len(fleet):
        levels = sorted(set(levels) | set(fleet["speed_kmh"].unique()))
    fig, ax = plt.subplots(figsize=(12, 1.8 + 1.5 * len(levels)))
    shown: dict[str, object] = {}
    lo_mm, hi_mm = limit_mm - 3, new_mm + 2
    _draw_windows(ax, table, levels, (lo_mm, hi_mm), limit_mm, shown)
    if fleet is not None and len(fleet):
        _draw_density(ax, fleet, levels, (lo_mm, hi_mm), shown)
        _label_flagged(ax, fleet, levels, max_labels)
    shown["worn-out limit"] = ax.axvline(limit_mm, color="k", lw=1.2, ls="--", zorder=3)
    ax.axvline(new_mm, color="0.4", lw=0.8, ls=":", zorder=3)
    ax.legend(list(shown.values()), list(shown.keys()), loc="upper right", fontsize=7, ncol=3)
    ax.set_yticks(range(len(levels)))
    ax.set_yticklabels([f"{lv:g} km/h" for lv in levels])
    ax.set_ylim(-0.7, len(levels) - 0.1)
    ax.set_xlim(lo_mm, hi_mm)
    ax.invert_xaxis()
    ax.set_xlabel("wheel diameter [mm] (new on the left, worn towards the right; dashed: worn-out limit)")
    ax.set_title("Wheel life chart: integer orders n (grey), windows of the families n, 2n, 3n (lanes)")
    _drop_overlapping_labels(fig, ax)
    figure.save_figure(fig, path)


def _draw_windows(ax, table: pd.DataFrame, levels: list, span_mm: tuple[float, float], limit_mm: float, shown) -> None:
    """The life chart's windows: per level row, the integer orders n (grey, labelled) and each family's
    windows in its lane, shaded by risk; ``span_mm`` the chart's diameter range [mm]."""
    from ..wear.curves import family_name

    plt = figure.pyplot()
    risk_colour = {"high": "C3", "medium": "C1"}
    lo_mm, hi_mm = span_mm
    for row, level in enumerate(levels):
        rows = table[table["speed_kmh"] == level]
        for w in rows.itertuples(index=False):
            family = int(w.family)
            lane = row + _FAMILY_LANE.get(family, 0.0)
            if family == 1:
                ax.plot([w.centre_diameter_mm] * 2, [row - 0.4, row + 0.4], color="0.6", lw=0.7, zorder=1)
                if lo_mm + 1.0 < w.centre_diameter_mm < hi_mm - 1.0:  # a label outside the plot is not drawn
                    label = ax.text(
                        w.centre_diameter_mm, row + 0.42, f"n={int(w.order)}", ha="center", fontsize=7, clip_on=True
                    )
                    label.set_gid(_ORDER_LABEL)
            if np.isfinite(w.window_from_mm):
                risk = str(getattr(w, "risk", "medium"))
                width = max(w.window_to_mm - w.window_from_mm, 0.15)
                patch = plt.Rectangle(
                    (w.window_from_mm, lane - 0.08),
                    width,
                    0.16,
                    color=risk_colour.get(risk, "C1"),
                    alpha=0.55,
                    zorder=2,
                    lw=0,
                )
                ax.add_patch(patch)
                shown.setdefault(f"{risk}-risk window", patch)
        for family, offset in _FAMILY_LANE.items():
            ax.text(limit_mm - 1.5, row + offset, family_name(family), fontsize=6, va="center", color="0.4")


def _draw_density(ax, fleet: pd.DataFrame, levels: list, span_mm: tuple[float, float], shown) -> None:
    """The wheelsets as a density over diameter in each level's row: wheelsets per
    :data:`LIFE_CHART_BIN_MM` mm, stacked by action (the most urgent at the bottom)."""
    from ..planning.actions import ACTIONS

    lo_mm, hi_mm = span_mm
    edges = np.arange(lo_mm, hi_mm + LIFE_CHART_BIN_MM, LIFE_CHART_BIN_MM)
    kinds = _action_kinds(fleet)
    speeds = fleet["speed_kmh"].to_numpy(dtype=float)
    diameters = np.clip(fleet["diameter_mm"].to_numpy(dtype=float), lo_mm, hi_mm - 1e-9)
    counts: dict[int, dict[str, np.ndarray]] = {}
    for row, level in enumerate(levels):
        at = speeds == level
        counts[row] = {k: np.histogram(diameters[at & (kinds == k)], edges)[0] for k in ACTIONS}
    tallest = int(max((np.sum(list(c.values()), axis=0).max() for c in counts.values()), default=0))
    scale = _DENSITY_HEIGHT / tallest if tallest else 0.0
    for row, by_kind in counts.items():
        base = np.full(len(edges) - 1, row + _DENSITY_BASE)
        for key in ACTIONS:  # most urgent at the bottom
            n = by_kind[key]
            if not n.any():
                continue
            top = base + n * scale
            area = ax.stairs(top, edges, baseline=base, fill=True, color=_ACTION_COLOURS.get(key, "C0"), zorder=4)
            area.set_alpha(0.85)
            shown.setdefault(f"wheelset: {key}", area)
            base = top
    ax.text(
        hi_mm,
        -0.62,
        f"wheelsets per {LIFE_CHART_BIN_MM:g} mm of diameter (tallest bin: {tallest:,}), at the plan's level",
        fontsize=6,
        color="0.3",
    )


def _action_kinds(fleet: pd.DataFrame) -> np.ndarray:
    """Each wheelset's action kind (its ``action`` column, an :class:`~wheelmaint.planning.actions.Action`
    or its value; "keep" without the column), as plain strings; any other value is refused."""
    from ..planning.actions import ACTIONS

    if "action" not in fleet:
        return np.full(len(fleet), "keep", dtype=object)
    kinds = np.array([str(a) for a in fleet["action"].to_numpy()], dtype=object)
    unknown = sorted(set(kinds) - set(ACTIONS))
    if unknown:
        raise ValueError(f"fleet['action'] holds {unknown[0]!r}, not an action kind (one of {', '.join(ACTIONS)})")
    return kinds


def _label_flagged(ax, fleet: pd.DataFrame, levels: list, max_labels: int) -> None:
    """Label the flagged wheelsets, one label per trainset (its id, and how many are flagged), most
    urgent first, in the first label row where it does not overlap a label already placed."""
    from ..planning.actions import ACTIONS

    if "flagged" not in fleet or "wheelset_id" not in fleet:
        return
    flagged = fleet[fleet["flagged"].to_numpy(dtype=bool)]
    if not len(flagged):
        return
    rank = {a: i for i, a in enumerate(ACTIONS)}
    kind = pd.Series(_action_kinds(flagged), flagged.index)
    group = flagged["trainset"] if "trainset" in flagged else flagged["wheelset_id"]
    frame = pd.DataFrame(
        {
            "group": group.astype(str).to_numpy(),
            "id": flagged["wheelset_id"].astype(str).to_numpy(),
            "rank": kind.map(rank).fillna(len(ACTIONS)).to_numpy(),
            "d": flagged["diameter_mm"].to_numpy(dtype=float),
            "level": flagged["speed_kmh"].to_numpy(dtype=float),
        }
    )
    groups = frame.groupby("group", sort=False).agg(
        rank=("rank", "min"), d=("d", "median"), level=("level", "first"), n=("id", "size"), id=("id", "first")
    )
    groups = groups.sort_values(["rank", "d"]).head(max_labels)
    row_of = {lv: i for i, lv in enumerate(levels)}
    span = abs(np.diff(ax.get_xlim())[0]) or 1.0
    placed: dict[tuple[int, int], list[tuple[float, float]]] = {}
    mm_per_char = span / 190.0  # 6 pt text on a 12 in wide chart: a first guess, checked when drawn
    for name, g in groups.iterrows():
        text = g["id"] if g["n"] == 1 else f"{name} ({g['n']} flagged)"
        half = 0.5 * len(text) * mm_per_char + 0.3
        row = row_of[g["level"]]
        for tier, height in enumerate(_LABEL_TIERS):
            taken = placed.setdefault((row, tier), [])
            if all(g["d"] + half < a or g["d"] - half > b for a, b in taken):
                taken.append((g["d"] - half, g["d"] + half))
                ax.annotate(
                    text,
                    (g["d"], row + _DENSITY_BASE),
                    xytext=(g["d"], row + height),
                    textcoords="data",
                    fontsize=6,
                    ha="center",
                    va="center",
                    zorder=5,
                    bbox={"boxstyle": "round,pad=0.15", "fc": "white", "ec": "0.6", "lw": 0.4, "alpha": 0.85},
                    arrowprops={"arrowstyle": "-", "color": "0.4", "lw": 0.5},
                )
                break


def _drop_overlapping_labels(fig, ax) -> None:
    """Remove any label that would not be read: an order's label ("n=18") or a flagged trainset's
    annotation whose drawn box leaves the plot, or overlaps the legend or a label kept before it (the
    orders' labels first, then the annotations, most urgent first; the width guess of
    :func:`_label_flagged` may be off for a font or a long id)."""
    from matplotlib.text import Annotation

    orders = [t for t in ax.texts if t.get_gid() == _ORDER_LABEL]
    labels = orders + [t for t in ax.texts if isinstance(t, Annotation)]
    if not labels:
        return
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message="Tight layout not applied", category=UserWarning)
        fig.tight_layout()  # as save_figure lays it out: the boxes are measured where they will be drawn
    renderer = fig.canvas.get_renderer()
    inside = ax.get_window_extent(renderer)
    legend = ax.get_legend()
    kept: list = [legend.get_window_extent(renderer)] if legend is not None else []
    for label in labels:
        box = label.get_window_extent(renderer)
        within = inside.x0 <= box.x0 and box.x1 <= inside.x1 and inside.y0 <= box.y0 and box.y1 <= inside.y1
        if not within or any(box.overlaps(other) for other in kept):
            label.remove()
        else:
            kept.append(box)


def plot_risk_map(
    table: pd.DataFrame,
    path: Path,
    band: HopfBand | None = None,
    order_lines: Sequence[tuple[int, np.ndarray, np.ndarray]] | None = None,
    clip_efolds_per_mm: float = 10.0,
) -> None:
    """Heat map of growth over speed x diameter, with integer-order lines and the Hopf band.

    Growth is the fastest-growing family's, in e-folds per mm (colour bar). Points with no
    vibration (outside the Hopf band) are grey with a hatch, points not computed (every order
    above the profile filter) are white with a cross hatch, so neither reads as zero growth.
    ``order_lines`` is a list of (order, speeds_kmh, diameters_mm) for the lines n = m.
    """
    from matplotlib.patches import Patch

    plt = figure.pyplot()
    speeds = np.sort(table["speed_kmh"].unique())
    diameters = np.sort(table["diameter_mm"].unique())
    grid = table.pivot(index="speed_kmh", columns="diameter_mm", values="growth_efolds_per_mm").loc[speeds, diameters]
    status = table.pivot(index="speed_kmh", columns="diameter_mm", values="status").loc[speeds, diameters]
    fig, ax = plt.subplots(figsize=(11, 4.8))
    # each speed is one model curve: draw it as a strip at that speed, not smeared over the gap
    half = min(4.0, 0.3 * _step(speeds))
    edges = np.concatenate(([diameters[0]], 0.5 * (diameters[1:] + diameters[:-1]), [diameters[-1]]))
    mesh = None
    legend = {}
    for speed, values, marks in zip(speeds, grid.to_numpy(), status.to_numpy(), strict=True):
        mesh = ax.pcolormesh(
            edges,
            [speed - half, speed + half],
            values[np.newaxis, :],
            cmap="RdYlBu_r",
            vmin=-clip_efolds_per_mm,
            vmax=clip_efolds_per_mm,
            shading="flat",
        )
        for mark, colour, hatch, label in (
            ("no vibration", "0.75", "//", "no vibration (outside the Hopf band)"),
            ("not resolved", "white", "xx", "not computed (orders above the filter)"),
        ):
            sel = marks == mark
            if sel.any():
                lo, hi = edges[:-1][sel].min(), edges[1:][sel].max()
                ax.add_patch(
                    plt.Rectangle(
                        (lo, speed - half), hi - lo, 2 * half, facecolor=colour, hatch=hatch, edgecolor="0.45", lw=0
                    )
                )
                legend[label] = Patch(facecolor=colour, hatch=hatch, edgecolor="0.45")
    if mesh is not None:
        fig.colorbar(mesh, ax=ax, extend="both", label="growth of the fastest family [e-folds per mm of radial wear]")
    for order, line_speeds, line_diameters in order_lines or []:
        ax.plot(line_diameters, line_speeds, "k:", lw=0.9)
        inside = (line_diameters >= diameters.min()) & (line_diameters <= diameters.max())
        if inside.any():
            k = int(np.nonzero(inside)[0][-1])
            ax.text(line_diameters[k], line_speeds[k], f" n={order}", fontsize=7, va="top")
    if band is not None:
        for edge in (band.lower_kmh, band.upper_kmh):
            if speeds.min() <= edge <= speeds.max():
                ax.axhline(edge, color="k", lw=1.2, ls="--")
    if legend:
        ax.legend(list(legend.values()), list(legend.keys()), fontsize=7, loc="lower left")
    ax.set_xlim(diameters.min(), diameters.max())
    ax.set_ylim(speeds.min() - 0.5 * _step(speeds), speeds.max() + 0.5 * _step(speeds))
    ax.set_xlabel("wheel diameter [mm]")
    ax.set_ylabel("running speed [km/h]")
    ax.set_title("Polygon growth risk map (dotted: integer orders n = m; dashed: Hopf band edges)")
    figure.save_figure(fig, path)


def _step(values: np.ndarray) -> float:
    return float(np.min(np.diff(values))) if values.size > 1 else 10.0


def plot_pareto_front(fronts: Sequence[ParetoFront], path: Path) -> None:
    """Polygon exposure against diameter spent, per level: the life optimum's front over a sweep of the
    polygon price (``planning/pareto.py``), with the routine, the rule and the optimum at the fleet's
    price marked."""
    plt = figure.pyplot()
    fig, ax = plt.subplots(figsize=(7.5, 4.8))
    colours = ("C0", "C1", "C2", "C3", "C4")
    markers = {"routine": "s", "rule": "^", "optimum": "*"}
    for front, colour in zip(fronts, colours * (1 + len(fronts) // len(colours)), strict=False):
        label = f"{front.level_kmh:g} km/h"
        ax.plot(front.diameter_mm_per_10k_km, front.exposure_km_per_10k_km, "-o", color=colour, ms=3,
                label=f"{label}: optimum as the polygon price rises")  # fmt: skip
        for price, x, y in list(zip(front.prices_eur_per_km, front.diameter_mm_per_10k_km,
                                    front.exposure_km_per_10k_km, strict=True))[1::2]:  # fmt: skip
            ax.annotate(f"{price:g}", (x, y), textcoords="offset points", xytext=(4, 4), fontsize=7, color=colour)
        for name, (x, y) in front.marks.items():
            priced = f" (EUR {front.price_eur_per_km:g}/km)" if name == "optimum" else ""
            fill = colour if name == "optimum" else "none"
            ax.plot([x], [y], markers[name], color=colour, mfc=fill, ms=9, label=f"{label}: {name}{priced}")
    ax.set_xlabel("diameter spent [mm per 10,000 km]")
    ax.set_ylabel("km with a polygon above the exposure amplitude per 10,000 km")
    ax.set_title(
        "What polygon exposure costs in wheel diameter (labels: polygon price, EUR per wheelset-km)", fontsize=9
    )
    ax.legend(fontsize=7)
    figure.save_figure(fig, path)

"""Figures for people: critical curves, bifurcation diagrams, spectra (matplotlib, Agg)."""

from __future__ import annotations

import warnings
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import pandas as pd

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from .analysis.stability import HopfBand
    from .calibration.fitting import FrequencyFit
    from .fleet.speed import SpeedProfile
    from .wear.curves import GrowthCurve
    from .wear.evolution import WearResult

__all__ = [
    "plot_stability",
    "plot_bifurcation",
    "plot_spectrum",
    "plot_wear_run",
    "plot_growth_curves",
    "plot_life_chart",
    "plot_risk_map",
    "plot_likelihood_profile",
    "plot_pareto_front",
]


def pyplot() -> Any:
    """matplotlib.pyplot on the non-interactive Agg backend (imported on first use)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def save_figure(fig: Figure, path: Path, dpi: int = 130) -> None:
    """Save a figure reproducibly (no creation time in the metadata) and free it, also on failure.

    Tight layout is best effort: on a crowded figure (a life of a fraction of a mm full of labels)
    matplotlib gives up with a warning, and the figure is saved with its default margins.
    """
    try:
        with warnings.catch_warnings():
            warnings.filterwarnings("ignore", message="Tight layout not applied", category=UserWarning)
            fig.tight_layout()
        fig.savefig(path, dpi=dpi, metadata={"Software": "wheelmaint", "Creation Time": None})
    finally:
        fig.clf()
        pyplot().close(fig)


def plot_stability(growth: pd.DataFrame, curves: dict[str, pd.DataFrame], path: Path, title: str = "") -> None:
    """Growth rate against speed, and band edges against P0 (Fig. 3a) and xi (Fig. 3b)."""
    plt = pyplot()
    fig, axes = plt.subplots(1, 3, figsize=(14, 4.2))
    ax = axes[0]
    ax.plot(growth["speed_kmh"], growth["growth_rate_per_s"], color="C0")
    ax.axhline(0.0, color="k", lw=0.8)
    unstable = growth["growth_rate_per_s"] > 0
    ax.fill_between(
        growth["speed_kmh"],
        0,
        growth["growth_rate_per_s"],
        where=unstable,
        color="C3",
        alpha=0.25,
        label="unstable: self-excited vibration",
    )
    ax.set_xlabel("running speed [km/h]")
    ax.set_ylabel("growth rate of the lateral mode [1/s]")
    ax.set_title("Linear stability of steady sliding")
    ax.legend(loc="lower center")
    for ax, key, xcol, xlabel, label in (
        (axes[1], "p0", "wheel_load_kN", "wheel load P0 [kN]", "Fig. 3a: P0-beta"),
        (axes[2], "xi", "damping_ratio", "damping ratio xi [-]", "Fig. 3b: xi-beta"),
    ):
        table = curves[key]
        ax.plot(table[xcol], table["lower_beta"], "o-", label="lower edge beta1")
        ax.plot(table[xcol], table["upper_beta"], "s-", label="upper edge beta2")
        ax.fill_between(table[xcol], table["lower_beta"], table["upper_beta"], color="C3", alpha=0.15, label="unstable")
        ax.set_xlabel(xlabel)
        ax.set_ylabel("speed ratio beta = v/(250 vs) [-]")
        ax.set_title(label)
        ax.legend()
    if title:
        fig.suptitle(title)
    save_figure(fig, path)


def plot_bifurcation(
    table: pd.DataFrame,
    path: Path,
    band: tuple[float, float] | None = None,
    *,
    x: str = "speed_kmh",
    xlabel: str = "running speed [km/h]",
    title: str = "Bifurcation diagram: lateral limit cycle against running speed",
) -> None:
    """Limit-cycle amplitude and dominant frequency against speed (Figure 4a); ``band`` in the unit of ``x``."""
    plt = pyplot()
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(8, 6.5), sharex=True)
    ax1.plot(table[x], table["amplitude_um"], "o-", ms=3)
    ax1.set_ylabel("lateral amplitude [um]")
    ax1.set_title(title)
    excited = table["self_excited"].astype(bool)
    frequency = table.loc[excited, "dominant_frequency_hz"]
    ax2.plot(table.loc[excited, x], frequency, "o", ms=3, label="dominant lateral frequency f2")
    ax2.set_ylabel("f2 of the limit cycle [Hz]")
    ax2.ticklabel_format(axis="y", useOffset=False)
    ax2.set_xlabel(xlabel)
    if band is not None:
        for ax in (ax1, ax2):
            ax.axvspan(band[0], band[1], color="C3", alpha=0.1, label="linear Hopf band")
        ax1.legend(fontsize=8)
    ax2.legend(fontsize=8)
    save_figure(fig, path)


def plot_spectrum(
    freqs: np.ndarray, amplitude: np.ndarray, path: Path, *, f1: float, f2: float, title: str = ""
) -> None:
    """Amplitude spectrum of the lateral response with f1, 3 f1 and f2 marked (Figure 4b)."""
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(8, 4))
    keep = (freqs > 0) & (freqs < 2.5 * max(f2, 3 * f1))
    ax.semilogy(freqs[keep], np.maximum(amplitude[keep] * 1e6, 1e-9))
    for f, label in ((f1, "f1"), (3 * f1, "3 f1"), (f2, "f2")):
        ax.axvline(f, color="C3", ls="--", lw=0.8)
        ax.text(f, ax.get_ylim()[1], f" {label} = {f:.1f} Hz", rotation=90, va="top", fontsize=8)
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel("lateral displacement amplitude [um]")
    ax.set_title(title or "Spectrum of the lateral response")
    save_figure(fig, path)


def plot_wear_run(result: WearResult, path_prefix: Path, orders_to_follow: Sequence[int] = ()) -> list[Path]:
    """Polar profile, order spectrum (um and dB re 1 um) and growth of the leading orders."""
    plt = pyplot()
    paths = []
    theta = np.linspace(0, 2 * np.pi, result.profile.size, endpoint=False)
    fig = plt.figure(figsize=(6, 6))
    ax = fig.add_subplot(projection="polar")
    for i, profile in enumerate(result.stage_profiles):
        scale = max(np.ptp(profile), 1e-12)
        ax.plot(
            np.append(theta, theta[0]),
            np.append(1.0 + 0.3 * profile / scale, 1.0 + 0.3 * profile[0] / scale),
            label=f"after stage {i + 1} ({result.stages[i].speed_kmh:.1f} km/h): "
            f"{np.ptp(profile) * 1e6:.2f} um peak-to-peak",
        )
    ax.set_yticklabels([])
    ax.set_title("Out-of-roundness (radius, exaggerated)")
    ax.legend(loc="lower center", bbox_to_anchor=(0.5, -0.25), fontsize=8)
    paths.append(path_prefix.with_name(path_prefix.name + "profile_polar.png"))
    save_figure(fig, paths[-1])

    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(9, 6), sharex=True)
    orders = np.arange(1, result.order_amplitudes_m().size + 1)
    width = 0.8 / max(1, len(result.stage_profiles))
    for i, profile in enumerate(result.stage_profiles):
        amp = result.order_amplitudes_m(profile) * 1e6
        ax1.bar(orders + i * width, amp, width=width, label=f"stage {i + 1}")
        floor_db = -60.0
        ax2.bar(orders + i * width, 20 * np.log10(np.maximum(amp, 1e-3)) - floor_db, width=width, bottom=floor_db)
    ax1.set_ylabel("amplitude [um]")
    ax1.legend()
    ax2.set_ylabel("amplitude [dB re 1 um]")
    ax2.set_xlabel("polygon order")
    ax1.set_title("Order spectrum of the wheel profile")
    paths.append(path_prefix.with_name(path_prefix.name + "order_spectrum.png"))
    save_figure(fig, paths[-1])

    fig, ax = plt.subplots(figsize=(9, 4.5))
    km = np.arange(result.revolutions + 1) * result.settings.acceleration * np.pi * result.vehicle.diameter / 1e3
    for m in orders_to_follow:
        ax.semilogy(km, np.maximum(result.amplitudes_m[:, m] * 1e6, 1e-6), label=f"order {m}")
    ax.set_xlabel("service distance represented [km]")
    ax.set_ylabel("amplitude [um]")
    ax.set_title("Growth of polygon orders")
    ax.legend()
    paths.append(path_prefix.with_name(path_prefix.name + "growth.png"))
    save_figure(fig, paths[-1])
    return paths


def plot_growth_curves(curves: Sequence[GrowthCurve], path: Path, profile: SpeedProfile | None = None) -> None:
    """Growth against each family's detuning k n - m, per speed level (the window physics).

    One panel per order family; model points, their interpolation, and (dashed) the growth
    averaged over the speed profile at the order the curve was measured at.
    """
    from .wear.curves import DELTA_GRID, family_name

    plt = pyplot()
    families = sorted({c.family for c in curves})
    fig, axes = plt.subplots(len(families), 1, figsize=(9, 2.9 * len(families) + 0.4), squeeze=False, sharex=True)
    delta = np.linspace(-0.4, 0.4, 4001)
    speeds = sorted({c.speed_kmh for c in curves}, reverse=True)
    for ax, family in zip(axes[:, 0], families, strict=True):
        drawn = False
        for curve in (c for c in curves if c.family == family):
            if not curve.grows:
                continue
            colour = f"C{speeds.index(curve.speed_kmh)}"
            marker, style = ("o", "-") if curve.coincident else ("s", "-.")
            where = "" if family == 1 else ("; n near an integer" if curve.coincident else "; between integers of n")
            ax.plot(
                curve.detunings,
                curve.efolds_per_mm,
                marker,
                ms=3,
                color=colour,
                label=f"{curve.speed_kmh:g} km/h: model points (order {curve.order}{where})",
            )
            ax.plot(delta, curve.growth(delta), style, color=colour, lw=0.8)
            if profile is not None and profile.kind != "constant":
                averaged = curve.averaged(*profile.detuning_shifts(curve.order, curve.speed_kmh))
                ax.plot(
                    DELTA_GRID,
                    averaged,
                    "--",
                    color=colour,
                    lw=1.0,
                    label=f"{curve.speed_kmh:g} km/h averaged over {profile.label}",
                )
            drawn = True
        ax.axhline(0, color="k", lw=0.8)
        ax.set_ylabel("growth [e-folds/mm]")
        name = f"order {family_name(family)}"
        ax.set_title(
            f"Family {family} ({name}): growth against detuning {family if family > 1 else ''}n - m", fontsize=10
        )
        if drawn:
            ax.legend(fontsize=7, loc="upper right")
        else:
            ax.text(
                0.5,
                0.5,
                "no vibration or above the profile filter at these speeds",
                transform=ax.transAxes,
                ha="center",
                va="center",
                color="0.4",
            )
    axes[-1, 0].set_xlim(-0.4, 0.4)
    axes[-1, 0].set_xlabel("detuning k n - m from the family's integer order [-]")
    fig.suptitle("Polygon growth against detuning (wear feedback included)")
    save_figure(fig, path)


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
    from .planning.actions import ACTIONS
    from .wear.curves import family_name

    plt = pyplot()
    levels = sorted(table["speed_kmh"].unique())
    if fleet is not None and len(fleet):
        levels = sorted(set(levels) | set(fleet["speed_kmh"].unique()))
    fig, ax = plt.subplots(figsize=(12, 1.8 + 1.5 * len(levels)))
    shown: dict[str, object] = {}
    risk_colour = {"high": "C3", "medium": "C1"}
    lo_mm, hi_mm = limit_mm - 3, new_mm + 2
    edges = np.arange(lo_mm, hi_mm + LIFE_CHART_BIN_MM, LIFE_CHART_BIN_MM)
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
    if fleet is not None and len(fleet):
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
    save_figure(fig, path)


def _action_kinds(fleet: pd.DataFrame) -> np.ndarray:
    """Each wheelset's action kind (its ``action`` column, an :class:`~wheelmaint.planning.actions.Action`
    or its value; "keep" without the column), as plain strings; any other value is refused."""
    from .planning.actions import ACTIONS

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
    from .planning.actions import ACTIONS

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

    plt = pyplot()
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
    save_figure(fig, path)


def _step(values: np.ndarray) -> float:
    return float(np.min(np.diff(values))) if values.size > 1 else 10.0


def plot_likelihood_profile(fit: FrequencyFit, path: Path, *, depth: float = 30.0) -> None:
    """The profile of ln L over f2 (relative to its best) with the fit, its 90 % interval and the model's f2.

    ``fit`` is a :class:`~wheelmaint.calibration.fitting.FrequencyFit`. Left: the whole scan, with the other
    wear law's profile where the fit compared them (relative to the same best); right: the neighbourhood
    of the fit, ``depth`` below the best.
    """
    from .calibration.fitting import CHI2_HALF, CONFIDENCE

    plt = pyplot()
    table = fit.profile
    f = table["fixed_frequency_hz"].to_numpy()
    main = f"ln_likelihood_{fit.wear_law}"
    top = float(table[main].max())
    laws = [c for c in table.columns if c.startswith("ln_likelihood_") and c != "ln_likelihood_ratio_to_best"]
    lowest = min(float(table[c].min()) for c in laws) - top
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.2))
    half = max(1.0, 4.0 * fit.sd_hz + 0.5 * (fit.high_hz - fit.low_hz))
    views = [
        ((f[0], f[-1]), (1.05 * lowest, 0.05 * abs(lowest) + 1.0)),
        ((fit.value_hz - half, fit.value_hz + half), (-depth, 2.0)),
    ]
    for ax, (xlim, ylim) in zip(axes, views, strict=True):
        for column in laws:
            style = {"color": "C0", "lw": 1.4} if column == main else {"color": "C1", "lw": 1.0, "ls": "--"}
            ax.plot(f, table[column] - top, label=f"wear law '{column.removeprefix('ln_likelihood_')}'", **style)
        ax.axhline(-CHI2_HALF, color="0.5", lw=0.8, ls=":", label=f"{100 * CONFIDENCE:g} % interval level")
        ax.axvspan(fit.low_hz, fit.high_hz, color="C0", alpha=0.2)
        ax.axvline(fit.value_hz, color="C0", lw=0.8)
        ax.axvline(
            fit.model_frequency_hz, color="k", lw=0.8, ls="--", label=f"model f2 {fit.model_frequency_hz:.1f} Hz"
        )
        ax.set_xlim(*xlim)
        ax.set_ylim(*ylim)
        ax.set_xlabel("fixed frequency f2 [Hz]")
        ax.set_ylabel("ln likelihood - ln likelihood at the fit [-]")
    axes[0].set_title(f"Profile over the scan (wear law '{fit.wear_law}')")
    axes[1].set_title(
        f"f2 = {fit.value_hz:.2f} Hz, {100 * CONFIDENCE:g} % interval {fit.low_hz:.2f}-{fit.high_hz:.2f} Hz"
    )
    axes[0].legend(loc="lower right", fontsize=8)
    save_figure(fig, path)


def plot_pareto_front(fronts, path: Path) -> None:
    """Polygon exposure against diameter spent, per level: the life optimum's front over a sweep of the
    polygon price (``planning/pareto.py``), with the routine, the rule and the optimum at the fleet's
    price marked."""
    plt = pyplot()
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
            price = f" (EUR {front.price_eur_per_km:g}/km)" if name == "optimum" else ""
            fill = colour if name == "optimum" else "none"
            ax.plot([x], [y], markers[name], color=colour, mfc=fill, ms=9, label=f"{label}: {name}{price}")
    ax.set_xlabel("diameter spent [mm per 10,000 km]")
    ax.set_ylabel("km with a polygon above the exposure amplitude per 10,000 km")
    ax.set_title(
        "What polygon exposure costs in wheel diameter (labels: polygon price, EUR per wheelset-km)", fontsize=9
    )
    ax.legend(fontsize=7)
    save_figure(fig, path)

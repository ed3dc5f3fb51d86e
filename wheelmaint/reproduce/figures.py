"""The figures of a reproduction run (matplotlib, Agg). Each function draws one PNG from computed data;
:data:`FIGURE_FILES` lists every PNG of the report with the function that draws it from the measurements (a name
with ``{law}`` is drawn once per wear law)."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
import pandas as pd

from ..plots import plot_bifurcation, pyplot, save_figure

if TYPE_CHECKING:
    from ..analysis.stability import HopfBand
    from ..wear.evolution import WearResult
    from .jobs import SpectrumRun, StageOutcome, Trajectory


__all__ = [
    "plot_critical_p0",
    "plot_critical_xi",
    "plot_phase_portraits",
    "plot_bifurcation_beta",
    "plot_spectra",
    "plot_order_spectra",
    "plot_parameter_response",
    "plot_two_stage",
    "FIGURE_FILES",
]


def _pyplot():
    return pyplot()


def _save(fig, path: Path) -> None:
    save_figure(fig, path, dpi=110)


def plot_critical_p0(table: pd.DataFrame, path: Path) -> None:
    """Figure 3a: the band edges beta1, beta2 against the wheel load (each on its own axis)."""
    plt = _pyplot()
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.8))
    for ax, column, label in ((axes[0], "lower_beta", "lower edge beta1"), (axes[1], "upper_beta", "upper edge beta2")):
        ax.plot(table["wheel_load_kN"], table[column], "o-")
        ax.set_xlabel("wheel load P0 [kN]")
        ax.set_ylabel(f"{label} [-]")
        ax.ticklabel_format(axis="y", useOffset=False)
        ax.set_title(f"Fig. 3a: {label} against P0")
    _save(fig, path)


def plot_critical_xi(by_cy: pd.DataFrame, by_ky: pd.DataFrame, path: Path) -> None:
    """Figure 3b: band edges against the damping ratio, varied through cy and through ky."""
    plt = _pyplot()
    fig, axes = plt.subplots(1, 2, figsize=(11, 4), sharey=True)
    for ax, table, how in ((axes[0], by_cy, "through cy (ky fixed)"), (axes[1], by_ky, "through ky (cy fixed)")):
        ax.plot(table["damping_ratio"], table["lower_beta"], "o-", label="beta3 (lower edge)")
        ax.plot(table["damping_ratio"], table["upper_beta"], "s-", label="beta4 (upper edge)")
        ax.fill_between(
            table["damping_ratio"], table["lower_beta"], table["upper_beta"], color="C3", alpha=0.15, label="unstable"
        )
        ax.set_xlabel("damping ratio xi = cy / (2 sqrt(my ky)) [-]")
        ax.set_title(f"Fig. 3b: xi varied {how}")
        ax.legend(fontsize=8)
    axes[0].set_ylabel("speed ratio beta [-]")
    _save(fig, path)


def plot_phase_portraits(trajectories: Sequence[Trajectory], path: Path, frequency_hz: float) -> None:
    """Figure 3c: lateral phase portraits (yw - yw_eq, yw_dot) from a kick, last two cycles bold."""
    plt = _pyplot()
    fig, axes = plt.subplots(1, len(trajectories), figsize=(3.3 * len(trajectories), 3.4))
    for ax, traj in zip(np.atleast_1d(axes), trajectories, strict=True):
        ax.plot(traj.y * 1e6, traj.y_dot * 1e3, lw=0.3, color="0.6")
        tail = max(4, int(round(2.0 / frequency_hz / (traj.t[1] - traj.t[0]))))
        ax.plot(traj.y[-tail:] * 1e6, traj.y_dot[-tail:] * 1e3, lw=1.5, color="C3")
        ax.set_title(f"beta = {traj.speed_ms / 50.0:.2f}", fontsize=9)
        ax.set_xlabel("yw - yw_eq [um]")
    np.atleast_1d(axes)[0].set_ylabel("yw_dot [mm/s]")
    fig.suptitle(
        "Fig. 3c: lateral phase portraits at P0 = 80 kN (grey: from the kick; red: last two cycles)", fontsize=10
    )
    _save(fig, path)


def plot_bifurcation_beta(table: pd.DataFrame, band: HopfBand, path: Path) -> None:
    """Figure 4a: limit-cycle amplitude and f2 against beta, with the linear band."""
    plot_bifurcation(
        table,
        path,
        band=(band.lower_beta, band.upper_beta) if band is not None else None,
        x="beta",
        xlabel="speed ratio beta = v / 50 m/s [-]",
        title="Fig. 4a: bifurcation diagram over 0.5 <= beta <= 2.5 (P0 = 80 kN)",
    )


def plot_spectra(runs: Sequence[SpectrumRun], path: Path) -> None:
    """Figure 4b: spectra of the lateral response at several beta, f1, 3 f1, f2 marked."""
    plt = _pyplot()
    fig, axes = plt.subplots(len(runs), 1, figsize=(9, 1.9 * len(runs) + 0.6), sharex=True)
    for ax, run in zip(np.atleast_1d(axes), runs, strict=True):
        ax.semilogy(run.freqs_hz, np.maximum(run.amplitude_m * 1e6, 1e-9), lw=0.7)
        for f, label in ((run.f1_hz, "f1"), (3 * run.f1_hz, "3f1"), (run.f2_hz, "f2")):
            ax.axvline(f, color="C3", ls="--", lw=0.7)
            ax.text(f, 1.0, f" {label}", color="C3", fontsize=7, transform=ax.get_xaxis_transform(), va="top")
        ax.set_ylabel("um")
        ax.set_title(f"beta = {run.speed_ms / 50.0:.2f}: f1 = {run.f1_hz:.1f} Hz, f2 = {run.f2_hz:.1f} Hz", fontsize=9)
    np.atleast_1d(axes)[-1].set_xlabel("frequency [Hz]")
    _save(fig, path)


def plot_order_spectra(
    outcomes: Sequence[StageOutcome], labels: Sequence[str], path: Path, title: str, columns: int = 4
) -> None:
    """Order spectra of the profile at the end of wear stages (log scale), n, 2n and 3n marked."""
    plt = _pyplot()
    rows = int(np.ceil(len(outcomes) / columns))
    fig, axes = plt.subplots(
        rows,
        min(columns, len(outcomes)),
        figsize=(3.6 * min(columns, len(outcomes)), 2.7 * rows),
        squeeze=False,
        sharey=True,
    )
    orders = np.arange(1, len(outcomes[0].end_um))
    # the grid may have spare axes
    for ax, outcome, label in zip(axes.flat, outcomes, labels, strict=False):
        ax.semilogy(orders, np.maximum(outcome.end_um[1:], 1e-5), ".-", lw=0.6, ms=2.5)
        ax.semilogy(orders, np.maximum(outcome.start_um[1:], 1e-5), lw=0.5, color="0.6")
        for k, style in ((1, "--"), (2, ":"), (3, "-.")):
            if k * outcome.n <= orders[-1]:
                ax.axvline(k * outcome.n, color="C3", ls=style, lw=0.8)
        ax.set_title(label, fontsize=8)
        ax.set_ylim(1e-5, 20)
        ax.set_xlabel("order")
    for ax in axes[:, 0]:
        ax.set_ylabel("amplitude [um]")
    for ax in axes.flat[len(outcomes) :]:
        ax.set_visible(False)
    fig.suptitle(title + "  (grey: start of stage; red dashed: n = f2/f1; dotted: 2n; dash-dot: 3n)", fontsize=9)
    _save(fig, path)


def plot_parameter_response(
    table: pd.DataFrame, xcol: str, xlabel: str, path: Path, title: str, logx: bool = False, marks: Sequence[float] = ()
) -> None:
    """Figures 5-8 (a, b): limit-cycle amplitude, f2 and the f1 / 3 f1 / f2 lines against a parameter."""
    plt = _pyplot()
    fig, axes = plt.subplots(1, 3, figsize=(14, 3.8))
    x = table[xcol]
    axes[0].plot(x, table["amplitude_um"], "o-")
    axes[0].set_ylabel("limit-cycle amplitude [um]")
    axes[1].plot(x, table["dominant_frequency_hz"], "o-")
    axes[1].set_ylabel("dominant lateral frequency [Hz]")
    axes[1].ticklabel_format(axis="y", useOffset=False)
    for column, label in (("amplitude_f1_um", "f1"), ("amplitude_3f1_um", "3 f1"), ("amplitude_f2_um", "f2")):
        axes[2].semilogy(x, np.maximum(table[column], 1e-9), "o-", label=label)
    axes[2].set_ylabel("line amplitude [um]")
    axes[2].legend(fontsize=8)
    for ax in axes:
        ax.set_xlabel(xlabel)
        if logx:
            ax.set_xscale("log")
        for m in marks:
            ax.axvline(m, color="0.5", ls=":", lw=0.8)
    fig.suptitle(title, fontsize=10)
    _save(fig, path)


def plot_two_stage(
    paths: Sequence[tuple[str, WearResult, Sequence[StageOutcome], Sequence[int]]], path: Path, title: str
) -> None:
    """Figure 10: per two-stage path, the order spectra after each stage and the history of chosen orders.

    ``paths``: list of (label, WearResult, [StageOutcome, StageOutcome], orders to follow).
    """
    plt = _pyplot()
    fig, axes = plt.subplots(len(paths), 2, figsize=(12, 3.1 * len(paths)), squeeze=False)
    for row, (label, result, outcomes, follow) in enumerate(paths):
        ax = axes[row, 0]
        orders = np.arange(1, len(outcomes[0].end_um))
        ax.semilogy(orders, np.maximum(outcomes[0].end_um[1:], 1e-5), ".-", lw=0.6, ms=2.5, label="after stage 1")
        ax.semilogy(orders, np.maximum(outcomes[1].end_um[1:], 1e-5), ".-", lw=0.6, ms=2.5, label="after stage 2")
        ax.set_ylim(1e-5, 20)
        ax.set_xlabel("order")
        ax.set_ylabel("amplitude [um]")
        ax.set_title(label, fontsize=9)
        ax.legend(fontsize=7)
        ax = axes[row, 1]
        revolutions = np.arange(result.revolutions + 1)
        for m in follow:
            if m < result.spectra.shape[1]:
                ax.semilogy(revolutions, np.maximum(result.amplitudes_m[:, m] * 1e6, 1e-5), label=f"order {m}")
        ax.axvline(result.stages[0].revolutions, color="0.5", ls=":")
        ax.set_xlabel("revolution")
        ax.set_ylabel("amplitude [um]")
        ax.legend(fontsize=7)
    fig.suptitle(title, fontsize=10)
    _save(fig, path)


# --- the figures of the report, drawn from the measurements ------------------------------------


def _wear_title(title: str, law: str) -> str:
    return f"{title} (wear law '{law}')"


def _fig4c(m, law: str, path: Path) -> None:
    outcomes = m.wear[law].against_speed
    labels = [
        f"beta {b:g} ({o.speed_kmh:.0f} km/h), n = {o.n:.2f}" for b, o in zip(m.plan.wear_betas, outcomes, strict=True)
    ]
    title = _wear_title("Fig. 4c", law) + f": order spectra after {m.plan.revolutions} revolutions"
    plot_order_spectra(outcomes, labels, path, title, columns=3)


def _parameter_figures(fig: str, title: str, key: str) -> dict:
    from .measure import STUDIED

    s = STUDIED[key]

    def limit_cycle(m, law: str, path: Path) -> None:
        plot_parameter_response(
            m.sweeps[key],
            s.column,
            f"{s.label} [{s.unit}]",
            path,
            f"{title}: limit cycle at beta = {m.plan.parameter_beta} against {s.label}",
            logx=s.logx,
            marks=[m.calibrated[key]],
        )

    def wear(m, law: str, path: Path) -> None:
        items = m.wear[law].parameters[key]
        labels = [f"{s.key} = {v:g} {s.unit}, n = {o.n:.2f}" for v, o in items]
        heading = _wear_title(title, law) + f": wear at beta = {m.plan.parameter_beta} against {s.label}"
        plot_order_spectra([o for _, o in items], labels, path, heading, columns=4)

    return {f"{fig}_{key}_frequency.png": limit_cycle, f"{fig}_{key}_wear_{{law}}.png": wear}


def _fig9_paper(m, law: str, path: Path) -> None:
    outcomes = m.wear[law].paper_speeds
    labels = [f"{o.speed_kmh:.1f} km/h, n = {o.n:.2f}" for o in outcomes]
    title = _wear_title("Fig. 9 at the paper's speeds", law) + f", {m.plan.revolutions} revolutions"
    plot_order_spectra(outcomes, labels, path, title)


def _fig9_model(m, law: str, path: Path) -> None:
    outcomes = m.wear[law].model_speeds
    labels = [f"n = {n:g}: {o.speed_kmh:.2f} km/h" for n, o in zip(m.plan.model_orders, outcomes, strict=True)]
    title = (
        _wear_title("Fig. 9 at the model's integer speeds and the paper's non-integer n", law)
        + f", {m.plan.revolutions} revolutions"
    )
    plot_order_spectra(outcomes, labels, path, title, columns=3)


def _fig10(paths: str, title: str):
    """Figure 10 for the "paper" paths (the paper's speeds) or the "model" paths (the model's own speeds)."""

    def draw(m, law: str, path: Path) -> None:
        from .tables import integer_second_order

        first, target = int(m.plan.stage_first_order), integer_second_order(m)
        k = len(m.paper_paths)
        plots = []
        for label, record, outcomes in m.wear[law].two_stage[:k] if paths == "paper" else m.wear[law].two_stage[k:]:
            follow = {first, 2 * first, target, outcomes[0].leading_order(), outcomes[1].leading_order([first])}
            plots.append((label, record, outcomes, sorted(follow)))
        plot_two_stage(plots, path, _wear_title(title, law))

    return draw


#: Every PNG of the report: file name -> function(measurements, law, path); "{law}" in a name: once per law.
FIGURE_FILES = {
    "fig3a_critical_p0.png": lambda m, law, path: plot_critical_p0(m.critical["p0"], path),
    "fig3b_critical_xi.png": lambda m, law, path: plot_critical_xi(m.critical["xi"], m.critical_via_ky, path),
    "fig3c_phase_portraits.png": lambda m, law, path: plot_phase_portraits(
        m.trajectories, path, m.band.frequency_at_peak_hz
    ),
    "fig4a_bifurcation.png": lambda m, law, path: plot_bifurcation_beta(m.bifurcation, m.band, path),
    "fig4b_frequency_components.png": lambda m, law, path: plot_spectra(m.spectra, path),
    "fig4c_wear_{law}.png": _fig4c,
    **_parameter_figures("fig5", "Fig. 5", "cy"),
    **_parameter_figures("fig6", "Fig. 6", "ky"),
    **_parameter_figures("fig7", "Fig. 7", "k1"),
    **_parameter_figures("fig7", "Fig. 7", "c1"),
    **_parameter_figures("fig8", "Fig. 8", "kr"),
    **_parameter_figures("fig8", "Fig. 8", "cr"),
    "fig9_paper_speeds_{law}.png": _fig9_paper,
    "fig9_model_speeds_{law}.png": _fig9_model,
    "fig10_paper_speeds_{law}.png": _fig10("paper", "Fig. 10 at the paper's speeds"),
    "fig10_model_speeds_{law}.png": _fig10("model", "Fig. 10 at the model's own speeds (n integer / paper's other n)"),
}

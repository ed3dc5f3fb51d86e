"""Figures for people: critical curves, bifurcation diagrams, spectra (matplotlib, Agg)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

__all__ = ["plot_stability", "plot_bifurcation", "plot_spectrum"]


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _save(fig, path: Path) -> None:
    fig.tight_layout()
    fig.savefig(path, dpi=130, metadata={"Software": "wheelmaint", "Creation Time": None})
    fig.clf()
    _pyplot().close(fig)


def plot_stability(growth: pd.DataFrame, curves: dict[str, pd.DataFrame], path: Path, title: str = "") -> None:
    """Growth rate against speed, and band edges against P0 (Fig. 3a) and xi (Fig. 3b)."""
    plt = _pyplot()
    fig, axes = plt.subplots(1, 3, figsize=(14, 4.2))
    ax = axes[0]
    ax.plot(growth["speed_kmh"], growth["growth_rate_per_s"], color="C0")
    ax.axhline(0.0, color="k", lw=0.8)
    unstable = growth["growth_rate_per_s"] > 0
    ax.fill_between(growth["speed_kmh"], 0, growth["growth_rate_per_s"], where=unstable, color="C3", alpha=0.25,
                    label="unstable: self-excited vibration")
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
        ax.fill_between(table[xcol], table["lower_beta"], table["upper_beta"], color="C3", alpha=0.15,
                        label="unstable")
        ax.set_xlabel(xlabel)
        ax.set_ylabel("speed ratio beta = v/(250 vs) [-]")
        ax.set_title(label)
        ax.legend()
    if title:
        fig.suptitle(title)
    _save(fig, path)


def plot_bifurcation(table: pd.DataFrame, path: Path, band: tuple[float, float] | None = None) -> None:
    """Limit-cycle amplitude and dominant frequency against speed (Figure 4a)."""
    plt = _pyplot()
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(8, 6.5), sharex=True)
    ax1.plot(table["speed_kmh"], table["amplitude_um"], "o-", ms=3)
    ax1.set_ylabel("lateral amplitude [um]")
    ax1.set_title("Bifurcation diagram: lateral limit cycle against running speed")
    excited = table["self_excited"].astype(bool)
    ax2.plot(table.loc[excited, "speed_kmh"], table.loc[excited, "dominant_frequency_hz"], "o", ms=3,
             label="dominant lateral frequency f2")
    ax2.set_ylabel("frequency [Hz]")
    ax2.set_xlabel("running speed [km/h]")
    for ax in (ax1, ax2):
        if band is not None:
            ax.axvspan(band[0], band[1], color="C3", alpha=0.1, label="linear Hopf band")
    ax2.legend()
    _save(fig, path)


def plot_spectrum(freqs: np.ndarray, amplitude: np.ndarray, path: Path, *, f1: float, f2: float,
                  title: str = "") -> None:
    """Amplitude spectrum of the lateral response with f1, 3 f1 and f2 marked (Figure 4b)."""
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(8, 4))
    keep = (freqs > 0) & (freqs < 2.5 * max(f2, 3 * f1))
    ax.semilogy(freqs[keep], np.maximum(amplitude[keep] * 1e6, 1e-9))
    for f, label in ((f1, "f1"), (3 * f1, "3 f1"), (f2, "f2")):
        ax.axvline(f, color="C3", ls="--", lw=0.8)
        ax.text(f, ax.get_ylim()[1], f" {label} = {f:.1f} Hz", rotation=90, va="top", fontsize=8)
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel("lateral displacement amplitude [um]")
    ax.set_title(title or "Spectrum of the lateral response")
    _save(fig, path)

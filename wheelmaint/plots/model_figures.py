"""Figures of the model: stability and the Hopf band, bifurcation, spectra, wear runs, growth curves, and the
f2 fit's likelihood profile."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
import pandas as pd

from . import figure

if TYPE_CHECKING:
    from ..calibration.fitting import FrequencyFit
    from ..fleet.speed import SpeedProfile
    from ..wear.curves import GrowthCurve
    from ..wear.evolution import WearResult

__all__ = [
    "plot_stability",
    "plot_bifurcation",
    "plot_spectrum",
    "plot_wear_run",
    "plot_growth_curves",
    "plot_likelihood_profile",
]


def plot_stability(growth: pd.DataFrame, curves: dict[str, pd.DataFrame], path: Path, title: str = "") -> None:
    """Growth rate against speed, and band edges against P0 (Fig. 3a) and xi (Fig. 3b)."""
    plt = figure.pyplot()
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
    figure.save_figure(fig, path)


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
    plt = figure.pyplot()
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
    figure.save_figure(fig, path)


def plot_spectrum(
    freqs: np.ndarray, amplitude: np.ndarray, path: Path, *, f1: float, f2: float, title: str = ""
) -> None:
    """Amplitude spectrum of the lateral response with f1, 3 f1 and f2 marked (Figure 4b)."""
    plt = figure.pyplot()
    fig, ax = plt.subplots(figsize=(8, 4))
    keep = (freqs > 0) & (freqs < 2.5 * max(f2, 3 * f1))
    ax.semilogy(freqs[keep], np.maximum(amplitude[keep] * 1e6, 1e-9))
    for f, label in ((f1, "f1"), (3 * f1, "3 f1"), (f2, "f2")):
        ax.axvline(f, color="C3", ls="--", lw=0.8)
        ax.text(f, ax.get_ylim()[1], f" {label} = {f:.1f} Hz", rotation=90, va="top", fontsize=8)
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel("lateral displacement amplitude [um]")
    ax.set_title(title or "Spectrum of the lateral response")
    figure.save_figure(fig, path)


def plot_wear_run(result: WearResult, path_prefix: Path, orders_to_follow: Sequence[int] = ()) -> list[Path]:
    """Polar profile, order spectrum (um and dB re 1 um) and growth of the leading orders."""
    plt = figure.pyplot()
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
    figure.save_figure(fig, paths[-1])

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
    figure.save_figure(fig, paths[-1])

    fig, ax = plt.subplots(figsize=(9, 4.5))
    km = np.arange(result.revolutions + 1) * result.settings.acceleration * np.pi * result.vehicle.diameter / 1e3
    for m in orders_to_follow:
        ax.semilogy(km, np.maximum(result.amplitudes_m[:, m] * 1e6, 1e-6), label=f"order {m}")
    ax.set_xlabel("service distance represented [km]")
    ax.set_ylabel("amplitude [um]")
    ax.set_title("Growth of polygon orders")
    ax.legend()
    paths.append(path_prefix.with_name(path_prefix.name + "growth.png"))
    figure.save_figure(fig, paths[-1])
    return paths


def plot_growth_curves(curves: Sequence[GrowthCurve], path: Path, profile: SpeedProfile | None = None) -> None:
    """Growth against each family's detuning k n - m, per speed level (the window physics).

    One panel per order family; model points, their interpolation, and (dashed) the growth
    averaged over the speed profile at the order the curve was measured at.
    """
    from ..wear.curves import DELTA_GRID, family_name

    plt = figure.pyplot()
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
    figure.save_figure(fig, path)


def plot_likelihood_profile(fit: FrequencyFit, path: Path, *, depth: float = 30.0) -> None:
    """The profile of ln L over f2 (relative to its best) with the fit, its 90 % interval and the model's f2.

    ``fit`` is a :class:`~wheelmaint.calibration.fitting.FrequencyFit`. Left: the whole scan, with the other
    wear law's profile where the fit compared them (relative to the same best); right: the neighbourhood
    of the fit, ``depth`` below the best.
    """
    from ..calibration.fitting import CHI2_HALF, CONFIDENCE

    plt = figure.pyplot()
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
    figure.save_figure(fig, path)

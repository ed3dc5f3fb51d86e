"""Figures for people: critical curves, bifurcation diagrams, spectra (matplotlib, Agg).

:mod:`.figure` (the backend and a reproducible save), :mod:`.model_figures` (the model's figures),
:mod:`.plan_figures` (a plan's life chart, risk map and Pareto front). Every name is importable from here.
"""

from __future__ import annotations

from .figure import pyplot, save_figure
from .model_figures import (
    plot_bifurcation,
    plot_growth_curves,
    plot_likelihood_profile,
    plot_spectrum,
    plot_stability,
    plot_wear_run,
)
from .plan_figures import LIFE_CHART_BIN_MM, plot_life_chart, plot_pareto_front, plot_risk_map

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
    "pyplot",
    "save_figure",
    "LIFE_CHART_BIN_MM",
]

"""Figures for people: critical curves, bifurcation diagrams, spectra (matplotlib, Agg).

:mod:`.figure` (the backend and a reproducible save), :mod:`.model_figures` (the model's figures),
:mod:`.plan_figures` (a plan's life chart, risk map and Pareto front). Every name is importable from here:
each module's ``__all__`` is the one list of what it exports, and this package's ``__all__`` is theirs joined.
"""

from __future__ import annotations

from . import figure, model_figures, plan_figures
from .figure import *  # noqa: F403 (the re-export is each module's __all__)
from .model_figures import *  # noqa: F403
from .plan_figures import *  # noqa: F403

__all__: list[str] = []
__all__ += figure.__all__
__all__ += model_figures.__all__
__all__ += plan_figures.__all__

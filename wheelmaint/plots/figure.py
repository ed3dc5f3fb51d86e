"""The figures' matplotlib: the Agg backend, imported on first use, and a reproducible save."""

from __future__ import annotations

import warnings
from pathlib import Path
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = ["pyplot", "save_figure"]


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

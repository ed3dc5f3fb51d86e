"""The register of findings functions and the helpers that several kinds of claim share.

:func:`finding` registers a function in :data:`FINDINGS` under its name (the ``compute`` field of
claims.yaml); :mod:`.findings` imports every module that registers one.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Sequence

import numpy as np
from numpy.typing import ArrayLike

from .claims import Finding
from .jobs import StageOutcome

__all__ = ["FINDINGS", "finding", "spread", "supercritical_fit", "accumulation_text"]

FINDINGS: dict[str, Callable[..., Finding]] = {}


def finding(func: Callable[..., Finding]) -> Callable[..., Finding]:
    """Register a findings function under its name (the ``compute`` field of claims.yaml)."""
    FINDINGS[func.__name__] = func
    return func


# --- helpers ------------------------------------------------------------------------------------


def spread(values: Iterable[float]) -> float:
    """Relative spread (max - min) / |mean| of a sequence. [-]"""
    values = [float(v) for v in values]
    mean = sum(values) / len(values)
    return (max(values) - min(values)) / abs(mean) if mean else float("inf")


def supercritical_fit(offsets: ArrayLike, amplitudes_m: ArrayLike) -> tuple[float, float]:
    """Fit amplitude^2 = s d + c over distances d into the unstable side; returns (s, d0 = -c/s).

    A supercritical Hopf point has amplitude^2 linear in the distance, vanishing at the edge (d0 ~ 0);
    a subcritical one jumps to a finite amplitude there (d0 well below 0)."""
    slope, intercept = np.polyfit(np.asarray(offsets, float), np.asarray(amplitudes_m, float) ** 2, 1)
    return float(slope), float(-intercept / slope) if slope else math.nan


def accumulation_text(o: StageOutcome, exclude: Sequence[int] = ()) -> str:
    """The orders that grew coherently in a stage, or the largest non-coherent growth."""
    grown = o.grown_orders(exclude)
    if grown:
        more = f" (+{len(grown) - 3} more)" if len(grown) > 3 else ""
        return "grown: " + "; ".join(o.describe(k) for k in grown[:3]) + more
    return f"no order grew coherently (largest growth {o.describe(o.leading_order(exclude))})"

"""The profile likelihood of f2: the scan's grid, the estimate, its interval and the aliases.

A profile is ln L over a grid of candidate f2 (every other parameter maximised or integrated out). The
estimate is its maximum; the 90 % interval is where 2 (ln L_max - ln L) <= 2.706 (chi-squared, one degree
of freedom) around it; a separate f2 (more than :data:`ALIAS_SEPARATION_HZ` away) within a likelihood
ratio of :data:`DECISIVE_LIKELIHOOD_RATIO` of the best is an alias (:func:`_summarise`, private: the fit
and its tests use it through :mod:`~wheelmaint.calibration.fitting`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.special import ndtri

__all__ = [
    "ALIAS_SEPARATION_HZ",
    "CHI2_HALF",
    "CONFIDENCE",
    "DECISIVE_LIKELIHOOD_RATIO",
    "FrequencyScan",
]

#: Confidence of the interval, and its half-width in normal standard deviations.
CONFIDENCE = 0.90
_Z = float(ndtri(0.5 + CONFIDENCE / 2.0))  # 1.645
CHI2_HALF = 0.5 * _Z**2  # 1.353: ln L drop at the interval's edges (chi-squared, 1 dof, 90 %)
#: A likelihood ratio at least this large is decisive (aliasing, wear-law comparison).
DECISIVE_LIKELIHOOD_RATIO = 100.0
#: Runs of near-best f2 closer than this are one mode, not an alias [Hz].
ALIAS_SEPARATION_HZ = 1.0


@dataclass(frozen=True)
class FrequencyScan:
    """The grid of candidate f2: the model's f2 +- ``fraction``, in steps of ``step_hz`` [Hz]."""

    fraction: float = 0.05
    step_hz: float = 0.05

    def grid(self, model_hz: float) -> np.ndarray:
        lo = math.ceil(model_hz * (1.0 - self.fraction) / self.step_hz)
        hi = math.floor(model_hz * (1.0 + self.fraction) / self.step_hz)
        return np.round(np.arange(lo, hi + 1) * self.step_hz, 9)


def _peaks(grid: np.ndarray, ll: np.ndarray, count: int) -> list[float]:
    """The ``count`` highest local maxima of a profile, at least :data:`ALIAS_SEPARATION_HZ` apart [Hz]."""
    chosen: list[float] = []
    for i in np.argsort(-ll):
        f = float(grid[i])
        if all(abs(f - c) >= ALIAS_SEPARATION_HZ for c in chosen):
            chosen.append(f)
        if len(chosen) == count:
            break
    return chosen


def _runs(mask: np.ndarray) -> list[tuple[int, int]]:
    """[start, stop) of each run of True."""
    edges = np.flatnonzero(np.diff(np.concatenate(([0], mask.astype(np.int8), [0]))))
    return list(zip(edges[::2].tolist(), edges[1::2].tolist(), strict=True))


def _crossing(f: np.ndarray, ll: np.ndarray, inside: int, outside: int, level: float) -> float:
    """f where ln L crosses ``level`` between grid points ``inside`` (above) and ``outside`` (below)."""
    a, b = ll[inside], ll[outside]
    t = 0.0 if a == b else (a - level) / (a - b)
    return float(f[inside] + t * (f[outside] - f[inside]))


def _summarise(f: np.ndarray, ll: np.ndarray) -> tuple[int, float, float, dict | None]:
    """(index of the best f2, interval low and high [Hz], the alias or None)."""
    best = int(np.argmax(ll))
    top = ll[best]
    near = _runs(ll >= top - math.log(DECISIVE_LIKELIHOOD_RATIO))
    modes: list[list[tuple[int, int]]] = []
    for run in near:  # runs closer than ALIAS_SEPARATION_HZ are one mode
        if modes and f[run[0]] - f[modes[-1][-1][1] - 1] < ALIAS_SEPARATION_HZ:
            modes[-1].append(run)
        else:
            modes.append([run])
    main = next(m for m in modes if any(a <= best < b for a, b in m))
    start, stop = main[0][0], main[-1][1]
    inside = np.flatnonzero(ll[start:stop] >= top - CHI2_HALF) + start
    i_lo, i_hi = int(inside.min()), int(inside.max())
    low = float(f[i_lo]) if i_lo == 0 else _crossing(f, ll, i_lo, i_lo - 1, top - CHI2_HALF)
    high = float(f[i_hi]) if i_hi == f.size - 1 else _crossing(f, ll, i_hi, i_hi + 1, top - CHI2_HALF)
    alias = None
    others = [m for m in modes if m is not main]
    if others:
        index = np.concatenate([np.arange(a, b) for m in others for a, b in m])
        second = int(index[np.argmax(ll[index])])
        alias = {
            "fixed_frequency_hz": round(float(f[second]), 3),
            "likelihood_ratio": round(float(math.exp(top - ll[second])), 2),
            "ln_likelihood_ratio": round(float(top - ll[second]), 3),
        }
    return best, low, high, alias

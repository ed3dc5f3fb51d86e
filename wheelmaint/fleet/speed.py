"""How the running speed is distributed about a speed level in service.

A train at the 300 km/h level does not run at 300.0 km/h: it runs a distribution of speeds.
Polygon growth adds up in e-folds over the running, so the growth a wheel sees is the growth
curve averaged over that distribution (weights: share of distance at each speed). A speed offset
dv moves the detuning of order m by about -m dv / v (k n is proportional to 1 / v), so the
average is a convolution of the growth curve in detuning.

Three forms:

- ``uniform``: the speed anywhere in level +- half-width, evenly (the classic "+-dv");
- ``normal``: normally distributed about the level with a standard deviation;
- ``histogram``: measured shares of distance per speed bin (e.g. from train event recorders),
  each bin spread evenly over its width.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import ArrayLike

from ..errors import InputError
from ..io.csvread import parse_numbers, read_csv_table

__all__ = ["SpeedProfile", "constant_speed", "read_speed_histogram"]

#: Samples of a continuous profile: enough that the discretised average is smooth at the detuning
#: grid of the growth curves (1e-4).
_SAMPLES = 801


@dataclass(frozen=True)
class SpeedProfile:
    """Speed offsets from the level [km/h] and their share of distance (sums to 1).

    ``label`` says in words what the profile is, for reports (e.g. "uniform +-1 km/h").
    ``kind`` is "constant", "uniform", "normal" or "histogram"; ``width_kmh`` is the half-width,
    the standard deviation or the histogram's standard deviation [km/h].
    """

    offsets_kmh: np.ndarray
    weights: np.ndarray
    kind: str
    width_kmh: float
    label: str

    @classmethod
    def uniform(cls, half_width_kmh: float) -> SpeedProfile:
        """Speed spread evenly over level +- ``half_width_kmh`` [km/h]."""
        _check_width(half_width_kmh, "speed variation half-width")
        if half_width_kmh == 0:
            return constant_speed()
        offsets = np.linspace(-half_width_kmh, half_width_kmh, _SAMPLES)
        return cls(
            offsets,
            np.full(_SAMPLES, 1.0 / _SAMPLES),
            "uniform",
            float(half_width_kmh),
            f"uniform +-{half_width_kmh:g} km/h",
        )

    @classmethod
    def normal(cls, sd_kmh: float) -> SpeedProfile:
        """Normally distributed speed with standard deviation ``sd_kmh`` [km/h] (cut at 4 sd)."""
        _check_width(sd_kmh, "speed standard deviation")
        if sd_kmh == 0:
            return constant_speed()
        offsets = np.linspace(-4.0 * sd_kmh, 4.0 * sd_kmh, _SAMPLES)
        weights = np.exp(-0.5 * (offsets / sd_kmh) ** 2)
        return cls(offsets, weights / weights.sum(), "normal", float(sd_kmh), f"normal, sd {sd_kmh:g} km/h")

    @classmethod
    def histogram(
        cls, from_kmh: ArrayLike, to_kmh: ArrayLike, shares: ArrayLike, level_kmh: float, label: str = ""
    ) -> SpeedProfile:
        """Shares of distance per speed bin [from, to) in km/h, relative to ``level_kmh``.

        Shares need not sum to 1 (they are normalised); each bin is spread evenly over its width.
        """
        lo = np.asarray(from_kmh, dtype=float)
        hi = np.asarray(to_kmh, dtype=float)
        w = np.asarray(shares, dtype=float)
        if not (lo.size and lo.size == hi.size == w.size):
            raise InputError("a speed histogram needs at least one bin with from, to and share")
        if np.any(~np.isfinite(lo) | ~np.isfinite(hi) | ~np.isfinite(w)) or np.any(hi <= lo) or np.any(w < 0):
            raise InputError("speed histogram bins need finite from < to and shares >= 0")
        if not w.sum() > 0:
            raise InputError("speed histogram shares sum to zero")
        per_bin = max(8, _SAMPLES // lo.size)
        offsets, weights = [], []
        for a, b, share in zip(lo, hi, w, strict=True):
            centres = a + (np.arange(per_bin) + 0.5) * (b - a) / per_bin
            offsets.append(centres - level_kmh)
            weights.append(np.full(per_bin, share / per_bin))
        offsets_all = np.concatenate(offsets)
        weights_all = np.concatenate(weights)
        weights_all = weights_all / weights_all.sum()
        mean = float(np.sum(offsets_all * weights_all))
        sd = float(math.sqrt(np.sum(weights_all * (offsets_all - mean) ** 2)))
        text = label or f"histogram, mean {level_kmh + mean:.1f} km/h, sd {sd:.2f} km/h"
        return cls(offsets_all, weights_all, "histogram", sd, text)

    def detuning_shifts(self, order: float, level_kmh: float) -> tuple[np.ndarray, np.ndarray]:
        """Detuning shifts of polygon order ``order`` at the profile's speeds, and their weights.

        k n scales as 1 / v, so at speed v0 + dv the detuning of order m moves by
        m (v0 / (v0 + dv) - 1), about -m dv / v0.
        """
        speeds = level_kmh + self.offsets_kmh
        return order * (level_kmh / speeds - 1.0), self.weights

    def as_dict(self) -> dict:
        """What a manifest or report states about the profile."""
        return {"kind": self.kind, "width_kmh": self.width_kmh, "label": self.label}


def constant_speed() -> SpeedProfile:
    """The train holds its level exactly."""
    return SpeedProfile(np.zeros(1), np.ones(1), "constant", 0.0, "constant speed (+-0 km/h)")


def _check_width(value: float, what: str) -> None:
    if not (math.isfinite(value) and value >= 0):
        raise InputError(f"{what} must be >= 0 km/h, got {value!r}")


def read_speed_histogram(path: Path, level_kmh: float, dialect: str = "standard") -> SpeedProfile:
    """A speed histogram CSV (columns from_kmh, to_kmh, share: the share of distance per bin)."""
    table = read_csv_table(
        path, what="speed histogram CSV", required=("from_kmh", "to_kmh", "share"), dialect=dialect, max_bytes=5_000_000
    )
    if not table.rows:
        raise InputError(f"{path}: speed histogram CSV has no bins")
    lo = parse_numbers(table, "from_kmh", minimum=0.0, allow_zero=False)
    hi = parse_numbers(table, "to_kmh", minimum=0.0, allow_zero=False)
    share = parse_numbers(table, "share", minimum=0.0)
    for i in range(len(lo)):
        if not hi[i] > lo[i]:
            raise InputError(f"{table.where(i)}: to_kmh ({hi[i]:g}) must be above from_kmh ({lo[i]:g})")
        if abs(0.5 * (lo[i] + hi[i]) - level_kmh) > 0.3 * level_kmh:
            raise InputError(
                f"{table.where(i)}: bin {lo[i]:g}-{hi[i]:g} km/h is not plausible for the "
                f"{level_kmh:g} km/h level (more than 30 % away)"
            )
    if not share.sum() > 0:
        raise InputError(f"{path}: the shares of the speed histogram sum to zero")
    return SpeedProfile.histogram(lo, hi, share, level_kmh, label=f"histogram {path.name}")

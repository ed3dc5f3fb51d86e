"""A physically plausible range of a number with its reason, and its one check: :class:`Range`.

The fleet schema (:mod:`wheelmaint.fleet.schema`) gives each number key its range in the key's row, or
one of the ranges several keys share; every check of a fleet value, a wheelset column or a measurement
column against its range goes through :meth:`Range.check` (one message: ``where: name = value is not
plausible (why)``). The growth table of an atlas gives each column its range the same way
(:data:`wheelmaint.atlas.database.COLUMNS`).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING

from .errors import InputError

if TYPE_CHECKING:
    import numpy as np

__all__ = ["Range"]


@dataclass(frozen=True)
class Range:
    """A physically plausible closed range of a number, ``low <= value <= high``, and why: a value outside
    is refused with the reason in the message (a fleet key's or an atlas column's ``plausible``).

    Parameters
    ----------
    low, high : float
        The bounds, in the unit of the key (or keys) that carry the range.
    why : str
        Why a value outside is wrong, as the error message and the JSON Schema's description say it.
    """

    low: float
    high: float
    why: str

    def contains(self, value: float) -> bool:
        """Whether ``value`` lies in the range (bounds included)."""
        return self.low <= value <= self.high

    def check(self, where: str, name: str, value: float) -> float:
        """``value`` if it lies in the range, else an :class:`InputError` ``where: name = value is not
        plausible (why)`` (``where``: the ``file:line``, and whatever else locates the value)."""
        if not self.contains(value):
            raise InputError(f"{where}: {name} = {value:g} is not plausible ({self.why})")
        return value

    def check_column(self, values: np.ndarray, name: str, where: Callable[[int], str]) -> None:
        """:meth:`check` for a column of numbers: the first value outside (a NaN is outside) is refused,
        located by ``where(row)``."""
        bad = ~((values >= self.low) & (values <= self.high))
        if bad.any():
            i = int(bad.argmax())
            self.check(where(i), name, float(values[i]))

    def scaled(self, factor: float) -> Range:
        """The range times ``factor`` (a range relative to a model value, in that value's unit)."""
        return Range(self.low * factor, self.high * factor, self.why)

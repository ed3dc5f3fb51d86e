"""Error types that the command line maps onto exit codes.

``InputError`` (exit code 2) is bad input: a file, key, value or option the user can fix.
``ModelError`` (exit code 1) is a run that failed for another reason, such as a diverging
simulation. :func:`require_positive` and :func:`require_nonnegative` are the number checks of the
options a command and its library function share, each message naming the option.
"""

from __future__ import annotations

import math

__all__ = ["WheelmaintError", "InputError", "ModelError", "require_positive", "require_nonnegative"]


class WheelmaintError(Exception):
    """Base class of every error wheelmaint raises on purpose."""

    exit_code = 1


class InputError(WheelmaintError, ValueError):
    """Bad input: the message names the file, line and field where it can."""

    exit_code = 2


class ModelError(WheelmaintError, RuntimeError):
    """The model could not produce a trustworthy answer (divergence, failed root search)."""

    exit_code = 1


def require_positive(name: str, value: float | None) -> None:
    """InputError naming ``name`` unless ``value`` is None (not given) or a finite number above 0."""
    if value is not None and not (value > 0 and math.isfinite(value)):
        raise InputError(f"{name} must be a positive number, got {value:g}")


def require_nonnegative(name: str, value: float) -> None:
    """InputError naming ``name`` unless ``value`` is 0 or above."""
    if value < 0:
        raise InputError(f"{name} must be >= 0, got {value:g}")

"""Error types that the command line maps onto exit codes.

``InputError`` (exit code 2) is bad input: a file, key, value or option the user can fix.
``ModelError`` (exit code 1) is a run that failed for another reason, such as a diverging
simulation.
"""

from __future__ import annotations

__all__ = ["WheelmaintError", "InputError", "ModelError"]


class WheelmaintError(Exception):
    """Base class of every error wheelmaint raises on purpose."""

    exit_code = 1


class InputError(WheelmaintError, ValueError):
    """Bad input: the message names the file, line and field where it can."""

    exit_code = 2


class ModelError(WheelmaintError, RuntimeError):
    """The model could not produce a trustworthy answer (divergence, failed root search)."""

    exit_code = 1

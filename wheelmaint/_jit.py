"""Numba's ``njit`` with on-disk caching, so that a second process does not compile again."""

from __future__ import annotations

import numba

__all__ = ["njit"]


def njit(func=None, **options):
    """``numba.njit(cache=True, fastmath=False)``; the pure-Python original stays at ``.py_func``."""
    options.setdefault("cache", True)
    if func is None:
        return lambda f: numba.njit(**options)(f)
    return numba.njit(**options)(func)

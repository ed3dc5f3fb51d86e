"""Numba's ``njit`` with on-disk caching, so that a second process does not compile again.

Numba re-checks a cached function only against the file that defines it, not against the files
of the functions it calls (numba PRs #8396, #9563 were never merged), so an edit to a contact law
could leave the integration kernel running old physics. wheelmaint therefore keeps its cache in a
folder named after a hash of the model's source files: any change to the model starts a fresh
cache (under $WHEELMAINT_NUMBA_CACHE_DIR, default ~/.cache/wheelmaint/numba).
``NUMBA_CACHE_DIR`` set by the user is respected.
"""

from __future__ import annotations

import functools
import hashlib
import os
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numba

__all__ = ["njit", "source_digest"]

_PACKAGE = Path(__file__).resolve().parent


#: The code that computes model results: compiled kernels and cached growth measurements are
#: keyed by a hash of these files, so an edit here never serves stale physics, while an edit to
#: the CLI, plots or planning leaves the caches valid.
MODEL_SOURCES = (
    "_jit.py",
    "parameters.py",
    "parameter_specs.py",
    "parameter_specs.toml",  # the vehicle schema's table: unit scales and bounds
    "laws",
    "model",
    "analysis",
    "wear",
)


@functools.lru_cache(maxsize=1)
def source_digest() -> str:
    """SHA-256 (16 hex digits) of the model's source files (:data:`MODEL_SOURCES`), in path order."""
    digest = hashlib.sha256()
    files = []
    for entry in MODEL_SOURCES:
        target = _PACKAGE / entry
        files.extend(sorted(target.rglob("*.py")) if target.is_dir() else [target])
    for path in files:
        digest.update(str(path.relative_to(_PACKAGE)).encode())
        digest.update(path.read_bytes())
    return digest.hexdigest()[:16]


def _numba_cache_root() -> Path:
    root = os.environ.get("WHEELMAINT_NUMBA_CACHE_DIR")
    return Path(root) if root else Path.home() / ".cache" / "wheelmaint" / "numba"


if not os.environ.get("NUMBA_CACHE_DIR"):
    numba.config.CACHE_DIR = str(_numba_cache_root() / source_digest())  # type: ignore[attr-defined]


def njit(func: Callable[..., Any] | None = None, **options: Any) -> Any:
    """``numba.njit(cache=True, error_model="numpy")``; the pure-Python original stays at ``.py_func``.

    ``error_model="numpy"``: numba's default ("python") tests the divisor of every float division and
    modulo for zero, to raise ZeroDivisionError, and every call then checks for that exception. No
    compiled function divides by zero (each divisor is a mass, a stiffness, a width, the running speed,
    the contact force above its floor, an orbit amplitude floored at 1e-12 or the profile's point count).
    The results are the same bit for bit. A zero float divisor, should one appear, gives inf or NaN as in
    numpy, which the kernels' divergence check refuses; an integer division or modulo by zero gives 0
    without a word, so the kernels refuse a zero record stride and an empty wear accumulator at entry.
    With ``contact_state`` inlined into the right-hand side, a DOP853 step with wear costs about a fifth
    less (issue 26, round 8; bench/README.md).
    """
    options.setdefault("cache", True)
    options.setdefault("error_model", "numpy")
    if func is None:
        return lambda f: numba.njit(**options)(f)
    return numba.njit(**options)(func)

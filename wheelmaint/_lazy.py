"""A package's names imported on first use (PEP 562), so that importing the package loads only what its
caller touches: a plan from the atlas loads neither numba, scipy.optimize nor Dask."""

from __future__ import annotations

import importlib
from collections.abc import Callable, Mapping
from typing import Any


def lazy_attributes(module: str, package: str | None, modules: Mapping[str, str]) -> Callable[[str], Any]:
    """A module ``__getattr__`` that imports each name of ``modules`` from its module on first use.

    Parameters
    ----------
    module : str
        The name of the module that assigns the result to its ``__getattr__`` (for the error text).
    package : str or None
        The package the relative module names of ``modules`` are resolved in (the module's ``__package__``).
    modules : mapping of str to str
        Each lazily imported name -> the (relative) module that defines it.
    """

    def __getattr__(name: str) -> Any:
        if name in modules:
            return getattr(importlib.import_module(modules[name], package), name)
        raise AttributeError(f"module {module!r} has no attribute {name!r}")

    return __getattr__

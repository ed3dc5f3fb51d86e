"""Stage timings of a command, for the benchmarks.

With the environment variable ``WHEELMAINT_STAGE_LOG`` set to a file path, every :func:`stage` block
appends one JSON line ``{"stage": NAME, "s": SECONDS}`` to that file (wall time,
``time.perf_counter``) when it ends. Without it a block costs one dictionary look-up. The file is a
benchmark's scratch file, not an output of the command: it is appended to, never written atomically.
"""

from __future__ import annotations

import contextlib
import json
import os
import time
from collections.abc import Iterator

__all__ = ["stage", "STAGE_LOG_ENV"]

#: The environment variable naming the stage log file.
STAGE_LOG_ENV = "WHEELMAINT_STAGE_LOG"


@contextlib.contextmanager
def stage(name: str) -> Iterator[None]:
    """Time the block as stage ``name`` (logged only when ``WHEELMAINT_STAGE_LOG`` is set).

    Parameters
    ----------
    name
        The stage's name in the log, e.g. "load" or "plan.xlsx".
    """
    path = os.environ.get(STAGE_LOG_ENV)
    if not path:
        yield
        return
    start = time.perf_counter()
    try:
        yield
    finally:
        line = json.dumps({"stage": name, "s": round(time.perf_counter() - start, 6)})
        with open(path, "a", encoding="utf-8") as handle:
            handle.write(line + "\n")

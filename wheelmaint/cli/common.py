"""Shared pieces of the commands: vehicle loading, error handling, output (the options are in :mod:`.options`)."""

from __future__ import annotations

import contextlib
import json
import math
import sys
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import TYPE_CHECKING, Any, TypeVar

import typer

if TYPE_CHECKING:
    from rich.console import Console
    from rich.progress import Progress

    from ..atlas.store import GrowthAtlas
    from ..io.atomic import OutputDir
    from ..parameters import VehicleParameters
    from ..planning.curve_source import CurveSource

T = TypeVar("T")


def err(message: str) -> None:
    """One line on stderr; control and invisible characters echoed from an input are written escaped."""
    from ..io.text import escape_for_terminal

    sys.stderr.write(f"wheelmaint: error: {escape_for_terminal(message)}\n")
    sys.stderr.flush()


@contextlib.contextmanager
def handled_errors(interrupted: str = "interrupted; no report was written") -> Iterator[None]:
    """Turn wheelmaint's errors into one stderr line and their exit codes (2 input, 1 model);
    ``interrupted`` is the line for Ctrl-C and SIGTERM (exit code 130)."""
    from ..errors import WheelmaintError

    try:
        yield
    except WheelmaintError as exc:
        err(str(exc).splitlines()[0] if str(exc) else type(exc).__name__)
        raise typer.Exit(code=exc.exit_code) from None
    except KeyboardInterrupt:
        err(interrupted)
        raise typer.Exit(code=130) from None


@contextlib.contextmanager
def stdout_checked() -> Iterator[None]:
    """Print the answer inside this block, inside the report's OutputDir block: a stdout that cannot take it
    (a full disk, a closed pipe, an encoding that lacks a character) is then an error (exit 1) raised
    before the report is published, never after."""
    from ..errors import WheelmaintError

    try:
        yield
        sys.stdout.flush()
    except (OSError, UnicodeEncodeError) as exc:
        _silence_stdout()
        reason = exc.strerror if isinstance(exc, OSError) and exc.strerror else type(exc).__name__
        raise WheelmaintError(
            f"cannot write the answer to standard output ({reason}); the report was not published"
        ) from None


def _silence_stdout() -> None:
    """Point a broken stdout at /dev/null, so that Python's final flush does not fail a second time."""
    import os

    with contextlib.suppress(OSError, ValueError, AttributeError):
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        os.close(devnull)


def load_vehicle_with_overrides(vehicle: str, sets: list[str] | None) -> VehicleParameters:
    from ..parameters import load_vehicle, parse_overrides

    params = load_vehicle(vehicle)
    if sets:
        params = params.with_overrides(parse_overrides(sets))
    return params


def require_workers(workers: int | None) -> None:
    """InputError unless ``--workers`` is left out (all cores) or at least 1."""
    from ..errors import InputError

    if workers is not None and workers < 1:
        raise InputError(f"--workers must be at least 1, got {workers}")


def to_jsonable(value: Any) -> Any:
    import numpy as np

    if isinstance(value, dict):
        return {str(k): to_jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [to_jsonable(v) for v in value]
    if isinstance(value, (np.floating, float)):
        f = float(value)
        return f if math.isfinite(f) else None
    if isinstance(value, (np.integer,)):
        return int(value)
    if isinstance(value, np.bool_):
        return bool(value)
    return value


def print_json(payload: dict) -> None:
    sys.stdout.write(json.dumps(to_jsonable(payload), indent=2) + "\n")
    sys.stdout.flush()


def console() -> Console:
    from rich.console import Console

    return Console()


def progress_bar(description: str, total: int) -> tuple[Progress, Callable[[int, int], None]]:
    """A rich progress bar on stderr; returns (progress context, callback(done, total))."""
    from rich.console import Console
    from rich.progress import (
        BarColumn,
        MofNCompleteColumn,
        Progress,
        TextColumn,
        TimeElapsedColumn,
        TimeRemainingColumn,
    )

    err_console = Console(stderr=True)
    # on a terminal the bar is drawn and erased when done; in logs and pipes it stays silent,
    # so that an error is still exactly one line on stderr
    progress = Progress(
        TextColumn("[bold]{task.description}"),
        BarColumn(),
        MofNCompleteColumn(),
        TimeElapsedColumn(),
        TimeRemainingColumn(),
        console=err_console,
        transient=True,
        disable=not err_console.is_terminal,
    )
    task = progress.add_task(description, total=total)

    def update(done: int, total_now: int) -> None:
        progress.update(task, completed=done, total=total_now)

    return progress, update


def with_progress(description: str, run: Callable[..., T], *args: Any, total: int = 1, **kwargs: Any) -> T:
    """``run(*args, progress=update, **kwargs)`` under a progress bar on stderr (:func:`progress_bar`; ``run``
    reports its own total where ``total`` is a placeholder)."""
    progress, update = progress_bar(description, total)
    with progress:
        return run(*args, progress=update, **kwargs)


@contextlib.contextmanager
def curve_source(
    description: str, atlas: GrowthAtlas | str | Path | None, workers: int | None
) -> Iterator[CurveSource]:
    """A :class:`~wheelmaint.planning.curve_source.CurveSource` of ``atlas`` (``--atlas``) on ``workers``
    (``--workers``, checked by :func:`require_workers` with the other options) whose progress draws a bar on
    stderr (:func:`progress_bar`) while the block runs."""
    from ..planning.curve_source import CurveSource

    progress, update = progress_bar(description, 1)
    with progress:
        yield CurveSource(atlas=atlas, workers=workers, progress=update)


@contextlib.contextmanager
def report(out: Path, vehicle: VehicleParameters, **manifest: Any) -> Iterator[OutputDir]:
    """Stage the report directory ``out`` (:class:`~wheelmaint.io.atomic.OutputDir`): the block writes its
    files into it; on leaving, manifest.json (:func:`write_manifest` with ``manifest``) is added last and
    the report is published in one rename. A block that raises publishes nothing."""
    from ..io.atomic import OutputDir

    with OutputDir(out) as staged:
        yield staged
        write_manifest(staged, vehicle, **manifest)


def print_written(written: list[Path], out: Path) -> None:
    """The last line of a command that wrote a report: how many files, and where."""
    console().print(f"wrote {len(written)} files to {out}")


def write_manifest(staged: OutputDir, vehicle: VehicleParameters, **fields: Any) -> None:
    """Add manifest.json (version, parameters and hash, f2 and source, inputs, command line) to a report."""
    from ..io.manifest import build_manifest, manifest_text

    staged.write_text(
        "manifest.json", manifest_text(build_manifest(vehicle, command_line=["wheelmaint"] + sys.argv[1:], **fields))
    )

"""The life chart's worker process, started before the plan is made (issue 23, round 7).

Drawing life_chart.png costs matplotlib's import and its first figure's set-up (fonts, the Agg canvas:
about 0.5 s) before the drawing itself. ``wheelmaint plan`` therefore forks this worker at its start,
once pandas and the planner are imported (the worker shares them) and before it reads the fleet: the
worker imports matplotlib and draws a blank figure on the second core while the main process loads the
fleet and plans it, then waits for the chart's inputs (the windows and one row per wheelset, sent
through a pipe once the plan is made) and draws the chart at once. Starting the worker costs the main
process a fork.

The worker ignores Ctrl-C (the main process handles it once, and kills the worker); it ends by itself
within :data:`_WATCH_PERIOD_S` if the main process dies; with no chart to draw it is killed.
:class:`ChartWorker` is a context manager: leaving its block kills a worker still running (an
interrupt, an error), so no process outlives the command and nothing is left half-written in the
report's staging directory.
"""

from __future__ import annotations

import os
import signal
from pathlib import Path
from types import TracebackType
from typing import Any

from .._stages import stage

__all__ = ["ChartWorker", "draw_life_chart"]

#: How often the waiting worker checks that the process that started it is still alive [s].
_WATCH_PERIOD_S = 0.5


class ChartWorker:
    """A forked process that draws the life chart once it is sent the chart's inputs.

    Use as a context manager (``with ChartWorker.start() as chart: ...``); :meth:`draw` sends the
    inputs, :meth:`result` waits for the PNG's bytes, :meth:`cancel` tells the worker there is no chart.
    """

    def __init__(self, process: Any, connection: Any) -> None:
        self._process = process
        self._connection = connection
        self._sent = False
        self._in_line: tuple[tuple, Path] | None = None  # the inputs, where the worker died before them

    @classmethod
    def start(cls) -> ChartWorker | None:
        """Fork the worker (None where there is one core only, or no process can be forked: the chart is
        then drawn in line)."""
        if (os.cpu_count() or 1) < 2:
            return None
        import multiprocessing

        context = multiprocessing.get_context("fork")
        ours, theirs = context.Pipe(duplex=True)
        process = context.Process(target=_serve, args=(theirs, ours, os.getpid()), daemon=True)
        try:
            process.start()
        except OSError:  # no process to be had (a limit on processes, memory): the chart is drawn in line
            ours.close()
            return None
        finally:
            theirs.close()
        return cls(process, ours)

    def draw(self, inputs: tuple, path: Path) -> None:
        """Send the chart's inputs (:func:`chart_inputs`' tuple) and the PNG's path; the worker draws now."""
        self._sent = True
        try:
            self._connection.send((inputs, path))
        except OSError:  # the worker died before the plan was made (killed, out of memory): draw in line
            self._in_line = (inputs, path)

    def result(self) -> bytes:
        """Wait for the chart sent by :meth:`draw`: the PNG's bytes, or raise what stopped the worker."""
        if self._in_line is not None:
            self._close()
            return draw_life_chart(*self._in_line)
        try:
            done, value = self._connection.recv()
        except EOFError:  # the worker died without a word (killed, out of memory)
            why = "drawing life_chart.png failed: its worker process ended without a result"
            done, value = False, RuntimeError(why)
        self._close()
        if not done:
            raise value
        return value

    def cancel(self) -> None:
        """There is no chart to draw: end the worker. One that has not been sent the inputs has drawn
        nothing, so it is ended at once, not waited for (it may still be setting matplotlib up)."""
        if not self._sent:
            self.kill()
            return
        self._close()

    def kill(self) -> None:
        """End the worker now (an interrupt or an error in the main process)."""
        if self._process.is_alive():
            self._process.kill()
        self._close()

    def _close(self) -> None:
        self._connection.close()
        self._process.join()

    def __enter__(self) -> ChartWorker:
        return self

    def __exit__(
        self, kind: type[BaseException] | None, exc: BaseException | None, traceback: TracebackType | None
    ) -> None:
        if kind is None and not self._sent:
            self.cancel()
        elif self._process.is_alive() or not self._connection.closed:
            self.kill()


def _serve(connection: Any, parents_end: Any, parent_pid: int) -> None:
    """In the worker: set matplotlib up, wait for the inputs, draw, send (True, the PNG's bytes) or
    (False, the exception that stopped it)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C is the main process's to handle
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    parents_end.close()  # so that the main process's death closes the pipe
    ready: BaseException | None = None
    try:
        _warm_up()
    except Exception as exc:  # reported when the chart is asked for
        ready = exc
    while not connection.poll(_WATCH_PERIOD_S):
        if os.getppid() != parent_pid:  # the main process is gone (even killed outright)
            os._exit(1)
    try:
        job = connection.recv()
    except EOFError:
        return
    try:
        if ready is not None:
            raise ready
        inputs, path = job
        outcome: tuple[bool, Any] = (True, draw_life_chart(inputs, path))
    except Exception as exc:
        outcome = (False, exc)
    try:
        connection.send(outcome)
    except Exception as exc:  # an exception that does not pickle
        connection.send((False, RuntimeError(f"drawing life_chart.png failed: {type(exc).__name__}: {exc}")))
    finally:
        connection.close()


def _warm_up() -> None:
    """Import matplotlib (Agg) and the plots, and draw a blank figure with a text, so the fonts and the
    canvas are loaded before the chart's inputs arrive (nothing of it is saved)."""
    from ..plots import figure

    with stage("life_chart.png (set-up)"):
        plt = figure.pyplot()
        from ..plots import plan_figures  # noqa: F401 (imported now, not when the inputs arrive)

        fig = plt.figure(figsize=(1, 1))
        fig.text(0.5, 0.5, "wheelmaint")
        fig.canvas.draw()
        plt.close(fig)


def draw_life_chart(inputs: tuple, path: Path) -> bytes:
    """Draw the life chart from :func:`chart_inputs`' tuple to ``path``; returns the PNG's bytes."""
    from ..plots import plot_life_chart

    windows, points, new_mm, limit_mm = inputs
    with stage("life_chart.png"):
        plot_life_chart(windows, path, new_mm, limit_mm, fleet=points)
    return path.read_bytes()

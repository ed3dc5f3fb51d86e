"""Ordered parallel map over worker processes, with progress and Ctrl-C handled once."""

from __future__ import annotations

import os
import signal
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import ProcessPoolExecutor
from contextlib import contextmanager
from typing import TypeVar

__all__ = ["parallel_map", "started_map", "unordered_map", "default_workers"]

T = TypeVar("T")
R = TypeVar("R")


def default_workers() -> int:
    """All cores of the machine."""
    return max(1, os.cpu_count() or 1)


#: How often a worker checks that the process that started it is still alive [s].
_WATCHDOG_PERIOD_S = 0.5


def _watch_parent(parent_pid: int) -> None:
    import time

    while os.getppid() == parent_pid:
        time.sleep(_WATCHDOG_PERIOD_S)
    os._exit(1)  # the parent is gone (killed, even with SIGKILL): a worker has no one to work for


def _init_worker(parent_pid: int) -> None:
    """Every worker: Ctrl-C is handled once, by the main process, not echoed by every worker; and the
    worker ends itself within half a second of its parent's death (a watchdog thread polls the parent
    pid, which works on every POSIX system, where Linux's prctl(PR_SET_PDEATHSIG) would follow the
    thread that forked it rather than the process)."""
    import threading

    signal.signal(signal.SIGINT, signal.SIG_IGN)
    if os.getppid() != parent_pid:
        os._exit(1)
    threading.Thread(target=_watch_parent, args=(parent_pid,), daemon=True, name="wheelmaint-watchdog").start()


def _pool(workers: int) -> ProcessPoolExecutor:
    return ProcessPoolExecutor(max_workers=workers, initializer=_init_worker, initargs=(os.getpid(),))


def _stop(pool: ProcessPoolExecutor, *, finished: bool) -> None:
    """Shut the pool down; unless every job has finished (an interrupt, SIGTERM, an error), kill the
    workers at once rather than wait for the points they are running (which can take a minute)."""
    if not finished:
        for process in list((getattr(pool, "_processes", None) or {}).values()):
            try:
                process.kill()
            except (OSError, AttributeError):
                pass
    pool.shutdown(wait=True, cancel_futures=True)  # quick once the workers are killed


def parallel_map(
    func: Callable[[T], R],
    jobs: Sequence[T],
    *,
    workers: int | None = None,
    progress: Callable[[int, int], None] | None = None,
) -> list[R]:
    """``[func(job) for job in jobs]`` on ``workers`` processes; results keep the order of ``jobs``
    (:func:`started_map`, collected at once)."""
    with started_map(func, jobs, workers=workers) as collect:
        return collect(progress)


@contextmanager
def started_map(
    func: Callable[[T], R], jobs: Sequence[T], *, workers: int | None = None
) -> Iterator[Callable[[Callable[[int, int], None] | None], list[R]]]:
    """``[func(job) for job in jobs]`` started at once, collected later: the jobs run on the workers while the caller
    does other work in the ``with`` block; the function it yields waits for ``[func(job) for job in jobs]``
    (in order, with ``progress(done, total)``). Leaving the block before collecting (an error, Ctrl-C)
    kills the workers. With one worker or one job the jobs run in this process when collected.
    """
    workers = default_workers() if workers is None else workers
    if workers <= 1 or len(jobs) <= 1:

        def in_process(progress: Callable[[int, int], None] | None = None) -> list[R]:
            out: list[R] = []
            for job in jobs:
                out.append(func(job))
                if progress:
                    progress(len(out), len(jobs))
            return out

        yield in_process
        return
    pool = _pool(min(workers, len(jobs)))
    futures = [pool.submit(func, job) for job in jobs]
    collected: list[R] = []

    def results(progress: Callable[[int, int], None] | None = None) -> list[R]:
        for future in futures[len(collected) :]:
            collected.append(future.result())
            if progress:
                progress(len(collected), len(jobs))
        return list(collected)

    try:
        yield results
    finally:
        _stop(pool, finished=len(collected) == len(jobs))


def unordered_map(func: Callable[[T], R], jobs: Sequence[T], *, workers: int | None = None) -> Iterator[R]:
    """``func(job)`` for every job on ``workers`` processes, yielded as each finishes (any order).

    Stopping the iteration (Ctrl-C, an exception in the consumer) cancels the jobs not yet started;
    a worker that dies raises :class:`~wheelmaint.errors.ModelError` after the finished results have
    been yielded.
    """
    from concurrent.futures import as_completed
    from concurrent.futures.process import BrokenProcessPool

    from .errors import ModelError

    workers = default_workers() if workers is None else workers
    if workers <= 1 or len(jobs) <= 1:
        for job in jobs:
            yield func(job)
        return
    pool = _pool(min(workers, len(jobs)))
    done = 0
    try:
        futures = [pool.submit(func, job) for job in jobs]
        for future in as_completed(futures):
            try:
                result = future.result()
            except BrokenProcessPool:
                raise ModelError("a worker process died (killed or out of memory); finished results are kept") from None
            done += 1
            yield result
    finally:
        _stop(pool, finished=done == len(jobs))

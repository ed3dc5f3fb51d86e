"""``started_map`` (issue 26, round 7): jobs start on the workers at once and are collected later, in order;
leaving the block without collecting kills the workers instead of waiting for them."""

from __future__ import annotations

import time

import pytest

from wheelmaint._parallel import started_map


def _square(x: int) -> int:
    return x * x


def _sleep(seconds: float) -> float:
    time.sleep(seconds)
    return seconds


@pytest.mark.integration  # worker processes
@pytest.mark.parametrize("workers", [1, 2])
def test_results_come_in_order_with_progress(workers):
    seen: list[tuple[int, int]] = []
    with started_map(_square, list(range(7)), workers=workers) as collect:
        other = sum(range(100))  # the caller's own work while the jobs run
        assert collect(lambda done, total: seen.append((done, total))) == [x * x for x in range(7)]
    assert other == 4950
    assert seen == [(k, 7) for k in range(1, 8)]


@pytest.mark.integration  # worker processes
def test_leaving_the_block_early_stops_the_workers():
    started = time.perf_counter()
    with pytest.raises(RuntimeError, match="caller"):
        with started_map(_sleep, [30.0, 30.0], workers=2):
            raise RuntimeError("the caller failed")
    assert time.perf_counter() - started < 15.0  # not the 30 s the jobs would take

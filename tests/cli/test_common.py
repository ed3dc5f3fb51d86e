"""The pieces every command shares: the option checks (errors.require_*), --workers, the progress wrapper."""

from __future__ import annotations

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from wheelmaint.cli.common import require_workers, with_progress
from wheelmaint.errors import InputError, require_nonnegative, require_positive


@given(st.one_of(st.none(), st.floats(allow_nan=True, allow_infinity=True)))
def test_require_positive_accepts_exactly_the_finite_numbers_above_zero_or_nothing(value):
    ok = value is None or (value > 0 and math.isfinite(value))
    if ok:
        require_positive("--x-mm", value)
    else:
        with pytest.raises(InputError, match=r"^--x-mm must be a positive number, got "):
            require_positive("--x-mm", value)


@given(st.floats(-1e6, 1e6))
def test_require_nonnegative_refuses_exactly_the_negative_numbers(value):
    if value >= 0:
        require_nonnegative("--speed-variation-kmh", value)
    else:
        with pytest.raises(InputError, match=r"^--speed-variation-kmh must be >= 0, got -"):
            require_nonnegative("--speed-variation-kmh", value)


def test_workers_left_out_or_at_least_one():
    require_workers(None)
    require_workers(1)
    with pytest.raises(InputError, match=r"^--workers must be at least 1, got 0$"):
        require_workers(0)


def test_with_progress_passes_the_arguments_and_a_progress_callback_and_returns_the_answer():
    seen = []

    def run(a, *, b, progress):
        progress(1, 2)
        progress(2, 2)
        seen.append((a, b))
        return a + b

    assert with_progress("testing", run, 1, b=2, total=2) == 3
    assert seen == [(1, 2)]

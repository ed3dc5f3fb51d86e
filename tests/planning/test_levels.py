"""The level choice's rule (planning/levels.py): fewer wheelsets at p_high first, then cost in mm."""

from __future__ import annotations

from hypothesis import assume, given
from hypothesis import strategies as st

from wheelmaint.planning.levels import TIE_CUT_MM, _better, _cost_mm

_score = st.fixed_dictionaries(
    {
        "high": st.integers(0, 20),
        "extra_cut": st.floats(0.0, 50.0, allow_nan=False),
        "visits": st.integers(0, 5),
    }
)


@given(_score, _score, st.booleans(), st.floats(0.0, 5.0, allow_nan=False))
def test_fewer_high_wheelsets_win_whatever_the_cost(a, b, current, visit_mm):
    if a["high"] != b["high"]:
        assert _better(a, b, current, visit_mm) == (a["high"] < b["high"])


@given(_score, _score, st.floats(0.0, 5.0, allow_nan=False))
def test_leaving_the_current_level_needs_the_tie_margin(a, b, visit_mm):
    b = b | {"high": a["high"]}
    saving = _cost_mm(b, visit_mm) - _cost_mm(a, visit_mm)
    assume(abs(saving - TIE_CUT_MM) > 1e-9)  # not at the margin's round-off
    assert _better(a, b, True, visit_mm) == (saving > TIE_CUT_MM)
    assert not (_better(a, b, False, visit_mm) and _better(b, a, False, visit_mm))  # never both ways


def test_cost_counts_visits_at_their_equivalent():
    assert _cost_mm({"extra_cut": 1.25, "visits": 3}, 2.0) == 7.25


@given(st.lists(st.tuples(_score, _score, st.booleans()), min_size=1, max_size=20), st.floats(0.0, 5.0))
def test_the_rule_over_arrays_is_the_rule_per_trainset(pairs, visit_mm):
    """_better over arrays of many trainsets' scores (what choose_levels runs) gives, trainset by trainset,
    what it gives one trainset at a time."""
    import numpy as np

    columns = {side: {key: np.array([p[side][key] for p in pairs]) for key in ("high", "extra_cut", "visits")}
               for side in (0, 1)}  # fmt: skip
    current = np.array([p[2] for p in pairs])
    together = _better(columns[0], columns[1], current, visit_mm)
    assert together.tolist() == [bool(_better(a, b, c, visit_mm)) for a, b, c in pairs]

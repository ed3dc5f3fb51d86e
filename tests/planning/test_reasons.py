"""Reason text (planning/reasons.py): words from structured facts, each fact said as it was given."""

from __future__ import annotations

import re

from hypothesis import given
from hypothesis import strategies as st

from wheelmaint.planning.planner import ACTIONS, Action, action_kind
from wheelmaint.planning.reasons import campaign_note, count_text, unknown_wheelsets_note


@given(st.integers(min_value=0, max_value=10**6), st.sampled_from(["wheelset", "turning", "lathe visit"]))
def test_count_agrees_in_number(n, noun):
    text = count_text(n, noun)
    assert text.startswith(f"{n} {noun}")
    assert text.endswith("s") == (n != 1)


@given(st.lists(st.text("ABC0123456789-", min_size=1, max_size=8), min_size=1, max_size=12, unique=True))
def test_unknown_wheelsets_name_five_and_count_the_rest(ids):
    text = unknown_wheelsets_note("campaign.csv", ids)
    assert text.startswith("warning: campaign.csv measures ")
    assert count_text(len(ids), "wheelset") in text
    named = text[text.index("(") + 1 : text.rindex(")")]
    assert named.startswith(", ".join(ids[:5]))
    if len(ids) > 5:
        assert named.endswith(f" and {len(ids) - 5} more")
    else:
        assert "more" not in named


@given(st.integers(0, 500), st.integers(0, 500), st.sampled_from([0.05, 0.1, 0.5]), st.sampled_from([1.0, 2.5]))
def test_campaign_note_states_both_counts(now, then, q, sd_hz):
    text = campaign_note(now, then, q, sd_hz)
    assert f"+-{sd_hz:g} Hz" in text
    assert re.search(rf"\b{then} wheelset-level pairs? would be at p_high >= {q:g} instead of {now} now", text)


def test_action_texts_and_order():
    assert ACTIONS == ("replace", "unscheduled turning", "turn at next scheduled turning", "change speed level", "keep")
    assert tuple(Action) == ACTIONS  # str-valued: a member equals the text plan.csv shows
    assert Action.DEEPER.text(912.754) == "turn at next scheduled turning to 912.75 mm"
    assert Action.KEEP.text(float("nan")) == "keep"
    assert str(Action.UNSCHEDULED) == "unscheduled turning"


@given(st.floats(min_value=700.0, max_value=1000.0, allow_nan=False), st.sampled_from(list(Action)))
def test_action_kind_reads_back_what_action_text_writes(target_mm, action):
    assert action_kind(action.text(target_mm)) == action


@given(
    st.lists(
        st.one_of(st.floats(allow_nan=True, allow_infinity=True), st.floats(-1e4, 1e4), st.sampled_from([0.0, -0.0])),
        max_size=40,
    ),
    st.sampled_from([".2f", ".0f", ",.0f", "+.1f", "+.2f", "g"]),
)
def test_format_each_is_format_of_each_value(values, spec):
    """The reason texts' numbers (each distinct value formatted once, then broadcast) read as format()."""
    import numpy as np

    from wheelmaint.planning.reasons import format_each

    got = format_each(np.array(values, dtype=float), spec).tolist()
    assert got == [format(v, spec) for v in values]

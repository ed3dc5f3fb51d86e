"""plan.html's data block encodes each cell as json.dumps would (page_data._json_cells), whatever mix of
ints, floats and missing values a column holds: 1 and 1.0, 0.0 and -0.0 stay apart."""

from __future__ import annotations

import json

from hypothesis import given
from hypothesis import strategies as st

from wheelmaint.report.page_data import _json_cells

_numbers = st.one_of(
    st.none(),
    st.integers(min_value=-(10**15), max_value=10**15),
    st.floats(allow_nan=False, allow_infinity=False),
    st.sampled_from([0.0, -0.0, 1.0, 1, 0, 2.5, -2.5]),
)


def _kinds(values: list) -> set:
    return set(map(type, values))


@given(st.lists(_numbers, max_size=60))
def test_number_cells_are_their_json(values):
    assert _json_cells(values, _kinds(values)) == [json.dumps(v, allow_nan=False) for v in values]


def test_whole_floats_beside_ints_keep_their_own_text():
    values = [1, 1.0, 0.0, -0.0, None, 0, 2.25, 2.25]
    assert _json_cells(values, _kinds(values)) == ["1", "1.0", "0.0", "-0.0", "null", "0", "2.25", "2.25"]

"""fit-frequency --compare-reading prints the ln likelihood ratio between two readings of the lateral modal mass
once, under one name, with the value fit.json gives in both of its blocks (round 8: the reading ratios)."""

from __future__ import annotations

import json
import re

import pytest
from hypothesis import given
from hypothesis import strategies as st

from wheelmaint.cli.app import main
from wheelmaint.cli.fit_commands import _comparison_ratios

#: How the console names a ratio between readings, and its value.
NAMED_RATIO = re.compile(r"ln likelihood ratio '([^']+)' to '([^']+)' \(f2 and growth scale profiled\) ([+-]\d+\.\d)")


def _named_ratios(text: str) -> list[tuple[str, str, float]]:
    flat = " ".join(text.split())  # the console wraps at its width
    return [(a, b, float(v)) for a, b, v in NAMED_RATIO.findall(flat)]


@pytest.mark.slow
@pytest.mark.integration
def test_the_console_shows_each_reading_ratio_once(tmp_path, capsys):
    from wheelmaint.calibration.campaign import synthetic_campaign, write_measurements
    from wheelmaint.parameters import load_vehicle

    campaign = synthetic_campaign(load_vehicle("crh3"), wheelsets=60, levels_kmh=(300.0,), seed=5)
    path = tmp_path / "small.csv"
    write_measurements(campaign, path)
    out = tmp_path / "fit"
    with pytest.raises(SystemExit) as info:
        main(["fit-frequency", str(path), "--compare-reading", "crh3-modal", "--out", str(out)])
    console = capsys.readouterr().out
    assert info.value.code == 0, console
    shown = _named_ratios(console)
    assert [(a, b) for a, b, _ in shown] == [("crh3-modal", "crh3")], console  # printed once
    assert "'crh3-modal' as above" in " ".join(console.split())
    assert "to the first" not in console  # the comparison's own unnamed ratio is gone
    payload = json.loads((out / "fit.json").read_text())
    fitted = payload["reading"]["ln_likelihood_ratio_other_to_vehicle"]
    compared = payload["reading_comparison"]["ln_likelihood_ratio_to_first"]["crh3-modal"]
    assert fitted == compared  # one statistic, one number, in both blocks
    assert shown[0][2] == pytest.approx(fitted, abs=0.051)


@given(
    st.dictionaries(st.text("abcxyz-", min_size=1, max_size=6), st.floats(-1e4, 1e4), min_size=1, max_size=5),
    st.data(),
)
def test_each_ratio_is_printed_once_and_the_shown_one_not_again(ratios, data):
    names = list(ratios)
    vehicle = data.draw(st.sampled_from(names))
    shown = data.draw(st.one_of(st.none(), st.sampled_from(names)))
    parts = _comparison_ratios({"ln_likelihood_ratio_to_first": ratios}, vehicle, shown)
    others = [n for n in names if n != vehicle]
    assert len(parts) == len(others)
    for name, part in zip(others, parts, strict=True):
        if name == shown:
            assert part == f"'{name}' as above"
        else:
            assert _named_ratios(part) == [(name, vehicle, float(f"{ratios[name]:+.1f}"))]

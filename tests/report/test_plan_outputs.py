"""What `wheelmaint plan` writes and prints at depot scale: the outputs chosen (--outputs, the fleet
file's ``outputs``), the capped console tables in urgency order, and the stage log for benchmarks."""

from __future__ import annotations

import io
import json
from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st

from wheelmaint.errors import InputError
from wheelmaint.fleet.loader import OUTPUTS, load_fleet, parse_outputs
from wheelmaint.planning.planner import plan_fleet, urgency_order
from wheelmaint.report.writer import write_plan

ROOT = Path(__file__).resolve().parents[2]
EXAMPLE = ROOT / "configs" / "fleet-example.yaml"
CSVS = {"plan.csv", "visits.csv", "turnings.csv", "risk.csv", "windows.csv", "trainsets.csv", "value.csv"}
FILES = {"csv": CSVS, "html": {"plan.html"}, "xlsx": {"plan.xlsx"}, "png": {"life_chart.png"}}


@given(st.lists(st.sampled_from(OUTPUTS), min_size=1), st.booleans(), st.booleans())
def test_outputs_parse_to_the_chosen_set_in_a_fixed_order(items, as_text, upper):
    words = [w.upper() if upper else w for w in items]
    value = ",".join(words) if as_text else words
    assert parse_outputs(value, "here") == tuple(o for o in OUTPUTS if o in items)


@pytest.mark.parametrize("bad", ["csv,pdf", [], "", [1], {"csv": 1}])
def test_bad_outputs_name_where_and_what(bad):
    with pytest.raises(InputError, match=r"^fleet\.yaml:3: .*outputs"):
        parse_outputs(bad, "fleet.yaml:3")


def test_the_fleet_file_names_the_line_of_a_bad_outputs_key(tmp_path):
    text = EXAMPLE.read_text().replace("vehicle: crh3 ", "outputs: [csv, docx]\nvehicle: crh3 ")
    path = tmp_path / "fleet.yaml"
    path.write_text(text)
    with pytest.raises(InputError, match=r"fleet\.yaml:2: unknown output 'docx'"):
        load_fleet(path)
    path.write_text(text.replace("[csv, docx]", "[xlsx, csv]"))
    assert load_fleet(path).outputs == ("csv", "xlsx")
    assert load_fleet(EXAMPLE).outputs == OUTPUTS  # default: all


@pytest.fixture(scope="module")
def result():
    return plan_fleet(load_fleet(EXAMPLE), value=False)


@pytest.mark.integration
@pytest.mark.parametrize("chosen", [("csv",), ("html",), ("xlsx", "png"), OUTPUTS])
def test_write_plan_writes_exactly_the_chosen_outputs(result, tmp_path, chosen):
    written = write_plan(result, tmp_path / "out", outputs=chosen)
    expected = {"manifest.json"}.union(*(FILES[o] for o in chosen))
    if "value.csv" in expected and not len(result.value.columns):
        expected.discard("value.csv")
    assert {p.name for p in written} == expected
    if chosen == ("html",):  # the page still inlines the life chart, without the PNG file beside it
        assert "data:image/png;base64," in (tmp_path / "out" / "plan.html").read_text()


def test_the_console_trainset_table_is_capped_in_urgency_order(result):
    from rich.console import Console

    from wheelmaint.cli.plan_commands import _print_trainsets
    from wheelmaint.report.summary import trainsets_by_urgency

    ordered = trainsets_by_urgency(result)
    first = list(dict.fromkeys(result.plan["trainset"].to_numpy()[urgency_order(result.plan)]))
    assert list(ordered["trainset"]) == first
    assert sorted(ordered["trainset"]) == sorted(result.trainsets["trainset"])
    buffer = io.StringIO()
    _print_trainsets(Console(file=buffer, width=160), result, n=2)
    text = buffer.getvalue()
    total = len(result.trainsets)
    assert f"first 2 of {total} trainsets" in text
    assert f"{total - 2} more in trainsets.csv" in text
    assert first[0] in text and first[1] in text
    assert not any(name in text for name in first[2:])


def test_stage_log_records_each_stage_when_asked(tmp_path, monkeypatch):
    from wheelmaint._stages import STAGE_LOG_ENV, stage

    log = tmp_path / "stages.jsonl"
    with stage("quiet"):
        pass
    assert not log.exists()
    monkeypatch.setenv(STAGE_LOG_ENV, str(log))
    with stage("a"), stage("b"):
        pass
    lines = [json.loads(line) for line in log.read_text().splitlines()]
    assert [x["stage"] for x in lines] == ["b", "a"] and all(x["s"] >= 0 for x in lines)


@pytest.mark.integration
def test_the_workers_write_what_one_process_writes(result, tmp_path, monkeypatch):
    """plan.xlsx and plan.html's data block are made in forked workers where there is a second core
    (issue 23, round 6): every file is the one the writer makes in one process."""
    import os

    if (os.cpu_count() or 1) < 2:
        pytest.skip("one core: the writer makes no worker")
    write_plan(result, tmp_path / "forked")
    monkeypatch.setattr(os, "cpu_count", lambda: 1)
    write_plan(result, tmp_path / "alone")
    names = sorted(p.name for p in (tmp_path / "alone").iterdir())
    assert names == sorted(p.name for p in (tmp_path / "forked").iterdir())
    for name in names:
        if name != "manifest.json":
            assert (tmp_path / "forked" / name).read_bytes() == (tmp_path / "alone" / name).read_bytes(), name

"""The claim records of `wheelmaint reproduce` and their renderer, without running the model: every record resolves to
a findings function and a report section, criteria decide as stated, the claims table keeps one verdict per wear law,
and the template renders to Markdown and HTML."""

from __future__ import annotations

import inspect
import re
from dataclasses import dataclass
from pathlib import Path

import pandas as pd
import pytest
from typer.testing import CliRunner

from wheelmaint.cli.app import app
from wheelmaint.reproduce.claims import (
    CLAIMS_FILE,
    ClaimRecord,
    Criterion,
    Finding,
    claims_table,
    evaluate,
    load_claims,
    verdict_under,
)
from wheelmaint.reproduce.findings import FINDINGS
from wheelmaint.reproduce.report import TEMPLATE_FILE, markdown_to_html, render_template

STORED_CLAIMS = Path(__file__).parents[1] / "data" / "reproduce_claims_quick.csv"


@pytest.fixture(scope="module")
def records() -> list[ClaimRecord]:
    return load_claims()


def test_every_record_names_a_findings_function_its_arguments_fit(records):
    for record in records:
        assert record.compute in FINDINGS, record.id
        inspect.signature(FINDINGS[record.compute]).bind(None, None, **record.args)


def test_every_record_has_its_section_table_in_the_template(records):
    template = TEMPLATE_FILE.read_text(encoding="utf-8")
    for record in records:
        assert f"${{claims_{record.section}}}" in template, record.id


def test_records_are_those_of_the_stored_claim_table(records):
    stored = pd.read_csv(STORED_CLAIMS, keep_default_na=False)
    assert [r.id for r in records] == list(stored["id"])
    assert [r.claim for r in records] == list(stored["claim"])
    assert [("yes" if r.wear_law else "no") for r in records] == list(stored["depends_on_wear_law"])


def test_claims_and_template_name_no_path_outside_the_repository():
    for path in (CLAIMS_FILE, TEMPLATE_FILE):
        assert "../" not in path.read_text(encoding="utf-8"), path.name


@pytest.mark.parametrize(
    ("spec", "x", "agrees"),
    [
        ({"within": 0.02, "of": 0.6}, 0.619, True),
        ({"within": 0.02, "of": 0.6}, 0.621, False),
        ({"within": "BAND_EDGE_TOLERANCE", "of": 2.1}, 2.09, True),
        ({"at_most": "FREQUENCY_SPREAD_LIMIT"}, 0.005, True),
        ({"at_least": 10}, 9.99, False),
        ({"below": 0}, 0.0, False),
        ({"above": 0}, 1e-12, True),
        ({"holds": "it holds"}, True, True),
        ({"holds": "it holds"}, False, False),
    ],
)
def test_criteria_decide_as_stated(spec, x, agrees):
    assert Criterion.from_record(spec).agrees(x) is agrees


def test_unknown_criteria_and_thresholds_are_rejected():
    with pytest.raises(ValueError):
        Criterion.from_record({"roughly": 1.0})
    with pytest.raises(ValueError):
        Criterion.from_record({"at_most": "NO_SUCH_THRESHOLD"})


@dataclass
class _Run:
    laws: tuple[str, ...]


def _record(id: str, wear_law: bool, **kw) -> ClaimRecord:
    entry = {"id": id, "figure": "Fig. 0", "section": "s", "claim": f"claim {id}", "paper": "p", "compute": "f"}
    entry |= {"criterion": {"above": 0}, "wear_law": wear_law, "note": "note ${fact} under '${law}'"} | kw
    return ClaimRecord.from_mapping(entry)


def _value(run, law, **args) -> Finding:
    x = {None: 1.0, "paper": 2.0, "energy": -3.0}[law]
    return Finding(x, f"value {x:g}", facts={"fact": f"{x:g}"})


@pytest.mark.parametrize("laws", [("paper", "energy"), ("energy", "paper")])
def test_claims_table_holds_one_verdict_per_wear_law_and_the_headline_law_first(laws):
    records = [_record("a", wear_law=False), _record("b", wear_law=True, cause="paper")]
    table = claims_table(evaluate(records, _Run(laws), {"f": _value}), laws).set_index("id")
    assert table.loc["a", "verdict"] == "agrees" and table.loc["a", "verdict_energy"] == "n/a"
    assert table.loc["b", "verdict_paper"] == "agrees" and table.loc["b", "verdict_energy"] == "differs"
    assert table.loc["b", "verdict"] == table.loc["b", f"verdict_{laws[0]}"]
    assert table.loc["b", "cause_if_differs_energy"] == "paper" and table.loc["b", "cause_if_differs_paper"] == ""
    assert table.loc["b", "note_energy"] == "note -3 under 'energy'"
    assert list(verdict_under(table.reset_index(), "energy")) == ["agrees", "differs"]


def test_template_repeats_runs_of_law_blocks_per_law_and_fills_values():
    template = "<!-- header -->\n# ${title}\n\nA {law}.\n\nB {law}: ${x_{law}}.\n\nC."
    text = render_template({"title": "T", "x_paper": "1", "x_energy": "2"}, ("paper", "energy"), template)
    assert text == "# T\n\nA paper.\n\nB paper: 1.\n\nA energy.\n\nB energy: 2.\n\nC.\n"
    with pytest.raises(KeyError):
        render_template({}, ("paper",), "${missing}")


def test_markdown_becomes_html_with_embedded_figures_and_verdict_cells():
    markdown = (
        "# Title\n\nSome **bold** and `code`.\n\n- one\n  continued\n- two\n\n| claim | verdict |\n|---|---|\n"
        "| a \\| b's | differs |\n\n![Fig](f.png)\n*Caption.* Data: [f.csv](f.csv).\n\n```\nx  = 1\n```\n"
    )
    page = markdown_to_html(markdown, lambda name: b"PNG")
    assert "<h1>Title</h1>" in page and "<strong>bold</strong>" in page and "<code>code</code>" in page
    assert "<li>one continued</li><li>two</li>" in page
    assert "<td>a | b&#x27;s</td>" in page and '<td class="differs">differs</td>' in page
    assert 'src="data:image/png;base64,UE5H"' in page and '<a href="f.csv">f.csv</a>' in page
    assert "<pre>x  = 1</pre>" in page


def test_reproduce_rejects_an_unknown_wear_law():
    result = CliRunner().invoke(app, ["reproduce", "--out", "never-written", "--wear-law", "linear"])
    assert result.exit_code == 2
    assert re.search(r"paper|energy", result.output)

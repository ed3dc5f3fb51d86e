"""`wheelmaint reproduce --quick`: every claim carries a computed value and a verdict under each wear law, every
figure exists, and the claims and verdicts are those of the stored claim table."""

from __future__ import annotations

import math
import re
from html import escape
from pathlib import Path

import pandas as pd
import pytest

from wheelmaint.cli.app import main
from wheelmaint.laws.wear import WEAR_LAWS
from wheelmaint.reproduce.report import FIGURE_PATTERN

pytestmark = [pytest.mark.integration, pytest.mark.slow]  # the quick reproduction: about 40 s on 2 cores

#: The claim table of a --quick run: id, figure, claim text and the verdict under each wear law (no floating values:
#: they vary slightly across machines).
STORED_CLAIMS = Path(__file__).parents[1] / "data" / "reproduce_claims_quick.csv"
VERDICTS = {"agrees", "differs"}


@pytest.fixture(scope="module")
def quick_run(tmp_path_factory) -> Path:
    """One `reproduce --quick` run shared by the tests of this module (about 40 s on 2 cores)."""
    out = tmp_path_factory.mktemp("reproduce") / "paper"
    with pytest.raises(SystemExit) as exit_info:
        main(["reproduce", "--out", str(out), "--quick", "--workers", "2"])
    assert exit_info.value.code in (0, None)
    return out


def _claims(out: Path) -> pd.DataFrame:
    return pd.read_csv(out / "claims.csv", keep_default_na=False)


def test_quick_reproduction_computes_every_claim_and_writes_every_figure(quick_run):
    claims = _claims(quick_run)
    assert len(claims) >= 40
    assert set(claims["verdict"]) <= VERDICTS
    assert all(str(text).strip() for text in claims["wheelmaint"])
    assert all(math.isfinite(float(x)) for x in claims["wheelmaint_number"])

    report = (quick_run / "report.md").read_text(encoding="utf-8")
    figures = FIGURE_PATTERN.findall(report)
    data = re.findall(r"\]\(([^)]+\.csv)\)", report)
    assert len(figures) >= 20 and len(data) >= 20
    assert all((quick_run / name).is_file() for name in figures + data)

    html = (quick_run / "report.html").read_text(encoding="utf-8")
    assert html.count('src="data:image/png;base64,') == len(figures)
    shown = [
        c + (" [by construction]" if b == "yes" else "")
        for c, b in zip(claims["claim"], claims["by_construction"], strict=True)
    ]
    assert all(f"<td>{escape(claim)}</td>" in html for claim in shown)


def test_law_dependent_claims_carry_a_value_and_a_verdict_per_wear_law(quick_run):
    claims = _claims(quick_run)
    depends = claims["depends_on_wear_law"] == "yes"
    assert depends.any() and (~depends).any()
    for law in WEAR_LAWS:
        assert set(claims.loc[depends, f"verdict_{law}"]) <= VERDICTS
        assert all(math.isfinite(float(x)) for x in claims.loc[depends, f"wheelmaint_number_{law}"])
        assert set(claims.loc[~depends, f"verdict_{law}"]) == {"n/a"}
    # the headline columns are those of the default law, 'paper'
    assert (claims.loc[depends, "verdict"] == claims.loc[depends, "verdict_paper"]).all()


def test_quick_reproduction_has_the_stored_claims_and_verdicts(quick_run):
    stored = pd.read_csv(STORED_CLAIMS, keep_default_na=False)
    claims = _claims(quick_run)
    depends = claims["depends_on_wear_law"] == "yes"
    run = claims[["id", "figure", "claim", "depends_on_wear_law"]].copy()
    for law in WEAR_LAWS:
        run[f"verdict_{law}"] = claims[f"verdict_{law}"].where(depends, claims["verdict"])
    assert list(run["id"]) == list(stored["id"])
    pd.testing.assert_frame_equal(run.set_index("id"), stored.set_index("id"), check_dtype=False)

"""`wheelmaint reproduce --quick`: every claim carries a computed value and a verdict, every figure exists."""

from __future__ import annotations

import math
import re
from html import escape

import pandas as pd
import pytest

from wheelmaint.cli.app import main
from wheelmaint.reproduce.report import FIGURE_PATTERN


def test_quick_reproduction_computes_every_claim_and_writes_every_figure(tmp_path, capsys):
    out = tmp_path / "paper"
    with pytest.raises(SystemExit) as exit_info:
        main(["reproduce", "--out", str(out), "--quick", "--workers", "2"])
    assert exit_info.value.code in (0, None), capsys.readouterr().err

    claims = pd.read_csv(out / "claims.csv", keep_default_na=False)
    assert len(claims) >= 40
    assert set(claims["verdict"]) <= {"agrees", "differs"}
    assert all(str(text).strip() for text in claims["wheelmaint"])
    assert all(math.isfinite(float(x)) for x in claims["wheelmaint_number"])

    report = (out / "report.md").read_text(encoding="utf-8")
    figures = FIGURE_PATTERN.findall(report)
    data = re.findall(r"\]\(([^)]+\.csv)\)", report)
    assert len(figures) >= 20 and len(data) >= 20
    assert all((out / name).is_file() for name in figures + data)

    html = (out / "report.html").read_text(encoding="utf-8")
    assert html.count('src="data:image/png;base64,') == len(figures)
    assert all(f"<td>{escape(claim)}</td>" in html for claim in claims["claim"])

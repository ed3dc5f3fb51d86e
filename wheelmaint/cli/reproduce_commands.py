"""The reproduce command: the paper's figures and claims against the model."""

from __future__ import annotations

from typing import Annotated

import typer

from . import common
from .options import OutOption, WearLaw, WorkersOption
from .root import app

HeadlineWearLawOption = Annotated[
    WearLaw,
    typer.Option(
        "--wear-law",
        help="The wear law whose verdicts the summary counts and claims.csv's 'verdict' column holds: 'paper' "
        "(eq. 19 as printed, the default) or 'energy' (friction power Fy vry over the rolled area). Every claim that "
        "depends on the wear law is evaluated under both laws either way.",
        case_sensitive=False,
    ),
]


@app.command("reproduce")
def reproduce_command(
    out: OutOption,
    quick: Annotated[
        bool,
        typer.Option(
            "--quick",
            help="Coarser grids and 150 instead of 500 wear revolutions (under 2 minutes on 2 idle cores); "
            "every claim is still tested.",
        ),
    ] = False,
    workers: WorkersOption = None,
    wear_law: HeadlineWearLawOption = WearLaw.paper,
) -> None:
    """Reproduce Figures 3-10 of Dong & Cao (2024) and test every quantitative claim of the paper.

    Writes to --out: each figure as PNG with its data as CSV, claims.csv, report.md and report.html (figures
    embedded, opens offline). The report sets each claim (paper's value) against wheelmaint's computed value with a
    verdict, agrees or differs, under each wear law for the claims that depend on it, shows the arithmetic where the
    paper's numbers contradict each other, and lists the parameters and their calibration, package versions and the
    run time.
    """
    with common.handled_errors():
        from ..reproduce import reproduce

        common.require_workers(workers)
        description = "reproducing Dong & Cao (2024): simulations"
        result = common.with_progress(
            description, reproduce, out, quick=quick, workers=workers, wear_law=wear_law.value
        )
        counts = "; ".join(
            f"wear law '{law}'{' (headline)' if law == result.wear_law else ''}: "
            f"{result.count('agrees', law)} agree, {result.count('differs', law)} differ"
            for law in result.laws
        )
        common.console().print(
            f"{len(result.table)} claims, {counts}; {len(result.files)} files written to {out} in "
            f"{result.elapsed_s:.0f} s (open {out}/report.html)"
        )

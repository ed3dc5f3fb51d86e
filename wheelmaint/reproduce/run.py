"""Run the whole reproduction and write its report: measure, write data and figures, evaluate the claims, render."""

from __future__ import annotations

import os
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import pandas as pd

from .._parallel import default_workers
from ..analysis.stability import hopf_band
from ..analysis.timedomain import simulate
from ..errors import InputError, ModelError
from ..io.atomic import OutputDir
from ..io.tables import csv_text
from ..laws.wear import DEFAULT_WEAR_LAW, WEAR_LAWS
from ..parameters import VehicleParameters, load_vehicle
from ..wear.evolution import WearSettings
from .claims import AGREES, DIFFERS, claims_table, evaluate, load_claims, verdict_under
from .figures import FIGURE_FILES
from .findings import FINDINGS
from .jobs import Runner
from .measure import Measurements, calibrated_values, critical_damping_kNs, measure
from .plan import plan_for
from .report import LAW, RunInfo, markdown_to_html, render_template, report_values
from .tables import DATA_FILES

__all__ = ["reproduce", "ReproduceResult", "TITLE", "WEAR_PROFILE_POINTS", "WEAR_TIME_STEP_S"]

TITLE = "Dong & Cao (2024), Lubricants 12, 313, reproduced with wheelmaint"

#: Wear resolution of the reproduction: twice the package default grid (720 points), and the DOP853
#: kernel at a quarter of the package default step (4e-4 s), so that the figures resolve orders up to the
#: order-100 filter with margin. 1e-4 s instead of the earlier 1e-5 s (a step chosen for RK4, whose
#: one-sample-per-step booking needed it): the claims' verdicts are the same and their values within
#: 0.25 % of the 1e-5 s run, in a third of the time (docs/decisions.md, "Reproduction step").
WEAR_PROFILE_POINTS = 1440
WEAR_TIME_STEP_S = 1e-4


@dataclass(frozen=True)
class ReproduceResult:
    """What a run produced: the claims table, the files written, and how long it took."""

    out_dir: Path
    table: pd.DataFrame  # claims.csv: one row per claim, a value and a verdict per wear law
    files: list[Path]
    elapsed_s: float
    timings: list[tuple[str, float]]
    quick: bool
    wear_law: str  # the headline law of the summary and the verdict column

    @property
    def laws(self) -> tuple[str, ...]:
        """The wear laws the run evaluated, the headline law first."""
        return _laws(self.wear_law)

    def count(self, verdict: str, law: str | None = None) -> int:
        """Claims with ``verdict`` under wear law ``law`` (default: the headline law)."""
        return int((verdict_under(self.table, law or self.wear_law) == verdict).sum())

    @property
    def agreeing(self) -> int:
        return self.count(AGREES)

    @property
    def differing(self) -> int:
        return self.count(DIFFERS)


def _laws(headline: str) -> tuple[str, ...]:
    return (headline, *(law for law in WEAR_LAWS if law != headline))


def reproduce(
    out_dir: str | Path,
    quick: bool = False,
    workers: int | None = None,
    progress: Callable[[int, int], None] | None = None,
    vehicle: str | VehicleParameters = "crh3",
    wear_law: str = DEFAULT_WEAR_LAW,
) -> ReproduceResult:
    """Run the model for Figures 3-10 of the paper and write figures, data and the report to ``out_dir``.

    ``quick`` thins the grids and the wear revolutions (every claim is still tested). ``workers``
    processes run the simulations (default: all cores). ``progress(done, total)`` is called as
    simulation jobs finish. Every claim whose value depends on the wear law is evaluated under
    each law of :data:`~wheelmaint.laws.wear.WEAR_LAWS`; ``wear_law`` is the headline law, whose
    verdicts the summary counts and the ``verdict`` column of claims.csv holds. The report is
    published atomically: if the run fails, ``out_dir`` is left as it was.
    """
    start = time.perf_counter()
    if wear_law not in WEAR_LAWS:
        raise InputError(f"wear law must be one of {', '.join(WEAR_LAWS)}, got {wear_law!r}")
    params = load_vehicle(vehicle)
    workers = default_workers() if workers is None else int(workers)
    if workers < 1:
        raise InputError(f"workers must be at least 1, got {workers}")
    output = OutputDir(out_dir)  # checks the target before any work is done
    plan = plan_for(quick)
    records = load_claims()
    simulate(params, 50.0, 1e-3)  # load or compile the kernel once, before worker processes fork
    band = hopf_band(params)
    if band is None:
        raise ModelError(f"parameter set '{params.name}' has no Hopf band: there is no self-excited vibration to study")
    laws = _laws(wear_law)
    cy_crit = critical_damping_kNs(params, plan.parameter_beta)
    total = plan.total_tasks(calibrated_values(params), cy_crit, len(laws))
    settings = {
        law: WearSettings(profile_points=WEAR_PROFILE_POINTS, time_step_s=WEAR_TIME_STEP_S, wear_law=law)
        for law in laws
    }
    timings = [("set-up: parameters, kernel (compiled or loaded from cache), Hopf band", time.perf_counter() - start)]
    load_before = _load_average()
    with output as out, Runner(workers, total, progress) as runner:
        t0 = time.perf_counter()
        m = measure(params, plan, band, runner, settings)
        runner.finish()
        timings.append(
            (f"simulations ({runner.done} jobs: vibration, then wear under {len(laws)} laws)", time.perf_counter() - t0)
        )
        t0 = time.perf_counter()
        _write_data_and_figures(m, out)
        timings.append(("data files and figures", time.perf_counter() - t0))
        t0 = time.perf_counter()
        table = claims_table(evaluate(records, m, FINDINGS), laws)
        timings.append(("claims evaluated", time.perf_counter() - t0))
        elapsed = time.perf_counter() - start
        run = RunInfo(TITLE, workers, elapsed, timings, (load_before, _load_average()))
        _write_report(m, table, run, out)
    return ReproduceResult(Path(out_dir), table, list(out.written), elapsed, timings, quick, wear_law)


def _write_data_and_figures(m: Measurements, out: OutputDir) -> None:
    """Every CSV of tables.DATA_FILES and PNG of figures.FIGURE_FILES, once per wear law where the name says {law}."""
    for name, make in DATA_FILES.items():
        for law in m.laws if LAW in name else (m.headline_law,):
            out.write_text(name.replace(LAW, law), csv_text(make(m, law)))
    for name, draw in FIGURE_FILES.items():
        for law in m.laws if LAW in name else (m.headline_law,):
            draw(m, law, out.path(name.replace(LAW, law)))


def _write_report(m: Measurements, table: pd.DataFrame, run: RunInfo, out: OutputDir) -> None:
    from ..io.manifest import build_manifest, manifest_text

    markdown = render_template(report_values(m, table, run), m.laws)
    out.write_text("claims.csv", csv_text(table))
    out.write_text("report.md", markdown)
    out.write_text("report.html", markdown_to_html(markdown, lambda name: out.path(name).read_bytes()))
    manifest = build_manifest(
        m.vehicle,
        fixed_frequency_hz=m.band.frequency_at_peak_hz,
        frequency_source="model (eigenvalues)",
        extra={
            "mode": "quick" if m.plan.quick else "full",
            "headline_wear_law": m.headline_law,
            "wear_laws": list(m.laws),
            "workers": run.workers,
            "run_time_s": round(run.elapsed_s, 1),
        },
    )
    out.write_text("manifest.json", manifest_text(manifest))


def _load_average() -> float:
    try:
        return os.getloadavg()[0]
    except OSError:
        return float("nan")

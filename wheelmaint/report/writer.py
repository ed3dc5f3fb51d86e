"""Writing a fleet plan: risk.csv, plan.csv, windows.csv, visits.csv, turnings.csv, the life chart,
plan.html, plan.xlsx and a manifest, atomically."""

from __future__ import annotations

import os
from pathlib import Path

import pandas as pd

from .._stages import stage
from ..io.atomic import OutputDir
from ..io.manifest import build_manifest, manifest_text
from ..io.tables import csv_text
from ..planning.planner import Action, FleetPlan
from .chart_worker import ChartWorker, draw_life_chart

__all__ = ["write_plan", "manifest"]


def manifest(result: FleetPlan, command_line: list[str] | None = None) -> dict:
    """What produced a report: version, parameters and their hash, f2 and its source, the wear law,
    the speed profile and the input hashes."""
    fleet = result.fleet
    return build_manifest(
        fleet.vehicle,
        fixed_frequency_hz={f"{k:g} km/h": round(float(v), 6) for k, v in result.frequency_hz.items()},
        frequency_source=result.frequency_source,
        input_files=list(fleet.input_files),
        extra={
            "wear_law": result.wear_law,
            "fixed_frequency_belief": result.belief.source if result.belief else result.frequency_source,
            "speed_profiles": {f"{lv:g} km/h": fleet.profile_for(lv).as_dict() for lv in fleet.speed_levels_kmh},
            "growth_source": result.growth_source,
            "wheelsets": int(len(result.plan)),
            "notes": result.notes,
        },
        command_line=command_line,
    )


def write_plan(
    result: FleetPlan,
    out: str | Path | OutputDir,
    *,
    figure: bool = True,
    command_line: list[str] | None = None,
    outputs: tuple[str, ...] | None = None,
    chart: ChartWorker | None = None,
) -> list[Path]:
    """Write the report to ``out`` (all files or none, published as one set). Returns the paths of its files.

    ``out`` is a directory, or an :class:`~wheelmaint.io.atomic.OutputDir` already entered: the files are
    then staged in it and published when its block ends (after whatever else must succeed first).
    ``outputs`` chooses what is written (:data:`~wheelmaint.fleet.loader.OUTPUTS`: "csv" the seven
    CSVs, "html" plan.html, "xlsx" plan.xlsx, "png" life_chart.png; default the fleet's
    ``outputs``, all unless the fleet file says otherwise); manifest.json is always written.
    Beside the CSVs: plan.html (:mod:`wheelmaint.report.page`, with the life chart inline when
    ``figure``) and plan.xlsx (:mod:`wheelmaint.report.workbook`). ``chart``: a
    :class:`~wheelmaint.report.chart_worker.ChartWorker` started before the plan was made (the command's),
    which then draws the life chart (or is told there is none); without one, the chart's worker is
    started here.
    """
    chosen = set(result.fleet.outputs if outputs is None else outputs)
    if isinstance(out, OutputDir):
        _stage_plan(result, out, figure, command_line, chosen, chart)
        return [out.target / name for name in out.staged_names()]
    with OutputDir(out) as staged:
        _stage_plan(result, staged, figure, command_line, chosen, chart)
    return staged.written


def _stage_plan(
    result: FleetPlan,
    staged: OutputDir,
    figure: bool,
    command_line: list[str] | None,
    chosen: set[str],
    chart: ChartWorker | None,
) -> None:
    """Every chosen file of the report, into the staging directory of ``staged``. Where there is a second
    core, plan.xlsx and plan.html's data block (the two costliest pieces: at 100,000 wheelsets about
    11 M cells, and 40 MB of JSON to deflate) are made in forked worker processes (:func:`_fork`) while
    this one writes the CSVs; the life chart is drawn in a third (:class:`ChartWorker`, the command's
    started before planning, with matplotlib imported by then; about 1 s at 10,000 wheelsets, 3 s at
    100,000); the page is then put together here around its block and the chart."""
    dialect = result.fleet.csv_dialect
    workers: dict[str, tuple] = {}
    wants_chart = bool(figure and chosen & {"png", "html"})
    try:
        if chart is not None and not wants_chart:
            chart.cancel()
            chart = None
        elif wants_chart and chart is None:
            chart = ChartWorker.start()
        if chart is not None:
            chart.draw(chart_inputs(result), staged.path("life_chart.png"))
        if (os.cpu_count() or 1) > 1:
            if "xlsx" in chosen:
                workers["plan.xlsx"] = _fork("plan.xlsx", _write_workbook, result, staged.path("plan.xlsx"))
            if "html" in chosen:
                workers["plan.html"] = _fork("plan.html's data block", _page_block, result)
        _stage_files(result, staged, figure, command_line, chosen, dialect, workers, chart)
        if "plan.xlsx" in workers:
            with stage("plan.xlsx (waiting)"):
                _join(workers.pop("plan.xlsx"))
        elif "xlsx" in chosen:
            _write_workbook(result, staged.path("plan.xlsx"))
    except BaseException:
        for process, _ in workers.values():
            process.kill()
            process.join()
        if chart is not None:
            chart.kill()
        raise


def _write_workbook(result: FleetPlan, path: Path) -> None:
    """plan.xlsx (:mod:`wheelmaint.report.workbook`) to ``path``."""
    from .workbook import plan_workbook

    with stage("plan.xlsx"):
        path.write_bytes(plan_workbook(result))


def _page_block(result: FleetPlan) -> tuple[dict, str]:
    """plan.html's data and data block (:func:`wheelmaint.report.page_data.page_block`)."""
    from .page import STATIC_ROWS
    from .page_data import page_block

    with stage("plan.html (data block)"):
        return page_block(result, head=STATIC_ROWS)


def _fork(what: str, function, *args):
    """Run ``function(*args)`` in a forked process (the child shares the plan, copy-on-write, unpickled).
    Returns (process, the end of the pipe its outcome comes through): :func:`_join` waits for it."""
    import multiprocessing

    context = multiprocessing.get_context("fork")
    reader, writer = context.Pipe(duplex=False)
    process = context.Process(target=_worker, args=(what, function, args, writer), daemon=True)
    process.start()
    writer.close()
    return process, (what, reader)


def _worker(what: str, function, args: tuple, outcome) -> None:
    """In the worker: run ``function(*args)``, then send (True, its value), or (False, the exception that
    stopped it)."""
    try:
        value = function(*args)
        outcome.send((True, value))
    except BaseException as exc:  # sent to the parent, which raises it (an interrupt included)
        try:
            outcome.send((False, exc))
        except Exception:  # an exception that does not pickle
            outcome.send((False, RuntimeError(f"writing {what} failed: {type(exc).__name__}: {exc}")))
    finally:
        outcome.close()


def _join(worker: tuple):
    """Wait for a worker of :func:`_fork`; its function's value, or raise what stopped it."""
    process, (what, outcome) = worker
    try:
        done, value = outcome.recv()
    except EOFError:  # the worker died without a word (killed, out of memory)
        done, value = False, RuntimeError(f"writing {what} failed: its worker process ended without a result")
    finally:
        outcome.close()
    process.join()
    if not done:
        raise value
    return value


def _stage_files(
    result: FleetPlan,
    staged: OutputDir,
    figure: bool,
    command_line: list[str] | None,
    chosen: set[str],
    dialect: str,
    workers: dict[str, tuple],
    chart: ChartWorker | None,
) -> None:
    """The CSVs, manifest.json, the life chart and plan.html into the staging directory (plan.html's data
    block from its worker in ``workers``, if it has one; the chart from ``chart``, if there is one)."""
    if "csv" in chosen:
        for name, table in (
            ("plan.csv", result.plan),
            ("risk.csv", result.risk),
            ("windows.csv", result.windows),
            ("trainsets.csv", result.trainsets),
            ("visits.csv", result.visits),
            ("turnings.csv", result.turnings),
            ("value.csv", result.value),
        ):
            if len(table.columns):
                with stage(name):
                    staged.write_text(name, csv_text(table, dialect=dialect))
    with stage("manifest.json"):
        staged.write_text("manifest.json", manifest_text(manifest(result, command_line)))
    png = None
    if figure and chosen & {"png", "html"}:  # the page inlines the chart
        if chart is not None:
            with stage("life_chart.png (waiting)"):
                png = chart.result()
        else:
            png = _life_chart(result, staged.path("life_chart.png"))
        if "png" not in chosen:
            staged.path("life_chart.png").unlink()
    pareto = _pareto(result, staged, chosen) if figure else None  # issue 25
    if "html" in chosen:
        from .page import plan_html

        block = None
        if "plan.html" in workers:
            with stage("plan.html (waiting)"):
                block = _join(workers.pop("plan.html"))
        with stage("plan.html"):
            staged.write_text("plan.html", plan_html(result, chart_png=png, pareto_png=pareto, block=block))


def _pareto(result: FleetPlan, staged: OutputDir, chosen: set[str]) -> bytes | None:
    """pareto.png (``planning/pareto.py``) where the fleet's policy is optimal; its bytes for the page."""
    if result.fleet.policy != "optimal" or not chosen & {"png", "html"} or not result.evaluations:
        return None
    from ..planning.pareto import fronts_of
    from ..plots import plot_pareto_front

    with stage("pareto.png"):
        plot_pareto_front(fronts_of(result), staged.path("pareto.png"))
    data = staged.path("pareto.png").read_bytes()
    if "png" not in chosen:
        staged.path("pareto.png").unlink()
    return data


def chart_inputs(result: FleetPlan) -> tuple:
    """The life chart's inputs for :func:`~wheelmaint.report.chart_worker.draw_life_chart`: (windows,
    one row per wheelset, new and worn-out diameters [mm]). Each wheelset is drawn at the level the plan
    gives its trainset; at its level now where the plan gives none (a trainset whose wheelsets are all
    replaced)."""
    plan = result.plan
    points = pd.DataFrame(
        {
            "wheelset_id": plan["wheelset_id"].to_numpy(),
            "trainset": plan["trainset"].to_numpy(),
            "speed_kmh": plan["recommended_speed_kmh"].fillna(plan["current_speed_kmh"]).to_numpy(),
            "diameter_mm": plan["diameter_mm"].to_numpy(),
            "action": result.actions.to_numpy(),
            "flagged": (plan["recommended_action"] != Action.KEEP).to_numpy()
            | (plan["current_risk"] == "high").to_numpy(),
        }
    )
    return result.windows, points, result.fleet.new_diameter_mm, result.fleet.limit_diameter_mm


def _life_chart(result: FleetPlan, path: Path) -> bytes:
    """Draw the life chart of ``result`` to ``path`` in this process; returns the PNG."""
    return draw_life_chart(chart_inputs(result), path)

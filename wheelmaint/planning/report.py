"""Writing a fleet plan: risk.csv, plan.csv, windows.csv, visits.csv, turnings.csv, the life chart,
plan.html, plan.xlsx and a manifest, atomically."""

from __future__ import annotations

from pathlib import Path

from ..io.atomic import OutputDir
from ..io.manifest import build_manifest, manifest_text
from ..io.tables import csv_text
from .planner import FleetPlan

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
    result: FleetPlan, out: str | Path, *, figure: bool = True, command_line: list[str] | None = None
) -> list[Path]:
    """Write the report to ``out`` (all files or none). Returns the written paths.

    Beside the CSVs: plan.html (:mod:`wheelmaint.planning.html`, with the life chart inline when
    ``figure``) and plan.xlsx (:mod:`wheelmaint.planning.workbook`).
    """
    dialect = result.fleet.csv_dialect
    with OutputDir(out) as staged:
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
                staged.write_text(name, csv_text(table, dialect=dialect))
        staged.write_text("manifest.json", manifest_text(manifest(result, command_line)))
        if figure:
            from ..plots import plot_life_chart

            plan = result.plan
            points = plan.rename(columns={"current_speed_kmh": "speed_kmh", "recommended_action": "action"})[
                ["wheelset_id", "speed_kmh", "diameter_mm", "action"]
            ].assign(
                flagged=(plan["recommended_action"] != "keep").to_numpy() | (plan["current_risk"] == "high").to_numpy()
            )
            plot_life_chart(
                result.windows,
                staged.path("life_chart.png"),
                result.fleet.new_diameter_mm,
                result.fleet.limit_diameter_mm,
                fleet=points,
            )
        _write_page_and_workbook(result, staged, figure)
    return staged.written


def _write_page_and_workbook(result: FleetPlan, staged: OutputDir, figure: bool) -> None:
    """plan.html (the life chart inline, if drawn) and plan.xlsx, into the staged report."""
    from .html import plan_html
    from .workbook import plan_workbook

    chart = staged.path("life_chart.png").read_bytes() if figure else None
    staged.write_text("plan.html", plan_html(result, chart_png=chart))
    staged.write_bytes("plan.xlsx", plan_workbook(result))

"""Writing a fleet plan: risk.csv, plan.csv, windows.csv, the life chart and a manifest, atomically."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np

from .. import __version__
from ..io.atomic import OutputDir
from ..io.tables import csv_text
from .planner import FleetPlan

__all__ = ["write_plan", "manifest"]


def manifest(result: FleetPlan, command_line: list[str] | None = None) -> dict:
    """What produced a report: version, parameters and their hash, f2 and its source, input hashes."""
    vehicle = result.fleet.vehicle
    return {
        "wheelmaint_version": __version__,
        "command_line": list(sys.argv if command_line is None else command_line),
        "vehicle": vehicle.name,
        "parameter_set_hash": vehicle.digest(),
        "parameters": vehicle.yaml_values(),
        "fixed_frequency_hz": {f"{k:g} km/h": round(float(v), 6) for k, v in result.frequency_hz.items()},
        "fixed_frequency_source": result.frequency_source,
        "speed_variation_kmh": result.fleet.speed_variation_kmh,
        "input_files_sha256": result.fleet.input_hashes,
        "wheelsets": int(len(result.plan)),
    }


def write_plan(result: FleetPlan, out: str | Path, *, figure: bool = True,
               command_line: list[str] | None = None) -> list[Path]:
    """Write the report to ``out`` (all files or none). Returns the written paths."""
    with OutputDir(out) as staged:
        staged.write_text("risk.csv", csv_text(result.risk))
        staged.write_text("plan.csv", csv_text(result.plan))
        staged.write_text("windows.csv", csv_text(result.windows))
        staged.write_text("manifest.json", json.dumps(manifest(result, command_line), indent=2, sort_keys=True) + "\n")
        if figure:
            from ..plots import plot_life_chart

            fleet_points = result.plan.rename(columns={"current_speed_kmh": "speed_kmh", "recommended_action": "action"})[
                ["speed_kmh", "diameter_mm", "action"]]
            plot_life_chart(result.windows, staged.path("life_chart.png"), result.fleet.new_diameter_mm,
                            result.fleet.limit_diameter_mm, fleet=fleet_points)
    return staged.written

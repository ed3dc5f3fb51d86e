"""wheelmaint: wheel polygon risk and reprofiling planning from a wheel-rail self-excited
vibration model (Dong & Cao, Lubricants 2024, 12, 313).

The public API is imported lazily so that ``import wheelmaint`` (and the CLI's ``--help``) stays
fast; heavy modules (numba kernels, scipy) load on first use.
"""

from __future__ import annotations

import importlib

__version__ = "0.2.0"

#: The public API, by the module that defines each name. Planner scripts use these; everything else
#: stays in its module (a test locks this list).
_API = {
    # errors
    "InputError": "errors",
    "ModelError": "errors",
    # vehicles
    "VehicleParameters": "parameters",
    "load_vehicle": "parameters",
    "list_presets": "parameters",
    # fleets and plans
    "Fleet": "fleet.loader",
    "load_fleet": "fleet.loader",
    "FleetPlan": "planning.planner",
    "plan_fleet": "planning.planner",
    "write_plan": "report.writer",
    "write_csv": "io.tables",
    "compute_windows": "planning.planner",
    "CurveSource": "planning.curve_source",
    "SpeedProfile": "fleet.speed",
    "RiskThresholds": "fleet.defaults",
    # roundness measurements and the f2 fit
    "Measurements": "calibration.measurements",
    "read_measurements": "calibration.measurements",
    "FrequencyFit": "calibration.fitting",
    "fit_frequency": "calibration.fitting",
    "synthetic_campaign": "calibration.campaign",
    "write_measurements": "calibration.campaign",
    # the model: frequency, band, growth
    "FixedFrequency": "analysis.frequency",
    "fixed_frequency": "analysis.frequency",
    "HopfBand": "analysis.stability",
    "hopf_band": "analysis.stability",
    "GrowthCurve": "wear.curves",
    "GrowthAtlas": "atlas.store",
    "load_atlas": "atlas.store",
    "RiskMap": "planning.riskmap",
    "risk_map": "planning.riskmap",
    # wear runs
    "Stage": "wear.evolution",
    "WearSettings": "wear.evolution",
    "WearResult": "wear.evolution",
    "run_wear": "wear.evolution",
}

__all__ = sorted(_API) + ["__version__"]


def __getattr__(name: str):
    module = _API.get(name)
    if module is None:
        raise AttributeError(f"module 'wheelmaint' has no attribute {name!r}")
    value = getattr(importlib.import_module(f".{module}", __name__), name)
    globals()[name] = value
    return value


def __dir__():
    return __all__

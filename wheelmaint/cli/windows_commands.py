"""The commands on where polygons grow: windows (over the wheel life, per speed level) and risk-map
(over speed x diameter)."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any

import typer

from ..errors import require_nonnegative, require_positive
from ..fleet.defaults import LIMIT_DIAMETER_MM, NEW_DIAMETER_MM, RADIUS_LOSS_MM_PER_10K_KM, SPEED_VARIATION_KMH
from ..fleet.defaults import RiskThresholds as _Thresholds
from . import common
from .options import (
    AtlasOption,
    FixedFrequencyOption,
    JsonOption,
    OutOption,
    SetOption,
    SpeedVariationOption,
    VehicleOption,
    WearLaw,
    WearLawOption,
    WearRateOption,
    WorkersOption,
    atlas_choice,
)
from .root import app

if TYPE_CHECKING:
    from ..parameters import VehicleParameters
    from ..planning.riskmap import RiskMap
    from ..planning.windows_study import WindowsSettings, WindowsStudy

DEFAULT_THRESHOLDS = _Thresholds()

# --- the windows command's options ---------------------------------------------------------------

FixedFrequencySdOption = Annotated[
    float | None,
    typer.Option(
        "--fixed-frequency-sd-hz",
        help="Standard deviation of f2 [Hz]: 0 with --fixed-frequency-hz unless given; without a measured f2 "
        "the model's f2 carries a 1 % uncertainty, as in a plan. The windows are then where high-risk growth "
        "is at least --high-probability likely.",
    ),
]
HighProbabilityOption = Annotated[
    float,
    typer.Option(
        "--high-probability", help="Probability from which a diameter is in a window (risk.high_probability)."
    ),
]
ThresholdOption = Annotated[
    float,
    typer.Option(
        "--threshold-efolds-per-mm",
        help="Growth above which a diameter is inside a window [e-folds per mm of radial wear] (a plan's "
        "risk.medium_efolds_per_mm).",
    ),
]
HighRiskOption = Annotated[
    float,
    typer.Option(
        "--high-risk-efolds-per-mm",
        help="Peak growth from which a window is high risk [e-folds per mm] (risk.high_efolds_per_mm).",
    ),
]
SensitivityOption = Annotated[
    bool,
    typer.Option(
        "--sensitivity/--no-sensitivity",
        help="Also write window_sensitivity.csv: the window edges under both wear laws for speed variations "
        "of 0, 0.5, 1, 2 and 3 km/h (measures the other law too).",
    ),
]
CompareVehicleOption = Annotated[
    list[str] | None,
    typer.Option(
        "--compare-vehicle",
        help="Also compute the windows under another parameter set (preset or vehicle YAML, repeatable), e.g. "
        "crh3-modal, the other reading of the lateral modal mass; writes windows_by_reading.csv and prints the "
        "windows side by side. Curves from its shipped atlas, measured otherwise.",
    ),
]


@app.command()
def windows(
    out: OutOption,
    speed_kmh: Annotated[
        list[float], typer.Option("--speed-kmh", help="Speed levels [km/h], e.g. --speed-kmh 300 250.")
    ],
    fixed_frequency_hz: FixedFrequencyOption = None,
    fixed_frequency_sd_hz: FixedFrequencySdOption = None,
    high_probability: HighProbabilityOption = DEFAULT_THRESHOLDS.high_probability,
    speed_variation_kmh: SpeedVariationOption = SPEED_VARIATION_KMH,
    wear_law: WearLawOption = WearLaw.paper,
    wear_rate_mm_per_10k_km: WearRateOption = RADIUS_LOSS_MM_PER_10K_KM,
    new_diameter_mm: Annotated[
        float, typer.Option("--new-diameter-mm", help="Diameter of a new wheel [mm].")
    ] = NEW_DIAMETER_MM,
    limit_diameter_mm: Annotated[
        float, typer.Option("--limit-diameter-mm", help="Worn-out limit diameter [mm].")
    ] = LIMIT_DIAMETER_MM,
    threshold_efolds_per_mm: ThresholdOption = DEFAULT_THRESHOLDS.medium_efolds_per_mm,
    high_risk_efolds_per_mm: HighRiskOption = DEFAULT_THRESHOLDS.high_efolds_per_mm,
    sensitivity: SensitivityOption = True,
    atlas: AtlasOption = "shipped",
    workers: WorkersOption = None,
    vehicle: VehicleOption = "crh3",
    sets: SetOption = None,
    compare_vehicle: CompareVehicleOption = None,
    json_out: JsonOption = False,
) -> None:
    """Integer-division windows over the wheel life, for every order family (n, 2n, 3n) at each speed level.

    For each level: every order of the life with its centre diameter, the window (from/to, mm) where the model
    says a polygon grows, its peak growth and risk, and the km natural wear needs to carry a wheel through. The
    window width comes from the model: polygon growth against detuning, measured with wear feedback, averaged over
    the speed variation. Writes windows.csv, window_sensitivity.csv (how the edges move with the speed variation and
    the wear law), growth_vs_detuning.csv, life_chart.png and growth_vs_detuning.png. Model runs are cached, so a
    repeated run is instant. The defaults are a plan's defaults, so this windows.csv and a plan's agree.
    """
    with common.handled_errors():
        _check_windows_options(
            speed_kmh,
            fixed_frequency_hz=fixed_frequency_hz,
            wear_rate_mm_per_10k_km=wear_rate_mm_per_10k_km,
            new_diameter_mm=new_diameter_mm,
            limit_diameter_mm=limit_diameter_mm,
            speed_variation_kmh=speed_variation_kmh,
            threshold_efolds_per_mm=threshold_efolds_per_mm,
            high_risk_efolds_per_mm=high_risk_efolds_per_mm,
        )
        common.require_workers(workers)
        params, *others = _compared_vehicles(vehicle, compare_vehicle or [], sets)
        from ..fleet.speed import SpeedProfile
        from ..planning.windows_study import WindowsSettings, windows_study

        settings = WindowsSettings(
            profile=SpeedProfile.uniform(speed_variation_kmh),
            thresholds=_Thresholds(
                high_efolds_per_mm=high_risk_efolds_per_mm,
                medium_efolds_per_mm=threshold_efolds_per_mm,
                high_probability=high_probability,
            ),
            new_diameter_mm=new_diameter_mm,
            limit_diameter_mm=limit_diameter_mm,
            radial_wear_mm_per_10k_km=wear_rate_mm_per_10k_km,
            wear_law=str(wear_law),
            fixed_frequency_hz=fixed_frequency_hz,
            fixed_frequency_sd_hz=fixed_frequency_sd_hz,
        )
        with common.curve_source("measuring growth against detuning", atlas_choice(atlas), workers) as source:
            study = windows_study(params, speed_kmh, settings, sensitivity=sensitivity, compare=others, source=source)
        manifest = _windows_manifest(study, params, settings, sensitivity)
        _write_windows_outputs(study, out, settings, json_out, manifest)


def _windows_manifest(
    study: WindowsStudy,
    params: VehicleParameters,
    settings: WindowsSettings,
    sensitivity: bool,
) -> dict[str, Any]:
    """What manifest.json of the windows command records: the vehicle, f2 and its source, the settings."""
    return {
        "vehicle": params,
        **_frequency_fields(settings.fixed_frequency_hz, study.curves),
        "extra": {
            "wear_law": settings.wear_law,
            "speed_profile": settings.profile.as_dict(),
            "growth_source": study.growth_source,
            "fixed_frequency": study.belief.source,
            **({"sensitivity": True} if sensitivity else {}),
        },
    }


def _check_windows_options(
    speed_kmh: list[float],
    *,
    fixed_frequency_hz: float | None,
    wear_rate_mm_per_10k_km: float,
    new_diameter_mm: float,
    limit_diameter_mm: float,
    speed_variation_kmh: float,
    threshold_efolds_per_mm: float,
    high_risk_efolds_per_mm: float,
) -> None:
    """Refuse (:class:`~wheelmaint.errors.InputError`, naming the option) what the windows command cannot use."""
    from ..errors import InputError

    for name, value in (
        ("--fixed-frequency-hz", fixed_frequency_hz),
        ("--wear-rate-mm-per-10k-km", wear_rate_mm_per_10k_km),
        ("--new-diameter-mm", new_diameter_mm),
        ("--limit-diameter-mm", limit_diameter_mm),
    ):
        require_positive(name, value)
    for v in speed_kmh:
        require_positive("--speed-kmh", v)
    if not limit_diameter_mm < new_diameter_mm:
        raise InputError(
            f"--limit-diameter-mm ({limit_diameter_mm:g}) must be below --new-diameter-mm ({new_diameter_mm:g})"
        )
    require_nonnegative("--speed-variation-kmh", speed_variation_kmh)
    if threshold_efolds_per_mm > high_risk_efolds_per_mm:
        raise InputError("--threshold-efolds-per-mm must not exceed --high-risk-efolds-per-mm")


def _compared_vehicles(vehicle: str, others: list[str], sets: list[str] | None) -> list[VehicleParameters]:
    """The parameter set of ``--vehicle`` and then each ``--compare-vehicle`` one (each at most once)."""
    from ..errors import InputError

    compared = [common.load_vehicle_with_overrides(vehicle, sets)]
    for other_name in others:
        other = common.load_vehicle_with_overrides(other_name, sets)
        if other.name in {v.name for v in compared}:
            raise InputError(f"--compare-vehicle {other_name}: '{other.name}' is already in the comparison")
        compared.append(other)
    return compared


def _curve_table(curves):
    """The growth curves behind the windows, one row per point. A curve read from the atlas (possibly
    interpolated between its grid speeds) has no single measurement per point: its measurement columns
    are empty and ``source`` says so."""
    import pandas as pd

    rows = []
    for c in curves:
        base = {"speed_kmh": c.speed_kmh, "wear_law": c.wear_law, "family": c.family, "source": c.source}
        if c.points:
            rows += [
                {
                    **base,
                    "order": p.order,
                    "diameter_mm": p.diameter_m * 1e3,
                    "detuning": p.detuning,
                    "growth_efolds_per_mm": p.efolds_per_mm,
                    "seed_free_accumulation_um_per_mm": p.seed_free_um_per_mm,
                    "measuring_revolutions": p.revolutions,
                    "measuring_radial_wear_um": p.radial_wear_um,
                }
                for p in c.points
            ]
        else:
            rows += [
                {**base, "order": c.order, "detuning": float(d), "growth_efolds_per_mm": float(g)}
                for d, g in zip(c.detunings, c.efolds_per_mm, strict=True)
            ]
    columns = [
        "speed_kmh",
        "wear_law",
        "family",
        "order",
        "diameter_mm",
        "detuning",
        "growth_efolds_per_mm",
        "seed_free_accumulation_um_per_mm",
        "measuring_revolutions",
        "measuring_radial_wear_um",
        "source",
    ]
    return pd.DataFrame(rows, columns=columns)


def _write_windows_outputs(
    study: WindowsStudy,
    out: Path,
    settings: WindowsSettings,
    json_out: bool,
    manifest: dict[str, Any],
) -> None:
    table, sensitivity, by_reading, curves = study.table, study.sensitivity, study.by_reading, study.curves
    profile = settings.profile
    from ..io.tables import csv_text, records
    from ..plots import plot_growth_curves, plot_life_chart

    with common.report(out, manifest.pop("vehicle"), **manifest) as staged:
        staged.write_text("windows.csv", csv_text(table))
        if sensitivity is not None:
            staged.write_text("window_sensitivity.csv", csv_text(sensitivity))
        if by_reading is not None:
            staged.write_text("windows_by_reading.csv", csv_text(by_reading))
        staged.write_text("growth_vs_detuning.csv", csv_text(_curve_table(curves)))
        plot_life_chart(table, staged.path("life_chart.png"), settings.new_diameter_mm, settings.limit_diameter_mm)
        plot_growth_curves(curves, staged.path("growth_vs_detuning.png"), profile)
    if json_out:
        payload = {
            "wear_law": manifest["extra"]["wear_law"],
            "speed_profile": profile.as_dict(),
            "windows": records(table),
            "files": [str(p) for p in staged.written],
        }
        if sensitivity is not None:
            payload["sensitivity"] = records(sensitivity)
        if by_reading is not None:
            payload["windows_by_reading"] = records(by_reading)
        common.print_json(payload)
        return
    from rich.markup import escape
    from rich.table import Table

    from ..wear.curves import family_name

    view = Table(
        title=f"Risk windows over the wheel life (wear law '{manifest['extra']['wear_law']}', {profile.label}, "
        f"{manifest['extra']['fixed_frequency']})"
    )
    for column in ("speed [km/h]", "family", "order", "window [mm]", "peak [e-folds/mm]", "risk", "km to wear through"):
        view.add_column(escape(column))
    for _, w in table.iterrows():
        view.add_row(
            f"{w['speed_kmh']:g}",
            family_name(w["family"]),
            str(int(w["order"])),
            f"{w['window_from_mm']:.2f} - {w['window_to_mm']:.2f}",
            f"{w['peak_growth_efolds_per_mm']:.3g}",
            str(w["risk"]),
            f"{w['km_to_wear_through']:,.0f}",
        )
    c = common.console()
    c.print(view)
    if table.empty:
        c.print("no window: nowhere over the life is polygon growth likely enough")
    if by_reading is not None:
        c.print(_readings_view(by_reading))
    if "sensitivity" in manifest["extra"]:
        c.print("window_sensitivity.csv: the edges at f2 known exactly, both wear laws, +-0 to 3 km/h")
    c.print(f"growth curves: {manifest['extra']['growth_source']}")
    common.print_written(staged.written, out)


def _readings_view(by_reading):
    """The windows of each parameter set side by side: one row per level, family and order."""
    from rich.markup import escape
    from rich.table import Table

    from ..wear.curves import family_name

    names = list(dict.fromkeys(by_reading.sort_values("reading_rank", kind="stable")["vehicle"]))
    masses = dict(zip(by_reading["vehicle"], by_reading["lateral_modal_mass_kg"], strict=True))
    view = Table(title=escape("Windows under each reading of the lateral modal mass (window [mm] (width [mm]) risk)"))
    for column in ("speed [km/h]", "family", "order", *(f"{n} ({masses[n]:g} kg)" for n in names)):
        view.add_column(escape(column))
    for (speed, family, order), rows in by_reading.groupby(["speed_kmh", "family", "order"], sort=False):
        cells = []
        for n in names:
            mine = rows[rows["vehicle"] == n]
            cells.append(
                "; ".join(
                    f"{r.window_from_mm:.1f}-{r.window_to_mm:.1f} ({r.window_width_mm:.1f}) {r.risk}"
                    for r in mine.itertuples()
                )
                or "-"
            )
        view.add_row(f"{speed:g}", family_name(int(family)), str(int(order)), *cells)
    return view


RiskMapStepOption = Annotated[
    float,
    typer.Option(
        "--step-mm",
        help="Diameter step [mm]; windows are fractions of a mm wide, so keep it fine (it costs nothing: "
        "the model runs once per speed).",
    ),
]
RiskMapSpeedsOption = Annotated[
    int,
    typer.Option(
        "--speeds", help="Number of speeds from --from-kmh to --to-kmh (each costs one model curve, ~15 s cold)."
    ),
]


@app.command("risk-map")
def risk_map_command(
    out: OutOption,
    from_kmh: Annotated[float, typer.Option("--from-kmh", help="Lowest speed [km/h].")] = 200.0,
    to_kmh: Annotated[float, typer.Option("--to-kmh", help="Highest speed [km/h].")] = 350.0,
    speeds: RiskMapSpeedsOption = 4,
    from_mm: Annotated[float, typer.Option("--from-mm", help="Smallest diameter [mm].")] = 830.0,
    to_mm: Annotated[float, typer.Option("--to-mm", help="Largest diameter [mm].")] = 920.0,
    step_mm: RiskMapStepOption = 0.1,
    fixed_frequency_hz: FixedFrequencyOption = None,
    speed_variation_kmh: SpeedVariationOption = SPEED_VARIATION_KMH,
    wear_law: WearLawOption = WearLaw.paper,
    atlas: AtlasOption = "shipped",
    workers: WorkersOption = None,
    vehicle: VehicleOption = "crh3",
    sets: SetOption = None,
    json_out: JsonOption = False,
) -> None:
    """Polygon growth over speed x diameter: a heat map with the integer-order lines and the Hopf band.

    The growth-against-detuning curve is measured from the model at each speed (in parallel, cached on disk by
    parameter set, so a repeated run is instant) and read off at every diameter. Writes risk_map.csv and risk_map.png.
    """
    with common.handled_errors():
        from ..fleet.speed import SpeedProfile
        from ..planning.riskmap import risk_map, risk_map_grid
        from ..wear.growth import GrowthSettings

        speed_grid, diameters = risk_map_grid(from_kmh, to_kmh, speeds, from_mm, to_mm, step_mm)
        require_positive("--fixed-frequency-hz", fixed_frequency_hz)
        require_nonnegative("--speed-variation-kmh", speed_variation_kmh)
        common.require_workers(workers)
        params = common.load_vehicle_with_overrides(vehicle, sets)
        with common.curve_source("measuring growth against detuning", atlas_choice(atlas), workers) as source:
            result = risk_map(
                params,
                speed_grid,
                diameters,
                fixed_frequency_hz=fixed_frequency_hz,
                profile=SpeedProfile.uniform(speed_variation_kmh),
                settings=GrowthSettings(wear_law=str(wear_law)),
                source=source,
            )
        manifest = {"wear_law": str(wear_law), "speed_variation_kmh": speed_variation_kmh}
        written = _write_risk_map(result, out, manifest)
        if json_out:
            resolution = {"speeds": int(speeds), "diameters": int(diameters.size)}
            common.print_json({"wear_law": str(wear_law), "resolution": resolution, "files": [str(p) for p in written]})
            return
        common.console().print(
            f"risk map over {speeds} speeds x {diameters.size} diameters; wrote {len(written)} files to {out}"
        )


def _write_risk_map(result: RiskMap, out: Path, settings: dict[str, Any]) -> list[Path]:
    """risk_map.csv, risk_map.png and manifest.json (f2 and its source, ``settings``, the curves' source)."""
    from ..io.tables import csv_text
    from ..plots import plot_risk_map

    with common.report(
        out,
        result.vehicle,
        **_frequency_fields(result.fixed_frequency_hz, result.curves),
        extra={**settings, "growth_source": result.growth_source},
    ) as staged:
        staged.write_text("risk_map.csv", csv_text(result.table))
        plot_risk_map(result.table, staged.path("risk_map.png"), result.band, result.order_lines())
    return staged.written


def _frequency_fields(fixed_frequency_hz: float | None, curves) -> dict[str, Any]:
    """manifest.json's f2 and its source: the measured one, or the model's at each speed (family 1 curves)."""
    return {
        "fixed_frequency_hz": fixed_frequency_hz
        or {f"{c.speed_kmh:g} km/h": c.model_frequency_hz for c in curves if c.family == 1},
        "frequency_source": "measured" if fixed_frequency_hz else "model",
    }

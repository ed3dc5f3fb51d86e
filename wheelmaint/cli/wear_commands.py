"""Commands on wear and windows: wear, windows, risk-map."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any

import typer

from ..fleet.defaults import LIMIT_DIAMETER_MM, NEW_DIAMETER_MM, RADIUS_LOSS_MM_PER_10K_KM, SPEED_VARIATION_KMH
from ..fleet.defaults import RiskThresholds as _Thresholds
from ..units import kmh_to_ms
from .common import (
    AtlasOption,
    JsonOption,
    OutOption,
    SetOption,
    VehicleOption,
    WearLaw,
    WearLawOption,
    atlas_choice,
    console,
    handled_errors,
    load_vehicle_with_overrides,
    print_json,
    progress_bar,
    require_positive,
    write_manifest,
)
from .root import app

if TYPE_CHECKING:
    from ..fleet.speed import SpeedProfile
    from ..parameters import VehicleParameters
    from ..planning.windows_study import WindowsStudy

FixedFrequencyOption = Annotated[
    float | None,
    typer.Option(
        "--fixed-frequency-hz",
        help="A measured fixed frequency f2 [Hz] to use for integer division instead of the model's.",
    ),
]
SpeedVariationOption = Annotated[
    float,
    typer.Option(
        "--speed-variation-kmh",
        help="How closely trains hold the speed level [km/h]: the growth is averaged over level +- this "
        "(uniform). The default is a plan's default too.",
    ),
]
WearRateOption = Annotated[
    float,
    typer.Option(
        "--wear-rate-mm-per-10k-km",
        help="Natural tread wear: radius lost per 10,000 km [mm]; calibrates the wear coefficient.",
    ),
]
DEFAULT_THRESHOLDS = _Thresholds()
WorkersOption = Annotated[int | None, typer.Option("--workers", help="Worker processes (default: all cores).")]


def _parse_stage(text: str):
    from ..errors import InputError
    from ..wear.evolution import Stage

    speed, sep, revolutions = text.partition(":")
    try:
        stage = Stage(kmh_to_ms(float(speed)), int(revolutions))
    except ValueError:
        raise InputError(f"--stage '{text}': expected SPEED_KMH:REVOLUTIONS, e.g. 308.7:500") from None
    if not sep or stage.speed_ms <= 0 or stage.revolutions < 1:
        raise InputError(f"--stage '{text}': speed must be > 0 km/h and revolutions >= 1 (SPEED_KMH:REVOLUTIONS)")
    return stage


@app.command()
def wear(
    out: OutOption,
    speed_kmh: Annotated[
        float | None, typer.Option("--speed-kmh", help="Constant running speed [km/h] (or give --stage).")
    ] = None,
    revolutions: Annotated[
        int, typer.Option("--revolutions", help="Wheel revolutions simulated at --speed-kmh.")
    ] = 500,
    stage: Annotated[
        list[str] | None,
        typer.Option(
            "--stage",
            metavar="SPEED_KMH:REVOLUTIONS",
            help="A speed stage, e.g. --stage 308.7:500 --stage 252.3:500 (Figure 10). Repeatable; replaces "
            "--speed-kmh.",
        ),
    ] = None,
    diameter_mm: Annotated[
        float | None, typer.Option("--diameter-mm", help="Wheel diameter [mm] (default: the vehicle's).")
    ] = None,
    initial_order: Annotated[
        int | None, typer.Option("--initial-order", help="Order of the initial polygon (default: the vehicle's, 3).")
    ] = None,
    initial_amplitude_um: Annotated[
        float | None, typer.Option("--initial-amplitude-um", help="Amplitude of the initial polygon [um].")
    ] = None,
    initial_phase_deg: Annotated[
        float | None, typer.Option("--initial-phase-deg", help="Phase of the initial polygon [deg].")
    ] = None,
    acceleration: Annotated[
        float,
        typer.Option(
            "--acceleration", help="Wear acceleration factor: one simulated revolution wears like this many in service."
        ),
    ] = 1.0e4,
    wear_rate_mm_per_10k_km: WearRateOption = 0.05,
    wear_law: WearLawOption = WearLaw.paper,
    roughness_um: Annotated[
        float,
        typer.Option(
            "--roughness-um", help="Report the service km until each leading order reaches this amplitude [um]."
        ),
    ] = 1.0,
    profile_points: Annotated[
        int,
        typer.Option(
            "--profile-points", help="Grid points around the wheel (720 resolves order 100 with 7 points per wave)."
        ),
    ] = 720,
    vehicle: VehicleOption = "crh3",
    sets: SetOption = None,
    json_out: JsonOption = False,
) -> None:
    """Simulate the wear of the wheel's circumferential profile with feedback into the contact (Figures 9, 10).

    Writes profile.csv (radius deviation around the wheel), order_spectrum.csv (orders 1-100, every order the
    profile keeps, in um and dB re 1 um, per stage), growth.csv (each order per revolution, with the service km it
    stands for) and three figures. The leading orders are named with the family they belong to (order k n of the
    vibration's k-th harmonic).
    """
    with handled_errors():
        from ..errors import InputError

        require_positive("--speed-kmh", speed_kmh)
        require_positive("--diameter-mm", diameter_mm)
        require_positive("--acceleration", acceleration)
        require_positive("--wear-rate-mm-per-10k-km", wear_rate_mm_per_10k_km)
        if revolutions < 1:
            raise InputError(f"--revolutions must be >= 1, got {revolutions}")
        overrides = list(sets or [])
        for key, value in (
            ("initial_polygon_order", initial_order),
            ("initial_polygon_amplitude_um", initial_amplitude_um),
            ("initial_polygon_phase_deg", initial_phase_deg),
            ("wheel_diameter_mm", diameter_mm),
        ):
            if value is not None:
                overrides.append(f"{key}={value}")
        params = load_vehicle_with_overrides(vehicle, overrides)
        from ..wear.evolution import Stage, WearSettings, run_wear

        if stage:
            stages = [_parse_stage(s) for s in stage]
        elif speed_kmh is not None:
            stages = [Stage(kmh_to_ms(speed_kmh), revolutions)]
        else:
            raise InputError("give --speed-kmh or at least one --stage SPEED_KMH:REVOLUTIONS")
        require_positive("--roughness-um", roughness_um)
        settings = WearSettings(
            acceleration=acceleration,
            wear_rate_mm_per_10k_km=wear_rate_mm_per_10k_km,
            wear_law=str(wear_law),
            profile_points=profile_points,
        )
        settings.check()
        total = sum(s.revolutions for s in stages)
        progress, update = progress_bar("wearing the wheel (revolutions)", total)
        with progress:
            result = run_wear(params, stages, settings=settings, progress=update)
        _write_wear_outputs(result, out, json_out, roughness_um)


def _wear_tables(result):
    import numpy as np
    import pandas as pd

    from ..wear.evolution import MAX_REPORTED_ORDER

    angle = np.arange(result.profile.size) * 360.0 / result.profile.size
    profile = pd.DataFrame({"angle_deg": angle, "initial_radius_deviation_um": result.initial_profile * 1e6})
    for i, p in enumerate(result.stage_profiles):
        profile[f"stage{i + 1}_radius_deviation_um"] = p * 1e6
    spectra = []
    for i, p in enumerate([result.initial_profile] + result.stage_profiles):
        amp = result.order_amplitudes_m(p) * 1e6
        spectra.append(
            pd.DataFrame(
                {
                    "stage": i,
                    "order": np.arange(1, MAX_REPORTED_ORDER + 1),
                    "amplitude_um": amp,
                    "amplitude_db_re_1um": 20 * np.log10(np.maximum(amp, 1e-9)),
                }
            )
        )
    spectrum = pd.concat(spectra, ignore_index=True)
    km_per_rev = result.settings.acceleration * np.pi * result.vehicle.diameter / 1e3
    growth = pd.DataFrame(
        {
            "revolution": np.arange(result.revolutions + 1),
            "stage": np.concatenate(([0], result.stage_of_revolution + 1)),
            "service_km": np.arange(result.revolutions + 1) * km_per_rev,
            "mean_radial_wear_um": result.mean_wear_m * 1e6,
        }
    )
    orders = pd.DataFrame({f"order{m}_um": result.amplitudes_m[:, m] * 1e6 for m in range(1, MAX_REPORTED_ORDER + 1)})
    growth = pd.concat([growth, orders], axis=1)
    return profile, spectrum, growth


def _write_wear_outputs(result, out: Path, json_out: bool, roughness_um: float) -> None:
    import numpy as np

    from ..io.atomic import OutputDir
    from ..io.tables import csv_text
    from ..plots import plot_wear_run

    profile, spectrum, growth = _wear_tables(result)
    final = result.order_amplitudes_m() * 1e6
    leading = [int(m) for m in np.argsort(final)[::-1][:6] + 1]
    ratios = [result.order_ratio_at_stage(i) for i in range(len(result.stages))]  # one eigenvalue solve each
    n_last = ratios[-1]
    with OutputDir(out) as staged:
        staged.write_text("profile.csv", csv_text(profile))
        staged.write_text("order_spectrum.csv", csv_text(spectrum))
        staged.write_text("growth.csv", csv_text(growth))
        plot_wear_run(result, staged.path("wear_"), orders_to_follow=leading)
        write_manifest(
            staged,
            result.vehicle,
            frequency_source="not used (wear dynamics come from the model)",
            extra={
                "stages": [{"speed_kmh": s.speed_kmh, "revolutions": s.revolutions} for s in result.stages],
                "acceleration": result.settings.acceleration,
                "wear_rate_mm_per_10k_km": result.settings.wear_rate_mm_per_10k_km,
                "wear_law": result.settings.wear_law,
            },
        )
    summary = {
        "wear_law": result.settings.wear_law,
        "stages": [
            {"speed_kmh": s.speed_kmh, "revolutions": s.revolutions, "order_ratio": n}
            for s, n in zip(result.stages, ratios, strict=True)
        ],
        "acceleration": result.settings.acceleration,
        "wear_calibration_factor": result.calibration_factor,
        "mean_radial_wear_um": result.total_removed_m * 1e6,
        "service_km_represented": result.service_km,
        "leading_orders": [
            {
                "order": m,
                "family": family,
                "family_detuning": detuning,
                "amplitude_um": float(final[m - 1]),
                f"km_to_{roughness_um:g}_um": result.km_to_reach(m, roughness_um * 1e-6),
            }
            for m in leading
            for family, detuning in [_family_of(m, n_last)]
        ],
        "files": [str(p) for p in staged.written],
    }
    if json_out:
        print_json(summary)
        return
    out_console = console()
    out_console.print(
        f"{result.revolutions} revolutions stand for {result.service_km:,.0f} km of service "
        f"(acceleration {result.settings.acceleration:g}, wear law '{result.settings.wear_law}'); mean radial wear "
        f"{result.total_removed_m * 1e6:.2f} um; n = f2/f1 = {n_last:.3f} in the last stage"
    )

    def reached(d):
        km = d[f"km_to_{roughness_um:g}_um"]
        return f"reached {roughness_um:g} um after {km:,.0f} km" if km == km else f"below {roughness_um:g} um"

    out_console.print(
        "leading orders after the run: "
        + "; ".join(
            f"{d['order']} ({_family_text(d['family'])}): {d['amplitude_um']:.3f} um ({reached(d)})"
            for d in summary["leading_orders"]
        )
    )
    out_console.print(f"wrote {len(staged.written)} files to {out}")


def _family_of(order: int, n: float) -> tuple[int, float | None]:
    """The family k (1, 2, 3) with k n within 0.5 of ``order``, and the detuning k n - order; (0, None)
    when the order belongs to none (the eccentricity, the initial polygon, their side bands)."""
    k = min((1, 2, 3), key=lambda j: abs(j * n - order))
    return (k, k * n - order) if abs(k * n - order) <= 0.5 else (0, None)


def _family_text(k: int) -> str:
    from ..wear.curves import family_name

    return "no family" if k == 0 else family_name(k)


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
    with handled_errors():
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
        params, *others = _compared_vehicles(vehicle, compare_vehicle or [], sets)
        from ..fleet.speed import SpeedProfile
        from ..planning.windows_study import windows_study

        law = str(wear_law)
        profile = SpeedProfile.uniform(speed_variation_kmh)
        thresholds = _Thresholds(
            high_efolds_per_mm=high_risk_efolds_per_mm,
            medium_efolds_per_mm=threshold_efolds_per_mm,
            high_probability=high_probability,
        )
        progress, update = progress_bar("measuring growth against detuning", 1)
        with progress:
            study = windows_study(
                params,
                speed_kmh,
                wear_law=law,
                fixed_frequency_hz=fixed_frequency_hz,
                fixed_frequency_sd_hz=fixed_frequency_sd_hz,
                profile=profile,
                thresholds=thresholds,
                new_diameter_mm=new_diameter_mm,
                limit_diameter_mm=limit_diameter_mm,
                radial_wear_mm_per_10k_km=wear_rate_mm_per_10k_km,
                sensitivity=sensitivity,
                compare=others,
                atlas=atlas_choice(atlas),
                workers=workers,
                progress=update,
            )
        manifest = _windows_manifest(study, params, fixed_frequency_hz, law, profile, sensitivity)
        _write_windows_outputs(study, out, new_diameter_mm, limit_diameter_mm, profile, json_out, manifest)


def _windows_manifest(
    study: WindowsStudy,
    params: VehicleParameters,
    fixed_frequency_hz: float | None,
    law: str,
    profile: SpeedProfile,
    sensitivity: bool,
) -> dict[str, Any]:
    """What manifest.json of the windows command records: the vehicle, f2 and its source, the settings."""
    return {
        "vehicle": params,
        "fixed_frequency_hz": fixed_frequency_hz
        or {f"{c.speed_kmh:g} km/h": c.model_frequency_hz for c in study.curves if c.family == 1},
        "frequency_source": "measured" if fixed_frequency_hz else "model",
        "extra": {
            "wear_law": law,
            "speed_profile": profile.as_dict(),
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
    if speed_variation_kmh < 0:
        raise InputError(f"--speed-variation-kmh must be >= 0, got {speed_variation_kmh:g}")
    if threshold_efolds_per_mm > high_risk_efolds_per_mm:
        raise InputError("--threshold-efolds-per-mm must not exceed --high-risk-efolds-per-mm")


def _compared_vehicles(vehicle: str, others: list[str], sets: list[str] | None) -> list[VehicleParameters]:
    """The parameter set of ``--vehicle`` and then each ``--compare-vehicle`` one (each at most once)."""
    from ..errors import InputError

    compared = [load_vehicle_with_overrides(vehicle, sets)]
    for other_name in others:
        other = load_vehicle_with_overrides(other_name, sets)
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
    new_mm: float,
    limit_mm: float,
    profile: SpeedProfile,
    json_out: bool,
    manifest: dict[str, Any],
) -> None:
    table, sensitivity, by_reading, curves = study.table, study.sensitivity, study.by_reading, study.curves
    from ..io.atomic import OutputDir
    from ..io.tables import csv_text, records
    from ..plots import plot_growth_curves, plot_life_chart

    with OutputDir(out) as staged:
        staged.write_text("windows.csv", csv_text(table))
        if sensitivity is not None:
            staged.write_text("window_sensitivity.csv", csv_text(sensitivity))
        if by_reading is not None:
            staged.write_text("windows_by_reading.csv", csv_text(by_reading))
        staged.write_text("growth_vs_detuning.csv", csv_text(_curve_table(curves)))
        plot_life_chart(table, staged.path("life_chart.png"), new_mm, limit_mm)
        plot_growth_curves(curves, staged.path("growth_vs_detuning.png"), profile)
        write_manifest(staged, manifest.pop("vehicle"), **manifest)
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
        print_json(payload)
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
    c = console()
    c.print(view)
    if table.empty:
        c.print("no window: nowhere over the life is polygon growth likely enough")
    if by_reading is not None:
        c.print(_readings_view(by_reading))
    if "sensitivity" in manifest["extra"]:
        c.print("window_sensitivity.csv: the edges at f2 known exactly, both wear laws, +-0 to 3 km/h")
    c.print(f"growth curves: {manifest['extra']['growth_source']}")
    c.print(f"wrote {len(staged.written)} files to {out}")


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


@app.command("risk-map")
def risk_map_command(
    out: OutOption,
    from_kmh: Annotated[float, typer.Option("--from-kmh", help="Lowest speed [km/h].")] = 200.0,
    to_kmh: Annotated[float, typer.Option("--to-kmh", help="Highest speed [km/h].")] = 350.0,
    speeds: Annotated[
        int,
        typer.Option(
            "--speeds", help="Number of speeds from --from-kmh to --to-kmh (each costs one model curve, ~15 s cold)."
        ),
    ] = 4,
    from_mm: Annotated[float, typer.Option("--from-mm", help="Smallest diameter [mm].")] = 830.0,
    to_mm: Annotated[float, typer.Option("--to-mm", help="Largest diameter [mm].")] = 920.0,
    step_mm: Annotated[
        float,
        typer.Option(
            "--step-mm",
            help="Diameter step [mm]; windows are fractions of a mm wide, so keep it fine (it costs nothing: "
            "the model runs once per speed).",
        ),
    ] = 0.1,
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
    with handled_errors():
        from ..errors import InputError

        for name, value in (
            ("--from-kmh", from_kmh),
            ("--to-kmh", to_kmh),
            ("--from-mm", from_mm),
            ("--to-mm", to_mm),
            ("--step-mm", step_mm),
            ("--fixed-frequency-hz", fixed_frequency_hz),
        ):
            require_positive(name, value)
        if to_kmh < from_kmh or to_mm <= from_mm or speeds < 1:
            raise InputError("need --from-kmh <= --to-kmh, --from-mm < --to-mm and --speeds >= 1")
        if speed_variation_kmh < 0:
            raise InputError(f"--speed-variation-kmh must be >= 0, got {speed_variation_kmh:g}")
        params = load_vehicle_with_overrides(vehicle, sets)
        import numpy as np

        from ..fleet.speed import SpeedProfile
        from ..planning.riskmap import risk_map
        from ..plots import plot_risk_map
        from ..wear.growth import GrowthSettings

        speed_grid = np.linspace(from_kmh, to_kmh, speeds)
        diameters = np.arange(from_mm, to_mm + 0.5 * step_mm, step_mm)
        progress, update = progress_bar("measuring growth against detuning", 1)
        with progress:
            result = risk_map(
                params,
                speed_grid,
                diameters,
                fixed_frequency_hz=fixed_frequency_hz,
                profile=SpeedProfile.uniform(speed_variation_kmh),
                settings=GrowthSettings(wear_law=str(wear_law)),
                atlas=atlas_choice(atlas),
                workers=workers,
                progress=update,
            )
        from ..io.atomic import OutputDir
        from ..io.tables import csv_text

        with OutputDir(out) as staged:
            staged.write_text("risk_map.csv", csv_text(result.table))
            plot_risk_map(result.table, staged.path("risk_map.png"), result.band, result.order_lines())
            write_manifest(
                staged,
                params,
                fixed_frequency_hz=fixed_frequency_hz
                or {f"{c.speed_kmh:g} km/h": c.model_frequency_hz for c in result.curves if c.family == 1},
                frequency_source="measured" if fixed_frequency_hz else "model",
                extra={
                    "wear_law": str(wear_law),
                    "speed_variation_kmh": speed_variation_kmh,
                    "growth_source": result.growth_source,
                },
            )
        if json_out:
            print_json(
                {
                    "wear_law": str(wear_law),
                    "resolution": {"speeds": int(speeds), "diameters": int(diameters.size)},
                    "files": [str(p) for p in staged.written],
                }
            )
            return
        console().print(
            f"risk map over {speeds} speeds x {diameters.size} diameters; wrote {len(staged.written)} files to {out}"
        )

"""The wear command: the wheel's circumferential profile worn with feedback into the contact."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from ..errors import require_positive
from ..units import kmh_to_ms
from . import common
from .options import JsonOption, OutOption, SetOption, VehicleOption, WearLaw, WearLawOption, WearRateOption
from .root import app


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


ConstantSpeedOption = Annotated[
    float | None, typer.Option("--speed-kmh", help="Constant running speed [km/h] (or give --stage).")
]
RevolutionsOption = Annotated[int, typer.Option("--revolutions", help="Wheel revolutions simulated at --speed-kmh.")]
StageOption = Annotated[
    list[str] | None,
    typer.Option(
        "--stage",
        metavar="SPEED_KMH:REVOLUTIONS",
        help="A speed stage, e.g. --stage 308.7:500 --stage 252.3:500 (Figure 10). Repeatable; replaces --speed-kmh.",
    ),
]
DiameterOption = Annotated[
    float | None, typer.Option("--diameter-mm", help="Wheel diameter [mm] (default: the vehicle's).")
]
InitialOrderOption = Annotated[
    int | None, typer.Option("--initial-order", help="Order of the initial polygon (default: the vehicle's, 3).")
]
InitialAmplitudeOption = Annotated[
    float | None, typer.Option("--initial-amplitude-um", help="Amplitude of the initial polygon [um].")
]
InitialPhaseOption = Annotated[
    float | None, typer.Option("--initial-phase-deg", help="Phase of the initial polygon [deg].")
]
AccelerationOption = Annotated[
    float,
    typer.Option(
        "--acceleration", help="Wear acceleration factor: one simulated revolution wears like this many in service."
    ),
]
RoughnessOption = Annotated[
    float,
    typer.Option("--roughness-um", help="Report the service km until each leading order reaches this amplitude [um]."),
]
ProfilePointsOption = Annotated[
    int,
    typer.Option(
        "--profile-points", help="Grid points around the wheel (720 resolves order 100 with 7 points per wave)."
    ),
]


@app.command()
def wear(
    out: OutOption,
    speed_kmh: ConstantSpeedOption = None,
    revolutions: RevolutionsOption = 500,
    stage: StageOption = None,
    diameter_mm: DiameterOption = None,
    initial_order: InitialOrderOption = None,
    initial_amplitude_um: InitialAmplitudeOption = None,
    initial_phase_deg: InitialPhaseOption = None,
    acceleration: AccelerationOption = 1.0e4,
    wear_rate_mm_per_10k_km: WearRateOption = 0.05,
    wear_law: WearLawOption = WearLaw.paper,
    roughness_um: RoughnessOption = 1.0,
    profile_points: ProfilePointsOption = 720,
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
    with common.handled_errors():
        from ..errors import InputError
        from ..wear.evolution import WearSettings, run_wear

        require_positive("--speed-kmh", speed_kmh)
        require_positive("--diameter-mm", diameter_mm)
        require_positive("--acceleration", acceleration)
        require_positive("--wear-rate-mm-per-10k-km", wear_rate_mm_per_10k_km)
        if revolutions < 1:
            raise InputError(f"--revolutions must be >= 1, got {revolutions}")
        polygon = {
            "initial_polygon_order": initial_order,
            "initial_polygon_amplitude_um": initial_amplitude_um,
            "initial_polygon_phase_deg": initial_phase_deg,
            "wheel_diameter_mm": diameter_mm,
        }
        overrides = [*(sets or []), *(f"{key}={value}" for key, value in polygon.items() if value is not None)]
        params = common.load_vehicle_with_overrides(vehicle, overrides)
        stages = _stages(stage, speed_kmh, revolutions)
        require_positive("--roughness-um", roughness_um)
        settings = WearSettings(
            acceleration=acceleration,
            wear_rate_mm_per_10k_km=wear_rate_mm_per_10k_km,
            wear_law=str(wear_law),
            profile_points=profile_points,
        )
        settings.check()
        total = sum(s.revolutions for s in stages)
        result = common.with_progress(
            "wearing the wheel (revolutions)", run_wear, params, stages, settings=settings, total=total
        )
        _write_wear_outputs(result, out, json_out, roughness_um)


def _stages(texts: list[str] | None, speed_kmh: float | None, revolutions: int) -> list:
    """The run's stages: each ``--stage SPEED_KMH:REVOLUTIONS``, else ``--revolutions`` at ``--speed-kmh``."""
    from ..errors import InputError
    from ..wear.evolution import Stage

    if texts:
        return [_parse_stage(s) for s in texts]
    if speed_kmh is not None:
        return [Stage(kmh_to_ms(speed_kmh), revolutions)]
    raise InputError("give --speed-kmh or at least one --stage SPEED_KMH:REVOLUTIONS")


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

    from ..io.tables import csv_text
    from ..plots import plot_wear_run

    profile, spectrum, growth = _wear_tables(result)
    final = result.order_amplitudes_m() * 1e6
    leading = [int(m) for m in np.argsort(final)[::-1][:6] + 1]
    ratios = [result.order_ratio_at_stage(i) for i in range(len(result.stages))]  # one eigenvalue solve each
    n_last = ratios[-1]
    with common.report(
        out,
        result.vehicle,
        frequency_source="not used (wear dynamics come from the model)",
        extra={
            "stages": [{"speed_kmh": s.speed_kmh, "revolutions": s.revolutions} for s in result.stages],
            "acceleration": result.settings.acceleration,
            "wear_rate_mm_per_10k_km": result.settings.wear_rate_mm_per_10k_km,
            "wear_law": result.settings.wear_law,
        },
    ) as staged:
        staged.write_text("profile.csv", csv_text(profile))
        staged.write_text("order_spectrum.csv", csv_text(spectrum))
        staged.write_text("growth.csv", csv_text(growth))
        plot_wear_run(result, staged.path("wear_"), orders_to_follow=leading)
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
        common.print_json(summary)
        return
    out_console = common.console()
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
    common.print_written(staged.written, out)


def _family_of(order: int, n: float) -> tuple[int, float | None]:
    """The family k (1, 2, 3) with k n within 0.5 of ``order``, and the detuning k n - order; (0, None)
    when the order belongs to none (the eccentricity, the initial polygon, their side bands)."""
    k = min((1, 2, 3), key=lambda j: abs(j * n - order))
    return (k, k * n - order) if abs(k * n - order) <= 0.5 else (0, None)


def _family_text(k: int) -> str:
    from ..wear.curves import family_name

    return "no family" if k == 0 else family_name(k)

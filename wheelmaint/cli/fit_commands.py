"""``wheelmaint fit-frequency MEASUREMENTS.csv``: f2 from a fleet's measured polygon spectra."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from . import common
from .options import (
    AtlasOption,
    CsvDialectOption,
    JsonOption,
    OutOption,
    VehicleOption,
    WearLaw,
    WearLawOption,
    atlas_choice,
)
from .root import app

MeasurementsArgument = Annotated[
    Path,
    typer.Argument(
        help="Measurement CSV: wheelset_id, measured_on, diameter_mm, speed_kmh, km_since_reprofile, "
        "order_1_db ... order_N_db (N >= 20; or order_K_um); or the device's runout export (angle_deg, "
        "radius_um per sample, or one row of N samples radius_0_um ... radius_<N-1>_um: orders by FFT).",
        show_default=False,
    ),
]
HeldSpeedVariationOption = Annotated[
    float,
    typer.Option(
        "--speed-variation-kmh",
        help="How closely the trains held their level since reprofiling, as a uniform +- band [km/h] "
        "(give the value your plans use).",
    ),
]
RadiusLossOption = Annotated[
    float,
    typer.Option(
        "--radius-loss-mm-per-10k-km",
        help="Natural tread wear [mm of radius per 10,000 km]: sets each wheelset's diameter at its reprofiling.",
    ),
]
FitWorkersOption = Annotated[
    int | None, typer.Option("--workers", help="Worker processes where curves must be measured.")
]
PlanCampaignOption = Annotated[
    int | None,
    typer.Option(
        "--plan-campaign",
        help="Also say what 90 % half-width a campaign of this many wheelsets would give (like these, and "
        "in the diameter bins with the most information), from this fit's own uncertainty.",
    ),
]
CompareReadingOption = Annotated[
    list[str] | None,
    typer.Option(
        "--compare-reading",
        help="Also weigh the campaign under another reading of the vehicle (a preset such as crh3-modal, "
        "the lateral modal mass of 325 kg, or a vehicle YAML; repeatable): fit.json's reading_comparison "
        "gives each reading's ln likelihood, the ratio to --vehicle's and which reading the data prefer, and "
        "(with --vehicle at Table 1's mass) an estimate of the reading with its 90 % interval (a profile of "
        "its own: the growth scale held at the fit's). Every ratio between readings is one statistic, the one "
        "the fit's reading verdict and interval use (f2 and the growth scale profiled, the rest of the "
        "observation model held at the fit's): the reading the fit weighs itself (fit.json reading) is "
        "printed once, in its lateral modal mass line.",
    ),
]


@app.command("fit-frequency")
def fit_frequency_command(
    measurements_csv: MeasurementsArgument,
    out: OutOption = Path("wheelmaint-fit"),
    vehicle: VehicleOption = "crh3",
    wear_law: WearLawOption = WearLaw.paper,
    atlas: AtlasOption = "shipped",
    speed_variation_kmh: HeldSpeedVariationOption = 0.0,
    radius_loss_mm_per_10k_km: RadiusLossOption = 0.05,
    csv_dialect: CsvDialectOption = None,
    workers: FitWorkersOption = None,
    plan_campaign: PlanCampaignOption = None,
    compare_reading: CompareReadingOption = None,
    json_out: JsonOption = False,
) -> None:
    """Fit the fixed frequency f2 to measured polygon spectra, with the model's growth curves.

    For each candidate f2 (the model's +-5 %, 0.05 Hz steps) every spectrum gets a likelihood from its wheelset's
    wear path since reprofiling (which orders grew, which were worn away); the profile over f2 gives the estimate
    and its 90 % interval. Writes likelihood_profile.csv, likelihood_profile.png, fit.json and manifest.json to
    --out, with predictive_check.csv (observed against fitted, per level and order). The observation model
    (roughness, floor, noise, saturation, outliers, growth scale, each wheelset's tread-wear-rate spread) is
    estimated from the campaign; fit.json gives each estimate with its prior. Under crh3 or crh3-modal the campaign
    is also weighed under the other reading of the lateral modal mass, and the interval covers that reading's f2
    unless the data exclude it (fit.json: reading). Data without signal (no growth, every amplitude equal, every
    order at the floor), with a multi-modal profile, or that cannot single out one f2 (too few usable wheelsets, too
    noisy, an interval reaching the scan's edge or too wide, two f2 values explaining the data nearly as well) are
    refused with exit code 2.
    """
    with common.handled_errors():
        from ..calibration.fit_checks import check_planned_campaign, planned_half_width_hz
        from ..calibration.fitting import fit_frequency
        from ..calibration.runout import read_campaign

        common.require_workers(workers)
        check_planned_campaign(plan_campaign)
        profile = _held_profile(speed_variation_kmh)
        params = common.load_vehicle_with_overrides(vehicle, None)
        measurements = read_campaign(measurements_csv, dialect=str(csv_dialect) if csv_dialect else "standard")
        settings = dict(
            wear_law=str(wear_law),
            atlas=atlas_choice(atlas),
            profile=profile,
            radius_loss_mm_per_10k_km=radius_loss_mm_per_10k_km,
            workers=workers,
        )
        fit = common.with_progress("measuring growth curves", fit_frequency, measurements, params, **settings)
        if plan_campaign is not None:
            fit.campaign_sizing["planned"] = planned_half_width_hz(fit.campaign_sizing, plan_campaign)
        extra = {}
        if compare_reading:
            comparison = _compare_readings(measurements, str(vehicle), params, compare_reading, fit, **settings)
            extra["reading_comparison"] = comparison.as_dict()
        written = _write_report(fit, params, measurements_csv, out, csv_dialect, extra)
        if json_out:
            common.print_json({**fit.as_dict(), **extra, "files": [str(p) for p in written]})
            return
        _print_summary(fit, out, written)
        if "reading_comparison" in extra:
            _print_comparison(extra["reading_comparison"], str(vehicle), _ratio_shown(fit.reading))


def _held_profile(speed_variation_kmh: float):
    """The speed profile of ``--speed-variation-kmh`` (uniform), refused outside the fleet file's plausible
    speed spread (:data:`~wheelmaint.fleet.schema.SPEED_SPREAD_KMH`)."""
    from ..errors import InputError
    from ..fleet.schema import SPEED_SPREAD_KMH
    from ..fleet.speed import SpeedProfile

    if not SPEED_SPREAD_KMH.contains(speed_variation_kmh):
        raise InputError(f"--speed-variation-kmh {speed_variation_kmh:g} is not plausible ({SPEED_SPREAD_KMH.why})")
    return SpeedProfile.uniform(speed_variation_kmh)


def _compare_readings(measurements, name: str, params, others: list[str], fit, *, atlas, **settings):
    """The campaign's ln likelihood under --vehicle and each --compare-reading (calibration.readings): the
    other readings' curves from their shipped atlases, ``settings`` as the fit's, on ``fit``'s wheelsets and
    observation model (a reading ``fit`` has weighed already is taken from it)."""
    from ..calibration.readings import reading_log_likelihoods

    readings = {name: params, **{other: common.load_vehicle_with_overrides(other, None) for other in others}}
    progress, update = common.progress_bar("weighing the readings", 1)
    with progress:
        comparison = reading_log_likelihoods(
            measurements, readings, atlas={name: atlas, **{other: "shipped" for other in others}}, fit=fit, **settings
        )
        update(1, 1)
    return comparison


def _ratio_shown(reading: dict) -> str | None:
    """The reading whose ln likelihood ratio the summary's lateral-modal-mass line prints, or None."""
    return str(reading["other_reading"]) if reading.get("weighed") else None


def _ratio_name(other: str, vehicle: str) -> str:
    """How the console names a ratio between readings: one name for one statistic (RATIO_STATISTIC)."""
    return f"ln likelihood ratio '{other}' to '{vehicle}' (f2 and growth scale profiled)"


def _comparison_ratios(block: dict, vehicle: str, shown: str | None) -> list[str]:
    """The comparison's ratios to the first reading, as printed: each once (the one the lateral-modal-mass line
    printed is referred to, not printed again; the first reading's own 0 is not printed)."""
    parts = []
    for name, value in block["ln_likelihood_ratio_to_first"].items():
        if name == vehicle:
            continue
        parts.append(f"'{name}' as above" if name == shown else f"{_ratio_name(name, vehicle)} {value:+.1f}")
    return parts


def _print_comparison(block: dict, vehicle: str, shown: str | None) -> None:
    from rich.markup import escape

    c = common.console()
    ratios = escape("; ".join(_comparison_ratios(block, vehicle, shown)))
    preferred = block["preferred"] or "neither decisively"
    c.print(f"readings of the vehicle: {ratios}; the data prefer {preferred}")
    estimate = block.get("stretch_estimate")
    if estimate:
        low, high = estimate["interval_90"]
        stretch = f"reading estimated: detuning stretch {estimate['estimate']:.2f} (90 % {low:.2f}-{high:.2f})"
        if estimate["lateral_modal_mass_kg"] is None:
            c.print(f"{stretch}; lateral modal mass from it: {estimate['mass_from_stretch']}")
            return
        mass_low, mass_high = estimate["lateral_modal_mass_interval_90_kg"]
        c.print(
            f"{stretch}, a lateral modal mass of about {estimate['lateral_modal_mass_kg']:.0f} kg "
            f"({mass_low:.0f}-{mass_high:.0f} kg)"
        )


def _write_report(fit, vehicle, source: Path, out: Path, csv_dialect, extra: dict | None = None) -> list[Path]:
    import json

    from ..io.tables import csv_text
    from ..plots import plot_likelihood_profile

    with common.report(
        out,
        vehicle,
        fixed_frequency_hz=round(fit.value_hz, 3),
        frequency_source=f"fitted from {source.name}",
        input_files=[source],
    ) as staged:
        staged.write_text(
            "likelihood_profile.csv", csv_text(fit.profile, dialect=str(csv_dialect) if csv_dialect else "standard")
        )
        staged.write_text(
            "predictive_check.csv",
            csv_text(fit.predictive_table, dialect=str(csv_dialect) if csv_dialect else "standard"),
        )
        plot_likelihood_profile(fit, staged.path("likelihood_profile.png"))
        staged.write_text(
            "fit.json", json.dumps(common.to_jsonable({**fit.as_dict(), **(extra or {})}), indent=2) + "\n"
        )
    return staged.written


def _print_summary(fit, out: Path, written) -> None:
    from rich.markup import escape

    c = common.console()
    c.print(
        f"[bold]f2 = {fit.value_hz:.2f} Hz[/bold] (90 % interval {fit.low_hz:.2f}-{fit.high_hz:.2f} Hz, "
        f"sd {fit.sd_hz:.2f} Hz; the model says {fit.model_frequency_hz:.2f} Hz), wear law '{fit.wear_law}'"
    )
    scale, shape, ppc = fit.growth_scale, fit.profile_shape, fit.predictive
    if "low" in scale:
        c.print(
            f"growth scale {scale['value']:.2f} (90 % {scale['low']:.2f}-{scale['high']:.2f}; "
            "1.0 is the atlas's curves)"
        )
    c.print(
        f"profile {shape.get('verdict', '?')}; predictive check: {ppc.get('outside_5_95', 0)} of {ppc.get('cells', 0)} "
        "level x order cells outside their 5-95 % band (about 10 % expected)"
    )
    planned = fit.campaign_sizing.get("planned")
    if planned:
        c.print(
            f"a campaign of {planned['wheelsets']} wheelsets: 90 % half-width "
            f"+-{planned['half_width_like_these_hz']:.2f} Hz "
            f"like these, +-{planned['half_width_in_the_best_bins_hz']:.2f} Hz in the best diameter bins (fit.json: "
            "campaign_sizing)"
        )
    c.print(f"{len(fit.used)} measurements used, {len(fit.rejected)} not used (reasons in fit.json)")
    comparison = fit.law_comparison
    if comparison.get("compared"):
        ratio, of = comparison["ln_likelihood_ratio"], comparison["ln_likelihood_ratio_of"]
        c.print(f"wear laws: {escape(comparison['verdict'])} (ln likelihood ratio {ratio:+.1f}, {of})")
    else:
        c.print(f"wear laws not compared: {escape(comparison.get('reason', ''))}")
    reading = fit.reading
    if reading.get("weighed"):
        name = _ratio_name(reading["other_reading"], reading["vehicle_reading"])
        c.print(
            f"lateral modal mass: {escape(reading['verdict'])} ({escape(name)} "
            f"{reading['ln_likelihood_ratio_other_to_vehicle']:+.1f}; '{reading['other_reading']}' gives "
            f"{reading['other_fixed_frequency_hz']:.2f} Hz)"
        )
    else:
        c.print(f"lateral modal mass: the other reading not weighed ({escape(reading.get('reason', ''))})")
    c.print(f"growth curves: {escape(fit.growth_source)}")
    c.print(f"report written to {out}/ ({', '.join(p.name for p in written)})")

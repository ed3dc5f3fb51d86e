"""Commands on the self-excited vibration model: frequency, stability, bifurcation, calibrate, params."""

from __future__ import annotations

import math
import sys
from pathlib import Path
from typing import Annotated

import typer

from ..errors import require_positive
from ..report.parameters import parameter_rows
from ..units import kmh_to_ms, ms_to_kmh
from . import common
from .options import JsonOption, OutOption, SetOption, VehicleOption, WorkersOption
from .root import app


def _band_dict(band) -> dict | None:
    if band is None:
        return None
    return {
        "lower_kmh": band.lower_kmh,
        "upper_kmh": band.upper_kmh,
        "lower_beta": band.lower_beta,
        "upper_beta": band.upper_beta,
        "peak_growth_speed_kmh": ms_to_kmh(band.peak_speed_ms),
        "peak_growth_rate_per_s": band.peak_growth_rate,
    }


@app.command()
def frequency(
    vehicle: VehicleOption = "crh3",
    speed_kmh: Annotated[
        float | None,
        typer.Option(
            "--speed-kmh",
            help="Running speed [km/h] at which to read f2; default: the speed of fastest growth in the band.",
        ),
    ] = None,
    sets: SetOption = None,
    out: Annotated[
        Path | None,
        typer.Option(
            "--out", help="Also write the spectrum of the lateral response (spectrum.csv, spectrum.png, Fig. 4b) here."
        ),
    ] = None,
    json_out: JsonOption = False,
) -> None:
    """The fixed frequency f2 (from the eigenvalues and from the simulated limit cycle) and the Hopf band.

    f2 is the lateral self-excited vibration frequency of the wheelset; the band is the range of running speeds
    where steady sliding is unstable (beta = v / (250 vs), vs = 0.2 m/s, so beta = 1 is 180 km/h). With --out, the
    spectrum of the lateral response is written with its lines f1 (mass eccentricity), 3 f1 (initial polygon) and
    f2 (self-excited vibration) identified.
    """
    with common.handled_errors():
        require_positive("--speed-kmh", speed_kmh)
        params = common.load_vehicle_with_overrides(vehicle, sets)
        from ..analysis.frequency import damping_ratio, fixed_frequency

        result = fixed_frequency(params, None if speed_kmh is None else kmh_to_ms(speed_kmh))
        payload = {
            "vehicle": params.name,
            "parameter_set_hash": params.digest(),
            "speed_kmh": result.speed_kmh,
            "in_hopf_band": result.in_band,
            "fixed_frequency_eigenvalue_hz": result.eigenvalue_hz,
            "fixed_frequency_simulated_hz": result.simulated_hz,
            "growth_rate_per_s": result.growth_rate,
            "damping_ratio": damping_ratio(params),
            "hopf_band": _band_dict(result.band),
            "parameters": {row["key"]: row["value"] for row in parameter_rows(params)},
        }
        if out is not None:
            payload["spectrum_lines_um"] = _write_spectrum(params, result.speed_ms, out)
        if json_out:
            common.print_json(payload)
            return
        _print_frequency(payload, params)


def _write_spectrum(params, speed_ms: float, out: Path) -> dict:
    import pandas as pd

    from ..analysis.frequency import lateral_spectrum
    from ..io.tables import csv_text
    from ..plots import plot_spectrum

    spec = lateral_spectrum(params, speed_ms)
    keep = spec.frequency_hz <= 2000.0
    table = pd.DataFrame({"frequency_hz": spec.frequency_hz[keep], "amplitude_um": spec.amplitude_m[keep] * 1e6})
    lines = {
        "f1_hz": spec.rotation_hz,
        "f1_um": spec.line_amplitude_m(spec.rotation_hz) * 1e6,
        "3f1_hz": 3 * spec.rotation_hz,
        "3f1_um": spec.line_amplitude_m(3 * spec.rotation_hz) * 1e6,
        "f2_hz": spec.fixed_frequency_hz,
        "f2_um": spec.line_amplitude_m(spec.fixed_frequency_hz) * 1e6,
    }
    with common.report(
        out,
        params,
        fixed_frequency_hz=spec.fixed_frequency_hz,
        frequency_source="model (simulated)",
        extra={"speed_kmh": ms_to_kmh(speed_ms)},
    ) as staged:
        staged.write_text("spectrum.csv", csv_text(table))
        plot_spectrum(
            spec.frequency_hz,
            spec.amplitude_m,
            staged.path("spectrum.png"),
            f1=spec.rotation_hz,
            f2=spec.fixed_frequency_hz,
            title=f"Lateral response at {ms_to_kmh(speed_ms):.1f} km/h",
        )
    return lines


def _add_row(table, *cells: str) -> None:
    """Add a row whose [unit] brackets are shown literally, not read as rich markup."""
    from rich.markup import escape

    table.add_row(*(escape(cell) for cell in cells))


def _print_frequency(payload: dict, params) -> None:
    from rich.table import Table

    out = common.console()
    from rich.markup import escape

    table = Table(title=f"Fixed frequency and Hopf band - vehicle '{payload['vehicle']}'", show_header=False)
    table.add_column("quantity")
    table.add_column("value", justify="right")
    f_sim = payload["fixed_frequency_simulated_hz"]
    _add_row(
        table,
        "speed [km/h]",
        f"{payload['speed_kmh']:.1f}" + ("" if payload["in_hopf_band"] else "  (outside the band)"),
    )
    _add_row(table, "f2 from the unstable eigenvalue pair [Hz]", f"{payload['fixed_frequency_eigenvalue_hz']:.2f}")
    _add_row(
        table,
        "f2 from the simulated limit cycle [Hz]",
        f"{f_sim:.2f}" if f_sim == f_sim else "none (no self-excited vibration here)",
    )
    _add_row(table, "growth rate of the lateral mode [1/s]", f"{payload['growth_rate_per_s']:.3f}")
    band = payload["hopf_band"]
    if band:
        _add_row(table, "Hopf band [km/h]", f"{band['lower_kmh']:.1f} - {band['upper_kmh']:.1f}")
        _add_row(table, "Hopf band [beta]", f"{band['lower_beta']:.3f} - {band['upper_beta']:.3f}")
    else:
        _add_row(table, "Hopf band", "none: stable at every speed")
    _add_row(table, "damping ratio xi [-]", f"{payload['damping_ratio']:.5f}")
    lines = payload.get("spectrum_lines_um")
    if lines:
        for key in ("f1", "3f1", "f2"):
            _add_row(table, f"line {key} = {lines[key + '_hz']:.1f} Hz: amplitude [um]", f"{lines[key + '_um']:.4g}")
    out.print(table)
    out.print(
        f"parameters: {escape(params.origin or params.name)} (hash {payload['parameter_set_hash']}); "
        "key values: "
        + ", ".join(
            f"{k} = {payload['parameters'][k]:g}"
            for k in (
                "lateral_stiffness_MN_per_m",
                "lateral_damping_kNs_per_m",
                "yaw_angle_deg",
                "wheel_load_kN",
                "wheelset_mass_kg",
            )
        )
        + ". Full list: `wheelmaint params` or --json."
    )


@app.command()
def params(
    vehicle: VehicleOption = "crh3",
    sets: SetOption = None,
    csv_out: Annotated[
        bool, typer.Option("--csv", help="Print the parameters as CSV (key, value, source, affects, note).")
    ] = False,
    json_out: JsonOption = False,
) -> None:
    """List every parameter of a vehicle set with its unit (in the key), value, source and what it affects.

    Every key is printed whole, so it can be copied into --set KEY=VALUE.
    """
    with common.handled_errors():
        vehicle_params = common.load_vehicle_with_overrides(vehicle, sets)
        rows = parameter_rows(vehicle_params)
        if json_out:
            common.print_json({"vehicle": vehicle_params.name, "hash": vehicle_params.digest(), "parameters": rows})
            return
        if csv_out:
            import pandas as pd

            from ..io.tables import csv_text

            sys.stdout.write(csv_text(pd.DataFrame(rows), rounded=False))
            return
        _print_parameters(vehicle_params, rows)


def _print_parameters(vehicle_params, rows) -> None:
    from rich.markup import escape
    from rich.table import Table

    c = common.console()
    title = f"Parameters of '{vehicle_params.name}' (hash {vehicle_params.digest()})"
    widest = max(len(row["key"]) for row in rows)
    if c.width < widest + 60:  # too narrow for a table that keeps the keys whole: one block per parameter
        c.print(f"[bold]{escape(title)}[/bold]")
        for row in rows:
            c.print(f"{escape(row['key'])} = {row['value']:g}", soft_wrap=True)
            c.print(f"    {escape(row['source'])}; affects {escape(row['affects'])}. {escape(row['note'])}")
        return
    table = Table(title=title)
    table.add_column("key (unit in name)", no_wrap=True, min_width=widest)
    table.add_column("value", no_wrap=True)
    for column in ("source", "affects", "note"):
        table.add_column(column, overflow="fold")
    for row in rows:
        _add_row(table, row["key"], f"{row['value']:g}", row["source"], row["affects"], row["note"])
    c.print(table)


@app.command()
def stability(
    out: OutOption,
    vehicle: VehicleOption = "crh3",
    sets: SetOption = None,
    from_kmh: Annotated[float, typer.Option("--from-kmh", help="Lowest speed of the growth-rate grid [km/h].")] = 20.0,
    to_kmh: Annotated[float, typer.Option("--to-kmh", help="Highest speed of the growth-rate grid [km/h].")] = 500.0,
    json_out: JsonOption = False,
) -> None:
    """Hopf band and critical curves: growth rate against speed, band edges against P0 (Fig. 3a) and xi (Fig. 3b).

    Writes growth_rate.csv, critical_p0.csv, critical_xi.csv and stability.png to --out.
    """
    with common.handled_errors():
        require_positive("--from-kmh", from_kmh)
        require_positive("--to-kmh", to_kmh)
        from ..errors import InputError

        if to_kmh <= from_kmh:
            raise InputError(f"--to-kmh ({to_kmh:g}) must be greater than --from-kmh ({from_kmh:g})")
        params_ = common.load_vehicle_with_overrides(vehicle, sets)
        from ..analysis.frequency import critical_curves, growth_table
        from ..analysis.stability import hopf_band
        from ..io.tables import csv_text
        from ..plots import plot_stability

        band = hopf_band(params_)
        growth = growth_table(params_, from_kmh, to_kmh)
        curves = critical_curves(params_)
        with common.report(out, params_, **_band_manifest(band)) as staged:
            staged.write_text("growth_rate.csv", csv_text(growth))
            staged.write_text("critical_p0.csv", csv_text(curves["p0"]))
            staged.write_text("critical_xi.csv", csv_text(curves["xi"]))
            plot_stability(growth, curves, staged.path("stability.png"), title=f"vehicle '{params_.name}'")
        if json_out:
            common.print_json({"hopf_band": _band_dict(band), "files": [str(p) for p in staged.written]})
            return
        _print_band(band)
        common.print_written(staged.written, out)


def _print_band(band) -> None:
    if band is None:
        common.console().print("No Hopf band: steady sliding is stable at every speed searched.")
    else:
        common.console().print(
            f"Hopf band: {band.lower_kmh:.1f} - {band.upper_kmh:.1f} km/h "
            f"(beta {band.lower_beta:.3f} - {band.upper_beta:.3f})"
        )


DurationOption = Annotated[
    float,
    typer.Option(
        "--duration-s",
        help="Minimum simulated time per speed [s]; the last 0.5 s are measured. Extended (up to "
        "--max-duration-s) near the band edges until the transient has settled.",
    ),
]


@app.command()
def bifurcation(
    out: OutOption,
    from_kmh: Annotated[float, typer.Option("--from-kmh", help="First speed [km/h].")] = 90.0,
    to_kmh: Annotated[float, typer.Option("--to-kmh", help="Last speed [km/h].")] = 450.0,
    step_kmh: Annotated[float, typer.Option("--step-kmh", help="Speed step [km/h].")] = 10.0,
    duration_s: DurationOption = 2.0,
    max_duration_s: Annotated[
        float, typer.Option("--max-duration-s", help="Longest simulated time per speed [s].")
    ] = 20.0,
    workers: WorkersOption = None,
    vehicle: VehicleOption = "crh3",
    sets: SetOption = None,
    json_out: JsonOption = False,
) -> None:
    """Bifurcation diagram (Fig. 4a): limit-cycle amplitude and dominant frequency at each speed.

    Each speed is simulated in the time domain from a lateral kick, long enough for the transient to settle
    (8 e-folds of the linear growth rate; near the band edges the limit cycle builds up slowly). Writes
    bifurcation.csv and bifurcation.png.
    """
    with common.handled_errors():
        for name, value in (
            ("--from-kmh", from_kmh),
            ("--to-kmh", to_kmh),
            ("--step-kmh", step_kmh),
            ("--duration-s", duration_s),
        ):
            require_positive(name, value)
        from ..errors import InputError

        if to_kmh < from_kmh:
            raise InputError(f"--to-kmh ({to_kmh:g}) must not be below --from-kmh ({from_kmh:g})")
        if duration_s <= 0.5 or max_duration_s < duration_s:
            raise InputError("--duration-s must exceed the 0.5 s measuring window and not exceed --max-duration-s")
        common.require_workers(workers)
        params_ = common.load_vehicle_with_overrides(vehicle, sets)
        import numpy as np

        from ..analysis.stability import hopf_band
        from ..analysis.timedomain import bifurcation_sweep, bifurcation_table
        from ..io.tables import csv_text
        from ..plots import plot_bifurcation

        speeds_kmh = np.arange(from_kmh, to_kmh + 0.5 * step_kmh, step_kmh)
        cycles = common.with_progress(
            "simulating speeds",
            bifurcation_sweep,
            params_,
            list(kmh_to_ms(speeds_kmh)),
            duration_s=duration_s,
            workers=workers,
            max_duration_s=max_duration_s,
            total=len(speeds_kmh),
        )
        table = bifurcation_table(cycles)
        band = hopf_band(params_)
        with common.report(out, params_, **_band_manifest(band)) as staged:
            staged.write_text("bifurcation.csv", csv_text(table))
            plot_bifurcation(
                table, staged.path("bifurcation.png"), band=(band.lower_kmh, band.upper_kmh) if band else None
            )
        if json_out:
            common.print_json({"hopf_band": _band_dict(band), "rows": table.to_dict(orient="records")})
            return
        excited = table[table["self_excited"]]
        if len(excited):
            common.console().print(
                f"self-excited vibration at {len(excited)} of {len(table)} speeds; largest amplitude "
                f"{excited['amplitude_um'].max():.1f} um at "
                f"{excited.loc[excited['amplitude_um'].idxmax(), 'speed_kmh']:.0f} km/h"
            )
        _print_band(band)
        common.print_written(staged.written, out)


@app.command()
def calibrate(
    output: Annotated[Path, typer.Option("--output", help="Vehicle YAML to write (atomically).")],
    vehicle: VehicleOption = "crh3",
    fixed_frequency_hz: Annotated[
        float, typer.Option("--fixed-frequency-hz", help="Target fixed frequency f2 [Hz].")
    ] = 586.2,
    lower_beta: Annotated[
        float, typer.Option("--lower-beta", help="Target lower Hopf band edge beta1 [-] (beta = 1 is 180 km/h).")
    ] = 0.6,
    upper_beta: Annotated[float, typer.Option("--upper-beta", help="Target upper Hopf band edge beta2 [-].")] = 2.1,
    sets: SetOption = None,
) -> None:
    """Recompute the calibrated parameters (ky, cy, psi) from targets and write a vehicle YAML.

    ky is set by the fixed frequency; cy and the effective yaw angle psi by the two band edges at the vehicle's
    wheel load. Use your own fleet's measured f2 and band to calibrate to it. The shipped crh3.yaml is exactly
    what the defaults produce.
    """
    with common.handled_errors():
        from ..analysis.calibration import CalibrationTargets
        from ..analysis.calibration import calibrate as run_calibration
        from ..io.atomic import atomic_write_text
        from ..parameters import vehicle_to_yaml_text

        params_ = common.load_vehicle_with_overrides(vehicle, sets)
        targets = CalibrationTargets(fixed_frequency_hz, lower_beta, upper_beta)
        result = run_calibration(params_, targets)
        if output.is_dir():
            from ..errors import InputError

            raise InputError(f"{output}: is a directory, expected a file name for the vehicle YAML")
        atomic_write_text(output, vehicle_to_yaml_text(result.vehicle))
        v = result.vehicle
        common.console().print(
            f"calibrated: ky = {v.ky / 1e6:.7g} MN/m, cy = {v.cy / 1e3:.7g} kN s/m, psi = "
            f"{math.degrees(v.psi):.7g} deg; "
            f"achieved f2 = {result.achieved_frequency_hz:.3f} Hz, beta = {result.achieved_lower_beta:.4f} - "
            f"{result.achieved_upper_beta:.4f}; wrote {output}"
        )


def _band_manifest(band) -> dict:
    """The manifest fields of a report whose fixed frequency is the model's at the peak of the Hopf band."""
    return {
        "fixed_frequency_hz": band.frequency_at_peak_hz if band else None,
        "frequency_source": "model (eigenvalues)",
    }

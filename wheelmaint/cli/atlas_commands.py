"""The growth atlas: ``wheelmaint atlas build``, ``atlas show`` and ``atlas fingerprint``."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from . import common
from .options import JsonOption, SetOption, VehicleOption
from .root import app

atlas_app = typer.Typer(
    help="The growth atlas: the model's polygon growth precomputed over speed for one parameter set, so that "
    "plans answer without measuring. Build it once per vehicle (locally or on a Dask cluster), ship the file.",
    no_args_is_help=True,
)
app.add_typer(atlas_app, name="atlas")


BuildOutOption = Annotated[
    Path, typer.Option("--out", help="Atlas file to write (SQLite); an unfinished one is resumed.")
]
BuildWearLawOption = Annotated[
    list[str] | None,
    typer.Option("--wear-law", help="Wear law(s) to measure: paper, energy (repeatable; default: both)."),
]
ReferenceDiameterOption = Annotated[
    float | None,
    typer.Option(
        "--reference-diameter-mm",
        help="Diameter [mm] whose nearest orders the curves are measured at (default: 45 mm below the "
        "vehicle's new diameter, mid-life for CRH3).",
    ),
]
SchedulerOption = Annotated[
    str | None,
    typer.Option(
        "--scheduler",
        metavar="tcp://HOST:PORT",
        help="Run the points on this Dask distributed scheduler (pip install 'wheelmaint[cluster]'), "
        "tcp://HOST:PORT or tls://HOST:PORT; default: the local cores. A scheduler runs code on this "
        "machine (Dask unpickles the results it sends back), so it must be trusted: only this machine "
        "(loopback) is accepted unless --trust-scheduler is given.",
    ),
]
TrustSchedulerOption = Annotated[
    bool,
    typer.Option(
        "--trust-scheduler",
        help="Accept a --scheduler on another machine: you trust it and every worker it runs, as they can "
        "run code on this machine.",
    ),
]
TlsCaFileOption = Annotated[
    Path | None, typer.Option("--tls-ca-file", help="tls:// scheduler: the CA certificate that signed the scheduler's.")
]
TlsCertOption = Annotated[
    Path | None, typer.Option("--tls-cert", help="tls:// scheduler: this client's certificate (PEM).")
]
TlsKeyOption = Annotated[
    Path | None, typer.Option("--tls-key", help="tls:// scheduler: this client's private key (PEM).")
]
LocalWorkersOption = Annotated[
    int | None, typer.Option("--workers", help="Local worker processes (default: all cores).")
]
ConvergenceOption = Annotated[
    bool,
    typer.Option(
        "--convergence/--no-convergence",
        help="Re-measure a few points with twice the beats and twice "
        "the wear per run and record the differences in the provenance.",
    ),
]
MethodOption = Annotated[
    str,
    typer.Option(
        "--method",
        help="How each point is computed: time-domain (a spin-up and two seeded wear runs) or fast (the "
        "linearised limit cycle, docs/model.md; points of families 1 and 2 within 0.005 of an integer order, "
        "0.01 for family 2's coincident orders, still run in the time domain).",
    ),
]


@atlas_app.command("build")
def build(
    out: BuildOutOption,
    from_kmh: Annotated[float, typer.Option("--from-kmh", help="Lowest grid speed [km/h].")] = 150.0,
    to_kmh: Annotated[float, typer.Option("--to-kmh", help="Highest grid speed [km/h].")] = 380.0,
    step_kmh: Annotated[
        float, typer.Option("--step-kmh", help="Grid step [km/h]; plans interpolate in between.")
    ] = 10.0,
    wear_law: BuildWearLawOption = None,
    reference_diameter_mm: ReferenceDiameterOption = None,
    scheduler: SchedulerOption = None,
    trust_scheduler: TrustSchedulerOption = False,
    tls_ca_file: TlsCaFileOption = None,
    tls_cert: TlsCertOption = None,
    tls_key: TlsKeyOption = None,
    workers: LocalWorkersOption = None,
    convergence: ConvergenceOption = True,
    method: MethodOption = "time-domain",
    vehicle: VehicleOption = "crh3",
    sets: SetOption = None,
    json_out: JsonOption = False,
) -> None:
    """Measure the growth atlas of a vehicle: every grid speed x wear law x order family x detuning.

    Resumable: interrupted (Ctrl-C, SIGTERM, a killed worker, a crash, a lost cluster), in its points or in its
    convergence record, a rerun with the same arguments keeps what was finished and measures the rest. Each point
    costs a spin-up and two seeded wear runs; bench/atlas.py reports the wall time of the shipped CRH3 atlas on 2
    cores. --out must be a new file, or an atlas (an SQLite file of another program is refused). Exit codes: 0
    built, 2 bad input, 1 another failure, 130 interrupted (finished points are kept).
    """
    with common.handled_errors(f"interrupted; the finished points are kept in {out}: rerun to resume"):
        from ..atlas.fast import check_build_method
        from ..atlas.store import atlas_summary, build_atlas, check_wear_laws, cluster_tls, grid_speeds_kmh

        speeds = grid_speeds_kmh(from_kmh, to_kmh, step_kmh)
        check_build_method(method)
        common.require_workers(workers)
        laws = check_wear_laws(wear_law, name="--wear-law")
        tls = cluster_tls(scheduler, trust_scheduler=trust_scheduler, ca_file=tls_ca_file, cert=tls_cert, key=tls_key)
        params = common.load_vehicle_with_overrides(vehicle, sets)
        atlas = common.with_progress(  # build_atlas reports the grid's size
            "measuring atlas points",
            build_atlas,
            params,
            out,
            speeds,
            wear_laws=laws,
            reference_diameter_mm=reference_diameter_mm,
            workers=workers,
            scheduler=scheduler,
            trust_scheduler=trust_scheduler,
            tls=tls,
            convergence=convergence,
            method=method,
        )
        _answer(atlas_summary(atlas), json_out)


@atlas_app.command("show")
def show(
    atlas_file: Annotated[
        Path, typer.Argument(help="An atlas file (wheelmaint atlas build --out FILE).", show_default=False)
    ],
    json_out: JsonOption = False,
) -> None:
    """Summarise an atlas: its grid, wear laws and families, completeness, and provenance (parameter set, model
    version, settings, build, convergence)."""
    with common.handled_errors():
        from ..atlas.store import atlas_summary, load_atlas

        _answer(atlas_summary(load_atlas(atlas_file, allow_incomplete=True)), json_out)


@atlas_app.command("fingerprint")
def fingerprint(
    atlas_file: Annotated[Path, typer.Argument(help="A complete atlas file.", show_default=False)],
    check: Annotated[
        bool,
        typer.Option(
            "--check",
            help="Only run the recorded probe with this wheelmaint and compare (exit 1 when it is not reproduced); "
            "write nothing.",
        ),
    ] = False,
    vehicle: Annotated[
        str | None,
        typer.Option(
            "--vehicle",
            help="The atlas's parameter set: a preset name or a vehicle YAML (default: the preset the atlas names).",
        ),
    ] = None,
    json_out: JsonOption = False,
) -> None:
    """Record the model's behavioural fingerprint in an atlas, or check this wheelmaint against it.

    The probe (f2 and every mode, the Hopf band, short growth points of every family and wear law on both sides of
    the integer, a short time-domain run; about 10 s of one core) must first reproduce the atlas's own points where
    they coincide; it is then stored with its tolerances in the atlas's provenance, the growth table untouched.
    Later code may use the atlas
    while it reproduces the probe (docs/decisions.md).
    """
    with common.handled_errors():
        from ..atlas.store import check_fingerprint, record_fingerprint
        from ..errors import ModelError
        from ..parameters import load_vehicle
        from ..wear.fingerprint import model_version

        params = None if vehicle is None else load_vehicle(vehicle)
        if check:
            problems = check_fingerprint(atlas_file, params)
            if json_out:
                common.print_json({"path": str(atlas_file), "model_version": model_version(), "problems": problems})
            if problems:
                raise ModelError(
                    f"{atlas_file}: this wheelmaint (model version {model_version()}) does not reproduce the atlas's "
                    f"fingerprint ({len(problems)} probe value(s), first: {problems[0]}); rebuild the atlas"
                )
            if not json_out:
                common.console().print(
                    f"{atlas_file}: this wheelmaint (model version {model_version()}) reproduces the "
                    "atlas's fingerprint"
                )
            return
        fp = record_fingerprint(atlas_file, params)
        if json_out:
            common.print_json(fp)
            return
        values = sum(len(p["values"]) for p in fp["probes"])
        common.console().print(
            f"{atlas_file}: fingerprint of {len(fp['probes'])} probes ({values} values) recorded by model version "
            f"{fp['recorded_with']['model_version']}; verified with {', '.join(fp['verified_model_versions'])}"
        )


def _answer(summary: dict, json_out: bool) -> None:
    """An atlas's summary (:func:`~wheelmaint.atlas.reader.atlas_summary`) as JSON or as a table."""
    if json_out:
        common.print_json(summary)
    else:
        _print_summary(summary)


def _print_summary(summary: dict) -> None:
    from rich.markup import escape
    from rich.table import Table

    from ..wear.curves import family_name

    table = Table(title=f"Growth atlas {escape(summary['path'])}", show_header=False)
    table.add_column("what")
    table.add_column("value", overflow="fold")
    speeds = summary["speeds_kmh"]
    rows = [
        ("vehicle (parameter set hash)", f"{summary['vehicle']} ({summary['parameter_set_hash']})"),
        (
            "model version",
            f"{summary['model_version']}"
            + (
                "" if summary["model_version_matches_this_wheelmaint"] else "  (not this wheelmaint's: see fingerprint)"
            ),
        ),
        ("fingerprint", _fingerprint_line(summary["fingerprint"])),
        (
            "complete",
            f"{'yes' if summary['complete'] else 'no'}: {summary['points']} of {summary['points_total']} points",
        ),
        ("speeds [km/h]", f"{speeds['from']:g} - {speeds['to']:g} ({speeds['count']} grid speeds)"),
        ("wear laws", ", ".join(summary["wear_laws"])),
        ("order families", ", ".join(family_name(k) for k in summary["families"])),
        (
            "detunings",
            f"{len(summary['detunings'])} from {min(summary['detunings']):g} to {max(summary['detunings']):g}",
        ),
        ("reference diameter [mm]", f"{summary['reference_diameter_mm']:g}"),
        ("created", str(summary["created"])),
        ("build wall time [s]", str(summary["build_wall_s"])),
        ("built by", str(summary["build_method"])),
    ]
    for what, value in rows:
        table.add_row(escape(what), escape(value))
    c = common.console()
    c.print(table)
    if summary["convergence"]:
        worst = max(abs(r["difference"]) for r in summary["convergence"])
        c.print(f"convergence: {len(summary['convergence'])} re-measured points, largest change {worst:.3g} e-folds/mm")
    judged = summary["validation"] or {}
    if judged.get("against"):
        c.print(
            escape(
                f"validated against {judged['against']} ({judged['by']}): within the tolerance at {judged['within']} "
                f"of {judged['points']} points, of the reference's risk class at {judged['same_risk_class']}"
            )
        )


def _fingerprint_line(fingerprint: dict | None) -> str:
    if fingerprint is None:
        return "none (valid only for the code that built it: record one with `wheelmaint atlas fingerprint`)"
    return (
        f"{fingerprint['probes']} probes ({fingerprint['values']} values), recorded by model version "
        f"{(fingerprint['recorded_with'] or {}).get('model_version')}; {fingerprint['verdict']}"
    )

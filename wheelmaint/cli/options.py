"""The options of the commands, each defined once: typer ``Annotated`` aliases shared by two or more
commands, and the choices they take (:class:`WearLaw`, :class:`CsvDialect`)."""

from __future__ import annotations

from enum import StrEnum
from pathlib import Path
from typing import Annotated

import typer

VehicleOption = Annotated[
    str,
    typer.Option(
        "--vehicle",
        help="Vehicle parameter set: a shipped preset name (crh3) or a vehicle YAML file.",
        show_default=True,
    ),
]
SetOption = Annotated[
    list[str] | None,
    typer.Option(
        "--set",
        metavar="KEY=VALUE",
        help="Override one parameter for a what-if study, KEY as in the vehicle YAML "
        "(e.g. --set lateral_damping_kNs_per_m=80). Repeatable.",
    ),
]
JsonOption = Annotated[bool, typer.Option("--json", help="Print the answer as JSON on stdout (for scripts).")]
OutOption = Annotated[Path, typer.Option("--out", help="Report directory; files are written atomically.")]


AtlasOption = Annotated[
    str,
    typer.Option(
        "--atlas",
        metavar="shipped|none|FILE",
        help="Where the growth curves come from: 'shipped' (the atlas shipped for this parameter set, measured "
        "where it has none), 'none' (measure every curve now) or an atlas file (`wheelmaint atlas build`).",
    ),
]


def atlas_choice(value: str) -> str | Path | None:
    """The ``--atlas`` value as curves_for takes it: "shipped", "fast", None or a path."""
    return None if value == "none" else (value if value in ("shipped", "fast") else Path(value))


class CsvDialect(StrEnum):
    """CSV dialects: standard (comma, decimal point) and eu (semicolon, decimal comma)."""

    standard = "standard"
    eu = "eu"


_CSV_DIALECT_HELP = (
    "CSV files read and written: 'standard' (comma, decimal point) or 'eu' (semicolon, decimal comma, as a German "
    "or French Excel writes)."
)
#: --csv-dialect of a command that reads no fleet file (default: standard).
CsvDialectOption = Annotated[
    CsvDialect | None,
    typer.Option("--csv-dialect", help=f"{_CSV_DIALECT_HELP} Default: standard.", case_sensitive=False),
]
#: --csv-dialect of ``plan``, whose fleet file may name its own.
FleetCsvDialectOption = Annotated[
    CsvDialect | None,
    typer.Option(
        "--csv-dialect",
        help=f"{_CSV_DIALECT_HELP} Default: the fleet file's csv_dialect, else standard.",
        case_sensitive=False,
    ),
]


class WearLaw(StrEnum):
    """The wear laws (see wheelmaint.laws.wear)."""

    paper = "paper"
    energy = "energy"


WearLawOption = Annotated[
    WearLaw,
    typer.Option(
        "--wear-law",
        help="Wear law: 'paper' (eq. 19 as printed, Delta r = Kw Fy / (rho bw), the default) or 'energy' "
        "(friction power Fy vry over the rolled area). Both are calibrated to the natural wear rate.",
        case_sensitive=False,
    ),
]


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
WorkersOption = Annotated[int | None, typer.Option("--workers", help="Worker processes (default: all cores).")]

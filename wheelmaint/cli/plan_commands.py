"""The main job: ``wheelmaint plan fleet.yaml``."""

from __future__ import annotations

import contextlib
import dataclasses
import sys
from pathlib import Path
from typing import Annotated

import typer

from .common import console, handled_errors, print_json, progress_bar, require_workers, stdout_checked
from .options import FleetCsvDialectOption, JsonOption, SetOption, WearLaw, atlas_choice
from .root import app

#: Below this console width the table of wheelsets becomes a list (ids are never truncated).
_LIST_BELOW_COLUMNS = 100
#: Rows of a console table (trainsets, wheelsets needing action): the first in urgency order, then a
#: line saying how many more the CSV holds.
_CONSOLE_ROWS = 10


@app.command()
def plan(
    fleet_file: Annotated[
        Path,
        typer.Argument(
            help="Fleet YAML: vehicle, speed levels, wheel life, wear, turning cycle, wheelsets.", show_default=False
        ),
    ],
    out: Annotated[Path, typer.Option("--out", help="Report directory (written atomically).")] = Path(
        "wheelmaint-report"
    ),
    wear_law: Annotated[
        WearLaw | None,
        typer.Option(
            "--wear-law",
            help="Wear law to plan under, overriding the fleet file's wear.law: 'paper' (eq. 19, the default) or "
            "'energy'. Plan under both to see how much the answer depends on it.",
            case_sensitive=False,
        ),
    ] = None,
    atlas: Annotated[
        str | None,
        typer.Option(
            "--atlas",
            metavar="shipped|none|fast|FILE",
            help="Where the growth curves come from, overriding the fleet file's 'atlas': 'shipped', 'none' "
            "(measure now), 'fast' (compute now by the linear-response solver; docs/model.md) or an atlas file.",
        ),
    ] = None,
    sets: SetOption = None,
    csv_dialect: FleetCsvDialectOption = None,
    workers: Annotated[
        int | None, typer.Option("--workers", help="Worker processes for the model runs (default: all cores).")
    ] = None,
    outputs: Annotated[
        str | None,
        typer.Option(
            "--outputs",
            metavar="csv,html,xlsx,png",
            help="Which report files to write, comma-separated: csv (plan, risk, windows, trainsets and value.csv), "
            "html (plan.html), xlsx (plan.xlsx), png (life_chart.png), or 'all'. Overrides the fleet file's "
            "'outputs'; default all. manifest.json is always written.",
        ),
    ] = None,
    json_out: JsonOption = False,
) -> None:
    """Plan a fleet: the speed level of each trainset, and what to do with each wheelset at its next turning.

    Reads the fleet file, takes the model's growth of every polygon family at each level (from the growth
    atlas, or measured), and writes to --out: plan.csv (one row per wheelset: action, turning target and cut,
    unscheduled turning range, risk and probabilities, the reason), risk.csv (wheelset x level), trainsets.csv
    (one level per trainset, and why), windows.csv (the risk windows of each level), value.csv (the plan against a
    window-blind routine over the remaining life), plan.html (the plan to sort, filter and open per wheelset,
    offline), plan.xlsx (the same tables as a workbook), life_chart.png and manifest.json. --set KEY=VALUE plans a
    what-if vehicle (the growth is then measured for it). Exit codes: 0 planned, 2 bad input (one line naming
    file, line and field), 1 another failure, 130 interrupted (the previous report is left intact).
    """
    with handled_errors():
        from ..report.chart_worker import ChartWorker

        _import_for_plan()
        # forked once pandas and the planner are imported (the worker shares them, it does not import them
        # again): it sets matplotlib up on the second core while this process loads and plans, and is
        # killed if anything below fails or is interrupted
        with contextlib.ExitStack() as chart_stack:
            chart = ChartWorker.start() if _may_draw_chart(outputs) else None
            if chart is not None:
                chart_stack.enter_context(chart)
            _plan_and_write(fleet_file, out, csv_dialect, wear_law, atlas, outputs, sets, workers, json_out, chart)


def _may_draw_chart(outputs: str | None) -> bool:
    """Whether the report may hold the life chart (life_chart.png, or plan.html, which inlines it): not
    when --outputs leaves both out (the fleet file's own ``outputs`` is read later; a worker it makes
    needless is told to end)."""
    if outputs is None:
        return True
    from ..fleet.loader import parse_outputs

    return bool(set(parse_outputs(outputs, "--outputs")) & {"png", "html"})


def _import_for_plan() -> None:
    """The modules a plan needs, imported before the chart's worker is forked."""
    from ..fleet import loader  # noqa: F401
    from ..planning import planner  # noqa: F401
    from ..report import writer  # noqa: F401


def _plan_and_write(fleet_file, out, csv_dialect, wear_law, atlas, outputs, sets, workers, json_out, chart) -> None:
    """Load, plan, write the report (the life chart by ``chart``, if there is one) and print the answer."""
    from .._stages import stage
    from ..io.atomic import OutputDir
    from ..planning.planner import plan_fleet
    from ..report.writer import write_plan

    fleet = _load_with_options(fleet_file, csv_dialect, wear_law, atlas, outputs, sets, workers)
    # the report is locked from here (a second run into --out is refused at once), written whole, the
    # answer printed, and only then published in one step: exit code 0 if and only if it is published
    with OutputDir(out) as staged:
        progress, update = progress_bar("running the model at each speed level", 1)
        with stage("plan"), progress:
            result = plan_fleet(fleet, workers=workers, progress=update)
        with stage("write"):
            written = write_plan(result, staged, command_line=["wheelmaint"] + sys.argv[1:], chart=chart)
        with stage("console"), stdout_checked():
            if json_out:
                print_json(_json_payload(result, written))
            else:
                _print_summary(result, out, written)


def _load_with_options(fleet_file: Path, csv_dialect, wear_law, atlas, outputs, sets, workers):
    """The fleet file read (the "load" stage), with the command line's options over its settings
    (``workers`` only checked here)."""
    from .._stages import stage
    from ..fleet.loader import load_fleet

    require_workers(workers)

    with stage("load"):
        fleet = load_fleet(fleet_file, csv_dialect=str(csv_dialect) if csv_dialect else None)
    if wear_law is not None:
        fleet = dataclasses.replace(fleet, wear_law=str(wear_law))
    if atlas is not None:
        fleet = dataclasses.replace(fleet, atlas=atlas_choice(atlas))
    if outputs is not None:
        from ..fleet.loader import parse_outputs

        fleet = dataclasses.replace(fleet, outputs=parse_outputs(outputs, "--outputs"))
    if sets:
        from ..parameters import parse_overrides

        fleet = dataclasses.replace(fleet, vehicle=fleet.vehicle.with_overrides(parse_overrides(sets)))
    return fleet


def _json_payload(result, written) -> dict:
    from ..io.tables import records

    return {
        "summary": _summary(result),
        "plan": records(result.plan),
        "trainsets": records(result.trainsets),
        "value": records(result.value),
        "files": [str(p) for p in written],
    }


def _summary(result) -> dict:
    from ..report.summary import risk_counts

    fleet = result.fleet
    plan = result.plan
    return {
        "wheelsets": int(len(plan)),
        "trainsets": int(plan["trainset"].nunique()),
        "speed_levels_kmh": list(fleet.speed_levels_kmh),
        "wear_law": result.wear_law,
        "fixed_frequency_hz": {f"{k:g}": round(v, 3) for k, v in result.frequency_hz.items()},
        "fixed_frequency": result.frequency_source,
        "growth_source": result.growth_source,
        "actions": result.action_counts(),
        "risk_now": risk_counts(plan),
        "notes": result.notes,
    }


def _print_summary(result, out: Path, written) -> None:
    from rich.markup import escape
    from rich.table import Table

    c = console()
    fleet = result.fleet
    summary = _summary(result)
    levels = ", ".join(f"{v:g}" for v in fleet.speed_levels_kmh)
    c.print(
        f"[bold]{summary['wheelsets']} wheelsets[/bold] in {summary['trainsets']} trainsets; levels {levels} km/h; "
        f"wear law '{result.wear_law}'"
    )
    c.print(
        "f2: "
        + escape(result.frequency_source)
        + "; at each level: "
        + ", ".join(f"{lv:g} km/h: {f:.2f} Hz" for lv, f in result.frequency_hz.items())
    )
    c.print("speed: " + "; ".join(f"{lv:g} km/h {fleet.profile_for(lv).label}" for lv in fleet.speed_levels_kmh))
    c.print(f"growth curves: {escape(result.growth_source)}")
    counts = Table(title="Actions and risk now")
    counts.add_column("action")
    counts.add_column("wheelsets", justify="right")
    counts.add_column("risk now")
    counts.add_column("wheelsets", justify="right")
    actions = list(summary["actions"].items())
    risks = list(summary["risk_now"].items())
    risks += [("", "")] * (len(actions) - len(risks))
    for (action, n_action), (risk, n_risk) in zip(actions, risks, strict=True):
        counts.add_row(action, str(n_action), risk, str(n_risk))
    c.print(counts)
    _print_trainsets(c, result)
    _print_attention(c, result)
    _print_value(c, result)
    for note in result.notes:
        c.print(f"note: {escape(note)}")
    names = ", ".join(p.name for p in written)
    c.print(f"report written to {escape(str(out))}/ ({names})")


def _print_trainsets(c, result, n: int = _CONSOLE_ROWS) -> None:
    from rich.markup import escape
    from rich.table import Table

    from ..report.summary import trainsets_by_urgency

    ordered = trainsets_by_urgency(result)
    shown = ordered.head(n)
    rest = len(ordered) - len(shown)
    title = "Speed level of each trainset (reasons in trainsets.csv)"
    if rest:
        title = f"Speed level of the first {len(shown):,} of {len(ordered):,} trainsets, most urgent first"
    table = Table(title=title)
    table.add_column("trainset", no_wrap=True, min_width=max(8, int(shown["trainset"].astype(str).str.len().max())))
    table.add_column(escape("now [km/h]"), justify="right")
    table.add_column(escape("run at [km/h]"), justify="right")
    table.add_column("p_high wheelsets", justify="right")
    table.add_column("off-routine turnings", justify="right")
    for row in shown.itertuples(index=False):
        table.add_row(
            escape(str(row.trainset)),
            f"{row.current_speed_kmh:g}",
            f"{row.recommended_speed_kmh:g}",
            str(row.high_probability_wheelsets),
            str(row.off_routine_turnings),
        )
    c.print(table)
    if rest:
        c.print(f"{rest:,} more in trainsets.csv (every trainset, with its reason)")


def _km_range(from_km: float, to_km: float) -> str:
    """A visit's km range for people: "now", "now-8,000 km", "at 12,750 km" or "12,750-32,750 km"."""
    low, high = round(from_km), round(to_km)
    if high <= 0:
        return "now"
    if low <= 0:
        return f"now-{high:,} km"
    return f"at {high:,} km" if low == high else f"{low:,}-{high:,} km"


def _when(row) -> str:
    import math

    from ..planning.planner import Action

    visit = "" if row["visit"] != row["visit"] else f"visit {int(row['visit'])}: "
    if row["recommended_action"] == Action.UNSCHEDULED:
        text = visit + _km_range(row["unscheduled_from_km"], row["unscheduled_to_km"])
    elif row["recommended_action"] == Action.REPLACE and visit:
        text = visit + _km_range(row["replace_from_km"], row["replace_km"])
    elif math.isfinite(row["next_turning_km"]) and row["diameter_mm"] > row["diameter_at_horizon_mm"] - 1e9:
        text = f"next turning, {row['next_turning_km']:,.0f} km"
    else:
        text = "now"
    return text


def _turn_to(row) -> str:
    import math

    from ..planning.planner import Action

    value = (
        row["unscheduled_turn_to_diameter_mm"]
        if row["recommended_action"] == Action.UNSCHEDULED
        else (row["turn_to_diameter_mm"])
    )
    return f"{value:.2f}" if math.isfinite(value) else "-"


def _print_attention(c, result, n: int = _CONSOLE_ROWS) -> None:
    from rich.markup import escape
    from rich.table import Table

    from ..planning.planner import Action

    plan = result.plan
    needing = int((plan["recommended_action"] != Action.KEEP).sum())
    first = result.attention(n)
    if not len(first):
        c.print("No wheelset needs more than its routine turning.")
        return
    title = f"Needs action first: {len(first)} of {needing} (every row, with its reason, in plan.csv)"
    if c.width < _LIST_BELOW_COLUMNS:
        c.print(f"[bold]{escape(title)}[/bold]")
        for _, row in first.iterrows():  # two short lines per wheelset: the id is never cut
            c.print(
                f"- {escape(str(row['wheelset_id']))}: {row['diameter_mm']:.2f} mm at {row['current_speed_kmh']:g} "
                f"km/h, {escape(row['recommended_action'])}",
                overflow="fold",
            )
            c.print(f"    when: {_when(row)}; turn to {escape('[mm]')}: {_turn_to(row)}", overflow="fold")
        return
    table = Table(title=title)
    table.add_column("wheelset", no_wrap=True, min_width=int(first["wheelset_id"].astype(str).str.len().max()))
    table.add_column(escape("D [mm]"), justify="right")
    table.add_column(escape("now [km/h]"), justify="right")
    table.add_column("action", overflow="fold")
    table.add_column("when", overflow="fold")
    table.add_column(escape("turn to [mm]"), justify="right")
    for _, row in first.iterrows():
        table.add_row(
            escape(str(row["wheelset_id"])),
            f"{row['diameter_mm']:.2f}",
            f"{row['current_speed_kmh']:g}",
            escape(row["recommended_action"]),
            _when(row),
            _turn_to(row),
        )
    c.print(table)


def _print_value(c, result) -> None:
    from rich.markup import escape
    from rich.table import Table

    from ..planning.value import saving_sentence

    value = result.value
    if not len(value):
        return
    table = Table(title="Remaining life: the plan's policy against a window-blind routine (value.csv)")
    table.add_column("policy")
    for column in (
        "km per wheelset",
        "diameter turned off [mm]",
        "turnings",
        "e-folds in windows",
        "mean / max polygon at turning [um]",
        "cost [EUR per 1,000 wheelset-km]",
    ):
        # as wide as its longest word, so a narrow terminal wraps the header and never cuts a word
        table.add_column(escape(column), justify="right", min_width=max(map(len, column.split())))
    for _, row in value.iterrows():
        table.add_row(
            row["policy"],
            f"{row['km_run_per_wheelset']:,.0f}",
            f"{row['diameter_turned_off_mm']:,.1f}",
            f"{row['turnings']:,}",
            f"{row['efolds_in_windows']:,.1f}",
            f"{row['mean_amplitude_at_turning_um']:.2f} / {row['max_amplitude_at_turning_um']:.1f}",
            f"{row['cost_per_1000_wheelset_km_eur']:.3f}",
        )
    c.print(table)
    c.print(escape(saving_sentence(value, result.fleet)))

"""The typer application the commands register on: its help, its headings (:data:`COMMANDS`) and its
root options.

The command modules (``*_commands.py``) import :data:`app` from here and register on it;
:mod:`.app` imports them and holds the entry point (:func:`~wheelmaint.cli.app.main`), so no import
runs back up from a command to the entry point.
"""

from __future__ import annotations

import sys

import typer


class _SectionedGroup(typer.core.TyperGroup):
    """Plain click help (option names never cut), with the commands listed under their headings
    (``rich_help_panel``) in the order of :data:`COMMANDS`, each summary whole (wrapped, never cut)."""

    def list_commands(self, ctx) -> list[str]:
        order = [name for _, commands in COMMANDS for name in commands]
        names = list(self.commands)
        return sorted(names, key=lambda n: order.index(n) if n in order else len(order))

    def format_commands(self, ctx, formatter) -> None:
        sections: dict[str, list[tuple[str, str]]] = {}
        width = max((len(n) for n in self.commands), default=0)  # one column for every heading
        for name in self.list_commands(ctx):
            command = self.get_command(ctx, name)
            if command is None or command.hidden:
                continue
            panel = getattr(command, "rich_help_panel", None) or "Commands"
            summary = command.short_help or (command.help or "").split("\n\n")[0]
            sections.setdefault(str(panel), []).append((name.ljust(width), " ".join(summary.split())))
        for panel, rows in sections.items():
            with formatter.section(panel):
                formatter.write_dl(rows)


app = typer.Typer(
    name="wheelmaint",
    help=(
        "Reprofiling plans for high-speed train wheels, from the wheel-rail self-excited vibration model of "
        "Dong & Cao (2024).\n\n"
        "Start with `wheelmaint plan configs/fleet-example.yaml --out report`: one row per wheelset with the "
        "speed level, the diameter to turn it to at its next turning, its risk as a probability, and why. "
        "`wheelmaint fit-frequency` fits the fixed frequency f2 to a roundness campaign (a sharper plan); "
        "`wheelmaint windows` shows where over the wheel life polygons grow. The model commands show the "
        "physics behind them: a lateral self-excited vibration at a fixed frequency f2 in a band of speeds (the "
        "Hopf band), and a polygon of order n growing where n = f2 / f_rotation is close to a whole number. "
        "`wheelmaint COMMAND --help` explains each command."
    ),
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
    rich_markup_mode=None,  # plain click help: option names are never cut at 80 columns
    cls=_SectionedGroup,
)

#: The command list of ``wheelmaint --help``: heading, then each command with its one-line summary
#: (at most 60 characters, so that it fits one line at 80 columns beside the longest command name).
COMMANDS: tuple[tuple[str, dict[str, str]], ...] = (
    (
        "Planning",
        {
            "plan": "Plan a fleet: speed levels, turning diameters, risk, why.",
            "fit-frequency": "Fit f2 to a roundness campaign (measured polygon spectra).",
            "windows": "Where polygons grow over the wheel life, per speed level.",
        },
    ),
    (
        "The model",
        {
            "risk-map": "Polygon growth over speed x diameter, as a heat map.",
            "frequency": "The fixed frequency f2 and the Hopf band of speeds.",
            "stability": "Growth rate against speed; band edges (Fig. 3).",
            "bifurcation": "Limit-cycle amplitude and frequency per speed (Fig. 4a).",
            "wear": "Simulate the wear of the wheel's profile (Figs. 9, 10).",
        },
    ),
    (
        "Parameters, atlas and the paper",
        {
            "params": "Every parameter with its unit, value, source, effect.",
            "schema": "The fleet file's JSON Schema, for an editor's YAML checks.",
            "calibrate": "Recompute ky, cy, psi from f2 and the band edges.",
            "atlas": "Build or summarise a growth atlas (precomputed growth).",
            "reproduce": "Reproduce Figures 3-10 and test the paper's claims.",
        },
    ),
)


def _print_version(value: bool) -> None:
    if value:
        from .. import __version__

        sys.stdout.write(f"wheelmaint {__version__}\n")
        raise typer.Exit()


@app.callback()
def _root(
    version: bool = typer.Option(
        False, "--version", help="Print the wheelmaint version and exit.", is_eager=True, callback=_print_version
    ),
) -> None:
    """Options for every command: --debug (anywhere) shows the traceback of an unexpected error."""

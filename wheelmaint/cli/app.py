"""The typer application and its entry point.

Only typer is imported at start-up; every command imports the heavy modules (numba, scipy,
pandas, matplotlib) when it runs, so ``--help`` answers at once.
"""

from __future__ import annotations

import os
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


from . import atlas_commands, fit_commands, model_commands, plan_commands, reproduce_commands, wear_commands  # noqa: E402,F401  (registers the commands)


def _file_commands() -> None:
    """Put each registered command under its heading with its summary (from :data:`COMMANDS`)."""
    where = {name: (panel, summary) for panel, commands in COMMANDS for name, summary in commands.items()}
    infos = [*app.registered_commands, *app.registered_groups]
    for info in infos:
        name = info.name or info.callback.__name__.replace("_", "-")
        if name in where:  # a command not in COMMANDS is listed last, under "Commands" (a test flags it)
            info.rich_help_panel, info.short_help = where[name]
    for group in app.registered_groups:
        group.cls = _SectionedGroup


_file_commands()

#: Options that take several values after one flag (``--speed-kmh 300 250``), per command.
MULTI_VALUE_OPTIONS = {"windows": ("--speed-kmh",)}


def _is_number(token: str) -> bool:
    try:
        float(token)
    except ValueError:
        return False
    return True


def _expand_multi_value_options(argv: list[str]) -> list[str]:
    """Rewrite ``--speed-kmh 300 250`` as ``--speed-kmh 300 --speed-kmh 250`` for the commands above."""
    command = next((a for a in argv if not a.startswith("-")), None)
    flags = MULTI_VALUE_OPTIONS.get(command or "", ())
    out: list[str] = []
    current = None
    for token in argv:
        if token in flags:
            current = token
            out.append(token)
            continue
        if current and out[-1] != current and _is_number(token):
            out.extend((current, token))
            continue
        if not _is_number(token):
            current = None if token.startswith("-") else current
        out.append(token)
    return out


#: After SIGTERM, how long the run may take to unwind before it is ended outright [s] (README: a SIGTERM
#: stops any command within 2 s).
TERMINATE_GRACE_S = 1.8


def _terminate_like_interrupt() -> None:
    """Let SIGTERM (kill) unwind like Ctrl-C, so staged report files are cleaned up and workers stopped.

    Python runs a signal handler between bytecodes only, so a long call into compiled code (a kernel being
    compiled, a large solve) could hold the unwinding up. A watchdog thread of the C runtime (faulthandler's,
    which needs no interpreter lock) therefore ends the process with exit code 1 if it has not ended
    within :data:`TERMINATE_GRACE_S`. Nothing is lost: atlas points are committed one by one, and a report
    is published in one rename or not at all (the next run removes what the killed one staged).
    """
    import signal

    def raise_interrupt(signum, frame):
        import faulthandler

        global _GRACE_SINK, _TERMINATED
        _TERMINATED = True
        _GRACE_SINK = open(os.devnull, "w")  # noqa: SIM115 - kept open until the process ends
        faulthandler.dump_traceback_later(TERMINATE_GRACE_S, exit=True, file=_GRACE_SINK)
        raise KeyboardInterrupt

    try:
        signal.signal(signal.SIGTERM, raise_interrupt)
    except ValueError:  # not the main thread (e.g. an embedding application)
        pass


_GRACE_SINK = None
_TERMINATED = False  # a SIGTERM came: once the run has unwound, the process ends at once (_finish)


def _finish(code: int):
    """``sys.exit(code)``; after a SIGTERM, ``os._exit`` once stdout and stderr are flushed: the run has
    unwound (reports discarded, workers killed, atlas points committed) and the interpreter's own teardown
    (joining pool threads, freeing compiled code) may take seconds a stopped service does not have."""
    if _TERMINATED:
        for stream in (sys.stdout, sys.stderr):
            try:
                stream.flush()
            except (OSError, ValueError):
                pass
        os._exit(code)
    sys.exit(code)


#: Exit codes: the contract every command keeps (README, "Exit codes").
EXIT_DONE, EXIT_FAILED, EXIT_BAD_INPUT, EXIT_INTERRUPTED = 0, 1, 2, 130


def main(argv: list[str] | None = None) -> None:
    """Console entry point. Exit codes: 0 done, 2 bad input (one line on stderr naming the file, line and
    field), 1 a model or run failure (one line), 130 interrupted. No traceback reaches the user unless
    ``--debug`` (anywhere on the command line) asks for it: an unexpected exception is reported in one
    line that names the command and its inputs and points to ``--debug``.

    Usage errors are recognised by duck typing (``format_message`` and ``exit_code``), which
    covers click's exceptions and the copy of click that recent typer releases vendor.
    """
    from ..io.text import escape_for_terminal

    argv = list(sys.argv[1:] if argv is None else argv)
    debug = "--debug" in argv
    argv = _expand_multi_value_options([a for a in argv if a != "--debug"])
    _terminate_like_interrupt()
    try:
        result = app(args=argv, standalone_mode=False, prog_name="wheelmaint")
    except KeyboardInterrupt:
        sys.stderr.write("wheelmaint: interrupted\n")
        _finish(EXIT_INTERRUPTED)
    except Exception as exc:  # noqa: BLE001 - every exception ends as one line (or a traceback with --debug)
        if type(exc).__name__ == "Abort":
            sys.stderr.write("wheelmaint: interrupted\n")
            _finish(EXIT_INTERRUPTED)
        if hasattr(exc, "format_message") and hasattr(exc, "exit_code"):
            _usage_error(exc)
        if debug:
            raise
        command = next((a for a in argv if not a.startswith("-")), "")
        inputs = escape_for_terminal(" ".join(argv))
        detail = escape_for_terminal(" ".join(str(exc).split())[:300])
        sys.stderr.write(
            f"wheelmaint {command}: unexpected error ({type(exc).__name__}: {detail}) running `wheelmaint {inputs}`; "
            "rerun with --debug for the traceback\n"
        )
        _finish(EXIT_FAILED)
    _finish(result if isinstance(result, int) else EXIT_DONE)


def _usage_error(exc) -> None:
    if type(exc).__name__ == "NoArgsIsHelpError":  # no command given: the help is the answer
        sys.stdout.write(str(exc.format_message()).rstrip() + "\n")
        sys.exit(EXIT_BAD_INPUT)
    ctx = getattr(exc, "ctx", None)
    command = ctx.command_path if ctx is not None else "wheelmaint"
    message = " ".join(str(exc.format_message()).split())
    if not message:  # no arguments: the help has been printed, that is the whole answer
        sys.exit(exc.exit_code)
    hint = " (see --help)" if exc.exit_code == 2 else ""
    sys.stderr.write(f"{command}: error: {message}{hint}\n")
    sys.exit(exc.exit_code)

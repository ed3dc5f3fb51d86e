"""The entry point of the command line: imports every command module, which registers its commands on
the application (:data:`~wheelmaint.cli.root.app`), and runs it.

Only typer is imported at start-up; every command imports the heavy modules (numba, scipy,
pandas, matplotlib) when it runs, so ``--help`` answers at once.
"""

from __future__ import annotations

import os
import sys
from typing import Any

from . import (  # noqa: F401  (importing a command module registers its commands on app)
    atlas_commands,
    fit_commands,
    model_commands,
    plan_commands,
    reproduce_commands,
    schema_commands,
    wear_commands,
    windows_commands,
)
from .root import COMMANDS, _SectionedGroup, app


def _file_commands() -> None:
    """Put each registered command under its heading with its summary (from :data:`COMMANDS`)."""
    where = {name: (panel, summary) for panel, commands in COMMANDS for name, summary in commands.items()}
    infos: list[Any] = [*app.registered_commands, *app.registered_groups]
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

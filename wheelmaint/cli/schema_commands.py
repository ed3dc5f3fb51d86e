"""The schema command: the JSON Schema of the fleet file, for an editor's YAML language server."""

from __future__ import annotations

import enum
from pathlib import Path
from typing import Annotated

import typer

from . import common
from .root import app


class SchemaName(enum.StrEnum):
    """The files wheelmaint publishes a schema of."""

    fleet = "fleet"


@app.command("schema")
def schema_command(
    name: Annotated[SchemaName, typer.Argument(help="The file to describe: 'fleet' (the fleet file).")],
    out: Annotated[
        Path | None,
        typer.Option("--out", help="Write the schema to this file (atomically) instead of printing it."),
    ] = None,
) -> None:
    """Print the JSON Schema (draft 2020-12) of the fleet file, each key with its unit, range and reason.

    Save it (`wheelmaint schema fleet --out fleet.schema.json`) and put
    `# yaml-language-server: $schema=fleet.schema.json` at the top of a fleet file: an editor with a YAML
    language server then checks the file as it is typed. What needs several keys or the vehicle (a speed
    level above its maximum speed, an f2 far from the model's) is checked by `wheelmaint plan` at load.
    """
    with common.handled_errors(), common.stdout_checked():
        import json
        import sys

        from ..fleet.schema import json_schema
        from ..io.atomic import atomic_write_text

        text = json.dumps(json_schema(), indent=2, ensure_ascii=False) + "\n"
        if out is None:
            sys.stdout.write(text)
        else:
            atomic_write_text(out, text)

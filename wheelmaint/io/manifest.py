"""The manifest every report directory carries: what produced it, so a result can be traced."""

from __future__ import annotations

import hashlib
import json
import sys
from collections.abc import Iterable
from pathlib import Path
from typing import Any, Protocol


class ParameterSet(Protocol):
    """What a manifest reads of a parameter set (:class:`~wheelmaint.parameters.VehicleParameters`, a floor
    above this one): its name, the file it came from, its digest and its values in the vehicle file's units."""

    @property
    def name(self) -> str: ...

    @property
    def origin(self) -> str: ...

    def digest(self) -> str: ...

    def yaml_values(self) -> dict[str, float]: ...


__all__ = ["build_manifest", "manifest_text", "file_sha256"]


def file_sha256(path: Path) -> str:
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def build_manifest(
    vehicle: ParameterSet,
    *,
    fixed_frequency_hz: Any = None,
    frequency_source: str = "model",
    input_files: Iterable[Path] = (),
    extra: dict | None = None,
    command_line: list[str] | None = None,
) -> dict:
    """wheelmaint version, the parameter set and its hash, f2 and its source, input file hashes, the command line."""
    from .. import __version__

    inputs = {str(p): file_sha256(p) for p in input_files if p and Path(p).is_file()}
    if vehicle.origin and Path(vehicle.origin).is_file():
        inputs.setdefault(vehicle.origin, file_sha256(Path(vehicle.origin)))
    manifest = {
        "wheelmaint_version": __version__,
        "command_line": list(sys.argv if command_line is None else command_line),
        "vehicle": vehicle.name,
        "parameter_set_hash": vehicle.digest(),
        "parameters": vehicle.yaml_values(),
        "fixed_frequency_hz": fixed_frequency_hz,
        "fixed_frequency_source": frequency_source,
        "input_files_sha256": inputs,
    }
    manifest.update(extra or {})
    return manifest


def manifest_text(manifest: dict) -> str:
    def default(value):
        try:
            return float(value)
        except (TypeError, ValueError):
            return str(value)

    return json.dumps(manifest, indent=2, sort_keys=True, default=default) + "\n"

"""The fingerprint of an atlas: when an atlas is valid for this code, checked and recorded.

Moved from :mod:`wheelmaint.atlas.store` (issue 24), which still imports every public name.
"""

from __future__ import annotations

import datetime as dt
import os
import shutil
import sqlite3
import tempfile
import time
from pathlib import Path
from typing import Any

from ..errors import InputError, ModelError
from ..parameters import VehicleParameters
from ..wear.fingerprint import (
    FINGERPRINT_FORMAT,
    TOLERANCES,
    compare_probes,
    compare_with_table,
    measure_probes,
    model_version,
    plan_probes,
)
from .database import _connect, _version, _write_meta
from .points import atlas_points
from .reader import GrowthAtlas, load_atlas


def _atlas_vehicle(atlas: GrowthAtlas, vehicle: VehicleParameters | None) -> VehicleParameters:
    from ..parameters import load_vehicle

    chosen = load_vehicle(str(atlas.meta.get("vehicle", "crh3"))) if vehicle is None else vehicle
    if chosen.digest() != atlas.parameter_set_hash:
        raise InputError(
            f"{atlas.path}: the atlas was built for parameter set '{atlas.meta.get('vehicle')}' "
            f"({atlas.parameter_set_hash}), not '{chosen.name}' ({chosen.digest()}); give its --vehicle"
        )
    return chosen


def check_fingerprint(path: str | Path, vehicle: VehicleParameters | None = None) -> list[str]:
    """Run the probe of the atlas at ``path`` with this code, against its recorded fingerprint.

    Parameters
    ----------
    path : str or Path
        An atlas file holding a fingerprint (:func:`record_fingerprint`).
    vehicle : VehicleParameters, optional
        Its parameter set (default: the preset the atlas names).

    Returns
    -------
    list of str
        The probed quantities this code does not reproduce, one line each (empty: the atlas is
        valid for this code).

    Raises
    ------
    InputError
        For a bad atlas file, another parameter set, or an atlas without a fingerprint.
    """
    atlas = load_atlas(path)
    fingerprint = atlas.meta.get("fingerprint")
    if not fingerprint:
        raise InputError(f"{atlas.path}: the atlas holds no fingerprint; record one: `wheelmaint atlas fingerprint`")
    measured = measure_probes(_atlas_vehicle(atlas, vehicle), atlas.settings, fingerprint["probes"])
    return compare_probes(fingerprint["probes"], measured, fingerprint.get("tolerances"))


def record_fingerprint(path: str | Path, vehicle: VehicleParameters | None = None) -> dict[str, Any]:
    """Measure the probe with this code and record it in the atlas's provenance; the table is untouched.

    The probe must first reproduce the atlas's own stored values where it coincides with them
    (:func:`~wheelmaint.wear.fingerprint.compare_with_table`), and a fingerprint already recorded
    (which is then kept as it is, with this code's model version added to those verified). The
    file is replaced atomically; the growth table and its checksum stay as they are.

    Parameters
    ----------
    path : str or Path
        A complete atlas file.
    vehicle : VehicleParameters, optional
        Its parameter set (default: the preset the atlas names).

    Returns
    -------
    dict
        The fingerprint as recorded (``meta["fingerprint"]``).

    Raises
    ------
    ModelError
        When this code does not reproduce the atlas: it must be rebuilt.
    """
    atlas = load_atlas(path)
    chosen = _atlas_vehicle(atlas, vehicle)
    started = time.perf_counter()
    old = atlas.meta.get("fingerprint")
    probes = old["probes"] if old else _grid_probes(chosen, atlas.meta["grid"], atlas.meta.get("build_method"))
    measured = measure_probes(chosen, atlas.settings, probes)
    problems = compare_with_table(measured, atlas.table)
    if old:
        problems += compare_probes(old["probes"], measured, old.get("tolerances"))
    if problems:
        raise ModelError(
            f"{atlas.path}: this wheelmaint does not reproduce the atlas ({len(problems)} probe value(s), first: "
            f"{problems[0]}); rebuild it with `wheelmaint atlas build`"
        )
    version = model_version()
    if old:
        fingerprint = {**old, "verified_model_versions": sorted({*old.get("verified_model_versions", []), version})}
    else:
        fingerprint = _new_fingerprint(measured, version, round(time.perf_counter() - started, 1))
    _write_fingerprint(atlas.path, fingerprint)
    return fingerprint


def _grid_probes(vehicle: VehicleParameters, grid: dict[str, Any], method: str | None = None) -> list[dict[str, Any]]:
    """The probe set of an atlas grid (``meta["grid"]``) built by ``method``, for an atlas without a fingerprint."""
    points = atlas_points(
        vehicle,
        grid["speeds_kmh"],
        grid["wear_laws"],
        families=grid["families"],
        detunings=grid["detunings"],
        reference_diameter_mm=grid["reference_diameter_mm"],
    )
    return plan_probes(vehicle, grid, points, method or "time-domain")


def _new_fingerprint(measured: list[dict[str, Any]], version: str, probe_wall_s: float) -> dict[str, Any]:
    """A first fingerprint: the measured probe, the tolerances, who recorded it and the model version."""
    return {
        "format": FINGERPRINT_FORMAT,
        "probes": measured,
        "tolerances": {key: {"rtol": r, "atol": a} for key, (r, a) in TOLERANCES.items()},
        "recorded_with": {
            "model_version": version,
            "wheelmaint": _version(),
            "code": "wheelmaint.wear.fingerprint.measure_probes",
            "created": dt.datetime.now(dt.UTC).replace(microsecond=0).isoformat(),
            "probe_wall_s": probe_wall_s,
        },
        "verified_model_versions": [version],
    }


def _write_fingerprint(target: Path, fingerprint: dict[str, Any]) -> None:
    """Replace the atlas at ``target`` atomically by a copy whose provenance holds ``fingerprint``."""
    handle, name = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".tmp", dir=target.parent)
    os.close(handle)
    try:
        shutil.copyfile(target, name)
        with _connect(Path(name)) as connection:
            _write_meta(connection, {"fingerprint": fingerprint})
            connection.commit()
        os.replace(name, target)
    except (OSError, sqlite3.Error) as exc:
        Path(name).unlink(missing_ok=True)
        raise InputError(f"{target}: cannot record the fingerprint: {exc}") from None

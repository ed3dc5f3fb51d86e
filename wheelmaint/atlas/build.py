"""Building an atlas: the grid, the resumable build, its convergence figures, writing rows.

Moved from :mod:`wheelmaint.atlas.store` (issue 24), which still imports every public name.
"""

from __future__ import annotations

import datetime as dt
import sqlite3
import time
from collections.abc import Callable, Iterator, Sequence
from dataclasses import replace
from pathlib import Path

import pandas as pd

from ..errors import InputError
from ..laws.wear import WEAR_LAWS
from ..parameters import VehicleParameters
from ..wear.curves import DEFAULT_DETUNINGS
from ..wear.fingerprint import model_version
from ..wear.growth import FAMILIES, GrowthSettings
from .database import (
    _KEY,
    _SCHEMA,
    GROWTH_COLUMNS,
    _check_regular_file,
    _connect,
    _insert,
    _mark_verified,
    _provenance,
    _read_meta,
    _read_table,
    _settings_key,
    _store,
    _table_digest,
    _version,
    _write_meta,
)
from .distributed import TlsFiles, _dask_results, _local_results, _scheduler_client
from .points import AtlasPoint, _measure_point, _r, _reference_mm, _row, atlas_points
from .reader import GrowthAtlas, load_atlas
from .validity import record_fingerprint


def _grid_meta(points: Sequence[AtlasPoint], families, detunings, reference_mm: float) -> dict:
    return {
        "speeds_kmh": sorted({p.speed_kmh for p in points}),
        "wear_laws": [law for law in WEAR_LAWS if law in {p.wear_law for p in points}],
        "families": list(families),
        "detunings": [float(d) for d in detunings],
        "reference_diameter_mm": reference_mm,
    }


def _open_for_build(
    path: Path, vehicle: VehicleParameters, settings: GrowthSettings, grid: dict, method: str = "time-domain"
) -> set[tuple]:
    """Create or reopen the file; check that a reopened one is the same build. Returns the finished keys."""
    fresh = not path.exists() or path.stat().st_size == 0
    if not fresh:
        _check_regular_file(path)
        _check_is_atlas(path)
    with _connect(path, create=True) as connection:
        try:
            connection.executescript(_SCHEMA)
            meta = _read_meta(connection, path)
        except sqlite3.DatabaseError as exc:
            raise InputError(f"{path}: cannot build into this file: {exc}") from None
        if meta:
            same = (
                meta.get("parameter_set_hash") == vehicle.digest()
                and meta.get("model_version") == model_version()
                and meta.get("settings") == _settings_key(settings)
                and meta.get("grid", {}).get("detunings") == grid["detunings"]
                and meta.get("grid", {}).get("reference_diameter_mm") == grid["reference_diameter_mm"]
                and meta.get("build_method", "time-domain") == method
            )
            if not same:
                raise InputError(
                    f"{path}: holds an atlas of another parameter set, model version, settings, detuning grid or "
                    "build method; "
                    "give another --out"
                )
            grid = {
                **grid,
                "speeds_kmh": sorted(set(grid["speeds_kmh"]) | set(meta["grid"]["speeds_kmh"])),
                "wear_laws": [w for w in WEAR_LAWS if w in set(grid["wear_laws"]) | set(meta["grid"]["wear_laws"])],
                "families": sorted(set(grid["families"]) | set(meta["grid"]["families"])),
            }
        _write_meta(
            connection,
            _provenance(vehicle, settings, grid, complete=False, method=method),
        )
        connection.commit()
        done = connection.execute(f"SELECT {', '.join(_KEY)} FROM growth").fetchall()
    return {(_r(s), law, int(k), int(c), _r(d)) for s, law, k, c, d in done}


def _check_is_atlas(path: Path) -> None:
    """Refuse to build into an SQLite database that is not a wheelmaint atlas (adding tables to it would
    change another program's file): only the tables meta and growth, and meta stating the atlas format."""
    with _connect(path) as connection:
        try:
            connection.execute("PRAGMA query_only = 1")
            objects = connection.execute(
                "SELECT type, name FROM sqlite_master WHERE name NOT LIKE 'sqlite_autoindex_%'"
            ).fetchall()
            names = {name for _, name in objects}
            foreign = names - {"meta", "growth"} or any(kind != "table" for kind, _ in objects)
            if not foreign and "meta" in names:
                formats = connection.execute("SELECT value FROM meta WHERE key = 'format'").fetchall()
                has_rows = connection.execute("SELECT COUNT(*) FROM meta").fetchone()[0] > 0
                foreign = has_rows and not formats
        except sqlite3.DatabaseError as exc:
            raise InputError(f"{path}: cannot build into this file: {exc}") from None
    if foreign:
        raise InputError(
            f"{path}: is an SQLite database that is not a wheelmaint growth atlas; it is left untouched: give "
            "another --out"
        )


def check_wear_laws(wear_laws: Sequence[str] | None, *, name: str = "wear law") -> list[str]:
    """The wear laws of a build: ``wear_laws``, or every law of :data:`~wheelmaint.laws.wear.WEAR_LAWS`
    when None or empty.

    Raises
    ------
    InputError
        For a law that is not one of them (the message names it ``name``, e.g. ``--wear-law``).
    """
    laws = list(wear_laws or WEAR_LAWS)
    for law in laws:
        if law not in WEAR_LAWS:
            raise InputError(f"{name} must be one of {', '.join(WEAR_LAWS)}, got {law!r}")
    return laws


def build_atlas(
    vehicle: VehicleParameters,
    out: str | Path,
    speeds_kmh: Sequence[float],
    *,
    wear_laws: Sequence[str] = WEAR_LAWS,
    families: Sequence[int] = FAMILIES,
    detunings: Sequence[float] = DEFAULT_DETUNINGS,
    settings: GrowthSettings = GrowthSettings(),
    reference_diameter_mm: float | None = None,
    workers: int | None = None,
    scheduler: str | None = None,
    convergence: bool = True,
    progress: Callable[[int, int], None] | None = None,
    trust_scheduler: bool = False,
    tls: TlsFiles | None = None,
    method: str = "time-domain",
) -> GrowthAtlas:
    """Measure every point of the grid into the atlas file ``out`` (resumable; see the module docstring).

    Points run on ``workers`` local processes, or on the Dask distributed cluster at ``scheduler``
    (``tcp://host:port``, or ``tls://host:port`` with ``tls``; a host other than this machine only with
    ``trust_scheduler``, see :func:`check_scheduler_address`). Finished points are kept whatever happens;
    a rerun measures the rest.
    ``convergence`` re-measures a few points of every law, family and class (at the middle grid speed)
    with twice the beats and twice the wear per run at the end, and records the differences in the
    provenance.
    ``method`` "fast" computes the points by the linear-response solver (:mod:`wheelmaint.atlas.fast`;
    local workers only, no convergence record: its variants are of the wear runs).
    """
    from .fast import check_build_method

    check_build_method(method)
    if method == "fast" and scheduler:
        raise InputError("--method fast runs on the local cores; leave out --scheduler")
    check_wear_laws(wear_laws)
    path = Path(out)
    reference_mm = _reference_mm(vehicle, reference_diameter_mm)
    points = atlas_points(
        vehicle, speeds_kmh, wear_laws, families=families, detunings=detunings, reference_diameter_mm=reference_mm
    )
    grid = _grid_meta(points, families, detunings, reference_mm)
    client = _scheduler_client(scheduler, trust_scheduler, tls) if scheduler else None  # before the file exists
    try:
        convergence = convergence and method != "fast"
        return _build(vehicle, path, points, grid, settings, workers, scheduler, client, convergence, progress, method)
    finally:
        if client is not None:
            client.close()


def _build(
    vehicle, path, points, grid, settings, workers, scheduler, client, convergence, progress, method="time-domain"
) -> GrowthAtlas:
    """The build proper: points, then the convergence record, then the checksum and ``complete``.

    The file says ``complete`` only at the very end, in the transaction that records the checksum: a build
    stopped in any phase (its points, or the convergence re-measurements) is unfinished, and a rerun with
    the same arguments resumes it where it stopped. A rerun that measures no new point keeps the
    convergence record it finds.
    """
    finished = _open_for_build(path, vehicle, settings, grid, method)
    todo = [p for p in points if p.key not in finished]
    by_key = {p.key: p for p in points}
    started = time.perf_counter()
    total = len(points)
    if progress:
        progress(total - len(todo), total)
    with _connect(path, create=True) as connection:
        meta = _read_meta(connection, path)
        _write_meta(connection, {"points_total": len(finished | {p.key for p in points}), "complete": False})
        connection.commit()
        if method == "fast":  # the wear-run points first, longest first; the rest by speed and law (atlas.fast)
            results = _fast_results(vehicle, todo, settings, workers)
        else:
            jobs = [(vehicle, p, settings) for p in sorted(todo, key=lambda p: (p.speed_kmh, p.wear_law))]
            results = _dask_results(jobs, client, scheduler) if client is not None else _local_results(jobs, workers)
        done = total - len(todo)
        for key, measured in results:
            _store(connection, _row(by_key[key], measured))
            done += 1
            if progress:
                progress(done, total)
        wall = time.perf_counter() - started
        table = _read_table(connection, path)
        points_done = len(table) >= int(_read_meta(connection, path)["points_total"])
        extra = {
            "points": len(table),
            "built_with": {"wheelmaint": _version(), "scheduler": scheduler or f"local ({workers or 'all'} workers)"},
            "build_wall_s": round(float(meta.get("build_wall_s", 0.0)) + wall, 1),
            "created": dt.datetime.now(dt.UTC).replace(microsecond=0).isoformat(),
        }
        _write_meta(connection, extra)
        connection.commit()
    if points_done and convergence and (todo or not meta.get("convergence")):
        _record_convergence(path, vehicle, points, settings, workers)
    with _connect(path, create=True) as connection:
        digest = _table_digest(_read_table(connection, path))
        _write_meta(connection, {"table_sha256": digest, "complete": points_done})
        connection.commit()
        complete = bool(_read_meta(connection, path).get("complete"))
    _mark_verified(path, digest)
    if complete:  # a fast atlas's probe is its own solver's (wheelmaint.wear.fingerprint)
        record_fingerprint(path, vehicle)
    return load_atlas(path, allow_incomplete=True)


def _fast_results(vehicle, todo: Sequence[AtlasPoint], settings: GrowthSettings, workers) -> Iterator[tuple]:
    """(key, growth point) of every point of a fast build as its job finishes, on local workers."""
    from .._parallel import unordered_map
    from .fast import fast_jobs, measure_points_fast

    for measured in unordered_map(measure_points_fast, fast_jobs(vehicle, todo, settings), workers=workers):
        yield from measured


#: Points re-measured for the convergence record (every law, family and class, at the middle grid speed):
#: near the integer, where the curve varies fastest.
_CONVERGENCE_DETUNINGS = (0.0025, 0.01, -0.02)


def convergence_variants(settings: GrowthSettings) -> dict[str, GrowthSettings]:
    """The settings a growth figure is re-measured with to show it has converged: twice the beats
    (twice the revolutions at half the acceleration) and twice the radial wear per run."""
    return {
        "beats x2": replace(settings, beat_periods=2 * settings.beat_periods),
        "wear x2": replace(settings, radial_wear_um=2 * settings.radial_wear_um),
    }


def _record_convergence(path: Path, vehicle, points: Sequence[AtlasPoint], settings: GrowthSettings, workers) -> None:
    from .._parallel import parallel_map

    speeds = sorted({p.speed_kmh for p in points})
    middle = speeds[len(speeds) // 2]
    chosen = [p for p in points if p.speed_kmh == middle and p.nominal_detuning in _CONVERGENCE_DETUNINGS]
    variants = convergence_variants(settings)
    jobs = [(vehicle, p, s) for p in chosen for s in variants.values()]
    results = parallel_map(_measure_point, jobs, workers=workers)
    with _connect(path, create=True) as connection:
        table = _read_table(connection, path).set_index(list(_KEY))
        rows = []
        for i, p in enumerate(chosen):
            base = float(table.loc[p.key, "efolds_per_mm"])
            for j, name in enumerate(variants):
                other = results[i * len(variants) + j][1].efolds_per_mm
                rows.append(
                    {
                        "speed_kmh": p.speed_kmh,
                        "wear_law": p.wear_law,
                        "family": p.family,
                        "coincident": p.coincident,
                        "detuning": p.nominal_detuning,
                        "variant": name,
                        "efolds_per_mm": base,
                        "variant_efolds_per_mm": other,
                        "difference": other - base,
                    }
                )
        _write_meta(connection, {"convergence": rows})
        connection.commit()


def write_atlas(
    path: str | Path,
    vehicle: VehicleParameters,
    table: pd.DataFrame,
    *,
    settings: GrowthSettings = GrowthSettings(),
    families: Sequence[int] = FAMILIES,
    detunings: Sequence[float] = DEFAULT_DETUNINGS,
    reference_diameter_mm: float | None = None,
    source: str = "written",
) -> GrowthAtlas:
    """Write a complete atlas file from a growth table (columns :data:`GROWTH_COLUMNS`) in one go.

    For tables made elsewhere (a test's synthetic curves, another program's measurements); a model
    build uses :func:`build_atlas`. ``source`` is recorded in the provenance.
    """
    path = Path(path)
    if path.exists():
        path.unlink()
    reference_mm = _reference_mm(vehicle, reference_diameter_mm)
    grid = {
        "speeds_kmh": sorted({float(v) for v in table["speed_kmh"]}),
        "wear_laws": [w for w in WEAR_LAWS if w in set(table["wear_law"])],
        "families": list(families),
        "detunings": [float(d) for d in detunings],
        "reference_diameter_mm": reference_mm,
    }
    ordered = table.sort_values(list(_KEY)).reset_index(drop=True)[list(GROWTH_COLUMNS)]
    with _connect(path, create=True) as connection:
        connection.executescript(_SCHEMA)
        for row in ordered.to_dict("records"):
            _insert(connection, row, verb="INSERT")  # a key given twice is an error, not a silent replacement
        digest = _table_digest(_read_table(connection, path))
        _write_meta(
            connection,
            {
                **_provenance(vehicle, settings, grid, complete=True),
                "points": len(ordered),
                "points_total": len(ordered),
                "built_with": {"wheelmaint": _version(), "scheduler": source},
                "created": dt.datetime.now(dt.UTC).replace(microsecond=0).isoformat(),
                "table_sha256": digest,
            },
        )
        connection.commit()
    _mark_verified(path, digest)
    return load_atlas(path)

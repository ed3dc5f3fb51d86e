"""The growth atlas: the model's polygon growth precomputed over speed, for one parameter set.

Every answer the planner gives rests on growth curves g(delta) measured by the wear model
(:mod:`wheelmaint.wear.curves`). An atlas holds them over a grid of speeds x wear laws x order
families (and classes) x detunings, so that a vehicle engineer computes them once, on whatever
compute there is, and ships the file to the planners.

File format: one SQLite 3 database file (a documented, stable, single-file format that Python
reads with its standard library and pandas with ``pd.read_sql``):

- table ``growth``: one row per measured point (columns :data:`GROWTH_COLUMNS`), keyed by
  (speed_kmh, wear_law, family, coincident, nominal_detuning);
- table ``meta``: key/value provenance (JSON values): the parameter set's name, hash and values,
  the model version (:func:`model_version`, a hash of the physics code's syntax tree), the model's
  behavioural fingerprint (:mod:`wheelmaint.wear.fingerprint`: a probe set with its tolerances,
  which later code must reproduce for the atlas to stay valid), the measurement settings, the
  grid, the wheelmaint version, the build date and wall time, the convergence figures, whether the
  build is complete, and a SHA-256 of the growth table.

A build writes each point as it finishes, in its own transaction, so an interrupted build (Ctrl-C,
a killed worker, a crash, a lost cluster) keeps what was finished and a rerun measures only the
rest. Between grid speeds the curves are interpolated linearly in speed at each detuning
(validated by a test against a direct measurement at a mid-grid speed).
"""

from __future__ import annotations

import contextlib
import datetime as dt
import hashlib
import ipaddress
import json
import math
import os
import shutil
import socket
import sqlite3
import tempfile
import threading
import time
from collections.abc import Callable, Iterator, Sequence
from dataclasses import asdict, dataclass, field, replace
from pathlib import Path
from typing import Any
from urllib.parse import urlsplit

import numpy as np
import pandas as pd

from ..analysis.stability import stability_at
from ..errors import InputError, ModelError
from ..laws.wear import WEAR_LAWS
from ..model.kinematics import diameter_for_order, order_ratio
from ..parameters import VehicleParameters
from ..units import kmh_to_ms
from ..wear.curves import DEFAULT_DETUNINGS, GrowthCurve, growth_curves, reference_orders
from ..wear.evolution import WearSettings
from ..wear.fingerprint import (
    FINGERPRINT_FORMAT,
    TOLERANCES,
    compare_probes,
    compare_with_table,
    fingerprint_problem,
    fingerprint_summary,
    measure_probes,
    model_version,
    plan_probes,
)
from ..wear.growth import FAMILIES, GrowthPoint, GrowthSettings, measure_growth

__all__ = [
    "ATLAS_FORMAT",
    "GROWTH_COLUMNS",
    "AtlasPoint",
    "GrowthAtlas",
    "CurveSet",
    "model_version",
    "load_atlas",
    "shipped_atlas",
    "atlas_points",
    "build_atlas",
    "curves_for",
    "write_atlas",
    "atlas_summary",
    "record_fingerprint",
    "check_fingerprint",
]

#: Version of the file layout (tables and columns), not of the physics.
ATLAS_FORMAT = 1
GROWTH_COLUMNS = (
    "speed_kmh",
    "wear_law",
    "family",
    "coincident",
    "nominal_detuning",
    "detuning",
    "order",
    "diameter_mm",
    "order_ratio",
    "model_frequency_hz",
    "in_band",
    "resolved",
    "efolds_per_mm",
    "phase_rad_per_mm",
    "seed_free_um_per_mm",
    "revolutions",
    "radial_wear_um",
)
_KEY = ("speed_kmh", "wear_law", "family", "coincident", "nominal_detuning")
#: Reference diameter of an atlas: the order of each curve is the one nearest k n there. For CRH3
#: it is the middle of the 920 -> 830 mm life; another vehicle's default is 45 mm below its new
#: diameter.
_REFERENCE_BELOW_NEW_MM = 45.0


# --- points of a grid ---------------------------------------------------------------------------


@dataclass(frozen=True)
class AtlasPoint:
    """One growth point of an atlas grid: where to measure, and its key."""

    speed_kmh: float
    wear_law: str
    family: int
    coincident: bool
    nominal_detuning: float
    order: int
    diameter_m: float
    model_frequency_hz: float

    @property
    def key(self) -> tuple:
        return (_r(self.speed_kmh), self.wear_law, self.family, int(self.coincident), _r(self.nominal_detuning))


def _r(value: float) -> float:
    return round(float(value), 9)


def atlas_points(
    vehicle: VehicleParameters,
    speeds_kmh: Sequence[float],
    wear_laws: Sequence[str] = WEAR_LAWS,
    *,
    families: Sequence[int] = FAMILIES,
    detunings: Sequence[float] = DEFAULT_DETUNINGS,
    reference_diameter_mm: float | None = None,
) -> list[AtlasPoint]:
    """Every point of a grid, in a fixed order (speed, law, family, class, detuning)."""
    reference = _reference_mm(vehicle, reference_diameter_mm) / 1e3
    points = []
    for speed_kmh in speeds_kmh:
        v = kmh_to_ms(speed_kmh)
        f2 = float(stability_at(vehicle.replace(diameter=reference), v).frequency_hz)
        n = float(order_ratio(vehicle, v, reference, f2))
        for law in wear_laws:
            for k in families:
                for m, coincident in reference_orders(k, n):
                    for d in detunings:
                        diameter = float(diameter_for_order(vehicle, v, (m + d) / k, f2))
                        points.append(AtlasPoint(_r(speed_kmh), law, k, coincident, _r(d), m, diameter, f2))
    return points


def _reference_mm(vehicle: VehicleParameters, reference_diameter_mm: float | None) -> float:
    if reference_diameter_mm is not None:
        return float(reference_diameter_mm)
    return vehicle.diameter * 1e3 - _REFERENCE_BELOW_NEW_MM


def _measure_point(args) -> tuple[tuple, GrowthPoint]:
    """Worker job: measure one atlas point (module level, picklable); a fourth item "fast" computes
    it by the linear-response solver (:mod:`wheelmaint.atlas.fast`)."""
    vehicle, point, settings, *method = args
    if method and method[0] == "fast":
        from .fast import measure_point_fast

        return point.key, measure_point_fast(vehicle, point, settings)
    measured = measure_growth(
        vehicle,
        kmh_to_ms(point.speed_kmh),
        point.diameter_m,
        point.order,
        replace(settings, wear_law=point.wear_law),
        family=point.family,
        use_cache=False,
    )
    return point.key, measured


def _row(point: AtlasPoint, measured: GrowthPoint) -> dict:
    return {
        "speed_kmh": point.speed_kmh,
        "wear_law": point.wear_law,
        "family": point.family,
        "coincident": int(point.coincident),
        "nominal_detuning": point.nominal_detuning,
        "detuning": measured.detuning,
        "order": point.order,
        "diameter_mm": point.diameter_m * 1e3,
        "order_ratio": measured.order_ratio,
        "model_frequency_hz": point.model_frequency_hz,
        "in_band": int(measured.self_excited),
        "resolved": int(measured.resolved),
        "efolds_per_mm": measured.efolds_per_mm,
        "phase_rad_per_mm": measured.phase_rad_per_mm,
        "seed_free_um_per_mm": measured.seed_free_um_per_mm,
        "revolutions": measured.revolutions,
        "radial_wear_um": measured.radial_wear_um,
    }


# --- the file -----------------------------------------------------------------------------------


_SCHEMA = f"""
CREATE TABLE IF NOT EXISTS meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS growth (
    speed_kmh REAL NOT NULL, wear_law TEXT NOT NULL, family INTEGER NOT NULL, coincident INTEGER NOT NULL,
    nominal_detuning REAL NOT NULL, detuning REAL, "order" INTEGER NOT NULL, diameter_mm REAL NOT NULL,
    order_ratio REAL, model_frequency_hz REAL NOT NULL, in_band INTEGER NOT NULL, resolved INTEGER NOT NULL,
    efolds_per_mm REAL, phase_rad_per_mm REAL, seed_free_um_per_mm REAL, revolutions INTEGER,
    radial_wear_um REAL, PRIMARY KEY ({", ".join(_KEY)}));
"""


def _table_digest(table: pd.DataFrame) -> str:
    ordered = table.sort_values(list(_KEY)).reset_index(drop=True)[list(GROWTH_COLUMNS)]
    text = ordered.to_csv(index=False, float_format="%.17g", lineterminator="\n")
    return hashlib.sha256(text.encode()).hexdigest()


#: Files whose table matched its checksum in this process, by (path, mtime, size, checksum): the
#: check costs about 0.3 s on the shipped atlas and a planner script may load it many times.
_VERIFIED: set[tuple[str, int, int, str]] = set()


def _verified_key(path: Path, recorded: str | None) -> tuple[str, int, int, str]:
    stat = path.stat()
    return (str(path.resolve()), stat.st_mtime_ns, stat.st_size, str(recorded))


def _digest_matches(path: Path, table: pd.DataFrame, recorded: str | None) -> bool:
    key = _verified_key(path, recorded)
    if key in _VERIFIED:
        return True
    if _table_digest(table) != recorded:
        return False
    _VERIFIED.add(key)
    return True


def _mark_verified(path: Path, digest: str) -> None:
    """The file was just written with this digest: the next load need not hash it again."""
    _VERIFIED.add(_verified_key(path, digest))


@contextlib.contextmanager
def _connect(path: Path, *, create: bool = False) -> Iterator[sqlite3.Connection]:
    if not create:
        _check_regular_file(path)
    try:
        connection = sqlite3.connect(str(path), timeout=30.0)
    except sqlite3.Error as exc:
        raise InputError(f"{path}: cannot open the atlas: {exc}") from None
    try:
        yield connection
    finally:
        connection.close()


def _check_regular_file(path: Path) -> None:
    if not path.exists():
        raise InputError(f"{path}: atlas file not found")
    if not path.is_file():
        raise InputError(f"{path}: the atlas must be a regular file")
    with open(path, "rb") as handle:
        if handle.read(16) != b"SQLite format 3\x00":
            raise InputError(f"{path}: not a wheelmaint growth atlas (not an SQLite database file)")


def _read_meta(connection: sqlite3.Connection, path: Path) -> dict[str, Any]:
    try:
        rows = connection.execute("SELECT key, value FROM meta").fetchall()
    except sqlite3.DatabaseError as exc:
        raise InputError(f"{path}: the atlas file is damaged or truncated ({exc})") from None
    try:
        return {key: json.loads(value) for key, value in rows}
    except json.JSONDecodeError:
        raise InputError(f"{path}: the atlas provenance (table meta) is damaged") from None


def _write_meta(connection: sqlite3.Connection, meta: dict[str, Any]) -> None:
    connection.executemany(
        "INSERT OR REPLACE INTO meta (key, value) VALUES (?, ?)",
        [(key, json.dumps(value, sort_keys=True)) for key, value in meta.items()],
    )


#: What each column of the growth table may hold: (integer?, low, high, NULL allowed?, why). Growth
#: and phase are bounded by what the model can produce (the shipped CRH3 atlas stays within 85 e-folds/mm
#: and 74 rad/mm; 1,000 leaves a wide margin), the rest by what the grid and the measurement are.
ATLAS_RANGES: dict[str, tuple[bool, float, float, bool, str]] = {
    "speed_kmh": (False, 1.0, 1000.0, False, "a grid speed of 1-1,000 km/h"),
    "family": (True, min(FAMILIES), max(FAMILIES), False, f"an order family {min(FAMILIES)}-{max(FAMILIES)}"),
    "coincident": (True, 0.0, 1.0, False, "0 or 1"),
    "nominal_detuning": (False, -1.0, 1.0, False, "a detuning within +-1 order"),
    "detuning": (False, -1.0, 1.0, True, "a detuning within +-1 order"),
    "order": (True, 1.0, 10_000.0, False, "a polygon order of 1-10,000"),
    "diameter_mm": (False, 100.0, 3000.0, False, "a wheel diameter of 100-3,000 mm"),
    "order_ratio": (False, 0.0, 10_000.0, True, "an order ratio of 0-10,000"),
    "model_frequency_hz": (False, 1e-3, 1e5, False, "a frequency of 0.001 Hz-100 kHz"),
    "in_band": (True, 0.0, 1.0, False, "0 or 1"),
    "resolved": (True, 0.0, 1.0, False, "0 or 1"),
    "efolds_per_mm": (False, -1000.0, 1000.0, True, "a growth the model can produce, |e-folds/mm| <= 1,000"),
    "phase_rad_per_mm": (False, -10_000.0, 10_000.0, True, "a phase drift of |rad/mm| <= 10,000"),
    "seed_free_um_per_mm": (False, 0.0, 1e6, True, "a seed-free amplitude of 0-1e6 um/mm"),
    "revolutions": (True, 0.0, 1e9, True, "0-1e9 revolutions"),
    "radial_wear_um": (False, 0.0, 1e6, True, "a radial wear of 0-1e6 um"),
}


def _check_values(path: Path, table: pd.DataFrame) -> None:
    """Refuse a growth table with a value of the wrong type, not finite, NULL where it may not be, or
    outside :data:`ATLAS_RANGES`, naming the first bad row (its SQLite rowid) and column."""
    rowids = table["_rowid"].to_numpy()

    def refuse(mask: np.ndarray, column: str, why: str) -> None:
        if mask.any():
            i = int(np.argmax(mask))
            value = table[column].iloc[i]
            value = value.item() if isinstance(value, np.generic) else value
            raise InputError(
                f"{path}: growth table row {int(rowids[i])}: {column} = {value!r} is not {why}; the atlas is "
                "damaged or edited (rebuild it with `wheelmaint atlas build`)"
            )

    laws = table["wear_law"]
    refuse(~laws.isin(list(WEAR_LAWS)).to_numpy(), "wear_law", f"a wear law ({', '.join(WEAR_LAWS)})")
    for column, (integer, low, high, nullable, why) in ATLAS_RANGES.items():
        raw = table[column]
        is_text = raw.map(lambda v: isinstance(v, str | bytes)).to_numpy(dtype=bool)
        refuse(is_text, column, f"a number ({why})")
        values = pd.to_numeric(raw, errors="coerce").to_numpy(dtype=float)
        null = raw.isna().to_numpy()
        if not nullable:
            refuse(null, column, f"given (NULL; {why})")
        with np.errstate(invalid="ignore"):
            bad = ~null & ~(np.isfinite(values) & (values >= low) & (values <= high))
            if integer:
                bad |= ~null & np.isfinite(values) & (values != np.round(values))
        refuse(bad, column, why)


def _read_table(connection: sqlite3.Connection, path: Path) -> pd.DataFrame:
    try:
        table = pd.read_sql_query("SELECT rowid AS _rowid, * FROM growth", connection)
    except (sqlite3.DatabaseError, pd.errors.DatabaseError) as exc:
        raise InputError(f"{path}: the atlas file is damaged or truncated ({exc})") from None
    missing = [c for c in GROWTH_COLUMNS if c not in table.columns]
    if missing:
        raise InputError(f"{path}: the atlas table lacks the column(s) {', '.join(missing)}")
    _check_values(path, table)
    return table.sort_values(list(_KEY)).reset_index(drop=True)[list(GROWTH_COLUMNS)]


# --- the atlas object ---------------------------------------------------------------------------


@dataclass
class GrowthAtlas:
    """A loaded atlas: ``table`` (one row per growth point, :data:`GROWTH_COLUMNS`) and ``meta``.

    :meth:`curves` gives the growth curves of a wear law at any speed inside the grid
    (interpolated linearly in speed between grid speeds).
    """

    path: Path
    meta: dict[str, Any]
    table: pd.DataFrame = field(repr=False)

    def to_frame(self) -> pd.DataFrame:
        """The growth table: one row per measured point (:attr:`table`)."""
        return self.table

    @property
    def parameter_set_hash(self) -> str:
        return str(self.meta["parameter_set_hash"])

    @property
    def model_version(self) -> str:
        return str(self.meta["model_version"])

    @property
    def settings(self) -> GrowthSettings:
        return GrowthSettings(**self.meta["settings"])

    @property
    def complete(self) -> bool:
        return bool(self.meta.get("complete"))

    @property
    def wear_laws(self) -> tuple[str, ...]:
        return tuple(law for law in WEAR_LAWS if law in set(self.table["wear_law"]))

    def speeds_kmh(self, wear_law: str) -> np.ndarray:
        """Grid speeds [km/h] at which every curve of ``wear_law`` is complete."""
        at = self.table[self.table["wear_law"] == wear_law]
        expected = len(self.meta["grid"]["detunings"]) * sum(1 if k == 1 else 2 for k in self.meta["grid"]["families"])
        counts = at.groupby("speed_kmh").size()
        return np.array(sorted(counts[counts == expected].index), dtype=float)

    def covers(self, speed_kmh: float, wear_law: str) -> bool:
        """Whether ``speed_kmh`` lies within the complete grid of ``wear_law``."""
        speeds = self.speeds_kmh(wear_law)
        return bool(speeds.size and speeds[0] - 1e-9 <= speed_kmh <= speeds[-1] + 1e-9)

    def matches(self, vehicle: VehicleParameters, settings: GrowthSettings | None = None) -> str | None:
        """Why this atlas cannot serve ``vehicle`` (and ``settings``), or None when it can."""
        if self.parameter_set_hash != vehicle.digest():
            return (
                f"it was built for parameter set '{self.meta.get('vehicle')}' ({self.parameter_set_hash}), "
                f"not '{vehicle.name}' ({vehicle.digest()})"
            )
        problem = fingerprint_problem(self.meta, vehicle)
        if problem:
            return problem
        if settings is not None and _settings_key(settings) != _settings_key(self.settings):
            return "it was measured with other growth settings"
        return None

    def curves(self, speed_kmh: float, wear_law: str, vehicle: VehicleParameters) -> list[GrowthCurve]:
        """The curves of every family and class at ``speed_kmh`` (interpolated between grid speeds)."""
        speeds = self.speeds_kmh(wear_law)
        if not self.covers(speed_kmh, wear_law):
            raise InputError(
                f"{self.path}: the atlas covers {speeds[0]:g}-{speeds[-1]:g} km/h under the '{wear_law}' law, "
                f"not {speed_kmh:g} km/h"
                if speeds.size
                else f"{self.path}: the atlas has no complete curve under the '{wear_law}' law"
            )
        hi = int(np.searchsorted(speeds, speed_kmh - 1e-9))
        lo = hi if abs(speeds[hi] - speed_kmh) < 1e-9 else hi - 1
        at = self.table[self.table["wear_law"] == wear_law]
        v = kmh_to_ms(speed_kmh)
        reference = _reference_mm(vehicle, self.meta["grid"]["reference_diameter_mm"]) / 1e3
        linear = stability_at(vehicle.replace(diameter=reference), v)
        n = float(order_ratio(vehicle, v, reference, linear.frequency_hz))
        in_band = bool(linear.growth_rate > 0)
        out = []
        for k in self.meta["grid"]["families"]:
            for m, coincident in reference_orders(k, n):
                a = _grid_curve(at, speeds[lo], k, coincident)
                b = _grid_curve(at, speeds[hi], k, coincident)
                t = 0.0 if hi == lo else (speed_kmh - speeds[lo]) / (speeds[hi] - speeds[lo])
                detunings = a.index.to_numpy(dtype=float)
                grows_a, grows_b = a["grows"].all(), b["grows"].all()
                # near a band edge one neighbour may not vibrate: use the one that does (conservative)
                if grows_a and grows_b:
                    g = (1.0 - t) * a["efolds_per_mm"].to_numpy() + t * b["efolds_per_mm"].to_numpy()
                elif grows_a or grows_b:
                    g = (a if grows_a else b)["efolds_per_mm"].to_numpy()
                else:
                    g = np.full(detunings.size, np.nan)
                resolved = bool(a["resolved"].all() or b["resolved"].all()) and m <= WearSettings().filter_max_order
                curve = GrowthCurve(
                    v,
                    m,
                    float(linear.frequency_hz),
                    in_band,
                    detunings,
                    g,
                    [],
                    k,
                    wear_law,
                    resolved,
                    "atlas",
                    coincident,
                )
                out.append(curve)
        return out


def _grid_curve(at: pd.DataFrame, speed: float, family: int, coincident: bool) -> pd.DataFrame:
    rows = at[(at["speed_kmh"] == speed) & (at["family"] == family) & (at["coincident"] == int(coincident))]
    rows = rows.set_index("nominal_detuning").sort_index()
    # the measured detuning differs from the nominal one by the f2 drift with diameter (< 1e-5)
    return pd.DataFrame(
        {
            "efolds_per_mm": rows["efolds_per_mm"],
            "resolved": rows["resolved"] == 1,
            "grows": (rows["in_band"] == 1) & (rows["resolved"] == 1),
        }
    )


def _settings_key(settings: GrowthSettings) -> dict:
    key = asdict(settings)
    key.pop("wear_law", None)
    return key


def load_atlas(path: str | Path, *, allow_incomplete: bool = False) -> GrowthAtlas:
    """Read and check an atlas file. Raises :class:`~wheelmaint.errors.InputError` with one clear line
    for a missing, damaged, truncated, tampered or (unless ``allow_incomplete``) unfinished file."""
    path = Path(path)
    with _connect(path) as connection:
        try:
            connection.execute("PRAGMA query_only = 1")
            check = connection.execute("PRAGMA quick_check").fetchone()
        except sqlite3.DatabaseError as exc:
            raise InputError(f"{path}: the atlas file is damaged or truncated ({exc})") from None
        if not check or check[0] != "ok":
            raise InputError(f"{path}: the atlas file is damaged (SQLite check: {check[0] if check else 'no answer'})")
        meta = _read_meta(connection, path)
        table = _read_table(connection, path)
    for required in ("format", "parameter_set_hash", "model_version", "settings", "grid"):
        if required not in meta:
            raise InputError(f"{path}: the atlas provenance lacks '{required}'")
    if meta["format"] != ATLAS_FORMAT:
        raise InputError(f"{path}: atlas format {meta['format']}, this wheelmaint reads format {ATLAS_FORMAT}")
    atlas = GrowthAtlas(path, meta, table)
    if atlas.complete:
        if not _digest_matches(path, table, meta.get("table_sha256")):
            raise InputError(f"{path}: the atlas table does not match its recorded checksum (damaged or edited)")
    elif not allow_incomplete:
        done, total = len(table), int(meta.get("points_total", 0))
        stage = f"{done} of {total} points" if done < total else f"all {total} points, not its convergence record"
        raise InputError(
            f"{path}: the atlas build is unfinished ({stage}); rerun `wheelmaint atlas build` "
            "with the same arguments to finish it"
        )
    return atlas


def _shipped_paths() -> list[Path]:
    from importlib import resources

    folder = Path(str(resources.files("wheelmaint") / "presets"))
    return sorted(folder.glob("*-atlas.sqlite"))


def shipped_atlas(vehicle: VehicleParameters) -> GrowthAtlas | None:
    """The atlas shipped with wheelmaint for ``vehicle``'s parameter set and this model version, if any."""
    for path in _shipped_paths():
        try:
            atlas = load_atlas(path)
        except InputError:
            continue
        if atlas.matches(vehicle) is None:
            return atlas
    return None


# --- curves for a plan: from an atlas where it covers, measured otherwise -----------------------


@dataclass
class CurveSet:
    """Growth curves for some speeds, and where each came from (for the report)."""

    curves: list[GrowthCurve]
    from_atlas: list[float]  # speeds [km/h] answered from the atlas
    measured: list[float]  # speeds [km/h] measured now
    atlas: GrowthAtlas | None
    note: str

    def at(self, speed_kmh: float) -> list[GrowthCurve]:
        """The curves (every family and class) at one of the set's speeds."""
        return [c for c in self.curves if math.isclose(c.speed_ms, kmh_to_ms(speed_kmh), rel_tol=1e-12)]


def curves_for(
    vehicle: VehicleParameters,
    speeds_kmh: Sequence[float],
    *,
    wear_law: str,
    atlas: GrowthAtlas | str | Path | None = "shipped",
    settings: GrowthSettings | None = None,
    reference_diameter_m: float | None = None,
    workers: int | None = None,
    progress: Callable[[int, int], None] | None = None,
) -> CurveSet:
    """Growth curves of every family at each speed: from ``atlas`` where it covers the speed, measured
    (and cached) otherwise.

    ``atlas`` is an atlas, a path to one, ``"shipped"`` (the atlas shipped for this parameter set, if
    any), None (always measure) or ``"fast"`` (no atlas: compute now by the linear-response solver,
    :mod:`wheelmaint.wear.fastgrowth`, with the wear runs near the integer). An atlas given explicitly
    must match the vehicle and model version (else :class:`InputError`); the shipped one is simply not
    used when it does not.
    """
    settings = GrowthSettings(wear_law=wear_law) if settings is None else replace(settings, wear_law=wear_law)
    chosen: GrowthAtlas | None
    if isinstance(atlas, str) and atlas == "shipped":
        chosen = shipped_atlas(vehicle)
        if chosen is not None and chosen.matches(vehicle, settings) is not None:
            chosen = None
    elif atlas is None or (isinstance(atlas, str) and atlas == "fast"):
        chosen = None
    else:
        chosen = atlas if isinstance(atlas, GrowthAtlas) else load_atlas(atlas)
        problem = chosen.matches(vehicle, settings)
        if problem:
            raise InputError(f"{chosen.path}: this atlas cannot be used: {problem}")
    speeds = [float(v) for v in speeds_kmh]
    from_atlas = [v for v in speeds if chosen is not None and chosen.covers(v, wear_law)]
    to_measure = [v for v in speeds if v not in from_atlas]
    curves: dict[float, list[GrowthCurve]] = {}
    for v in from_atlas:
        curves[v] = chosen.curves(v, wear_law, vehicle)  # type: ignore[union-attr]
    if to_measure:
        reference = reference_diameter_m if reference_diameter_m is not None else _reference_mm(vehicle, None) / 1e3
        measured = growth_curves(
            vehicle,
            [kmh_to_ms(v) for v in to_measure],
            reference_diameter_m=reference,
            settings=settings,
            workers=workers,
            progress=progress,
            method="fast" if atlas == "fast" else "time-domain",
        )
        for v in to_measure:
            curves[v] = [c for c in measured if math.isclose(c.speed_ms, kmh_to_ms(v), rel_tol=1e-12)]
    ordered = [c for v in speeds for c in curves[v]]
    note = _source_note(chosen, from_atlas, to_measure, vehicle)
    if atlas == "fast":
        note += " by the linear-response solver (wear runs within 0.01 of an integer order)"
    return CurveSet(ordered, from_atlas, to_measure, chosen, note)


def _source_note(atlas, from_atlas, measured, vehicle) -> str:
    parts = []
    if from_atlas:
        parts.append(f"{', '.join(f'{v:g}' for v in from_atlas)} km/h from the growth atlas {atlas.path.name}")
    if measured:
        why = "no atlas for this parameter set" if atlas is None else "outside the atlas grid"
        parts.append(f"{', '.join(f'{v:g}' for v in measured)} km/h measured now ({why}; '{vehicle.name}')")
    return "; ".join(parts)


# --- building -----------------------------------------------------------------------------------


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


def _insert(connection: sqlite3.Connection, row: dict, verb: str = "INSERT OR REPLACE") -> None:
    columns = ", ".join(f'"{c}"' for c in GROWTH_COLUMNS)
    marks = ", ".join("?" for _ in GROWTH_COLUMNS)
    values = [None if isinstance(row[c], float) and math.isnan(row[c]) else row[c] for c in GROWTH_COLUMNS]
    connection.execute(f"{verb} INTO growth ({columns}) VALUES ({marks})", values)


def _store(connection: sqlite3.Connection, row: dict) -> None:
    _insert(connection, row)
    connection.commit()  # one transaction per point: an interruption keeps every finished one


def _provenance(
    vehicle: VehicleParameters, settings: GrowthSettings, grid: dict, *, complete: bool, method: str = "time-domain"
) -> dict:
    """The atlas's record of what it was measured with (the file's meta table)."""
    return {
        "build_method": method,
        "format": ATLAS_FORMAT,
        "vehicle": vehicle.name,
        "parameter_set_hash": vehicle.digest(),
        "parameters": vehicle.yaml_values(),
        "model_version": model_version(),
        "settings": _settings_key(settings),
        "grid": grid,
        "complete": complete,
    }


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
    for law in wear_laws:
        if law not in WEAR_LAWS:
            raise InputError(f"wear law must be one of {', '.join(WEAR_LAWS)}, got {law!r}")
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
        # sorted by speed and law, so a worker's points share the fast solver's limit cycle
        jobs = [(vehicle, p, settings, method) for p in sorted(todo, key=lambda p: (p.speed_kmh, p.wear_law))]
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
    if complete and method == "time-domain":  # the fingerprint pins the wear runs' figures
        record_fingerprint(path, vehicle)
    return load_atlas(path, allow_incomplete=True)


# --- the fingerprint: when this atlas is valid for this code -------------------------------------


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
    if old:
        probes = old["probes"]
    else:
        grid = atlas.meta["grid"]
        points = atlas_points(
            chosen,
            grid["speeds_kmh"],
            grid["wear_laws"],
            families=grid["families"],
            detunings=grid["detunings"],
            reference_diameter_mm=grid["reference_diameter_mm"],
        )
        probes = plan_probes(chosen, grid, points)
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
        fingerprint = {
            "format": FINGERPRINT_FORMAT,
            "probes": measured,
            "tolerances": {key: {"rtol": r, "atol": a} for key, (r, a) in TOLERANCES.items()},
            "recorded_with": {
                "model_version": version,
                "wheelmaint": _version(),
                "code": "wheelmaint.wear.fingerprint.measure_probes",
                "created": dt.datetime.now(dt.UTC).replace(microsecond=0).isoformat(),
                "probe_wall_s": round(time.perf_counter() - started, 1),
            },
            "verified_model_versions": [version],
        }
    target = atlas.path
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
    return fingerprint


def _version() -> str:
    from .. import __version__

    return __version__


def _local_results(jobs: list, workers: int | None) -> Iterator[tuple]:
    """Results as they finish, on local worker processes (Ctrl-C stops the pool at once)."""
    from .._parallel import unordered_map

    yield from unordered_map(_measure_point, jobs, workers=workers)


#: Seconds every step of reaching a scheduler may take: the TCP connection, Dask's handshake, the
#: client's start. A port that accepts but does not speak Dask is given up after this.
SCHEDULER_TIMEOUT_S = 5.0
_SCHEDULER_SCHEMES = ("tcp", "tls")


@dataclass(frozen=True)
class TlsFiles:
    """The files of a TLS connection to a Dask scheduler: the CA that signed the scheduler's
    certificate, and this client's certificate and key (Dask's ``Security`` options)."""

    ca_file: Path
    cert: Path
    key: Path


def check_scheduler_address(scheduler: str, *, trust_scheduler: bool = False) -> tuple[str, str, int]:
    """The (scheme, host, port) of a ``tcp://HOST:PORT`` or ``tls://HOST:PORT`` address.

    A malformed or unsupported address is an :class:`InputError`. So is a host that is not this
    machine (a loopback address) unless ``trust_scheduler``: Dask unpickles what a scheduler sends
    back, so a scheduler and its workers can run code on this machine.
    """
    try:
        address = urlsplit(scheduler)
        host, port = address.hostname, address.port
    except ValueError as exc:
        raise InputError(f"--scheduler {scheduler!r} is not an address like tcp://HOST:PORT ({exc})") from None
    if address.scheme not in _SCHEDULER_SCHEMES:
        raise InputError(
            f"--scheduler {scheduler!r}: unsupported transport "
            f"{(address.scheme + '://') if address.scheme else '(none)'}; give tcp://HOST:PORT, or tls://HOST:PORT "
            "with --tls-ca-file, --tls-cert and --tls-key"
        )
    if not host or port is None or address.path not in ("", "/") or address.query or address.fragment:
        raise InputError(f"--scheduler {scheduler!r} is not an address like {address.scheme}://HOST:PORT")
    try:
        infos = socket.getaddrinfo(host, port, type=socket.SOCK_STREAM)
    except (OSError, UnicodeError) as exc:
        raise InputError(f"--scheduler {scheduler!r}: cannot resolve {host} ({exc})") from None
    loopback = all(ipaddress.ip_address(str(info[4][0]).split("%")[0]).is_loopback for info in infos)
    if not loopback and not trust_scheduler:
        raise InputError(
            f"--scheduler {host} is not this machine: a Dask scheduler and its workers can run code here (results "
            "are unpickled), so only loopback is accepted; give --trust-scheduler if you trust it"
        )
    return address.scheme, host, port


def _scheduler_client(scheduler: str, trust_scheduler: bool, tls: TlsFiles | None):
    """A connected Dask client, every handshake bounded by :data:`SCHEDULER_TIMEOUT_S` (InputError if
    the address is bad, nothing answers, or what answers is not a Dask scheduler)."""
    scheme, host, port = check_scheduler_address(scheduler, trust_scheduler=trust_scheduler)
    if scheme == "tls" and tls is None:
        raise InputError(
            f"--scheduler {scheduler}: a tls:// scheduler needs --tls-ca-file, --tls-cert and --tls-key (the CA "
            "that signed the scheduler's certificate, and this client's certificate and key)"
        )
    if scheme == "tcp" and tls is not None:
        raise InputError(f"--scheduler {scheduler}: the --tls-* options need a tls:// address")
    if tls is not None:
        for what, file in (("--tls-ca-file", tls.ca_file), ("--tls-cert", tls.cert), ("--tls-key", tls.key)):
            if not Path(file).is_file():
                raise InputError(f"{file}: {what} not found")
    try:
        import dask
        from distributed import Client
        from distributed.security import Security
    except ImportError:
        raise InputError("--scheduler needs Dask: pip install 'wheelmaint[cluster]'") from None
    try:
        socket.create_connection((host, port), timeout=SCHEDULER_TIMEOUT_S).close()
    except OSError as exc:
        raise InputError(f"cannot reach the Dask scheduler at {scheduler}: {exc}") from None
    security = None
    if tls is not None:
        security = Security(
            tls_ca_file=str(tls.ca_file),
            tls_client_cert=str(tls.cert),
            tls_client_key=str(tls.key),
            require_encryption=True,
        )
    timeout = f"{SCHEDULER_TIMEOUT_S:g}s"
    config = {"distributed.comm.timeouts.connect": timeout}  # bounds the TCP connection and Dask's handshake
    outcome: dict[str, Any] = {}

    def connect() -> None:
        try:
            with dask.config.set(config):
                outcome["client"] = Client(scheduler, timeout=timeout, security=security)
        except Exception as exc:  # noqa: BLE001 - distributed raises OSError, TimeoutError, CommClosedError ...
            outcome["error"] = exc

    # Dask's own timeouts do not bound every step of its handshake (a port that accepts and stays silent
    # held it for more than 90 s): the client is made in a thread that is given up after the deadline
    connecting = threading.Thread(target=connect, daemon=True, name="wheelmaint-scheduler-connect")
    connecting.start()
    connecting.join(2 * SCHEDULER_TIMEOUT_S)
    if "client" in outcome:
        return outcome["client"]
    failure = outcome.get("error")
    detail = (" ".join(str(failure).split())[:200] or type(failure).__name__) if failure is not None else "no answer"
    raise InputError(
        f"cannot connect to a Dask scheduler at {scheduler} within {2 * SCHEDULER_TIMEOUT_S:g} s ({detail}); "
        "is it a Dask scheduler?"
    )


def _dask_results(jobs: list, client, scheduler: str | None) -> Iterator[tuple]:
    """Results as they finish, on an existing Dask distributed cluster."""
    from distributed import as_completed

    futures = client.map(_measure_point, jobs, pure=False)
    try:
        for future in as_completed(futures):
            yield future.result()
    except (OSError, TimeoutError) as exc:  # the cluster went away mid-run
        raise ModelError(f"lost the Dask cluster at {scheduler} mid-run ({exc}); finished points are kept") from None
    except Exception as exc:  # noqa: BLE001 - distributed wraps worker deaths in its own types
        if type(exc).__module__.startswith("distributed"):
            raise ModelError(
                f"the Dask cluster at {scheduler} failed mid-run ({type(exc).__name__}: {exc}); "
                "finished points are kept"
            ) from None
        raise
    finally:
        client.cancel(futures)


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


def atlas_summary(atlas: GrowthAtlas) -> dict:
    """What ``wheelmaint atlas show`` prints: grid, laws, completeness, provenance."""
    meta = atlas.meta
    grid = meta["grid"]
    return {
        "path": str(atlas.path),
        "vehicle": meta.get("vehicle"),
        "parameter_set_hash": atlas.parameter_set_hash,
        "model_version": atlas.model_version,
        "model_version_matches_this_wheelmaint": atlas.model_version == model_version(),
        "fingerprint": fingerprint_summary(atlas.meta),
        "complete": atlas.complete,
        "points": int(len(atlas.table)),
        "points_total": int(meta.get("points_total", len(atlas.table))),
        "speeds_kmh": {
            "from": min(grid["speeds_kmh"]),
            "to": max(grid["speeds_kmh"]),
            "count": len(grid["speeds_kmh"]),
        },
        "wear_laws": grid["wear_laws"],
        "families": grid["families"],
        "detunings": grid["detunings"],
        "reference_diameter_mm": grid["reference_diameter_mm"],
        "settings": meta["settings"],
        "created": meta.get("created"),
        "built_with": meta.get("built_with"),
        "build_wall_s": meta.get("build_wall_s"),
        "convergence": meta.get("convergence", []),
    }

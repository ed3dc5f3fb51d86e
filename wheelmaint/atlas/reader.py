"""The atlas object: reading an atlas file, the shipped atlas, and curves for a plan's speeds.

Moved from :mod:`wheelmaint.atlas.store` (issue 24), which still imports every public name.
"""

from __future__ import annotations

import math
import sqlite3
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from ..errors import InputError
from ..laws.names import WEAR_LAWS
from ..model.kinematics import order_ratio
from ..parameters import VehicleParameters
from ..units import kmh_to_ms
from ..wear.curves import GrowthCurve, growth_curves, reference_orders
from ..wear.evolution import WearSettings
from ..wear.fingerprint import fingerprint_problem, fingerprint_summary, model_version
from ..wear.growth import GrowthSettings
from .database import ATLAS_FORMAT, _connect, _digest_matches, _read_meta, _read_table, _settings_key
from .linear import cached_lateral_mode
from .points import _reference_mm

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
        table = self.table
        at = table[(table["wear_law"] == wear_law) & table["speed_kmh"].isin((speeds[lo], speeds[hi]))]
        v = kmh_to_ms(speed_kmh)
        reference = _reference_mm(vehicle, self.meta["grid"]["reference_diameter_mm"]) / 1e3
        frequency_hz, growth_rate = cached_lateral_mode(vehicle.replace(diameter=reference), v)
        n = float(order_ratio(vehicle, v, reference, frequency_hz))
        in_band = bool(growth_rate > 0)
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
                    frequency_hz,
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
        from ..wear.fastgrowth import FALLBACK_NOTE

        note += f" by the linear-response solver ({FALLBACK_NOTE})"
    return CurveSet(ordered, from_atlas, to_measure, chosen, note)


def _source_note(atlas, from_atlas, measured, vehicle) -> str:
    parts = []
    if from_atlas:
        parts.append(f"{', '.join(f'{v:g}' for v in from_atlas)} km/h from the growth atlas {atlas.path.name}")
    if measured:
        why = "no atlas for this parameter set" if atlas is None else "outside the atlas grid"
        parts.append(f"{', '.join(f'{v:g}' for v in measured)} km/h measured now ({why}; '{vehicle.name}')")
    return "; ".join(parts)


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
        "build_method": meta.get("build_method", "time-domain"),
        "validation": meta.get("validation"),
    }

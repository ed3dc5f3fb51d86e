"""The linearised model's answers that a plan from an atlas reads, cached on disk.

Reading an atlas's curves at a speed needs the lateral mode's f2 and growth rate there
(:func:`~wheelmaint.analysis.stability.stability_at`), and a plan states the Hopf band
(:func:`~wheelmaint.analysis.stability.hopf_band`). Both are pure functions of the parameter set and the
physics code, a few numbers each, but computing them loads numba (the compiled laws) and
scipy.optimize: about a second of start-up that a plan from an atlas otherwise never needs.

They are kept in ``cache_dir()/linear/<model version>/<parameter set digest>.json``: keyed by the
syntax tree hash of the physics code (:func:`~wheelmaint.wear.fingerprint.model_version`, which changes
whenever the physics can) and the parameter set's digest (every model parameter's value to 12
significant digits, as the growth cache is keyed), so a changed model or vehicle never reads another's
answer. Values are stored as JSON numbers, which read back to the
same bits (NaN included), so a cached answer equals a computed one exactly and a plan's files do not
depend on whether the cache was warm. A cache that cannot be written costs the computation once per
process.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from ..analysis.stability import HopfBand
from ..parameters import VehicleParameters

__all__ = ["cached_hopf_band", "cached_lateral_mode"]

#: This process's answers, by (model version, parameter set digest).
_MEMORY: dict[tuple[str, str], dict[str, Any]] = {}


def _path(version: str, digest: str) -> Path:
    from ..wear.growth import cache_dir

    return cache_dir() / "linear" / version / f"{digest}.json"


def _entries(vehicle: VehicleParameters) -> tuple[tuple[str, str], dict[str, Any]]:
    from ..wear.fingerprint import model_version

    key = (model_version(), vehicle.digest())
    if key not in _MEMORY:
        try:
            found = json.loads(_path(*key).read_text(encoding="utf-8"))
            _MEMORY[key] = found if isinstance(found, dict) else {}
        except (OSError, ValueError):
            _MEMORY[key] = {}
    return key, _MEMORY[key]


def _remember(key: tuple[str, str], entries: dict[str, Any], name: str, value: Any) -> None:
    from ..io.atomic import atomic_write_text

    entries[name] = value
    try:
        atomic_write_text(_path(*key), json.dumps(entries, sort_keys=True))
    except OSError:
        pass  # a read-only cache: computed again by the next process


def cached_lateral_mode(vehicle: VehicleParameters, speed_ms: float) -> tuple[float, float]:
    """(f2 [Hz], growth rate [1/s]) of the lateral mode at ``speed_ms`` [m/s]: the ``frequency_hz`` and
    ``growth_rate`` of :func:`~wheelmaint.analysis.stability.stability_at`, from the cache when this
    code has computed them for this parameter set before.

    Parameters
    ----------
    vehicle : VehicleParameters
        The parameter set (its wheel diameter included).
    speed_ms : float
        The running speed [m/s].

    Returns
    -------
    tuple of float
        The imaginary part of the lateral oscillatory pair / 2 pi [Hz] and the lateral mode's largest
        real part [1/s], bit for bit those of ``stability_at``.
    """
    key, entries = _entries(vehicle)
    name = f"lateral_mode {float(speed_ms)!r}"
    if name not in entries:
        from ..analysis.stability import stability_at

        result = stability_at(vehicle, speed_ms)
        _remember(key, entries, name, [float(result.frequency_hz), float(result.growth_rate)])
    frequency_hz, growth_rate = entries[name]
    return float(frequency_hz), float(growth_rate)


def cached_hopf_band(vehicle: VehicleParameters) -> HopfBand | None:
    """:func:`~wheelmaint.analysis.stability.hopf_band` of ``vehicle`` (its default search), from the
    cache when this code has computed it for this parameter set before.

    Parameters
    ----------
    vehicle : VehicleParameters
        The parameter set.

    Returns
    -------
    HopfBand or None
        The unstable speed interval (None: stable at every speed searched), equal to ``hopf_band``'s.
        A band that reaches the edge of the search range raises :class:`~wheelmaint.errors.ModelError`
        as ``hopf_band`` does (that outcome is not cached).
    """
    key, entries = _entries(vehicle)
    name = "hopf_band"
    if name not in entries:
        from ..analysis.stability import hopf_band

        band = hopf_band(vehicle)
        stored = None
        if band is not None:
            stored = [
                band.lower_ms,
                band.upper_ms,
                band.peak_speed_ms,
                band.peak_growth_rate,
                band.frequency_at_peak_hz,
            ]
        _remember(key, entries, name, stored)
    values = entries[name]
    return None if values is None else HopfBand(*(float(v) for v in values))

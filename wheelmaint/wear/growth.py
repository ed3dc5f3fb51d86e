"""Growth of a polygon order against detuning from the integer: the physics of a risk window.

A vibration at the fixed frequency f2 meets the wheel n = f2 / f1 = f2 pi D cos(psi) / v times per
revolution (eq. 20). The wear it writes carries f2 and its harmonics k f2 (the contact laws are
nonlinear, and the energy wear law is quadratic in the vibration), so polygon order m is excited
where k n is near m, for the *families* k = 1, 2, 3 (order n, 2n, 3n). How near? wheelmaint
measures it from the model, wear feedback included, against the family's own detuning
delta = k n - m:

1. spin the coupled model up to its limit cycle at speed v on a round wheel of diameter D;
2. from that same state run two wear runs whose profiles are seeded with +a and -a at order m;
3. the odd part ``(c_m(+a) - c_m(-a)) / 2`` is the response *linear* in the seed, so the
   seed-free accumulation of the limit cycle's own wear pattern cancels; its growth is stated as
   e-folds per millimetre of radial wear, ``ln|c_odd(W) / c_odd(0)| / W``. Each run removes the
   same radial wear and lasts at least six beats 1/|k n - m| of the vibration's k-th harmonic
   against the polygon, so the growth is averaged over their relative phase; so measured it does
   not depend on the wear acceleration factor or the number of revolutions (tests,
   ``bench/wear.py``);
4. the even part ``(c_m(+a) + c_m(-a)) / 2`` is that seed-free accumulation, reported in um of
   order-m amplitude per mm of radial wear.

Positive e-folds per mm mean that an existing order-m roughness grows as the wheel wears; negative
mean the contact wears it away. Orders above the profile filter (order 100: a contact patch about
15 mm long cannot resolve shorter waves) are smoothed by the contact and do not grow: such a point
is reported with ``resolved = False`` and no growth.
"""

from __future__ import annotations

import hashlib
import json
import math
import os
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from dataclasses import asdict, dataclass, replace
from pathlib import Path

import numpy as np

from .._parallel import started_map
from ..analysis.stability import longitudinal_mode_damped, stability_at
from ..errors import InputError
from ..laws.names import DEFAULT_WEAR_LAW
from ..model.kinematics import order_ratio
from ..parameters import VehicleParameters
from .evolution import Stage, WearSettings, run_wear_many, service_wear_per_revolution_m, spin_up

__all__ = [
    "FAMILIES",
    "GrowthSettings",
    "GrowthPoint",
    "measure_growth",
    "measure_growth_laws",
    "measure_growth_many",
    "started_growth_many",
    "cache_dir",
]

#: The order families: order k n for k = 1, 2, 3 (f2 and its second and third harmonics).
FAMILIES = (1, 2, 3)


@dataclass(frozen=True)
class GrowthSettings:
    """How a growth measurement is made (see the module docstring).

    seed_um: seed amplitude a [um]; small enough for a linear response.
    radial_wear_um: mean radial wear each measuring run removes [um]; the acceleration factor is
        chosen to hit it, so every point is measured over the same wear. 10.75 (a quarter of the
        43 um of the atlases before issue 26, round 7): within a few thousandths of an integer the
        growth is tens of e-folds per mm, and 43 um (or 21.5) took the seed out of its linear range
        there (family 1, paper law: 43 -> 76 -> 93 e-folds/mm at 43, 21.5, 10.75 um; family 2's
        coincident orders: sign changes); it costs nothing (the revolutions are set by the beats, the
        acceleration by this). Whether 10.75 is itself converged there is not shown.
    min_revolutions: fewest wear revolutions per run.
    beat_periods: the run covers at least this many beats 1/|k n - m| of the vibration against
        the polygon, so the growth is averaged over their relative phase (close to an integer the
        beat is long: k n - m = 0.0025 needs 2,400 revolutions).
    max_revolutions: cap on the revolutions per run (limits how close to the integer a point can be).
    wear_rate_mm_per_10k_km: natural wear the coefficient is calibrated to (per-mm results do not
        depend on it).
    wear_law: "paper" (eq. 19, the default) or "energy", see :mod:`wheelmaint.laws.wear`.
    time_step_s: target step of ``method`` [s]; RK4 at 4e-5 s shifts the limit-cycle frequency by < 0.003 Hz,
        but books the wear half a step late: growth figures 2-14 % low at 300 km/h (``bench/growth_point.py``).
        "dop853" at 4e-4 s with 10.75 um per run: inside the fast solver's fallback band within 5 % (or
        1 e-fold/mm) of 1e-4 s at every point of ``bench/convergence.py --fallback`` (docs/decisions.md,
        "Issue 26, round 7"); at 43 um it was not for family 2's coincident orders. It does not resolve the
        third harmonic 3 f2 ~ 1,760 Hz (0.7 cycles a step): family 3 is off by 0.2-0.8 e-folds/mm away
        from the integer (the fast solver, which builds the CRH3 atlas, linearises family 3 everywhere).
    method: integration kernel, "rk4" or "dop853" (see :class:`~wheelmaint.wear.evolution.WearSettings`).

    With these defaults, doubling the revolutions (and halving the acceleration) or doubling the
    wear per run (doubling the acceleration) changes the e-folds per mm by a few per cent
    (``docs/decisions.md``, tests, ``bench/wear.py``).
    """

    seed_um: float = 1.0
    radial_wear_um: float = 10.75
    min_revolutions: int = 300
    beat_periods: float = 6.0
    max_revolutions: int = 6000
    wear_rate_mm_per_10k_km: float = 0.05
    wear_law: str = DEFAULT_WEAR_LAW
    time_step_s: float = 4e-4
    method: str = "dop853"

    def revolutions_for(self, detuning: float) -> int:
        """Wear revolutions per run at family detuning ``k n - m``."""
        needed = self.beat_periods / abs(detuning) if detuning != 0 else float("inf")
        return int(min(self.max_revolutions, max(self.min_revolutions, math.ceil(needed - 1e-9))))

    def wear_settings(self, revolutions: int, diameter_m: float, *, hold_longitudinal: bool) -> WearSettings:
        """The wear-run settings of one measuring run: acceleration set to remove ``radial_wear_um``.

        ``hold_longitudinal``: the runs hold the longitudinal mode (``WearSettings.longitudinal`` False).
        A growth point reads the profile's spectrum and the mean wear, which the mode does not touch, so
        the figures are those of the full model bit for bit, at a seventh less a step (issue 26, round 8).
        :func:`measure_growth` holds it where the mode is damped
        (:func:`~wheelmaint.analysis.stability.longitudinal_mode_damped`); the spin-up always integrates it.
        """
        per_revolution = service_wear_per_revolution_m(self.wear_rate_mm_per_10k_km, diameter_m)
        acceleration = self.radial_wear_um * 1e-6 / (revolutions * per_revolution)
        return WearSettings(
            acceleration=acceleration,
            wear_rate_mm_per_10k_km=self.wear_rate_mm_per_10k_km,
            wear_law=self.wear_law,
            time_step_s=self.time_step_s,
            method=self.method,
            longitudinal=not hold_longitudinal,
        )


@dataclass(frozen=True)
class GrowthPoint:
    """Growth of polygon order ``order`` of family ``family`` at one speed and diameter.

    speed_ms [m/s], diameter_m [m]; order_ratio is n = f2 / f1 with the eigenvalue f2 [-];
    efolds_per_mm is the linear growth per mm of radial wear (NaN without vibration or when the
    order is above the profile filter) [1/mm]; phase_rad_per_mm the phase drift of the linear
    response [rad/mm]; seed_free_um_per_mm the accumulation of the limit cycle's own wear pattern
    at this order [um/mm]; radial_wear_um and revolutions describe the measuring run.
    """

    speed_ms: float
    diameter_m: float
    order: int
    order_ratio: float
    self_excited: bool
    efolds_per_mm: float
    phase_rad_per_mm: float
    seed_free_um_per_mm: float
    radial_wear_um: float
    revolutions: int = 0
    family: int = 1
    resolved: bool = True

    @property
    def detuning(self) -> float:
        """The family's detuning k n - m [-]."""
        return self.family * self.order_ratio - self.order


def cache_dir() -> Path:
    """Where model results are cached: $WHEELMAINT_CACHE_DIR or ~/.cache/wheelmaint."""
    root = os.environ.get("WHEELMAINT_CACHE_DIR")
    return Path(root) if root else Path.home() / ".cache" / "wheelmaint"


def _cache_key(
    vehicle: VehicleParameters, speed_ms: float, diameter_m: float, order: int, family: int, settings: GrowthSettings
) -> str:
    from .._jit import source_digest

    # the package source is part of the key, so a changed model never serves old results
    payload = json.dumps(
        {
            "v": vehicle.digest(),
            "speed": round(speed_ms, 9),
            "d": round(diameter_m, 9),
            "m": order,
            "k": family,
            "s": asdict(settings),
            "code": source_digest(),
        },
        sort_keys=True,
    )
    return hashlib.sha256(payload.encode()).hexdigest()[:24]


def _load_cached(key: str) -> GrowthPoint | None:
    path = cache_dir() / "growth" / f"{key}.json"
    try:
        return GrowthPoint(**json.loads(path.read_text()))
    except (OSError, ValueError, TypeError):
        return None


def _store_cached(key: str, point: GrowthPoint) -> None:
    from ..io.atomic import atomic_write_text

    try:
        atomic_write_text(cache_dir() / "growth" / f"{key}.json", json.dumps(asdict(point)))
    except OSError:
        pass  # a read-only cache only costs speed


def _check_family(family: int) -> None:
    if family not in FAMILIES:
        raise InputError(f"order family must be one of {', '.join(map(str, FAMILIES))}, got {family!r}")


def measure_growth(
    vehicle: VehicleParameters,
    speed_ms: float,
    diameter_m: float,
    order: int | None = None,
    settings: GrowthSettings = GrowthSettings(),
    *,
    family: int = 1,
    use_cache: bool = True,
) -> GrowthPoint:
    """Growth of polygon order ``order`` at (v [m/s], D [m]) against its family detuning k n - m.

    ``order`` defaults to the integer nearest k n for ``family`` k. Results are cached on disk,
    keyed by the parameter set, the point, the settings and the model's source.
    """
    return measure_growth_laws(
        vehicle, speed_ms, diameter_m, order, settings, [settings.wear_law], family=family, use_cache=use_cache
    )[0]


def measure_growth_laws(
    vehicle: VehicleParameters,
    speed_ms: float,
    diameter_m: float,
    order: int | None,
    settings: GrowthSettings,
    wear_laws: Sequence[str],
    *,
    family: int = 1,
    use_cache: bool = True,
) -> list[GrowthPoint]:
    """:func:`measure_growth` of one point under each of ``wear_laws`` (``settings`` with that
    ``wear_law``), the laws' seeded runs side by side from one spin-up (it wears nothing, so it is the
    same for every law).

    Parameters
    ----------
    vehicle : VehicleParameters
    speed_ms, diameter_m : float
        Running speed [m/s] and wheel diameter [m].
    order : int or None
        Polygon order m; None: the integer nearest k n.
    settings : GrowthSettings
        The measurement's settings; their ``wear_law`` is replaced by each of ``wear_laws``.
    wear_laws : sequence of str
    family : int
        Order family k (1, 2, 3).
    use_cache : bool
        Whether points come from (and go to) the on-disk growth cache.

    Returns
    -------
    list of GrowthPoint
        One per law, in order, each bit for bit what :func:`measure_growth` returns for it.
    """
    _check_family(family)
    wheel = vehicle.replace(diameter=diameter_m, a0=0.0)
    linear = stability_at(wheel, speed_ms)
    n = float(order_ratio(wheel, speed_ms, diameter_m, linear.frequency_hz))
    m = int(round(family * n)) if order is None else int(order)
    each = [settings if law == settings.wear_law else replace(settings, wear_law=law) for law in wear_laws]
    keys = [_cache_key(wheel, speed_ms, diameter_m, m, family, s) for s in each]
    points = [_load_cached(key) if use_cache else None for key in keys]
    todo = [i for i, point in enumerate(points) if point is None]
    nan = float("nan")
    if not todo:
        pass
    elif linear.growth_rate <= 0.0:
        for i in todo:
            points[i] = GrowthPoint(speed_ms, diameter_m, m, n, False, nan, nan, 0.0, 0.0, 0, family)
    elif m > WearSettings().filter_max_order:
        for i in todo:
            points[i] = GrowthPoint(speed_ms, diameter_m, m, n, True, nan, nan, 0.0, 0.0, 0, family, resolved=False)
    else:
        measured = _measure(wheel, speed_ms, diameter_m, m, n, family, [each[i] for i in todo])
        for i, point in zip(todo, measured, strict=True):
            points[i] = point
    if use_cache:
        for i in todo:
            _store_cached(keys[i], points[i])  # type: ignore[arg-type]
    return points  # type: ignore[return-value]


def _measure(wheel, speed_ms, diameter_m, m, n, family, each: Sequence[GrowthSettings]) -> list[GrowthPoint]:
    """The seeded runs of every settings in ``each`` (they differ in the wear law only) side by side."""
    from ..model.profile import polygon_profile  # numba: loaded when a point is measured, not at import

    revolutions = each[0].revolutions_for(family * n - m)
    # an undamped longitudinal mode is integrated, so that the full model's divergence check still applies
    hold = longitudinal_mode_damped(wheel, speed_ms)
    wear = [s.wear_settings(revolutions, diameter_m, hold_longitudinal=hold) for s in each]
    round_wheel = np.zeros(wear[0].profile_points)
    x0 = spin_up(wheel, speed_ms, round_wheel, wear[0])
    seed = each[0].seed_um * 1e-6
    signs = (1.0, -1.0)
    # the +seed and -seed runs of every law side by side: one kernel call and one transform per revolution
    runs = run_wear_many(
        wheel,
        [Stage(speed_ms, revolutions)],
        [polygon_profile(m, sign * seed) for _ in each for sign in signs],
        settings=wear[0],
        start_state=x0,
        wear_laws=[w.wear_law for w in wear for _ in signs],
    )
    points = []
    for plus, minus in zip(runs[::2], runs[1::2], strict=True):
        c_plus, c_minus = plus.spectra[:, m], minus.spectra[:, m]
        odd = 0.5 * (c_plus - c_minus)
        even = 0.5 * (c_plus + c_minus)
        worn_mm = 0.5 * (plus.total_removed_m + minus.total_removed_m) * 1e3
        efolds = math.log(abs(odd[-1]) / abs(odd[0])) / worn_mm
        phase = float(np.angle(odd[-1] / odd[0])) / worn_mm
        seed_free = abs(even[-1]) * 1e6 / worn_mm
        points.append(
            GrowthPoint(speed_ms, diameter_m, m, n, True, efolds, phase, seed_free, worn_mm * 1e3, revolutions, family)
        )
    return points


def _cached_point(vehicle, speed_ms, diameter_m, order, family, settings) -> GrowthPoint | None:
    wheel = vehicle.replace(diameter=diameter_m, a0=0.0)
    if order is None:
        linear = stability_at(wheel, speed_ms)
        order = int(round(family * order_ratio(wheel, speed_ms, diameter_m, linear.frequency_hz)))
    return _load_cached(_cache_key(wheel, speed_ms, diameter_m, int(order), family, settings))


def _job(args):
    vehicle, speed_ms, diameter_m, order, family, settings, use_cache = args
    return measure_growth(vehicle, speed_ms, diameter_m, order, settings, family=family, use_cache=use_cache)


def measure_growth_many(
    vehicle: VehicleParameters,
    points: Sequence[tuple],
    settings: GrowthSettings = GrowthSettings(),
    *,
    workers: int | None = None,
    progress: Callable[[int, int], None] | None = None,
    use_cache: bool = True,
) -> list[GrowthPoint]:
    """:func:`measure_growth` at many points, in parallel.

    Each point is (speed [m/s], diameter [m], order or None) or (speed, diameter, order, family).
    Cached points return at once; results keep the order of ``points`` whatever the worker count.
    """
    with started_growth_many(vehicle, points, settings, workers=workers, use_cache=use_cache) as collect:
        return collect(progress)


@contextmanager
def started_growth_many(
    vehicle: VehicleParameters,
    points: Sequence[tuple],
    settings: GrowthSettings = GrowthSettings(),
    *,
    workers: int | None = None,
    use_cache: bool = True,
) -> Iterator[Callable[[Callable[[int, int], None] | None], list[GrowthPoint]]]:
    """:func:`measure_growth_many` started on the workers at once and collected later.

    The caller does other work inside the ``with`` block (the fast solver its linearised points, while
    the workers run the wear runs); the function it yields waits for the points, in the order of
    ``points``, with ``progress(done, total)``. Leaving the block before collecting stops the workers.
    """
    full = [(float(p[0]), float(p[1]), p[2], int(p[3]) if len(p) > 3 else 1) for p in points]
    for _, _, _, family in full:
        _check_family(family)
    jobs = [(vehicle, v, d, m, k, settings, use_cache) for v, d, m, k in full]
    results: list[GrowthPoint | None] = [None] * len(jobs)
    if use_cache:  # read cached points here; only the rest goes to the worker pool
        for i, (v, d, m, k) in enumerate(full):
            results[i] = _cached_point(vehicle, v, d, m, k, settings)
    todo = [i for i, r in enumerate(results) if r is None]
    done_before = len(jobs) - len(todo)

    with started_map(_job, [jobs[i] for i in todo], workers=workers) as measured:

        def collect(progress: Callable[[int, int], None] | None = None) -> list[GrowthPoint]:
            if progress and done_before:
                progress(done_before, len(jobs))
            step = (lambda k, _n: progress(done_before + k, len(jobs))) if progress else None
            for i, point in zip(todo, measured(step), strict=True):
                results[i] = point
            return results  # type: ignore[return-value]

        yield collect

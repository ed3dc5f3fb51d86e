"""The f2 fit's nuisance parameters profiled jointly with f2: the observation model, the growth scale and each
wheelset's tread-wear-rate spread.

:func:`calibrated_observation` reads the roughness level and the noise from the orders no family excites;
:func:`_profile_nuisances` estimates the observation model at the best peaks of pilot scans;
:func:`_wear_spread_profile` profiles the wear-rate spread; :func:`_held_scan` scans the whole grid with the
model held and the growth scale profiled near the best f2; :func:`_reprofile_nuisances` makes the profile
proper near its maximum. The values and their reasons are in docs/decisions.md ("The f2 fit's observation
model and interval"). Split out of ``fitting.py``; every name stays importable from there.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from .fit_checks import growth_scale_summary
from .likelihood_profile import CHI2_HALF, _peaks, _summarise
from .observation import ESTIMATED, PRIORS, ObservationModel, estimate_observation
from .wear_paths import WearPaths, blur_diameter

__all__ = [
    "QUIET_FROM_ORDER",
    "QUIET_MIN_VALUES",
    "WEAR_RATE_SPREADS",
    "calibrated_observation",
]

#: Quiet orders (for the roughness level and the noise) start at this order, and need this many values.
QUIET_FROM_ORDER = 5
QUIET_MIN_VALUES = 50
#: The pilot scans that profile the observation model: every PILOT_STRIDE-th f2, the diameter blurred by
#: at least PILOT_BLUR_MM, the best PILOT_MODES peaks tried, at most PILOT_ROUNDS rounds.
PILOT_STRIDE = 4
PILOT_BLUR_MM = 0.5
PILOT_MODES = 3
PILOT_ROUNDS = 4
#: The growth scale is profiled within this distance of the best f2 [Hz], at these multiples of its estimate.
FINE_HALF_WIDTH_HZ = 3.0
SCALE_FACTORS = (0.7, 0.8, 0.9, 1.0, 1.1, 1.25, 1.4)
#: The proper profile: the observation model re-estimated every REPROFILE_STEP_HZ within REPROFILE_HALF_WIDTH_HZ
#: of the best f2 [Hz].
REPROFILE_STEP_HZ = 0.5
REPROFILE_HALF_WIDTH_HZ = 1.0
#: The wheelsets' tread-wear-rate spreads profiled [-] (within PRIORS["wear_rate_spread"]), and the f2 region
#: about the pilot's best f2 they are profiled over [Hz]. A spread widens every wheelset's likelihood and can
#: merge two sub-fleets' f2 into one mode, so aliasing is judged on the profile at spread 0 as well
#: (``wear_rate_spread.alias_at_spread_0`` in fit.json).
WEAR_RATE_SPREADS = (0.0, 0.1, 0.2, 0.3, 0.45)
SPREAD_HALF_WIDTH_HZ = 1.0


def _free_parameters(estimate: bool, growth_scale: float | None) -> tuple[str, ...]:
    if not estimate:
        return ()
    return tuple(n for n in ESTIMATED if not (n == "growth_scale" and growth_scale is not None))


def _profile_nuisances(paths, amplitudes, grid, start: ObservationModel, free) -> tuple[ObservationModel, dict]:
    """The observation model profiled at the best f2: a coarse scan at the current model, the model estimated
    at each of its best :data:`PILOT_MODES` peaks (the one explaining the data best kept), repeated until
    the best f2 moves less than 0.5 Hz (at most :data:`PILOT_ROUNDS` times)."""
    if not free:
        return start, {"estimated": False}
    pilot = grid[::PILOT_STRIDE]
    model, previous = start, None
    history: list[float] = []
    report: dict = {}
    for _ in range(PILOT_ROUNDS):
        blur = max(model.diameter_sd_mm, PILOT_BLUR_MM)
        ll = blur_diameter(paths.log_likelihood(amplitudes, pilot, model), pilot, paths.end_mm, blur).sum(axis=0)
        chosen = None
        for f in _peaks(pilot, ll, PILOT_MODES):
            efolds, drawdown = paths.efolds(f)
            candidate, found = estimate_observation(amplitudes, efolds, drawdown, model, free=free, errors=False)
            if chosen is None or found["ln_likelihood"] > chosen[2]["ln_likelihood"]:
                chosen = (f, candidate, found)
        assert chosen is not None
        f, model, report = chosen
        if not history:  # the floor's mode, decided once at the first round's best peak
            efolds, drawdown = paths.efolds(f)
            model, report = estimate_observation(
                amplitudes, efolds, drawdown, model, free=free, errors=False, choose_floor_mode=True
            )
        history.append(round(f, 3))
        if previous is not None and abs(f - previous) < 0.5:
            break
        previous = f
    efolds, drawdown = paths.efolds(f)
    model, modes = estimate_observation(
        amplitudes, efolds, drawdown, model, free=free, errors=False, choose_floor_mode=True
    )
    model, report = estimate_observation(amplitudes, efolds, drawdown, model, free=free)  # with its errors
    report["floor_mode"] = modes["floor_mode"]
    return model, {"estimated": True, **report, "pilot_fixed_frequency_hz": history}


def _reprofile_nuisances(paths, amplitudes, grid, best: int, model: ObservationModel, free, ll: np.ndarray):
    """The profile made proper near its maximum: the observation model re-estimated at f2 points every
    :data:`REPROFILE_STEP_HZ` within :data:`REPROFILE_HALF_WIDTH_HZ` of the best f2 (warm-started from the
    neighbour nearer the best), and the gain in ln L over the model held at its estimate added to the
    profile (interpolated between the points; zero outside them)."""
    if not free:
        return ll, {"applied": False, "reason": "the observation model is held"}
    centre = float(grid[best])
    offsets = np.arange(-REPROFILE_HALF_WIDTH_HZ, REPROFILE_HALF_WIDTH_HZ + 1e-9, REPROFILE_STEP_HZ)
    points = np.clip(centre + offsets, grid[0], grid[-1])
    gains = np.zeros(points.size)
    middle = int(np.argmin(np.abs(offsets)))
    for order in (range(middle, points.size), range(middle, -1, -1)):  # outwards, each way
        current = model
        for i in order:
            efolds, drawdown = paths.efolds(float(points[i]))
            held = float(model.log_likelihood(amplitudes, efolds, drawdown).sum())
            current, found = estimate_observation(amplitudes, efolds, drawdown, current, free=free, errors=False)
            gains[i] = max(gains[i], found["ln_likelihood"] - held, 0.0)
    inside = (grid >= points[0] - 1e-9) & (grid <= points[-1] + 1e-9)
    out = ll.copy()
    out[inside] += np.interp(grid[inside], points, gains)
    return out, {
        "applied": True,
        "points_hz": [round(float(f), 3) for f in points],
        "ln_likelihood_gain": [round(float(g), 3) for g in gains],
        "how": "the observation model re-estimated at each point (warm starts outwards from the best f2); the ln "
        "likelihood gained over the model held at its estimate is added to the profile",
    }


def _wear_spread_profile(paths, amplitudes, grid, model: ObservationModel, estimates: dict, estimate: bool) -> dict:
    """The wheelsets' tread-wear-rate spread profiled jointly with f2: the profile ln L (maximised over f2
    within :data:`SPREAD_HALF_WIDTH_HZ` of the pilot's best f2, the observation model held) at each of
    :data:`WEAR_RATE_SPREADS`; its maximum is used, with its chi-squared interval (prior: PRIORS)."""
    low, high, why = PRIORS["wear_rate_spread"]
    if not estimate:
        value = float(np.clip(model.wear_rate_spread, low, high))
        return {"value": value, "fixed": True, "prior": [low, high], "note": "held (observation not estimated)"}
    pilots = estimates.get("pilot_fixed_frequency_hz") or [float(np.median(grid))]
    region = grid[np.abs(grid - pilots[-1]) <= SPREAD_HALF_WIDTH_HZ + 1e-9]
    spreads = np.asarray(WEAR_RATE_SPREADS)
    ll = np.array(
        [
            blur_diameter(
                paths.with_spread(float(v)).log_likelihood(amplitudes, region, model),
                region,
                paths.end_mm,
                model.diameter_sd_mm,
            )
            .sum(axis=0)
            .max()
            for v in spreads
        ]
    )
    summary = growth_scale_summary(spreads, ll, CHI2_HALF)
    return {
        "value": summary["value"],
        "low": summary["low"],
        "high": summary["high"],
        "at_scan_edge": summary["at_scan_edge"],
        "spreads": summary["scales"],
        "profile_ln_likelihood": summary["profile_ln_likelihood"],
        "prior": [low, high],
        "note": "relative sd of each wheelset's tread-wear rate (its diameter at reprofiling uncertain by "
        f"2 q spread K / 1e4 mm), integrated out of every wheelset's likelihood; prior: {why}",
    }


@dataclass(frozen=True)
class _HeldScan:
    """The profile over f2 with the observation model held (the growth scale profiled within
    :data:`FINE_HALF_WIDTH_HZ` of the best f2): the model at the best scale, per-wheelset and summed ln L on the
    grid, the best index, the profile interval [Hz], the alias, and the fine region's (f2, scales, ln L tensor)."""

    model: ObservationModel
    per_wheelset: np.ndarray
    ll: np.ndarray
    best: int
    low_hz: float
    high_hz: float
    alias: dict | None
    fine: np.ndarray
    scales: np.ndarray
    tensor: np.ndarray


def _held_scan(paths, amplitudes, grid, model: ObservationModel, free_scale: bool) -> _HeldScan:
    """The scan over the whole grid at ``model``, then the growth scale profiled jointly with f2 near the best."""
    per_wheelset = blur_diameter(
        paths.log_likelihood(amplitudes, grid, model), grid, paths.end_mm, model.diameter_sd_mm
    )
    ll = per_wheelset.sum(axis=0)
    best, low, high, alias = _summarise(grid, ll)
    fine, scales, tensor = _growth_scale_profile(paths, amplitudes, grid, best, model, free_scale)
    if scales.size > 1:  # in the fine region, the profile over f2 with the growth scale profiled out
        ll_fine = tensor.sum(axis=1)  # (scales x fine f2)
        model = replace(model, growth_scale=float(scales[int(np.argmax(ll_fine.max(axis=1)))]))
        inside = np.flatnonzero((grid >= fine[0] - 1e-9) & (grid <= fine[-1] + 1e-9))
        at_best_scale = np.argmax(ll_fine, axis=0)
        ll = ll.copy()
        ll[inside] = ll_fine.max(axis=0)
        per_wheelset = per_wheelset.copy()
        per_wheelset[:, inside] = tensor[at_best_scale, :, np.arange(fine.size)].T
        best, low, high, alias = _summarise(grid, ll)
    return _HeldScan(model, per_wheelset, ll, best, low, high, alias, fine, scales, tensor)


def _sharp_alias(sharp: _HeldScan, sharp_hz: float, value_hz: float) -> dict:
    """The alias found at wear-rate spread 0, as seen from the fit's f2: of that profile's two modes (its best
    and its alias), the one farther from ``value_hz``, with that profile's likelihood ratio."""
    assert sharp.alias is not None
    modes = (sharp_hz, float(sharp.alias["fixed_frequency_hz"]))
    other = max(modes, key=lambda f: abs(f - value_hz))
    return {**sharp.alias, "fixed_frequency_hz": round(other, 3), "judged_at_wear_rate_spread": 0.0,
            "modes_at_spread_0_hz": [round(f, 3) for f in sorted(modes)]}  # fmt: skip


def _growth_scale_profile(paths, amplitudes, grid, best: int, model: ObservationModel, free_scale: bool):
    """(fine f2 grid, growth scales, ln L per scale, wheelset and f2): the region within
    :data:`FINE_HALF_WIDTH_HZ` of the best f2, at the scales :data:`SCALE_FACTORS` x the estimate."""
    fine = grid[np.abs(grid - grid[best]) <= FINE_HALF_WIDTH_HZ + 1e-9]
    low, high, _ = PRIORS["growth_scale"]
    if free_scale:
        scales = np.unique(np.clip(model.growth_scale * np.asarray(SCALE_FACTORS), low, high))
    else:
        scales = np.array([model.growth_scale])
    tensor = np.stack(
        [
            blur_diameter(
                paths.log_likelihood(amplitudes, fine, replace(model, growth_scale=float(s))),
                fine,
                paths.end_mm,
                model.diameter_sd_mm,
            )
            for s in scales
        ]
    )
    return fine, scales, tensor


def calibrated_observation(
    paths: WearPaths, amplitudes_db: np.ndarray, grid: np.ndarray, model: ObservationModel
) -> tuple[ObservationModel, dict]:
    """The observation model the fit uses: ``model`` with the roughness level and noise the quiet orders show.

    Quiet orders are those no family excites at any scanned f2 (E = 0 whatever f2 is; checked every
    1 Hz, and the orders next to an excited one count as excited), from order
    :data:`QUIET_FROM_ORDER` up (orders 1-4 carry the lathe's eccentricity and ovality). Under the
    model they read N(roughness_mean_db, roughness_sd_db) plus noise. With at least
    :data:`QUIET_MIN_VALUES` of them, their median replaces ``roughness_mean_db``, and their spread
    s, from the upper half of their distribution ((75th - 50th percentile) / 0.6745: clear of the
    floor, which censors the lower tail, and hardly moved by the outlier share), raises the noise to
    sqrt(s^2 - roughness_sd_db^2) where that exceeds ``noise_sd_db``.

    Returns the model and what was found (``quiet_orders``, ``quiet_median_db``, ``quiet_spread_db``).
    """
    excited = np.zeros(amplitudes_db.shape, dtype=bool)
    every = max(1, int(round(1.0 / (grid[1] - grid[0])))) if grid.size > 1 else 1
    for f in grid[::every]:
        efolds, drawdown = paths.efolds(float(f))
        excited |= (efolds != 0) | (drawdown != 0)
    quiet = ~excited
    quiet[:, 1:] &= ~excited[:, :-1]
    quiet[:, :-1] &= ~excited[:, 1:]
    quiet[:, : QUIET_FROM_ORDER - 1] = False
    values = amplitudes_db[quiet]
    if values.size < QUIET_MIN_VALUES:
        return model, {"quiet_orders": int(values.size), "quiet_median_db": None, "quiet_spread_db": None}
    median, upper = np.percentile(values, [50.0, 75.0])
    spread = float(upper - median) / 0.6745
    noise = max(model.noise_sd_db, math.sqrt(max(0.0, spread**2 - model.roughness_sd_db**2)))
    found = {"quiet_orders": int(values.size), "quiet_median_db": float(median), "quiet_spread_db": spread}
    return replace(model, roughness_mean_db=float(median), noise_sd_db=noise), found

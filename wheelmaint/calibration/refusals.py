"""Which rows an f2 fit uses, and when it refuses a campaign.

Only the latest measurement of each wheelset is used, inside the Hopf band and informative
(:func:`_latest_rows`, :func:`_drop_outside_band`); the others are reported with why. A campaign is refused
(:func:`_refusal`, in this order) with too few wheelsets, too much noise, no signal (every amplitude equal, or
growth explaining no more than none), a multi-modal profile, an alias, growth explaining less than none, an
interval reaching the scan's edge, or an sd above :data:`MAX_SD_FRACTION` of f2. Split out of ``fitting.py``.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from ..atlas.store import CurveSet
from ..errors import InputError
from ..fleet.defaults import F2_MODEL_UNCERTAINTY
from .likelihood_profile import DECISIVE_LIKELIHOOD_RATIO
from .measurements import Measurements, chronological_order
from .observation import ObservationModel, estimate_observation

if TYPE_CHECKING:
    from .fit_result import FrequencyFit

__all__ = [
    "FLAT_DB",
    "MAX_NOISE_DB",
    "MAX_SD_FRACTION",
    "MIN_WHEELSETS",
    "NO_SIGNAL_LN_RATIO",
]

#: Fewest usable wheelsets a fit accepts.
MIN_WHEELSETS = 20
#: Largest accepted sd of the fit as a fraction of f2: half the model's stated uncertainty.
MAX_SD_FRACTION = 0.5 * F2_MODEL_UNCERTAINTY
#: Above this measurement noise [dB] (what the quiet orders show) a campaign is refused as too noisy.
MAX_NOISE_DB = 8.0
#: Below this spread of all amplitudes [dB] a campaign holds no signal (every amplitude the same).
FLAT_DB = 0.1
#: A fit that explains the data by fewer ln units than this over no growth at all is refused as no signal
#: (the look-elsewhere maximum of the scan over f2 and the growth scale on pure roughness is about 10).
NO_SIGNAL_LN_RATIO = 25.0


def _refuse_flat(amplitudes: np.ndarray, name: str, check: bool) -> None:
    spread = float(np.std(amplitudes))
    if spread < FLAT_DB:
        raise InputError(
            f"{name}: no signal to fit f2: every amplitude is the same ({float(np.mean(amplitudes)):.2f} dB re 1 um, "
            f"spread {spread:.3f} dB): no order stands out; check the device's export"
        )


def _signal(amplitudes, best_ln_likelihood: float, model: ObservationModel, free) -> dict:
    """The profile's best ln L over the best model with no growth at all (every order its lathe roughness, the
    observation model estimated again without growth)."""
    zeros = np.zeros_like(amplitudes)
    null_free = tuple(n for n in free if n != "growth_scale")
    if null_free:
        _, found = estimate_observation(
            amplitudes, zeros, zeros, model, free=null_free, errors=False, choose_floor_mode=True
        )
        null = found["ln_likelihood"]
    else:
        null = float(model.log_likelihood(amplitudes, zeros, zeros).sum())
    fitted = float(best_ln_likelihood)
    at_floor = float(np.mean(amplitudes <= model.floor_db + 2.0 * model.noise_sd_db))
    return {
        "ln_likelihood_ratio_to_no_growth": round(fitted - null, 3),
        "threshold": NO_SIGNAL_LN_RATIO,
        "share_at_floor": round(at_floor, 4),
        "amplitude_sd_db": round(float(np.std(amplitudes)), 3),
    }


def _name(measurements: Measurements) -> str:
    return str(measurements.path) if measurements.path is not None else "measurements"


def _rejection(measurements: Measurements, row: int, reason: str) -> dict:
    return {"line": int(measurements.lines[row]), "wheelset_id": str(measurements.ids[row]), "reason": reason}


def _first_reason(rejected: list[dict]) -> str:
    return rejected[0]["reason"] if rejected else "none given"


def _latest_rows(measurements: Measurements) -> tuple[list[int], list[dict]]:
    """The latest measurement of each wheelset (date order when all its rows are dated, else file order)."""
    order = chronological_order(measurements.frame)
    ids = measurements.frame["wheelset_id"].to_numpy()[order]
    last = np.ones(order.size, dtype=bool)
    last[:-1] = ids[1:] != ids[:-1]  # the order groups each wheelset's rows together, oldest first
    latest_of = dict(zip(ids[last].tolist(), order[last].tolist(), strict=True))
    rejected = [
        _rejection(
            measurements,
            int(row),
            f"superseded by the later measurement on line {measurements.lines[latest_of[ident]]} (repeated "
            "measurements of one interval share their lathe roughness: only the latest is used)",
        )
        for row, ident in zip(order[~last].tolist(), ids[~last].tolist(), strict=True)
    ]
    return sorted(order[last].tolist()), rejected


def _drop_outside_band(measurements, rows, rejected, curve_set: CurveSet):
    keep = []
    for i in rows:
        level = float(measurements.speeds_kmh[i])
        curves = curve_set.at(level)
        if curves and any(c.grows for c in curves):
            keep.append(i)
        else:
            reason = f"{level:g} km/h is outside the Hopf band: the model grows no polygon there, so the spectrum "
            rejected.append(_rejection(measurements, i, reason + "says nothing about f2"))
    return keep, rejected


def _uninformative_reason(measurements: Measurements, row: int, rate: float) -> str:
    if measurements.km_since_reprofile[row] <= 0:
        return "no running since reprofiling: the spectrum is the lathe roughness and says nothing about f2"
    return (
        f"the orders the model grows at {measurements.speeds_kmh[row]:g} km/h are not among the measured "
        f"orders 1..{measurements.n_orders}"
    )


def _too_few(wheelsets: int, rejected) -> str:
    return (
        f"too few usable wheelsets to fit f2: {wheelsets}, at least {MIN_WHEELSETS} are needed "
        f"({len(rejected)} measurement(s) not usable)"
    )


def _refusal(fit: FrequencyFit, grid: np.ndarray, wheelsets: int) -> str | None:
    if wheelsets < MIN_WHEELSETS:
        return _too_few(wheelsets, fit.rejected)
    noise = max(fit.observation.noise_sd_db, fit.quiet_orders.get("noise_sd_db", 0.0))
    if noise > MAX_NOISE_DB:
        return (
            f"the spectra are too noisy to fit f2: the orders no family excites scatter as with "
            f"{noise:.1f} dB of measurement noise (above {MAX_NOISE_DB:g} dB, beyond the "
            f"lathe roughness's {fit.quiet_orders.get('roughness_sd_db', fit.observation.roughness_sd_db):g} dB); "
            "check the measuring device and its units"
        )
    ratio = fit.signal.get("ln_likelihood_ratio_to_no_growth")
    flat = fit.signal.get("amplitude_sd_db", 99.0) < 3.0
    if ratio is not None and (0.0 <= ratio < NO_SIGNAL_LN_RATIO or (flat and ratio < NO_SIGNAL_LN_RATIO)):
        # a flat campaign (every order within a few dB, as at a device's floor) holds no signal, whatever
        # shape its profile takes: a multi-modal profile would be the symptom, not the diagnosis
        if fit.signal.get("share_at_floor", 0.0) > 0.95 and flat:
            what = f"every order reads at the device's floor ({fit.observation.floor_db:.1f} dB re 1 um)"
        else:
            what = "no order stands out of the lathe roughness"
        return (
            f"no signal to fit f2: {what}; the spectra are explained as well without any polygon growth "
            f"(ln likelihood ratio {ratio:.1f}, below {NO_SIGNAL_LN_RATIO:g})"
        )
    if fit.profile_shape.get("verdict") == "multimodal":
        clusters = ", ".join(
            f"{c['from_hz']:.2f}-{c['to_hz']:.2f} Hz ({100 * c['share']:.0f} %)"
            for c in fit.profile_shape["bootstrap_clusters"]
        )
        return (
            f"the likelihood profile of f2 is multi-modal: resampling the wheelsets puts the best f2 in "
            f"separate places ({clusters}); the model does not describe these spectra well enough to single out "
            "one f2"
        )
    if fit.alias is not None:
        return (
            f"f2 is aliased: {fit.value_hz:.2f} Hz and {fit.alias['fixed_frequency_hz']:.2f} Hz explain the data "
            f"nearly as well (likelihood ratio {fit.alias['likelihood_ratio']:.3g}, below "
            f"{DECISIVE_LIKELIHOOD_RATIO:g}); measure wheelsets over a wider range of diameters or at another "
            "speed level"
        )
    if ratio is not None and ratio < 0.0:
        return (
            f"no signal to fit f2: the spectra are explained better without any polygon growth than by the model's "
            f"growth at any one f2 (ln likelihood ratio {ratio:.1f}): either no order grew (pure lathe roughness) or "
            "the spectra do not follow the model (two wheelset types or f2 values in one campaign, wrong speed "
            "levels or km?)"
        )
    step = fit.scan.step_hz
    if fit.low_hz <= grid[0] + 0.5 * step or fit.high_hz >= grid[-1] - 0.5 * step:
        return (
            f"the 90 % interval of f2 ({fit.low_hz:.2f}-{fit.high_hz:.2f} Hz) reaches the edge of the scan "
            f"({grid[0]:.2f}-{grid[-1]:.2f} Hz, the model's f2 +-{100 * fit.scan.fraction:g} %): the data do not "
            "single out one f2 within it"
        )
    limit = MAX_SD_FRACTION * fit.model_frequency_hz
    if fit.sd_hz > limit:
        return (
            f"the data do not single out one f2: its 90 % interval is {fit.low_hz:.2f}-{fit.high_hz:.2f} Hz "
            f"(sd {fit.sd_hz:.2f} Hz, above {limit:.2f} Hz, half the model's own uncertainty); measure more "
            "wheelsets"
        )
    return None

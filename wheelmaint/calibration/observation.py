r"""The f2 fit's observation model: how a measured amplitude relates to the model's growth, estimated
from the campaign.

A measured amplitude y [dB re 1 um] of order m is read from x = max(F, min(L0 + k s E, S - k s d)):
the lathe roughness L0 ~ N(mu0, s0) left by the reprofiling, grown by E e-folds along the wheelset's
wear path (k = 8.686 dB per e-fold) with the growth curves scaled by the growth-curve amplitude scale
s, capped at the saturation level S (spread between wheelsets), decayed from the cap by the e-folds d
lost after the path's peak, above the measuring device's floor F, read with Gaussian noise; a share
of the amplitudes are outliers, uniform over -60..+60 dB.

None of these is a constant the campaign must share. Every parameter has a prior: a stated range
(:data:`PRIORS`), uniform within it; :func:`estimate_observation` finds the values that explain the
campaign best at a given f2 (maximum likelihood within the ranges) and their standard errors from the
curvature of the log likelihood. :func:`~wheelmaint.calibration.fitting.fit_frequency` profiles f2 over
them.

The floor has two modes (``floor_mode``), and the campaign says which it prefers
(:func:`estimate_observation` with ``choose_floor_mode``: both estimated, the higher maximised ln L kept,
the ratio reported):

- ``"hard"``: the device reads max(x, F) (a reading at the floor is the floor plus noise);
- ``"power"``: the floor adds power, r(x) = 10 log10(10^(x/10) + 10^(F/10)) (up to 3.01 dB above the
  floor near it, x itself far above it). The likelihood is closed form by the delta method: x above
  the floor reads r(x) >= F + 3.01, linearised at x_l, the mean of x above the floor (slope r'(x_l)
  in 1/2..1), so the part of N(mu, s0) between the floor and the cap maps to a normal truncated with
  the same probability, read with the noise (the hard floor's formula in the reading's units); x
  below the floor reads F + c(x), c(x) = 10 log10(1 + 10^((x - F)/10)) in 0..3.01 dB, taken at the
  truncated normal's mean with its sd through c'. Each part keeps its probability, so the likelihood
  integrates to 1 (a test checks it); its shape is first order in r's curvature within ~10 dB of the
  floor (a test checks its mean against draws); the bench checks the whole.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import asdict, dataclass, replace
from functools import partial

import numpy as np
from numpy.typing import ArrayLike
from scipy.optimize import minimize
from scipy.special import log_ndtr

from .measurements import AMPLITUDE_RANGE_DB

__all__ = [
    "DB_PER_NEPER",
    "ESTIMATED",
    "FLOOR_MODES",
    "PRIORS",
    "ObservationModel",
    "estimate_observation",
    "power_floor_reading_db",
]

#: dB per e-fold of amplitude: 20 / ln 10.
DB_PER_NEPER = 20.0 / math.log(10.0)

#: The prior of every parameter the fit estimates: (low, high, why). Uniform within the range; the fit
#: says when an estimate sits at a bound.
PRIORS: dict[str, tuple[float, float, str]] = {
    "roughness_mean_db": (-35.0, 10.0, "lathe roughness per order 0.02-3 um: a turned tread is round to a few um"),
    "roughness_sd_db": (1.0, 12.0, "spread between orders and wheelsets: lognormal 0.1-1.4 (x 8.686 dB)"),
    "noise_sd_db": (0.2, 12.0, "a roundness device repeats to 2-40 %; above 8 dB the fit is refused"),
    "floor_db": (-45.0, 5.0, "the device's floor, 0.006-1.8 um"),
    "saturation_db": (10.0, 50.0, "field polygons of orders 19-24 on CRH-class EMUs: 3-300 um"),
    "saturation_sd_db": (0.5, 12.0, "spread of the saturation level between wheelsets"),
    "outlier_fraction": (1e-4, 0.25, "wheel flats, bad readings, wrong speed levels"),
    "wear_rate_spread": (0.0, 0.45, "each wheelset's tread-wear rate about the nominal: 0-30 % between wheelsets "
                         "of one fleet (wheel loads, braking, curves), with margin"),
    "growth_scale": (0.4, 2.5, "the atlas's growth curves are known to their convergence record and to the "
                     "lateral modal mass (window width ~ 1/mass): 1.0 is the atlas's reading"),
}  # fmt: skip
#: How the device's floor acts: "hard" (max(x, F)) or "power" (adds in power; module docstring).
FLOOR_MODES = ("hard", "power")
#: A floor-mode ln likelihood ratio at least this large (ln 100) is decisive.
_DECISIVE_LN = math.log(100.0)
#: The parameters :func:`estimate_observation` estimates (the outlier range and the diameter's
#: uncertainty stay fixed; the wear-rate spread acts on the wear paths and is profiled by the fit:
#: :func:`~wheelmaint.calibration.fitting.fit_frequency`).
ESTIMATED = tuple(n for n in PRIORS if n != "wear_rate_spread")
#: Fewest amplitudes the estimate reads (a seeded subset of wheelsets beyond it keeps the estimate fast).
_MAX_VALUES = 24_000


@dataclass(frozen=True)
class ObservationModel:
    """How a measured amplitude relates to the model's growth (module docstring).

    roughness_mean_db, roughness_sd_db: lathe roughness of each order after reprofiling [dB re 1 um];
    saturation_db, saturation_sd_db: where growth stops, and its spread between wheelsets [dB re 1 um];
    noise_sd_db: measurement noise [dB]; floor_db: measurement floor [dB re 1 um] (a hard floor);
    outlier_fraction: share of amplitudes the model need not explain [-], spread uniformly over
    outlier_low_db..outlier_high_db [dB re 1 um]; diameter_sd_mm: uncertainty of a measured diameter [mm];
    growth_scale: multiplier on the growth curves' e-folds [-] (1.0: the atlas's reading); floor_mode:
    "hard" or "power" (:data:`FLOOR_MODES`, module docstring); wear_rate_spread: relative sd of each
    wheelset's tread-wear rate [-] (used by the wear paths, not by :meth:`log_likelihood`).
    """

    roughness_mean_db: float = -6.0
    roughness_sd_db: float = 5.0
    noise_sd_db: float = 2.0
    floor_db: float = -20.0
    saturation_db: float = 30.0
    saturation_sd_db: float = 4.0
    outlier_fraction: float = 0.02
    outlier_low_db: float = AMPLITUDE_RANGE_DB[0]
    outlier_high_db: float = AMPLITUDE_RANGE_DB[1]
    diameter_sd_mm: float = 0.2
    growth_scale: float = 1.0
    floor_mode: str = "hard"
    wear_rate_spread: float = 0.0

    def log_likelihood(self, y_db: ArrayLike, efolds: ArrayLike, drawdown_efolds: ArrayLike) -> np.ndarray:
        """ln p(y | E, drawdown) of measured amplitudes y [dB re 1 um] (arrays broadcast).

        The amplitude is x = max(F, min(L0 + k s E, S - k s drawdown)), L0 ~ N(mu0, s0), k = 8.686 dB,
        read as y = x + N(0, sm); the saturated part reads with the extra saturation spread. Mixed
        with the uniform outlier component.
        """
        y = np.asarray(y_db, dtype=float)
        gain = DB_PER_NEPER * self.growth_scale
        mu = self.roughness_mean_db + gain * np.asarray(efolds, dtype=float)
        cap = self.saturation_db - gain * np.asarray(drawdown_efolds, dtype=float)
        model = self._hard(y, mu, cap) if self.floor_mode == "hard" else self._power(y, mu, cap)
        eps = self.outlier_fraction
        inside = (y >= self.outlier_low_db) & (y <= self.outlier_high_db)
        outlier = np.where(inside, math.log(eps / (self.outlier_high_db - self.outlier_low_db)), -np.inf)
        return np.logaddexp(math.log1p(-eps) + model, outlier)

    def _hard(self, y: np.ndarray, mu: np.ndarray, cap: np.ndarray) -> np.ndarray:
        """ln p(y) of the model part (no outliers), hard floor."""
        s0, sm, floor = self.roughness_sd_db, self.noise_sd_db, self.floor_db
        ssat = math.hypot(sm, self.saturation_sd_db)
        st = math.hypot(s0, sm)
        above = cap > floor
        cap_c = np.where(above, cap, floor + 1e-6)
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            at_floor = log_ndtr((floor - mu) / s0) + _log_normal(y, floor, sm)
            saturated = log_ndtr((mu - cap_c) / s0) + _log_normal(y, cap_c, ssat)
            m_post = (mu * sm**2 + y * s0**2) / st**2
            s_post = s0 * sm / st
            between = _log_normal(y, mu, st) + _log_diff_ndtr((cap_c - m_post) / s_post, (floor - m_post) / s_post)
            model = np.logaddexp(np.logaddexp(at_floor, saturated), between)
        return np.where(above, model, _log_normal(y, floor, sm))

    def _power(self, y: np.ndarray, mu: np.ndarray, cap: np.ndarray) -> np.ndarray:
        """ln p(y) of the model part (no outliers), a floor that adds power (module docstring)."""
        s0, sm, floor = self.roughness_sd_db, self.noise_sd_db, self.floor_db
        ssat = math.hypot(sm, self.saturation_sd_db)
        above = cap > floor
        cap_c = np.where(above, cap, floor + 1e-6)
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            # x below the floor reads F + c(x): c at the truncated normal's mean, its sd through c'
            b = (floor - mu) / s0
            ln_below = log_ndtr(b)
            ratio = np.exp(_log_normal(b, 0.0, 1.0) - ln_below)  # phi(b) / Phi(b)
            mean_below = mu - s0 * ratio
            sd_below = s0 * np.sqrt(np.clip(1.0 - b * ratio - ratio**2, 0.0, 1.0))
            rel = 10.0 ** (np.minimum(mean_below - floor, 0.0) / 10.0)
            lift = 10.0 * np.log10(1.0 + rel)
            at_floor = ln_below + _log_normal(y, floor + lift, np.hypot(sm, rel / (1.0 + rel) * sd_below))
            saturated = log_ndtr((mu - cap_c) / s0) + _log_normal(y, power_floor_reading_db(cap_c, floor), ssat)
            # x between the floor and the cap (it reads r(x) >= F + 3.01): r linearised at x_l, the mean of x
            # above the floor (r' = slope there, 1/2..1), so that x ~ N(mu, s0) on (F, cap) maps to u ~ N(mu_u,
            # slope s0) on (lo_u, cap_u) with the same truncation probability; u read with the noise
            lam = np.exp(_log_normal(b, 0.0, 1.0) - log_ndtr(-b))  # phi(b) / (1 - Phi(b))
            x_l = np.minimum(mu + s0 * lam, cap_c)
            e_l = 10.0 ** ((x_l - floor) / 10.0)
            slope = e_l / (1.0 + e_l)
            r_l = power_floor_reading_db(x_l, floor)
            mu_u = r_l + slope * (mu - x_l)
            s_u = slope * s0
            lo_u = r_l + slope * (floor - x_l)
            cap_u = r_l + slope * (cap_c - x_l)
            st = np.hypot(s_u, sm)
            m_post = (mu_u * sm**2 + y * s_u**2) / st**2
            s_post = s_u * sm / st
            between = _log_normal(y, mu_u, st) + _log_diff_ndtr((cap_u - m_post) / s_post, (lo_u - m_post) / s_post)
            model = np.logaddexp(np.logaddexp(at_floor, saturated), between)
        low = power_floor_reading_db(np.minimum(mu, cap), floor)
        return np.where(above, model, _log_normal(y, low, sm))

    def sample(self, efolds: ArrayLike, drawdown_efolds: ArrayLike, rng: np.random.Generator) -> np.ndarray:
        """Amplitudes [dB re 1 um] drawn from the model (synthetic campaigns; no outliers).

        Each order's saturation level is drawn apart (spread ``saturation_sd_db``); the floor acts as
        ``floor_mode`` says (hard: max(x, F); power: 10 log10(10^(x/10) + 10^(F/10))).
        """
        e = np.asarray(efolds, dtype=float)
        gain = DB_PER_NEPER * self.growth_scale
        start = rng.normal(self.roughness_mean_db, self.roughness_sd_db, e.shape)
        cap = rng.normal(self.saturation_db, self.saturation_sd_db, e.shape)
        level = np.minimum(start + gain * e, cap - gain * np.asarray(drawdown_efolds, dtype=float))
        if self.floor_mode == "hard":
            read = np.maximum(level, self.floor_db)
        else:
            read = power_floor_reading_db(level, self.floor_db)
        noisy = read + rng.normal(0.0, self.noise_sd_db, e.shape)
        return np.clip(noisy, *AMPLITUDE_RANGE_DB)

    def predictive(self, efolds: ArrayLike, drawdown_efolds: ArrayLike, rng: np.random.Generator) -> np.ndarray:
        """Amplitudes [dB re 1 um] drawn from the likelihood itself (its floor mode, outliers): the
        posterior-predictive check's replicates."""
        e = np.asarray(efolds, dtype=float)
        gain = DB_PER_NEPER * self.growth_scale
        start = rng.normal(self.roughness_mean_db, self.roughness_sd_db, e.shape)
        cap = self.saturation_db - gain * np.asarray(drawdown_efolds, dtype=float)
        grown = start + gain * e
        saturated = grown > cap
        level = np.minimum(grown, cap)
        if self.floor_mode == "hard":
            level = np.maximum(self.floor_db, level)
        else:
            level = power_floor_reading_db(level, self.floor_db)
        spread = np.where(saturated, math.hypot(self.noise_sd_db, self.saturation_sd_db), self.noise_sd_db)
        read = level + rng.normal(0.0, 1.0, e.shape) * spread
        wild = rng.random(e.shape) < self.outlier_fraction
        read = np.where(wild, rng.uniform(self.outlier_low_db, self.outlier_high_db, e.shape), read)
        return np.clip(read, *AMPLITUDE_RANGE_DB)

    def as_dict(self) -> dict:
        return asdict(self)


def power_floor_reading_db(level_db: ArrayLike, floor_db: float) -> np.ndarray:
    """What a device whose floor adds power reads for an amplitude [dB re 1 um]:
    10 log10(10^(x/10) + 10^(F/10)), computed as F + 10 log10(1 + 10^((x - F)/10)) (no overflow)."""
    excess = np.asarray(level_db, dtype=float) - floor_db
    return floor_db + np.logaddexp(0.0, excess * (math.log(10.0) / 10.0)) * (10.0 / math.log(10.0))


def _log_normal(y, mean, sd):
    return -0.5 * ((y - mean) / sd) ** 2 - np.log(sd * math.sqrt(2.0 * math.pi))


def _log_diff_ndtr(hi, lo):
    """ln(Phi(hi) - Phi(lo)) for hi > lo, accurate in both tails."""
    flip = lo > 0  # both in the upper tail: Phi(hi) - Phi(lo) = Phi(-lo) - Phi(-hi)
    upper = np.where(flip, -lo, hi)
    lower = np.where(flip, -hi, lo)
    top = log_ndtr(upper)
    return top + np.log(-np.expm1(log_ndtr(lower) - top))


# --- the estimate ---------------------------------------------------------------------------------


def _subset(y: np.ndarray, efolds: np.ndarray, drawdown: np.ndarray):
    """At most :data:`_MAX_VALUES` amplitudes: whole wheelsets (rows), a seeded choice."""
    rows = y.shape[0]
    per_row = max(1, y.shape[1] if y.ndim == 2 else 1)
    keep = _MAX_VALUES // per_row
    if y.ndim != 2 or rows <= keep:
        return y, efolds, drawdown
    index = np.sort(np.random.default_rng(0).choice(rows, keep, replace=False))
    return y[index], efolds[index], drawdown[index]


def _compressed(y: np.ndarray, e: np.ndarray, d: np.ndarray):
    """(y, E, drawdown, weight): the amplitudes with no growth (E = drawdown = 0), whose likelihood depends on
    y alone, merged by value (files give 0.1 dB), the others as they are."""
    y, e, d = y.ravel(), e.ravel(), d.ravel()
    quiet = (e == 0.0) & (d == 0.0)
    values, counts = np.unique(y[quiet], return_counts=True)
    zeros = np.zeros(values.size)
    return (
        np.concatenate((values, y[~quiet])),
        np.concatenate((zeros, e[~quiet])),
        np.concatenate((zeros, d[~quiet])),
        np.concatenate((counts.astype(float), np.ones(int((~quiet).sum())))),
    )


def estimate_observation(
    y_db: np.ndarray,
    efolds: np.ndarray,
    drawdown_efolds: np.ndarray,
    start: ObservationModel,
    *,
    free: tuple[str, ...] = ESTIMATED,
    errors: bool = True,
    choose_floor_mode: bool = False,
) -> tuple[ObservationModel, dict]:
    """The observation model that explains amplitudes best given their e-folds (at one f2).

    Maximises the summed log likelihood over the parameters ``free`` within their prior ranges
    (:data:`PRIORS`; L-BFGS-B from ``start``), the others held at ``start``'s values. Standard errors
    come from the inverse of the log likelihood's curvature (numerical, per amplitude read); an
    estimate within 1 % of the range from a bound is flagged ``at_bound`` (the data do not pin it,
    or want it beyond the prior).

    Parameters
    ----------
    y_db
        Measured amplitudes (wheelsets x orders) [dB re 1 um].
    efolds, drawdown_efolds
        The model's e-folds gained and lost after the peak, same shape [e-folds].
    start
        Where the search starts, and the values of the parameters not in ``free``.
    free
        Names of the parameters to estimate.
    errors
        Also compute the standard errors (the Hessian: about 2 k^2 more likelihood evaluations).
    choose_floor_mode
        Also estimate the floor's mode, each of :data:`FLOOR_MODES` (:func:`_best_floor_mode`); False: ``start``'s.

    Returns
    -------
    (ObservationModel, dict)
        The estimated model and, per parameter, ``value``, ``sd`` (None where the curvature does not
        give one), ``prior`` [low, high] and ``at_bound``; and ``ln_likelihood`` (of all amplitudes).
        With ``choose_floor_mode``, also ``floor_mode`` (:func:`_best_floor_mode`).
    """
    if choose_floor_mode:
        fit = partial(estimate_observation, y_db, efolds, drawdown_efolds, free=free, errors=errors)
        y = np.asarray(y_db, dtype=float)
        return _best_floor_mode(
            fit, lambda m: float(m.log_likelihood(y, efolds, drawdown_efolds).sum()), y, start, free
        )
    y, e, d, w = _compressed(
        *_subset(np.asarray(y_db, float), np.asarray(efolds, float), np.asarray(drawdown_efolds, float))
    )
    read = float(w.sum())
    names = [n for n in free if n in PRIORS]
    low = np.array([PRIORS[n][0] for n in names])
    high = np.array([PRIORS[n][1] for n in names])
    span = high - low
    x0 = np.clip(np.array([getattr(start, n) for n in names]), low + 1e-3 * span, high - 1e-3 * span)

    def model_at(u: np.ndarray) -> ObservationModel:
        values: dict = {n: float(v) for n, v in zip(names, low + u * span, strict=True)}
        return replace(start, **values)

    def objective(u: np.ndarray) -> float:
        value = -float(model_at(u).log_likelihood(y, e, d) @ w) / read
        return value if math.isfinite(value) else 1e6

    result = minimize(objective, (x0 - low) / span, method="L-BFGS-B", bounds=[(0.0, 1.0)] * len(names))
    best = model_at(result.x)
    sds = _standard_errors(objective, result.x, span, int(np.asarray(y_db).size)) if errors else [None] * len(names)
    report: dict = {}
    for i, n in enumerate(names):
        value = float(low[i] + result.x[i] * span[i])
        sd = sds[i]
        report[n] = {
            "value": round(value, 4),
            "sd": None if sd is None else round(float(sd), 4),
            "prior": [float(low[i]), float(high[i])],
            "at_bound": bool(min(result.x[i], 1.0 - result.x[i]) < 0.01),
        }
    total = float(best.log_likelihood(np.asarray(y_db, float), efolds, drawdown_efolds).sum())
    return best, {"parameters": report, "ln_likelihood": total, "amplitudes_read": int(read)}


def _best_floor_mode(
    estimate: Callable[[ObservationModel], tuple[ObservationModel, dict]],
    ln_likelihood: Callable[[ObservationModel], float],
    y: np.ndarray,
    start: ObservationModel,
    free: tuple[str, ...],
) -> tuple[ObservationModel, dict]:
    """``estimate`` (:func:`estimate_observation` of the amplitudes ``y`` from a start) under each floor mode
    (:data:`FLOOR_MODES`); the one whose maximised ln L is higher is returned (the two have the same
    parameters, so their ln L ratio is the evidence). Each mode's search starts from ``start``'s floor or the
    amplitudes' 5th percentile, whichever explains them better by ``ln_likelihood`` (a floor far from the data
    leaves the likelihood flat in it: a local optimum) when the floor is among the ``free`` parameters.

    The report is ``estimate``'s with ``floor_mode``: ``preferred``, ``ln_likelihood`` per mode,
    ``ln_likelihood_ratio`` (preferred over the other), ``decisive`` (ratio >= ln 100) and ``floor_db`` per mode.
    """
    found = {}
    low, high, _ = PRIORS["floor_db"]
    floors = {start.floor_db, float(np.clip(np.percentile(y, 5.0), low, high))}  # the data's bottom: a floor?
    for mode in FLOOR_MODES:
        candidates = [replace(start, floor_mode=mode, floor_db=f) for f in sorted(floors)]
        if "floor_db" in free and len(candidates) > 1:  # start in the better basin (one evaluation each)
            scores = [ln_likelihood(c) for c in candidates]
            candidates = [candidates[int(np.argmax(scores))]]
        found[mode] = estimate(candidates[-1])
    ranked = sorted(FLOOR_MODES, key=lambda m: found[m][1]["ln_likelihood"], reverse=True)
    ratio = found[ranked[0]][1]["ln_likelihood"] - found[ranked[1]][1]["ln_likelihood"]
    model, report = found[ranked[0]]
    report = {
        **report,
        "floor_mode": {
            "preferred": ranked[0],
            "ln_likelihood": {m: round(found[m][1]["ln_likelihood"], 3) for m in FLOOR_MODES},
            "ln_likelihood_ratio": round(float(ratio), 3),
            "decisive": bool(ratio >= _DECISIVE_LN),
            "floor_db": {m: round(found[m][0].floor_db, 3) for m in FLOOR_MODES},
            "how": "the observation model estimated under a hard floor (max(x, F)) and a floor that adds power "
            "(10 log10(10^(x/10) + 10^(F/10))); the mode with the higher maximised ln likelihood is used",
        },
    }
    return model, report


def _standard_errors(objective, u: np.ndarray, span: np.ndarray, count: int) -> list[float | None]:
    """sd of each parameter from the numerical Hessian of -ln L per amplitude read, scaled to the ``count``
    amplitudes of the campaign (natural units)."""
    k = u.size
    h = 1e-3
    hess = np.zeros((k, k))
    f0 = objective(u)
    shifted = {}

    def at(i: int, si: int, j: int, sj: int) -> float:
        key = (i, si, j, sj)
        if key not in shifted:
            v = u.copy()
            v[i] += si * h
            v[j] += sj * h
            shifted[key] = objective(np.clip(v, 0.0, 1.0))
        return shifted[key]

    for i in range(k):
        hess[i, i] = (at(i, 1, i, 0) - 2.0 * f0 + at(i, -1, i, 0)) / h**2
        for j in range(i + 1, k):
            value = (at(i, 1, j, 1) - at(i, 1, j, -1) - at(i, -1, j, 1) + at(i, -1, j, -1)) / (4.0 * h**2)
            hess[i, j] = hess[j, i] = value
    hess *= count / np.outer(span, span)  # total -ln L, natural units
    try:
        cov = np.linalg.pinv(hess)
    except np.linalg.LinAlgError:
        return [None] * k
    diag = np.diag(cov)
    return [math.sqrt(v) if v > 0 and math.isfinite(v) else None for v in diag]

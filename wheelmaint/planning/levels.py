"""The speed level of each trainset: its scores at every level, the choice, its drivers, the table.

A trainset runs at one level. The plan prefers the level with the fewest wheelsets at
``p_high >= risk.high_probability``; then the lowest cost in mm of diameter: the extra diameter its
turnings remove beyond the window-blind routine path, plus ``turning.visit_equivalent_mm`` for each
off-routine lathe visit. It keeps the current level unless another is better on the first, or costs at
least :data:`TIE_CUT_MM` less (the planner's module docstring, step 4, and the README).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Protocol

import numpy as np
import pandas as pd

from ..fleet.loader import Fleet
from .actions import Action
from .evaluation import LevelEvaluation
from .path import WheelPaths
from .reasons import EXTRA_CUT_MM, trainset_reasons

__all__ = ["TIE_CUT_MM", "LevelOutcome", "level_scores", "choose_levels", "trainset_table"]

#: A level change must cost at least this much less diameter over the trainset [mm] where the
#: number of wheelsets at p_high >= the threshold is equal.
TIE_CUT_MM = 0.5


class LevelOutcome(Protocol):
    """What one level gives every wheelset: its path, and the model's probabilities along it."""

    @property
    def paths(self) -> WheelPaths: ...

    @property
    def p_high(self) -> np.ndarray: ...

    @property
    def expected(self) -> np.ndarray: ...

    @property
    def extra_cut_mm(self) -> np.ndarray: ...


def level_scores(fleet: Fleet, routine: WheelPaths, paths: LevelOutcome) -> pd.DataFrame:
    """Per trainset at one level: wheelsets at p_high >= the threshold, off-routine turnings and
    visits, the extra diameter cut [mm] and the expected e-folds, against the routine path."""
    ws = fleet.wheelsets
    q = fleet.risk.high_probability
    live = np.isnan(paths.paths.replaced_km)
    unscheduled = np.zeros(len(ws), dtype=bool)
    unscheduled[paths.paths.first_unscheduled_at >= 0] = True
    deeper = paths.extra_cut_mm > EXTRA_CUT_MM
    frame = pd.DataFrame(
        {
            "trainset": ws["trainset"].to_numpy(),
            "high": (np.nan_to_num(paths.p_high) >= q - 1e-12) & live,
            "off_routine": unscheduled | deeper,
            "extra_cut": paths.extra_cut_mm,
            "efolds": np.where(live, paths.expected, 0.0),
        }
    )
    grouped = frame.groupby("trainset", sort=False)
    visits = pd.Series([v.trainset for v in paths.paths.visits], dtype=object).value_counts()
    routine_visits = pd.Series([v.trainset for v in routine.visits], dtype=object).value_counts()
    names = grouped.size().index
    off_visits = (visits.reindex(names, fill_value=0) - routine_visits.reindex(names, fill_value=0)).clip(lower=0)
    return pd.DataFrame(
        {
            "high": grouped["high"].sum(),
            "off_routine": grouped["off_routine"].sum(),
            "visits": off_visits,
            "extra_cut": grouped["extra_cut"].sum(),
            "efolds": grouped["efolds"].mean(),
            "wheelsets": grouped.size(),
        }
    )


def choose_levels(
    fleet: Fleet, routine: WheelPaths, per_level: Mapping[float, LevelOutcome]
) -> tuple[np.ndarray, pd.DataFrame]:
    """One level per trainset (the rule of the module docstring).

    Parameters
    ----------
    fleet : Fleet
        The fleet planned (its wheelsets, current speeds and ``turning.visit_equivalent_mm``).
    routine : WheelPaths
        The window-blind routine path, against which off-routine visits are counted.
    per_level : mapping of float to LevelOutcome
        Each allowed level [km/h] and every wheelset's path and probabilities there.

    Returns
    -------
    level_of : numpy.ndarray
        Each wheelset's recommended level [km/h] (its trainset's).
    scores : pandas.DataFrame
        One row per trainset: its current and recommended level and its scores at every level.
    """
    ws = fleet.wheelsets
    levels = list(per_level)
    scores = {lv: level_scores(fleet, routine, per_level[lv]) for lv in levels}
    trainsets = scores[levels[0]].index
    current = _modal_level(ws).reindex(trainsets).to_numpy(dtype=float).tolist()
    mixed = (ws.groupby("trainset", sort=False)["speed_kmh"].nunique().reindex(trainsets) > 1).tolist()
    keys = ("high", "off_routine", "visits", "extra_cut", "efolds")
    visit_mm = fleet.turning.visit_equivalent_mm
    for lv in levels:
        assert scores[lv].index.equals(trainsets)
    recommended = _recommended(np.asarray(current, dtype=float), levels, scores, visit_mm).tolist()
    table = pd.DataFrame(
        {
            "trainset": trainsets.to_numpy(),
            "current_speed_kmh": current,
            "mixed_levels": np.asarray(mixed, dtype=bool),
            "recommended_speed_kmh": recommended,
            **{f"{key}_at_{lv:g}": scores[lv][key].to_numpy() for lv in levels for key in keys},
        }
    )
    level_of = ws["trainset"].map(dict(zip(trainsets, recommended, strict=True))).to_numpy(dtype=float)
    return level_of, table


def _modal_level(ws: pd.DataFrame) -> pd.Series:
    """Each trainset's level now: the most common speed of its wheelsets, the lowest of equally common
    ones (what ``Series.mode().iloc[0]`` gives), in one sort rather than a call per trainset."""
    counts = ws.groupby(["trainset", "speed_kmh"], sort=False).size().rename("n").reset_index()
    counts = counts.sort_values(["n", "speed_kmh"], ascending=[False, True], kind="stable")
    first = counts.drop_duplicates("trainset")
    return pd.Series(first["speed_kmh"].to_numpy(dtype=float), index=first["trainset"].to_numpy())


def _recommended(
    current: np.ndarray, levels: list, scores: Mapping[float, pd.DataFrame], visit_mm: float
) -> np.ndarray:
    """Each trainset's level: from its current one (else the first level), each level in turn taken
    where it is :func:`_better` than the best so far; every trainset at once."""
    values = np.asarray(levels, dtype=float)
    keys = ("high", "extra_cut", "visits")
    table = {key: np.stack([scores[lv][key].to_numpy(dtype=float) for lv in levels]) for key in keys}
    match = current[:, None] == values[None, :]
    best = np.where(match.any(axis=1), match.argmax(axis=1), 0)
    every = np.arange(current.size)
    for k in range(len(levels)):
        candidate = {key: table[key][k] for key in keys}
        incumbent = {key: table[key][best, every] for key in keys}
        best = np.where(_better(candidate, incumbent, values[best] == current, visit_mm), k, best)
    return values[best]


def _cost_mm(score: Mapping, visit_mm: float):
    """What a level costs a trainset off the routine [mm of diameter]: the extra diameter cut, plus
    ``visit_mm`` for every off-routine lathe visit (scores of one trainset, or arrays of many)."""
    return np.asarray(score["extra_cut"], dtype=float) + visit_mm * np.asarray(score["visits"], dtype=float)


def _better(candidate: Mapping, incumbent: Mapping, incumbent_is_current, visit_mm: float):
    """Whether ``candidate`` beats ``incumbent``: fewer wheelsets at p_high >= the threshold, else a
    lower cost in mm (:func:`_cost_mm`), by at least ``TIE_CUT_MM`` against the current level. Two
    options equal in both are equal: the level is not changed for fewer expected e-folds alone.
    Scores of one trainset, or arrays of many (then an array)."""
    high_c, high_i = np.asarray(candidate["high"]), np.asarray(incumbent["high"])
    margin = np.where(incumbent_is_current, TIE_CUT_MM, 1e-9)
    cheaper = _cost_mm(candidate, visit_mm) < _cost_mm(incumbent, visit_mm) - margin
    return np.where(high_c != high_i, high_c < high_i, cheaper)


def _trainset_reasons(
    scores: pd.DataFrame, drivers_at: dict, fleet: Fleet, evaluations: Mapping[float, LevelEvaluation]
) -> tuple[list[str], list[str]]:
    """Each trainset's reason (:func:`~wheelmaint.planning.reasons.trainset_reasons`) and its driving
    wheelsets, in the order of ``scores``."""
    keys = zip(scores["trainset"].tolist(), scores["current_speed_kmh"].tolist(), strict=True)
    drivers = [drivers_at.get(key, []) for key in keys]
    reasons = trainset_reasons(scores, drivers, fleet=fleet, evaluations=evaluations)
    driving = [" ".join(d) for d in drivers]
    return reasons, driving


def trainset_table(
    plan: pd.DataFrame,
    actions: pd.Series,
    risk: pd.DataFrame,
    fleet: Fleet,
    evaluations: Mapping[float, LevelEvaluation],
    scores: pd.DataFrame,
) -> pd.DataFrame:
    """trainsets.csv: one row per trainset, its level, what its wheelsets get there, and why.

    Parameters
    ----------
    plan : pandas.DataFrame
        The plan table (one row per wheelset).
    actions : pandas.Series
        The :class:`~wheelmaint.planning.actions.Action` of each wheelset, indexed as ``plan``.
    risk : pandas.DataFrame
        The risk table (wheelset x level), from which the driving wheelsets are named.
    fleet : Fleet
        The fleet planned.
    evaluations : mapping of float to LevelEvaluation
        The model at each level.
    scores : pandas.DataFrame
        The trainsets' scores from :func:`choose_levels`.

    Returns
    -------
    pandas.DataFrame
        The columns of trainsets.csv.
    """
    q = fleet.risk.high_probability
    by_name = plan.groupby("trainset", sort=False)
    names = scores["trainset"]
    codes = pd.Index(names).get_indexer(plan["trainset"])  # each wheelset's trainset, by number
    kinds = {a: np.bincount(codes[(actions == a).to_numpy()], minlength=len(names)) for a in Action}
    wheelsets = by_name.size().reindex(names).to_numpy()
    next_km = by_name["next_turning_km"].min().reindex(names).to_numpy(dtype=float)
    next_date = by_name["next_turning_date"].min().reindex(names).to_numpy()
    reasons, driving = _trainset_reasons(scores, _drivers(risk, q), fleet, evaluations)
    recommended = scores["recommended_speed_kmh"].to_numpy(dtype=float)

    def at_recommended(key: str) -> np.ndarray:
        out = np.zeros(len(scores))
        for lv in dict.fromkeys(recommended.tolist()):
            chosen = recommended == lv
            out[chosen] = scores[f"{key}_at_{lv:g}"].to_numpy(dtype=float)[chosen]
        return out

    return pd.DataFrame(
        {
            "trainset": names.to_numpy(),
            "wheelsets": wheelsets.astype(int),
            "current_speed_kmh": scores["current_speed_kmh"].to_numpy(dtype=float),
            "recommended_speed_kmh": recommended,
            "high_probability_wheelsets": at_recommended("high").astype(int),
            "off_routine_turnings": at_recommended("off_routine").astype(int),
            "off_routine_visits": at_recommended("visits").astype(int),
            "extra_cut_mm": at_recommended("extra_cut"),
            "unscheduled_turnings": kinds[Action.UNSCHEDULED].astype(int),
            "deeper_turnings": kinds[Action.DEEPER].astype(int),
            "replacements": kinds[Action.REPLACE].astype(int),
            "next_turning_km": next_km,
            "next_turning_date": pd.to_datetime(next_date),
            "reason": reasons,
            "driving_wheelsets": driving,
            # issue 25: under route demand, the trainset's roster swap or move (planning/demand.py)
            **({"roster_change": scores["roster_change"].to_numpy()} if "roster_change" in scores else {}),
        }
    )


def _drivers(risk: pd.DataFrame, q: float, most: int = 5) -> dict[tuple[str, float], list[str]]:
    """The wheelsets that drive each trainset's level, by (trainset, level): the highest p_high there.

    A trainset's reason names its drivers at the level it leaves (or keeps)."""
    ranked = risk[risk["p_high"] >= min(q, 0.05)].sort_values(
        ["p_high", "efolds_over_horizon"], ascending=False, kind="stable"
    )
    top = ranked.groupby(["trainset", "speed_kmh"], sort=False).head(most)
    out: dict[tuple[str, float], list[str]] = {}
    for trainset, level, wheelset in zip(
        top["trainset"].astype(str).tolist(),
        top["speed_kmh"].astype(float).tolist(),
        top["wheelset_id"].tolist(),
        strict=True,
    ):
        out.setdefault((trainset, level), []).append(wheelset)
    return out

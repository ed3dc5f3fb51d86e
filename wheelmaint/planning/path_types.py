"""What the turning path (:mod:`wheelmaint.planning.path`) is made of: the rules it follows
(:class:`PathRules`), its turning events and lathe visits, and the paths of a fleet (:class:`WheelPaths`)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, NamedTuple

import numpy as np
import pandas as pd
from numpy.typing import ArrayLike

if TYPE_CHECKING:
    from ..fleet.loader import Fleet

__all__ = ["PathRules", "TurningEvent", "Visit", "WheelPaths", "EVENT_KINDS"]

#: Kinds of turning event, in the order a day's work is done.
EVENT_KINDS = ("replace", "unscheduled turning", "scheduled turning")
_TOLERANCE_MM = 1e-6


@dataclass(frozen=True)
class PathRules:
    """What a path follows [SI-free engineering units: mm and km, as the fleet file states them].

    ``drop_per_km``: diameter natural wear removes per km [mm/km]; ``interval_km``: the routine
    turning interval; ``cut_mm``: the routine cut; ``bogie_limit_mm``/``car_limit_mm``: the largest
    diameter differences within a bogie and a car after a turning; ``limit_mm``: the worn-out
    diameter; ``margin_mm``: how far above a high window's upper edge a wheel is turned at the latest;
    ``horizon_km``: how far the path runs; ``unscheduled_window_km``: how early before its due km a
    wheel may be turned; ``lathe_wheelsets_per_visit``: the most wheelsets one visit turns or replaces.
    """

    drop_per_km: float
    interval_km: float
    cut_mm: float
    bogie_limit_mm: float
    car_limit_mm: float
    limit_mm: float
    margin_mm: float
    horizon_km: float
    unscheduled_window_km: float
    lathe_wheelsets_per_visit: int

    @property
    def interval_drop_mm(self) -> float:
        """Diameter natural wear removes over one routine interval [mm]."""
        return self.interval_km * self.drop_per_km

    @classmethod
    def from_fleet(cls, fleet: Fleet) -> PathRules:
        """The rules of a :class:`~wheelmaint.fleet.loader.Fleet`."""
        t = fleet.turning
        return cls(
            fleet.diameter_drop_per_km(),
            t.interval_km,
            t.cut_mm,
            t.bogie_difference_mm,
            t.car_difference_mm,
            fleet.limit_diameter_mm,
            fleet.reprofile_margin_mm,
            fleet.horizon_km,
            t.unscheduled_window_km,
            t.lathe_wheelsets_per_visit,
        )


class TurningEvent(NamedTuple):
    """One wheelset at one turning event.

    ``row``: the wheelset's row in the fleet; ``kind``: one of :data:`EVENT_KINDS`; ``km``: km from
    now; ``from_mm``/``to_mm``: its diameter before and after (``to_mm`` NaN for a replacement);
    ``visit``: the visit's number in :attr:`WheelPaths.visits` (-1: a scheduled turning); ``trigger``:
    why it is turned or replaced (``"window"``, ``"limit"``, ``"measured polygon"``, ``"bogie mate"``,
    ``"car mate"``, ``"routine"``, ``"deeper: window"``, ``"deeper: bogie or car"``, ``"in window"``,
    ``"below limit after turning"``); ``due_km``: the km by which its own trigger required it (NaN
    where it has none of its own: a mate or a scheduled turning).
    """

    row: int
    kind: str
    km: float
    from_mm: float
    to_mm: float
    visit: int
    trigger: str
    due_km: float = float("nan")

    @property
    def cut_mm(self) -> float:
        """Diameter the turning removes [mm] (NaN for a replacement)."""
        return self.from_mm - self.to_mm


@dataclass(frozen=True)
class Visit:
    """One lathe visit of a trainset off its schedule: it may come between ``from_km`` and ``to_km``
    (every wheel's own range holds it); ``rows``: the wheelsets turned or replaced then; ``shifts``:
    the consecutive lathe shifts it takes (``lathe_wheelsets_per_visit`` wheelsets a shift; the
    trainset stays at the depot between them and runs no km)."""

    trainset: str
    from_km: float
    to_km: float
    rows: tuple[int, ...]
    total_cut_mm: float
    replacements: int
    shifts: int = 1


@dataclass(frozen=True)
class WheelPaths:
    """The paths of every wheelset at one level.

    ``events``: every turning event over the horizon, in order of km; ``visits``: the off-schedule
    lathe visits; ``segments``: the wear segments [(upper_mm, lower_mm), ...], each an array over the
    fleet's rows (a zero-length segment where a wheel has fewer), for
    :meth:`~wheelmaint.planning.evaluation.LevelEvaluation.path_efolds`; ``replaced_km``: km at
    which each wheelset is replaced (NaN: not within the horizon); ``end_mm``: diameter at the end of
    the horizon (or at replacement); ``scheduled``: the first scheduled turning's solution, fleet-wide
    (the planner's column of the next turning); ``unturned_entry_mm``/``unturned_window``: where the
    path without any off-schedule turning first meets a high window before the next scheduled
    turning, and which (NaN / -1: it does not).
    """

    events: tuple[TurningEvent, ...]
    visits: tuple[Visit, ...]
    segments: list[tuple[np.ndarray, np.ndarray]]
    replaced_km: np.ndarray
    end_mm: np.ndarray
    unturned_entry_mm: np.ndarray
    unturned_window: np.ndarray
    scheduled_km: np.ndarray
    first_unscheduled: dict[int, TurningEvent] = field(default_factory=dict)
    first_scheduled: dict[int, TurningEvent] = field(default_factory=dict)
    replacement: dict[int, TurningEvent] = field(default_factory=dict)

    def frame(self, ids: ArrayLike, trainsets: ArrayLike) -> pd.DataFrame:
        """The events as a table (``turnings.csv``): one row per wheelset and event."""
        ids, trainsets = np.asarray(ids), np.asarray(trainsets)
        rows = [
            {
                "wheelset_id": ids[e.row],
                "trainset": trainsets[e.row],
                "kind": e.kind,
                "at_km": e.km,
                "from_diameter_mm": e.from_mm,
                "to_diameter_mm": e.to_mm,
                "cut_mm": e.cut_mm,
                "visit": e.visit + 1 if e.visit >= 0 else np.nan,
                "trigger": e.trigger,
                "due_km": e.due_km,
            }
            for e in self.events
        ]
        columns = [
            "wheelset_id",
            "trainset",
            "kind",
            "at_km",
            "from_diameter_mm",
            "to_diameter_mm",
            "cut_mm",
            "visit",
            "trigger",
            "due_km",
        ]
        return pd.DataFrame(rows, columns=columns)

"""What the turning path (:mod:`wheelmaint.planning.path`) is made of: the rules it follows
(:class:`PathRules`), its turning events and lathe visits, and the paths of a fleet (:class:`WheelPaths`)."""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass, field, fields
from typing import TYPE_CHECKING, NamedTuple

import numpy as np
import pandas as pd
from numpy.typing import ArrayLike

if TYPE_CHECKING:
    from ..fleet.loader import Fleet

__all__ = ["PathRules", "TurningEvent", "TurningEvents", "Visit", "WheelPaths", "EVENT_KINDS", "TRIGGERS"]

#: Kinds of turning event, in the order a day's work is done.
EVENT_KINDS = ("replace", "unscheduled turning", "scheduled turning")
#: Why a wheelset is turned or replaced (:attr:`TurningEvent.trigger`; :attr:`TurningEvents.trigger` the
#: index in this tuple).
TRIGGERS = (
    "window",
    "limit",
    "measured polygon",
    "bogie mate",
    "car mate",
    "routine",
    "deeper: window",
    "deeper: bogie or car",
    "in window",
    "below limit after turning",
)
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
class TurningEvents:
    """Turning events as columns, one entry per wheelset and event (what :class:`TurningEvent` is one
    row of): ``row``, ``km``, ``from_mm``, ``to_mm``, ``visit`` and ``due_km`` as there; ``kind`` the
    index of the kind in :data:`EVENT_KINDS`, ``trigger`` the index of the trigger in :data:`TRIGGERS`.

    Iterating, indexing with an integer, or :meth:`view` give :class:`TurningEvent` rows (the public
    view for a few events); every consumer in the planner reads the columns."""

    row: np.ndarray
    kind: np.ndarray
    km: np.ndarray
    from_mm: np.ndarray
    to_mm: np.ndarray
    visit: np.ndarray
    trigger: np.ndarray
    due_km: np.ndarray

    @classmethod
    def build(cls, row, kind, km, from_mm, to_mm, visit, trigger, due_km=np.nan) -> TurningEvents:
        """Events from columns (a scalar is broadcast; ``kind``/``trigger`` as codes)."""
        r = np.asarray(row, dtype=np.int64).reshape(-1)
        n = r.size

        def column(values, dtype):
            return np.broadcast_to(np.asarray(values, dtype=dtype), (n,)).copy()

        return cls(
            r,
            column(kind, np.int8),
            column(km, float),
            column(from_mm, float),
            column(to_mm, float),
            column(visit, np.int64),
            column(trigger, np.int8),
            column(due_km, float),
        )

    @classmethod
    def empty(cls) -> TurningEvents:
        """No events."""
        return cls.build(np.empty(0, dtype=np.int64), 0, 0.0, 0.0, 0.0, 0, 0)

    @classmethod
    def concat(cls, parts) -> TurningEvents:
        """The events of ``parts`` one after another."""
        parts = list(parts)
        if not parts:
            return cls.empty()
        if len(parts) == 1:
            return parts[0]
        return cls(*(np.concatenate([getattr(p, f.name) for p in parts]) for f in fields(cls)))

    @classmethod
    def of(cls, events) -> TurningEvents:
        """The columns of :class:`TurningEvent` rows."""
        events = list(events)
        if not events:
            return cls.empty()
        row, kind, km, from_mm, to_mm, visit, trigger, due = zip(*events, strict=True)
        return cls.build(
            row,
            [EVENT_KINDS.index(k) for k in kind],
            km,
            from_mm,
            to_mm,
            visit,
            [TRIGGERS.index(t) for t in trigger],
            due,
        )

    def take(self, index) -> TurningEvents:
        """The events at ``index`` (positions or a mask), in that order."""
        return TurningEvents(*(getattr(self, f.name)[index] for f in fields(self)))

    def __len__(self) -> int:
        return int(self.row.size)

    @property
    def cut_mm(self) -> np.ndarray:
        """Diameter each turning removes [mm] (NaN for a replacement)."""
        return self.from_mm - self.to_mm

    @property
    def replace(self) -> np.ndarray:
        """Which events are replacements."""
        return self.kind == EVENT_KINDS.index("replace")

    def kind_text(self) -> np.ndarray:
        """Each event's kind in words (object array)."""
        return np.array(EVENT_KINDS, dtype=object)[self.kind]

    def trigger_text(self) -> np.ndarray:
        """Each event's trigger in words (object array)."""
        return np.array(TRIGGERS, dtype=object)[self.trigger]

    def __getitem__(self, i: int) -> TurningEvent:
        return TurningEvent(
            int(self.row[i]),
            EVENT_KINDS[self.kind[i]],
            float(self.km[i]),
            float(self.from_mm[i]),
            float(self.to_mm[i]),
            int(self.visit[i]),
            TRIGGERS[self.trigger[i]],
            float(self.due_km[i]),
        )

    def __iter__(self) -> Iterator[TurningEvent]:
        return iter(self.view())

    def view(self) -> tuple[TurningEvent, ...]:
        """Every event as a :class:`TurningEvent` (one Python object each: for a few events)."""
        kinds, triggers = self.kind_text().tolist(), self.trigger_text().tolist()
        columns = (self.row.tolist(), kinds, self.km.tolist(), self.from_mm.tolist(), self.to_mm.tolist())
        rest = (self.visit.tolist(), triggers, self.due_km.tolist())
        return tuple(TurningEvent(*values) for values in zip(*columns, *rest, strict=True))


def _event_dict(events: TurningEvents, at: np.ndarray) -> dict[int, TurningEvent]:
    return {int(events.row[i]): events[int(i)] for i in at[at >= 0].tolist()}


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

    events: TurningEvents
    visits: tuple[Visit, ...]
    segments: list[tuple[np.ndarray, np.ndarray]]
    replaced_km: np.ndarray
    end_mm: np.ndarray
    unturned_entry_mm: np.ndarray
    unturned_window: np.ndarray
    scheduled_km: np.ndarray
    #: per wheelset, the position in ``events`` of its first unscheduled turning, first scheduled turning
    #: and replacement (-1: none)
    first_unscheduled_at: np.ndarray = field(default_factory=lambda: np.empty(0, dtype=np.int64))
    first_scheduled_at: np.ndarray = field(default_factory=lambda: np.empty(0, dtype=np.int64))
    replacement_at: np.ndarray = field(default_factory=lambda: np.empty(0, dtype=np.int64))

    @property
    def first_unscheduled(self) -> dict[int, TurningEvent]:
        """Each wheelset's first unscheduled turning, by row (those that have one)."""
        return _event_dict(self.events, self.first_unscheduled_at)

    @property
    def first_scheduled(self) -> dict[int, TurningEvent]:
        """Each wheelset's first scheduled turning, by row (those that have one)."""
        return _event_dict(self.events, self.first_scheduled_at)

    @property
    def replacement(self) -> dict[int, TurningEvent]:
        """Each replaced wheelset's replacement, by row."""
        return _event_dict(self.events, self.replacement_at)

    def frame(self, ids: ArrayLike, trainsets: ArrayLike) -> pd.DataFrame:
        """The events as a table (``turnings.csv``): one row per wheelset and event."""
        ids, trainsets = np.asarray(ids), np.asarray(trainsets)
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
        e = self.events
        if not len(e):
            return pd.DataFrame([], columns=columns)
        values = (
            ids[e.row].tolist(),
            trainsets[e.row].tolist(),
            e.kind_text().tolist(),
            e.km,
            e.from_mm,
            e.to_mm,
            e.cut_mm,
            np.where(e.visit >= 0, e.visit + 1.0, np.nan),
            e.trigger_text().tolist(),
            e.due_km,
        )
        return pd.DataFrame(dict(zip(columns, values, strict=True)), columns=columns)

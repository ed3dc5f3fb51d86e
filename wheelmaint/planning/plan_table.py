"""``plan.csv`` (one row per wheelset and its action), ``turnings.csv`` and ``visits.csv``, read from the
paths at each trainset's chosen speed level."""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import pandas as pd

from ..fleet.loader import Fleet, structure_label
from .actions import Action
from .level_paths import _Context, _LevelPaths
from .measured import _Measured, _measured_flags, _with_measurements
from .path import EVENT_KINDS, TurningEvents
from .reasons import EXTRA_CUT_MM, format_each, wheelset_reasons

# --- the plan table ------------------------------------------------------------------------------


def _dates(fleet: Fleet, km) -> np.ndarray:
    """Dates [datetime64[ns]] at which the fleet has run ``km`` from the start date (NaT without one)."""
    km = np.asarray(km, dtype=float)
    if not (fleet.km_per_day and fleet.start_date):
        return np.full(km.shape, np.datetime64("NaT"), dtype="datetime64[ns]")
    days = np.where(np.isfinite(km), np.floor(km / fleet.km_per_day), np.nan)
    start = np.datetime64(fleet.start_date, "D")
    out = np.full(km.shape, np.datetime64("NaT"), dtype="datetime64[ns]")
    ok = np.isfinite(days)
    out[ok] = (start + days[ok].astype("timedelta64[D]")).astype("datetime64[ns]")
    return out


def _take(per_level: Mapping[float, object], level_of: np.ndarray, getter) -> np.ndarray:
    """Per wheelset, ``getter(paths)`` at its level."""
    out = None
    for lv, paths in per_level.items():
        values = np.asarray(getter(paths))
        if out is None:
            out = np.empty(values.shape, dtype=values.dtype if values.dtype != object else object)
            out[...] = values
        mask = level_of == lv
        out[mask] = values[mask]
    return out  # type: ignore[return-value]


def _path_columns(lp: _LevelPaths, fleet: Fleet, n: int) -> dict[str, np.ndarray]:
    """Each wheelset's path at one level read into plan.csv's columns (NaN where it has no such event)."""
    paths = lp.paths
    rate = fleet.diameter_drop_per_km()
    d = fleet.wheelsets["diameter_mm"].to_numpy(dtype=float)
    nan = np.full(n, np.nan)
    out = {
        key: nan.copy() for key in ("u_km", "u_from_km", "u_pre", "u_to", "u_due", "s_pre", "s_to", "r_km", "r_from_km")
    }
    out |= {"u_visit": np.full(n, -1), "r_visit": np.full(n, -1), "turnings": np.zeros(n, dtype=int)}
    out |= {key: np.full(n, "", dtype=object) for key in ("u_trigger", "s_trigger", "r_trigger", "path")}
    e = paths.events
    turned = ~e.replace
    out["turnings"] = np.bincount(e.row[turned], minlength=n)
    visit_from_km = np.array([v.from_km for v in paths.visits] + [np.nan])  # [-1]: no visit
    at = paths.first_unscheduled_at
    i, j = np.flatnonzero(at >= 0), at[at >= 0]
    out["u_km"][i], out["u_from_km"][i], out["u_pre"][i], out["u_to"][i] = (
        e.km[j],
        visit_from_km[e.visit[j]],
        e.from_mm[j],
        e.to_mm[j],
    )
    out["u_due"][i], out["u_visit"][i], out["u_trigger"][i] = e.due_km[j], e.visit[j], e.trigger_text()[j]
    at = paths.first_scheduled_at
    i, j = np.flatnonzero(at >= 0), at[at >= 0]
    out["s_pre"][i], out["s_to"][i], out["s_trigger"][i] = e.from_mm[j], e.to_mm[j], e.trigger_text()[j]
    at = paths.replacement_at
    i, j = np.flatnonzero(at >= 0), at[at >= 0]
    out["r_km"][i], out["r_trigger"][i], out["r_visit"][i] = e.km[j], e.trigger_text()[j], e.visit[j]
    out["r_from_km"][i] = np.where(e.visit[j] >= 0, visit_from_km[e.visit[j]], e.km[j])
    # the diameter at the next scheduled turning, as the path has it (after an unscheduled turning)
    next_km = lp.next_turning_km
    base_mm = np.where(np.isfinite(out["u_to"]) & (out["u_km"] <= next_km), out["u_to"], d)
    base_km = np.where(np.isfinite(out["u_to"]) & (out["u_km"] <= next_km), out["u_km"], 0.0)
    reach = base_mm - (next_km - base_km) * rate
    gone_before = np.isfinite(out["r_km"]) & (out["r_km"] < next_km)
    out["s_pre"] = np.where(np.isfinite(out["s_pre"]), out["s_pre"], np.where(gone_before, np.nan, reach))
    out["path"] = _path_texts(e, n)
    out["end_mm"] = np.where(np.isnan(paths.replaced_km), paths.end_mm, np.nan)
    return out


def _path_texts(e: TurningEvents, n: int) -> np.ndarray:
    """plan.csv's ``path`` of each of ``n`` wheelsets: its events in order, "; " between them."""
    km = format_each(e.km, ".0f")
    head = km + " km "
    replaced = e.replace
    text = np.where(
        replaced,
        head + "replace at " + format_each(e.from_mm, ".2f") + " mm",
        head + e.kind_text() + " " + format_each(e.from_mm, ".2f") + ">" + format_each(e.to_mm, ".2f") + " mm",
    )
    order = np.argsort(e.row, kind="stable")  # a wheel's events in order of km, as listed
    rows = e.row[order]
    texts = text[order].tolist()
    bounds = np.searchsorted(rows, np.arange(n + 1)).tolist()
    return np.array(["; ".join(texts[a:b]) for a, b in zip(bounds[:-1], bounds[1:], strict=True)], dtype=object)


def _plan_table(
    context: _Context, per_level: dict[float, _LevelPaths], level_of: np.ndarray, measured: _Measured | None = None
) -> tuple[pd.DataFrame, pd.Series, pd.DataFrame, pd.DataFrame]:
    """plan.csv (one row per wheelset), the :class:`Action` of each wheelset (indexed as plan.csv),
    turnings.csv and visits.csv, all read from the paths at each trainset's chosen level."""
    fleet = context.fleet
    ws = fleet.wheelsets
    n = len(ws)
    d = ws["diameter_mm"].to_numpy(dtype=float)
    current = ws["speed_kmh"].to_numpy(dtype=float)
    turnings, visits, number = _chosen_events(fleet, per_level, level_of)
    by_paths: dict[int, dict[str, np.ndarray]] = {}  # levels with the same paths (no windows) read them once
    for lp in per_level.values():
        if id(lp.paths) not in by_paths:
            by_paths[id(lp.paths)] = _path_columns(lp, fleet, n)
    cols = {lv: by_paths[id(lp.paths)] for lv, lp in per_level.items()}
    c = {key: _take(cols, level_of, lambda x, key=key: x[key]) for key in next(iter(cols.values()))}
    visit_no = {key: _visit_numbers(number, level_of, c[key]) for key in ("u_visit", "r_visit")}
    extra = _take(per_level, level_of, lambda p: p.extra_cut_mm)
    kind, replace_first = _action_kinds(c, extra, level_of, current)
    now = _current_columns(per_level, current, d)
    action = _action_texts(kind, c["s_to"])
    action_km = _action_km(kind, c, context.cycle.next_km)
    frame = pd.DataFrame(
        {
            "wheelset_id": ws["id"].to_numpy(),
            "trainset": ws["trainset"].to_numpy(),
            "car": _labels(ws["car"]),  # keys are tuples; text only in outputs
            "bogie": _labels(ws["bogie"]),
            "diameter_mm": d,
            "km_since_reprofile": ws["km_since_reprofile"].to_numpy(dtype=float),
            "current_speed_kmh": current,
            **now,
            "recommended_speed_kmh": np.where(replace_first, np.nan, level_of),
            "risk_at_recommended": np.where(
                replace_first, "", _take(per_level, level_of, lambda p: p.evaluation.risk_at(d))
            ),
            "p_high": _take(per_level, level_of, lambda p: p.p_high),
            "p_growth": _take(per_level, level_of, lambda p: p.p_growth),
            "efolds_over_horizon": _take(per_level, level_of, lambda p: p.expected),
            "recommended_action": action,
            "action_km": action_km,
            "action_date": _dates(fleet, action_km),
            "visit": np.where(replace_first, visit_no["r_visit"], visit_no["u_visit"]) + 1,
            **_event_columns(context, per_level, level_of, c, extra),
        }
    )
    frame["visit"] = frame["visit"].where(frame["visit"] > 0)
    if measured is not None:
        frame = _with_measurements(frame, per_level, current, measured, _measured_flags(ws, measured))
    frame["reason"] = wheelset_reasons(
        frame,
        fleet=fleet,
        evaluations=context.evaluations,
        belief=context.belief,
        level_of=level_of,
        entered_window=_entered_windows(per_level, level_of, c["u_trigger"], c["u_km"]),
        replace_from_date=_dates(fleet, c["r_from_km"]),
    )
    for column in fleet.extra_columns:
        frame[column] = ws[column].to_numpy()
    return frame, pd.Series(kind, index=frame.index, name="action", dtype=object), turnings, visits


def _visit_numbers(number: dict[tuple[float, int], int], level_of: np.ndarray, visit: np.ndarray) -> np.ndarray:
    """Each wheelset's visit (its index at its level, -1: none) as its number in visits.csv (-1: none),
    by a table per level rather than a dict look-up per wheelset."""
    out = np.full(visit.shape, -1, dtype=np.int64)
    index = np.asarray(visit, dtype=np.int64)
    for lv in np.unique(level_of):
        known = [(i, k) for (level, i), k in number.items() if level == lv and i >= 0]
        table = np.full(max((i for i, _ in known), default=-1) + 2, -1, dtype=np.int64)  # [-1]: none
        for i, k in known:
            table[i] = k
        here = (level_of == lv) & (index >= -1) & (index < table.size - 1)
        out[here] = table[index[here]]
    return out


def _labels(keys) -> list[str]:
    """:func:`~wheelmaint.fleet.loader.structure_label` of each car or bogie key: its names joined by "/"
    where no name holds a "/" or a "\\" (the label is then the plain join), else the label itself."""
    keys = list(keys)
    texts = ["/".join(k) for k in keys]
    for i, (text, key) in enumerate(zip(texts, keys, strict=True)):
        if "\\" in text or text.count("/") != len(key) - 1:
            texts[i] = structure_label(key)
    return texts


def _action_texts(kind: np.ndarray, target_mm: np.ndarray) -> np.ndarray:
    """plan.csv's action of each wheelset (:meth:`Action.text`): each kind's text, and a deeper turning's
    with its target."""
    text_of = {a: a.value for a in Action}
    action = np.array([text_of[k] for k in kind], dtype=object)
    deeper = np.flatnonzero(kind == Action.DEEPER)
    action[deeper] = [Action.DEEPER.text(t) for t in target_mm[deeper].tolist()]
    return action


def _action_kinds(c: dict, extra: np.ndarray, level_of: np.ndarray, current: np.ndarray) -> tuple[np.ndarray, ...]:
    """Each wheelset's :class:`Action` (the first that applies, in the order of Action), and whether its
    replacement comes first (before any unscheduled turning)."""
    replaced = np.isfinite(c["r_km"])
    unscheduled = np.isfinite(c["u_km"])
    replace_first = replaced & (~unscheduled | (c["r_km"] <= np.nan_to_num(c["u_km"], nan=np.inf)))
    cut_next = c["s_pre"] - c["s_to"]
    # deeper than the window-blind routine (which matches bogies and cars too) would turn it
    deeper = np.isfinite(cut_next) & (extra > EXTRA_CUT_MM)
    changed = level_of != current
    kind = np.array(list(Action), dtype=object)[
        np.select([replace_first, unscheduled, deeper, changed], [0, 1, 2, 3], default=4)
    ]
    return kind, replace_first


def _current_columns(per_level: dict[float, _LevelPaths], current: np.ndarray, d: np.ndarray) -> dict:
    """plan.csv's columns of each wheelset now, at its current level."""
    growth_now = np.full(d.shape, np.nan)
    family_now = np.zeros(d.shape, dtype=int)
    order_now = np.zeros(d.shape, dtype=int)
    p_now = np.full(d.shape, np.nan)
    p_any_now = np.full(d.shape, np.nan)
    for lv, paths in per_level.items():
        g, k, m = paths.evaluation.nominal_growth_at(d)
        ph, pg = paths.evaluation.probabilities_at(d)
        mask = current == lv
        growth_now[mask], family_now[mask], order_now[mask] = g[mask], k[mask], m[mask]
        p_now[mask], p_any_now[mask] = ph[mask], pg[mask]
    return {
        "current_risk": _take(per_level, current, lambda p: p.evaluation.risk_at(d)),
        "current_growth_efolds_per_mm": growth_now,
        "current_p_high": p_now,
        "current_p_growth": p_any_now,
        "worst_order": np.where(np.isfinite(growth_now), order_now, 0),
        "worst_family": np.where(np.isfinite(growth_now), family_now, 0),
    }


def _event_columns(
    context: _Context, per_level: dict[float, _LevelPaths], level_of: np.ndarray, c: dict, extra: np.ndarray
) -> dict:
    """plan.csv's columns of each wheelset's events at its chosen level: its unscheduled turning, its next
    scheduled turning, its replacement, the horizon and the next high-risk window."""
    fleet = context.fleet
    d = fleet.wheelsets["diameter_mm"].to_numpy(dtype=float)
    n = d.size
    next_km = context.cycle.next_km
    peak = _take(per_level, level_of, lambda p: p.trigger_p_high)
    next_high = _next_high_windows(per_level, level_of, d)
    km_to_window = np.where(np.isfinite(next_high["to"]), context.km_for_drop(d - next_high["to"]), np.nan)
    return {
        "unscheduled_from_km": c["u_from_km"],
        "unscheduled_to_km": c["u_km"],
        "unscheduled_from_date": _dates(fleet, c["u_from_km"]),
        "unscheduled_to_date": _dates(fleet, c["u_km"]),
        "unscheduled_due_km": c["u_due"],
        "diameter_at_unscheduled_mm": c["u_pre"],
        "unscheduled_turn_to_diameter_mm": c["u_to"],
        "unscheduled_cut_mm": c["u_pre"] - c["u_to"],
        "unscheduled_trigger": c["u_trigger"],
        "peak_p_high_before_turning": np.where(c["u_trigger"] == "window", peak, np.nan),
        "next_turning_km": next_km,
        "next_turning_date": _dates(fleet, next_km),
        "diameter_at_next_turning_mm": c["s_pre"],
        "turn_to_diameter_mm": c["s_to"],
        "cut_mm": c["s_pre"] - c["s_to"],
        "scheduled_trigger": c["s_trigger"],
        "extra_cut_mm": extra,
        "replace_from_km": c["r_from_km"],
        "replace_km": c["r_km"],
        "replace_date": _dates(fleet, c["r_km"]),
        "replace_trigger": c["r_trigger"],
        "turnings_over_horizon": c["turnings"],
        "diameter_at_horizon_mm": c["end_mm"],
        "diameter_wear_mm_per_10k_km": np.full(n, fleet.diameter_drop_per_km() * 1e4),
        "horizon_km": np.full(n, fleet.horizon_km),
        "path": c["path"],
        "next_window_order": next_high["order"],
        "next_window_family": next_high["family"],
        "next_window_from_mm": next_high["from"],
        "next_window_to_mm": next_high["to"],
        "km_to_next_window": km_to_window,
        "date_of_next_window": _dates(fleet, km_to_window),
    }


def _entered_windows(
    per_level: dict[float, _LevelPaths], level_of: np.ndarray, trigger: np.ndarray, unscheduled_km: np.ndarray
) -> list[tuple[float, float] | None]:
    """Per wheelset, the high-risk window [mm] whose entry triggers its unscheduled turning (None: another
    trigger, or no unscheduled turning)."""
    out: list[tuple[float, float] | None] = []
    for row, (lv, why, km) in enumerate(zip(level_of, trigger, unscheduled_km, strict=True)):
        if why == "window" and np.isfinite(km):
            lp = per_level[lv]
            lo, hi = lp.high[int(lp.paths.unturned_window[row])]
            out.append((float(lo), float(hi)))
        else:
            out.append(None)
    return out


def _action_km(kind: np.ndarray, c: dict, next_km: np.ndarray) -> np.ndarray:
    """Km from now by which each wheelset's action (:class:`Action`) is due: the end of its visit's range,
    or its next scheduled turning (0: now)."""
    km = np.where(kind == Action.REPLACE, c["r_km"], np.where(kind == Action.UNSCHEDULED, c["u_km"], next_km))
    return np.nan_to_num(np.asarray(km, dtype=float), nan=0.0)


def _chosen_events(fleet: Fleet, per_level, level_of) -> tuple[pd.DataFrame, pd.DataFrame, dict]:
    """turnings.csv and visits.csv at each trainset's chosen level, and the visits' numbers
    ((level, index at that level) -> number in visits.csv)."""
    ws = fleet.wheelsets
    ids, names = ws["id"].to_numpy(), ws["trainset"].to_numpy()
    chosen_of = dict(zip(names, level_of, strict=True))
    frames, visit_rows = [], []
    for lv, lp in per_level.items():
        table = lp.paths.frame(ids, names)
        keep = table["trainset"].map(chosen_of).to_numpy() == lv
        frames.append(table.assign(_visit=table["visit"] - 1, _level=lv)[keep])
        for i, v in enumerate(lp.paths.visits):
            if chosen_of.get(v.trainset) == lv:
                visit_rows.append((v.to_km, str(v.trainset), lv, i, v))
    visit_rows.sort(key=lambda r: (r[0], r[1], r[3]))
    number = {(lv, i): k for k, (_, _, lv, i, _) in enumerate(visit_rows)}
    visits = pd.DataFrame(
        [
            {
                "visit": k + 1,
                "trainset": v.trainset,
                "from_km": v.from_km,
                "to_km": v.to_km,
                "from_date": None,
                "to_date": None,
                "wheelsets": len(v.rows),
                "lathe_shifts": v.shifts,
                "turned": len(v.rows) - v.replacements,
                "replaced": v.replacements,
                "total_cut_mm": v.total_cut_mm,
                "wheelset_ids": " ".join(str(ids[r]) for r in v.rows),
            }
            for k, (_, _, _, _, v) in enumerate(visit_rows)
        ],
        columns=VISITS_COLUMNS,
    )
    visits["from_date"] = _dates(fleet, visits["from_km"].to_numpy(dtype=float))
    visits["to_date"] = _dates(fleet, visits["to_km"].to_numpy(dtype=float))
    turnings = pd.concat(frames, ignore_index=True) if frames else pd.DataFrame()
    turnings["visit"] = [
        number[(lv, int(i))] + 1 if np.isfinite(i) and i >= 0 else np.nan
        for lv, i in zip(turnings["_level"], turnings["_visit"].to_numpy(dtype=float), strict=True)
    ]
    turnings = turnings.drop(columns=["_visit", "_level"])
    turnings.insert(4, "date", _dates(fleet, turnings["at_km"].to_numpy(dtype=float)))
    order = {k: i for i, k in enumerate(EVENT_KINDS)}
    turnings = turnings.assign(_k=turnings["kind"].map(order)).sort_values(
        ["at_km", "_k", "trainset", "wheelset_id"], kind="stable"
    )
    return turnings.drop(columns="_k").reset_index(drop=True), visits, number


#: The columns of visits.csv.
VISITS_COLUMNS = (
    "visit",
    "trainset",
    "from_km",
    "to_km",
    "from_date",
    "to_date",
    "wheelsets",
    "lathe_shifts",
    "turned",
    "replaced",
    "total_cut_mm",
    "wheelset_ids",
)


def _next_high_windows(per_level: dict[float, _LevelPaths], level_of: np.ndarray, d: np.ndarray) -> dict:
    """The high-risk window each wheel is in or wears into next at its level (NaN: none below it)."""
    out = {key: np.full(d.shape, np.nan) for key in ("from", "to", "order", "family")}
    for lv, paths in per_level.items():
        mask = level_of == lv
        if not mask.any():
            continue
        wins = [w for w in paths.evaluation.windows() if w.risk == "high"]
        if not wins:
            continue
        lo = np.array([w.from_mm for w in wins])
        hi = np.array([w.to_mm for w in wins])
        met = np.where(lo[None, :] < d[mask, None], np.minimum(hi[None, :], d[mask, None]), -np.inf)
        pick = np.argmax(met, axis=1)
        found = np.isfinite(met[np.arange(pick.size), pick])
        for key, values in (
            ("from", lo),
            ("to", hi),
            ("order", np.array([w.order for w in wins], dtype=float)),
            ("family", np.array([w.family for w in wins], dtype=float)),
        ):
            out[key][mask] = np.where(found, values[pick], np.nan)
    return out

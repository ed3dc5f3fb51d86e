"""plan.html's data block: the rows of the action table, the model per level and the trainsets as compact
JSON (gzip + base64) that the page's script reads (:mod:`wheelmaint.report.page` writes the page around it).

Measured spectra: :class:`MeasuredSpectrum` is the hook a later roundness import fills; a wheelset
without one shows "no measurement".
"""

from __future__ import annotations

import base64
import gzip
import json
import math
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from itertools import chain
from json.encoder import encode_basestring as _encode_string

import numpy as np
import pandas as pd

from ..io.tables import round_for_output
from ..planning.planner import ACTIONS, Action, FleetPlan
from .summary import due

__all__ = [
    "MeasuredSpectrum",
    "TABLE_COLUMNS",
    "GROWTH_STRIDE",
    "page_data",
    "page_block",
    "compact",
    "packed_data",
    "unpack_data",
]

#: Every n-th point of an evaluation's diameter grid is embedded for the detail charts (0.005 mm grid:
#: one point per 0.05 mm; the windows are drawn from their exact edges).
GROWTH_STRIDE = 10


@dataclass(frozen=True)
class MeasuredSpectrum:
    """A wheelset's measured roundness spectrum, for the detail view.

    ``orders``: polygon orders [-]; ``amplitude_db``: measured amplitude at each order [dB re 1 um];
    ``model_db``: what the model expects at each order, if known [dB re 1 um]; ``source``: where the
    measurement comes from, in words (file, device); ``measured_on``: ISO date, if known.
    """

    orders: Sequence[int]
    amplitude_db: Sequence[float]
    model_db: Sequence[float] | None = None
    source: str = ""
    measured_on: str | None = None

    def as_json(self) -> dict:
        def numbers(values):
            return None if values is None else [_json_number(v, 2) for v in values]

        return {
            "orders": [int(n) for n in self.orders],
            "db": numbers(self.amplitude_db),
            "model": numbers(self.model_db),
            "source": self.source,
            "date": self.measured_on,
        }


# --- the action table: (key, header, kind); the script renders the same columns ------------------

#: The action table's columns: key in the embedded JSON, header (units in brackets), kind of cell.
TABLE_COLUMNS = (
    ("id", "wheelset", "id"),
    ("trainset", "trainset", "text"),
    ("car", "car", "text"),
    ("d", "D [mm]", "mm"),
    ("now", "now [km/h]", "kmh"),
    ("risk", "risk now", "risk"),
    ("rec", "run at [km/h]", "kmh"),
    ("action", "action", "action"),
    ("due_km", "due [km]", "km"),
    ("due_date", "due by", "date"),
    ("turn_to", "turn to [mm]", "mm"),
    ("cut", "cut [mm]", "mm"),
    ("p_high", "p_high", "p"),
    ("reason", "reason", "reason"),
)
_DETAIL_COLUMNS = (
    ("bogie", "bogie"),
    ("km_since", "km_since_reprofile"),
    ("p_growth", "p_growth"),
    ("efolds", "efolds_over_horizon"),
    ("growth_now", "current_growth_efolds_per_mm"),
    ("worst_order", "worst_order"),
    ("worst_family", "worst_family"),
    ("next_km", "next_turning_km"),
    ("next_date", "next_turning_date"),
    ("pre", "diameter_at_next_turning_mm"),
    ("extra_cut", "extra_cut_mm"),
    ("u_from_km", "unscheduled_from_km"),
    ("u_to_km", "unscheduled_to_km"),
    ("u_from_date", "unscheduled_from_date"),
    ("u_to_date", "unscheduled_to_date"),
    ("nw_order", "next_window_order"),
    ("nw_family", "next_window_family"),
    ("nw_from", "next_window_from_mm"),
    ("nw_to", "next_window_to_mm"),
    ("nw_km", "km_to_next_window"),
    ("nw_date", "date_of_next_window"),
)


def _json_number(value, digits: int | None = None):
    """A finite float (rounded to ``digits`` decimals if given) or None, for the embedded JSON."""
    if value is None or isinstance(value, str):
        return value
    value = float(value)
    if not math.isfinite(value):
        return None
    value = round(value, digits) if digits is not None else value
    return int(value) if value == int(value) and abs(value) < 1e15 else value


def _iso(values) -> list:
    """ISO dates of a datetime64 column (None for NaT)."""
    days = pd.to_datetime(pd.Series(values)).to_numpy(dtype="datetime64[D]")
    text = np.datetime_as_string(days, unit="D").astype(object)
    text[np.isnat(days)] = None
    return text.tolist()


def _json_numbers(values: np.ndarray) -> list:
    """:func:`_json_number` of every value of a numeric array, vectorised."""
    array = np.asarray(values, dtype=float)
    finite = np.isfinite(array)
    whole = finite & (np.abs(array) < 1e15)
    whole[whole] = array[whole] == np.trunc(array[whole])
    out = np.array(array.tolist(), dtype=object)
    out[whole] = np.array(array[whole].astype(np.int64).tolist() + [None], dtype=object)[:-1]
    out[~finite] = None
    return out.tolist()


def _column(values) -> list:
    """A column of the embedded JSON: numbers (None for NaN), text, or ISO dates."""
    array = np.asarray(values)
    if np.issubdtype(array.dtype, np.datetime64):
        return _iso(array)
    if np.issubdtype(array.dtype, np.number):
        return _json_numbers(array)
    if array.dtype == object and pd.api.types.infer_dtype(array, skipna=False) == "string":
        return array.tolist()  # text only (the usual case): as it is
    return ["" if v is None or (isinstance(v, float) and math.isnan(v)) else str(v) for v in array.tolist()]


def _table_frame(result: FleetPlan) -> pd.DataFrame:
    """The plan in urgency order with the action table's and the detail's columns (rounded like plan.csv)."""
    order = result.urgency_order()
    plan = round_for_output(result.plan).iloc[order].reset_index(drop=True)
    due_km, due_date = due(plan, result.fleet.start_date)
    unscheduled = plan["recommended_action"].to_numpy() == Action.UNSCHEDULED
    frame = pd.DataFrame(
        {
            "id": plan["wheelset_id"].astype(str).to_numpy(),
            "trainset": plan["trainset"].astype(str).to_numpy(),
            "car": plan["car"].astype(str).to_numpy(),
            "d": plan["diameter_mm"].to_numpy(),
            "now": plan["current_speed_kmh"].to_numpy(),
            "risk": plan["current_risk"].astype(str).to_numpy(),
            "rec": plan["recommended_speed_kmh"].to_numpy(),
            "action": plan["recommended_action"].astype(str).to_numpy(),
            "kind": result.actions.astype(str).to_numpy()[order],
            "due_km": np.round(due_km),
            "due_date": due_date,
            "turn_to": np.where(unscheduled, plan["unscheduled_turn_to_diameter_mm"], plan["turn_to_diameter_mm"]),
            "cut": np.where(unscheduled, plan["unscheduled_cut_mm"], plan["cut_mm"]),
            "p_high": plan["p_high"].to_numpy(),
            "reason": plan["reason"].astype(str).to_numpy(),
        }
    )
    for key, column in _DETAIL_COLUMNS:
        frame[key] = plan[column].to_numpy()
    risk = round_for_output(result.risk)
    for level in result.fleet.speed_levels_kmh:
        at = risk[risk["speed_kmh"] == level].set_index("wheelset_id")
        frame[f"risk@{level:g}"] = at["risk"].reindex(frame["id"]).astype(str).to_numpy()
        frame[f"p_high@{level:g}"] = at["p_high"].reindex(frame["id"]).to_numpy()
    return frame


def _levels_json(result: FleetPlan) -> list[dict]:
    """Per level: nominal growth of the fastest family on the (thinned) grid, f2, and its windows."""
    out = []
    windows = round_for_output(result.windows)
    for level, evaluation in result.evaluations.items():
        grid = evaluation.grid_mm[::GROWTH_STRIDE]
        growth, _, _ = evaluation.nominal_growth_at(grid)
        rounded = round_for_output(pd.DataFrame({"growth_efolds_per_mm": growth}))["growth_efolds_per_mm"]
        at = windows[windows["speed_kmh"] == level]
        out.append(
            {
                "kmh": _json_number(level),
                "hz": _json_number(evaluation.nominal_hz, 2),
                "d0": _json_number(float(grid[0]), 4),
                "step": _json_number(float(grid[1] - grid[0]), 4) if grid.size > 1 else 1.0,
                "g": [_json_number(v) for v in rounded.tolist()],
                "windows": [
                    [_json_number(w.window_from_mm), _json_number(w.window_to_mm), w.risk, int(w.family), int(w.order)]
                    for w in at.itertuples()
                ],
            }
        )
    return out


def _trainsets_json(result: FleetPlan) -> dict:
    """Per trainset: [level now, the plan's level [km/h], next turning in [km], its date (ISO)]."""
    table = result.trainsets
    if not len(table):
        return {}
    rounded = round_for_output(table)
    columns = [_json_numbers(rounded[c].to_numpy()) for c in ("current_speed_kmh", "recommended_speed_kmh")]
    columns += [_json_numbers(rounded["next_turning_km"].to_numpy()), _iso(rounded["next_turning_date"])]
    names = [str(t) for t in rounded["trainset"].tolist()]
    return {name: list(values) for name, values in zip(names, zip(*columns, strict=True), strict=True)}


def page_data(result: FleetPlan, measurements: Mapping[str, MeasuredSpectrum] | None = None) -> dict:
    """What the page's script reads: the rows of the action table (urgency order) with the detail
    columns, the model per level, the trainsets, thresholds and measurements."""
    cols, columns = _page_columns(result)
    return _page_dict(result, measurements, cols, [list(row) for row in zip(*columns, strict=True)])


def _page_columns(result: FleetPlan) -> tuple[list[str], list[list]]:
    """The keys of the page's rows and each column's values, as the embedded JSON holds them."""
    frame = _table_frame(result)
    return list(frame.columns), [_column(frame[c]) for c in frame.columns]


def _page_dict(
    result: FleetPlan, measurements: Mapping[str, MeasuredSpectrum] | None, cols: list[str], rows: list | str
) -> dict:
    fleet = result.fleet
    return {
        "cols": cols,
        "rows": rows,
        "actions": list(ACTIONS),
        "levels": _levels_json(result),
        "trainsets": _trainsets_json(result),
        "high": fleet.risk.high_efolds_per_mm,
        "medium": fleet.risk.medium_efolds_per_mm,
        "measured_db": fleet.risk.measured_polygon_db,
        "new_mm": fleet.new_diameter_mm,
        "limit_mm": fleet.limit_diameter_mm,
        "dated": bool(fleet.start_date and fleet.km_per_day),
        "drop_mm_per_km": fleet.diameter_drop_per_km(),
        "measurements": {str(k): v.as_json() for k, v in (measurements or {}).items()},
    }


def _split_sentences(text: str) -> list[str]:
    """``text`` cut after every ". " (joined again with " " it is ``text`` exactly)."""
    return re.split(r"(?<=\.) ", text)


def compact(data: dict) -> dict:
    """``data`` with its rows made small for the page, losslessly (the script undoes it on load).

    A text column with few distinct values holds indices into ``dict[column]``; the reasons are
    lists of indices into ``sentences`` (a plan's reasons repeat most of their sentences: about a
    third of the text at 10,000 wheelsets).
    """
    cols, rows = data["cols"], data["rows"]
    tables: dict[str, list[str]] = {}
    encoded = [list(row) for row in rows]
    for j, key in enumerate(cols):
        values = [row[j] for row in rows]
        if key == "reason":
            index: dict[str, int] = {}
            for row, text in zip(encoded, values, strict=True):
                row[j] = [index.setdefault(part, len(index)) for part in _split_sentences(text)]
            data = data | {"sentences": list(index)}
        elif values and all(isinstance(v, str) for v in values):
            distinct = dict.fromkeys(values)
            if len(distinct) <= len(values) // 2:
                lookup = {v: i for i, v in enumerate(distinct)}
                for row, value in zip(encoded, values, strict=True):
                    row[j] = lookup[value]
                tables[key] = list(distinct)
    return data | {"rows": encoded, "dict": tables}


def packed_data(data: dict) -> str:
    """The page's data block: :func:`compact` ``data`` as JSON, gzip-compressed (no time stamp: the same
    plan gives the same bytes) and base64-encoded. The script inflates it with the browser's own
    ``DecompressionStream``. A 100,000-wheelset plan's JSON (tens of MB: reasons with numbers, ids
    repeated in the trainset, car and bogie columns) compresses about tenfold; base64 has no character
    that could close the script element."""
    text = json.dumps(compact(data), separators=(",", ":"), ensure_ascii=False, allow_nan=False)
    return base64.b64encode(gzip.compress(text.encode("utf-8"), compresslevel=6, mtime=0)).decode("ascii")


def page_block(
    result: FleetPlan, measurements: Mapping[str, MeasuredSpectrum] | None = None, *, head: int = 0
) -> tuple[dict, str]:
    """(:func:`page_data` with only its first ``head`` rows, the page's data block): the block is
    :func:`packed_data` of the whole :func:`page_data`, byte for byte, but its JSON is built column by
    column (:func:`_compact_rows_json`) instead of row by row."""
    cols, columns = _page_columns(result)
    data = _page_dict(result, measurements, cols, _ROWS_MARK)
    rows, extra = _compact_rows_json(cols, columns)
    text = json.dumps(data | extra, separators=(",", ":"), ensure_ascii=False, allow_nan=False)
    text = text.replace(json.dumps(_ROWS_MARK), rows, 1)  # "cols" comes first and holds no such text
    block = base64.b64encode(gzip.compress(text.encode("utf-8"), compresslevel=6, mtime=0)).decode("ascii")
    head_rows = [list(row) for row in zip(*(c[:head] for c in columns), strict=True)]
    return data | {"rows": head_rows}, block


#: Stands for the rows in the JSON of the rest of the data (a NUL: no text of a plan holds one).
_ROWS_MARK = "\x00rows\x00"


def _compact_rows_json(cols: list[str], columns: list[list]) -> tuple[str, dict]:
    """The JSON text of :func:`compact`'s rows, and its "sentences" and "dict", from the columns: each
    column's cells encoded at once (every distinct value once), then the rows joined."""
    n = len(columns[0]) if columns else 0
    cells: list[list[str]] = []
    tables: dict[str, list[str]] = {}
    sentences: list[str] = []
    for key, values in zip(cols, columns, strict=True):
        if key == "reason":
            sentences, encoded = _sentence_cells(values)
            cells.append(encoded)
            continue
        kinds = {str if issubclass(k, str) else k for k in set(map(type, values))}  # np.str_ is text too
        if values and kinds == {str}:
            codes, distinct = pd.factorize(np.array(values, dtype=object))
            if len(distinct) <= n // 2:
                tables[key] = distinct.tolist()
                cells.append(codes.astype(str).tolist())
                continue
        cells.append(_json_cells(values, kinds))
    rows = "[[" + "],[".join(map(",".join, zip(*cells, strict=True))) + "]]" if n else "[]"
    extra: dict = {"sentences": sentences} if "reason" in cols else {}
    return rows, extra | {"dict": tables}


def _json_cells(values: list, kinds: set) -> list[str]:
    """Each value's JSON text (as ``json.dumps`` writes it in the page's block)."""
    if kinds <= {str, type(None)}:
        texts = np.array(values, dtype=object)
        none = pd.isna(texts)  # None only: the rest is text
        if none.any():
            texts[none] = ""
        out = np.array(list(map(_encode_string, texts.tolist())), dtype=object)
        out[none] = "null"
        return out.tolist()
    if kinds <= {int, float, type(None)}:  # repr is JSON's text of an int and a float (finite: NaN is None here)
        out = np.array(list(map(repr, values)), dtype=object)
        out[pd.isna(np.array(values, dtype=object))] = "null"  # None (no NaN: _json_numbers makes it None)
        return out.tolist()
    return [json.dumps(v, ensure_ascii=False, allow_nan=False) for v in values]


def _sentence_cells(values: list) -> tuple[list[str], list[str]]:
    """The reasons as :func:`compact` encodes them: (the sentences in order of first use, each row's
    JSON list of sentence indices). Each distinct reason is split once."""
    if not values:
        return [], []
    codes, distinct = pd.factorize(np.array(values, dtype=object))
    parts = [text.split(". ") for text in distinct.tolist()]  # as _split_sentences, the "." put back below
    counts = np.fromiter(map(len, parts), dtype=np.int64, count=len(parts))
    flat = np.array(list(chain.from_iterable(parts)), dtype=object)
    ends = np.cumsum(counts) - 1
    inner = np.ones(len(flat), dtype=bool)
    inner[ends] = False
    flat[inner] = flat[inner] + "."
    index, sentences = pd.factorize(flat)
    pieces = index.astype(str).astype(object)
    pieces[inner] = pieces[inner] + ","
    pieces[ends] = pieces[ends] + "\x01"
    lists = "".join(pieces.tolist()).split("\x01")[:-1]
    encoded = "[" + np.array(lists, dtype=object) + "]"
    return sentences.tolist(), encoded[codes].tolist()


def unpack_data(block: str) -> dict:
    """The data of a page's data block (:func:`packed_data` undone), for tests and tools."""
    return json.loads(gzip.decompress(base64.b64decode(block)).decode("utf-8"))

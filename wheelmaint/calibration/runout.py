"""The roundness device's own export: measured radial runout per angle, turned into polygon orders by FFT.

A long CSV, one row per sample: ``wheelset_id, measured_on, diameter_mm, speed_kmh, km_since_reprofile,
angle_deg, radius_um`` (``measured_on`` optional). The samples of one measurement (one wheelset and
date) must be N >= 2 (MIN_ORDERS + 1) equally spaced angles over one revolution (spacing 360 / N deg,
each angle once, read to 0.01 deg); an uneven or missing sample is refused with its line.

Or one row per measurement with its N samples as columns (the export "one row of N equally spaced
samples"): ``wheelset_id, measured_on, diameter_mm, speed_kmh, km_since_reprofile, radius_0_um ...
radius_<N-1>_um`` (``measured_on`` optional; numbering from 1 is read too), sample j at 360 j / N deg;
a sample column missing from the numbering, or an empty or non-number sample, is refused with its
``file:line: column``. :func:`read_campaign` reads any of the three formats (order columns too).

Normalisation: with r_j the N radii [um] at angles 2 pi j / N, X_k = sum_j r_j exp(-2 pi i j k / N)
and the amplitude of order k is the **peak amplitude** of its sinusoid, 2 |X_k| / N [um]; in dB re 1 um,
20 log10 of it (the order columns' unit; below 1 nm it reads -60 dB). A radius profile
r(theta) = a cos(k theta + phi) gives exactly a at order k. Orders 1..N/2 - 1 are given (the Nyquist
order is not: its phase is lost).
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from ..errors import InputError
from ..fleet.loader import MAX_CSV_BYTES
from ..io.csvread import parse_number, read_csv_table
from .measurements import AMPLITUDE_RANGE_DB, MIN_ORDERS, Measurements, read_measurements

__all__ = [
    "RUNOUT_COLUMNS",
    "is_runout_file",
    "order_amplitudes_db",
    "read_campaign",
    "read_runout",
    "read_sample_rows",
]

RUNOUT_COLUMNS = ("wheelset_id", "diameter_mm", "speed_kmh", "km_since_reprofile", "angle_deg", "radius_um")
#: A sample column of the one-row export: radius_<j>_um.
SAMPLE_COLUMN = re.compile(r"^radius_(\d+)_um$")
#: The one-row export's columns besides the samples (measured_on optional).
ROW_COLUMNS = ("wheelset_id", "diameter_mm", "speed_kmh", "km_since_reprofile")
#: Angles are read to this [deg].
ANGLE_TOLERANCE_DEG = 0.01


def order_amplitudes_db(radius_um: np.ndarray) -> np.ndarray:
    """Peak amplitude [dB re 1 um] of orders 1..N/2 - 1 of N equally spaced radii [um] (module docstring)."""
    r = np.asarray(radius_um, dtype=float)
    n = r.size
    peak = 2.0 * np.abs(np.fft.rfft(r - r.mean()))[1 : n // 2 + (n % 2)] / n
    if n % 2 == 0:
        peak = peak[: n // 2 - 1]
    with np.errstate(divide="ignore"):
        db = 20.0 * np.log10(peak)
    return np.clip(np.nan_to_num(db, neginf=AMPLITUDE_RANGE_DB[0]), *AMPLITUDE_RANGE_DB)


def is_runout_file(path: str | Path, *, dialect: str = "standard") -> bool:
    """Whether a CSV's header has the runout export's ``angle_deg`` and ``radius_um`` columns."""
    table = read_csv_table(path, what="measurement file", dialect=dialect, max_bytes=MAX_CSV_BYTES)
    return "angle_deg" in table.columns and "radius_um" in table.columns


def read_campaign(path: str | Path, *, dialect: str = "standard") -> Measurements:
    """A measurement campaign in any format the fit reads: order columns
    (:func:`~wheelmaint.calibration.measurements.read_measurements`), the long runout export
    (:func:`read_runout`) or one row of N samples per measurement (:func:`read_sample_rows`), told
    apart by the header."""
    table = read_csv_table(path, what="measurement file", dialect=dialect, max_bytes=MAX_CSV_BYTES)
    if "angle_deg" in table.columns and "radius_um" in table.columns:
        return read_runout(path, dialect=dialect)
    if any(SAMPLE_COLUMN.match(c) for c in table.columns):
        return read_sample_rows(path, dialect=dialect)
    return read_measurements(path, dialect=dialect)


def read_sample_rows(path: str | Path, *, dialect: str = "standard") -> Measurements:
    """Read the one-row-of-N-samples export and return its measurements with the orders by FFT (module
    docstring: the same normalisation as :func:`read_runout`).

    Raises
    ------
    InputError
        One line naming ``file:line: column``: a missing column, a gap in the sample numbering, fewer than
        2 (MIN_ORDERS + 1) samples, an empty sample or a value that is not a number.
    """
    table = read_csv_table(path, what="runout file", dialect=dialect, max_bytes=MAX_CSV_BYTES)
    for name in ROW_COLUMNS:
        if name not in table.columns:
            raise InputError(
                f"{table.header_where()}: {name}: missing column '{name}' (one-row runout export: "
                f"{', '.join(ROW_COLUMNS)}, radius_0_um ... radius_<N-1>_um)"
            )
    numbered = {int(m.group(1)): c for c in table.columns if (m := SAMPLE_COLUMN.match(c))}
    first = min(numbered)
    need = 2 * (MIN_ORDERS + 1)
    if first not in (0, 1):
        raise InputError(
            f"{table.header_where()}: {table.original_names[numbered[first]]}: the samples must be numbered from "
            "radius_0_um (or radius_1_um) up"
        )
    count = max(numbered) - first + 1
    gap = next((j for j in range(first, first + count) if j not in numbered), None)
    if gap is not None:
        raise InputError(
            f"{table.header_where()}: radius_{gap}_um: missing column: the {count} samples "
            f"radius_{first}_um..radius_{first + count - 1}_um must be equally spaced over 360 deg, every one given"
        )
    if count < need:
        raise InputError(
            f"{table.header_where()}: radius_{first}_um: {count} samples, at least {need} equally spaced are needed "
            f"for orders 1..{MIN_ORDERS}"
        )
    if not table.rows:
        raise InputError(f"{table.path}: the runout file has a header but no measurements")
    columns = [numbered[j] for j in range(first, first + count)]
    radii = np.empty((len(table.rows), count))
    for j, name in enumerate(columns):
        cells = table.column(name)
        values = np.array([parse_number(c, table.dialect) for c in cells], dtype=float)
        bad = np.flatnonzero(~np.isfinite(values))
        if bad.size:
            i = int(bad[0])
            what = (
                "is missing (every one of the N samples must be given)"
                if not cells[i]
                else f"must be a number, got {cells[i]!r}"
            )
            raise InputError(f"{table.where(i, table.original_names[name])}: sample {what}")
        radii[:, j] = values
    meta = _number_columns(table, ROW_COLUMNS[1:])
    dates = table.column("measured_on") if "measured_on" in table.columns else [""] * len(table.rows)
    return Measurements.from_arrays(
        [c.strip() for c in table.column("wheelset_id")],
        meta["diameter_mm"],
        meta["speed_kmh"],
        meta["km_since_reprofile"],
        np.round(np.array([order_amplitudes_db(r) for r in radii]), 2),
        measured_on=[_date(d, table, i) if d else None for i, d in enumerate(dates)],
        path=table.path,
        lines=table.lines,
    )


def read_runout(path: str | Path, *, dialect: str = "standard") -> Measurements:
    """Read a runout export and return its measurements with the orders by FFT (module docstring).

    Raises
    ------
    InputError
        One line naming ``file:line: column``: a missing column, a value that is not a number, fewer than
        2 (MIN_ORDERS + 1) samples, an angle given twice, or samples not equally spaced over 360 deg.
    """
    table = read_csv_table(path, what="runout file", dialect=dialect, max_bytes=MAX_CSV_BYTES)
    for name in RUNOUT_COLUMNS:
        if name not in table.columns:
            raise InputError(
                f"{table.path}:1: {name}: missing column '{name}' (runout export: {', '.join(RUNOUT_COLUMNS)})"
            )
    if not table.rows:
        raise InputError(f"{table.path}: the runout file has a header but no samples")
    numbers = _number_columns(table, RUNOUT_COLUMNS[1:])
    ids = [c.strip() for c in table.column("wheelset_id")]
    dates = table.column("measured_on") if "measured_on" in table.columns else [""] * len(ids)
    groups: dict[tuple[str, str], list[int]] = {}
    for i, key in enumerate(zip(ids, dates, strict=True)):
        groups.setdefault(key, []).append(i)
    rows, spectra = [], []
    need = 2 * (MIN_ORDERS + 1)
    for (ident, date), members in groups.items():
        index = np.asarray(members)
        angles = numbers["angle_deg"][index] % 360.0
        order = np.argsort(angles, kind="stable")
        where = table.where(int(index[order[0]]), table.original_names["angle_deg"])
        label = f"wheelset '{ident}'" + (f" on {date}" if date else "")
        if index.size < need:
            raise InputError(
                f"{where}: {label}: {index.size} samples, at least {need} equally spaced are needed for orders "
                f"1..{MIN_ORDERS}"
            )
        step = 360.0 / index.size
        expected = np.arange(index.size) * step
        sorted_angles = angles[order]
        off = np.flatnonzero(np.abs(sorted_angles - (expected + sorted_angles[0])) > ANGLE_TOLERANCE_DEG)
        if off.size:
            j = int(off[0])
            line = table.where(int(index[order[j]]), table.original_names["angle_deg"])
            raise InputError(
                f"{line}: {label}: samples are not equally spaced over 360 deg ({index.size} samples: every "
                f"{step:g} deg expected, this one at {sorted_angles[j]:g} deg; a sample missing or given twice?)"
            )
        first = int(index[0])
        for name in ("diameter_mm", "speed_kmh", "km_since_reprofile"):
            if np.ptp(numbers[name][index]) > 0:
                raise InputError(
                    f"{table.where(first, table.original_names[name])}: {label}: {name} differs between samples"
                )
        spectra.append(order_amplitudes_db(numbers["radius_um"][index][order]))
        rows.append((ident, date or None, first))
    count = min(s.size for s in spectra)
    amplitudes = np.array([s[:count] for s in spectra])
    firsts = [r[2] for r in rows]
    return Measurements.from_arrays(
        [r[0] for r in rows],
        numbers["diameter_mm"][firsts],
        numbers["speed_kmh"][firsts],
        numbers["km_since_reprofile"][firsts],
        np.round(amplitudes, 2),
        measured_on=[None if r[1] is None else _date(r[1], table, r[2]) for r in rows],
        path=table.path,
        lines=[table.lines[i] for i in firsts],
    )


def _date(cell: str, table, row: int):
    import datetime as dt

    try:
        return dt.date.fromisoformat(cell)
    except ValueError:
        raise InputError(f"{table.where(row, 'measured_on')}: measured_on must be an ISO date, got {cell!r}") from None


def _number_columns(table, names) -> dict[str, np.ndarray]:
    """Each named column as numbers; the first cell that is not one is refused with its line."""
    out = {}
    for name in names:
        cells = table.column(name)
        values = np.array([parse_number(c, table.dialect) for c in cells], dtype=float)
        bad = np.flatnonzero(~np.isfinite(values))
        if bad.size:
            i = int(bad[0])
            raise InputError(f"{table.where(i, table.original_names[name])}: {name} must be a number, got {cells[i]!r}")
        out[name] = values
    return out

"""The growth table's one column table (:data:`wheelmaint.atlas.database.COLUMNS`): the SQL schema, the
column list and the value ranges are read from it, and they must describe the atlases that were shipped."""

from __future__ import annotations

import sqlite3
from pathlib import Path

import pytest

from wheelmaint.atlas.database import _KEY, _SCHEMA, ATLAS_RANGES, COLUMNS, GROWTH_COLUMNS

PRESETS = Path(__file__).resolve().parents[2] / "wheelmaint" / "presets"


def _columns(connection: sqlite3.Connection) -> list[tuple[str, str, int, int]]:
    """(name, type, NOT NULL, position in the primary key) of each column of the growth table."""
    return [
        (name, kind, notnull, pk) for _, name, kind, notnull, _, pk in connection.execute("PRAGMA table_info(growth)")
    ]


@pytest.mark.parametrize("atlas", ["crh3-atlas.sqlite", "crh3-modal-atlas.sqlite"])
def test_the_schema_written_now_is_the_schema_of_the_shipped_atlases(atlas):
    shipped = sqlite3.connect(f"file:{PRESETS / atlas}?mode=ro", uri=True)
    fresh = sqlite3.connect(":memory:")
    fresh.executescript(_SCHEMA)
    try:
        assert _columns(fresh) == _columns(shipped)
    finally:
        shipped.close()
        fresh.close()


def test_the_column_list_and_ranges_come_from_the_one_table():
    assert GROWTH_COLUMNS == tuple(c.name for c in COLUMNS)
    assert set(_KEY) <= set(GROWTH_COLUMNS)
    # every number column has its range; an INTEGER column holds whole numbers; the one TEXT column is
    # checked against the wear laws instead
    assert set(ATLAS_RANGES) == {c.name for c in COLUMNS} - {"wear_law"}
    for c in COLUMNS:
        if c.sql_type != "TEXT":
            integer, low, high, nullable, why = ATLAS_RANGES[c.name]
            assert (integer, nullable) == (c.sql_type == "INTEGER", c.nullable)
            assert low < high and why

"""OutputDir puts every file on disk before it publishes the report: the files written through it in a
background thread as they are written, the rest (written by path, e.g. by a worker process) at publishing;
a file that cannot be put on disk stops the publishing and leaves the previous report as it was."""

from __future__ import annotations

import threading

import pytest

from wheelmaint.errors import WheelmaintError
from wheelmaint.io import atomic
from wheelmaint.io.atomic import OutputDir


@pytest.fixture
def synced(monkeypatch):
    calls: list[tuple[str, str]] = []
    real = atomic._fsync_file

    def record(path):
        calls.append((path.name, threading.current_thread().name))
        real(path)

    monkeypatch.setattr(atomic, "_fsync_file", record)
    return calls


def test_every_file_is_synced_once_before_the_report_is_published(tmp_path, synced):
    with OutputDir(tmp_path / "report") as staged:
        staged.write_text("plan.csv", "a,b\n1,2\n")
        staged.write_bytes("chart.png", b"\x89PNG")
        staged.write_text("plan.csv", "a,b\n1,3\n")  # written again: synced again, after the new text
        staged.path("plan.xlsx").write_bytes(b"PK")  # as a worker writes it: by path
        assert not (tmp_path / "report").exists()
    names = sorted(name for name, _ in synced)
    assert names == ["chart.png", "plan.csv", "plan.csv", "plan.xlsx"]
    threads = dict(synced)
    assert threads["chart.png"].startswith("wheelmaint-fsync")  # written through OutputDir: in the background
    assert threads["plan.xlsx"] == threading.main_thread().name  # by path: at publishing
    assert (tmp_path / "report" / "plan.csv").read_text() == "a,b\n1,3\n"
    assert sorted(p.name for p in (tmp_path / "report").iterdir()) == ["chart.png", "plan.csv", "plan.xlsx"]
    assert not [t for t in threading.enumerate() if t.name.startswith("wheelmaint-fsync")]  # the thread has ended


def test_a_file_that_cannot_be_synced_stops_the_publishing(tmp_path, monkeypatch):
    report = tmp_path / "report"
    with OutputDir(report) as staged:
        staged.write_text("manifest.json", '{"wheelmaint_version": "previous"}\n')
    previous = (report / "manifest.json").read_bytes()

    def failing(path):
        raise OSError(5, "Input/output error")

    monkeypatch.setattr(atomic, "_fsync_file", failing)
    with pytest.raises(WheelmaintError, match="cannot publish the report: Input/output error"):
        with OutputDir(report) as staged:
            staged.write_text("manifest.json", '{"new": 1}\n')
    assert (report / "manifest.json").read_bytes() == previous
    assert not list(tmp_path.glob(".report.wheelmaint-staging*"))


def test_an_exception_in_the_block_publishes_nothing_and_stops_the_thread(tmp_path, synced):
    with pytest.raises(KeyboardInterrupt), OutputDir(tmp_path / "report") as staged:
        staged.write_text("plan.csv", "x\n")
        raise KeyboardInterrupt
    assert not (tmp_path / "report").exists()
    assert not [t for t in threading.enumerate() if t.name.startswith("wheelmaint-fsync")]

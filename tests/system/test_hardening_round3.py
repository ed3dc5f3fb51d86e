"""Hardening, round 3 (issue 22): each defect the round reproduced, with the test that shows it fixed.

Ids read verbatim; structure keys that cannot collide; reports published as one set; safe CSV cells;
control and invisible characters refused; atlas values checked; scheduler addresses checked; workers
that die with their parent; SIGTERM that stops a build at once; a regex id_pattern that cannot hang.
"""

from __future__ import annotations

import csv
import io
import json
import os
import signal
import socket
import sqlite3
import subprocess
import sys
import textwrap
import threading
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from wheelmaint.cli.app import main
from wheelmaint.errors import InputError
from wheelmaint.fleet.loader import load_fleet, structure_label
from wheelmaint.io.atomic import OutputDir
from wheelmaint.io.tables import csv_text

REPO = Path(__file__).resolve().parents[2]

FLEET_HEAD = """\
vehicle: crh3
speed_levels_kmh: [300, 250]
wheel: {new_diameter_mm: 920, limit_diameter_mm: 830}
wear: {radius_loss_mm_per_10k_km: 0.05}
wheelset_defaults: {km_since_reprofile: 0}  # these cases are about ids and files, not the turning history
"""


def write_fleet(tmp_path: Path, wheelsets: str | None, extra: str = "", name: str = "fleet.yaml") -> Path:
    """A fleet file: FLEET_HEAD, ``extra`` and the inline ``wheelsets`` (YAML list items; None: none)."""
    path = tmp_path / name
    inline = "" if wheelsets is None else "wheelsets:\n" + textwrap.dedent(wheelsets)
    path.write_text(FLEET_HEAD + extra + inline, encoding="utf-8")
    return path


def run(capsys, argv):
    with pytest.raises(SystemExit) as info:
        main(argv)
    out, err = capsys.readouterr()
    return info.value.code, out, err


# --- 1. ids are text, always ----------------------------------------------------------------------------------------

VERBATIM = ["0123", "12:30", "1_000", "0x1F", "0o17", "+12", "1.50", "yes", "1e3", "2026-12-01", ".inf"]


@pytest.mark.parametrize("written", VERBATIM)
def test_a_yaml_id_is_kept_exactly_as_written(tmp_path, written):
    path = write_fleet(
        tmp_path,
        f"""\
        - {{id: {written}, trainset: 007, car: 01, bogie: 2, diameter_mm: 900, speed_kmh: 300, note: 0777}}
        """,
        extra="turning: {next_km: {007: 5000}}\n",
    )
    row = load_fleet(path).wheelsets.iloc[0]
    assert row["id"] == written  # YAML 1.1 would make 83, 750, 1000, 31, 15, 12, 1.5, True, ...
    assert row["trainset"] == "007" and row["car"] == ("007", "01") and row["bogie"] == ("007", "01", "2")
    assert row["note"] == "0777"
    assert load_fleet(path).turning.next_km == {"007": 5000.0}  # trainset names as keys: text too


def test_a_null_id_is_still_missing(tmp_path):
    path = write_fleet(tmp_path, "- {id: ~, diameter_mm: 900, speed_kmh: 300}\n")
    with pytest.raises(InputError, match=r"fleet\.yaml:\d+: wheelset .*missing field 'id'"):
        load_fleet(path)


def test_csv_ids_are_text(tmp_path):
    (tmp_path / "w.csv").write_text("id,trainset,diameter_mm,speed_kmh\n0123,007,900,300\n1e3,007,901,300\n")
    fleet = load_fleet(write_fleet(tmp_path, None, extra="wheelsets_csv: w.csv\n"))
    assert list(fleet.wheelsets["id"]) == ["0123", "1e3"] and set(fleet.wheelsets["trainset"]) == {"007"}


# --- 2. structure keys are tuples; their text cannot collide -------------------------------------------------------


def test_car_keys_of_different_trainsets_do_not_merge(tmp_path):
    path = write_fleet(
        tmp_path,
        """\
        - {id: w1, trainset: A, car: B/C, bogie: "1", diameter_mm: 919, speed_kmh: 300}
        - {id: w2, trainset: A, car: B/C, bogie: "1", diameter_mm: 919, speed_kmh: 300}
        - {id: w3, trainset: A/B, car: C, bogie: "1", diameter_mm: 880, speed_kmh: 300}
        - {id: w4, trainset: A/B, car: C, bogie: "1", diameter_mm: 880, speed_kmh: 300}
        """,
    )
    ws = load_fleet(path).wheelsets
    assert ws["car"].nunique() == 2 and ws["bogie"].nunique() == 2
    labels = {structure_label(k) for k in ws["car"]}
    assert labels == {"A/B\\/C", "A\\/B/C"}
    # the turning solver groups by these keys: the 919 mm wheels get the routine cut, not 40 mm to match 880
    from wheelmaint.planning.turning import solve_turning

    pre = ws["diameter_mm"].to_numpy(dtype=float)
    solution = solve_turning(
        pre,
        np.array([True, True, False, False]),
        3.0,
        np.empty((0, 2)),
        bogie=ws["bogie"].to_numpy(),
        car=ws["car"].to_numpy(),
        bogie_limit_mm=2.0,
        car_limit_mm=4.0,
        limit_mm=830.0,
    )
    assert pre[:2] - solution.target_mm[:2] == pytest.approx([3.0, 3.0])


names = st.text(alphabet=st.sampled_from("ab/\\"), max_size=4)


@settings(max_examples=300, deadline=None)
@given(st.lists(names, min_size=1, max_size=3), st.lists(names, min_size=1, max_size=3))
def test_structure_labels_are_injective(a, b):
    assert (structure_label(tuple(a)) == structure_label(tuple(b))) == (tuple(a) == tuple(b))


# --- 4. every written cell is safe ---------------------------------------------------------------------------------


def test_a_bare_cr_in_a_cell_is_quoted_and_reads_back_as_one_row():
    frame = pd.DataFrame({"id": ["a\rb", "c\nd", "e\r\nf", 'g"h'], "note": ["x,y", "", "=1", ""]})
    text = csv_text(frame)
    rows = list(csv.reader(io.StringIO(text, newline="")))
    assert len(rows) == 5 and [r[0] for r in rows[1:]] == ["a\rb", "c\nd", "e\r\nf", 'g"h']
    assert "\r\n" not in text.replace('"e\r\nf"', "")  # row ends stay LF
    eu = list(csv.reader(io.StringIO(csv_text(frame, dialect="eu"), newline=""), delimiter=";"))
    assert len(eu) == 5


cells = st.text(alphabet=st.sampled_from('ab,;"\r\n\t =+-@'), max_size=6)


@settings(max_examples=200, deadline=None)
@given(st.lists(cells, min_size=1, max_size=5), st.sampled_from(["standard", "eu"]))
def test_any_text_reads_back_cell_for_cell(values, dialect):
    from wheelmaint.io.tables import neutralise_cell

    text = csv_text(pd.DataFrame({"id": values}), dialect=dialect)
    rows = list(csv.reader(io.StringIO(text, newline=""), delimiter="," if dialect == "standard" else ";"))
    assert [r[0] if r else "" for r in rows[1:]] == [neutralise_cell(v) for v in values]


@pytest.mark.parametrize("header", ['=HYPERLINK("http://x","y")', "@cmd", "+1", "-1"])
def test_formula_triggers_in_headers_are_neutralised(header):
    first = csv_text(pd.DataFrame({"id": ["a"], header: ["b"]})).splitlines()[0]
    assert next(csv.reader([first]))[1] == "'" + header


@pytest.mark.parametrize(
    ("cell", "message"),
    [
        ("A\x1b[31mB", r"w\.csv:2: id holds the control character U\+001B"),
        ("A\x01B", r"w\.csv:2: id holds the control character U\+0001"),
        ("A\u200bB", r"w\.csv:2: id holds the invisible .* U\+200B ZERO WIDTH SPACE"),
        ("A\u202eB", r"w\.csv:2: id holds the invisible or direction-changing character U\+202E"),
        ("A\u00a0B", r"w\.csv:2: id holds the space-like character U\+00A0"),
    ],
)
def test_control_and_invisible_characters_in_ids_are_refused_at_load(tmp_path, capsys, cell, message):
    (tmp_path / "w.csv").write_text(f"id,diameter_mm,speed_kmh\n{cell},900,300\n", encoding="utf-8")
    path = write_fleet(tmp_path, None, extra="wheelsets_csv: w.csv\n")
    with pytest.raises(InputError, match=message):
        load_fleet(path)
    code, out, err = run(capsys, ["plan", str(path), "--out", str(tmp_path / "r")])
    assert code == 2 and err.count("\n") == 1 and err.isprintable() is False  # only its newline
    assert all(ch == "\n" or ch.isprintable() for ch in err)  # no raw escape reaches the terminal
    assert not (tmp_path / "r").exists()


def test_control_characters_in_a_yaml_id_and_in_extra_cells(tmp_path):
    path = write_fleet(tmp_path, '- {id: "A\\eB", diameter_mm: 900, speed_kmh: 300}\n')
    with pytest.raises(InputError, match=r"fleet\.yaml:\d+: wheelset .*: id holds the control character U\+001B"):
        load_fleet(path)
    bad = write_fleet(tmp_path, '- {id: A, diameter_mm: 900, speed_kmh: 300, note: "x\\x01"}\n', name="b.yaml")
    with pytest.raises(InputError, match=r"note holds the control character U\+0001"):
        load_fleet(bad)
    ok = write_fleet(tmp_path, '- {id: A, diameter_mm: 900, speed_kmh: 300, note: "line 1\\rline 2"}\n', name="c.yaml")
    assert load_fleet(ok).wheelsets["note"].iloc[0] == "line 1\rline 2"  # CR/LF/tab in free text are kept


def test_error_messages_escape_what_they_echo(capsys):
    from wheelmaint.cli.common import err

    err("wheelset 'A\x1b]0;pwned\x07B'")
    line = capsys.readouterr().err
    assert "\x1b" not in line and "\\x1b]0;pwned\\x07" in line


def test_a_file_a_fleet_names_is_not_echoed(tmp_path):
    (tmp_path / ".env").write_text("SECRET_TOKEN=hunter2,other=x\n")
    for key in ("wheelsets_csv", "measurements_csv"):
        path = write_fleet(
            tmp_path, "- {id: A, diameter_mm: 900, speed_kmh: 300}\n", extra=f"{key}: .env\n", name=f"{key}.yaml"
        )
        with pytest.raises(InputError) as info:
            fleet = load_fleet(path)
            if key == "measurements_csv":
                from wheelmaint.calibration.measurements import read_measurements

                read_measurements(fleet.measurements_csv)
        assert "hunter2" not in str(info.value) and "SECRET" not in str(info.value)


# --- 3. a report is published as one set ---------------------------------------------------------------------------

_KILLER = """
import os, signal, sys
sys.path.insert(0, {repo!r})
from wheelmaint.io import atomic
target, kill_at, fallback, version = sys.argv[1], int(sys.argv[2]), sys.argv[3] == "1", sys.argv[4]
step = 0
def tick():
    global step
    if step == kill_at:
        os.kill(os.getpid(), signal.SIGKILL)
    step += 1
if fallback:
    atomic.exchange_directories = lambda a, b: False
real_rename = os.rename
def rename(a, b):
    tick(); real_rename(a, b); tick()
atomic.os.rename = rename
real_exchange = atomic.exchange_directories
def exchange(a, b):
    tick(); done = real_exchange(a, b); tick(); return done
atomic.exchange_directories = exchange
with atomic.OutputDir(target) as out:
    for name in ("manifest.json", "plan.csv", "risk.csv", "sub/plan.html"):
        tick()
        text = '{{"wheelmaint_version": "%s"}}' % version if name == "manifest.json" else f"{{version}} {{name}}"
        out.write_text(name, text)
        tick()
print("published")
"""


def _report(folder: Path) -> dict[str, str]:
    return {str(p.relative_to(folder)): p.read_text() for p in sorted(folder.rglob("*")) if p.is_file()}


@pytest.mark.integration
@pytest.mark.parametrize("fallback", [False, True], ids=["rename-exchange", "rename-aside"])
def test_a_kill_between_any_two_writes_leaves_the_old_or_the_new_report(tmp_path, fallback):
    script = tmp_path / "killer.py"
    script.write_text(_KILLER.format(repo=str(REPO)))
    target = tmp_path / "report"

    def publish(kill_at, version):
        return subprocess.run(
            [sys.executable, str(script), str(target), str(kill_at), "1" if fallback else "0", version],
            capture_output=True,
            text=True,
            timeout=60,
        )

    assert publish(-1, "old").returncode == 0
    old = _report(target)
    steps = 0
    while True:
        done = publish(steps, "new")
        if done.returncode == 0:
            break
        assert done.returncode == -signal.SIGKILL
        # what a reader sees: the whole old report, or the whole new one; never a mix, never nothing
        # (a kill between the fallback's two renames leaves the old one aside, put back by the next run)
        seen = _report(target) if target.exists() else None
        if seen is None:
            assert fallback and (tmp_path / ".report.wheelmaint-previous").is_dir()
        else:
            assert seen == old or all(v.startswith("new") or "new" in v for v in seen.values()), seen
        recover = subprocess.run(
            [sys.executable, "-c", f"import sys; sys.path.insert(0, {str(REPO)!r})\n"
             "from wheelmaint.io.atomic import OutputDir\n"
             f"with OutputDir({str(target)!r}) as out: raise SystemExit(0)"],
            capture_output=True, text=True, timeout=60,
        )  # fmt: skip
        assert _report(target) == (old if seen is None else seen)  # a failed run changes nothing, repairs all
        assert sorted(p.name for p in tmp_path.iterdir()) == ["killer.py", "report"], recover.stderr
        old = _report(target)
        steps += 1
    assert steps >= 10  # every write and every rename was a kill point
    assert _report(target)["plan.csv"] == "new plan.csv"


def test_two_runs_into_one_out_the_second_is_refused(tmp_path, capsys):
    target = tmp_path / "report"
    with OutputDir(target) as first:
        first.write_text("manifest.json", '{"wheelmaint_version": "x"}')
        with pytest.raises(InputError, match="another wheelmaint run is writing this report"):
            OutputDir(target).__enter__()
        path = write_fleet(tmp_path, "- {id: A, diameter_mm: 900, speed_kmh: 300}\n")
        code, out, err = run(capsys, ["plan", str(path), "--out", str(target)])
        assert code == 2 and "another wheelmaint run" in err and err.count("\n") == 1
    assert _report(target) == {"manifest.json": '{"wheelmaint_version": "x"}'}
    assert sorted(p.name for p in tmp_path.iterdir()) == ["fleet.yaml", "report"]  # lock and staging gone


def test_a_folder_that_is_not_a_report_is_not_replaced(tmp_path):
    target = tmp_path / "documents"
    target.mkdir()
    (target / "thesis.txt").write_text("mine")
    with pytest.raises(InputError, match="not a wheelmaint report"):
        with OutputDir(target):
            pass
    assert (target / "thesis.txt").read_text() == "mine"
    with pytest.raises(InputError, match="current directory"):
        OutputDir(Path.cwd()).__enter__()


def test_a_failure_inside_the_block_publishes_nothing(tmp_path):
    target = tmp_path / "report"
    with OutputDir(target) as out:
        out.write_text("manifest.json", '{"wheelmaint_version": "1"}')
    with pytest.raises(OSError):
        with OutputDir(target) as out:
            out.write_text("manifest.json", '{"wheelmaint_version": "2"}')
            raise OSError("stdout is full")
    assert _report(target) == {"manifest.json": '{"wheelmaint_version": "1"}'}


SMALL_FLEET = """\
- {id: A-1, trainset: A, car: "1", diameter_mm: 900, speed_kmh: 300, km_since_reprofile: 1000}
- {id: A-2, trainset: A, car: "1", diameter_mm: 901, speed_kmh: 300, km_since_reprofile: 1000}
"""


@pytest.mark.integration
def test_json_into_a_full_stdout_exits_1_and_publishes_nothing(tmp_path):
    fleet = write_fleet(tmp_path, SMALL_FLEET)
    out = tmp_path / "report"
    exe = Path(sys.executable).with_name("wheelmaint")
    with open("/dev/full", "w") as full:
        done = subprocess.run(
            [str(exe), "plan", str(fleet), "--out", str(out), "--json"], stdout=full, stderr=subprocess.PIPE, text=True
        )
    assert done.returncode == 1, done.stderr
    assert "Traceback" not in done.stderr and done.stderr.count("\n") == 1, done.stderr
    assert "standard output" in done.stderr and "not published" in done.stderr
    assert not out.exists() and sorted(p.name for p in tmp_path.iterdir()) == ["fleet.yaml"]


@pytest.mark.slow
def test_an_interrupt_while_the_workbook_is_written_is_one_line(tmp_path, capsys, monkeypatch):
    import wheelmaint.report.workbook as workbook

    def interrupted(result):
        raise KeyboardInterrupt

    monkeypatch.setattr(workbook, "plan_workbook", interrupted)
    code, out, err = run(capsys, ["plan", str(write_fleet(tmp_path, SMALL_FLEET)), "--out", str(tmp_path / "r")])
    assert code == 130 and err.count("\n") == 1 and "Traceback" not in err
    assert not (tmp_path / "r").exists()


@pytest.mark.slow
def test_a_failure_in_the_workbook_worker_is_one_line_and_nothing_is_published(tmp_path, capsys, monkeypatch):
    import wheelmaint.report.workbook as workbook

    def broken(result):
        raise OSError("disk full")

    monkeypatch.setattr(workbook, "plan_workbook", broken)  # the forked worker inherits the patch
    code, out, err = run(capsys, ["plan", str(write_fleet(tmp_path, SMALL_FLEET)), "--out", str(tmp_path / "r")])
    assert code == 1 and err.count("\n") == 1 and "Traceback" not in err and "disk full" in err, err
    assert not (tmp_path / "r").exists()


# --- 5. atlas values are checked at load ---------------------------------------------------------------------------


@pytest.fixture(scope="module")
def tiny_atlas(crh3, tmp_path_factory):
    from wheelmaint.atlas.store import shipped_atlas, write_atlas

    table = shipped_atlas(crh3).table
    table = table[(table["speed_kmh"] == 300.0) & (table["wear_law"] == "paper")]
    return write_atlas(tmp_path_factory.mktemp("atlas") / "tiny.sqlite", crh3, table)


def _edited(tiny_atlas, tmp_path, sql, *values):
    import shutil

    from wheelmaint.atlas.database import _read_table, _table_digest

    path = tmp_path / "edited.sqlite"
    shutil.copy(tiny_atlas.path, path)
    with sqlite3.connect(path) as connection:
        if values == (None,):  # the schema says NOT NULL: an editor that wants a NULL drops the constraint
            connection.executescript(
                "CREATE TABLE loose AS SELECT * FROM growth; DROP TABLE growth; ALTER TABLE loose RENAME TO growth;"
            )
        connection.execute(sql, values)
        try:  # recompute the checksum as an editor would: the values themselves must be refused
            digest = _table_digest(_read_table(connection, path))
        except InputError:
            raw = pd.read_sql_query("SELECT * FROM growth", connection)
            digest = "recomputed-" + str(len(raw))
        connection.execute("UPDATE meta SET value = ? WHERE key = 'table_sha256'", (json.dumps(digest),))
    return path


@pytest.mark.parametrize(
    ("sql", "value", "message"),
    [
        ("UPDATE growth SET efolds_per_mm = ? WHERE rowid = 3", 1e308, r"row 3: efolds_per_mm = 1e\+308 .*1,000"),
        ("UPDATE growth SET efolds_per_mm = ? WHERE rowid = 2", "lots", r"row 2: efolds_per_mm = 'lots' is not a num"),
        ("UPDATE growth SET diameter_mm = ? WHERE rowid = 4", None, r"row 4: diameter_mm = .* is not given"),
        ('UPDATE growth SET "order" = ? WHERE rowid = 1', 20.5, r"row 1: order = 20\.5"),
        ("UPDATE growth SET wear_law = ? WHERE rowid = 5", "magic", r"row 5: wear_law = 'magic'"),
        ("UPDATE growth SET phase_rad_per_mm = ? WHERE rowid = 6", float("inf"), r"row 6: phase_rad_per_mm = inf"),
    ],
)
def test_atlas_values_are_checked_at_load(tiny_atlas, tmp_path, capsys, sql, value, message):
    from wheelmaint.atlas.store import load_atlas

    path = _edited(tiny_atlas, tmp_path, sql, value)
    with pytest.raises(InputError, match=message):
        load_atlas(path)
    code, out, err = run(capsys, ["atlas", "show", str(path)])
    assert code == 2 and err.count("\n") == 1 and "row" in err


def test_the_shipped_atlas_passes_its_value_checks(crh3):
    from wheelmaint.atlas.store import ATLAS_RANGES, shipped_atlas

    table = shipped_atlas(crh3).table
    # the bound is loose: the largest figure is 141 e-folds/mm (370 km/h, paper law, family 1 at -0.0025, a
    # wear run at 10.75 um per run since issue 26, round 7; 85 with the round-6 atlas's 43 um)
    assert table["efolds_per_mm"].abs().max() < 0.2 * ATLAS_RANGES["efolds_per_mm"][2]


def test_atlas_build_refuses_a_foreign_sqlite_file(crh3, tmp_path, capsys):
    from wheelmaint.atlas.store import build_atlas

    path = tmp_path / "depot.db"
    with sqlite3.connect(path) as connection:
        connection.execute("CREATE TABLE wheels (id TEXT)")
        connection.execute("INSERT INTO wheels VALUES ('A')")
    before = path.read_bytes()
    with pytest.raises(InputError, match="not a wheelmaint growth atlas"):
        build_atlas(crh3, path, [300.0], wear_laws=("paper",), families=(1,), workers=1, convergence=False)
    code, out, err = run(capsys, ["atlas", "build", "--out", str(path), "--from-kmh", "300", "--to-kmh", "300"])
    assert code == 2 and err.count("\n") == 1
    assert path.read_bytes() == before


# --- 6. distributed builds safe by default -------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("address", "message"),
    [
        ("http://127.0.0.1:8786", "unsupported transport http://"),
        ("127.0.0.1:8786", "unsupported transport"),
        ("tcp://[::1", "not an address like"),
        ("tcp://[fe80::1%eth0:8786", "not an address like"),
        ("tcp://127.0.0.1", "tcp://HOST:PORT"),
        ("tcp://127.0.0.1:99999", "not an address like"),
        ("tcp://127.0.0.1:8786/path", "tcp://HOST:PORT"),
        ("tcp://192.0.2.1:8786", "not this machine.*--trust-scheduler"),
        ("tls://127.0.0.1:8786", "needs --tls-ca-file, --tls-cert and --tls-key"),
    ],
)
def test_bad_and_untrusted_scheduler_addresses_exit_2(crh3, tmp_path, capsys, address, message):
    from wheelmaint.atlas.store import build_atlas

    out = tmp_path / "a.sqlite"
    with pytest.raises(InputError, match=message):
        build_atlas(crh3, out, [300.0], wear_laws=("paper",), families=(1,), scheduler=address, convergence=False)
    code, _, err = run(capsys, ["atlas", "build", "--out", str(out), "--scheduler", address])
    assert code == 2 and err.count("\n") == 1 and "Traceback" not in err
    assert not out.exists()


def test_a_trusted_remote_scheduler_is_accepted_past_the_address_check():
    from wheelmaint.atlas.store import check_scheduler_address

    assert check_scheduler_address("tcp://192.0.2.1:8786", trust_scheduler=True) == ("tcp", "192.0.2.1", 8786)
    assert check_scheduler_address("tcp://localhost:8786")[0] == "tcp"
    assert check_scheduler_address("tls://[::1]:8786") == ("tls", "::1", 8786)


class _Listener:
    """A TCP port on 127.0.0.1 that accepts and then stays silent, or answers like an HTTP server."""

    def __init__(self, reply: bytes | None):
        self.socket = socket.create_server(("127.0.0.1", 0))
        self.port = self.socket.getsockname()[1]
        self.reply = reply
        self.held: list[socket.socket] = []
        threading.Thread(target=self._serve, daemon=True).start()

    def _serve(self):
        while True:
            try:
                connection, _ = self.socket.accept()
            except OSError:
                return
            self.held.append(connection)
            if self.reply is not None:
                connection.sendall(self.reply)

    def close(self):
        for c in self.held:
            c.close()
        self.socket.close()


@pytest.mark.integration
@pytest.mark.parametrize("reply", [None, b"HTTP/1.1 400 Bad Request\r\n\r\n"], ids=["silent", "http"])
def test_a_port_that_is_not_dask_is_given_up_quickly_and_leaves_no_atlas(crh3, tmp_path, reply):
    pytest.importorskip("distributed")
    from wheelmaint.atlas.store import SCHEDULER_TIMEOUT_S, build_atlas

    listener = _Listener(reply)
    out = tmp_path / "a.sqlite"
    start = time.perf_counter()
    try:
        with pytest.raises(InputError, match="cannot connect to a Dask scheduler"):
            build_atlas(crh3, out, [300.0], scheduler=f"tcp://127.0.0.1:{listener.port}", convergence=False)
    finally:
        listener.close()
    assert time.perf_counter() - start < 3 * SCHEDULER_TIMEOUT_S + 5  # was more than 90 s
    assert not out.exists()


_WORKERS = """
import os, sys, time
sys.path.insert(0, {repo!r})
from wheelmaint.cli.app import _terminate_like_interrupt
from wheelmaint._parallel import unordered_map

def busy(x):
    os.write(1, f"worker {{os.getpid()}}\\n".encode())  # one write: print() of two workers can interleave
    end = time.time() + 120
    while time.time() < end:
        pass

if __name__ == "__main__":
    _terminate_like_interrupt()
    try:
        for _ in unordered_map(busy, list(range(4)), workers=2):
            pass
    except KeyboardInterrupt:
        from wheelmaint.cli.app import _finish
        _finish(130)
"""


def _start_workers(tmp_path):
    script = tmp_path / "workers.py"
    script.write_text(_WORKERS.format(repo=str(REPO)))
    process = subprocess.Popen([sys.executable, str(script)], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    lines = [process.stdout.readline() for _ in range(2)]
    if not all(line.startswith("worker ") for line in lines):  # the script failed: say how
        process.kill()
        _, err = process.communicate(timeout=30)
        raise AssertionError(f"the worker script printed {lines!r}; its stderr ends: {err[-3000:]}")
    return process, [int(line.split()[1]) for line in lines]


def _gone(pids, within_s):
    end = time.perf_counter() + within_s
    while time.perf_counter() < end:
        alive = []
        for pid in pids:
            try:
                os.kill(pid, 0)
                with open(f"/proc/{pid}/stat") as stat:
                    if stat.read().split()[2] != "Z":
                        alive.append(pid)
            except (ProcessLookupError, FileNotFoundError):
                pass
        if not alive:
            return True
        time.sleep(0.05)
    return False


@pytest.mark.integration
def test_workers_die_with_their_parent_even_on_sigkill(tmp_path):
    process, pids = _start_workers(tmp_path)
    process.kill()
    process.wait()
    assert _gone(pids, 3.0), "workers outlived their parent"


@pytest.mark.integration
def test_sigterm_stops_a_pool_within_2_s(tmp_path):
    process, pids = _start_workers(tmp_path)
    start = time.perf_counter()
    process.send_signal(signal.SIGTERM)
    process.wait(timeout=30)
    assert time.perf_counter() - start < 2.0
    assert process.returncode == 130
    assert _gone(pids, 1.0)


@pytest.mark.slow
def test_an_interrupted_convergence_phase_resumes_and_a_rerun_keeps_the_record(crh3, tmp_path, monkeypatch):
    from wheelmaint.atlas import build as atlas_module
    from wheelmaint.wear.growth import GrowthSettings

    fast = GrowthSettings(min_revolutions=60, max_revolutions=240, radial_wear_um=10.0)
    options = dict(
        wear_laws=("paper",), families=(1,), detunings=(-0.02, 0.05), settings=fast, workers=1, convergence=True
    )
    out = tmp_path / "a.sqlite"
    real = atlas_module._record_convergence

    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(atlas_module, "_record_convergence", interrupted)
    with pytest.raises(KeyboardInterrupt):
        atlas_module.build_atlas(crh3, out, [300.0], **options)
    with pytest.raises(InputError, match="unfinished .*not its convergence record"):  # was "damaged or edited"
        atlas_module.load_atlas(out)
    monkeypatch.setattr(atlas_module, "_record_convergence", real)
    done = atlas_module.build_atlas(crh3, out, [300.0], **options)
    assert done.complete and len(done.meta["convergence"]) == 2
    record = done.meta["convergence"]

    def must_not_run(*args, **kwargs):
        raise AssertionError("a rerun with nothing to measure re-measured the convergence record")

    monkeypatch.setattr(atlas_module, "_record_convergence", must_not_run)
    again = atlas_module.build_atlas(crh3, out, [300.0], **options)
    assert again.complete and again.meta["convergence"] == record
    atlas_module.load_atlas(out)


# --- 7. a regex id_pattern cannot hang -----------------------------------------------------------------------------


def test_a_catastrophic_id_pattern_answers_at_once(tmp_path):
    ident = "a" * 40 + "!"
    path = write_fleet(
        tmp_path,
        f"- {{id: '{ident}', diameter_mm: 900, speed_kmh: 300}}\n",
        extra="structure: {id_pattern: '(?P<trainset>(a+)+)b'}\n",
    )
    start = time.perf_counter()
    with pytest.raises(InputError, match="does not match structure.id_pattern"):
        load_fleet(path)
    assert time.perf_counter() - start < 5.0  # Python's re takes hours on this


def test_an_id_pattern_re2_cannot_run_is_refused(tmp_path, capsys):
    path = write_fleet(
        tmp_path,
        "- {id: aa, diameter_mm: 900, speed_kmh: 300}\n",
        extra="structure: {id_pattern: '(?P<trainset>a)\\1'}\n",
    )
    code, out, err = run(capsys, ["plan", str(path), "--out", str(tmp_path / "r")])
    assert code == 2 and "backreferences" in err and err.count("\n") == 1


# --- whole commands: two plans into one --out, a real atlas build stopped by SIGTERM or SIGKILL ---------------------


def _exe() -> str:
    return str(Path(sys.executable).with_name("wheelmaint"))


@pytest.mark.slow
@pytest.mark.integration
def test_two_concurrent_plans_into_one_out_the_second_is_refused(tmp_path):
    fleet = write_fleet(tmp_path, SMALL_FLEET)
    out = tmp_path / "report"
    first = subprocess.Popen([_exe(), "plan", str(fleet), "--out", str(out)], stderr=subprocess.PIPE, text=True)
    lock = tmp_path / ".report.wheelmaint-lock"
    end = time.perf_counter() + 120
    while not lock.exists() and first.poll() is None and time.perf_counter() < end:
        time.sleep(0.05)
    second = subprocess.run([_exe(), "plan", str(fleet), "--out", str(out)], capture_output=True, text=True)
    _, first_err = first.communicate(timeout=600)
    assert first.returncode == 0, first_err
    assert second.returncode == 2 and "another wheelmaint run" in second.stderr, second.stderr
    manifest = json.loads((out / "manifest.json").read_text())
    assert manifest["wheelsets"] == 2 and {"plan.csv", "plan.xlsx", "plan.html"} <= set(os.listdir(out))
    assert sorted(p.name for p in tmp_path.iterdir()) == ["fleet.yaml", "report"]


@pytest.mark.slow
@pytest.mark.integration
@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGKILL])
def test_a_real_atlas_build_stops_at_once_and_its_workers_with_it(tmp_path, sig):
    out = tmp_path / "a.sqlite"
    build = subprocess.Popen(
        [_exe(), "atlas", "build", "--out", str(out), "--from-kmh", "300", "--to-kmh", "300", "--wear-law", "paper",
         "--workers", "2"],
        stderr=subprocess.PIPE, text=True,
    )  # fmt: skip

    def children():
        found = []
        for entry in Path("/proc").iterdir():
            if entry.name.isdigit():
                try:
                    if int((entry / "stat").read_text().rsplit(")", 1)[1].split()[1]) == build.pid:
                        found.append(int(entry.name))
                except (OSError, IndexError, ValueError):
                    pass
        return found

    end = time.perf_counter() + 300
    while len(children()) < 2 and time.perf_counter() < end:
        time.sleep(0.2)
    workers = children()
    assert len(workers) >= 2, "the build never started its workers"
    start = time.perf_counter()
    build.send_signal(sig)
    _, err = build.communicate(timeout=60)
    if sig == signal.SIGTERM:
        assert time.perf_counter() - start < 2.0
        assert build.returncode == 130 and "finished points are kept" in err and "Traceback" not in err
    assert _gone(workers, 3.0), "workers outlived the build"
    from wheelmaint.atlas.store import load_atlas

    with pytest.raises(InputError, match="unfinished"):
        load_atlas(out)
    assert not load_atlas(out, allow_incomplete=True).complete

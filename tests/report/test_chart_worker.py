"""The life chart's worker (report/chart_worker.py): started before the plan, it draws the same PNG as
this process would, hands back the worker's error, ignores Ctrl-C, and never outlives the command
(cancelled, killed when its block ends by an exception, ended by itself when its parent dies)."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from wheelmaint.report.chart_worker import ChartWorker, draw_life_chart

ROOT = Path(__file__).resolve().parents[2]

pytestmark = pytest.mark.skipif((os.cpu_count() or 1) < 2, reason="the worker is started only with a second core")


def _inputs(n: int = 200) -> tuple:
    rng = np.random.default_rng(7)
    windows = pd.DataFrame(
        {
            "speed_kmh": [300.0, 300.0, 250.0],
            "family": [1, 2, 1],
            "order": [20, 39, 24],
            "centre_diameter_mm": [905.0, 882.4, 870.0],
            "window_from_mm": [905.1, 882.5, np.nan],
            "window_to_mm": [906.9, 882.9, np.nan],
            "risk": ["high", "medium", "low"],
        }
    )
    points = pd.DataFrame(
        {
            "wheelset_id": [f"W{i:04d}" for i in range(n)],
            "trainset": [f"T{i // 8:03d}" for i in range(n)],
            "speed_kmh": rng.choice([300.0, 250.0], n),
            "diameter_mm": np.round(rng.uniform(832.0, 919.0, n), 1),
            "action": rng.choice(["keep", "unscheduled turning", "replace"], n),
            "flagged": rng.random(n) < 0.1,
        }
    )
    return windows, points, 920.0, 830.0


def _gone(pid: int, within_s: float) -> bool:
    """Whether process ``pid`` has ended (or is a zombie nobody reaped) within ``within_s``."""
    deadline = time.monotonic() + within_s
    while time.monotonic() < deadline:
        try:
            state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
        except (FileNotFoundError, ProcessLookupError):
            return True
        if state in ("Z", "X"):
            return True
        time.sleep(0.05)
    return False


def test_the_worker_draws_the_bytes_this_process_draws(tmp_path):
    inputs = _inputs()
    here = draw_life_chart(inputs, tmp_path / "here.png")
    with ChartWorker.start() as worker:
        worker.draw(inputs, tmp_path / "there.png")
        there = worker.result()
    assert there == here  # its warm-up figure leaves nothing behind in the chart
    assert (tmp_path / "there.png").read_bytes() == here
    assert not worker._process.is_alive() and worker._process.exitcode == 0


def test_an_error_in_the_worker_is_raised_here(tmp_path):
    windows, points, new_mm, limit_mm = _inputs()
    broken = (windows.drop(columns="speed_kmh"), points, new_mm, limit_mm)
    with pytest.raises(KeyError) as here:
        draw_life_chart(broken, tmp_path / "here.png")
    with ChartWorker.start() as worker:
        worker.draw(broken, tmp_path / "there.png")
        with pytest.raises(KeyError) as there:
            worker.result()
    assert str(there.value) == str(here.value)
    assert not worker._process.is_alive()


def test_a_worker_told_there_is_no_chart_ends():
    worker = ChartWorker.start()
    assert worker is not None
    with worker:
        pass  # leaving the block without a chart sent: cancelled, ended without waiting for its warm-up
    assert not worker._process.is_alive() and worker._process.exitcode is not None
    assert worker._connection.closed


def test_a_worker_that_died_before_the_plan_means_the_chart_is_drawn_here(tmp_path):
    inputs = _inputs()
    here = draw_life_chart(inputs, tmp_path / "here.png")
    with ChartWorker.start() as worker:
        worker._process.kill()  # as the out-of-memory killer would
        worker._process.join()
        worker.draw(inputs, tmp_path / "there.png")
        assert worker.result() == here
    assert (tmp_path / "there.png").read_bytes() == here


def test_an_exception_in_its_block_kills_the_worker():
    with pytest.raises(KeyboardInterrupt), ChartWorker.start() as worker:
        pid = worker._process.pid
        raise KeyboardInterrupt
    assert not worker._process.is_alive() and _gone(pid, 1.0)


def test_ctrl_c_is_left_to_the_main_process(tmp_path):
    with ChartWorker.start() as worker:
        time.sleep(0.2)  # the worker has set its handlers
        os.kill(worker._process.pid, signal.SIGINT)
        worker.draw(_inputs(20), tmp_path / "chart.png")
        assert worker.result()[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.mark.integration
def test_the_worker_ends_when_the_process_that_started_it_dies():
    script = textwrap.dedent(
        """
        import os
        from wheelmaint.report.chart_worker import ChartWorker
        worker = ChartWorker.start()
        print(worker._process.pid, flush=True)
        os._exit(0)  # no clean-up at all, as if killed
        """
    )
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, cwd=ROOT, timeout=60)
    assert done.returncode == 0, done.stderr
    assert _gone(int(done.stdout.split()[0]), 10.0), "the worker outlived the process that started it"


def test_the_plan_command_stops_the_worker_when_planning_is_interrupted(capsys, tmp_path, monkeypatch):
    import multiprocessing

    from wheelmaint.cli.app import main
    from wheelmaint.planning import planner

    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(planner, "plan_fleet", interrupted)
    out = tmp_path / "report"
    with pytest.raises(SystemExit) as info:
        main(["plan", str(ROOT / "configs" / "fleet-example.yaml"), "--out", str(out)])
    assert info.value.code == 130, capsys.readouterr().err
    assert multiprocessing.active_children() == []  # the chart's worker was killed and reaped
    assert not out.exists() or not any(out.iterdir())  # no report, no half-written chart


def test_no_process_to_be_had_means_the_chart_is_drawn_in_line(monkeypatch):
    import multiprocessing.context

    def refused(self):
        raise BlockingIOError(11, "Resource temporarily unavailable")

    monkeypatch.setattr(multiprocessing.context.ForkProcess, "start", refused)
    assert ChartWorker.start() is None


def test_no_worker_is_started_when_the_outputs_hold_no_chart(capsys, tmp_path, monkeypatch):
    from wheelmaint.cli.app import main
    from wheelmaint.report import chart_worker

    started = []
    monkeypatch.setattr(chart_worker.ChartWorker, "start", classmethod(lambda cls: started.append(1)))
    out = tmp_path / "report"
    with pytest.raises(SystemExit) as info:
        main(["plan", str(ROOT / "configs" / "fleet-example.yaml"), "--out", str(out), "--outputs", "csv,xlsx"])
    assert info.value.code == 0, capsys.readouterr().err
    assert started == [] and not (out / "life_chart.png").exists() and (out / "plan.csv").exists()

# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""hopperfoam.batch: the one runner of sweep, calibrate and stability keeps to
its core budget (issue 30) and stops its case processes with it (issue 28)."""

import io
import subprocess
import sys
import time

from hopperfoam import batch
from hopperfoam.scene import Scene


def fake_start(started):
    """pipeline.start's stand-in: a process that writes results.json after 0.6 s."""
    def start(job, log, env=None):
        started.append((time.monotonic(), job.out.name))
        job.out.mkdir(parents=True, exist_ok=True)
        code = (f"import time, pathlib; time.sleep(0.6); "
                f"pathlib.Path({str(job.out / 'results.json')!r}).write_text('{{}}')")
        return subprocess.Popen([sys.executable, "-c", code])
    return start


def test_cases_of_two_cores_each_keep_to_a_budget_of_four(tmp_path, monkeypatch):
    started: list = []
    monkeypatch.setattr(batch, "start", fake_start(started))
    scene = Scene().with_overrides(run={"n_procs": 2})
    cases = [batch.case_of(tmp_path, f"c{i}", scene) for i in range(3)]
    out = io.StringIO()
    batch.run_cases(cases, jobs=3, report_s=1e9, out=out, cores=4)
    assert [c.status for c in cases] == ["done"] * 3
    t = sorted(s for s, _ in started)
    assert t[1] - t[0] < 0.5 < t[2] - t[0]  # two at once, the third after one ended
    assert "2 case(s) on 4 of 4 cores: the next waits" in out.getvalue()


def test_a_case_larger_than_the_budget_runs_alone(tmp_path, monkeypatch):
    started: list = []
    monkeypatch.setattr(batch, "start", fake_start(started))
    scene = Scene().with_overrides(run={"n_procs": 8})
    cases = [batch.case_of(tmp_path, f"c{i}", scene) for i in range(2)]
    batch.run_cases(cases, jobs=2, report_s=1e9, out=io.StringIO(), cores=2)
    assert [c.status for c in cases] == ["done"] * 2
    t = sorted(s for s, _ in started)
    assert t[1] - t[0] > 0.5


def test_the_sweep_status_gives_an_eta_for_the_whole_sweep(tmp_path):
    # issue 41 item 3: an ETA for the whole sweep in the status line
    from hopperfoam.batch import Case, whole_eta

    def case(name, status="running", results=None):
        return Case(90.0, tmp_path / name, tmp_path / f"{name}.log", status=status,
                    results=results or {})

    done = case("a", "done", {"wall_time_s": 600.0})
    run1, run2 = case("b"), case("c")
    waiting = [case("d", "queued"), case("e", "queued")]
    lines = {"b": "t = 1.0 / 4 s ( 25.0 %)  dt = 1e-4 s  W = 1 g/s  wall   200 s  ETA <= 10m00s",
             "c": "meshing / starting"}
    text = whole_eta([done, run1, run2, *waiting], [run1, run2], waiting, lines, 2, 300.0)
    # running: 600 s left; waiting: 2 x mean(600, 200 + 600) = 1400 s; over 2 jobs
    assert text == ("1/5 cases done, 2 running, 2 waiting; elapsed 5m00s; "
                    "the whole sweep ETA <= 16m40s")
    assert whole_eta([run2], [run2], [], {"c": "meshing / starting"}, 2, 1.0).endswith(
        "ETA once a case reports")

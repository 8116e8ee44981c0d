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

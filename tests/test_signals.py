# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""A stop signal through real processes (issue 28, item 1): SIGTERM and SIGINT to
`hopperfoam run` and to a sweep driver leave no solver or case process alive,
keep the case's lock until they are gone, record the run as interrupted, say how
to resume and exit 143/130 without a traceback; `--resume` then finishes with the
W of an uninterrupted run."""

import json
import math
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from conftest import needs_openfoam, steady_exit

from hopperfoam import case, folder, lock, results

pytestmark = [needs_openfoam, pytest.mark.solver]

HOPPERFOAM = str(Path(sys.executable).with_name("hopperfoam"))


def processes_in(folder: Path) -> list[str]:
    """Live processes whose working directory is in ``folder``, or whose command
    line names it (a case process runs in the driver's folder)."""
    folder = str(folder.resolve())
    found = []
    for d in Path("/proc").iterdir():
        if not d.name.isdigit() or int(d.name) == os.getpid():
            continue
        try:
            cwd = os.readlink(d / "cwd")
            cmd = (d / "cmdline").read_bytes().replace(b"\0", b" ").decode(errors="replace")
            state = (d / "stat").read_text().split(")")[-1].split()[0]
        except OSError:
            continue
        if state != "Z" and (cwd.startswith(folder) or folder in cmd):
            found.append(f"{d.name} {cmd.strip()}")
    return found


def lock_is_held(path: Path) -> bool:
    try:
        with lock.owned(path, "test"):
            return False
    except lock.CaseBusy:
        return True


def wait_for(condition, proc, timeout_s=240, what="the run to get going"):
    deadline = time.monotonic() + timeout_s
    while not condition():
        assert proc.poll() is None, f"it ended before {what}: {proc.communicate()}"
        assert time.monotonic() < deadline, f"timed out waiting for {what}"
        time.sleep(0.2)


def stopped_cleanly(proc, sig, folder: Path) -> str:
    """Send ``sig``, wait; the exit code is 128 + sig, no traceback, nothing of
    ``folder`` left running.  The stderr."""
    proc.send_signal(sig)
    _, err = proc.communicate(timeout=180)
    assert proc.returncode == 128 + sig, err
    assert "Traceback" not in err, err
    assert processes_in(folder) == []
    return err


@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGINT])
def test_a_stopped_run_ends_its_solver_and_resumes_to_the_same_W(tmp_path, smoke_run, sig):
    path0, _, uninterrupted = smoke_run
    scene = json.loads((path0 / "scene.json").read_text())
    path = tmp_path / "stopped"
    case.write(folder.read_scene(path0), path)
    assert json.loads((path / "scene.json").read_text()) == scene
    proc = subprocess.Popen([HOPPERFOAM, "run", str(path)], stdout=subprocess.DEVNULL,
                            stderr=subprocess.PIPE, text=True)
    wait_for(lambda: (path / "0.1" / "U.particles").exists(), proc)
    assert lock_is_held(path)
    err = stopped_cleanly(proc, sig, path)
    assert f"`hopperfoam run --resume {path}` continues" in err
    assert not lock_is_held(path)
    record = json.loads((path / "run.json").read_text())
    assert record["status"] == "interrupted"
    assert record["reason"].startswith(f"stopped by {signal.Signals(sig).name} at t = ")

    done = subprocess.run([HOPPERFOAM, "run", "--resume", str(path)], capture_output=True,
                          text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    res = results.analyze(path)
    err_W = math.hypot(res["W_err_g_s"], uninterrupted["W_err_g_s"])
    assert abs(res["W_g_s"] - uninterrupted["W_g_s"]) <= max(2 * err_W, 1e-3 * res["W_g_s"])


@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGINT])
def test_a_stopped_sweep_ends_its_cases_and_their_solvers(tmp_path, sig):
    work = tmp_path / "sweep"
    # 0.6 s: under load the flat case ran its 0.3 s out before the 60 deg case wrote
    # 0.1 s, and was no longer running when the signal came
    args = ["sweep", "--alpha", "90", "60", "--level", "smoke", "-j", "2", "--work", str(work),
            "--csv", str(tmp_path / "W_alpha.csv"), "--set", "run.end_time_s=0.6",
            "--set", "run.stop_when_steady=false", "--set", "run.steady_min_window_s=0.1",
            "--set", "run.write_interval_s=0.1"]
    proc = subprocess.Popen([HOPPERFOAM, *args], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    cases = [work / "alpha90_smoke", work / "alpha60_smoke"]
    wait_for(lambda: all((c / "0.1" / "U.particles").exists() for c in cases), proc)
    err = stopped_cleanly(proc, sig, work)
    assert "`hopperfoam sweep --resume --alpha 90 60" in err
    for c in cases:
        assert not lock_is_held(c)
        assert json.loads((c / "run.json").read_text())["status"] == "interrupted"
    done = subprocess.run([HOPPERFOAM, "sweep", "--resume", *args[1:]], capture_output=True,
                          text=True, timeout=900)
    assert done.returncode == steady_exit(work), done.stdout[-2000:] + done.stderr
    for c in cases:
        assert json.loads((c / "run.json").read_text())["status"] == "endTime"
        assert json.loads((c / "run.json").read_text())["resumed_from_s"]

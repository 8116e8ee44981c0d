# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""One process owns a case folder: the second is refused, a killed holder frees it."""

import os
import signal
import subprocess
import sys
import time

import pytest

from hopperfoam.lock import CaseBusy, lock_path, owned

HOLD = """
import sys, time
from hopperfoam.lock import owned
with owned(sys.argv[1], "run"):
    print("held", flush=True)
    time.sleep(60)
"""


def _holder(case):
    proc = subprocess.Popen([sys.executable, "-c", HOLD, str(case)], stdout=subprocess.PIPE,
                            text=True)
    assert proc.stdout.readline().strip() == "held"
    return proc


def test_a_second_owner_is_refused_with_the_holders_pid(tmp_path):
    case = tmp_path / "c"
    proc = _holder(case)
    try:
        with pytest.raises(CaseBusy, match=rf"in use by another hopperfoam process \(PID {proc.pid}, "
                                           r"hopperfoam run"):
            with owned(case, "run"):
                pass
    finally:
        proc.kill()
        proc.wait()


def test_a_killed_owner_leaves_nothing_stuck(tmp_path):
    case = tmp_path / "c"
    proc = _holder(case)
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    assert lock_path(case).exists()  # the file stays, the lock is gone
    with owned(case, "run --resume"):
        assert f"PID {os.getpid()}" in lock_path(case).read_text()


def test_the_cli_refuses_a_case_another_run_holds(tmp_path, capsys):
    from hopperfoam.cli import main

    case = tmp_path / "c"
    case.mkdir()
    proc = _holder(case)
    try:
        t0 = time.monotonic()
        assert main(["run", str(case)]) == 2
        assert time.monotonic() - t0 < 5  # refused at once, not after waiting
        assert f"PID {proc.pid}" in capsys.readouterr().err
    finally:
        proc.kill()
        proc.wait()

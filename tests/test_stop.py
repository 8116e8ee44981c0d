# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""hopperfoam.stop: the stop signal's exception, the resume line, and the two ways
a child never outlives what started it (stop.end, PR_SET_PDEATHSIG)."""

import os
import signal
import subprocess
import sys
import textwrap
import time

import pytest

from hopperfoam import stop


def alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    with open(f"/proc/{pid}/stat") as fh:  # a zombie is gone for our purpose
        return fh.read().split(")")[-1].split()[0] != "Z"


def test_exit_codes_are_128_plus_the_signal():
    assert stop.Stopped(signal.SIGTERM).exit_code == 143
    assert stop.Stopped(signal.SIGINT).exit_code == 130
    assert str(stop.Stopped(signal.SIGHUP)) == "stopped by SIGHUP"
    assert not issubclass(stop.Stopped, Exception)  # `except Exception` does not swallow it


def test_the_resume_line_is_the_command_with_resume_once():
    assert stop.hint_resume(["run", "runs/a b"]) == "hopperfoam run --resume 'runs/a b'"
    assert stop.hint_resume(["sweep", "--resume", "--alpha", "90"]) == \
        "hopperfoam sweep --resume --alpha 90"


def test_a_signal_raises_stopped_once_and_the_second_is_held_off():
    old = {s: signal.getsignal(s) for s in stop.SIGNALS}
    try:
        stop.install()
        with pytest.raises(stop.Stopped) as got:
            os.kill(os.getpid(), signal.SIGTERM)
            time.sleep(1)
        assert got.value.signum == signal.SIGTERM
        os.kill(os.getpid(), signal.SIGINT)  # during the clean-up: no second exception
        time.sleep(0.1)
    finally:
        for s, h in old.items():
            signal.signal(s, h)


def test_end_kills_a_child_that_ignores_sigterm():
    child = subprocess.Popen([sys.executable, "-c", textwrap.dedent("""
        import signal, sys, time
        signal.signal(signal.SIGTERM, signal.SIG_IGN)
        print("ready", flush=True)
        time.sleep(60)""")], stdout=subprocess.PIPE, text=True)
    assert child.stdout.readline().strip() == "ready"
    t0 = time.monotonic()
    assert stop.end(child, grace_s=0.5) == [-signal.SIGKILL]
    assert time.monotonic() - t0 < 10


def test_a_child_dies_with_its_killed_parent():
    parent = subprocess.Popen([sys.executable, "-c", textwrap.dedent("""
        import subprocess, sys, time
        from hopperfoam import stop
        p = subprocess.Popen(["sleep", "300"], preexec_fn=stop.preexec)
        print(p.pid, flush=True)
        time.sleep(300)""")], stdout=subprocess.PIPE, text=True)
    pid = int(parent.stdout.readline())
    assert alive(pid)
    parent.kill()  # SIGKILL: no clean-up of its own
    parent.wait()
    deadline = time.monotonic() + 10
    while alive(pid) and time.monotonic() < deadline:
        time.sleep(0.05)
    assert not alive(pid), "the child outlived its SIGKILLed parent"

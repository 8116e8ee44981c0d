# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""A stop signal ends a hopperfoam command cleanly, with everything it started.

SIGTERM (``kill``, a batch system cancelling a job or at its time limit), SIGINT
(Ctrl-C) and SIGHUP (a closed terminal) raise :class:`Stopped` in the command's
main thread (:func:`install`).  Whoever started a process stops it and waits for
it on the way out (:func:`end`): the run its solver, a sweep its case processes.
So a case's lock (hopperfoam.lock) is released only when nothing runs in the
folder any more.  A run records itself as ``interrupted`` in run.json; the
command says in one line how to continue and exits 128 + the signal's number
(130 for SIGINT, 143 for SIGTERM), without a traceback.

A child started with :func:`preexec` also gets SIGTERM from the kernel when its
parent dies without cleaning up (SIGKILL, a crash): prctl(PR_SET_PDEATHSIG), so
not even a killed driver leaves a solver writing into a folder no one holds.
"""

from __future__ import annotations

import ctypes
import shlex
import signal
import subprocess

SIGNALS = (signal.SIGTERM, signal.SIGINT, signal.SIGHUP)
GRACE_S = 30.0
"""How long a stopped child gets to end after SIGTERM before SIGKILL."""
_PR_SET_PDEATHSIG = 1

_stopping = False


class Stopped(BaseException):
    """A stop signal reached this process (a BaseException, like KeyboardInterrupt:
    no ``except Exception`` on the way out swallows it)."""

    def __init__(self, signum: int):
        self.signum = int(signum)
        super().__init__(f"stopped by {self.name}")

    @property
    def name(self) -> str:
        return signal.Signals(self.signum).name

    @property
    def exit_code(self) -> int:
        return 128 + self.signum


def _raise(signum, _frame) -> None:
    global _stopping
    if _stopping:  # the first signal's clean-up is under way: let it finish
        return
    _stopping = True
    raise Stopped(signum)


def install() -> None:
    """Raise :class:`Stopped` on the next stop signal (call in the main thread)."""
    global _stopping
    _stopping = False
    for s in SIGNALS:
        signal.signal(s, _raise)


def preexec() -> None:
    """``Popen(preexec_fn=...)``: in the child, SIGTERM from the kernel when its
    parent dies (exec gives the child the default action of every caught signal)."""
    libc = ctypes.CDLL(None, use_errno=True)
    libc.prctl(_PR_SET_PDEATHSIG, int(signal.SIGTERM), 0, 0, 0)


def end(*procs: subprocess.Popen, grace_s: float = GRACE_S) -> list[int]:
    """Stop children and wait for them: SIGTERM to all at once, SIGKILL to one
    that has not ended ``grace_s`` later.  Their exit codes."""
    for proc in procs:
        if proc.poll() is None:
            proc.terminate()
    for proc in procs:
        try:
            proc.wait(grace_s)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()
    return [proc.returncode for proc in procs]


def hint_resume(argv: list[str]) -> str:
    """The command line that continues a stopped command: the same with
    ``--resume`` (once)."""
    args = [a for a in argv if a != "--resume"]
    return shlex.join(["hopperfoam", *args[:1], "--resume", *args[1:]])

# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""One process owns a case folder at a time: an advisory lock beside the folder.

`hopperfoam case`, `all`, `run`, `analyze` and `clean` take it (the CLI, once per
command); a second command on the same folder is refused with the holder's PID.
The lock is flock(2) on ``<parent>/.<name>.lock``: the kernel drops it when its
process ends however it ends, so a killed run leaves nothing stuck.  The file
stays (deleting a lock file races with a process about to take it) and holds the
holder's PID and command for the refusal message.
"""

from __future__ import annotations

import contextlib
import fcntl
import os
import time
from pathlib import Path


class CaseBusy(RuntimeError):
    """Another process holds the case folder."""


def lock_path(case: Path) -> Path:
    case = Path(case).resolve()
    return case.parent / f".{case.name}.lock"


@contextlib.contextmanager
def owned(case: Path, command: str):
    """Hold ``case`` for the duration of the block; CaseBusy if another process does."""
    path = lock_path(case)
    if path.is_dir():  # the kernel's "Is a directory" would not say which, or what to do
        raise CaseBusy(f"the lock of {Path(case)}, {path}, is a directory, not a lock file: "
                       "remove it (rmdir) if nothing of yours is in it, then try again")
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
    except OSError as err:  # a read-only or full disk: name the case, not the lock
        raise OSError(err.errno, err.strerror, str(Path(case))) from None
    try:
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            holder = os.pread(fd, 4096, 0).decode(errors="replace").strip()
            raise CaseBusy(
                f"{Path(case)} is in use by another hopperfoam process "
                f"({holder or 'PID unknown'}): wait for it to end, or stop it first "
                "(kill PID; a killed run can be continued with --resume)") from None
        os.ftruncate(fd, 0)
        os.pwrite(fd, f"PID {os.getpid()}, hopperfoam {command}, since "
                      f"{time.strftime('%Y-%m-%d %H:%M:%S')}".encode(), 0)
        yield
    finally:
        os.close(fd)  # releases the lock

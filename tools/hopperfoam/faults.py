# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""What made a solver run fail, from the end of its log: which failures a smaller
time step can cure and which it cannot.

    numerical   divergence, a floating-point exception, a solver that will not
                converge: retried from the latest complete time with lower
                Courant limits (run.crash_retries)
    corrupt     a field file that cannot be read (a truncated or damaged time
                directory): that time is set aside and the run restarts from the
                complete time before it, with the scene's own limits
    killed      the solver was killed from outside (SIGKILL, SIGTERM, SIGINT, SIGHUP:
                the out-of-memory killer, a user, a scheduler): stop, with how to
                continue (`run --resume`)
    no_space    the disk is full: stop, naming the folder
    launch      MPI or the operating system refused to start the processes (too
                few slots for --np, a missing library): stop with MPI's own lines
    missing     an executable is not there: stop

Only ``numerical`` and ``corrupt`` are retried.
"""

from __future__ import annotations

import os
import re
import shutil
from dataclasses import dataclass
from pathlib import Path

KINDS = ("numerical", "corrupt", "killed", "no_space", "launch", "missing")
_KILLED = re.compile(r"killed by (SIGKILL|SIGTERM|SIGINT|SIGHUP)\b")
"""A signal no numerical failure of the solver raises (those are SIGFPE, SIGSEGV, SIGABRT)."""

_NO_SPACE = re.compile(r"No space left on device|ENOSPC|Disk quota exceeded", re.I)
_LAUNCH = re.compile(
    r"There are not enough slots available|not enough slots|mpirun was unable to launch|"
    r"ORTE was unable|MPI_ABORT was invoked|mpirun noticed that process|"
    r"error while loading shared libraries|PMIx|prterun was unable|"
    r"It looks like MPI_INIT failed", re.I)
_MISSING = re.compile(r"command not found|No such file or directory.*exec|execvp", re.I)
_IO_ERROR = re.compile(r"FOAM FATAL IO ERROR", re.I)
_FILE = re.compile(r"^\s*file:\s*(\S+?)(?:\s+at line \d+|\s+from line \d+)?\.?\s*$", re.M)


@dataclass(frozen=True)
class Fault:
    kind: str
    reason: str
    file: Path | None = None
    """The unreadable file (kind corrupt)."""

    @property
    def retry(self) -> bool:
        return self.kind in ("numerical", "corrupt")


def classify(log_text: str, reason: str, case: Path) -> Fault:
    """The fault behind a failed attempt: ``log_text`` is its log, ``reason`` what
    the run loop saw (a signal, an exit code, a divergence), ``case`` the folder.
    A full disk often leaves no word in the log (the solver dies writing, by
    SIGSEGV), so the free space beside the case is looked at too."""
    tail = log_text[-20000:]
    if _NO_SPACE.search(tail) or disk_full(Path(case)):
        return Fault("no_space", f"{reason}: no space left on the device of {case}: free some, "
                                 "then continue with `hopperfoam run --resume`")
    killed = _KILLED.search(reason)
    if killed:
        return Fault("killed", f"{reason}, from outside (the out-of-memory killer, a user or a "
                               f"scheduler; not a numerical failure): `hopperfoam run --resume "
                               f"{case}` continues from its latest complete time")
    if _LAUNCH.search(tail):
        lines = [ln.strip() for ln in tail.splitlines() if _LAUNCH.search(ln)]
        hint = (f"; ask for at most {os.cpu_count()} processes (run.n_procs, --np)"
                if "slots" in tail else "")
        return Fault("launch", f"{reason}: the processes could not be started: "
                               f"{' / '.join(lines[:3])}{hint}")
    if _MISSING.search(tail):
        return Fault("missing", f"{reason}: an executable is missing ({_first(tail, _MISSING)}); "
                                "run tools/bootstrap")
    if _IO_ERROR.search(tail):
        bad = _unreadable_time_file(tail, Path(case))
        if bad is not None:
            return Fault("corrupt", f"{reason}: {bad.relative_to(Path(case).resolve())} cannot be "
                                    "read (truncated or damaged)", bad)
    return Fault("numerical", reason)


def disk_full(case: Path) -> bool:
    """Less free space on the case's disk than two of its latest time directories."""
    try:
        free = shutil.disk_usage(case).free
        times = sorted((d for d in case.iterdir() if d.is_dir() and _is_time(d.name)),
                       key=lambda d: float(d.name))
    except OSError:
        return False
    latest = times[-1] if times else None
    need = sum(f.stat().st_size for f in latest.rglob("*") if f.is_file()) if latest else 0
    return free < max(2 * need, 1 << 20)


def _first(text: str, pattern: re.Pattern) -> str:
    return next(ln.strip() for ln in text.splitlines() if pattern.search(ln))[:160]


def _unreadable_time_file(text: str, case: Path) -> Path | None:
    """The file an IO error names, if it lies in a time directory of ``case``."""
    case = case.resolve()
    for m in reversed(list(_FILE.finditer(text))):
        name = m.group(1).rstrip(".")
        path = Path(name.split(".internalField")[0].split(".boundaryField")[0])
        if not path.is_absolute():
            path = case / path
        try:
            rel = path.resolve().relative_to(case)
        except ValueError:
            continue
        parts = rel.parts
        if parts and parts[0].startswith("processor"):
            parts = parts[1:]
        if len(parts) >= 2 and _is_time(parts[0]) and float(parts[0]) > 0:
            return path.resolve()
    return None


def _is_time(name: str) -> bool:
    try:
        float(name)
    except ValueError:
        return False
    return True

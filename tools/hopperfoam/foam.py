# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""Running OpenFOAM commands: the project's corrected build, the environment, logs.

Debian's OpenFOAM v1912 ships binaries in /usr/bin and its etc/ tree in
/usr/share/openfoam, but no RunFunctions: this module is the small
replacement (``run_step`` ~ ``runApplication``: one ``log.<name>`` per step,
refuse to overwrite an existing log, fail loudly with the log's tail).

Which build runs: ``native`` (default), the project's own rebuild of
twoPhaseEulerFoam and its solver libraries without the ``__restrict__``
defect (tools/build-native, cached), plus the project's libraries (the
Johnson-Jackson wall conditions); or ``stock``, Debian's binaries as
shipped (only for demonstrating the defect), chosen by HOPPERFOAM_BUILD.
All other utilities (gmshToFoam, checkMesh, setFields, ...) are Debian's.

Which allocator: ``tcmalloc`` (default, Debian's libtcmalloc-minimal4, preloaded)
or ``glibc``, chosen by HOPPERFOAM_ALLOCATOR.  OpenFOAM allocates and frees every
temporary field of every step; glibc hands the memory back to the kernel and
faults it in again (1.3 million page faults in 1012 steps of the fine 90 deg case,
18 000 with tcmalloc), which cost 1.1-1.4x the solver's CPU on this machine and
made it vary by +-15 % from run to run (validation/cost/performance.md).  The fields
are bit for bit the same with either.
"""

from __future__ import annotations

import ctypes.util
import functools
import os
import shutil
import subprocess
from pathlib import Path

from . import faults, stop
from .layout import REPO

FOAM_ENV = {
    "WM_PROJECT_DIR": "/usr/share/openfoam",
    "WM_PROJECT": "OpenFOAM",
    "WM_PROJECT_VERSION": "v1912",
}
BUILDS = ("native", "stock")
ALLOCATORS = ("tcmalloc", "glibc")
TCMALLOC = "libtcmalloc_minimal.so.4"
"""The loader finds it in the default library path (Debian: libtcmalloc-minimal4)."""


class FoamError(RuntimeError):
    """An OpenFOAM step failed or OpenFOAM is not installed."""


@functools.lru_cache(maxsize=None)
def native_prefix() -> Path:
    """The cached corrected build (tools/build-native builds it once, then
    only prints where it is)."""
    script = REPO / "tools" / "build-native"
    # stderr passes through: a first build (~10 min) shows its progress
    proc = subprocess.run([str(script)], stdout=subprocess.PIPE, text=True)
    if proc.returncode != 0:
        raise FoamError(
            "the project's corrected OpenFOAM build could not be found or built "
            "(tools/build-native's message above says why)"
        )
    return Path(proc.stdout.strip().splitlines()[-1])


def build_name() -> str:
    build = os.environ.get("HOPPERFOAM_BUILD", "native")
    if build not in BUILDS:
        raise FoamError(f"HOPPERFOAM_BUILD={build!r}: use one of {', '.join(BUILDS)}")
    return build


def allocator_name() -> str:
    """The allocator the OpenFOAM commands run with: HOPPERFOAM_ALLOCATOR if set,
    else tcmalloc where it is installed, else glibc's."""
    name = os.environ.get("HOPPERFOAM_ALLOCATOR", "")
    if name and name not in ALLOCATORS:
        raise FoamError(f"HOPPERFOAM_ALLOCATOR={name!r}: use one of {', '.join(ALLOCATORS)}")
    if name == "glibc" or not tcmalloc_installed():
        if name == "tcmalloc":
            raise FoamError(f"HOPPERFOAM_ALLOCATOR=tcmalloc but {TCMALLOC} is not installed: "
                            "run tools/bootstrap (Debian's libtcmalloc-minimal4)")
        return "glibc"
    return "tcmalloc"


@functools.lru_cache(maxsize=None)
def tcmalloc_installed() -> bool:
    return ctypes.util.find_library("tcmalloc_minimal") is not None


def build_paths(build: str | None = None) -> tuple[list[Path], list[Path]]:
    """(PATH entries, LD_LIBRARY_PATH entries) to put first for a build."""
    build = build or build_name()
    prefix = native_prefix()
    if build == "stock":
        return [], [prefix / "lib-project"]
    return [prefix / "bin"], [prefix / "lib", prefix / "lib-project"]


def foam_env(cwd: Path | None = None, build: str | None = None) -> dict[str, str]:
    env = dict(os.environ)
    env.update(FOAM_ENV)
    bins, libs = build_paths(build)
    env["PATH"] = os.pathsep.join([*map(str, bins), env.get("PATH", "")])
    env["LD_LIBRARY_PATH"] = os.pathsep.join(
        [*map(str, libs), *filter(None, [env.get("LD_LIBRARY_PATH")])])
    if cwd is not None:
        env["PWD"] = str(Path(cwd).resolve())
    # Debian's build traps floating-point exceptions only when asked: ask, so a
    # division by zero stops the run instead of spreading NaN.
    env.setdefault("FOAM_SIGFPE", "true")
    if allocator_name() == "tcmalloc":
        env["LD_PRELOAD"] = " ".join(filter(None, [TCMALLOC, env.get("LD_PRELOAD")]))
    return env


def shell_exports(build: str | None = None) -> str:
    """Exports under which the OpenFOAM commands are the project's build."""
    bins, libs = build_paths(build)
    lines = [f"export {k}={v}" for k, v in FOAM_ENV.items()]
    if bins:
        lines.append(f'export PATH={":".join(map(str, bins))}:"$PATH"')
    lines.append(f'export LD_LIBRARY_PATH={":".join(map(str, libs))}'
                 '${LD_LIBRARY_PATH:+:"$LD_LIBRARY_PATH"}')
    lines.append("export FOAM_SIGFPE=true")
    if allocator_name() == "tcmalloc":
        lines.append(f'export LD_PRELOAD={TCMALLOC}' '${LD_PRELOAD:+" $LD_PRELOAD"}')
    return "\n".join(lines) + "\n"


SYSTEM_BIN = ("/usr/bin", "/bin")
"""Where Debian installs openfoam's, gmsh's and the shell's programs."""


def require(executable: str, env: dict[str, str] | None = None) -> str:
    search = (env or foam_env()).get("PATH", "")
    path = shutil.which(executable, path=search)
    if path is None:
        elsewhere = [d for d in SYSTEM_BIN if (Path(d) / executable).exists()
                     and d not in search.split(os.pathsep)]
        if elsewhere:  # installed, but the user's PATH leaves its folder out
            raise FoamError(f"'{executable}' is installed in {elsewhere[0]}, which is not on "
                            f"PATH ({search or 'empty'}): put {', '.join(SYSTEM_BIN)} on PATH")
        raise FoamError(
            f"'{executable}' not found on PATH: install OpenFOAM with ./Allrun "
            "(it bootstraps Debian's 'openfoam' package) or `apt-get install openfoam`"
        )
    return path


def log_path(case: Path, name: str) -> Path:
    return Path(case) / f"log.{name}"


def run_step(case: Path, args: list[str], name: str | None = None,
             overwrite: bool = False) -> Path:
    """Run one OpenFOAM utility in ``case`` with its output in ``log.<name>``."""
    case = Path(case)
    name = name or Path(args[0]).name
    log = log_path(case, name)
    if log.exists() and not overwrite:
        raise FoamError(f"{log} exists: {name} has already run in {case} (clean the case first)")
    env = foam_env(case)
    require(args[0], env)
    with open(log, "w") as fh:
        proc = subprocess.run(args, cwd=case, env=env, stdout=fh,  # ends if this process dies
                              stderr=subprocess.STDOUT, preexec_fn=stop.preexec)
    if proc.returncode != 0:
        if faults.disk_full(case):  # it died writing, often without a word
            raise FoamError(f"{name} failed (exit {proc.returncode}) in {case}: the disk is full "
                            "(too little free space for its next writes): free some and run it again")
        raise FoamError(f"{name} failed (exit {proc.returncode}) in {case}:\n{tail(log)}")
    return log


def tail(path: Path, lines: int = 25) -> str:
    try:
        text = Path(path).read_text(errors="replace").splitlines()
    except FileNotFoundError:
        return "(no log)"
    return "\n".join(text[-lines:])


"""Running OpenFOAM commands: the environment Debian's package needs, logs per step.

Debian's OpenFOAM v1912 ships binaries in /usr/bin and its etc/ tree in
/usr/share/openfoam, but no RunFunctions: this module is the small
replacement (``run_step`` ~ ``runApplication``: one ``log.<name>`` per step,
refuse to overwrite an existing log, fail loudly with the log's tail).
"""

from __future__ import annotations

import os
import shutil
import subprocess
from pathlib import Path

FOAM_ENV = {
    "WM_PROJECT_DIR": "/usr/share/openfoam",
    "WM_PROJECT": "OpenFOAM",
    "WM_PROJECT_VERSION": "v1912",
}


class FoamError(RuntimeError):
    """An OpenFOAM step failed or OpenFOAM is not installed."""


def foam_env(cwd: Path | None = None) -> dict[str, str]:
    env = dict(os.environ)
    env.update(FOAM_ENV)
    if cwd is not None:
        env["PWD"] = str(Path(cwd).resolve())
    # Debian's build traps floating-point exceptions only when asked: ask, so a
    # division by zero stops the run instead of spreading NaN.
    env.setdefault("FOAM_SIGFPE", "true")
    return env


def require(executable: str) -> str:
    path = shutil.which(executable)
    if path is None:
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
    require(args[0])
    with open(log, "w") as fh:
        proc = subprocess.run(args, cwd=case, env=foam_env(case), stdout=fh,
                              stderr=subprocess.STDOUT)
    if proc.returncode != 0:
        raise FoamError(f"{name} failed (exit {proc.returncode}) in {case}:\n{tail(log)}")
    return log


def tail(path: Path, lines: int = 25) -> str:
    try:
        text = Path(path).read_text(errors="replace").splitlines()
    except FileNotFoundError:
        return "(no log)"
    return "\n".join(text[-lines:])


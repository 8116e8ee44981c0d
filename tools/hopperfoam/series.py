# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""Reading what a run leaves behind: function-object time series and the solver log.

The function objects of cases/silo/system/controlDict write one ``.dat`` file
per start time under postProcessing/<name>/<startTime>/; a restarted run
therefore has several, which are joined here (later start times win).
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .analysis import solids_balance
from .folder import read_scene
from .layout import (
    ALPHA_RANGE,
    FIELD_MIN_MAX_DAT,
    POST_PROCESSING_DIR,
    SOLIDS_INVENTORY,
    SOLIDS_OUTLET,
    SOLIDS_TOP,
)
from .shape import shape_of


def read_field(case: Path, time: str, name: str, patches: tuple[str, ...] = ()) -> np.ndarray:
    """Cell values of a volume field written at ``time`` (PyFoam's parser):
    shape (cells,) for scalars, (cells, 3) for vectors; followed by the face
    values of ``patches``, in that order, when given."""
    from PyFoam.RunDictionary.ParsedParameterFile import ParsedParameterFile

    path = Path(case) / time / name
    if not path.exists():
        raise FileNotFoundError(f"{path} not found")
    try:
        parsed = ParsedParameterFile(str(path))
        internal = parsed["internalField"]
    except Exception as err:  # PyFoam's parser errors: a damaged or cut file
        from .records import CorruptRecord

        raise CorruptRecord(
            f"{path}: not a readable OpenFOAM field ({type(err).__name__}: "
            f"{str(err).splitlines()[0][:80] if str(err) else 'no detail'}): the time {time} "
            f"is damaged; move {Path(case) / time} aside (or delete it) and analyse again"
        ) from None
    if internal.isUniform():
        raise ValueError(f"{path}: internalField is uniform; expected one value per cell")
    parts = [np.asarray(internal.val, dtype=float)]
    for patch in patches:
        entry = parsed["boundaryField"].get(patch)
        if entry is None or "value" not in entry:
            raise ValueError(f"{path}: patch {patch!r} has no face values")
        value = entry["value"]
        if value.isUniform():
            raise ValueError(f"{path}: patch {patch!r} is uniform; expected one value per face")
        parts.append(np.asarray(value.val, dtype=float))
    return np.concatenate(parts) if len(parts) > 1 else parts[0]


def _start_dirs(case: Path, name: str) -> list[Path]:
    root = Path(case) / POST_PROCESSING_DIR / name
    if not root.is_dir():
        return []
    return sorted((d for d in root.iterdir() if d.is_dir()), key=lambda d: float(d.name))


def read_dat(case: Path, name: str, filename: str) -> np.ndarray:
    """Numeric columns of postProcessing/<name>/*/<filename>, joined over restarts."""
    blocks: list[np.ndarray] = []
    for d in _start_dirs(case, name):
        f = d / filename
        if not f.exists() or f.stat().st_size == 0:
            continue
        data = _numeric_rows(f)
        if data.size == 0:
            continue
        if blocks:  # a restart at ``start``: its first row is the step after it,
            start = float(d.name)  # so the earlier run's row at ``start`` itself stays
            blocks = [b[b[:, 0] <= start + 1e-9 * max(1.0, abs(start))] for b in blocks]
        blocks.append(data)
    if not blocks:
        raise FileNotFoundError(
            f"no data in {Path(case) / POST_PROCESSING_DIR / name}: has the solver run?"
        )
    return np.concatenate(blocks)


def _numeric_rows(path: Path) -> np.ndarray:
    """The numeric rows of a function object's .dat file (comments left out).  A last
    line that is cut (a run killed while writing it) is dropped with a warning on
    stderr; any other row that is not whole is a CorruptRecord naming its line."""
    import sys

    from .records import CorruptRecord

    text = Path(path).read_text(errors="replace")
    lines = [(i + 1, line) for i, line in enumerate(text.splitlines())
             if line.strip() and not line.lstrip().startswith("#")]
    rows: list[list[float]] = []
    for k, (number, line) in enumerate(lines):
        try:
            row = [float(x) for x in line.split()]
        except ValueError:
            row = []
        whole = bool(row) and (not rows or len(row) == len(rows[0]))
        if k == len(lines) - 1 and not text.endswith("\n"):
            whole = False  # no newline after it: cut, if mid-number too
        if not whole and k == len(lines) - 1 and rows:
            print(f"[hopperfoam] {path}: its last line ({number}) is cut (a run stopped while "
                  f"writing it): read the {len(rows)} whole lines before it", file=sys.stderr)
            break
        if not whole:
            raise CorruptRecord(f"{path}, line {number}: {line.strip()[:60]!r} is not a row of "
                                f"{len(rows[0]) if rows else 'numeric'} columns: the series is "
                                "damaged; run the case again (`hopperfoam run --from-fill`)")
        rows.append(row)
    return np.array(rows, float).reshape(len(rows), len(rows[0]) if rows else 0)


def patch_flux(case: Path, name: str) -> tuple[np.ndarray, np.ndarray]:
    """(t, flux) of a surfaceFieldValue sum over the mesh's patch (the share
    ``shape.mesh_fraction`` of the whole hopper's: ``shape.to_full`` scales it)."""
    data = read_dat(case, name, "surfaceFieldValue.dat")
    return data[:, 0], data[:, 1]


def vol_integral(case: Path, name: str) -> tuple[np.ndarray, np.ndarray]:
    data = read_dat(case, name, "volFieldValue.dat")
    return data[:, 0], data[:, 1]


@dataclass
class MinMax:
    t: np.ndarray
    min: np.ndarray
    max: np.ndarray
    max_location: list[str]


# time field min (location) [processor] max (location) [processor]; the
# processor columns appear in parallel runs
_MINMAX_ROW = re.compile(
    r"^(\S+)\s+(\S+)\s+(\S+)\s+(\([^)]*\))(?:\s+\d+)?\s+(\S+)\s+(\([^)]*\))")


def field_min_max(case: Path, field: str, name: str = ALPHA_RANGE) -> MinMax:
    """Per-step min and max of ``field`` from a fieldMinMax function object."""
    rows = []
    for d in _start_dirs(case, name):
        f = d / FIELD_MIN_MAX_DAT
        if not f.exists():
            continue
        for line in f.read_text().splitlines():
            m = _MINMAX_ROW.match(line)
            if m and m.group(2) == field:
                rows.append((float(m.group(1)), float(m.group(3)), float(m.group(5)), m.group(6)))
    if not rows:
        raise FileNotFoundError(f"no fieldMinMax rows for {field} in {case}")
    rows.sort(key=lambda r: r[0])
    return MinMax(
        t=np.array([r[0] for r in rows]),
        min=np.array([r[1] for r in rows]),
        max=np.array([r[2] for r in rows]),
        max_location=[r[3] for r in rows],
    )


@dataclass
class LogSummary:
    time_steps: int
    sim_time_s: float
    execution_time_s: float
    last_dt_s: float
    clock_time_s: float = 0.0
    """The solver's last ClockTime (wall seconds since its start)."""


_TIME = re.compile(r"^Time = (\S+)$", re.M)
_DT = re.compile(r"^deltaT = (\S+)$", re.M)
_EXEC = re.compile(r"ExecutionTime = (\S+) s")
_CLOCK = re.compile(r"ClockTime = (\S+) s")


def log_summary(text: str) -> LogSummary:
    times = _TIME.findall(text)
    dts = _DT.findall(text)
    execs = _EXEC.findall(text)
    return LogSummary(
        time_steps=len(times),
        sim_time_s=float(times[-1]) if times else 0.0,
        execution_time_s=float(execs[-1]) if execs else 0.0,
        last_dt_s=float(dts[-1]) if dts else float("nan"),
        clock_time_s=float(clocks[-1]) if (clocks := _CLOCK.findall(text)) else 0.0,
    )


def case_mass_balance(case: Path):
    """The solids mass balance of a case so far (a running one too)."""
    case = Path(case)
    scene = read_scene(case)
    to_full = shape_of(scene.geometry, scene.numerics.mesh_3d).to_full
    rho = scene.material.rho_p_kg_m3
    t, out_flux = patch_flux(case, SOLIDS_OUTLET)
    t_top, top_flux = patch_flux(case, SOLIDS_TOP)
    _, inv = vol_integral(case, SOLIDS_INVENTORY)
    return solids_balance(t, out_flux * to_full, t_top, top_flux * to_full, inv * rho * to_full)[0]

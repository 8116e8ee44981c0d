# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""Reading a case folder: the one owner of what a case folder holds and how it is
read back (its scene, its mesh, its time directories, its run record, verdict and
results).  Writing stays with whoever makes the file (case writes the scene,
run the run record, monitor the verdict, report the results); every reader reads
here.  Depends on scene, records and layout only, so any module may use it."""

from __future__ import annotations

from pathlib import Path

from .layout import CONSTANT_DIR, MESH_JSON, RESULTS_JSON, RUN_JSON, SCENE_JSON, VERDICT_JSON
from .records import CorruptRecord, read_json
from .scene import Scene

RUN_KEYS = ("status", "reason", "solver", "wall_time_s", "sim_time_s", "time_steps")
"""What a run.json must hold to be one."""


def read_scene(case: Path) -> Scene:
    """The case's scene.json as a Scene (FileNotFoundError: not a hopperfoam case;
    CorruptRecord: not a scene record; SceneError: a field out of its range)."""
    path = Path(case) / SCENE_JSON
    if not path.exists():
        raise FileNotFoundError(f"{path} not found: {case} is not a hopperfoam case "
                                "(create one with `hopperfoam case`)")
    data = read_json(path, "write the case again (`hopperfoam case --force`)")
    missing = [g for g in ("geometry", "material", "granular", "numerics", "run")
               if not isinstance(data.get(g), dict)]
    if missing:
        raise CorruptRecord(f"{path}: no {', '.join(missing)} table: not a scene record; write "
                            "the case again (`hopperfoam case --force`)")
    return Scene.from_dict(data)


def has_mesh(case: Path) -> bool:
    """The case's polyMesh was written (gmshToFoam's last file, owner, is there)."""
    return (Path(case) / CONSTANT_DIR / "polyMesh" / "owner").exists()


def time_dirs(case: Path) -> list[Path]:
    """The time directories of a case (names that are numbers), in time order."""
    out = []
    for d in Path(case).iterdir():
        try:
            float(d.name)
        except ValueError:
            continue
        if d.is_dir():
            out.append(d)
    return sorted(out, key=lambda d: float(d.name))


def read_run(case: Path, fix: str = "run the case again") -> dict:
    """run.json, checked to be a run record (CorruptRecord naming what it lacks)."""
    path = Path(case) / RUN_JSON
    record = read_json(path, fix)
    missing = [k for k in RUN_KEYS if k not in record]
    if missing:
        raise CorruptRecord(f"{path}: no {', '.join(missing)}: not a run record; {fix}")
    return record


def read_mesh(case: Path) -> dict:
    """mesh.json (what `hopperfoam case` measured of its mesh: cells, checkMesh)."""
    return read_json(Path(case) / MESH_JSON, "write the case again (`hopperfoam case --force`)")


RESULTS_NUMBERS = ("alpha_deg", "R_m", "W_g_s", "W_err_g_s", "W_kg_s", "W_err_kg_s")
"""The results.json entries the tables compute with: numbers (NaN allowed), never text."""


def read_results(case: Path) -> dict:
    """results.json (what `hopperfoam analyze` wrote); CorruptRecord naming the entry
    where one the tables compute with is not a number."""
    fix = "analyse the case again (`hopperfoam analyze`)"
    path = Path(case) / RESULTS_JSON
    data = read_json(path, fix)
    for key in RESULTS_NUMBERS:
        value = data.get(key, 0.0)
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise CorruptRecord(f"{path}: {key} = {value!r} is not a number: {fix}")
    return data


def read_verdict(case: Path) -> dict | None:
    """verdict.json, or None where the run wrote none."""
    path = Path(case) / VERDICT_JSON
    return read_json(path, "run the case again") if path.exists() else None

# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""A sweep over hopper angles: one case per angle, each in its own process
(pipeline.start: a crash of one angle cannot take the others down), at most
``jobs`` at once, with a status line per case; then W(alpha)/W90 against
Brown-Richards as CSV and PNG (hopperfoam.tables).

The driver composes each case's Scene from the sweep's layers (scene.Layers)
and its angle, hands it over as a job (pipeline.Job, serialised once) and reads
the case's results.json when it is done.  calibrate, stability and the
validation scripts run their cases through the same runner (hopperfoam.batch).
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

from . import orifice
from .batch import Case, case_of, run_cases
from .case import check_folder
from .folder import read_scene
from .layout import RESULTS_JSON
from .run import model_changes
from .scene import LEVELS, Layers, Scene, SceneError
from .slurm import Slurm
from .tables import complete, default_table, print_rows, table, write_angle_report

ANGLES_DEG = (90, 80, 70, 60, 50, 40, 30, 20, 10)


def start_case(start: Path, scene: Scene) -> Path | None:
    """The finished case in the sweep folder ``start`` a developed start of
    ``scene`` maps from, found by its scene.json, not its name: the same geometry,
    mesh kind and model; the same level's if it finished, else the finest level's;
    None if there is none."""
    found = []
    for d in sorted(p for p in Path(start).iterdir() if (p / RESULTS_JSON).exists()):
        try:
            other = read_scene(d)
        except (FileNotFoundError, ValueError, KeyError):
            continue
        if (other.geometry == scene.geometry and other.numerics.mesh_3d == scene.numerics.mesh_3d
                and not model_changes(other, scene)):
            found.append((other.numerics.level, d))
    if not found:
        return None
    level = scene.numerics.level
    return min(found, key=lambda f: (f[0] != level, LEVELS[f[0]]))[1]


def run(alphas: list[float], layers: Layers, work: Path, jobs: int = 1,
        report_s: float = 30.0, out=None, radii_m: list[float] | None = None,
        resume: bool = False, start_from: Path | None = None,
        from_fill: bool = False, slurm: Slurm | None = None) -> list[Case]:
    """Run one case per angle (and orifice radius, if ``radii_m`` is given; at
    most ``jobs`` at once), each scene composed from ``layers`` with its angle
    (and radius); never raises for a failed case.  ``resume``: keep the
    finished runs of the same scene, continue the ones cut short.  ``start_from``:
    a sweep folder whose finished case of each angle starts that angle's run
    (run.start_from; an angle without one starts from the fill)."""
    out = out or sys.stdout
    cases = []
    radii: list[float | None] = list(radii_m) if radii_m else [None]
    for a in alphas:
        for R in radii:
            options: dict[str, dict] = {"geometry": {"alpha_deg": a}}
            if R is not None:
                options["geometry"]["R_m"] = R
            scene, parameters = layers.compose(**options)
            name = scene.case_name(with_radius=R is not None)
            source = start_case(start_from, scene) if start_from is not None else None
            if start_from is not None and source is None:
                print(f"[sweep] {name}: no finished case of this geometry and model in "
                      f"{start_from}: starts from the fill", file=out, flush=True)
            if source is not None:  # the developed start is an option of this case
                options["run"] = {"start_from": str(source.resolve())}
                scene, parameters = layers.compose(**options)
            cases.append(case_of(work, name, scene, parameters, from_fill))
    return run_cases(costliest_first(cases), jobs, report_s, out, resume=resume, slurm=slurm)


def costliest_first(cases: list[Case]) -> list[Case]:
    """The cases by their meshes' cell counts, the largest first (mesh.cell_estimate,
    before any mesh is built): the longest jobs start first, so that on few cores the
    sweep does not end waiting for one late large case (issue 41)."""
    from .mesh import cell_estimate
    from .shape import shape_of

    def cells(c: Case) -> int:
        scene = c.job.scene if c.job is not None else None
        return cell_estimate(scene, shape_of(scene.geometry, scene.numerics.mesh_3d))[0] \
            if scene is not None else 0

    return sorted(cases, key=cells, reverse=True)


def command(alphas: list[float], layers: Layers, work: Path, jobs: int,
            radii_m: list[float] | None, resume: bool, start_from: Path | None,
                    from_fill: bool, csv_path: Path | None, png: Path | None, command_line: str,
            out=None, slurm: Slurm | None = None) -> int:
    """``hopperfoam sweep``: the cases (here, or as a Slurm job array), then the
    W(alpha) report (or the flat silo's over R, with several radii); exit code 1
    if a case failed.  An array not waited for leaves the report to ``hopperfoam
    report`` once its tasks have ended."""
    out = out or sys.stdout
    check_folder(work, "--work", own=False)  # its cases are folders in it
    for name, values in (("--alpha", alphas), ("--R", radii_m or [])):
        twice = sorted({v for v in values if list(values).count(v) > 1})
        if twice:
            raise SceneError(f"{name} {' '.join(f'{v:g}' for v in values)}: "
                             f"{', '.join(f'{v:g}' for v in twice)} given twice (one case "
                             "folder each): give each value once")
    if start_from is not None and not Path(start_from).is_dir():
        raise SceneError(f"--start-from {start_from}: no such folder (give a sweep folder of "
                         "finished cases, e.g. runs/sweep)")
    by_size = radii_m is not None and len(radii_m) > 1
    csv_path = csv_path or default_table(work, by_size)
    png = png or csv_path.with_suffix(".png")
    print(f"[sweep] parameter set: {layers.parameter_set_name or 'none (the defaults)'}",
          file=out, flush=True)
    t0 = time.monotonic()
    cases = run(alphas, layers, work, jobs, out=out, radii_m=radii_m, resume=resume,
                start_from=start_from, from_fill=from_fill, slurm=slurm)
    if any(c.status == "submitted" for c in cases):
        print(f"[sweep] {cases[0].reason} submitted; when squeue no longer lists it, "
              f"`hopperfoam report {work}{' --by R' if by_size else ''}` gathers the table "
              "(or run this sweep again with --resume)", file=out, flush=True)
        return 0
    scene = layers.compose()[0]
    title = f"{scene.numerics.level}, {scene.numerics.mesher}"
    if by_size:
        return 0 if orifice.write_report(cases, csv_path, png, f"flat silo, {title}",
                                         command_line) else 1
    rows = table(cases)
    write_angle_report(rows, csv_path, png, title, command_line, time.monotonic() - t0, out)
    print_rows(rows, out)
    return 0 if complete(rows, out) else 1

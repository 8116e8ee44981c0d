# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""Code verification with a flowing exact answer: the steady layer on an inclined plane
(issue 40; hopperfoam.incline).

The column of cells across a 20 d layer on a no-slip plane at 13 deg under a slip
lid, periodic along the slope, started from the reference profile of the model's
own steady equations (integrated to round-off) and run until it no longer changes.
Per level: the cells across the layer, h, the velocity error against the reference
(RMS over the cells and the largest), the surface velocity, the last change; the
observed order p of each error from consecutive levels (h halved).  Both
particle-pressure forces (they differ only where phi varies).  The restitution is
lowered to e_n = 0.7: with the default 0.97 the steady equations have a second,
collisional branch (phi 0.53, u_s 1.5 m/s) beside the dense one, and no unique
answer to verify against.  Writes validation/convergence/verification_incline.{csv,md}.

Not yet a verification: the column leaves the reference for the capped viscosity's
creeping branch (hopperfoam.incline's status); its tables are not kept until the
column holds the reference.

    .venv/bin/python validation/verification_incline.py [--cells 10 20 40 80]
        [--forces linearised consistent] [-j 2] [--work runs/verification_incline]
        [--report-only]
"""

from __future__ import annotations

import csv
import json
import math
import re
import shutil
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np

from hopperfoam import batch, foam, incline, records
from hopperfoam.folder import time_dirs
from hopperfoam.layout import U_FIELD
from hopperfoam.scene import Scene
from hopperfoam.series import read_field

HERE = Path(__file__).resolve().parent
OUT = HERE / "convergence" / "verification_incline"
FIELDS = ["force", "level", "cells", "h_d", "error", "error_max", "p", "p_max",
          "u_surface_m_s", "u_surface_ref_m_s", "last_change_m_s", "t_s", "cpu_s", "status"]
INCLINE = incline.Incline()
END_TIME_S = 2.0
REFERENCE_STEPS = 4000


def scene_of(force: str) -> Scene:
    return incline.verification_scene(Scene().with_overrides(
        material={"e_n": 0.7},
        numerics={"particle_pressure_force": force},
        run={"end_time_s": END_TIME_S, "write_interval_s": END_TIME_S / 4}))


def name(force: str, cells: int) -> str:
    return f"{force}_{cells}"


def run_one(work: Path, force: str, cells: int, ref: incline.Reference) -> None:
    case = work / name(force, cells)
    if (case / "done").exists():
        return
    if case.exists():
        shutil.rmtree(case)
    incline.write(scene_of(force), INCLINE, case, cells, END_TIME_S, ref)
    foam.run_step(case, ["twoPhaseEulerFoam"])
    (case / "done").touch()


def measure(case: Path, ref: incline.Reference, cells: int, d_m: float) -> dict:
    times = [t.name for t in time_dirs(case) if float(t.name) > 0]
    if not (case / "done").exists() or not times:
        return {"status": "not run" if not case.exists() else "failed"}
    h = INCLINE.depth_m / cells
    y = (np.arange(cells) + 0.5) * h
    u = read_field(case, times[-1], U_FIELD)[:cells, 0]
    u_prev = read_field(case, times[-2], U_FIELD)[:cells, 0] if len(times) > 1 else u
    _, u_ref = ref.at(y)
    err = u - u_ref
    log = (case / "log.twoPhaseEulerFoam").read_text()
    cpu = [float(x) for x in re.findall(r"ExecutionTime = ([\d.eE+-]+) s", log)]
    return {"cells": cells, "h_d": h / d_m, "error": float(np.sqrt(np.mean(err**2))),
            "error_max": float(np.abs(err).max()), "u_surface_m_s": float(u[-1]),
            "u_surface_ref_m_s": float(u_ref[-1]),
            "last_change_m_s": float(np.abs(u - u_prev).max()), "t_s": float(times[-1]),
            "cpu_s": cpu[-1] if cpu else math.nan, "status": "done"}


def with_orders(rows: list[dict]) -> list[dict]:
    """The observed order of each error between a level and the next coarser one."""
    for force in {r["force"] for r in rows}:
        mine = sorted((r for r in rows if r["force"] == force and r["status"] == "done"),
                      key=lambda r: r["cells"])
        for coarse, fine in zip(mine, mine[1:]):
            ratio = coarse["h_d"] / fine["h_d"]
            for key, p in (("error", "p"), ("error_max", "p_max")):
                fine[p] = math.log(coarse[key] / fine[key]) / math.log(ratio)
    return rows


def write(rows: list[dict], command: str, ref: incline.Reference) -> None:
    with open(OUT.with_suffix(".csv"), "w", newline="") as fh:
        w = csv.DictWriter(fh, FIELDS, extrasaction="ignore")
        w.writeheader()
        w.writerows(rows)
    f = records.md_number
    lines = [
        "# Code verification: the steady layer on an inclined plane (issue 40)", "",
        f"Made by `{command}` ({time.strftime('%Y-%m-%d')}).", "",
        f"A {1e3 * INCLINE.depth_m:g} mm layer on a no-slip plane at {INCLINE.theta_deg:g} deg "
        "under a slip lid, one column of cells periodic along the slope, the default "
        "closures with e_n = 0.7 and the algebraic Theta local (conduction off), started "
        f"from the reference and run {END_TIME_S:g} s.  The reference integrates the model's "
        f"steady equations on {REFERENCE_STEPS} steps (hopperfoam.incline.reference): phi "
        f"{ref.phi[0]:.4f} at the plane to {ref.phi[-1]:.4f} under the lid, u_s = "
        f"{ref.u_m_s[-1]:.4f} m/s.  error: RMS of u - u_ref over the cells; p: observed "
        "order against the next coarser level (h halved).", "",
        "| force | cells | h (d) | error (m/s) | p | largest (m/s) | p | u_s (m/s) | "
        "last change (m/s) | CPU (s) | status |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        lines.append(
            f"| {r['force']} | {r.get('cells', '-')} | {f(r.get('h_d'), '.3g')} | "
            f"{f(r.get('error'), '.3e')} | {f(r.get('p'), '.2f')} | "
            f"{f(r.get('error_max'), '.3e')} | {f(r.get('p_max'), '.2f')} | "
            f"{f(r.get('u_surface_m_s'), '.4f')} | {f(r.get('last_change_m_s'), '.1e')} | "
            f"{f(r.get('cpu_s'), '.0f')} | {r['status']} |")
    OUT.with_suffix(".md").write_text("\n".join(lines) + "\n")


def main() -> int:
    ap = batch.driver_parser(__doc__, work="runs/verification_incline")
    ap.add_argument("--cells", type=int, nargs="+", default=[10, 20, 40, 80])
    ap.add_argument("--forces", nargs="+", default=["linearised", "consistent"],
                    choices=["linearised", "consistent"])
    args = ap.parse_args()
    work = args.work.resolve()
    work.mkdir(parents=True, exist_ok=True)
    ref_path = work / "reference.json"
    scene = scene_of("consistent")
    if ref_path.exists():
        data = json.loads(ref_path.read_text())
        ref = incline.Reference(*(np.array(data[k]) for k in ("y_m", "phi", "gamma_dot_1_s",
                                                               "u_m_s")))
    else:
        ref = incline.reference(scene, INCLINE, REFERENCE_STEPS)
        ref_path.write_text(json.dumps({k: getattr(ref, k).tolist() for k in
                                        ("y_m", "phi", "gamma_dot_1_s", "u_m_s")}))
    if not args.report_only:
        todo = [(fo, n) for fo in args.forces for n in args.cells]
        with ThreadPoolExecutor(max(1, args.jobs)) as pool:
            list(pool.map(lambda c: run_one(work, *c, ref), todo))
    rows = []
    for fo in args.forces:
        for n in args.cells:
            row = {"force": fo, "cells": n}
            row.update(measure(work / name(fo, n), ref, n, scene.material.d_p_m))
            rows.append(row)
    write(with_orders(rows), " ".join([".venv/bin/python validation/verification_incline.py",
                                       *(a for a in sys.argv[1:] if a != "--report-only")]), ref)
    print(OUT.with_suffix(".md").read_text())
    return 0


if __name__ == "__main__":
    sys.exit(main())

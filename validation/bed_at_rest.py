# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""Code verification with an exact answer: a bed at rest in a closed silo (issue 40).

The balanced fill (hopperfoam.fill) in the default hopper with its outlet shut for
the particles (numerics.particle_outlet = shut: the fill takes the free-fall tube
too) and frictionless, specular walls, run for 1 s.  The exact answer is U = 0,
the free surface where it was, and phi(z) the hydrostatic profile of the model's own
p_f(phi), dp_f/dz = -(rho_p - rho_air) phi g (fill.balanced_phi, the continuum
profile; the start is the discrete balance of the chosen face force, whose
difference from it falls with h).  Per force and level, at the last time:

    max_speed_m_s     largest |U.particles| where phi >= 0.01
    max_speed_bed_m_s the same where phi >= phi_min (where p_f carries the grains: the
                      bed without the cell the surface cuts, which holds phi_min times
                      its share below the surface)
    surface_drift_m   the free surface's move on the cell column at the axis
                      (the height where phi crosses phi_min / 2)
    phi_err_max       largest |phi - phi_exact| below the top two cell rows
    phi_change_max    largest |phi(1 s) - phi(0)| anywhere (the start's own drift)

Writes validation/convergence/bed_at_rest.{csv,md}.  Stopped (Ctrl-C, SIGTERM), its
cases stop with it; the same command again keeps the finished cases and redoes the
others.

    .venv/bin/python validation/bed_at_rest.py [--alpha 30] [--levels coarse medium fine]
        [--forces linearised consistent] [--formulations faceMomentum cell-centred] [-j 2]
        [--work runs/bed_at_rest] [--report-only]
"""

from __future__ import annotations

import csv
import json
import math
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np

from hopperfoam import batch, fill, sampling, stop
from hopperfoam.folder import read_scene, time_dirs
from hopperfoam.layout import ALPHA_FIELD, CONSTANT_DIR, U_FIELD
from hopperfoam.scene import LEVELS
from hopperfoam.series import read_field

HERE = Path(__file__).resolve().parent
OUT = HERE / "convergence" / "bed_at_rest"
FIELDS = ["force", "formulation", "alpha_deg", "level", "h_d", "cells", "t_s", "max_speed_m_s",
          "max_speed_at", "max_speed_bed_m_s", "surface_drift_m", "phi_err_max", "phi_err_at",
          "phi_change_max",
          "cpu_s", "status"]
SETS = ("numerics.particle_outlet=shut", "granular.wall_friction_angle_deg=0",
        "granular.specularity=0", "run.end_time_s=1", "run.stop_when_steady=false",
        "run.write_interval_s=0.25")
PARTICLE_CELLS_PHI = 0.01
HOPPERFOAM = Path(sys.executable).with_name("hopperfoam")


FORMULATIONS = {"faceMomentum": "true", "cell-centred": "false"}
"""numerics.face_momentum of each momentum formulation."""


def name(force: str, alpha: float, level: str, formulation: str = "faceMomentum") -> str:
    return f"{force}_alpha{alpha:g}_{level}" + ("" if formulation == "faceMomentum" else "_cellmom")


def run_one(work: Path, force: str, alpha: float, level: str, formulation: str) -> None:
    case = work / name(force, alpha, level, formulation)
    if (case / "run.json").exists() and json.loads((case / "run.json").read_text()).get(
            "status") not in ("failed", "interrupted"):  # a finished run is kept
        return
    sets = [*SETS, f"numerics.particle_pressure_force={force}",
            f"numerics.face_momentum={FORMULATIONS[formulation]}"]
    args = [str(HOPPERFOAM), "case", "--alpha", f"{alpha:g}", "--level", level,
            "--out", str(case), "--force"] + [a for s in sets for a in ("--set", s)]
    log = case.with_name(case.name + ".log")
    with log.open("w") as f:  # a stopped driver stops them too (stop.preexec)
        subprocess.run(args, stdout=f, stderr=subprocess.STDOUT, check=True,
                       preexec_fn=stop.preexec)
        subprocess.run([str(HOPPERFOAM), "run", str(case)], stdout=f,
                       stderr=subprocess.STDOUT, check=False, preexec_fn=stop.preexec)


def axis_column(centres: np.ndarray, upper: np.ndarray) -> np.ndarray:
    """The cells from the lowest one at the axis up, each the upper neighbour of the one
    before (fill.upper_neighbours)."""
    r = np.hypot(centres[:, 0], centres[:, 1])
    near = np.flatnonzero(r <= 1.5 * r.min())
    column = [int(near[np.argmin(centres[near, 2])])]
    while upper[column[-1]] >= 0:
        column.append(int(upper[column[-1]]))
    return np.array(column)


def surface_height_m(z_m: np.ndarray, phi: np.ndarray, phi_half: float) -> float:
    """Where phi crosses phi_half the last time going up a column of cells."""
    crossing = np.flatnonzero((phi[:-1] >= phi_half) & (phi[1:] < phi_half))
    if not len(crossing):
        return math.nan
    i = crossing[-1]
    return float(z_m[i] + (phi_half - phi[i]) * (z_m[i + 1] - z_m[i]) / (phi[i + 1] - phi[i]))


def measure(case: Path) -> dict:
    scene = read_scene(case)
    times = [t.name for t in time_dirs(case) if float(t.name) > 0]
    if not times:
        return {"status": "no time written"}
    last = times[-1]
    centres = sampling.cell_centres(case)
    n = len(read_field(case, "0", ALPHA_FIELD))
    centres = centres[:n]
    phi0 = read_field(case, "0", ALPHA_FIELD)
    phi = read_field(case, last, ALPHA_FIELD)
    U = read_field(case, last, U_FIELD)
    speed = np.linalg.norm(U, axis=1)
    particles = phi >= PARTICLE_CELLS_PHI
    i_u = int(np.argmax(np.where(particles, speed, -1.0)))
    mesh = case / CONSTANT_DIR / "polyMesh"
    upper = fill.upper_neighbours(centres, fill.read_labels(mesh / "owner"),
                                  fill.read_labels(mesh / "neighbour"))
    z = centres[:, 2]
    # below the top two rows: a full cell whose upper neighbour is full too (the
    # surface's cut cell and the row under it left out)
    full = fill.surface_share(z, upper, scene.geometry.fill_m, fill.fill_bottom_m(scene)) >= 1.0
    below = np.flatnonzero(full & (upper >= 0) & full[np.maximum(upper, 0)])
    exact = fill.balanced_phi(scene, z[below])
    err = np.abs(phi[below] - exact)
    i_e = int(np.argmax(err))
    half = 0.5 * scene.granular.phi_min
    column = axis_column(centres, upper)
    with open(case / "run.json") as f:
        run = json.load(f)
    r = lambda i: float(np.hypot(centres[i, 0], centres[i, 1]))  # noqa: E731
    return {
        "cells": n, "t_s": float(last), "max_speed_m_s": float(speed[i_u]),
        "max_speed_at": f"r {1e3 * r(i_u):.1f} mm, z {1e3 * z[i_u]:.1f} mm, phi {phi[i_u]:.3f}",
        "max_speed_bed_m_s": float(speed[phi >= scene.granular.phi_min].max()),
        "surface_drift_m": surface_height_m(z[column], phi[column], half)
        - surface_height_m(z[column], phi0[column], half),
        "phi_err_max": float(err[i_e]),
        "phi_err_at": f"r {1e3 * r(below[i_e]):.1f} mm, z {1e3 * z[below[i_e]]:.1f} mm",
        "phi_change_max": float(np.abs(phi - phi0).max()),
        "cpu_s": run.get("cpu_time_s", math.nan),
        "status": run.get("status", "?") if math.isclose(float(last), 1.0) else
        f"{run.get('status', '?')} at {last} s",
    }


def rows_of(work: Path, forces, alphas, levels, formulations) -> list[dict]:
    rows = []
    for form in formulations:
        for force in forces:
            for a in alphas:
                for lv in levels:
                    rows.append(row_of(work, force, a, lv, form))
    return rows


def row_of(work: Path, force: str, a: float, lv: str, form: str) -> dict:
    case = work / name(force, a, lv, form)
    row = {"force": force, "formulation": form, "alpha_deg": a, "level": lv, "h_d": LEVELS[lv]}
    row.update(measure(case) if (case / "run.json").exists() else {"status": "not run"})
    return row


def fmt(v, spec: str) -> str:
    return "-" if v is None or (isinstance(v, float) and math.isnan(v)) else format(v, spec)


def write(rows: list[dict], command: str) -> None:
    with open(OUT.with_suffix(".csv"), "w", newline="") as f:
        w = csv.DictWriter(f, FIELDS, extrasaction="ignore")
        w.writeheader()
        w.writerows(rows)
    lines = [
        "# A bed at rest in a closed silo (issue 40)", "",
        f"Made by `{command}` ({time.strftime('%Y-%m-%d')}).", "",
        "The balanced fill in the default hopper, outlet shut for the particles (the fill "
        "takes the free-fall tube), frictionless specular walls, run 1 s.  Exact answer: U = 0, "
        "the surface where it was, phi(z) of dp_f/dz = -(rho_p - rho_air) phi g with the "
        "model's own p_f.  Largest speed where phi >= 0.01, and in the bed (phi >= phi_min, "
        "without the cell row the surface cuts); surface on the axis column, where "
        "phi crosses phi_min/2; phi error against the continuum profile below the top two "
        "rows; phi change: the largest |phi(t) - phi(0)| anywhere.", "",
        "| force | formulation | alpha | level | h (d) | cells | t (s) | max speed (m/s) | where | "
        "in the bed, phi >= phi_min (m/s) | "
        "surface drift (mm) | phi error | where | phi change | CPU (s) | status |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        lines.append(
            f"| {r['force']} | {r['formulation']} | {r['alpha_deg']:g} | {r['level']} | "
            f"{r['h_d']:.3g} | "
            f"{r.get('cells', '-')} | {fmt(r.get('t_s'), '.3g')} | "
            f"{fmt(r.get('max_speed_m_s'), '.2e')} | {r.get('max_speed_at', '-')} | "
            f"{fmt(r.get('max_speed_bed_m_s'), '.2e')} | "
            f"{fmt(1e3 * r['surface_drift_m'] if 'surface_drift_m' in r else None, '.3f')} | "
            f"{fmt(r.get('phi_err_max'), '.2e')} | {r.get('phi_err_at', '-')} | "
            f"{fmt(r.get('phi_change_max'), '.2e')} | {fmt(r.get('cpu_s'), '.0f')} | "
            f"{r['status']} |")
    OUT.with_suffix(".md").write_text("\n".join(lines) + "\n")


def main() -> None:
    ap = batch.driver_parser(__doc__, work="runs/bed_at_rest")
    ap.add_argument("--alphas", type=float, nargs="+", default=[30.0])
    ap.add_argument("--levels", nargs="+", default=["coarse", "medium", "fine"],
                    choices=list(LEVELS))
    ap.add_argument("--forces", nargs="+", default=["linearised", "consistent"],
                    choices=["linearised", "consistent"])
    ap.add_argument("--formulations", nargs="+", default=["faceMomentum"],
                    choices=list(FORMULATIONS))
    args = ap.parse_args()
    work = args.work.resolve()
    work.mkdir(parents=True, exist_ok=True)
    if not args.report_only:
        todo = [(f, a, lv, fo) for fo in args.formulations for f in args.forces
                for a in args.alphas for lv in args.levels]
        with ThreadPoolExecutor(max(1, args.jobs)) as pool:
            list(pool.map(lambda c: run_one(work, *c), todo))
    command = " ".join([".venv/bin/python validation/bed_at_rest.py",
                        *(a for a in sys.argv[1:] if a != "--report-only")])
    write(rows_of(work, args.forces, args.alphas, args.levels, args.formulations), command)
    print(OUT.with_suffix(".md").read_text())


if __name__ == "__main__":
    main()

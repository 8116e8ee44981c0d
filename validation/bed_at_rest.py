# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""Code verification with an exact answer: a bed at rest in a closed silo (issue 40).

The balanced fill (hopperfoam.fill) in the default hopper with its outlet shut for
the particles (numerics.particle_outlet = shut: the fill takes the free-fall tube
too), the outlet at the still air's pressure (material.outlet_air_pressure =
hydrostatic: at the top's, the air's weight drives it down through the bed at 3e-4
m/s, and the drift flux of the phase-fraction equation, each fraction upwinded on
its own, carries grains up out of the top cell at 9e-5 m/s whatever the mesh) and
frictionless, specular walls, run for 1 s.  The exact answer is U = 0 (both phases),
the free surface where it was, and phi(z) the hydrostatic profile of the model's own
p_f(phi), dp_f/dz = -(rho_p - rho_air) phi g (fill.balanced_phi, the continuum
profile; the start is the discrete balance of the chosen face force).

Two surfaces (--surfaces):

    face  the fill's surface moved to the row face of each level's mesh nearest the
          scene's fill height: no cell is cut, so phi(z) tests the bed's force
          balance alone.
    cut   the scene's own fill height, in a cell (its share s below the surface).
          The cut cell holds s phi_min and no particle pressure; the face under it
          carries its weight, but with the linear interpolate of phi over the centre
          distance, so the bed below misses half the cut cell's weight:
          dp = (rho_p - rho_air) g s phi_min h / 2, a first-order error of the free
          surface (no surface reconstruction), whose size at a level follows s.

Per force, surface and level, at the last time:

    max_speed_m_s     largest |U.particles| where phi >= 0.01
    max_speed_bed_m_s the same where phi >= phi_min (where p_f carries the grains: the
                      bed without the cell the surface cuts, which holds phi_min times
                      its share below the surface)
    surface_drift_m   the free surface's move on the cell column at the axis
                      (the height where phi crosses phi_min / 2)
    phi_err_max       largest |phi - phi_exact| below the top two cell rows
    phi_err_deep      the same more than DEEP_M below the surface (a fixed depth at
                      every level)
    phi_change_max    largest |phi(1 s) - phi(0)| anywhere (the start's own drift)

Writes validation/convergence/bed_at_rest.{csv,md} (--out).  Stopped (Ctrl-C,
SIGTERM), its cases stop with it; the same command again keeps the finished cases and
redoes the others.

    .venv/bin/python validation/bed_at_rest.py [--alphas 30] [--levels coarse medium fine]
        [--forces linearised consistent] [--formulations faceMomentum cell-centred]
        [--surfaces face cut] [-j 2] [--work runs/bed_at_rest] [--out PATH.csv]
        [--report-only]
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

from hopperfoam import batch, fill, sampling, stop, structured
from hopperfoam.folder import read_scene, time_dirs
from hopperfoam.layout import ALPHA_FIELD, CONSTANT_DIR, U_FIELD
from hopperfoam.records import md_number
from hopperfoam.scene import LEVELS, compose, parse_sets
from hopperfoam.series import read_field
from hopperfoam.shape import shape_of

HERE = Path(__file__).resolve().parent
OUT = HERE / "convergence" / "bed_at_rest"
FIELDS = ["force", "formulation", "surface", "alpha_deg", "level", "h_d", "cells", "fill_m",
          "cut_share", "cut_row_m", "t_s", "max_speed_m_s", "max_speed_at", "max_speed_bed_m_s",
          "surface_drift_m", "phi_err_max", "phi_err_at", "phi_err_deep", "phi_change_max",
          "cpu_s", "status"]
SETS = ("numerics.particle_outlet=shut", "material.outlet_air_pressure=hydrostatic",
        "granular.wall_friction_angle_deg=0",
        "granular.specularity=0", "run.end_time_s=1", "run.stop_when_steady=false",
        "run.write_interval_s=0.25")
PARTICLE_CELLS_PHI = 0.01
DEEP_M = 0.05
"""phi_err_deep's depth below the surface: more than two of the coarsest level's rows."""
SURFACES = ("face", "cut")
HOPPERFOAM = Path(sys.executable).with_name("hopperfoam")


FORMULATIONS = {"faceMomentum": "true", "cell-centred": "false"}
"""numerics.face_momentum of each momentum formulation."""


def name(force: str, alpha: float, level: str, formulation: str = "faceMomentum",
         surface: str = "cut") -> str:
    return (f"{force}_alpha{alpha:g}_{level}"
            + ("" if formulation == "faceMomentum" else "_cellmom")
            + ("" if surface == "cut" else f"_{surface}"))


def face_fill_height_m(alpha: float, level: str) -> float:
    """The height of the mesh's row face nearest the scene's fill height: a face that
    runs from the axis to the silo wall at one height (the structured mesh's rows in
    the cylinder are horizontal)."""
    scene, _ = compose(options={"geometry": {"alpha_deg": alpha}, "numerics": {"level": level}},
                       sets=parse_sets(list(SETS)))
    geo = scene.geometry
    grid = structured.profile_grid(scene, shape_of(geo))
    r, z = grid.points[:, 0], grid.points[:, 1]
    tol = 1e-9 * geo.Rs_m
    at_wall = z[np.abs(r - geo.Rs_m) < tol]
    rows = [zz for zz in np.unique(z[r < tol])
            if zz > geo.hopper_height_m and np.any(np.abs(at_wall - zz) < tol)]
    if not rows:
        raise ValueError(f"alpha {alpha:g}, {level}: no horizontal row face in the cylinder")
    return float(min(rows, key=lambda zz: abs(zz - geo.fill_m)))


def run_one(work: Path, force: str, alpha: float, level: str, formulation: str,
            surface: str) -> None:
    case = work / name(force, alpha, level, formulation, surface)
    if (case / "run.json").exists() and json.loads((case / "run.json").read_text()).get(
            "status") not in ("failed", "interrupted"):  # a finished run is kept
        return
    sets = [*SETS, f"numerics.particle_pressure_force={force}",
            f"numerics.face_momentum={FORMULATIONS[formulation]}"]
    if surface == "face":
        sets.append(f"geometry.fill_height_m={face_fill_height_m(alpha, level)!r}")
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
    upper = fill.upper_neighbours(centres, sampling.read_label_list(mesh / "owner"),
                                  sampling.read_label_list(mesh / "neighbour"))
    z = centres[:, 2]
    # below the top two rows: a full cell whose upper neighbour is full too (the
    # surface's cut cell and the row under it left out)
    z_f, z_b = scene.geometry.fill_m, fill.fill_bottom_m(scene)
    share = fill.surface_share(z, upper, z_f, z_b)
    full = share >= 1.0
    below = np.flatnonzero(full & (upper >= 0) & full[np.maximum(upper, 0)])
    exact = fill.balanced_phi(scene, z[below])
    err = np.abs(phi[below] - exact)
    i_e = int(np.argmax(err))
    deep = z[below] <= z_f - DEEP_M
    cut = np.flatnonzero((share > 0.0) & (share < 1.0) & (z > z_b))
    has_up = upper >= 0
    lower = np.full(len(z), -1)
    lower[upper[has_up]] = np.flatnonzero(has_up)
    cut = cut[lower[cut] >= 0]
    i_c = cut[np.argmax(share[cut])] if len(cut) else -1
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
        "phi_err_deep": float(err[deep].max()) if deep.any() else math.nan,
        "fill_m": z_f, "cut_share": float(share[i_c]) if i_c >= 0 else 0.0,
        "cut_row_m": float(z[i_c] - z[lower[i_c]]) if i_c >= 0 else math.nan,
        "phi_change_max": float(np.abs(phi - phi0).max()),
        "cpu_s": run.get("cpu_time_s", math.nan),
        "status": run.get("status", "?") if math.isclose(float(last), 1.0) else
        f"{run.get('status', '?')} at {last} s",
    }


def rows_of(work: Path, forces, alphas, levels, formulations, surfaces) -> list[dict]:
    return [row_of(work, force, a, lv, form, surf) for form in formulations
            for surf in surfaces for force in forces for a in alphas for lv in levels]


def row_of(work: Path, force: str, a: float, lv: str, form: str, surface: str) -> dict:
    case = work / name(force, a, lv, form, surface)
    row = {"force": force, "formulation": form, "surface": surface, "alpha_deg": a,
           "level": lv, "h_d": LEVELS[lv]}
    row.update(measure(case) if (case / "run.json").exists() else {"status": "not run"})
    return row


def write(rows: list[dict], command: str, out: Path) -> None:
    with open(out.with_suffix(".csv"), "w", newline="") as f:
        w = csv.DictWriter(f, FIELDS, extrasaction="ignore")
        w.writeheader()
        w.writerows(rows)
    lines = [
        "# A bed at rest in a closed silo (issue 40)", "",
        f"Made by `{command}` ({time.strftime('%Y-%m-%d')}).", "",
        "The balanced fill in the default hopper, outlet shut for the particles (the fill "
        "takes the free-fall tube) and at the still air's pressure, frictionless specular "
        "walls, run 1 s.  Exact answer: U = 0, "
        "the surface where it was, phi(z) of dp_f/dz = -(rho_p - rho_air) phi g with the "
        "model's own p_f.  Largest speed where phi >= 0.01, and in the bed (phi >= phi_min, "
        "without the cell row the surface cuts); surface on the axis column, where "
        "phi crosses phi_min/2; phi error against the continuum profile below the top two "
        f"rows, and more than {1e3 * DEEP_M:g} mm below the surface (deep); phi change: the "
        "largest |phi(t) - phi(0)| anywhere.", "",
        "Surface `face`: the fill height moved to the level's nearest row face (no cell cut; "
        "the force balance alone).  Surface `cut`: the scene's fill height, which cuts a row "
        "at the share s (the row height h): the bed under it misses half the cut cell's "
        "weight, dp = (rho_p - rho_air) g s phi_min h / 2, a first-order surface error "
        "whose size follows s h (the module text of validation/bed_at_rest.py).", "",
        "| force | formulation | surface | alpha | level | h (d) | cells | s h (mm) | t (s) | "
        "max speed (m/s) | where | in the bed, phi >= phi_min (m/s) | "
        "surface drift (mm) | phi error | where | phi error, deep | phi change | CPU (s) | "
        "status |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        s_h = (1e3 * r["cut_share"] * r["cut_row_m"] if r.get("cut_share") else
               (0.0 if "cut_share" in r else None))
        lines.append(
            f"| {r['force']} | {r['formulation']} | {r['surface']} | {r['alpha_deg']:g} | "
            f"{r['level']} | {r['h_d']:.3g} | "
            f"{r.get('cells', '-')} | {md_number(s_h, '.2f')} | {md_number(r.get('t_s'), '.3g')} | "
            f"{md_number(r.get('max_speed_m_s'), '.2e')} | {r.get('max_speed_at', '-')} | "
            f"{md_number(r.get('max_speed_bed_m_s'), '.2e')} | "
            f"{md_number(1e3 * r['surface_drift_m'] if 'surface_drift_m' in r else None, '.3f')} | "
            f"{md_number(r.get('phi_err_max'), '.2e')} | {r.get('phi_err_at', '-')} | "
            f"{md_number(r.get('phi_err_deep'), '.2e')} | "
            f"{md_number(r.get('phi_change_max'), '.2e')} | {md_number(r.get('cpu_s'), '.0f')} | "
            f"{r['status']} |")
    lines += ["", "## Observed order of the phi error", "",
              "Between consecutive levels, p = ln(e_coarser / e_finer) / ln(h_coarser / h_finer) "
              "of the phi error below the top two rows and of the deep one.", "",
              "| force | formulation | surface | alpha | levels | p (top two rows out) | "
              "p (deep) |", "|---|---|---|---|---|---|---|"]
    for coarse, finer in zip(rows, rows[1:]):
        key = ("force", "formulation", "surface", "alpha_deg")
        if any(coarse[k] != finer[k] for k in key) or "phi_err_max" not in finer \
                or "phi_err_max" not in coarse:
            continue
        ratio = math.log(coarse["h_d"] / finer["h_d"])
        p = [math.log(coarse[f] / finer[f]) / ratio
             if coarse.get(f, 0) > 0 and finer.get(f, 0) > 0 else math.nan
             for f in ("phi_err_max", "phi_err_deep")]
        lines.append(f"| {finer['force']} | {finer['formulation']} | {finer['surface']} | "
                     f"{finer['alpha_deg']:g} | {coarse['level']} -> {finer['level']} | "
                     f"{md_number(p[0], '.2f')} | {md_number(p[1], '.2f')} |")
    out.with_suffix(".md").write_text("\n".join(lines) + "\n")


def main() -> None:
    ap = batch.driver_parser(__doc__, work="runs/bed_at_rest", alphas=[30.0])
    ap.add_argument("--levels", nargs="+", default=["coarse", "medium", "fine"],
                    choices=list(LEVELS))
    ap.add_argument("--forces", nargs="+", default=["linearised", "consistent"],
                    choices=["linearised", "consistent"])
    ap.add_argument("--formulations", nargs="+", default=["faceMomentum"],
                    choices=list(FORMULATIONS))
    ap.add_argument("--surfaces", nargs="+", default=["face", "cut"], choices=SURFACES)
    ap.add_argument("--out", type=Path, default=OUT.with_suffix(".csv"),
                    help="the table (.csv, and the .md beside it)")
    args = ap.parse_args()
    work = args.work.resolve()
    work.mkdir(parents=True, exist_ok=True)
    if not args.report_only:
        todo = [(f, a, lv, fo, su) for fo in args.formulations for su in args.surfaces
                for f in args.forces for a in args.alphas for lv in args.levels]
        with ThreadPoolExecutor(max(1, args.jobs)) as pool:
            list(pool.map(lambda c: run_one(work, *c), todo))
    command = " ".join([".venv/bin/python validation/bed_at_rest.py",
                        *(a for a in sys.argv[1:] if a != "--report-only")])
    rows = rows_of(work, args.forces, args.alphas, args.levels, args.formulations, args.surfaces)
    write(rows, command, args.out)
    print(args.out.with_suffix(".md").read_text())


if __name__ == "__main__":
    main()

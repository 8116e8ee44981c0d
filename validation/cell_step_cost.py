# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""What a cell-step costs against the number of cells (issue 17).

The flat silo (90 deg) from the fill, the same short stretch of simulated time at
every mesh level (and two meshes finer than the levels, made by a smaller
largest-cell size), with the project's build and its default allocator; per
mesh: cells, steps, the solver's CPU seconds, CPU per step and us per cell-step.
A straight line through CPU per step against cells separates what a step costs
whatever the mesh (the fixed part: the hundreds of field operations, boundary
updates, allocations and dictionary look-ups of a twoPhaseEulerFoam step, each
paid once per step) from what each cell adds.

    .venv/bin/python validation/cell_step_cost.py [-j 2] [--work runs/cellcost]
        [--end-time 0.15] [--report-only]

Writes validation/cost/cell_step_cost.{csv,md,png}.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np

from hopperfoam import batch, records, stability, tables
from hopperfoam.layout import RESULTS_JSON
from hopperfoam.scene import compose

HERE = Path(__file__).resolve().parent
TARGET_US = 8.0
"""The issue's bar for the cost of a cell-step."""
MESHES: dict[str, dict] = {
    "smoke": {"level": "smoke"},
    "coarse": {"level": "coarse"},
    "medium": {"level": "medium"},
    "fine": {"level": "fine"},
    "fine07": {"level": "fine07"},
    "fine05": {"level": "fine05"},
    "fine05_Rs16": {"level": "fine05", "max_cell_over_Rs": 0.0625},
    "fine05_Rs32": {"level": "fine05", "max_cell_over_Rs": 0.03125},
}
"""Mesh name -> its numerics fields (the level an option, the rest --set overrides, as
`hopperfoam all --level L --set numerics.F=V` gave them).  The last two keep the 0.5 d
orifice cells (so the same time step) and shrink the largest cell from Rs/8 to Rs/16 and
Rs/32."""
FIELDS = ["mesh", "cells", "time_steps", "sim_time_s", "cpu_time_s", "ms_per_step",
          "us_per_cell_step", "fit_us_per_cell_step", "allocator"]


def case_dir(work: Path, name: str) -> Path:
    return work / f"alpha90_{name}"


def case_of(work: Path, name: str, end_time_s: float) -> batch.Case:
    """The flat silo from the fill on mesh ``name``: a short run, no steady stop
    (stability.common_sets), the literature defaults."""
    numerics = dict(MESHES[name])
    level = numerics.pop("level")
    sets = stability.common_sets(end_time_s)
    if numerics:
        sets["numerics"] = numerics
    scene, parameters = compose(options={"geometry": {"alpha_deg": 90.0},
                                         "numerics": {"level": level}}, sets=sets)
    return batch.case_of(work, case_dir(work, name).name, scene, parameters, from_fill=True)


def run(work: Path, end_time_s: float, jobs: int) -> None:
    cases = [case_of(work, n, end_time_s) for n in MESHES]
    batch.run_cases(batch.unfinished(cases), jobs, resume=True)


def rows_of(work: Path) -> list[dict]:
    rows = []
    for name in MESHES:
        p = case_dir(work, name) / RESULTS_JSON
        if not p.exists():
            continue
        r = json.loads(p.read_text())
        cells, steps, cpu = r["cells"], r["time_steps"], r["cpu_time_s"]
        rows.append({"mesh": name, "cells": cells, "time_steps": steps,
                     "sim_time_s": r["sim_time_s"], "cpu_time_s": cpu,
                     "ms_per_step": 1e3 * cpu / steps,
                     "us_per_cell_step": 1e6 * cpu / (cells * steps),
                     "allocator": r.get("allocator", "glibc")})
    return rows


def fit(rows: list[dict]) -> tuple[float, float]:
    """(fixed ms per step, us per cell per step): least squares of ms/step on cells."""
    n = np.array([r["cells"] for r in rows], float)
    ms = np.array([r["ms_per_step"] for r in rows])
    b, a = np.polyfit(n, ms, 1)
    return float(a), float(1e3 * b)


def write(rows: list[dict], out: Path, command: str, end_time_s: float) -> None:
    a_ms, b_us = fit(rows)
    for r in rows:
        r["fit_us_per_cell_step"] = 1e3 * a_ms / r["cells"] + b_us
    tables.write_csv(rows, out, FIELDS)
    fine = next((r for r in rows if r["mesh"] == "fine"), None)
    reach = (f"{1e3 * a_ms / (TARGET_US - b_us):.0f} cells" if b_us < TARGET_US
             else "no mesh (the per-cell part alone is above it)")
    lines = ["# What a cell-step costs against the number of cells (issue 17)", "",
             f"Made by `{command}`: the flat silo from the fill, {end_time_s:g} s of simulated "
             "time on each mesh, no steady stop; CPU = the solver's ExecutionTime (one core); "
             f"allocator {', '.join(sorted({r['allocator'] for r in rows}))}.", "",
             "| mesh | cells | steps | CPU (s) | ms per step | us per cell-step | "
             "fit (us) |", "|---|---|---|---|---|---|---|",
             *(f"| {r['mesh']} | {r['cells']} | {r['time_steps']} | {r['cpu_time_s']:.1f} | "
               f"{r['ms_per_step']:.2f} | {r['us_per_cell_step']:.1f} | "
               f"{r['fit_us_per_cell_step']:.1f} |" for r in rows), "",
             f"Straight line: CPU per step = {a_ms:.2f} ms + {b_us:.2f} us x cells.  The fixed "
             f"part is what a step costs before its first cell: at the default level "
             + (f"({fine['cells']} cells) it is {100 * a_ms / fine['ms_per_step']:.0f} % of "
                f"the step. " if fine else "")
             + f"{TARGET_US:g} us per cell-step needs {reach}."]
    out.with_suffix(".md").write_text("\n".join(lines) + "\n")
    _plot(rows, a_ms, b_us, out.with_suffix(".png"))


def _plot(rows: list[dict], a_ms: float, b_us: float, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    n = np.array([r["cells"] for r in rows], float)
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    ax.plot(n, [r["us_per_cell_step"] for r in rows], "o", label="measured")
    for r in rows:
        ax.annotate(r["mesh"], (r["cells"], r["us_per_cell_step"]), fontsize=7,
                    xytext=(3, 3), textcoords="offset points")
    grid = np.geomspace(n.min() / 1.5, max(n.max(), 1e3 * a_ms / max(TARGET_US - b_us, 1e-3))
                        * 1.5 if b_us < TARGET_US else n.max() * 3, 200)
    ax.plot(grid, 1e3 * a_ms / grid + b_us, "-",
            label=f"{a_ms:.1f} ms/step fixed + {b_us:.1f} us/cell")
    ax.axhline(TARGET_US, ls="--", c="k", lw=0.8, label=f"{TARGET_US:g} us (issue 17)")
    ax.set_xscale("log")
    ax.set_xlabel("cells")
    ax.set_ylabel("CPU per cell and time step (us)")
    ax.set_title("Flat silo, twoPhaseEulerFoam step cost against mesh size")
    ax.legend(fontsize=8)
    records.save_figure(fig, path)


def main() -> int:
    ap = batch.driver_parser(__doc__, work="runs/cellcost")
    ap.add_argument("--end-time", type=float, default=0.15, help="simulated seconds per mesh")
    ap.add_argument("--out", type=Path, default=HERE / "cost" / "cell_step_cost.csv")
    args = ap.parse_args()
    if not args.report_only:
        run(args.work, args.end_time, args.jobs)
    rows = rows_of(args.work)
    if len(rows) < 2:
        print(f"error: fewer than two finished meshes under {args.work}: run without "
              "--report-only first", file=sys.stderr)
        return 2
    write(rows, args.out, ".venv/bin/python validation/cell_step_cost.py "
          + " ".join(sys.argv[1:]), args.end_time)
    print(args.out.with_suffix(".md").read_text())
    return 0


if __name__ == "__main__":
    sys.exit(main())

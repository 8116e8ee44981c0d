# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""MPI scaling: a case on 1 and on 2 ranks (issue 20).

The flat silo from the fill, the same stretch of simulated time, no steady stop,
on a wedge (the default fine level) and in full 3D (coarse), each at 1 and 2 MPI
ranks (decomposePar's ``simple`` method of the case template: slabs along z with
equal cell counts, ``n (1 1 N)``), one case at a time on an otherwise idle
machine.  Per run: cells, cells per rank, time steps, the solver's wall time
(its log's last ClockTime) and CPU (ExecutionTime x ranks), speed-up and parallel
efficiency against the 1-rank run, and us per cell-step.  The two runs of a pair
take the same steps (the same mesh, the same Courant limits): speed-up is the
ratio of their wall times.

    .venv/bin/python validation/mpi_scaling.py [--work runs/mpi] [--report-only]

Writes validation/cost/mpi_scaling.{csv,md}.
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

from hopperfoam import batch, series, stability, tables
from hopperfoam.layout import RESULTS_JSON, SOLVER_LOG
from hopperfoam.records import read_json
from hopperfoam.scene import compose

HERE = Path(__file__).resolve().parent
MESHES: dict[str, tuple[dict, float]] = {
    "wedge_fine": ({"level": "fine"}, 0.4),
    "3d_coarse": ({"level": "coarse", "mesh_3d": True, "mesher": "quads"}, 0.2),
}
"""Mesh -> (its numerics options, simulated seconds of each run)."""
RANKS = (1, 2)
FIELDS = ["mesh", "ranks", "cells", "cells_per_rank", "time_steps", "sim_time_s",
          "wall_time_s", "cpu_time_s", "speed_up", "efficiency", "us_per_cell_step"]


def name(mesh: str, ranks: int) -> str:
    return f"alpha90_{mesh}_np{ranks}"


def case_of(work: Path, mesh: str, ranks: int) -> batch.Case:
    numerics, end_time_s = MESHES[mesh]
    scene, parameters = compose(
        options={"geometry": {"alpha_deg": 90.0}, "numerics": dict(numerics),
                 "run": {"n_procs": ranks}},
        sets=stability.common_sets(end_time_s))
    return batch.case_of(work, name(mesh, ranks), scene, parameters, from_fill=True)


def rows_of(work: Path) -> list[dict]:
    rows = []
    for mesh in MESHES:
        base = None
        for ranks in RANKS:
            case = work / name(mesh, ranks)
            if not (case / RESULTS_JSON).exists():
                continue
            r = read_json(case / RESULTS_JSON)
            log = series.log_summary((case / SOLVER_LOG).read_text(errors="replace"))
            row = {"mesh": mesh, "ranks": ranks, "cells": r["cells"],
                   "cells_per_rank": r["cells"] // ranks, "time_steps": log.time_steps,
                   "sim_time_s": log.sim_time_s, "wall_time_s": log.clock_time_s,
                   "cpu_time_s": log.execution_time_s * ranks,
                   "us_per_cell_step": 1e6 * log.clock_time_s * ranks
                   / (r["cells"] * log.time_steps)}
            base = base or row
            row["speed_up"] = base["wall_time_s"] / row["wall_time_s"]
            row["efficiency"] = row["speed_up"] / (ranks / base["ranks"])
            rows.append(row)
    return rows


def write(rows: list[dict], out: Path, command: str) -> None:
    tables.write_csv(rows, out, FIELDS)
    lines = ["# MPI scaling: 1 and 2 ranks (issue 20)", "",
             f"Made by `{command}` on this machine ({os.cpu_count()} cores, one run at a "
             "time): the flat silo from the fill, no steady stop; decomposePar `simple`, "
             "slabs along z with equal cell counts (`n (1 1 N)`); wall = the solver log's "
             "ClockTime, CPU = ExecutionTime x ranks; us per cell-step counts every rank's "
             "wall time (cost on N cores).", "",
             "| mesh | ranks | cells | cells per rank | steps | simulated (s) | wall (s) | "
             "CPU (s) | speed-up | efficiency | us per cell-step (x ranks) |",
             "|---|---|---|---|---|---|---|---|---|---|---|",
             *(f"| {r['mesh']} | {r['ranks']} | {r['cells']} | {r['cells_per_rank']} | "
               f"{r['time_steps']} | {r['sim_time_s']:.3g} | {r['wall_time_s']:.0f} | "
               f"{r['cpu_time_s']:.0f} | {r['speed_up']:.2f} | {r['efficiency']:.2f} | "
               f"{r['us_per_cell_step']:.1f} |" for r in rows), ""]
    pairs = [r for r in rows if r["ranks"] > 1]
    if pairs:
        lines += ["Parallel efficiency against cells per rank: "
                  + "; ".join(f"{r['cells_per_rank']} cells a rank ({r['mesh']}): "
                              f"{r['efficiency']:.2f}" for r in pairs) + ".", "",
                  "Guidance for a bigger machine (from these two points, 2 ranks; more ranks "
                  "add interfaces, so take it as an upper bound): a rank needs of the order of "
                  "10 000 cells to stay near 85 % efficient; a wedge case (1000-2000 cells at the "
                  "fine level) is best run on one core, its angles as separate tasks "
                  "(`hopperfoam sweep --scheduler slurm`, one task a case), and MPI kept for "
                  "3D cases (20 000-100 000 cells at smoke-coarse: 2-8 ranks).", ""]
    out.with_suffix(".md").write_text("\n".join(lines))


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--work", type=Path, default=Path("runs/mpi"))
    ap.add_argument("--out", type=Path, default=HERE / "cost" / "mpi_scaling.csv")
    ap.add_argument("--meshes", nargs="+", default=list(MESHES), choices=list(MESHES))
    ap.add_argument("--report-only", action="store_true")
    args = ap.parse_args()
    if not args.report_only:
        cases = [case_of(args.work, m, n) for m in args.meshes for n in RANKS]
        batch.run_cases(batch.unfinished(cases), 1, resume=True)  # one at a time: a clean clock
    rows = rows_of(args.work)
    runs = [a for a in sys.argv[1:] if a != "--report-only"]  # the command that ran them
    write(rows, args.out, ".venv/bin/python validation/mpi_scaling.py " + " ".join(runs))
    print(args.out.with_suffix(".md").read_text())
    return 0


if __name__ == "__main__":
    sys.exit(main())

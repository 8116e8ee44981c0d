# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""Built-in (v1912) against the project's kinetic-theory models (issue 7), side by side.

The flat silo (90 deg) and a steep hopper (30 deg), each with
  - v1912:        kineticTheory (e_eff everywhere), SinclairJackson g0,
                  JohnsonJacksonSchaeffer (constant Fr = 0.06 Pa);
  - project:      ChialvoSundaresanKineticTheory (e_eff in the dissipation
                  only), ChialvoSundaresan g0, JohnsonJacksonFrPhi (Fr = 0.1 phi Pa,
                  Schaeffer viscosity)  [the default];
  - project mu(I): the same with the mu(I) frictional viscosity.
Per run: W, W_err, gamma, a, b, phi_c, cells, steps, CPU time.  Writes
validation/archive/models.{csv,md}.  Resumable: finished runs are kept.

    .venv/bin/python validation/models.py [--alphas 90 30] [--level coarse] [-j 2]
"""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path

from hopperfoam import batch, box, tables
from hopperfoam.layout import RESULTS_JSON, VERDICT_JSON
from hopperfoam.scene import compose, six_digits

HERE = Path(__file__).resolve().parent
SETS = {
    "v1912": box.BUILTIN,
    "project": {},
    "project_muI": {"frictional_viscosity": "muI"},
}
FIELDS = ["alpha_deg", "models", "level", "status", "cells", "time_steps", "sim_time_s",
          "cpu_time_s", "cost_us_per_cell_step", "W_g_s", "W_err_g_s", "gamma_integral", "a", "b",
          "phi_c", "phi_bulk", "v_c_m_s", "W_eq7_over_measured", "commit"]


def name(alpha: float, models: str, level: str) -> str:
    return f"alpha{alpha:g}_{models}_{level}"


def case_of(work: Path, alpha: float, models: str, level: str) -> batch.Case:
    """The model set ``models`` (its granular fields over the defaults) at ``alpha``."""
    scene, parameters = compose(options={"geometry": {"alpha_deg": alpha},
                                         "numerics": {"level": level}},
                                sets={"granular": six_digits(SETS[models])})
    return batch.case_of(work, name(alpha, models, level), scene, parameters)


def run(alphas, level: str, work: Path, jobs: int) -> None:
    cases = [case_of(work, a, models, level) for a in alphas for models in SETS]
    batch.run_cases(batch.unfinished(cases), jobs, resume=True)


def rows_of(alphas, level: str, work: Path) -> list[dict]:
    rows = []
    for a in alphas:
        for models in SETS:
            p = work / name(a, models, level) / RESULTS_JSON
            r = json.loads(p.read_text()) if p.exists() else {}
            verdict = p.with_name(VERDICT_JSON)
            why = (json.loads(verdict.read_text()).get("verdict", "") + " at t = "
                   + f"{json.loads(verdict.read_text()).get('time_s', math.nan):.3g} s"
                   if not r and verdict.exists() else "")
            cells, steps = r.get("cells", 0), r.get("time_steps", 0)
            rows.append({
                "alpha_deg": a, "models": models, "level": level,
                "status": "done" if r else f"failed {why}".strip(), "cells": cells,
                "time_steps": steps,
                "sim_time_s": r.get("sim_time_s", math.nan),
                "cpu_time_s": r.get("cpu_time_s", math.nan),
                "cost_us_per_cell_step": (1e6 * r["cpu_time_s"] / (cells * steps)
                                          if r and cells and steps else math.nan),
                **{k: r.get(k, math.nan) for k in ("W_g_s", "W_err_g_s", "gamma_integral", "a",
                                                   "b", "phi_c", "phi_bulk", "v_c_m_s",
                                                   "W_eq7_over_measured")},
                "commit": r.get("commit", "")})
    return rows


def write(rows: list[dict], out: Path, command: str) -> None:
    tables.write_csv(rows, out, FIELDS)
    lines = ["# Built-in against the project's kinetic-theory models", "",
             f"Made by `{command}`.  CPU = the solver's ExecutionTime (one core).  "
             "v1912 = kineticTheory + SinclairJackson + JohnsonJacksonSchaeffer (Fr 0.06 Pa); "
             "project = ChialvoSundaresanKineticTheory + ChialvoSundaresan g0 + "
             "JohnsonJacksonFrPhi (Fr0 0.1 Pa, Schaeffer); project_muI = the same with "
             "the mu(I) viscosity (mu_s 0.365, slope 0.827).", "",
             "| alpha | models | W (g/s) | W / W(v1912) | gamma | a | b | phi_c | phi_bulk | "
             "cells | steps | CPU (s) | us/cell-step |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    base = {r["alpha_deg"]: r["W_g_s"] for r in rows if r["models"] == "v1912"}
    for r in rows:
        ratio = r["W_g_s"] / base.get(r["alpha_deg"], math.nan)
        if r["status"] != "done":
            lines.append(f"| {r['alpha_deg']:g} | {r['models']} | {r['status']} |"
                         + " |" * 10)
            continue
        lines.append(
            f"| {r['alpha_deg']:g} | {r['models']} | {r['W_g_s']:.1f} +- {r['W_err_g_s']:.1f} | "
            f"{ratio:.3f} | {r['gamma_integral']:.3f} | {r['a']:.3f} | {r['b']:.3f} | "
            f"{r['phi_c']:.3f} | {r['phi_bulk']:.3f} | {r['cells']} | {r['time_steps']} | "
            f"{r['cpu_time_s']:.0f} | "
            f"{r['cost_us_per_cell_step']:.1f} |")
    out.with_suffix(".md").write_text("\n".join(lines) + "\n")


def main() -> int:
    ap = batch.driver_parser(__doc__, work="runs/models", alphas=[90, 30], level="coarse",
                             out=HERE / "archive" / "models.csv")
    ap.add_argument("--sets", nargs="+", default=list(SETS), choices=list(SETS))
    args = ap.parse_args()
    for name in set(SETS) - set(args.sets):
        del SETS[name]
    if not args.report_only:
        run(args.alphas, args.level, args.work, args.jobs)
    rows = rows_of(args.alphas, args.level, args.work)
    write(rows, args.out, ".venv/bin/python validation/models.py " + " ".join(sys.argv[1:]))
    print(args.out.with_suffix(".md").read_text())
    return 0


if __name__ == "__main__":
    sys.exit(main())

# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""Error against run time: a ladder of mesh levels and Courant limits per angle.

For each angle: coarse, medium and fine meshes (the cell size at the orifice
2, 1.4 and 1 particle diameters: each step refines by sqrt 2) at maxCo = 0.3,
and the middle (medium) mesh again at maxCo = 0.15.  A two-fluid model
averages over grains, so the ladder stops at 1 d; the subgrain rungs (0.7 and 0.5 d,
``--subgrain``) are a check beyond the model's validity, not a reference.
Per run: cells, time steps, simulated time to the steady window, wall time,
cost per cell-step, W, W_err, gamma, a, b.  Reference per angle: the
Richardson extrapolation of the three valid meshes where they converge
monotonically (with the observed order), else the finest mesh (the table says
which).  Writes validation/convergence/error_vs_runtime.{csv,md,png}.

    .venv/bin/python validation/error_vs_runtime.py [--alphas 90 60 30 10] [-j 2] [--subgrain]
"""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path

from hopperfoam import batch, records, tables
from hopperfoam.layout import RESULTS_JSON
from hopperfoam.scene import compose, parse_sets, six_digits

HERE = Path(__file__).resolve().parent
LADDER = [("coarse", 0.3), ("medium", 0.3), ("fine", 0.3), ("medium", 0.15)]
DT_RUNG = ("medium", 0.15)
"""The time-step rung: the middle mesh at half the Courant limits."""
MESHES = ("coarse", "medium", "fine")
"""The valid meshes (cells >= 1 d), coarsest first."""
REFINEMENT = 2.0 ** 0.5
"""Ratio of the orifice cell sizes of neighbouring meshes (2, 1.4, 1 d)."""
SUBGRAIN = [("fine07", 0.3), ("fine05", 0.3)]
"""Beyond the model's validity (0.7 and 0.5 d): shown where they were run
(--subgrain), never the reference."""
FIELDS = ["alpha_deg", "level", "max_co", "status", "cells", "time_steps", "t_steady_start_s",
          "t_steady_end_s", "sim_time_s", "wall_time_s", "cpu_time_s", "cost_us_per_cell_step",
          "W_g_s", "W_err_g_s", "W_ref_g_s", "rel_error", "reference", "observed_order",
          "gamma_integral", "a", "b", "commit"]


def name(alpha: float, level: str, co: float) -> str:
    return f"alpha{alpha:g}_{level}_co{co:g}"


def case_of(work: Path, alpha: float, level: str, co: float,
            sets: dict[str, dict] | None = None) -> batch.Case:
    """The rung (level, maxCo) at ``alpha``; ``sets``: overrides of every rung, over
    the rung's own."""
    num: dict = {"max_co": co, "max_alpha_co": co}
    layer: dict[str, dict] = {"numerics": six_digits(num)}
    for group, values in (sets or {}).items():
        layer.setdefault(group, {}).update(values)
    scene, parameters = compose(options={"geometry": {"alpha_deg": alpha},
                                         "numerics": {"level": level}}, sets=layer)
    return batch.case_of(work, name(alpha, level, co), scene, parameters)


def run(alphas, work: Path, jobs: int, subgrain: bool = False,
        sets: dict[str, dict] | None = None, skip_dt: bool = False) -> list[batch.Case]:
    rungs = [r for r in LADDER if not (skip_dt and r == DT_RUNG)] + (SUBGRAIN if subgrain else [])
    cases = [case_of(work, a, level, co, sets) for a in alphas for level, co in rungs]
    # resumable: finished rungs are kept
    batch.run_cases(batch.unfinished(cases), jobs, resume=True)
    return cases


def rows_of(alphas, work: Path) -> list[dict]:
    rows = []
    for a in alphas:
        by = {}
        ran = lambda rung, a=a: (work / name(a, *rung) / RESULTS_JSON).exists()  # noqa: E731
        rungs = [r for r in LADDER if r != DT_RUNG or ran(r)] + [r for r in SUBGRAIN if ran(r)]
        for level, co in rungs:
            p = work / name(a, level, co) / RESULTS_JSON
            r = json.loads(p.read_text()) if p.exists() else {}
            steps, cells = r.get("time_steps", 0), r.get("cells", 0)
            row = {"alpha_deg": a, "level": level, "max_co": co,
                   "status": "done" if r else "failed", "cells": cells, "time_steps": steps,
                   "t_steady_start_s": (r.get("steady_window_s") or [math.nan])[0],
                   "t_steady_end_s": (r.get("steady_window_s") or [math.nan, math.nan])[-1],
                   "sim_time_s": r.get("sim_time_s", math.nan),
                   "wall_time_s": r.get("wall_time_s", math.nan),
                   "cpu_time_s": r.get("cpu_time_s", math.nan),
                   "cost_us_per_cell_step": (1e6 * r["cpu_time_s"] / (cells * steps)
                                             if r and cells and steps else math.nan),
                   "W_g_s": r.get("W_g_s", math.nan), "W_err_g_s": r.get("W_err_g_s", math.nan),
                   **{k: r.get(k, math.nan) for k in ("gamma_integral", "a", "b")},
                   "commit": r.get("commit", "")}
            by[(level, co)] = row
            rows.append(row)
        meshes = [lv for lv in MESHES
                  if (lv, 0.3) in by and math.isfinite(by[(lv, 0.3)]["W_g_s"])][-3:]
        if len(meshes) == 3:
            e2, e3 = (by[(lv, 0.3)]["W_err_g_s"] for lv in meshes[1:])
            ref, how, order = reference(*(by[(lv, 0.3)]["W_g_s"] for lv in meshes),
                                        err23=2.0 * math.hypot(e2, e3))
        else:  # a mesh failed: the finest that finished, said so
            ref = by[(meshes[-1], 0.3)]["W_g_s"] if meshes else math.nan
            how, order = "finest finished mesh (a finer one failed)", math.nan
        how += f" from {', '.join(meshes)}"
        for row in by.values():
            row.update(W_ref_g_s=ref, reference=how, observed_order=order,
                       rel_error=abs(row["W_g_s"] - ref) / ref if math.isfinite(ref) else math.nan)
    return rows


def reference(W1: float, W2: float, W3: float, err23: float = 0.0) -> tuple[float, str, float]:
    """(W_ref, how, observed order) from three meshes refined by REFINEMENT each
    step (W1 coarsest).  Richardson where the differences shrink with one sign; the
    finest mesh where its change from the second is within ``err23`` (twice the
    combined statistical error of the two)."""
    if not all(math.isfinite(w) for w in (W1, W2, W3)):
        return (W3 if math.isfinite(W3) else math.nan), "finest available", math.nan
    d12, d23 = W2 - W1, W3 - W2
    if abs(d23) <= err23:
        return W3, "finest mesh (converged within the statistical error)", math.nan
    if d23 == 0:
        return W3, "converged (medium = coarse)", math.inf
    ratio = d12 / d23
    if ratio > 1.0:  # monotone and converging
        p = math.log(ratio) / math.log(REFINEMENT)
        return W3 + d23 / (REFINEMENT**p - 1.0), "Richardson (monotone)", p
    kind = "oscillatory" if ratio < 0 else "monotone but not converging"
    return W3, f"medium mesh ({kind}: no extrapolation)", math.nan


def write(rows: list[dict], out: Path, command: str) -> None:
    tables.write_csv(rows, out, FIELDS)
    lines = ["# Error against run time", "",
             f"Made by `{command}`.  Cost = the solver's CPU time (OpenFOAM's "
             "ExecutionTime, one core per run; other jobs on the machine do not inflate it); "
             "wall time as it was.  Error = |W - W_ref| / W_ref.", "",
             "| alpha | level | maxCo | cells | steps | window (s) | CPU (s) | wall (s) | "
             "us/cell-step | W (g/s) | error | reference | gamma | a | b |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(
            f"| {r['alpha_deg']:g} | {r['level']} | {r['max_co']:g} | {r['cells']} | "
            f"{r['time_steps']} | {r['t_steady_start_s']:.2f}-{r['t_steady_end_s']:.2f} | "
            f"{r['cpu_time_s']:.0f} | {r['wall_time_s']:.0f} | "
            f"{r['cost_us_per_cell_step']:.1f} | "
            f"{r['W_g_s']:.1f} +- {r['W_err_g_s']:.1f} | {100 * r['rel_error']:.1f} % | "
            f"{r['W_ref_g_s']:.1f} ({r['reference']}, p = {r['observed_order']:.2f}) | "
            f"{r['gamma_integral']:.3f} | {r['a']:.3f} | {r['b']:.3f} |")
    lines += ["", "Cheapest setting within 5 % / 2 % of its angle's reference (rungs on the "
              "reference's own mesh measure only the time-step error and do not count):", ""]
    for a in sorted({r["alpha_deg"] for r in rows}, reverse=True):
        ref_levels = {r["level"] for r in rows if r["alpha_deg"] == a and _is_reference(r)}
        # on the reference's own mesh only the time-step error is measured
        mine = [r for r in rows if r["alpha_deg"] == a and math.isfinite(r["rel_error"])
                and r["level"] not in ref_levels]
        found = []
        for tol in (0.05, 0.02):
            ok = sorted((r for r in mine if r["rel_error"] <= tol), key=lambda r: r["cpu_time_s"])
            found.append(f"within {100 * tol:g} %: " + (
                f"{ok[0]['level']}, maxCo {ok[0]['max_co']:g} ({ok[0]['cpu_time_s']:.0f} s CPU, "
                f"{100 * ok[0]['rel_error']:.1f} %)" if ok else "none measured"))
        lines.append(f"- {a:g} deg: " + "; ".join(found))
    lines += ["", "Cheapest setting within 5 % / 2 % at every angle where its error is measured "
              "(the sweep's default is the one within 5 %):", ""]
    measured = [r for r in rows if math.isfinite(r["rel_error"]) and r["level"] not in
                {q["level"] for q in rows if q["alpha_deg"] == r["alpha_deg"] and _is_reference(q)}]
    for tol in (0.05, 0.02):
        ok = {}
        for key in LADDER:
            mine = [r for r in measured if (r["level"], r["max_co"]) == key]
            if mine and all(r["rel_error"] <= tol for r in mine):
                ok[key] = mine
        best = min(ok, key=lambda k: sum(r["cpu_time_s"] for r in ok[k]) / len(ok[k])) if ok else None
        lines.append(f"- within {100 * tol:g} %: " + (
            f"{best[0]}, maxCo {best[1]:g}: " + ", ".join(
                f"{r['alpha_deg']:g} deg {100 * r['rel_error']:.1f} %" for r in ok[best])
            if best else "none"))
    out.with_suffix(".md").write_text("\n".join(lines) + "\n")
    plot(rows, out.with_suffix(".png"))


def _is_reference(r: dict) -> bool:
    """The rung whose W is the reference itself (not an extrapolation)."""
    return r["W_g_s"] == r["W_ref_g_s"]


def plot(rows: list[dict], path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 5))
    marks = {("coarse", 0.3): "s", ("medium", 0.3): "^", ("fine", 0.3): "v",
             ("medium", 0.15): "D", ("fine07", 0.3): "+", ("fine05", 0.3): "x"}
    for i, a in enumerate(sorted({r["alpha_deg"] for r in rows})):
        mine = [r for r in rows if r["alpha_deg"] == a and math.isfinite(r["rel_error"])
                and r["rel_error"] > 0]
        mine.sort(key=lambda r: r["cpu_time_s"])
        ax.plot([r["cpu_time_s"] for r in mine], [r["rel_error"] for r in mine], "-",
                color=f"C{i}", lw=0.8)
        ref_levels = {r["level"] for r in rows if r["alpha_deg"] == a and _is_reference(r)}
        for r in mine:
            ax.plot(r["cpu_time_s"], r["rel_error"], marks[(r["level"], r["max_co"])],
                    color=f"C{i}", label=f"{a:g} deg" if r is mine[0] else None,
                    mfc="none" if r["level"] in ref_levels else f"C{i}")
    ax.axhline(0.05, color="0.6", ls=":")
    ax.axhline(0.02, color="0.6", ls="--")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("solver CPU time [s] (one core)")
    ax.set_ylabel("|W - W_ref| / W_ref")
    ax.set_title("s coarse 2 d, ^ medium 1.4 d, v fine 1 d (maxCo 0.3); D medium maxCo 0.15;\n"
                 "+ 0.7 d, x 0.5 d (sub-grain); "
                 "hollow: on the reference's own mesh (time-step error only)", fontsize=9)
    ax.legend(fontsize=8)
    records.save_figure(fig, path)


def main() -> int:
    ap = batch.driver_parser(__doc__, work="runs/error_vs_runtime", alphas=[90, 60, 30, 10],
                             out=HERE / "convergence" / "error_vs_runtime.csv")
    ap.add_argument("--subgrain", action="store_true",
                    help="also the 0.7 and 0.5 d rungs (beyond the model's validity; never the "
                         "reference)")
    ap.add_argument("--set", action="append", default=[], metavar="GROUP.FIELD=VALUE",
                    help="scene override of every rung (e.g. a model variant)")
    ap.add_argument("--skip-dt", action="store_true",
                    help="leave out the time-step rung (medium at maxCo 0.15) where not yet run")
    args = ap.parse_args()
    if not args.report_only:
        run(args.alphas, args.work, args.jobs, args.subgrain, parse_sets(args.set),
            args.skip_dt)
    rows = rows_of(args.alphas, args.work)
    write(rows, args.out, ".venv/bin/python validation/error_vs_runtime.py " + " ".join(sys.argv[1:]))
    print(args.out.with_suffix(".md").read_text())
    return 0


if __name__ == "__main__":
    sys.exit(main())

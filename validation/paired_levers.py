# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""Numerical levers judged by paired runs (issue 29): each lever and the unchanged
scene start from the same developed state and are averaged over the same window.

At 10 and 60 deg W(t) is not stationary on the scale of a run: the 10 deg cone
pulses (period ~0.75 s, +-30 %), the 60 deg funnel flow wanders by +-4 % over
seconds, so a run from the fill has a statistical error of 1.5 % of W, three
times the answer's 0.5 % budget, and two such runs cannot tell a 0.5 % lever.
Started from one state (run.start_from: the same mapped fields) and averaged
over one fixed window, the lever's run and the baseline's share their slow
motion while they stay close, and their difference is the lever's.  How far
that holds is measured, not assumed: the pair's difference is given with the
batch-means error of the difference series (10 batches of the window), beside
each run's own error.

CPU is the solver's ExecutionTime over the same simulated time, so its ratio is
the lever's per-step and step-count saving together (the stop rule is judged
apart, validation/stop_rule.py).

    .venv/bin/python validation/paired_levers.py --alphas 10 60 --lever cheap \\
        numerics.sn_grad=auto numerics.theta_tolerance=1e-8 numerics.theta_rel_tol=0.01
"""

from __future__ import annotations

import math
import shlex
import sys
from pathlib import Path

import numpy as np

from hopperfoam import batch, records
from hopperfoam.analysis import batch_means, cumulative
from hopperfoam.folder import read_run
from hopperfoam.layout import RUN_JSON, W_CSV
from hopperfoam.scene import compose, parse_sets

HERE = Path(__file__).resolve().parent
BUDGET = 0.005
BASELINE = "baseline"
FIELDS = ["alpha_deg", "lever", "sets", "cpu_s", "steps", "cpu_ratio", "W_g_s", "W_err_g_s",
          "dW_rel", "dW_err_rel", "within_budget", "status"]
N_BATCHES = 10


def fixed_window(case: Path, t0: float, t1: float) -> tuple[np.ndarray, np.ndarray] | None:
    """W on a uniform grid over [t0, t1] (from the case's W(t), one row a step)."""
    p = case / W_CSV
    if not p.exists():
        return None
    d = np.genfromtxt(p, delimiter=",", names=True)
    t, W = np.asarray(d["t_s"]), np.asarray(d["W_kg_s"])
    if t[-1] < t1 * (1 - 1e-6):
        return None
    grid = np.linspace(t0, t1, 2001)
    # the mass discharged (each step's rate over its step, as analysis averages W)
    return grid, np.interp(grid, t, cumulative(t, W))


def batch_mean_and_error(grid: np.ndarray, mass: np.ndarray) -> tuple[float, float]:
    """The window's mean rate and the batch-means standard error of it."""
    rates = batch_means(grid, mass, float(grid[0]), float(grid[-1]), N_BATCHES)
    return float((mass[-1] - mass[0]) / (grid[-1] - grid[0])), float(
        rates.std(ddof=1) / math.sqrt(N_BATCHES))


def case_of(work: Path, alpha: float, level: str, lever: str, items: list[str],
            start: str, end_s: float) -> batch.Case:
    sets = [f"run.start_from={start.format(alpha=alpha)}", "run.stop_when_steady=false",
            f"run.end_time_s={end_s:g}", "run.start_from_other_model=true", *items]
    scene, params = compose(options={"geometry": {"alpha_deg": alpha},
                                     "numerics": {"level": level}}, sets=parse_sets(sets))
    return batch.case_of(work, scene.case_name(label=lever), scene, params)


def rows_of(cases: dict, levers: dict, t0: float, t1: float) -> list[dict]:
    rows = []
    for (alpha, lever), c in cases.items():
        base = cases[alpha, BASELINE]
        run, brun = (read_run(x.path) if (x.path / RUN_JSON).exists() else {}
                     for x in (c, base))
        mine, theirs = fixed_window(c.path, t0, t1), fixed_window(base.path, t0, t1)
        row = {"alpha_deg": alpha, "lever": lever, "sets": " ".join(levers.get(lever, [])),
               "cpu_s": run.get("cpu_time_s", math.nan), "steps": run.get("time_steps", ""),
               "status": "done" if mine is not None else "not run"}
        row["cpu_ratio"] = (brun.get("cpu_time_s", math.nan) / row["cpu_s"]
                            if row["cpu_s"] else math.nan)
        if mine is None or theirs is None:
            rows.append({**row, "W_g_s": math.nan, "W_err_g_s": math.nan, "dW_rel": math.nan,
                         "dW_err_rel": math.nan, "within_budget": ""})
            continue
        W, err = batch_mean_and_error(*mine)
        W0, _ = batch_mean_and_error(*theirs)
        # the difference series: the pair's shared motion cancels in it
        dW, dErr = batch_mean_and_error(mine[0], mine[1] - theirs[1])
        rows.append({**row, "W_g_s": 1e3 * W, "W_err_g_s": 1e3 * err, "dW_rel": dW / W0,
                     "dW_err_rel": dErr / W0, "within_budget": abs(dW / W0) < BUDGET})
    return rows


def write(rows: list[dict], out: Path, command: str, t0: float, t1: float) -> None:
    records.write_csv(rows, out, FIELDS)
    lines = [
        "# Numerical levers by paired runs (issue 29)", "",
        f"Made by `{command}`.  Every run of an angle starts from the same developed state "
        f"and W is averaged over the same window, {t0:g}-{t1:g} s after the start; dW is "
        "the lever's W minus the baseline's, with the batch-means error of the difference "
        "series (what the pair shares cancels in it); each run's own batch-means error "
        f"beside its W.  Judged against the {100 * BUDGET:g} % budget.  CPU: the solver's "
        "ExecutionTime over the same simulated time.", "",
        "| alpha | lever | settings | CPU (s) | steps | CPU ratio | W (g/s) | dW | "
        "< 0.5 % |", "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        if r["status"] != "done":
            lines.append(f"| {r['alpha_deg']:g} | {r['lever']} | {r['sets']} | | | | "
                         f"{r['status']} | | |")
            continue
        lines.append(
            f"| {r['alpha_deg']:g} | {r['lever']} | {r['sets'] or '(unchanged)'} | "
            f"{r['cpu_s']:.0f} | {r['steps']} | {r['cpu_ratio']:.2f} | {r['W_g_s']:.2f} +- "
            f"{r['W_err_g_s']:.2f} | {100 * r['dW_rel']:+.2f} +- {100 * r['dW_err_rel']:.2f} % "
            f"| {r['within_budget']} |")
    out.with_suffix(".md").write_text("\n".join(lines) + "\n")


def main() -> int:
    ap = batch.driver_parser(__doc__, work="runs/paired_levers", alphas=[10, 60], level="fine")
    ap.add_argument("--lever", nargs="+", action="append", default=[],
                    metavar=("NAME", "GROUP.FIELD=VALUE"),
                    help="a named variant and its settings (repeat the option for more)")
    ap.add_argument("--start", default="runs/grid/alpha{alpha:g}_fine",
                    help="the finished case per angle whose state every run starts from")
    ap.add_argument("--end-time", type=float, default=1.5, help="simulated s of every run")
    ap.add_argument("--window", type=float, nargs=2, default=(0.3, 1.5), metavar=("T0", "T1"))
    ap.add_argument("--out", type=Path, default=HERE / "cost" / "paired_levers.csv")
    args = ap.parse_args()
    levers = {spec[0]: spec[1:] for spec in args.lever}
    cases = {}
    for a in args.alphas:
        for lever in [BASELINE, *levers]:
            cases[a, lever] = case_of(args.work, a, args.level, lever, levers.get(lever, []),
                                      args.start, args.end_time)
    if not args.report_only:
        batch.run_cases(batch.unfinished(list(cases.values())), args.jobs, resume=True)
    rows = rows_of(cases, levers, *args.window)
    command = ".venv/bin/python validation/paired_levers.py " + shlex.join(
        a for a in sys.argv[1:] if a != "--report-only")
    write(rows, args.out, command, *args.window)
    print(args.out.with_suffix(".md").read_text())
    return 0


if __name__ == "__main__":
    sys.exit(main())

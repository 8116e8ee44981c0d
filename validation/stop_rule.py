# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""The stop rule as a lever (issue 29): each rule replayed on finished runs.

A run stops at the first poll where its W(t) has a steady window (the rule of
hopperfoam.analysis: MSER-truncated start, a drift test, the window at least
``window_taus`` correlation times of W) at least ``min_window_s`` long whose
error is below ``rel_err`` x W.  Replayed here on the W(t) a finished case wrote
(one row per time step, so the steps to the stop are the rows), every
``POLL_S`` of simulated time, for the rule in force (1.5 s, 2 %) and for
rules set by a target error instead of a fixed length.  The stop's W is judged
against the case's own whole-run W (the best estimate this run has) and the
answer's 0.5 % budget; the steps saved are the CPU saved (a step's cost does not
depend on when the run stops).  A rule whose target the run does not reach
before its end says so: its run would have gone on, and what it would cost
is not measured here.

    .venv/bin/python validation/stop_rule.py runs/grid/alpha{10,30,60,90}_fine
"""

from __future__ import annotations

import math
import shlex
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from hopperfoam import batch, records
from hopperfoam.analysis import StopRule, steady_window, stop_window
from hopperfoam.folder import read_scene
from hopperfoam.layout import W_CSV

HERE = Path(__file__).resolve().parent
POLL_S = 0.02
"""How often the replay asks the rule (the run polls every 2 s of wall time,
some 0.01-0.03 s of simulated time at the default level)."""
BUDGET = 0.005
"""The answer's total uncertainty, a fraction of W (the DEVELOPERS' brief)."""


@dataclass(frozen=True)
class Rule:
    name: str
    min_window_s: float
    rel_err: float
    window_taus: float = 10.0
    drift_tol: float | None = None
    """Drift allowed across the window, a fraction of W (None: the scene's, 1 %)."""
    short_window_s: float | None = None
    """With target_rel_err: the shorter way out of analysis.stop_window."""
    target_rel_err: float = 0.005


RULES = (
    Rule("the default: 1.5 s, 2 %", 1.5, 0.02),
    Rule("1.5 s, 2 % or 1.0 s, 0.5 % (steady_short_window_s 1)", 1.5, 0.02,
         short_window_s=1.0),
    Rule("0.5 s, 0.5 %", 0.5, 0.005),
    Rule("0.3 s, 0.5 %", 0.3, 0.005),
    Rule("0.3 s, 0.25 %", 0.3, 0.0025),
    Rule("1.0 s, 0.5 %", 1.0, 0.005),
    Rule("0.5 s, 0.5 %, drift 0.25 %", 0.5, 0.005, drift_tol=0.0025),
    Rule("0.3 s, 0.5 %, drift 0.25 %", 0.3, 0.005, drift_tol=0.0025),
)

FIELDS = ["case", "alpha_deg", "rule", "min_window_s", "rel_err", "stopped", "t_stop_s",
          "steps_stop", "steps_run", "step_ratio", "window", "W_g_s", "W_err_g_s",
          "W_run_g_s", "W_run_err_g_s", "dW_rel", "within_budget"]


def series_of(case: Path) -> tuple[np.ndarray, np.ndarray]:
    data = np.genfromtxt(case / W_CSV, delimiter=",", names=True)
    return np.asarray(data["t_s"]), np.asarray(data["W_kg_s"])


def replay(t: np.ndarray, W: np.ndarray, rule: Rule, drift_tol: float) -> tuple[int, object]:
    """(rows up to the stop, its window) for the first poll the rule stops at;
    (len(t), None) when it does not stop before the series ends."""
    polls = np.append(np.arange(t[0] + POLL_S, t[-1], POLL_S), t[-1])  # and the last row
    stop = StopRule(rule.min_window_s, rule.rel_err,
                    rule.short_window_s if rule.short_window_s is not None else rule.min_window_s,
                    rule.target_rel_err, drift_tol, rule.window_taus)
    for t_poll in polls:
        n = int(np.searchsorted(t, t_poll, side="right"))
        w, accepted = stop_window(t[:n], W[:n], stop)
        if accepted:
            return n, w
    return len(t), None


def rows_of(cases: list[Path]) -> list[dict]:
    rows = []
    for case in cases:
        scene = read_scene(case)
        t, W = series_of(case)
        rc = scene.run
        whole = steady_window(t, W, rc.min_window_s, drift_tol=rc.steady_drift_tol,
                              window_taus=rc.steady_window_taus)
        for rule in RULES:
            n, w = replay(t, W, rule, rule.drift_tol if rule.drift_tol is not None
                          else rc.steady_drift_tol)
            stopped = w is not None
            dW = (w.W_kg_s - whole.W_kg_s) / whole.W_kg_s if stopped else math.nan
            rows.append({
                "case": str(case), "alpha_deg": scene.geometry.alpha_deg, "rule": rule.name,
                "min_window_s": rule.min_window_s, "rel_err": rule.rel_err,
                "stopped": stopped, "t_stop_s": float(t[n - 1]), "steps_stop": n,
                "steps_run": len(t), "step_ratio": n / len(t),
                "window": f"{w.t_start_s:.2f}-{w.t_end_s:.2f}" if stopped else "",
                "W_g_s": 1e3 * w.W_kg_s if stopped else math.nan,
                "W_err_g_s": 1e3 * w.W_err_kg_s if stopped else math.nan,
                "W_run_g_s": 1e3 * whole.W_kg_s, "W_run_err_g_s": 1e3 * whole.W_err_kg_s,
                "dW_rel": dW, "within_budget": stopped and abs(dW) < BUDGET})
    return rows


def write(rows: list[dict], out: Path, command: str) -> None:
    records.write_csv(rows, out, FIELDS)
    lines = [
        "# The stop rule as a lever (issue 29)", "",
        f"Made by `{command}`: each rule replayed every {POLL_S:g} s of simulated time on "
        "the W(t) of a finished run (one row a time step), stopping at the first steady "
        "window (MSER start, drift test, >= 10 correlation times of W) at least the rule's "
        "length whose batch-means error is below the rule's target.  W at the stop against "
        f"the run's own whole-run W, judged against the {100 * BUDGET:g} % budget; steps: "
        "those to the stop over those the run took (the CPU saved, a step costing the same "
        "whenever the run stops).  'not reached': the rule would have run on past the "
        "series' end.", "",
        "| alpha | rule | stops at (s) | steps / run's | window (s) | W at the stop (g/s) | "
        "W of the run (g/s) | dW | < 0.5 % |",
        "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        if r["stopped"]:
            lines.append(
                f"| {r['alpha_deg']:g} | {r['rule']} | {r['t_stop_s']:.2f} | "
                f"{r['step_ratio']:.2f} | {r['window']} | {r['W_g_s']:.2f} +- "
                f"{r['W_err_g_s']:.2f} | {r['W_run_g_s']:.2f} +- {r['W_run_err_g_s']:.2f} | "
                f"{100 * r['dW_rel']:+.2f} % | {r['within_budget']} |")
        else:
            lines.append(
                f"| {r['alpha_deg']:g} | {r['rule']} | not reached by {r['t_stop_s']:.2f} | "
                f"> 1 | | | {r['W_run_g_s']:.2f} +- {r['W_run_err_g_s']:.2f} | | |")
    out.with_suffix(".md").write_text("\n".join(lines) + "\n")


def main() -> int:
    ap = batch.driver_parser(__doc__, jobs=False, report_only=False)
    ap.add_argument("cases", type=Path, nargs="+", help="finished cases (their W_t.csv)")
    ap.add_argument("--out", type=Path, default=HERE / "cost" / "stop_rule.csv")
    args = ap.parse_args()
    rows = rows_of(args.cases)
    write(rows, args.out, ".venv/bin/python validation/stop_rule.py "
          + shlex.join(str(c) for c in args.cases))
    print(args.out.with_suffix(".md").read_text())
    return 0


if __name__ == "__main__":
    sys.exit(main())

# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""The lever of a setting on W: named variants of a case against the case itself.

Issue 26's checks are levers of this kind: a mesh parameter that leaves the
geometry and the level alone (mesh realisation), the outer correctors and the
viscosity cap (iteration and cap), and a developed start from another state
(uniqueness).  The baseline of each angle is the ladder's case
(``--baseline-work``, validation/grid_convergence.py's folder): the same scene,
so a finished one is reused, not run again.  A lever's W is judged against the
answer's total uncertainty budget, 0.5 % of W (DEVELOPERS' brief), and its
statistical error is stated beside it.

A lever's value may name another lever's case of the same angle as
``{case:NAME}`` (e.g. ``run.start_from={case:wall17.7}``): those levers run after
the rest; ``{alpha}`` is the angle (``run.start_from=runs/grid/alpha{alpha}_coarse``).
Writes validation/<folder>/<name>.{csv,md} for ``--study folder/name`` (the
folder of the study's question: model, convergence, ...); resumable.

    .venv/bin/python validation/levers.py --study convergence/mesh_realisation --alphas 30 90 \\
        --lever growth1.07 numerics.growth=1.07 --lever tube_aspect1.5 numerics.tube_cell_aspect=1.5
"""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path

from hopperfoam import batch, tables
from hopperfoam.layout import RESULTS_JSON
from hopperfoam.scene import compose, parse_sets

HERE = Path(__file__).resolve().parent
BUDGET = 0.005
"""The answer's total uncertainty budget, a fraction of W."""
FIELDS = ["alpha_deg", "lever", "sets", "cells", "steps", "cpu_s", "W_g_s", "W_err_g_s",
          "dW_rel", "dW_over_err", "within_budget", "steady", "steady_window_s", "fill",
          "mass_out_top_fraction", "status"]
BASELINE = "baseline"


def case_path(work: Path, alpha: float, lever: str) -> Path:
    return work / f"alpha{alpha:g}_{lever}"


def _resolve(items: list[str], work: Path, alpha: float) -> list[str]:
    """The settings with ``{alpha}`` (the angle, as case names write it) and
    ``{case:NAME}`` (the path of lever NAME's case of this angle) filled in."""
    out = []
    for item in items:
        item = item.replace("{alpha}", f"{alpha:g}")
        while "{case:" in item:
            start = item.index("{case:")
            end = item.index("}", start)
            ref = item[start + len("{case:"):end]
            item = item[:start] + str(case_path(work, alpha, ref).resolve()) + item[end + 1:]
        out.append(item)
    return out


def cases(alphas, level: str, levers: dict[str, list[str]], work: Path, baseline_work: Path,
          base_sets: list[str]) -> tuple[list[batch.Case], list[batch.Case]]:
    """(first stage: the baselines and the independent levers, second: the levers that
    name another lever's case)."""
    first, second = [], []
    for a in alphas:
        options = {"geometry": {"alpha_deg": a}, "numerics": {"level": level}}
        scene, params = compose(options=options, sets=parse_sets(base_sets))
        first.append(batch.case_of(baseline_work, f"alpha{a:g}_{level}", scene, params))
        for lever, items in levers.items():
            scene, params = compose(options=options,
                                    sets=parse_sets(base_sets + _resolve(items, work, a)))
            c = batch.case_of(work, case_path(work, a, lever).name, scene, params)
            (second if any("{case:" in i for i in items) else first).append(c)
    return first, second


def rows_of(alphas, level: str, levers: dict[str, list[str]], work: Path,
            baseline_work: Path) -> list[dict]:
    rows = []
    for a in alphas:
        base = _read(baseline_work / f"alpha{a:g}_{level}")
        for lever in [BASELINE, *levers]:
            path = (baseline_work / f"alpha{a:g}_{level}" if lever == BASELINE
                    else case_path(work, a, lever))
            r = _read(path)
            W, err = r.get("W_g_s", math.nan), r.get("W_err_g_s", math.nan)
            W0, err0 = base.get("W_g_s", math.nan), base.get("W_err_g_s", math.nan)
            dW = W - W0
            rows.append({
                "alpha_deg": a, "lever": lever,
                "sets": " ".join(levers.get(lever, [])) or "(the ladder's case)",
                "cells": r.get("cells", ""), "steps": r.get("time_steps", ""),
                "cpu_s": r.get("cpu_time_s", math.nan), "W_g_s": W, "W_err_g_s": err,
                "dW_rel": dW / W0 if W0 else math.nan,
                "dW_over_err": dW / math.hypot(err, err0) if err and err0 else math.nan,
                "within_budget": abs(dW / W0) < BUDGET if W0 and math.isfinite(dW) else "",
                "steady": r.get("steady", ""),
                "steady_window_s": "-".join(f"{t:.2f}" for t in r.get("steady_window_s", [])),
                "fill": r.get("fill", ""),
                "mass_out_top_fraction": r.get("mass_out_top_fraction", math.nan),
                "status": "done" if r else ("cut short" if path.exists() else "not run")})
    return rows


def _read(case: Path) -> dict:
    p = case / RESULTS_JSON
    return json.loads(p.read_text()) if p.exists() else {}


def write(rows: list[dict], out: Path, study: str, command: str) -> None:
    tables.write_csv(rows, out, FIELDS)
    lines = [f"# {study}: levers on W", "", f"Made by `{command}`.", "",
             f"Each lever against its angle's unchanged case; judged against the total "
             f"uncertainty budget of {100 * BUDGET:g} % of W; the change in units of the "
             "combined statistical error beside it.  CPU: the solver's ExecutionTime.", "",
             "| alpha | lever | settings | cells | CPU (s) | W (g/s) | dW | dW / error | "
             "< 0.5 % | steady | window (s) | out through the top |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(
            f"| {r['alpha_deg']:g} | {r['lever']} | {r['sets']} | {r['cells']} | "
            f"{r['cpu_s']:.0f} | {r['W_g_s']:.2f} +- {r['W_err_g_s']:.2f} | "
            f"{100 * r['dW_rel']:+.2f} % | {r['dW_over_err']:+.1f} | {r['within_budget']} | "
            f"{r['steady']} | {r['steady_window_s']} | "
            f"{100 * r['mass_out_top_fraction']:.3f} % |")
    out.with_suffix(".md").write_text("\n".join(lines) + "\n")


def main() -> int:
    ap = batch.driver_parser(__doc__, alphas=[30, 90], level="fine")
    ap.add_argument("--study", required=True, metavar="FOLDER/NAME",
                    help="the study: validation/FOLDER/NAME.{csv,md} (FOLDER the question's, "
                         "e.g. model/packing_limits)")
    ap.add_argument("--lever", nargs="+", action="append", default=[],
                    metavar=("NAME", "GROUP.FIELD=VALUE"),
                    help="a named variant and its settings (repeat the option for more)")
    ap.add_argument("--set", action="append", default=[], metavar="GROUP.FIELD=VALUE",
                    help="a setting of every case, the baselines too")
    ap.add_argument("--work", type=Path, default=None, help="default runs/<study>")
    ap.add_argument("--baseline-work", type=Path, default=Path("runs/grid"))
    args = ap.parse_args()
    folder, _, name = args.study.rpartition("/")
    if not folder or not (HERE / folder).is_dir() or folder.startswith("archive"):
        ap.error(f"--study {args.study}: give FOLDER/NAME with FOLDER one of validation/'s "
                 "question folders (" + ", ".join(sorted(
                     d.name for d in HERE.iterdir() if d.is_dir() and d.name != "archive")) + ")")
    levers = {}
    for spec in args.lever:
        if len(spec) < 2:
            ap.error(f"--lever {' '.join(spec)}: give a name and at least one GROUP.FIELD=VALUE")
        levers[spec[0]] = spec[1:]
    work = args.work or Path("runs") / name
    if not args.report_only:
        first, second = cases(args.alphas, args.level, levers, work, args.baseline_work, args.set)
        for stage in (first, second):
            batch.run_cases(batch.unfinished(stage), args.jobs, resume=True)
    rows = rows_of(args.alphas, args.level, levers, work, args.baseline_work)
    out = HERE / folder / f"{name}.csv"
    write(rows, out, name, ".venv/bin/python validation/levers.py " + " ".join(
        f"'{a}'" if " " in a or "{" in a else a for a in sys.argv[1:] if a != "--report-only"))
    print(out.with_suffix(".md").read_text())
    return 0


if __name__ == "__main__":
    sys.exit(main())

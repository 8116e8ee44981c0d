# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""Error against run time per angle (issue 29): what each mesh level of the
default model costs, and how far its W is from the answer.

From the mesh ladder (validation/convergence/grid_convergence.csv: every cell
refined by sqrt 2 from 2 d to 0.5 d, the default model, from the fill): per angle
and level, the CPU of the run and its error.  The ladder does not converge
(validation/convergence/closure_ladders.md: W falls 4-7 % a level at 30 and 90 deg),
so there is no extrapolated answer to measure against; the error plotted is
|W - W(0.5 d)| / W(0.5 d), the distance to the finest rung, combined with both
runs' statistical errors: a lower bound of each level's numerical error, not an
estimate of it.  Other points (``--extra``: a sweep or lever table's CSV with
alpha_deg, level, cpu_s or cpu_time_s, W_g_s, W_err_g_s) are drawn against the
same reference, e.g. the default level after issue 29's levers.

    .venv/bin/python validation/pareto.py [--extra runs/allrun29/W_alpha.csv]
"""

from __future__ import annotations

import csv
import math
import shlex
import sys
from pathlib import Path

from hopperfoam import batch, records

HERE = Path(__file__).resolve().parent
LADDER = HERE / "convergence" / "grid_convergence.csv"
REFERENCE_LEVEL = "fine05"
BUDGET = 0.005
FIELDS = ["alpha_deg", "source", "level", "cpu_s", "W_g_s", "W_err_g_s", "W_ref_g_s",
          "error_rel", "error_err_rel"]


def read(path: Path) -> list[dict]:
    with path.open() as fh:
        return list(csv.DictReader(fh))


def _num(row: dict, *keys: str) -> float:
    for k in keys:
        if row.get(k) not in (None, ""):
            return float(row[k])
    return math.nan


def rows_of(ladder: list[dict], extras: list[tuple[str, list[dict]]]) -> list[dict]:
    ref = {float(r["alpha_deg"]): r for r in ladder
           if r["level"] == REFERENCE_LEVEL and r["status"] == "done"}
    out = []
    for source, rows in [("mesh ladder", ladder), *extras]:
        for r in rows:
            a = float(r["alpha_deg"])
            if a not in ref or r.get("status", "done") not in ("done", ""):
                continue
            W, err = _num(r, "W_g_s"), _num(r, "W_err_g_s")
            W0, err0 = float(ref[a]["W_g_s"]), float(ref[a]["W_err_g_s"])
            out.append({"alpha_deg": a, "source": source, "level": r.get("level", ""),
                        "cpu_s": _num(r, "cpu_s", "cpu_time_s"), "W_g_s": W,
                        "W_err_g_s": err, "W_ref_g_s": W0, "error_rel": abs(W - W0) / W0,
                        "error_err_rel": math.hypot(err, err0) / W0})
    return out


def plot(rows: list[dict], path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    alphas = sorted({r["alpha_deg"] for r in rows})
    fig, axes = plt.subplots(1, len(alphas), figsize=(3.6 * len(alphas), 3.8), sharey=True)
    for ax, a in zip(axes if len(alphas) > 1 else [axes], alphas):
        for k, source in enumerate(dict.fromkeys(r["source"] for r in rows)):
            mine = sorted((r for r in rows if r["alpha_deg"] == a and r["source"] == source
                           and r["level"] != REFERENCE_LEVEL), key=lambda r: r["cpu_s"])
            if not mine:
                continue
            ax.errorbar([r["cpu_s"] for r in mine], [100 * r["error_rel"] for r in mine],
                        yerr=[100 * r["error_err_rel"] for r in mine], fmt="o-" if k == 0
                        else "s", color=f"C{k}", capsize=2, label=source)
            for r in mine:
                ax.annotate(r["level"], (r["cpu_s"], 100 * r["error_rel"]), fontsize=7,
                            xytext=(3, 3), textcoords="offset points")
        ax.axhline(100 * BUDGET, color="k", ls="--", lw=0.8, label="0.5 % budget")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_title(f"alpha = {a:g} deg", fontsize=10)
        ax.set_xlabel("CPU of the run (s, one core)")
    (axes[0] if len(alphas) > 1 else axes).set_ylabel("|W - W(0.5 d)| / W(0.5 d) (%)")
    (axes[0] if len(alphas) > 1 else axes).legend(fontsize=7)
    fig.suptitle("Error against run time: the distance to the finest mesh, a lower bound "
                 "of the error where the ladder does not converge", fontsize=10)
    records.save_figure(fig, path)


def write(rows: list[dict], out: Path, command: str) -> None:
    records.write_csv(rows, out, FIELDS)
    lines = ["# Error against run time (issue 29)", "",
             f"Made by `{command}` from `{LADDER.relative_to(HERE.parent)}` (the default "
             "model's mesh ladder, every cell refined by sqrt 2, from the fill).  Error: "
             f"|W - W({REFERENCE_LEVEL})| / W({REFERENCE_LEVEL}), the distance to the finest "
             "rung with both runs' statistical errors; the ladder does not converge "
             "(validation/convergence/closure_ladders.md), so this is a lower bound of a "
             "level's numerical error, not an estimate of it.  CPU: the solver's "
             "ExecutionTime of the run.  Plot: `cost/error_vs_runtime.png`.", "",
             "| alpha | source | level | CPU (s) | W (g/s) | error | < 0.5 % |",
             "|---|---|---|---|---|---|---|"]
    for r in rows:
        if r["source"] == "mesh ladder" and r["level"] == REFERENCE_LEVEL:
            lines.append(f"| {r['alpha_deg']:g} | {r['source']} | {r['level']} (the "
                         f"reference) | {r['cpu_s']:.0f} | {r['W_g_s']:.2f} +- "
                         f"{r['W_err_g_s']:.2f} | | |")
            continue
        lines.append(f"| {r['alpha_deg']:g} | {r['source']} | {r['level']} | "
                     f"{r['cpu_s']:.0f} | {r['W_g_s']:.2f} +- {r['W_err_g_s']:.2f} | "
                     f"{100 * r['error_rel']:.2f} +- {100 * r['error_err_rel']:.2f} % | "
                     f"{r['error_rel'] + r['error_err_rel'] < BUDGET} |")
    out.with_suffix(".md").write_text("\n".join(lines) + "\n")


def main() -> int:
    ap = batch.driver_parser(__doc__, jobs=False, report_only=False)
    ap.add_argument("--ladder", type=Path, default=LADDER)
    ap.add_argument("--extra", nargs=2, action="append", default=[], metavar=("LABEL", "CSV"),
                    help="more points against the same reference (repeatable)")
    ap.add_argument("--out", type=Path, default=HERE / "cost" / "error_vs_runtime.csv")
    args = ap.parse_args()
    rows = rows_of(read(args.ladder), [(label, read(Path(p))) for label, p in args.extra])
    write(rows, args.out, ".venv/bin/python validation/pareto.py " + shlex.join(sys.argv[1:]))
    plot(rows, args.out.with_suffix(".png"))
    print(args.out.with_suffix(".md").read_text())
    return 0


if __name__ == "__main__":
    sys.exit(main())

# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""The mesh study (issue 26): W on a ladder of structured meshes per angle.

Each level refines every cell by sqrt 2 (hopperfoam.structured: the cell size is
the level's h times a level-independent function of position), from 2 d at the
orifice (coarse) down to 0.5 d (fine05) and 0.35 d (fine035, where the cost
allows).  Per case: h at the orifice and the largest cell in d, cells, steps,
CPU, W and its statistical error, the fill and the mass that left through the
top.  For each three consecutive levels the observed order and the grid
convergence index (Celik et al. 2008, Fs = 1.25; hopperfoam.convergence), or
"not converging" with the ratio of differences.  Resumable: a finished case is
kept, one cut short continues (run it again with the same arguments).  Writes
validation/convergence/grid_convergence.{csv,md,png}.

    .venv/bin/python validation/grid_convergence.py [--alphas 10 30 60 90]
        [--levels coarse medium fine fine07 fine05] [-j 2] [--work runs/grid]
        [--set GROUP.FIELD=VALUE ...] [--report-only]
"""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path

import numpy as np

from hopperfoam import batch, convergence, records, structured, tables, uncertainty
from hopperfoam.layout import RESULTS_JSON
from hopperfoam.scene import LEVELS, compose, parse_sets
from hopperfoam.shape import shape_of

HERE = Path(__file__).resolve().parent
LADDER = ("coarse", "medium", "fine", "fine07", "fine05")
"""The default ladder: 2 d to 0.5 d at the orifice, ratio sqrt 2 (fine035 by --levels)."""
FIELDS = ["alpha_deg", "level", "h_d", "max_cell_d", "cells", "steps", "cpu_s", "W_g_s",
          "W_err_g_s", "steady", "steady_window_s", "fill_mass_kg", "mass_out_top_fraction",
          "mass_balance_error", "status", "commit", "model"]


def name(alpha: float, level: str) -> str:
    return f"alpha{alpha:g}_{level}"


def scene_of(alpha: float, level: str, sets: dict[str, dict] | None = None):
    return compose(options={"geometry": {"alpha_deg": alpha}, "numerics": {"level": level}},
                   sets=sets or {})


def run(alphas, levels, work: Path, jobs: int, sets: dict[str, dict] | None = None) -> None:
    """Every (angle, level), the cheap levels first so a stopped study has its
    coarse rungs; finished cases are kept, cut-short ones continue."""
    order = sorted(levels, key=lambda lv: -LEVELS[lv])
    cases = [batch.case_of(work, name(a, lv), *scene_of(a, lv, sets))
             for lv in order for a in alphas]
    batch.run_cases(batch.unfinished(cases), jobs, resume=True)


def mesh_sizes_d(alpha: float, level: str, sets: dict[str, dict] | None = None
                 ) -> tuple[float, float, int]:
    """(h at the orifice, the largest cell (sqrt of its profile area), cells) in d."""
    scene, _ = scene_of(alpha, level, sets)
    grid = structured.profile_grid(scene, shape_of(scene.geometry))
    d = scene.material.d_p_m
    return grid.h_m / d, float(grid.cell_sizes_m().max()) / d, grid.cells


def rows_of(alphas, levels, work: Path, sets: dict[str, dict] | None = None) -> list[dict]:
    rows = []
    for a in alphas:
        for lv in sorted(levels, key=lambda x: -LEVELS[x]):
            path = work / name(a, lv) / RESULTS_JSON
            r = json.loads(path.read_text()) if path.exists() else {}
            h_d, max_d, cells = mesh_sizes_d(a, lv, sets)
            rows.append({
                "alpha_deg": a, "level": lv, "h_d": h_d, "max_cell_d": max_d,
                "cells": r.get("cells", cells), "steps": r.get("time_steps", 0),
                "cpu_s": r.get("cpu_time_s", math.nan), "W_g_s": r.get("W_g_s", math.nan),
                "W_err_g_s": r.get("W_err_g_s", math.nan), "steady": r.get("steady", ""),
                "steady_window_s": "-".join(f"{t:.2f}" for t in r.get("steady_window_s", [])),
                "fill_mass_kg": r.get("fill_mass_kg", math.nan),
                "mass_out_top_fraction": r.get("mass_out_top_fraction", math.nan),
                "mass_balance_error": r.get("mass_balance_error", math.nan),
                "status": ("done" if r else
                           "running or cut short" if (work / name(a, lv)).exists() else "not run"),
                "commit": r.get("commit", ""),
                "model": uncertainty.model_id(scene_of(a, lv, sets)[0])})
    return rows


def triplets_of(rows: list[dict], alpha: float) -> list[tuple[convergence.Triplet, list[dict]]]:
    """The consecutive triplets of finished levels at ``alpha``, finest first."""
    mine = sorted((r for r in rows if r["alpha_deg"] == alpha and math.isfinite(r["W_g_s"])),
                  key=lambda r: r["h_d"])
    out = []
    for i in range(len(mine) - 2):
        trio = mine[i:i + 3]
        t = convergence.triplet(tuple(r["h_d"] for r in trio), tuple(r["W_g_s"] for r in trio))
        out.append((t, trio))
    return out


def write(rows: list[dict], out: Path, command: str) -> None:
    tables.write_csv(rows, out, FIELDS)
    lines = ["# Grid convergence of W (issue 26)", "",
             f"Made by `{command}`.", "",
             "Model (the scene fields that differ from the defaults; hopperfoam.uncertainty "
             f"reads the GCI of this model only): `{rows[0]['model'] if rows else '-'}`.", "",
             "Structured meshes (hopperfoam.structured): every cell is the level's h times a "
             "level-independent function of position, so each level refines every cell by "
             "sqrt 2 (the largest cells too).  CPU = the solver's own ExecutionTime, one core "
             "per case.  W_err is statistical only (batch means over the steady window).", "",
             "| alpha | level | h (d) | largest cell (d) | cells | steps | CPU (s) | W (g/s) | "
             "window (s) | out through the top | status |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(
            f"| {r['alpha_deg']:g} | {r['level']} | {r['h_d']:.3f} | {r['max_cell_d']:.2f} | "
            f"{r['cells']} | {r['steps']} | {r['cpu_s']:.0f} | "
            f"{r['W_g_s']:.2f} +- {r['W_err_g_s']:.2f} | {r['steady_window_s']} | "
            f"{100 * r['mass_out_top_fraction']:.3f} % | {r['status']} |")
    lines += ["", "## Order and grid convergence index per triplet", "",
              "Levels 1 (finest), 2, 3; e21 = W2 - W1, e32 = W3 - W2; monotone convergence "
              "needs 0 < e21/e32 < 1.  The statistical errors beside the differences: a "
              "difference within twice its combined error is not resolved by the runs.", "",
              "| alpha | levels (1, 2, 3) | e21 (g/s) | e32 (g/s) | stat. error of e21, e32 "
              "(g/s) | e21/e32 | verdict | p | W_ext (g/s) | GCI_fine |",
              "|---|---|---|---|---|---|---|---|---|---|"]
    for a in sorted({r["alpha_deg"] for r in rows}):
        found = triplets_of(rows, a)
        if not found:
            lines.append(f"| {a:g} | fewer than three levels finished | | | | | | | | |")
        for t, trio in found:
            e21, e32 = t.f[1] - t.f[0], t.f[2] - t.f[1]
            s21 = math.hypot(trio[0]["W_err_g_s"], trio[1]["W_err_g_s"])
            s32 = math.hypot(trio[1]["W_err_g_s"], trio[2]["W_err_g_s"])
            lines.append(
                f"| {a:g} | {', '.join(r['level'] for r in trio)} | {e21:+.2f} | {e32:+.2f} | "
                f"{s21:.2f}, {s32:.2f} | {t.ratio:+.2f} | {t.verdict} | "
                + (f"{t.order:.2f} | {t.f_ext:.2f} | {100 * t.gci_fine:.2f} % |"
                   if t.verdict == "converging" else "- | - | - |"))
    out.with_suffix(".md").write_text("\n".join(lines) + "\n")
    plot(rows, out.with_suffix(".png"))


def plot(rows: list[dict], path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    angles = sorted({r["alpha_deg"] for r in rows})
    fig, axes = plt.subplots(1, len(angles), figsize=(3.2 * len(angles), 3.6), squeeze=False)
    for ax, a in zip(axes[0], angles):
        mine = sorted((r for r in rows if r["alpha_deg"] == a and math.isfinite(r["W_g_s"])),
                      key=lambda r: r["h_d"])
        if mine:
            ax.errorbar([r["h_d"] for r in mine], [r["W_g_s"] for r in mine],
                        yerr=[r["W_err_g_s"] for r in mine], fmt="o-", ms=4, capsize=2)
            for t, _ in triplets_of(rows, a)[:1]:
                # an order below 0.5 (or above 4) extrapolates far outside the data
                if t.verdict == "converging" and 0.5 <= t.order <= 4.0:
                    ax.plot([0.0], [t.f_ext], "k*", label=f"W_ext, p = {t.order:.2f}")
                    ax.legend(fontsize=7)
        ax.set_xlim(left=0.0)
        ax.set_xlabel("h at the orifice (d)")
        ax.set_title(f"alpha = {a:g} deg", fontsize=9)
        ax.grid(alpha=0.3)
    axes[0][0].set_ylabel("W (g/s)")
    records.save_figure(fig, path)


def plot_meshes(alphas, path: Path, levels=("coarse", "fine")) -> None:
    """The structured profile meshes (r, z) of each angle at two levels, the region
    within 60 mm of the orifice."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.collections import PolyCollection

    fig, axes = plt.subplots(len(levels), len(alphas), figsize=(2.6 * len(alphas), 5.6),
                             squeeze=False)
    for row, lv in zip(axes, levels):
        for ax, a in zip(row, alphas):
            scene, _ = scene_of(a, lv)
            grid = structured.profile_grid(scene, shape_of(scene.geometry))
            polys = grid.points[grid.quads] * 1e3
            ax.add_collection(PolyCollection(polys, facecolors="none", edgecolors="k",
                                             linewidths=0.3))
            ax.set_xlim(0, 60)
            ax.set_ylim(-20, 60)
            ax.set_aspect("equal")
            ax.set_title(f"{a:g} deg, {lv}: {grid.cells} cells ({grid.topology})", fontsize=7)
            ax.tick_params(labelsize=6)
    fig.tight_layout()
    fig.savefig(path, dpi=150)
    plt.close(fig)


def main() -> int:
    ap = batch.driver_parser(__doc__, work="runs/grid", alphas=[10, 30, 60, 90],
                             levels=list(LADDER), out=HERE / "convergence" / "grid_convergence.csv")
    ap.add_argument("--set", action="append", default=[], metavar="GROUP.FIELD=VALUE",
                    help="scene override of every case (e.g. a model variant)")
    args = ap.parse_args()
    sets = parse_sets(args.set)
    if not args.report_only:
        run(args.alphas, args.levels, args.work, args.jobs, sets)
    rows = rows_of(args.alphas, args.levels, args.work, sets)
    write(rows, args.out, ".venv/bin/python validation/grid_convergence.py "
          + " ".join(a for a in sys.argv[1:] if a != "--report-only"))
    plot_meshes(args.alphas, args.out.with_name(args.out.stem + "_meshes.png"))
    print(args.out.with_suffix(".md").read_text())
    return 0


if __name__ == "__main__":
    np.seterr(all="ignore")
    sys.exit(main())

# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""The mesh ladder of every closure tried for issue 27, side by side.

Reads the ladders validation/grid_convergence.py wrote (one CSV per closure,
listed in LADDERS), and writes validation/convergence/closure_ladders.{md,png}: per closure
and angle, W at each level, the step ratio e21/e32 of the finest triplet, its
verdict, order and GCI (hopperfoam.convergence), and W per level relative to
its coarsest rung in the plot.  Nothing is run.

    .venv/bin/python validation/closure_ladders.py
"""

from __future__ import annotations

import csv
import sys
from pathlib import Path

from hopperfoam import convergence, records
from hopperfoam.scene import LEVELS

HERE = Path(__file__).resolve().parent
LADDERS = {
    "algebraic Theta (the default)": ("grid_convergence.csv", "linearised", "faceMomentum"),
    "transported Theta": ("grid_transport.csv", "linearised", "faceMomentum"),
    "transported Theta + Srivastava-Sundaresan (b)": ("grid_transport_SS.csv", "linearised",
                                                      "faceMomentum"),
    "nonlocal fluidity, A = 0.48 (a)": ("grid_ngf.csv", "linearised", "faceMomentum"),
    "Barker-Gray mu(I) below I_N (c)": ("grid_bg.csv", "linearised", "faceMomentum"),
    "diagnostic: frictionless, specular walls": ("grid_smoothwall.csv", "linearised",
                                                 "faceMomentum"),
    "diagnostic: cell-centred momentum (no faceMomentum)": ("grid_cellmom.csv", "linearised",
                                                            "cell-centred"),
    "algebraic Theta, consistent force (issue 40)": ("grid_consistent.csv", "consistent",
                                                     "faceMomentum"),
}
"""Closure (or diagnostic) -> its ladder's CSV in validation/convergence/, the
particle-pressure face force (numerics.particle_pressure_force) and the momentum
formulation it ran with."""


def read(path: Path) -> list[dict]:
    with path.open() as fh:
        rows = [r for r in csv.DictReader(fh) if r["status"] == "done"]
    for r in rows:
        for k in ("alpha_deg", "h_d", "W_g_s", "W_err_g_s", "cpu_s"):
            r[k] = float(r[k])
    return rows


def finest_triplet(rows: list[dict], alpha: float):
    """The finest triplet of the angle's ladder (None below three levels), and its rows."""
    mine = sorted((r for r in rows if r["alpha_deg"] == alpha), key=lambda r: r["h_d"])
    found = convergence.ladder([r["h_d"] for r in mine], [r["W_g_s"] for r in mine])
    return (found[0] if found else None), mine


def main() -> int:
    levels = [lv for lv in ("coarse", "medium", "fine", "fine07", "fine05")]
    lines = ["# The mesh ladder of each closure tried (issue 27)", "",
             "Made by `.venv/bin/python validation/closure_ladders.py` from the ladders of "
             "`validation/grid_convergence.py` (each file's own command is in its .md).  W in "
             "g/s with the statistical error; the finest triplet's e21/e32 (monotone "
             "convergence needs 0 < e21/e32 < 1), observed order p and GCI_fine (Celik et al. "
             "2008, Fs = 1.25).", "",
             "| closure | force | formulation | alpha | "
             + " | ".join(f"{lv} ({LEVELS[lv]:.2g} d)" for lv in levels)
             + " | finest e21/e32 | verdict | p | GCI_fine |",
             "|---|---|---|---|" + "---|" * len(levels) + "---|---|---|---|"]
    curves = []
    for name, (fname, force, formulation) in LADDERS.items():
        path = HERE / "convergence" / fname
        if not path.exists():
            lines.append(f"| {name} | {force} | {formulation} | not run ({fname} missing) |"
                         + " |" * (len(levels) + 4))
            continue
        rows = read(path)
        for a in sorted({r["alpha_deg"] for r in rows}):
            t, mine = finest_triplet(rows, a)
            by = {r["level"]: r for r in mine}
            cells = [f"{by[lv]['W_g_s']:.1f} +- {by[lv]['W_err_g_s']:.1f}" if lv in by else "-"
                     for lv in levels]
            tail = ("fewer than three levels | | |" if t is None else
                    f"{t.ratio:+.2f} | {t.verdict} | "
                    + (f"{t.order:.2f} | {100 * t.gci_fine:.1f} % |" if t.verdict == "converging"
                       else "- | - |"))
            lines.append(f"| {name} | {force} | {formulation} | {a:g} | " + " | ".join(cells)
                         + f" | {tail}")
            curves.append((name, a, [(r["h_d"], r["W_g_s"]) for r in mine]))
    out = HERE / "convergence" / "closure_ladders.md"
    out.write_text("\n".join(lines) + "\n")
    plot(curves, out.with_suffix(".png"))
    print(f"wrote {out} and {out.with_suffix('.png')}")
    return 0


def plot(curves, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    angles = sorted({a for _, a, _ in curves})
    fig, axes = plt.subplots(1, len(angles), figsize=(4.2 * len(angles), 3.8), squeeze=False)
    names = list(dict.fromkeys(n for n, _, _ in curves))
    for ax, a in zip(axes[0], angles):
        for name, aa, pts in curves:
            if aa != a or not pts:
                continue
            h, W = zip(*sorted(pts))
            ax.plot(h, [w / W[-1] for w in W], "o-", ms=3, color=f"C{names.index(name)}",
                    label=name)
        ax.set_xlim(left=0.0)
        ax.set_xlabel("h at the orifice (d)")
        ax.set_ylabel("W / W at the coarsest rung")
        ax.set_title(f"alpha = {a:g} deg", fontsize=9)
        ax.grid(alpha=0.3)
    # every closure in one legend (the 10 and 60 deg panels hold the default only)
    from matplotlib.lines import Line2D
    axes[0][-1].legend(handles=[Line2D([], [], color=f"C{i}", marker="o", ms=3, label=n)
                                for i, n in enumerate(names)], fontsize=6, loc="lower right")
    records.save_figure(fig, path)


if __name__ == "__main__":
    sys.exit(main())

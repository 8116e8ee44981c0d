# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""The arch's front at each level of a ladder (issue 40): phi and the particle
pressure p_s over the cells near the orifice, at each run's last written time, with
the face where the applied force misses the drop of p_s most (hopperfoam.face_force).

Reads the cases of one ladder folder (validation/grid_convergence.py's --work, run
with run.write_closures) at one angle and writes validation/convergence/front_<name>.png.
Nothing is run.

    .venv/bin/python validation/front_picture.py runs/grid_consistent --alpha 30
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

from hopperfoam import face_force, records, sampling
from hopperfoam.folder import read_scene
from hopperfoam.layout import ALPHA_FIELD, RESULTS_JSON
from hopperfoam.scene import LEVELS
from hopperfoam.series import read_field

HERE = Path(__file__).resolve().parent
WINDOW_OVER_R = 3.0
"""The picture's extent: r and z up to this many orifice radii (z from -R)."""


def panels(work: Path, alpha: float) -> list[dict]:
    """Per level (coarse first): the cells' outlines, phi, p_s and the worst face."""
    out = []
    for res in Path(work).glob(f"*/{RESULTS_JSON}"):
        r = json.loads(res.read_text())
        case = res.parent
        if r.get("alpha_deg") != alpha or not face_force.written_times(case):
            continue
        t = face_force.written_times(case)[-1]
        outlines = sampling.cell_outlines_rz(case)
        if outlines is None:
            continue
        out.append({"level": r["level"], "W": r["W_g_s"], "W_err": r["W_err_g_s"],
                    "R": read_scene(case).geometry.R_m, "outlines": outlines,
                    "phi": read_field(case, t, ALPHA_FIELD),
                    "ps": read_field(case, t, face_force.PRESSURE_FIELD),
                    "worst": r.get("face_force", {}), "time": t,
                    "force": read_scene(case).numerics.particle_pressure_force})
    return sorted(out, key=lambda p: -LEVELS[p["level"]])


def plot(items: list[dict], path: Path, title: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.collections import PolyCollection

    fig, axes = plt.subplots(2, len(items), figsize=(2.8 * len(items), 5.6), squeeze=False)
    for j, it in enumerate(items):
        R = it["R"]
        win = WINDOW_OVER_R * R
        keep = [i for i, o in enumerate(it["outlines"])
                if o[:, 0].min() < win and -R <= o[:, 1].max() and o[:, 1].min() < win]
        polys = [it["outlines"][i] * 1e3 for i in keep]
        for row, (field, label, cmap, vmax) in enumerate(
                (("phi", "phi", "viridis", None), ("ps", "p_s (Pa)", "magma", 150.0))):
            ax = axes[row][j]
            values = np.asarray(it[field])[keep]
            pc = PolyCollection(polys, array=values, cmap=cmap, edgecolors="none")
            if vmax:
                pc.set_clim(0, vmax)
            ax.add_collection(pc)
            w = it["worst"]
            if w:
                ax.plot(1e3 * w["worst_r_m"], 1e3 * w["worst_z_m"], "rx", ms=7)
            ax.set_xlim(0, 1e3 * win)
            ax.set_ylim(-1e3 * R, 1e3 * win)
            ax.set_aspect("equal")
            ax.tick_params(labelsize=6)
            fig.colorbar(pc, ax=ax, shrink=0.7).ax.tick_params(labelsize=6)
            if row == 0:
                ax.set_title(f"{it['level']} ({LEVELS[it['level']]:.2g} d), t {it['time']} s\n"
                             f"W {it['W']:.1f} +- {it['W_err']:.1f} g/s", fontsize=7)
            ax.set_xlabel("r (mm)", fontsize=7)
            ax.set_ylabel(f"z (mm); {label}", fontsize=7)
    fig.suptitle(title + " (x: the face of the largest |F delta - dp_s|)", fontsize=8)
    records.save_figure(fig, path)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("work", type=Path)
    ap.add_argument("--alpha", type=float, default=30.0)
    ap.add_argument("--name", default=None, help="output name (default <work name>_<alpha>)")
    args = ap.parse_args()
    items = panels(args.work, args.alpha)
    if not items:
        print(f"no case of {args.work} at {args.alpha:g} deg has the face force written "
              "(run the ladder with --set run.write_closures=true)", file=sys.stderr)
        return 1
    name = args.name or f"{args.work.name}_{args.alpha:g}"
    path = HERE / "convergence" / f"front_{name}.png"
    plot(items, path, f"{args.work.name}, {args.alpha:g} deg, force {items[0]['force']}")
    print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

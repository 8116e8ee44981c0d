# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""Benchmark for the corrected build (issue 3): the flat silo at coarse level,

1. partialSlip walls, Debian's stock binary   (the vertical slice's baseline)
2. partialSlip walls, the project's build     (axis-aligned: must agree with 1)
3. Johnson-Jackson walls, the project's build (the default from now on)
4. as 3, with mesh and gravity rotated by 30 deg (identical physics: must agree with 3)

Writes validation/build/native_build.{csv,md,png}.  Usage (about 10 min on 2 cores):

    .venv/bin/python validation/native_build.py [--level coarse] [--work runs/native_build]
"""

from __future__ import annotations

import argparse
import csv
import os
import shutil
import sys
from pathlib import Path

import numpy as np

from hopperfoam import case, folder, records, results, run, series
from hopperfoam.checks import rotated_copy
from hopperfoam.layout import SOLIDS_OUTLET
from hopperfoam.reference import W90_G_S
from hopperfoam.scene import Scene
from hopperfoam.shape import shape_of

HERE = Path(__file__).resolve().parent

RUNS = [
    # name, build, wall model, rotation (deg)
    ("flat_partialSlip_stock", "stock", "partialSlip", 0.0),
    ("flat_partialSlip_native", "native", "partialSlip", 0.0),
    ("flat_JohnsonJackson_native", "native", "JohnsonJackson", 0.0),
    ("rotated30_JohnsonJackson_native", "native", "JohnsonJackson", 30.0),
]


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--level", default="coarse")
    ap.add_argument("--work", type=Path, default=Path("runs/native_build"))
    args = ap.parse_args()
    shutil.rmtree(args.work, ignore_errors=True)
    args.work.mkdir(parents=True)

    rows = []
    for name, build, wall, angle in RUNS:
        print(f"=== {name}", flush=True)
        os.environ["HOPPERFOAM_BUILD"] = build
        scene = Scene().with_overrides(numerics={"level": args.level},
                                       granular={"wall_model": wall})
        path = args.work / name
        if angle:
            base = args.work / f"{name}_unrotated"
            case.write(scene, base)
            run.prepare(base)
            rotated_copy(base, path, angle)
            shutil.rmtree(base)
        else:
            case.write(scene, path)
            run.prepare(path)
        run.solve(path)
        res = results.analyze(path)
        print(f"{name}: {results.summary_line(res)}", flush=True)
        rows.append({"run": name, "build": build, "wall_model": wall, "rotation_deg": angle,
                     "W_g_s": res["W_g_s"], "W_err_g_s": res["W_err_g_s"],
                     "steady_from_s": res["steady_window_s"][0],
                     "steady_to_s": res["steady_window_s"][1], "steady": res["steady"],
                     "mass_balance_error": res["mass_balance_error"], "cells": res["cells"],
                     "time_steps": res["time_steps"], "wall_time_s": res["wall_time_s"],
                     "commit": res["commit"]})

    with open(HERE / "build" / "native_build.csv", "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        for r in rows:
            w.writerow({k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in r.items()})
    write_markdown(rows, args)
    plot(rows, args.work)
    return 0


def write_markdown(rows: list[dict], args) -> None:
    lines = [
        "# Corrected build: flat silo, stock vs project build, partialSlip vs Johnson-Jackson",
        "",
        f"Made by `.venv/bin/python validation/native_build.py --level {args.level}` "
        f"(commit {rows[0]['commit']}); one core per run.",
        "",
        "| run | build | walls | rotation | W (g/s) | steady window (s) | mass balance | cells | "
        "steps | wall time (s) |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        lines.append(
            f"| {r['run']} | {r['build']} | {r['wall_model']} | {r['rotation_deg']:g} deg | "
            f"{r['W_g_s']:.2f} +- {r['W_err_g_s']:.2f} | {r['steady_from_s']:.2f}-{r['steady_to_s']:.2f}"
            f"{'' if r['steady'] else ' (NOT steady)'} | {r['mass_balance_error']:.1e} | {r['cells']} | "
            f"{r['time_steps']} | {r['wall_time_s']:.0f} |")
    by = {r["run"]: r for r in rows}

    def diff(a: str, b: str) -> str:
        ra, rb = by[a], by[b]
        d = ra["W_g_s"] - rb["W_g_s"]
        s = float(np.hypot(ra["W_err_g_s"], rb["W_err_g_s"]))
        return f"{d:+.2f} g/s ({d / s:+.1f} combined standard errors)"

    lines += [
        "",
        "- project vs stock build, axis-aligned mesh: "
        f"{diff('flat_partialSlip_native', 'flat_partialSlip_stock')}",
        "- rotated by 30 deg vs unrotated (project build): "
        f"{diff('rotated30_JohnsonJackson_native', 'flat_JohnsonJackson_native')}",
        "- Johnson-Jackson vs partialSlip walls (project build): "
        f"{diff('flat_JohnsonJackson_native', 'flat_partialSlip_native')}",
        "",
        "W(t) of all four: `native_build.png`.",
    ]
    (HERE / "build" / "native_build.md").write_text("\n".join(lines) + "\n")


def plot(rows: list[dict], work: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(8, 4.5))
    for r, ls in zip(rows, ["-", "--", "-", ":"]):
        path = work / r["run"]
        t, flux = series.patch_flux(path, SOLIDS_OUTLET)
        scene = folder.read_scene(path)
        W = 1e3 * flux / shape_of(scene.geometry, scene.numerics.mesh_3d).mesh_fraction
        ax.plot(t, W, ls, lw=1.2, label=f"{r['run']}: {r['W_g_s']:.1f} ± {r['W_err_g_s']:.1f} g/s")
    ax.axhline(W90_G_S, color="k", ls="--", lw=0.8, label=f"measured {W90_G_S} g/s (seed 002)")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("W [g/s]")
    ax.set_ylim(0, 300)
    ax.set_title("Flat silo, coarse: build, wall model, rotated mesh")
    ax.legend(fontsize=7, loc="lower right")
    records.save_figure(fig, HERE / "build" / "native_build.png")


if __name__ == "__main__":
    sys.exit(main())

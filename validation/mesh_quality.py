# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""Mesh quality at every angle and level, wedge and full 3D (issue 4).

For each (alpha, level, wedge | 3D): cells, checkMesh verdict and failed
checks, max non-orthogonality, max skewness, volume error against the
analytic volume, and the cell size at the orifice edge in units of R (the
level's target).  Writes validation/archive/mesh_quality.{csv,md}.  Usage:

    .venv/bin/python validation/mesh_quality.py                       # wedges, all levels
    .venv/bin/python validation/mesh_quality.py --3d --levels smoke coarse medium \
        --alphas 10 30 60 90
    .venv/bin/python validation/mesh_quality.py --shape pyramid --levels smoke coarse
        # the plane wedge (--shape wedge [--walls]) and pyramid: validation/build/

Stated limits (the test suite and this table hold the meshes to them):
checkMesh passes with no failed check, max non-orthogonality < 50 deg (checkMesh
"severely non-orthogonal" is 70; the cases run without non-orthogonal
correctors), max
skewness < 2, |volume error| < 1 %.
"""

from __future__ import annotations

import argparse
import csv
import shutil
import sys
import tempfile
import time
from pathlib import Path

from hopperfoam import mesh
from hopperfoam.scene import HOPPER_SHAPES, LEVELS, Scene

HERE = Path(__file__).resolve().parent
LIMITS = {"non_orthogonality_deg": 50.0, "skewness": 2.0, "volume_error": 0.01}
FIELDS = ["alpha_deg", "level", "mesh", "cells", "h0_over_R", "mesh_ok", "failed_checks",
          "max_non_orthogonality_deg", "max_skewness", "volume_error", "within_limits",
          "mesh_wall_s"]


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--alphas", type=float, nargs="+", default=[10, 20, 30, 40, 50, 60, 70, 80, 90])
    ap.add_argument("--levels", nargs="+", default=["smoke", "coarse", "medium"],
                    choices=list(LEVELS))
    ap.add_argument("--3d", dest="full_3d", action="store_true", help="full 3D meshes")
    ap.add_argument("--shape", choices=HOPPER_SHAPES, default="cone", help="hopper shape")
    ap.add_argument("--walls", action="store_true", help="a plane wedge's front and back walls")
    ap.add_argument("--out", type=Path, default=None,
                    help="table (default validation/mesh_quality[_3d].csv, .md beside it)")
    args = ap.parse_args()
    kind = ("3d" if args.full_3d else "wedge") if args.shape == "cone" else \
        args.shape + ("_walls" if args.walls else "")
    out = args.out or (HERE / "archive" / ("mesh_quality_3d.csv" if args.full_3d else
                                           "mesh_quality.csv") if args.shape == "cone"
                       else HERE / "build" / f"mesh_quality_{kind}.csv")

    rows = []
    work = Path(tempfile.mkdtemp(prefix="hopperfoam-meshq-"))
    try:
        for level in args.levels:
            for alpha in args.alphas:
                geo = {"alpha_deg": alpha, "shape": args.shape}
                if args.walls:
                    geo["front_back_walls"] = True
                scene = Scene().with_overrides(geometry=geo,
                                               numerics={"level": level, "mesh_3d": args.full_3d})
                t0 = time.monotonic()
                case = work / f"a{alpha:g}_{level}"
                try:
                    rep = mesh.build(scene, case)
                except Exception as err:  # a failing mesh is a row, not a crash
                    rows.append({"alpha_deg": alpha, "level": level,
                                 "mesh": kind, "cells": "",
                                 "h0_over_R": "",
                                 "mesh_ok": False, "failed_checks": str(err).splitlines()[0][:120],
                                 "max_non_orthogonality_deg": "", "max_skewness": "",
                                 "volume_error": "", "within_limits": False,
                                 "mesh_wall_s": time.monotonic() - t0})
                    print(f"alpha {alpha:g} {level}: FAILED {err}", flush=True)
                    continue
                within = (rep.mesh_ok and rep.failed_checks == 0
                          and rep.max_non_orthogonality_deg < LIMITS["non_orthogonality_deg"]
                          and rep.max_skewness < LIMITS["skewness"]
                          and abs(rep.volume_error) < LIMITS["volume_error"])
                rows.append({"alpha_deg": alpha, "level": level,
                             "mesh": kind, "cells": rep.cells,
                             "h0_over_R": rep.h0_m / scene.geometry.R_m,
                             "mesh_ok": rep.mesh_ok, "failed_checks": rep.failed_checks,
                             "max_non_orthogonality_deg": rep.max_non_orthogonality_deg,
                             "max_skewness": rep.max_skewness, "volume_error": rep.volume_error,
                             "within_limits": within, "mesh_wall_s": time.monotonic() - t0})
                print(f"alpha {alpha:g} {level}: {rep.cells} cells, non-orth "
                      f"{rep.max_non_orthogonality_deg:.1f}, skew {rep.max_skewness:.2f}, vol "
                      f"{100 * rep.volume_error:.3f} %, {'ok' if within else 'OUT OF LIMITS'}",
                      flush=True)
                shutil.rmtree(case, ignore_errors=True)
    finally:
        shutil.rmtree(work, ignore_errors=True)

    with open(out, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=FIELDS)
        w.writeheader()
        for r in rows:
            w.writerow({k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in r.items()})
    lines = [f"# Mesh quality ({kind})", "",
             f"Made by `.venv/bin/python validation/mesh_quality.py {' '.join(sys.argv[1:])}`. "
             f"Limits: checkMesh passes with no failed check, non-orthogonality < "
             f"{LIMITS['non_orthogonality_deg']:g} deg, skewness < {LIMITS['skewness']:g}, "
             f"|volume error| < {100 * LIMITS['volume_error']:g} %.", "",
             "| alpha (deg) | level | cells | h at orifice / R | checkMesh | max non-orth (deg) | "
             "max skewness | volume error (%) | within limits | mesh time (s) |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        ok = "OK" if r["mesh_ok"] and r["failed_checks"] == 0 else f"FAILED ({r['failed_checks']})"
        nonorth = (f"{r['max_non_orthogonality_deg']:.1f}"
                   if isinstance(r["max_non_orthogonality_deg"], float) else "-")
        skew = f"{r['max_skewness']:.2f}" if isinstance(r["max_skewness"], float) else "-"
        vol = f"{100 * r['volume_error']:.3f}" if isinstance(r["volume_error"], float) else "-"
        h0 = f"{r['h0_over_R']:.4g}" if isinstance(r["h0_over_R"], float) else "-"
        lines.append(f"| {r['alpha_deg']:g} | {r['level']} | {r['cells']} | {h0} | {ok} | {nonorth} | "
                     f"{skew} | {vol} | {'yes' if r['within_limits'] else 'NO'} | "
                     f"{r['mesh_wall_s']:.0f} |")
    out.with_suffix(".md").write_text("\n".join(lines) + "\n")
    print(f"wrote {out}, {out.with_suffix('.md')}")
    return 0 if all(r["within_limits"] for r in rows) else 1


if __name__ == "__main__":
    sys.exit(main())

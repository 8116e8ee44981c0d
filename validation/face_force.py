# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""The particle-pressure face force against the drop of p_s on the ladders (issue 40).

Reads the ``face_force`` record (hopperfoam.face_force, written by the analysis of
a run with run.write_closures in the project's build) of every case of the given
ladder folders (validation/grid_convergence.py's --work), and writes
validation/convergence/face_force.{csv,md}: per force, angle and level the internal
faces, sum |F delta - dp_s| / sum |dp_s|, and the worst face (its ratio, its two
cells' phi and p_s, where it sits).  Nothing is run.

    .venv/bin/python validation/face_force.py runs/grid_faces_linearised runs/grid_consistent
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import re
import sys
from pathlib import Path

from hopperfoam.folder import read_scene
from hopperfoam.layout import CONSTANT_DIR, RESULTS_JSON, SCENE_DICT
from hopperfoam.scene import LEVELS

HERE = Path(__file__).resolve().parent
OUT = HERE / "convergence" / "face_force"
FIELDS = ["force", "formulation", "alpha_deg", "level", "h_d", "sn_grad", "W_g_s", "W_err_g_s",
          "time_s", "faces",
          "rel_sum", "worst_ratio", "worst_force_Pa", "worst_drop_Pa", "worst_phi",
          "worst_ps_Pa", "worst_r_mm", "worst_z_mm", "case"]


def sn_grad_of(case: Path) -> str:
    """The case's face-normal gradient scheme, as its sceneDict wrote it."""
    found = re.search(r"^snGradScheme\s+(\w+);", (case / CONSTANT_DIR / SCENE_DICT).read_text(),
                      re.M)
    return found.group(1) if found else "?"


def rows_of(works: list[Path]) -> list[dict]:
    rows = []
    for work in works:
        for path in sorted(Path(work).glob(f"*/{RESULTS_JSON}")):
            r = json.loads(path.read_text())
            f = r.get("face_force")
            if not f:
                continue
            rows.append({
                "force": read_scene(path.parent).numerics.particle_pressure_force,
                "formulation": ("faceMomentum" if read_scene(path.parent).numerics.face_momentum
                                else "cell-centred"),
                "sn_grad": sn_grad_of(path.parent),
                "alpha_deg": r["alpha_deg"], "level": r["level"], "h_d": LEVELS[r["level"]],
                "W_g_s": r.get("W_g_s", math.nan), "W_err_g_s": r.get("W_err_g_s", math.nan),
                "time_s": float(f["time"]), "faces": f["faces"], "rel_sum": f["rel_sum"],
                "worst_ratio": f["worst_ratio"], "worst_force_Pa": f["worst_force_Pa"],
                "worst_drop_Pa": f["worst_drop_Pa"],
                "worst_phi": "/".join(f"{x:.3f}" for x in f["worst_phi"]),
                "worst_ps_Pa": "/".join(f"{x:.1f}" for x in f["worst_ps_Pa"]),
                "worst_r_mm": 1e3 * f["worst_r_m"], "worst_z_mm": 1e3 * f["worst_z_m"],
                "case": str(path.parent)})
    return sorted(rows, key=lambda x: (x["formulation"], x["force"], x["alpha_deg"], -x["h_d"]))


def write(rows: list[dict], command: str) -> None:
    with open(OUT.with_suffix(".csv"), "w", newline="") as fh:
        w = csv.DictWriter(fh, FIELDS)
        w.writeheader()
        w.writerows(rows)
    lines = [
        "# The particle-pressure face force against the drop of p_s (issue 40)", "",
        f"Made by `{command}` from the ladder runs' results.json (`face_force`, "
        "hopperfoam.face_force), at each run's last written time.  Per internal face f: "
        "F_f delta_f (the force per unit volume the solver applies times the face's "
        "delta) against dp_s = p_s,N - p_s,P.  rel_sum = sum |F delta - dp_s| / sum "
        "|dp_s|; the worst face is the one of the largest |F delta - dp_s| (phi and p_s "
        "of its lower- and its higher-pressure cell).  Where the case's face-normal "
        "gradients are `corrected` (the cone's non-orthogonal mesh) the consistent force "
        "carries the non-orthogonal correction, so its F delta differs from the two-point "
        "drop by that correction; on the flat silo's orthogonal mesh (`uncorrected`) it is "
        "the drop itself.", "",
        "| force | formulation | alpha | level | h (d) | snGrad | W (g/s) | t (s) | faces | "
        "rel_sum | worst: F delta / dp_s | F delta (Pa) | dp_s (Pa) | phi | p_s (Pa) | r, z (mm) |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        lines.append(
            f"| {r['force']} | {r['formulation']} | {r['alpha_deg']:g} | {r['level']} | "
            f"{r['h_d']:.3g} | "
            f"{r['sn_grad']} | "
            f"{r['W_g_s']:.1f} +- {r['W_err_g_s']:.1f} | {r['time_s']:g} | {r['faces']} | "
            f"{100 * r['rel_sum']:.3g} % | {r['worst_ratio']:.3g} | {r['worst_force_Pa']:.1f} | "
            f"{r['worst_drop_Pa']:.1f} | {r['worst_phi']} | {r['worst_ps_Pa']} | "
            f"{r['worst_r_mm']:.1f}, {r['worst_z_mm']:.1f} |")
    OUT.with_suffix(".md").write_text("\n".join(lines) + "\n")


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("works", type=Path, nargs="+", help="ladder folders (their cases' parent)")
    args = ap.parse_args()
    rows = rows_of(args.works)
    if not rows:
        print("no run under " + ", ".join(map(str, args.works)) + " has a face_force record "
              "(run the ladder with --set run.write_closures=true)", file=sys.stderr)
        return 1
    write(rows, "python validation/face_force.py " + " ".join(sys.argv[1:]))
    print(OUT.with_suffix(".md").read_text())
    return 0


if __name__ == "__main__":
    sys.exit(main())

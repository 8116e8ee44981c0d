# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""Does the start erupt?  The first 0.3 s of the fill, open top, per fill.

For the homogeneous fill (phi_0 = 0.60 everywhere, the start before issue 26)
and the balanced one (hopperfoam.fill: the solver's discrete balance), with the
particle phase's top open (numerics.particle_top = open) so that what the surface
throws up can leave: the fastest upward particle velocity among the cells above
the fill surface at each written time (every 0.01 s), when it first exceeds
0.1 m/s, and the mass that left through the top.  Writes
validation/model/start_eruption.{csv,md}.

    .venv/bin/python validation/start_eruption.py [--alphas 90 30] [--levels coarse fine] [-j 2]
"""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path

import numpy as np

from hopperfoam import batch, tables
from hopperfoam.folder import time_dirs
from hopperfoam.layout import ALPHA_FIELD, RESULTS_JSON, U_FIELD
from hopperfoam.sampling import cell_centres
from hopperfoam.scene import compose
from hopperfoam.series import read_field

HERE = Path(__file__).resolve().parent
FILLS = ("homogeneous", "balanced")
LAUNCH_M_S = 0.1
"""An upward particle velocity above the bed faster than this counts as launched."""
FIELDS = ["alpha_deg", "level", "fill", "t_launch_s", "max_up_m_s", "t_max_up_s",
          "max_up_first_50ms_m_s", "mass_out_top_fraction", "fill_mass_vs_analytic"]


def name(alpha: float, level: str, fill: str) -> str:
    return f"alpha{alpha:g}_{level}_{fill}"


def case_of(work: Path, alpha: float, level: str, fill: str) -> batch.Case:
    scene, params = compose(
        options={"geometry": {"alpha_deg": alpha}, "numerics": {"level": level}},
        sets={"run": {"fill": fill, "end_time_s": 0.3, "write_interval_s": 0.01,
                      "stop_when_steady": False, "steady_min_window_s": 0.1},
              "numerics": {"particle_top": "open"}})
    return batch.case_of(work, name(alpha, level, fill), scene, params)


def row_of(work: Path, alpha: float, level: str, fill: str) -> dict:
    case = work / name(alpha, level, fill)
    r = json.loads((case / RESULTS_JSON).read_text()) if (case / RESULTS_JSON).exists() else {}
    row = {"alpha_deg": alpha, "level": level, "fill": fill, "t_launch_s": math.nan,
           "max_up_m_s": math.nan, "t_max_up_s": math.nan, "max_up_first_50ms_m_s": math.nan,
           "mass_out_top_fraction": r.get("mass_out_top_fraction", math.nan),
           "fill_mass_vs_analytic": r.get("fill_mass_vs_analytic", math.nan)}
    if not r:
        return row
    z = cell_centres(case)[:, 2]
    n = len(read_field(case, "0", ALPHA_FIELD))
    above = z[:n] > _fill_height(case)
    ups = []
    for d in time_dirs(case):
        t = float(d.name)
        if t <= 0:
            continue
        U = read_field(case, d.name, U_FIELD)
        ups.append((t, float(U[above, 2].max())))
    t_up = np.array(ups)
    launched = t_up[t_up[:, 1] > LAUNCH_M_S]
    i = int(np.argmax(t_up[:, 1]))
    row.update(t_launch_s=float(launched[0, 0]) if len(launched) else math.nan,
               max_up_m_s=float(t_up[i, 1]), t_max_up_s=float(t_up[i, 0]),
               max_up_first_50ms_m_s=float(t_up[t_up[:, 0] <= 0.05 + 1e-9, 1].max()))
    return row


def _fill_height(case: Path) -> float:
    from hopperfoam.folder import read_scene

    return read_scene(case).geometry.fill_m


def write(rows: list[dict], out: Path, command: str) -> None:
    tables.write_csv(rows, out, FIELDS)
    lines = ["# Does the start erupt? (issue 26)", "", f"Made by `{command}`.", "",
             "The first 0.3 s with the particle phase's top open.  'launched': the first "
             f"written time (every 0.01 s) with a particle above the fill surface rising "
             f"faster than {LAUNCH_M_S:g} m/s.", "",
             "| alpha | level | fill | launched at (s) | fastest rise (m/s) at (s) | "
             "fastest rise in the first 0.05 s (m/s) | out through the top in 0.3 s | "
             "fill mass vs the profile |",
             "|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(
            f"| {r['alpha_deg']:g} | {r['level']} | {r['fill']} | {r['t_launch_s']:.2f} | "
            f"{r['max_up_m_s']:.2f} at {r['t_max_up_s']:.2f} | {r['max_up_first_50ms_m_s']:.3f} | "
            f"{100 * r['mass_out_top_fraction']:.3f} % | {100 * r['fill_mass_vs_analytic']:+.2f} % |")
    out.with_suffix(".md").write_text("\n".join(lines) + "\n")


def main() -> int:
    ap = batch.driver_parser(__doc__, work="runs/start_eruption", report_only=False,
                             alphas=[90, 30])
    ap.add_argument("--levels", nargs="+", default=["coarse", "fine"])
    ap.add_argument("--out", type=Path, default=HERE / "model" / "start_eruption.csv")
    args = ap.parse_args()
    keys = [(a, lv, f) for a in args.alphas for lv in args.levels for f in FILLS]
    cases = [case_of(args.work, *k) for k in keys]
    batch.run_cases(batch.unfinished(cases), args.jobs, resume=True)
    rows = [row_of(args.work, *k) for k in keys]
    write(rows, args.out, ".venv/bin/python validation/start_eruption.py " + " ".join(sys.argv[1:]))
    print(args.out.with_suffix(".md").read_text())
    return 0


if __name__ == "__main__":
    sys.exit(main())

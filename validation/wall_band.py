# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""The input band of W over the measured wall friction (issue 27, item 7).

Seed 000 Table I measures glass beads on Lucite at 15.3 deg and on aluminium at
17.7 deg; the PLA of the experiment's hoppers is unmeasured, so W is reported
with the band W(17.7 deg) - W(15.3 deg) at every angle of the sweep.  Each angle
runs twice at one level with the model given by --set (both ends of the band);
the 15.3 deg cases are the sweep's own scene.  Writes validation/prediction/wall_band.csv
(alpha_deg, level, model, W_15_3_g_s, W_17_7_g_s and their errors), which
hopperfoam.uncertainty reads for results.json's W_wall_band_g_s, and a .md.
Resumable: finished cases are kept.

    .venv/bin/python validation/wall_band.py [--alphas 10 20 ... 90] [--level fine]
        [-j 2] [--work runs/wall_band] [--set GROUP.FIELD=VALUE ...] [--report-only]
"""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path

from hopperfoam import batch, tables, uncertainty
from hopperfoam.layout import RESULTS_JSON
from hopperfoam.scene import compose, merged, parse_sets

HERE = Path(__file__).resolve().parent
ENDS = {"W_15_3": uncertainty.WALL_BAND_DEG[0], "W_17_7": uncertainty.WALL_BAND_DEG[1]}
"""Column prefix -> wall friction angle, deg."""
FIELDS = ["alpha_deg", "level", "model", "W_15_3_g_s", "W_15_3_err_g_s", "W_17_7_g_s",
          "W_17_7_err_g_s", "band_g_s", "band_rel", "status"]


def scene_of(alpha: float, level: str, wall_deg: float, sets: dict):
    return compose(options={"geometry": {"alpha_deg": alpha}, "numerics": {"level": level}},
                   sets=merged(sets, {"granular": {"wall_friction_angle_deg": wall_deg}}))


def name(alpha: float, key: str) -> str:
    return f"alpha{alpha:g}_{key}"


def rows_of(alphas, level: str, work: Path, sets: dict) -> list[dict]:
    rows = []
    for a in alphas:
        got = {}
        for key in ENDS:
            path = work / name(a, key) / RESULTS_JSON
            got[key] = json.loads(path.read_text()) if path.exists() else {}
        W = {k: got[k].get("W_g_s", math.nan) for k in ENDS}
        band = W["W_17_7"] - W["W_15_3"]
        scene, _ = scene_of(a, level, ENDS["W_15_3"], sets)
        rows.append({
            "alpha_deg": a, "level": level,
            "model": uncertainty.model_id(
                scene, uncertainty.LADDER_FREE + ("granular.wall_friction_angle_deg",)),
            **{f"{k}_g_s": W[k] for k in ENDS},
            **{f"{k}_err_g_s": got[k].get("W_err_g_s", math.nan) for k in ENDS},
            "band_g_s": band, "band_rel": band / W["W_15_3"],
            "status": "done" if all(got.values()) else "not finished"})
    return rows


def write(rows: list[dict], out: Path, command: str) -> None:
    tables.write_csv(rows, out, FIELDS)
    lines = ["# W over the measured wall friction (15.3-17.7 deg)", "",
             f"Made by `{command}`.", "",
             f"Model: `{rows[0]['model'] if rows else '-'}` (the wall friction aside).  "
             "The band is the input uncertainty of W (ASME V&V 20); errors are statistical.",
             "", "| alpha | level | W at 15.3 deg (g/s) | W at 17.7 deg (g/s) | band (g/s) | "
             "band / W | status |", "|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['alpha_deg']:g} | {r['level']} | {r['W_15_3_g_s']:.2f} +- "
                     f"{r['W_15_3_err_g_s']:.2f} | {r['W_17_7_g_s']:.2f} +- "
                     f"{r['W_17_7_err_g_s']:.2f} | {r['band_g_s']:+.2f} | "
                     f"{100 * r['band_rel']:+.2f} % | {r['status']} |")
    out.with_suffix(".md").write_text("\n".join(lines) + "\n")


def main() -> int:
    ap = batch.driver_parser(__doc__, work="runs/wall_band",
                             alphas=[90, 80, 70, 60, 50, 40, 30, 20, 10], level="fine",
                             out=HERE / "prediction" / "wall_band.csv")
    ap.add_argument("--set", action="append", default=[], metavar="GROUP.FIELD=VALUE")
    args = ap.parse_args()
    sets = parse_sets(args.set)
    if not args.report_only:
        cases = [batch.case_of(args.work, name(a, key), *scene_of(a, args.level, deg, sets))
                 for a in args.alphas for key, deg in ENDS.items()]
        batch.run_cases(batch.unfinished(cases), args.jobs, resume=True)
    rows = rows_of(args.alphas, args.level, args.work, sets)
    write(rows, args.out, "  ".join([".venv/bin/python validation/wall_band.py", *sys.argv[1:]])
          .replace("  ", " "))
    print(f"wrote {args.out} and {args.out.with_suffix('.md')}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

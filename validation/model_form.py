# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""The model form (issue 16): each root-cause change alone and all together.

The pre-issue-16 model ("before": the wall-balance Theta in the Johnson-Jackson
shear stress, no Coulomb wall friction, no dilute limiter, maxNut 1 m2/s) and
one variant per change, at 10, 30, 60 and 90 deg, with the literature
parameters (``--calibration none``) at a cheap level; W/W90 from each
variant's own flat silo.  Writes validation/model/model_form.{csv,md,png}.
Resumable: finished runs are kept, cut-short ones go on.

    .venv/bin/python validation/model_form.py [--level coarse] [-j 2] [--report-only]
"""

from __future__ import annotations

import json
import math
import shlex
import sys
from pathlib import Path

from hopperfoam import batch, laws, records, tables
from hopperfoam.layout import RESULTS_JSON
from hopperfoam.scene import compose, six_digits

HERE = Path(__file__).resolve().parent
ANGLES = (90.0, 60.0, 30.0, 10.0)

BEFORE = {"wall_model": "JohnsonJacksonBalance", "wall_friction_angle_deg": 0.0,
          "mean_free_path_max_d": 0.0, "max_nut_m2_s": 1.0}
"""The pre-issue-16 defaults of the four changed fields."""

VARIANTS: dict[str, tuple[str, dict]] = {
    "before": ("the pre-issue-16 model", {}),
    "cell Theta": ("wall stress with the wall cell's Theta, no Coulomb part (item 1, half)",
                   {"wall_model": "JohnsonJackson"}),
    "JJ wall": ("wall cell's Theta plus Coulomb friction p_f tan(15.3 deg) (item 1)",
                {"wall_model": "JohnsonJackson", "wall_friction_angle_deg": 15.3}),
    "dilute": ("mean free path of the kinetic transport limited to 10 d (item 4)",
               {"mean_free_path_max_d": 10.0}),
    "cap 10": ("viscosity cap maxNut 10 m2/s instead of 1 (item 3)", {"max_nut_m2_s": 10.0}),
    "all": ("JJ wall + dilute limiter + maxNut 10",
            {"wall_model": "JohnsonJackson", "wall_friction_angle_deg": 15.3,
             "mean_free_path_max_d": 10.0, "max_nut_m2_s": 10.0}),
    "all, cap 100": ("all, with maxNut 100 m2/s (item 3: how far the cap can go)",
                     {"wall_model": "JohnsonJackson", "wall_friction_angle_deg": 15.3,
                      "mean_free_path_max_d": 10.0, "max_nut_m2_s": 100.0}),
    "all + conduction": ("all, with the algebraic Theta spread over the conduction length "
                         "(item 2)",
                         {"wall_model": "JohnsonJackson", "wall_friction_angle_deg": 15.3,
                          "mean_free_path_max_d": 10.0, "max_nut_m2_s": 10.0,
                          "theta_conduction": True}),
    "all, mu(I)": ("all, with the frictional viscosity mu(I) p_f/gammaDot (seed 001's fit for "
                   "1 mm glass, rate-strengthening) instead of Schaeffer's sin(phi_f) p_f/gammaDot",
                   {"wall_model": "JohnsonJackson", "wall_friction_angle_deg": 15.3,
                    "mean_free_path_max_d": 10.0, "max_nut_m2_s": 10.0,
                    "frictional_viscosity": "muI"}),
    "all, no drag": ("all, without air drag (item 4: seed 002 had none)",
                     {"wall_model": "JohnsonJackson", "wall_friction_angle_deg": 15.3,
                      "mean_free_path_max_d": 10.0, "max_nut_m2_s": 10.0, "drag": "none"}),
}
FIELDS = ["variant", "alpha_deg", "W_g_s", "W_err_g_s", "W_over_W90", "W_over_W90_err",
          "brown_richards", "steady", "retries", "U_max_m_s", "cells", "cpu_s", "status"]


def values_of(variant: str) -> dict:
    return {**BEFORE, **VARIANTS[variant][1]}


def case_of(work: Path, variant: str, alpha: float, level: str) -> batch.Case:
    """The variant at ``alpha``: the literature defaults (no parameter set), the
    variant's granular fields over them."""
    scene, parameters = compose(options={"geometry": {"alpha_deg": alpha},
                                         "numerics": {"level": level}},
                                sets={"granular": six_digits(values_of(variant))})
    folder = "".join(ch if ch.isalnum() else "_" for ch in variant).strip("_")
    return batch.case_of(work / folder, f"alpha{alpha:g}_{level}", scene, parameters)


def rows_of(work: Path, level: str, variants) -> list[dict]:
    rows = []
    for v in variants:
        res = {}
        for a in ANGLES:
            p = case_of(work, v, a, level).path / RESULTS_JSON
            res[a] = json.loads(p.read_text()) if p.exists() else {}
        W90, e90 = res[90.0].get("W_g_s", math.nan), res[90.0].get("W_err_g_s", math.nan)
        for a in ANGLES:
            r = res[a]
            W, e = r.get("W_g_s", math.nan), r.get("W_err_g_s", math.nan)
            ratio = W / W90
            rows.append({
                "variant": v, "alpha_deg": a, "W_g_s": W, "W_err_g_s": e, "W_over_W90": ratio,
                "W_over_W90_err": ratio * math.hypot(e / W, e90 / W90) if a != 90 else 0.0,
                "brown_richards": float(laws.brown_richards_ratio(a)), "steady": r.get("steady", ""),
                "retries": len(r.get("retries", [])) if r else "",
                "U_max_m_s": r.get("U_particles_max_m_s", math.nan),
                "cells": r.get("cells", ""), "cpu_s": r.get("cpu_time_s", math.nan),
                "status": "done" if r else "missing"})
    return rows


def _cell(r: dict) -> str:
    if r["status"] != "done":
        return "missing"
    flag = "" if r["steady"] is True else " (not steady)"
    flag += f" ({r['retries']} restart)" if r["retries"] else ""
    if r["alpha_deg"] == 90.0:
        return f"{r['W_g_s']:.1f} +- {r['W_err_g_s']:.1f} g/s{flag}"
    return f"{r['W_over_W90']:.3f} +- {r['W_over_W90_err']:.3f}{flag}"


def cap_lines(work: Path, level: str, variants) -> list[str]:
    """Item 3: the share of bed cells at the viscosity cap and their speed, per variant."""
    lines = ["", "Where the particle viscosity sits at its cap (`viscosity_cap` in results.json: "
             "bed cells phi > 0.3 with nut >= 0.999 maxNut at the last written time):", "",
             "| variant | alpha | maxNut (m2/s) | bed cells at the cap | their median speed (mm/s) "
             "| free bed cells' median speed (mm/s) |", "|---|---|---|---|---|---|"]
    for v in variants:
        for a in ANGLES:
            p = case_of(work, v, a, level).path / RESULTS_JSON
            cap = json.loads(p.read_text()).get("viscosity_cap", {}) if p.exists() else {}
            if "capped_fraction" in cap:
                lines.append(f"| {v} | {a:g} | {cap['max_nut_m2_s']:g} | "
                             f"{100 * cap['capped_fraction']:.0f} % | "
                             f"{1e3 * cap['capped_speed_median_m_s']:.2f} | "
                             f"{1e3 * cap['free_speed_median_m_s']:.1f} |")
    return lines


def write(rows: list[dict], out: Path, command: str, level: str, work: Path) -> None:
    tables.write_csv(rows, out, FIELDS)
    by = {(r["variant"], r["alpha_deg"]): r for r in rows}
    variants = list(dict.fromkeys(r["variant"] for r in rows))
    br = " | ".join(f"{float(laws.brown_richards_ratio(a)):.3f}" for a in ANGLES[1:])
    lines = ["# Model form: each change alone and all together", "",
             f"Made by `{command}` at the {level} level, literature parameters "
             "(`--calibration none`); W/W90 from each variant's own flat silo.  "
             "The pre-issue-16 values of the changed fields: " +
             ", ".join(f"{k} = {v}" for k, v in BEFORE.items()) + ".", "",
             "| variant | W90 | W60/W90 | W30/W90 | W10/W90 | CPU (s) | max U (m/s) | what |",
             "|---|---|---|---|---|---|---|---|",
             f"| Brown-Richards | | {br} | | | |"]
    for v in variants:
        cells = [_cell(by[v, a]) for a in ANGLES]
        cpu = sum(by[v, a]["cpu_s"] for a in ANGLES if by[v, a]["status"] == "done")
        umax = max((by[v, a]["U_max_m_s"] for a in ANGLES if by[v, a]["status"] == "done"),
                   default=math.nan)
        lines.append(f"| {v} | " + " | ".join(cells) + f" | {cpu:.0f} | {umax:.0f} | "
                     f"{VARIANTS[v][0]} |")
    lines += cap_lines(work, level, variants)
    out.with_suffix(".md").write_text("\n".join(lines) + "\n")


def plot(rows: list[dict], path: Path, level: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    fig, ax = plt.subplots(figsize=(7, 4.5))
    a = np.linspace(10, 90, 161)
    ax.plot(a, [float(laws.brown_richards_ratio(x)) for x in a], "k-", lw=1, label="Brown-Richards")
    for v in dict.fromkeys(r["variant"] for r in rows):
        rs = [r for r in rows if r["variant"] == v and r["status"] == "done"]
        ax.errorbar([r["alpha_deg"] for r in rs], [r["W_over_W90"] for r in rs],
                    yerr=[r["W_over_W90_err"] for r in rs], marker="o", capsize=3, label=v)
    ax.set_xlabel("hopper half-angle alpha (deg)")
    ax.set_ylabel("W(alpha) / W(90)")
    ax.set_title(f"Model form, each change alone and together ({level})", fontsize=10)
    ax.legend(fontsize=8)
    records.save_figure(fig, path)


def main() -> int:
    ap = batch.driver_parser(__doc__, work="runs/model_form", level="coarse")
    ap.add_argument("--variants", nargs="+", default=list(VARIANTS), choices=list(VARIANTS))
    ap.add_argument("--out", type=Path, default=HERE / "model" / "model_form.csv")
    args = ap.parse_args()
    if not args.report_only:
        cases = [case_of(args.work, v, a, args.level) for v in args.variants for a in ANGLES]
        batch.run_cases(batch.unfinished(cases), args.jobs, resume=True)
    rows = rows_of(args.work, args.level, args.variants)
    write(rows, args.out, ".venv/bin/python validation/model_form.py " + shlex.join(sys.argv[1:]),
          args.level, args.work)
    plot(rows, args.out.with_suffix(".png"), args.level)
    print(args.out.with_suffix(".md").read_text())
    return 0


if __name__ == "__main__":
    sys.exit(main())

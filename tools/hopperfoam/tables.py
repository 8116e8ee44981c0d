# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""The tables and figures of a sweep folder: W(alpha)/W90 against the classical law
of the hopper shape (Brown-Richards for the cone), with the three error columns,
the outlet analysis per angle (gamma, a, b, phi_c, the Eq. 7 split), or the flat
silo over the orifice radius (hopperfoam.orifice).  ``hopperfoam report`` writes
them from a folder's finished cases; ``hopperfoam sweep`` at the end of its run.
A folder must hold one series (:func:`check_one_series`), and a table whose case
has no steady W is no complete result (:func:`complete`)."""

from __future__ import annotations

import math
import re
import sys
from pathlib import Path

from . import orifice, records
from .analysis import reported_W_err_g_s
from .batch import Case
from .folder import read_results
from .layout import LOG_SUFFIX, RESULTS_JSON
from .reference import W90_ERR_G_S
from .scene import WALL_FRICTION_BAND_DEG, SceneError
from .shape import ConicalHopper, HopperShape, shape_class


def report_command(work: Path, by: str, csv_path: Path | None, command_line: str,
                   out=None) -> int:
    """``hopperfoam report``: the tables and figures of a sweep folder's finished cases."""
    out = out or sys.stdout
    cases = collect(work)
    check_one_series(cases, by, work)
    csv_path = csv_path or default_table(work, by == "R")
    if by == "R":
        return 0 if orifice.write_report(cases, csv_path, csv_path.with_suffix(".png"),
                                         f"flat silo, {work}", command_line) else 1
    rows = table(cases)
    print_rows(rows, out)
    write_angle_report(rows, csv_path, csv_path.with_suffix(".png"), str(work), command_line,
                       sum(r["case_wall_time_s"] for r in rows), out)
    return 0 if complete(rows, out) else 1


def complete(rows: list[dict], out=None) -> bool:
    """Every row finished with a W (a window that is not steady has one, with the
    error of its wander: tables.table); the ones that did not are named (the table
    is written either way)."""
    bad = [r for r in rows if r["status"] != "done" or not math.isfinite(r["W_g_s"])]
    for r in bad:
        where = f"alpha = {r['alpha_deg']:g} deg" if "alpha_deg" in r else f"R = {r['R_mm']:g} mm"
        print(f"[report] {where}: no W ({r['reason'] or r['status']})", file=out or sys.stdout)
    return not bad


def check_one_series(cases: list[Case], by: str, work: Path) -> None:
    """A report's cases are one series: by R the flat silo alone, one case per
    radius; by alpha one case per angle of one orifice.  Anything else is refused
    with the folders named (a 60 deg hopper counted as a flat-silo radius, two
    levels or meshes of one angle)."""
    if by == "R":
        cones = [c.path.name for c in cases if c.alpha_deg != 90]
        if cones:
            raise SceneError(f"report --by R of {work}: {', '.join(cones)} not a flat silo "
                             "(alpha != 90): --by R is the flat silo over the orifice radius; "
                             "give a folder of flat-silo cases (`sweep --R ...`), or --by alpha")
        key, name = (lambda c: c.R_m), "R = {:g} m"
    else:
        radii = sorted({c.R_m for c in cases if c.R_m is not None})
        if len(radii) > 1:
            raise SceneError(f"report of {work}: cases of {len(radii)} orifice radii "
                             f"({', '.join(f'{R:g}' for R in radii)} m): W(alpha)/W90 needs one; "
                             "--by R for the flat silo over R")
        key, name = (lambda c: c.alpha_deg), "alpha = {:g} deg"
    seen: dict = {}
    for c in cases:
        seen.setdefault(key(c), []).append(c.path.name)
    twice = {k: v for k, v in seen.items() if len(v) > 1}
    if twice:
        k, v = next(iter(twice.items()))
        raise SceneError(f"report of {work}: {name.format(k)} has {len(v)} cases ({', '.join(v)}: "
                         "other levels, meshes or models): one per value; move the others "
                         "to a folder of their own")


def default_table(work: Path, by_size: bool) -> Path:
    """Where a sweep's table goes unless told: into its work folder, W(alpha) or
    the flat silo over R (a result enters validation/ only when --csv says so)."""
    return Path(work) / ("flat_R.csv" if by_size else "W_alpha.csv")


def write_angle_report(rows: list[dict], csv_path: Path, png: Path, title: str, command: str,
                       total_wall_s: float, out=None) -> None:
    """W(alpha) table (CSV + markdown with the command) and the two figures."""
    out = out or sys.stdout
    csv_path.parent.mkdir(parents=True, exist_ok=True)
    write_csv(rows, csv_path)
    write_markdown(rows, csv_path.with_suffix(".md"), command, total_wall_s)
    profiles_png = png.with_name(png.stem + "_profiles.png")
    plot(rows, png, f"W(alpha)/W90, {title}")
    plot_profiles(rows, profiles_png, f"outlet analysis, {title}")
    print(f"wrote {csv_path}, {csv_path.with_suffix('.md')}, {png}, {profiles_png}", file=out)


def print_rows(rows: list[dict], out=None) -> None:
    """One line per angle: W, W/W90 against Brown-Richards, the outlet analysis, the cost."""
    out = out or sys.stdout
    for r in rows:
        print(f"  alpha {r['alpha_deg']:4g}: {r['status']:6s} W = {r['W_g_s']:7.1f} +- "
              f"{r['W_err_g_s']:4.1f} g/s  W/W90 = {r['W_over_W90']:.3f} ({r['law']} "
              f"{r['brown_richards_ratio']:.3f})  a = {r['a']:.3f}  b = {r['b']:.3f}  "
              f"gamma = {r['gamma_integral']:.3f}  {r['flow_regime']}  CPU "
              f"{r['cpu_time_s']:.0f} s"
              + ("  (window not steady: W's error covers its wander)"
                 if str(r.get("reason", "")).startswith("not steady") else ""), file=out)


PROFILE_FIELDS = ["a", "a_err", "b", "b_err", "phi_c", "phi_c_err", "v_c_m_s",
                  "gamma_integral", "gamma_vc", "W_eq7_kg_s", "W_eq7_over_measured",
                  "W_eq7_vc_over_measured", "flow_regime", "phi_bulk"]
"""The outlet analysis of each case (results.json keys), carried into the sweep table."""
EQ7_FACTORS = ["eq7_v_c_factor", "eq7_phi_c_factor", "eq7_profile_factor"]
"""W/W90 by seed 002's Eq. 7 (W = pi rho_M phi_c v_c R^2 / (1 + a + b)), split into the
outlet centre speed, the outlet centre solid fraction and the profile shape."""


def eq7_factors(r: dict, flat: dict) -> dict:
    """v_c/v_c90, phi_c/phi_c90 and (1 + a90 + b90)/(1 + a + b): their product is the
    ratio of the Eq. 7 flow rates (v_c fit) of the case and the flat silo, so it says
    which of the three carries a departure of W/W90 (NaN where an analysis is missing)."""
    def get(d, k):
        return d.get(k, math.nan)
    return {
        "eq7_v_c_factor": get(r, "v_c_m_s") / get(flat, "v_c_m_s"),
        "eq7_phi_c_factor": get(r, "phi_c") / get(flat, "phi_c"),
        "eq7_profile_factor": (1 + get(flat, "a") + get(flat, "b")) / (1 + get(r, "a") + get(r, "b")),
    }


ERROR_FIELDS = ["W_err_stat_g_s", "W_err_num_g_s", "W_wall_band_g_s"]
"""W's uncertainty split as ASME V&V 20 (hopperfoam.uncertainty): statistical,
numerical (GCI of the ladder), input (wall friction band)."""
FIELDS = ["alpha_deg", "status", "W_g_s", "W_err_g_s", *ERROR_FIELDS, "W_over_W90",
          "W_over_W90_err",
          "brown_richards_ratio", "law", "W_beverloo_g_s", *PROFILE_FIELDS, *EQ7_FACTORS,
          "level", "mesher", "cells",
          "time_steps", "wall_time_s", "cpu_time_s", "case_wall_time_s", "commit", "reason"]


def collect(work: Path) -> list[Case]:
    """The finished cases of a sweep folder (each <work>/<case>/results.json), by angle."""
    cases = []
    for res in sorted(Path(work).glob(f"*/{RESULTS_JSON}")):
        r = read_results(res.parent)
        c = Case(float(r["alpha_deg"]), res.parent, res.parent.with_name(res.parent.name + LOG_SUFFIX),
                 status="done", results=r, wall_s=float(r.get("wall_time_s", math.nan)),
                 R_m=float(r["R_m"]))
        cases.append(c)
    if not cases:
        raise FileNotFoundError(f"no */{RESULTS_JSON} under {work}: run a sweep there first")
    return sorted(cases, key=lambda c: c.alpha_deg)


def table(cases: list[Case]) -> list[dict]:
    """Rows of W(alpha) with W/W90 (W90 from the same sweep) and the classical
    W(alpha)/W90 of the sweep's hopper shape (column brown_richards_ratio:
    Brown-Richards for the cone; shape.shape_class)."""
    law = shape_class(c.results for c in cases)
    flat = next((c for c in cases if c.alpha_deg == 90 and c.status == "done"), None)
    W90 = flat.results["W_g_s"] if flat else math.nan
    W90_err = reported_W_err_g_s(flat.results) if flat else math.nan
    rows = []
    for c in sorted(cases, key=lambda c: c.alpha_deg):
        r = c.results
        W = r.get("W_g_s", math.nan)
        W_err = reported_W_err_g_s(r)
        reason = c.reason
        if r and r.get("steady") is False and math.isfinite(W):
            reason = (f"not steady ({r.get('steady_reason') or 'see results.json'}): W over "
                      f"the whole window, its error {W_err:.1f} g/s covering the wander (the "
                      f"larger of the batch-means error, {r['W_err_g_s']:.1f} g/s, and the "
                      "largest distance of a third from W)")
        ratio = W / W90
        rows.append({
            **eq7_factors(r, flat.results if flat else {}),
            "alpha_deg": c.alpha_deg, "status": c.status, "W_g_s": W, "W_err_g_s": W_err,
            "W_err_stat_g_s": W_err,
            **{k: r.get(k, math.nan) if math.isfinite(W) else math.nan
               for k in ERROR_FIELDS[1:]},
            "W_err_num_source": r.get("W_err_num_source", "analysed before the GCI column"),
            "W_over_W90": ratio,
            "W_over_W90_err": (abs(ratio) * math.hypot(W_err / W, W90_err / W90)
                               if c is not flat else 0.0),
            "brown_richards_ratio": float(law.discharge_ratio(c.alpha_deg)),
            "law": law.discharge_law,
            "W_beverloo_g_s": r.get("W_beverloo_g_s", math.nan),
            "hopper_shape": law.name,
            **{k: r.get(k, math.nan if k != "flow_regime" else "") for k in PROFILE_FIELDS},
            "level": r.get("level", ""), "mesher": r.get("mesher", ""), "cells": r.get("cells", ""),
            "time_steps": r.get("time_steps", ""), "wall_time_s": r.get("wall_time_s", math.nan),
            "cpu_time_s": r.get("cpu_time_s", math.nan),
            "case_wall_time_s": c.wall_s, "commit": r.get("commit", ""), "reason": reason,
        })
    return rows


INTERNAL_FRICTION_BAND_DEG = (25.0, 30.0)
"""Effective angle of internal friction of glass beads: seed 000 Table I (25 deg)
and seed 002 Table 2 (30 deg)."""


def jenike_band_deg(law: type[HopperShape] = ConicalHopper) -> tuple[float, float]:
    """Jenike's mass-flow boundary of the shape (``law.mass_flow_limit_deg``: the
    cone's by default) over the measured wall friction (WALL_FRICTION_BAND_DEG) and
    internal friction (INTERNAL_FRICTION_BAND_DEG): (lowest, highest) half-angle
    below which mass flow is expected."""
    limits = [law.mass_flow_limit_deg(dw, de) for dw in WALL_FRICTION_BAND_DEG
              for de in INTERNAL_FRICTION_BAND_DEG]
    return min(limits), max(limits)


def jenike_expectation(alpha_deg: float, law: type[HopperShape] = ConicalHopper) -> str:
    """mass flow / funnel flow / either (inside the band) by Jenike's boundary;
    the flat silo is funnel flow."""
    lo, hi = jenike_band_deg(law)
    if alpha_deg >= 90.0 or alpha_deg > hi:
        return "funnel flow"
    return "mass flow" if alpha_deg < lo else "either (band)"


def _first_line(f) -> str:
    """The first sentence of a function's docstring (where a law comes from): up to a
    full stop before a capital, so 'ch. 4' does not end it."""
    text = " ".join((f.__doc__ or "").split())
    return re.split(r"\.\s+(?=[A-Z])", text)[0].rstrip(".")


def write_csv(rows: list[dict], path: Path, fields: list[str] = FIELDS) -> None:
    """The sweep's rows as CSV (records.write_csv), the sweep's columns by default."""
    records.write_csv(rows, path, fields)


def plot(rows: list[dict], path: Path, title: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    law = shape_class(rows)
    fig, ax = plt.subplots(figsize=(7, 4.5))
    a = np.linspace(10, 90, 161)
    ax.plot(a, law.discharge_ratio(a), "k-", lw=1.2, label=law.discharge_law)
    ok = [r for r in rows if r["status"] == "done" and math.isfinite(r["W_over_W90"])]
    if ok:
        al = np.array([r["alpha_deg"] for r in ok])
        ratio = np.array([r["W_over_W90"] for r in ok])
        W = np.array([r["W_g_s"] for r in ok])

        def rel(key):
            return np.array([r.get(key, math.nan) for r in ok]) / W * ratio

        band = rel("W_wall_band_g_s")
        if np.isfinite(band).any():
            ax.vlines(al + 1.2, np.minimum(ratio, ratio + band), np.maximum(ratio, ratio + band),
                      color="C2", lw=3, alpha=0.6, label="wall friction 15.3-17.7 deg (input)")
        num = rel("W_err_num_g_s")
        if np.isfinite(num).any():
            ax.errorbar(al, ratio, yerr=np.where(np.isfinite(num), num, 0.0), fmt="none",
                        ecolor="C0", elinewidth=6, alpha=0.35, label="± GCI (numerical)")
        ax.errorbar(al, ratio, yerr=[r["W_over_W90_err"] for r in ok], fmt="o", color="C3",
                    capsize=3, label="two-fluid model ± stat. error")
        missing = [f"{a:g}" for a, n in zip(al, num) if not np.isfinite(n)]
        if missing:
            ax.text(0.01, 0.02, f"no GCI at {', '.join(missing)} deg "
                    f"(see {path.with_suffix('.md').name})",
                    transform=ax.transAxes, fontsize=7, color="0.3")
    for r in rows:
        if r["status"] != "done" or not math.isfinite(r["W_over_W90"]):
            label = " failed" if r["status"] != "done" else " no W"
            ax.axvline(r["alpha_deg"], color="0.7", ls=":", lw=1)
            ax.text(r["alpha_deg"], 0.5, label, rotation=90, fontsize=7, color="0.4",
                    transform=ax.get_xaxis_transform())
    ax.set_xlabel("hopper half-angle alpha [deg from vertical]")
    ax.set_ylabel("W(alpha) / W(90)")
    ax.set_xlim(5, 95)
    ax.set_title(title)
    ax.legend(fontsize=8)
    records.save_figure(fig, path)


def write_markdown(rows: list[dict], path: Path, command: str, total_wall_s: float) -> None:
    """The sweep's table with the command that made it."""
    law = shape_class(rows)
    law_name = law.discharge_law
    commit = ", ".join(sorted({r["commit"] for r in rows if r["commit"]})) or "unknown"
    lines = [
        f"# W(alpha) against {law_name}",
        "",
        f"Made by `{command}` (cases run at commit {commit}); wall time of this "
        f"invocation {total_wall_s:.0f} s (a resumed sweep keeps its finished cases; each "
        "case's own solver wall and CPU time, summed over its restarts, are in the table). "
        "W90 from the same sweep; W/W90's error is statistical.  W's uncertainty split as "
        "ASME V&V 20 (hopperfoam.uncertainty): stat. = batch-means error over the steady "
        "window; num. = GCI x W from the mesh ladder of this model at this angle and level "
        "(validation/convergence/grid_*.csv); wall band = W(17.7 deg) - W(15.3 deg) wall "
        "friction, the measured range (validation/prediction/wall_band.csv).  The measurement's own "
        f"uncertainty (W90: {W90_ERR_G_S:g} g/s, seed 002) is the experiment's.",
        "",
        f"| alpha (deg) | status | W (g/s) | stat. (g/s) | num. (g/s) | wall band (g/s) | W/W90 "
        f"| {law_name} | Beverloo (g/s) | phi_b | level | cells | steps | wall time (s) "
        "| CPU (s) |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        num, band = r.get("W_err_num_g_s", math.nan), r.get("W_wall_band_g_s", math.nan)
        lines.append(
            f"| {r['alpha_deg']:g} | {r['status']} | {r['W_g_s']:.1f} | {r['W_err_g_s']:.2f} | "
            + (f"{num:.2f} | " if math.isfinite(num) else "- | ")
            + (f"{band:+.2f} | " if math.isfinite(band) else "- | ")
            + f"{r['W_over_W90']:.3f} +- {r['W_over_W90_err']:.3f} | "
            f"{r['brown_richards_ratio']:.3f} | {r.get('W_beverloo_g_s', math.nan):.1f} | "
            f"{r.get('phi_bulk', math.nan):.3f} | "
            f"{r['level']} | {r['cells']} | {r['time_steps']} | "
            f"{r['wall_time_s']:.0f} | {r.get('cpu_time_s', math.nan):.0f} |")
    # finished cases whose window is not steady (their W's error is the wander's);
    # failed ones are listed at the end
    notes = [f"- alpha = {r['alpha_deg']:g} deg: {r['reason']}" for r in rows
             if r["status"] == "done" and r.get("reason")]
    no_gci = [f"- alpha = {r['alpha_deg']:g} deg: {r['W_err_num_source']}" for r in rows
              if r["status"] == "done" and math.isfinite(r["W_g_s"])
              and not math.isfinite(r.get("W_err_num_g_s", math.nan))]
    if no_gci:
        lines += ["", "No numerical uncertainty (no converging ladder triplet), and why:", "",
                  *no_gci]
    if notes:
        lines += ["", "Finished cases whose W window is not steady (W with the error of its "
                  "wander), and why:", "", *notes]
    lines += [
        "",
        "Outlet analysis over each steady window (`hopperfoam analyze`; seed 002 flat silo: "
        "a = 0.35, b = 0.1, gamma = 1.2):",
        "",
        "| alpha (deg) | a | b | phi_c | v_c (m/s) | gamma (integral) | gamma (v_c²/2gR) "
        "| Eq. 7 / measured W | flow | Jenike |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        if r["status"] != "done" or not math.isfinite(r.get("a", math.nan)):
            continue
        lines.append(
            f"| {r['alpha_deg']:g} | {r['a']:.3f} +- {r['a_err']:.3f} | {r['b']:.3f} +- "
            f"{r['b_err']:.3f} | {r['phi_c']:.3f} | {r['v_c_m_s']:.3f} | {r['gamma_integral']:.3f} | "
            f"{r['gamma_vc']:.3f} | {r['W_eq7_over_measured']:.3f} | {r['flow_regime']} | "
            f"{jenike_expectation(r['alpha_deg'], law)} |")
    lo, hi = jenike_band_deg(law)
    lines += ["", f"Jenike: the {law.name} hopper's mass-flow boundary "
              f"({law.__name__}.mass_flow_limit_deg: {_first_line(law.mass_flow_limit_deg)}) "
              f"is {lo:.1f}-{hi:.1f} deg over wall friction "
              f"{WALL_FRICTION_BAND_DEG[0]:g}-{WALL_FRICTION_BAND_DEG[1]:g} deg (seed 000 Table I) and "
              f"internal friction {INTERNAL_FRICTION_BAND_DEG[0]:g}-"
              f"{INTERNAL_FRICTION_BAND_DEG[1]:g} deg "
              "(seed 000 Table I, seed 002); 'flow' is the model's own verdict (a stagnant point "
              "on a wall: funnel flow)."]
    lines += [
        "",
        "W/W90 split by Eq. 7 into the outlet centre speed, the outlet centre solid fraction "
        "and the profile shape (`eq7_*` in the CSV; their product is the Eq. 7 (v_c fit) ratio):",
        "",
        "| alpha (deg) | v_c/v_c90 | phi_c/phi_c90 | (1+a90+b90)/(1+a+b) | product | W/W90 "
        f"| {law_name} |",
        "|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        f = [r.get(k, math.nan) for k in EQ7_FACTORS]
        if r["status"] != "done" or not all(map(math.isfinite, f)):
            continue
        lines.append(f"| {r['alpha_deg']:g} | {f[0]:.3f} | {f[1]:.3f} | {f[2]:.3f} | "
                     f"{math.prod(f):.3f} | {r['W_over_W90']:.3f} | {r['brown_richards_ratio']:.3f} |")
    failed = [r for r in rows if r["status"] != "done"]
    for r in failed:
        lines.append(f"\nalpha = {r['alpha_deg']:g} failed: {r['reason']}")
    path.write_text("\n".join(lines) + "\n")


def plot_profiles(rows: list[dict], path: Path, title: str) -> None:
    """gamma, a, b, phi_c, the Eq. 7 closure, W from Eq. 7 against W measured and
    W/W90 against alpha (seed 002's figures)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    ok = [r for r in rows if r["status"] == "done" and math.isfinite(r.get("a", math.nan))]
    al = [r["alpha_deg"] for r in ok]
    fig, axes = plt.subplots(2, 3, figsize=(14, 7))
    ax = axes[0, 0]
    ax.plot(al, [r["gamma_integral"] for r in ok], "o-", label="gamma (centreline integral)")
    ax.plot(al, [r["gamma_vc"] for r in ok], "s--", label="v_c² / (2 g R)")
    ax.axhline(1.2, color="0.6", ls=":", label="seed 002, flat silo: 1.2")
    ax.set_ylabel("gamma")
    ax.legend(fontsize=7)
    ax = axes[0, 1]
    ax.errorbar(al, [r["a"] for r in ok], yerr=[r["a_err"] for r in ok], fmt="o-", capsize=3,
                label="a (v_z exponent)")
    ax.errorbar(al, [r["b"] for r in ok], yerr=[r["b_err"] for r in ok], fmt="s-", capsize=3,
                label="b (phi exponent)")
    ax.axhline(0.35, color="C0", ls=":", lw=0.8)
    ax.axhline(0.10, color="C1", ls=":", lw=0.8)
    ax.set_ylabel("self-similar exponents (dotted: seed 002 flat)")
    ax.legend(fontsize=7)
    ax = axes[1, 0]
    ax.errorbar(al, [r["phi_c"] for r in ok], yerr=[r["phi_c_err"] for r in ok], fmt="o-",
                capsize=3)
    ax.set_ylabel("phi_c (outlet centre)")
    ax.set_xlabel("hopper half-angle alpha [deg]")
    ax = axes[1, 1]
    ax.plot(al, [r["W_eq7_over_measured"] for r in ok], "o-", label="Eq. 7 (gamma integral)")
    ax.plot(al, [r["W_eq7_vc_over_measured"] for r in ok], "s--", label="Eq. 7 (v_c fit)")
    ax.axhline(1.0, color="0.6", lw=0.8)
    ax.set_ylabel("W from Eq. 7 / W measured")
    ax.set_xlabel("hopper half-angle alpha [deg]")
    ax.legend(fontsize=7)
    ax = axes[0, 2]
    W = [r["W_g_s"] for r in ok]
    W7 = [1e3 * r["W_eq7_kg_s"] for r in ok]
    ax.plot(W, W7, "o", color="C3")
    for r, x, y in zip(ok, W, W7):
        ax.annotate(f"{r['alpha_deg']:g}", (x, y), fontsize=7, xytext=(3, 3),
                    textcoords="offset points")
    lim = [0.9 * min(W + W7, default=1), 1.1 * max(W + W7, default=2)]
    ax.plot(lim, lim, "k-", lw=0.8, label="1:1")
    ax.set_xlabel("W measured at the outlet [g/s]")
    ax.set_ylabel("W from Eq. 7 [g/s]")
    ax.legend(fontsize=7)
    ax = axes[1, 2]
    law = shape_class(rows)
    a_br = np.linspace(10, 90, 161)
    ax.plot(a_br, law.discharge_ratio(a_br), "k-", lw=1, label=law.discharge_law)
    ax.plot(al, [r["W_over_W90"] for r in ok], "o", color="C3", label="model")
    ax.set_xlabel("hopper half-angle alpha [deg]")
    ax.set_ylabel("W / W90")
    ax.legend(fontsize=7)
    for ax in axes.ravel():
        if ax is not axes[0, 2]:
            ax.set_xlim(5, 95)
    fig.suptitle(title, fontsize=10)
    records.save_figure(fig, path)


# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""The flat silo against the orifice size (seed 002, section 3): Beverloo, Mankoc, gamma(R).

Rows over the cases of a sweep with several outlet radii (``hopperfoam sweep
--alpha 90 --R ...``): W(R) fitted by Beverloo (C, k), the outlet-centre solid
fraction phi_c(R) by Mankoc et al. (phi_inf, alpha1, alpha2), and gamma(R),
which seed 002 finds close to 1.2 whatever R.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from . import profiles, records
from .analysis import reported_W_err_g_s
from .reference import PHI_BULK, W90_G_S, W90_R_M  # PHI_BULK: Beverloo's rho_B = rho_p phi_B
from .scene import Material

SEED_BEVERLOO = (0.58, 1.5)
SEED_MANKOC = (0.561, 0.578, 0.358)
FIELDS = ["R_mm", "status", "W_g_s", "W_err_g_s", "W_beverloo_fit_g_s", "phi_c", "phi_c_err",
          "gamma_integral", "gamma_vc", "a", "b", "W_eq7_over_measured", "cells", "time_steps",
          "wall_time_s", "commit", "reason"]


def table(cases) -> list[dict]:
    rows = []
    for c in sorted(cases, key=lambda c: c.R_m or 0.0):
        r = c.results
        W, W_err, reason = r.get("W_g_s", math.nan), reported_W_err_g_s(r), c.reason
        if r and r.get("steady") is False:  # W with the error of its wander (issue 41)
            reason = (f"not steady ({r.get('steady_reason') or 'see results.json'}): W over "
                      f"the whole window, its error {W_err:.1f} g/s covering the wander")
        rows.append({
            "R_mm": 1e3 * (c.R_m if c.R_m is not None else r.get("R_m", math.nan)),
            "status": c.status, "W_g_s": W,
            "W_err_g_s": W_err, "W_beverloo_fit_g_s": math.nan,
            **{k: r.get(k, math.nan) for k in ("phi_c", "phi_c_err", "gamma_integral", "gamma_vc",
                                                "a", "b", "W_eq7_over_measured")},
            "cells": r.get("cells", ""), "time_steps": r.get("time_steps", ""),
            "wall_time_s": r.get("wall_time_s", math.nan), "commit": r.get("commit", ""),
            "reason": reason,
        })
    return rows


def fits(rows: list[dict], d_p_m: float, rho_p_kg_m3: float) -> dict:
    """Beverloo and Mankoc fits and gamma statistics over the finished rows
    (fills W_beverloo_fit_g_s in the rows); fits need three radii or more."""
    ok = [r for r in rows if r["status"] == "done" and math.isfinite(r["W_g_s"])]
    out: dict = {"n_radii": len(ok), "phi_bulk": PHI_BULK}
    if len(ok) < 3:
        out["error"] = f"{len(ok)} finished radii: the fits need at least 3"
        return out
    R = np.array([r["R_mm"] for r in ok]) * 1e-3
    W = np.array([r["W_g_s"] for r in ok]) * 1e-3
    rho_B = rho_p_kg_m3 * PHI_BULK
    bev = profiles.fit_beverloo(R, W, d_p_m, rho_B)
    for r in ok:
        D = 2e-3 * r["R_mm"]
        r["W_beverloo_fit_g_s"] = 1e3 * bev.C * rho_B * math.sqrt(profiles.G) * \
            max(D - bev.k * d_p_m, 0.0) ** 2.5
    out.update(beverloo_C=bev.C, beverloo_C_err=bev.C_se, beverloo_k=bev.k,
               beverloo_k_err=bev.k_se, beverloo_rel_rms=bev.rel_rms)
    phi = np.array([r["phi_c"] for r in ok])
    if np.all(np.isfinite(phi)):
        try:
            m = profiles.fit_mankoc(R * 1e3, phi)
            out.update(mankoc_phi_inf=m.phi_inf, mankoc_alpha1=m.alpha1,
                       mankoc_alpha2_per_mm=m.alpha2_per_mm)
        except (ValueError, RuntimeError) as err:
            out["mankoc_error"] = str(err)
    g = np.array([r["gamma_integral"] for r in ok])
    if np.all(np.isfinite(g)):
        out.update(gamma_mean=float(g.mean()), gamma_sd=float(g.std(ddof=1)))
    return out


def write_markdown(rows: list[dict], fit: dict, path: Path, command: str) -> None:
    commit = next((r["commit"] for r in rows if r["commit"]), "unknown")
    lines = [
        "# Flat silo against the orifice radius: Beverloo, Mankoc, gamma(R)",
        "",
        f"Made by `{command}` (commit {commit}).  Beverloo with rho_B = rho_p x "
        f"{PHI_BULK} (seed 002's measured bulk fraction).",
        "",
        "| R (mm) | status | W (g/s) | Beverloo fit (g/s) | phi_c | gamma (integral) | "
        "gamma (v_c) | a | b | Eq. 7 / W | cells | wall (s) |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        lines.append(
            f"| {r['R_mm']:g} | {r['status']} | {r['W_g_s']:.1f} +- {r['W_err_g_s']:.1f} | "
            f"{r['W_beverloo_fit_g_s']:.1f} | {r['phi_c']:.3f} | {r['gamma_integral']:.3f} | "
            f"{r['gamma_vc']:.3f} | {r['a']:.3f} | {r['b']:.3f} | {r['W_eq7_over_measured']:.3f} | "
            f"{r['cells']} | {r['wall_time_s']:.0f} |")
    lines.append("")
    if "beverloo_C" in fit:
        lines.append(f"- Beverloo: C = {fit['beverloo_C']:.3f} +- {fit['beverloo_C_err']:.3f}, "
                     f"k = {fit['beverloo_k']:.2f} +- {fit['beverloo_k_err']:.2f} "
                     f"(seed 002: C ~ {SEED_BEVERLOO[0]}, k ~ {SEED_BEVERLOO[1]}); "
                     f"relative rms {fit['beverloo_rel_rms']:.3f}")
    if "mankoc_phi_inf" in fit:
        lines.append(f"- Mankoc: phi_inf = {fit['mankoc_phi_inf']:.3f}, alpha1 = "
                     f"{fit['mankoc_alpha1']:.3f}, alpha2 = {fit['mankoc_alpha2_per_mm']:.3f} /mm "
                     f"(seed 002: {SEED_MANKOC[0]}, {SEED_MANKOC[1]}, {SEED_MANKOC[2]} /mm)")
    if "gamma_mean" in fit:
        lines.append(f"- gamma = {fit['gamma_mean']:.3f} +- {fit['gamma_sd']:.3f} (sd over R; "
                     "seed 002: ~1.2, independent of R)")
    for key in ("error", "mankoc_error"):
        if key in fit:
            lines.append(f"- {key}: {fit[key]}")
    path.write_text("\n".join(lines) + "\n")


def plot(rows: list[dict], fit: dict, path: Path, d_p_m: float, rho_p_kg_m3: float,
         title: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ok = [r for r in rows if r["status"] == "done" and math.isfinite(r["W_g_s"])]
    R = np.array([r["R_mm"] for r in ok])
    Rf = np.linspace(max(R.min() * 0.8, 2.0) if ok else 5, (R.max() if ok else 15) * 1.1, 100)
    fig, axes = plt.subplots(1, 3, figsize=(13, 4))
    ax = axes[0]
    ax.errorbar(R, [r["W_g_s"] for r in ok], yerr=[r["W_err_g_s"] for r in ok], fmt="o",
                color="C3", capsize=3, label="two-fluid model")
    rho_B = rho_p_kg_m3 * PHI_BULK

    def bev(C, k):
        return 1e3 * C * rho_B * math.sqrt(profiles.G) * np.clip(2e-3 * Rf - k * d_p_m, 0, None) ** 2.5

    if "beverloo_C" in fit:
        ax.plot(Rf, bev(fit["beverloo_C"], fit["beverloo_k"]), "-", color="C3",
                label=f"Beverloo fit C = {fit['beverloo_C']:.2f}, k = {fit['beverloo_k']:.2f}")
    ax.plot(Rf, bev(*SEED_BEVERLOO), "k--", lw=1, label="Beverloo C = 0.58, k = 1.5")
    ax.plot([1e3 * W90_R_M], [W90_G_S], "ks", label="measured (seed 002)")
    ax.set_xlabel("R [mm]")
    ax.set_ylabel("W [g/s]")
    ax.legend(fontsize=7)
    ax = axes[1]
    ax.errorbar(R, [r["phi_c"] for r in ok], yerr=[r["phi_c_err"] for r in ok], fmt="o",
                color="C0", capsize=3, label="model phi_c")
    if "mankoc_phi_inf" in fit:
        ax.plot(Rf, fit["mankoc_phi_inf"] * (1 - fit["mankoc_alpha1"] *
                                             np.exp(-fit["mankoc_alpha2_per_mm"] * Rf)),
                "-", color="C0", label="Mankoc fit")
    a0, a1, a2 = SEED_MANKOC
    ax.plot(Rf, a0 * (1 - a1 * np.exp(-a2 * Rf)), "k--", lw=1, label="seed 002 fit")
    ax.set_xlabel("R [mm]")
    ax.set_ylabel("phi_c")
    ax.legend(fontsize=7)
    ax = axes[2]
    ax.plot(R, [r["gamma_integral"] for r in ok], "o-", label="gamma (integral)")
    ax.plot(R, [r["gamma_vc"] for r in ok], "s--", label="v_c² / (2 g R)")
    ax.axhline(1.2, color="0.5", ls=":", label="seed 002: 1.2")
    ax.set_xlabel("R [mm]")
    ax.set_ylabel("gamma")
    ax.legend(fontsize=7)
    fig.suptitle(title, fontsize=10)
    records.save_figure(fig, path)


def write_report(cases, csv_path: Path, png: Path, title: str, command: str) -> bool:
    """The flat silo over the orifice radius: table (CSV + markdown with the command
    and the Beverloo / Mankoc fits) and figure; True if every case finished."""
    mat = Material()
    rows = table(cases)
    fit = fits(rows, mat.d_p_m, mat.rho_p_kg_m3)
    csv_path.parent.mkdir(parents=True, exist_ok=True)
    records.write_csv(rows, csv_path, FIELDS)
    write_markdown(rows, fit, csv_path.with_suffix(".md"), command)
    plot(rows, fit, png, mat.d_p_m, mat.rho_p_kg_m3, title)
    print(csv_path.with_suffix(".md").read_text())
    return all(r["status"] == "done" and math.isfinite(r["W_g_s"]) for r in rows)

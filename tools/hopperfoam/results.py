# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""Results of a finished run: results.json, W(t) as CSV and PNG, a printed summary.

Reads the case's time series (:mod:`hopperfoam.series`), applies the rules of
:mod:`hopperfoam.analysis`, and writes what a user reads.  Fluxes and volumes
of the mesh are scaled to the whole hopper by its shape (``shape.to_full``,
:mod:`hopperfoam.shape`), which also gives the fill volume; results.json names
the shape (``hopper_shape``).
"""

from __future__ import annotations

import csv
import json
import math
import sys
from pathlib import Path

import numpy as np

from . import face_force, fill, outlet, records, series, uncertainty
from .analysis import batch_means, cumulative, solids_balance, stop_window
from .cap import case_cap_stats
from .case import refuse_edits
from .folder import read_mesh, read_run, read_scene
from .layout import (
    ALPHA_FIELD,
    CORRUPT_DIR,
    FLOW_OUTPUTS,
    PARAMETERS_JSON,
    RESULTS_JSON,
    RUN_JSON,
    SOLIDS_INVENTORY,
    SOLIDS_OUTLET,
    SOLIDS_TOP,
    W_CSV,
    W_PNG,
)
from .monitor import VERDICT_JSON
from .records import CorruptRecord, code_commit, read_json
from .reference import PHI_BULK, measured_W_g_s
from .run import RunError, set_aside_cut_times
from .scene import WALL_MODELS
from .shape import shape_of


def analyze(case: Path) -> dict:
    case = Path(case)
    scene = read_scene(case)
    run_path = case / RUN_JSON
    if not run_path.exists():
        raise RunError(f"{run_path} not found: run the case first (`hopperfoam run {case}`)")
    run = read_run(case, "run the case again (`hopperfoam clean`, then `hopperfoam run`)")
    if run["status"] == "failed":
        raise RunError(f"the run in {case} failed ({run['reason']}): no result to analyze")
    if run["status"] == "interrupted":
        raise RunError(f"the run in {case} was {run['reason']}: `hopperfoam run --resume "
                       f"{case}` finishes it, then analyze")
    refuse_edits(case, "the analysis")
    for name in set_aside_cut_times(case):  # what a kill during a write leaves
        print(f"[hopperfoam] analyze {case}: time {name} has a file that was not written whole "
              f"(cut): set aside in {CORRUPT_DIR}/{name}; the analysis uses the times before it",
              file=sys.stderr)

    shape = shape_of(scene.geometry, scene.numerics.mesh_3d)
    to_full = shape.to_full
    rho = scene.material.rho_p_kg_m3
    t, out_flux = series.patch_flux(case, SOLIDS_OUTLET)
    t_top, top_flux = series.patch_flux(case, SOLIDS_TOP)
    t_inv, inv = series.vol_integral(case, SOLIDS_INVENTORY)
    W = out_flux * to_full  # kg/s, full silo

    rule = scene.run.stop_rule
    window, _ = stop_window(t, W, rule)
    if window is None:
        raise RunError(
            f"only {t[-1]:.3f} s simulated in {case}: shorter than the steady window "
            f"({rule.short_window_s:g} s); raise end_time_s"
        )

    balance, discharged = solids_balance(t, W, t_top, top_flux * to_full, inv * rho * to_full)
    fill_analytic_kg = fill.fill_mass_kg(scene, shape)
    top_kg = float(np.sum(0.5 * (top_flux[1:] + top_flux[:-1]) * np.diff(t_top))) * to_full
    retries = run.get("retries", [])
    inside = [x["crash_s"] for x in retries if x.get("crash_s", -1.0) >= window.t_start_s]
    if inside:
        window.steady = False
        window.reason = (f"crash restart(s) at t = {', '.join(f'{s:.3g}' for s in inside)} s "
                         "inside the window" + (f"; {window.reason}" if window.reason else ""))
    alpha = series.field_min_max(case, ALPHA_FIELD)
    speed = series.field_min_max(case, "mag(U.particles)")
    mesh_report = read_mesh(case)

    results = {
        "case": str(case),
        "scene": scene.name,
        "alpha_deg": scene.geometry.alpha_deg,
        "R_m": scene.geometry.R_m,
        "level": scene.numerics.level,
        "mesher": scene.numerics.mesher,
        "mesh_3d": scene.numerics.mesh_3d,
        "hopper_shape": shape.name,
        "W_per_depth_kg_s_m": (window.W_kg_s / shape.plane_depth_m if shape.plane_depth_m
                               else math.nan),
        "W_beverloo_g_s": 1e3 * shape.beverloo_kg_s(scene.material.d_p_m,
                                                    scene.material.rho_p_kg_m3 * PHI_BULK),
        "W_kg_s": window.W_kg_s,
        "W_err_kg_s": window.W_err_kg_s,
        "W_g_s": 1e3 * window.W_kg_s,
        "W_err_g_s": 1e3 * window.W_err_kg_s,
        "steady": window.steady,
        "steady_reason": window.reason,
        "steady_window_s": [window.t_start_s, window.t_end_s],
        "steady_thirds_kg_s": window.thirds_kg_s,
        "steady_thirds_err_kg_s": window.thirds_err_kg_s,
        "steady_trend_t": window.trend_t,
        "steady_drift_kg_s": window.drift_kg_s,
        "batch_se_kg_s": window.batch_se_kg_s,
        "batch_r1": window.batch_r1,
        "steady_tau_s": window.tau_s,
        "steady_rule": "MSER-truncated start-up, window >= steady_min_window_s (after a "
                       "developed start steady_min_window_developed_s) with W_err < "
                       "steady_rel_err W, or >= steady_short_window_s with W_err < "
                       "steady_target_rel_err W, and >= "
                       "steady_window_taus correlation times of W, 10 batch "
                       "means without significant or with < steady_drift_tol drift; "
                       "W_err = batch-means SE x sqrt((1+r1)/(1-r1)) for lag-1 "
                       "autocorrelation r1 > 0 (+ drift/sqrt12 if the trend is significant)",
        "mass_balance_error": balance.error,
        "mass_initial_kg": balance.initial_kg,
        "mass_final_kg": balance.final_kg,
        "mass_discharged_kg": balance.discharged_kg,
        # a developed start (run.start_from) is not the fill
        "fill": scene.run.fill if not scene.run.start_from else "developed",
        "fill_mass_kg": fill_analytic_kg,
        "fill_mass_vs_analytic": (balance.initial_kg / fill_analytic_kg - 1.0
                                  if not scene.run.start_from else float("nan")),
        "mass_out_top_kg": top_kg,
        "mass_out_top_fraction": top_kg / balance.initial_kg,
        "alpha_min": float(alpha.min.min()),
        "alpha_max": float(alpha.max.max()),
        "phi_max": scene.granular.phi_max,
        "U_particles_max_m_s": float(speed.max.max()),
        "U_particles_max_at": speed.max_location[int(np.argmax(speed.max))],
        "cells": mesh_report["cells"],
        "time_steps": run["time_steps"],
        "sim_time_s": run["sim_time_s"],
        "wall_time_s": run["wall_time_s"],
        "cpu_time_s": run.get("cpu_time_s", float("nan")),
        "run_status": run["status"],
        "retries": retries,
        "resumed_from_s": run.get("resumed_from_s", []),
        "verdict": _verdict_of(case, window),
        "wall_model": scene.granular.wall_model,
        "wall_model_description": WALL_MODELS[scene.granular.wall_model],
        "drag": scene.granular.drag,
        "solver": run["solver"],
        "parameters": (read_json(case / PARAMETERS_JSON) if (case / PARAMETERS_JSON).exists()
                       else "not recorded (a case made before parameters.json)"),
        "build": run.get("build", "unknown"),
        "allocator": run.get("allocator", "glibc"),
        "commit": code_commit(),
    }
    results.update(_flow_keys(case, scene, window))
    results.update(uncertainty.columns(scene, results["W_g_s"], results["W_err_g_s"]))
    try:
        results["viscosity_cap"] = case_cap_stats(case, scene.granular.max_nut_m2_s)
    except (FileNotFoundError, ValueError) as err:  # nothing written after t = 0
        results["viscosity_cap"] = {"error": str(err)}
    if face_force.written_times(case):  # run.write_closures in the project's build
        results["face_force"] = face_force.case_face_force(case).to_dict()
    old = case / RESULTS_JSON
    try:  # written anew: an earlier analysis's keys (fits it could make) do not stay;
        if old.exists():  # a damaged one is said to be replaced
            read_json(old, "this analysis writes it anew")
    except CorruptRecord as err:
        print(f"[hopperfoam] warning: {err}", file=sys.stderr)
    old.write_text(json.dumps(results, indent=2) + "\n")
    write_w_csv(case / W_CSV, t, W, discharged)
    plot_w(case / W_PNG, t, W, window, scene.name,
           reference_g_s=measured_W_g_s(scene.geometry.alpha_deg, scene.geometry.R_m,
                                        shape.name))
    return results


def _verdict_of(case: Path, window) -> str:
    """The monitor's verdict; a finished run whose W window is not steady is
    "not steady" (written back to verdict.json with the reason)."""
    path = case / VERDICT_JSON
    if not path.exists():
        return "unknown"
    v = json.loads(path.read_text())
    if v["verdict"] in ("stable", "not steady"):
        v["verdict"] = "stable" if window.steady else "not steady"
        v["steady_reason"] = window.reason
        path.write_text(json.dumps(v, indent=2) + "\n")
    return v["verdict"]


def _flow_keys(case: Path, scene, window) -> dict:
    """The outlet / centreline / bed analysis over the steady window (issue 5),
    with its CSVs and figures; a run without interval means gets a reason instead."""
    try:
        flow = outlet.analyze(case, scene, (window.t_start_s, window.t_end_s), window.W_kg_s)
    except (FileNotFoundError, ValueError, RuntimeError) as err:  # RuntimeError: matplotlib.tri
        stale = [n for n in FLOW_OUTPUTS if (case / n).exists()]
        for name in stale:  # an earlier analysis's profiles are not this one's
            (case / name).unlink()
        print(f"[hopperfoam] analyze {case}: no outlet profiles ({type(err).__name__}: {err}): "
              "the fits (phi_c, a, b, gamma) are left out of results.json"
              + (f"; removed the earlier analysis's {', '.join(stale)}" if stale else ""),
              file=sys.stderr)
        return {"profiles_error": f"{type(err).__name__}: {err}"}
    outlet.plot(flow, case, scene.name)
    flow.keys["profile_window_s"] = [window.t_start_s, window.t_end_s]
    flow.keys.pop("profiles_error", None)
    return flow.keys


def write_w_csv(path: Path, t: np.ndarray, W: np.ndarray, discharged: np.ndarray) -> None:
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["t_s", "W_kg_s", "discharged_kg"])
        for row in zip(t, W, discharged):
            w.writerow([f"{v:.8g}" for v in row])


def plot_w(path: Path, t: np.ndarray, W: np.ndarray, window, title: str,
           reference_g_s: float | None = None) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 4))
    ax.plot(t, 1e3 * W, lw=0.8, color="0.5", label="outlet flux per time step")
    mass = np.concatenate([[0.0], cumulative(t, W)])
    tt = np.concatenate([[0.0], t])
    edges = np.linspace(window.t_start_s, window.t_end_s, len(window.batch_means_kg_s) + 1)
    means = batch_means(tt, mass, window.t_start_s, window.t_end_s, len(window.batch_means_kg_s))
    ax.stairs(1e3 * means, edges, color="C0", lw=1.5, label="batch means")
    ax.axvspan(window.t_start_s, window.t_end_s, color="C0", alpha=0.08,
               label="steady window" if window.steady else "window (NOT steady)")
    ax.axhline(1e3 * window.W_kg_s, color="C3", lw=1.2,
               label=f"W = {1e3 * window.W_kg_s:.1f} ± {1e3 * window.W_err_kg_s:.1f} g/s")
    if reference_g_s is not None:
        ax.axhline(reference_g_s, color="k", ls="--", lw=1,
                   label=f"measured {reference_g_s} g/s (seed 002, 90°, R = 10 mm)")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("solids mass flow rate W [g/s]")
    top = max(1e3 * float(np.percentile(W, 99)), 1e3 * window.W_kg_s) * 1.3
    ax.set_ylim(0, top)
    ax.set_title(title)
    ax.legend(fontsize=8, loc="upper right")
    records.save_figure(fig, path)


def summary_line(results: dict) -> str:
    num = results.get("W_err_num_g_s", math.nan)
    band = results.get("W_wall_band_g_s", math.nan)
    return (f"W = {results['W_g_s']:.1f} +- {results['W_err_g_s']:.1f} g/s (stat.) "
            + (f"+- {num:.1f} g/s (num., GCI) " if math.isfinite(num) else "(num. unknown) ")
            + (f"{band:+.1f} g/s over the wall friction band " if math.isfinite(band) else "")
            + f"(steady window {results['steady_window_s'][0]:.2f}-"
            f"{results['steady_window_s'][1]:.2f} s{'' if results['steady'] else ', NOT steady'}); "
            f"mass balance error {results['mass_balance_error']:.1e}; "
            f"{results['cells']} cells, {results['time_steps']} steps, "
            f"wall time {results['wall_time_s']:.0f} s"
            + (f"; {len(results['retries'])} restart(s) after a crash (run.json)"
               if results.get("retries") else ""))


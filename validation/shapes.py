# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""The plane-wedge and pyramidal hoppers against what their seeds measured (issue 31).

Five checks, each a set of runs of today's model (the scene defaults) with the
seed's geometry and grains, and the numbers side by side in
validation/model/shapes.{md,csv,png}:

1. seed 001's DEM wedge (theta_w = 15 deg, 1 mm glass beads, rho_p 2500, e 0.88,
   mu_p 0.5, frictionless walls, free surface at r2 ~ 12 cm from the apex): the
   centreline stresses sigma_rr, sigma_thetatheta from the model's particle
   pressure and viscous stress (below), the peak sigma_rr, the stress ratio k,
   the exit stress, v_r r, and mu = (s_tt - s_rr)/(s_tt + s_rr) against I, beside
   Savage's radial flow in closed form (hopperfoam.laws.RadialFlow);
2. the same wedge over the orifice width, with a bin on top so that W is steady:
   W^(2/3) linear in r1 = R / sin(theta_w) gives alpha of A ~ (r1 - alpha d)^1.5
   (the DEM: 1.6);
3. seed 001's quasi-2D experiment (theta_w = 20 deg, 1.86 mm glass beads, rho_p
   2470, e 0.9, 1.2 cm deep; glass front and back walls mu 0.15, side walls 0.5):
   the Beverloo fit's alpha of (m/rho_p)^(2/3)/d against D_o/d, with the walls
   (slab) and without (infinitely deep);
4. seed 003's ranking: plane-wedged (22 deg), space-wedged (22/28 deg, 2:1 orifice)
   and flat-bottomed, the same orifice D x B (scaled to 20 x 10 mm for 1 mm
   beads: seed 003's D = 8.6 d and B = 4.3 d are below the 5 d this suite
   meshes), L = 3.3 D, H = 2.88 D; W, the time W reaches its plateau, and W over
   the discharge (independent of the fill height?);
5. seed 000's flow types of plane wedges under a vertical bin, glass beads on
   Lucite (delta_w 15.3 deg): the model's verdict (a stagnant point on the wall
   = funnel flow) at 20-70 deg against Table I (mass flow below 30 deg, stagnant
   material always above 50) and Jenike's plane limit min(90 - delta_w, 60).

The centreline stress (check 1): sigma = p I - tau, compressive positive, with p
the Lun kinetic-collisional pressure of the run's phi and Theta (the model's
restitution, Chialvo-Sundaresan g0) plus the Johnson-Jackson frictional pressure
(hopperfoam.closures), tau = 2 rho_p phi nu (D - tr(D) I / 3), nu the run's
nut.particles (kinetic + frictional), D from the window-mean velocity on the
centreline (dv_z/dz, and dv_x/dx = v_x(x)/x of the first column); the bulk
viscosity is left out.  r is the distance from the wedge's apex, R / tan(theta_w)
below the orifice plane.

    .venv/bin/python validation/shapes.py [-j 2] [--work runs/shapes31] [--checks 1 2 3 4 5]
        [--level fine] [--set GROUP.FIELD=VALUE ...] [--only PATTERN ...] [--report-only]
"""

from __future__ import annotations

import fnmatch
import json
import math
import sys
from pathlib import Path

import numpy as np

from hopperfoam import batch, closures, records, sampling, series, tables
from hopperfoam.analysis import steady_window
from hopperfoam.folder import read_scene, time_dirs
from hopperfoam.laws import RadialFlow
from hopperfoam.layout import RESULTS_JSON
from hopperfoam.reference import PHI_BULK
from hopperfoam.scene import compose, merged, parse_sets
from hopperfoam.shape import shape_of

HERE = Path(__file__).resolve().parent
OUT = HERE / "model" / "shapes.csv"

# ---------------------------------------------------------------- the seeds' numbers
DEM001 = {"peak_sigma_Pa": 500.0, "k": 2.1, "exit_over_peak": (0.10, 0.15), "mu_s": 0.365,
          "mu_slope": 0.827, "I_min": 0.02, "alpha_d": 1.6, "r2_m": 0.12}
"""Seed 001, Sect. 2 (Figs. 2-4, 7): 5000 dyn/cm2, k ~ 2.1, exit 10-15 % of the peak,
mu = 0.365 + 0.827 I (I > 0.02), A ~ (r1 - 1.6 d)^1.5, free surface r ~ 12 cm."""
EXP001 = {"alpha_d_walls": 0.78}
"""Seed 001, Sect. 3 (Fig. 12): the quasi-2D experiment's Beverloo alpha, with the walls."""
TABLE_I_000 = {"theta_w1_deg": 30.0, "theta_w2_deg": 50.0, "delta_w_deg": 15.3}
"""Seed 000, Table I (glass beads): mass flow below theta_w1 whatever H/W, stagnant
material always above theta_w2; wall friction on Lucite."""

# ---------------------------------------------------------------- the runs

DEM_MATERIAL = {"material": {"d_p_m": 0.001, "rho_p_kg_m3": 2500.0, "e_n": 0.88,
                             "friction_angle_deg": math.degrees(math.atan(0.5))},
                "granular": {"specularity": 0.0, "wall_friction_angle_deg": 0.0}}
"""Seed 001's DEM grains (e 0.88, mu_p 0.5) on frictionless walls (no wall shear)."""
EXP_MATERIAL = {"material": {"d_p_m": 0.00186, "rho_p_kg_m3": 2470.0, "e_n": 0.9,
                             "friction_angle_deg": math.degrees(math.atan(0.5))},
                "granular": {"wall_friction_angle_deg": math.degrees(math.atan(0.5)),
                             "front_wall_friction_angle_deg": math.degrees(math.atan(0.15))}}
"""Seed 001's 1.86 mm glass beads, side walls mu 0.5, glass front and back walls 0.15
(its calibrated DEM's friction coefficients)."""

CHECK1_DO_M = (0.010, 0.015, 0.020, 0.025)
CHECK1_LADDER = ("fine07", "fine05")
"""Check 1's runs again on these levels (each refines every cell by sqrt 2 from the
1 d of --level fine; 1.41 d puts under 4 cells on the 10 mm slot's half-width): the
peak, k and check 2's alpha on a ladder."""
PHI_HOPPER = 0.583
"""The solid fraction on check 1's centreline, mid-hopper (c1_Do10mm, 4-8 cm from the apex)."""
CHECK1_DIAGNOSTIC = {"granular": {"mu_s": DEM001["mu_s"] / PHI_HOPPER,
                                  "mu_I_slope": DEM001["mu_slope"] / PHI_HOPPER}}
"""A diagnostic, not the model: the frictional viscosity is mu(I) p_f / (rho_p gammaDot)
and the phase momentum carries phi rho_p nu, so the model's shear stress is
phi mu(I) p_f (measured: mu_eff = phi mu(I) to 1 %); with mu(I) divided by the
hopper's phi the shear is the DEM fit's mu(I) p_f."""
CHECK2_DO_M = (0.010, 0.015, 0.020, 0.025)
CHECK3_DO_M = (0.015, 0.020, 0.025, 0.030)
CHECK5_ALPHAS = (20.0, 30.0, 40.0, 50.0, 60.0, 70.0)
DRAIN_RUN = {"stop_when_steady": False, "write_interval_s": 0.05,
             "steady_min_window_s": 0.1}
"""A run that drains its fill: to a fixed end time, fields every 0.05 s."""


CHECK1_R2_START_M = 0.16
"""Check 1's fill: to 16 cm from the apex, so that the flow is developed when the
draining surface passes r2 = 12 cm, where the stresses are averaged."""
CHECK1_SURFACE_BAND_M = (0.115, 0.125)
"""The averaging window: while the surface is within 12 +- 0.5 cm of the apex."""


def check1_scene(D_o: float, level: str, start_m: float = CHECK1_R2_START_M,
                 end_time_s: float = 0.6) -> dict:
    """Seed 001's DEM wedge filled to ``start_m`` (16 cm) from the apex (a shallow bin
    above the hopper's top, 5 mm below the surface), fields every 0.01 s: the stresses
    are averaged while the draining surface passes r2 = 12 cm (CHECK1_SURFACE_BAND_M),
    the DEM's fill-cut-flow state (it kept r2 by short windows of 30 cycles)."""
    R, th = D_o / 2, math.radians(15.0)
    fill = start_m - R / math.tan(th)
    Hc = fill - 0.005
    return merged(DEM_MATERIAL, {
        "geometry": {"shape": "wedge", "alpha_deg": 15.0, "R_m": R, "Rs_m": R + Hc * math.tan(th),
                     "fill_height_m": fill, "cylinder_height_m": 0.03, "depth_m": 0.01},
        "numerics": {"level": level},
        "run": {**DRAIN_RUN, "write_interval_s": 0.01, "end_time_s": end_time_s}})


CHECK1_DEEP_START_M = 0.22
"""Check 1's diagnostic of the start: filled to 22 cm, so that the flow has drained
longer (the 25 mm slot's surface reaches 12 cm after 0.2 s from 16 cm)."""


def surface_window(case: Path, band_m: tuple[float, float]) -> tuple[float, float]:
    """The times the draining surface of check 1's wedge is within ``band_m`` of the
    apex: the wedge's fill between the exit arc r1 and the surface r_s is
    proportional to r_s^2 - r1^2, so r_s = sqrt(r1^2 + f (r_0^2 - r1^2)) with f the
    fraction still in the hopper and r_0 the initial surface."""
    scene = read_scene(case)
    geo = scene.geometry
    r1 = geo.R_m / math.sin(math.radians(geo.alpha_deg))
    r0 = geo.fill_m + geo.R_m / math.tan(math.radians(geo.alpha_deg))
    data = np.genfromtxt(case / "W_t.csv", delimiter=",", names=True)
    res = json.loads((case / RESULTS_JSON).read_text())
    f = 1.0 - data["discharged_kg"] / res["mass_initial_kg"]
    r_s = np.sqrt(r1**2 + np.clip(f, 0, 1) * (r0**2 - r1**2))
    inside = np.flatnonzero((r_s <= band_m[1]) & (r_s >= band_m[0]))
    if not len(inside):
        raise ValueError(f"{case}: the surface never passed {band_m} m from the apex")
    return float(data["t_s"][inside[0]]), float(data["t_s"][inside[-1]])


WIDE_BIN = {"geometry": {"Rs_m": 0.08}, "run": {"end_time_s": 1.5}}
"""Check 2's diagnostic: the bin's half-width 8 cm instead of 4 (D_o up to 0.16 of it)."""
WIDE_25 = {"numerics": {"max_co": 0.15, "max_alpha_co": 0.15}}
"""The 25 mm orifice under the wide bin: half the Courant limits (it diverged twice
at 0.3, with phi 0.725 > phi_max at 0.5 s, with faceMomentum)."""


def check2_scene(D_o: float, level: str) -> dict:
    """The DEM wedge over D_o under a bin (half-width 4 cm, head 22 cm): W is the
    plateau of W(t) (:func:`plateau`)."""
    return merged(DEM_MATERIAL, {
        "geometry": {"shape": "wedge", "alpha_deg": 15.0, "R_m": D_o / 2, "Rs_m": 0.04,
                     "cylinder_height_m": 0.30, "fill_head_m": 0.22, "depth_m": 0.01},
        "numerics": {"level": level}, "run": {"end_time_s": 2.0}})


def check3_scene(D_o: float, walls: bool, level: str) -> dict:
    """Seed 001's quasi-2D hopper: 20 deg, 1.2 cm deep, bin half-width 5 cm, head 30 cm
    (with the walls the flow takes 0.6-0.8 s to develop: a head of 12 cm drained
    before it had); W the plateau of W(t)."""
    return merged(EXP_MATERIAL, {
        "geometry": {"shape": "wedge", "alpha_deg": 20.0, "R_m": D_o / 2, "Rs_m": 0.05,
                     "cylinder_height_m": 0.40, "fill_head_m": 0.30, "depth_m": 0.012,
                     "front_back_walls": walls},
        "numerics": {"level": level}, "run": {"end_time_s": 2.5, "steady_min_window_s": 0.5}})


FRICTIONLESS = {"granular": {"specularity": 0.0, "wall_friction_angle_deg": 0.0}}
"""Check 4's diagnostic: walls without shear."""
SEED003_D_M, SEED003_B_M = 0.020, 0.010
"""The orifice of check 4 (seed 003's D x B, 2:1, scaled to 20 d x 10 d)."""


def check4_scene(kind: str, level: str) -> dict:
    """Seed 003's three hoppers on one orifice D x B: L = 3.3 D at the top, H = 2.88 D."""
    D, B = SEED003_D_M, SEED003_B_M
    H, L = 2.88 * D, 3.3 * D
    run = {**DRAIN_RUN, "end_time_s": 0.6}
    if kind == "plane":  # x walls at 22 deg, vertical y walls B apart: a wedge with walls
        geo = {"shape": "wedge", "alpha_deg": 22.0, "R_m": D / 2,
               "Rs_m": D / 2 + H * math.tan(math.radians(22.0)), "depth_m": B,
               "front_back_walls": True}
    elif kind == "space":  # x walls at 22, y walls at 28 deg
        geo = {"shape": "pyramid", "alpha_deg": 22.0, "alpha_y_deg": 28.0, "R_m": D / 2,
               "R_y_m": B / 2, "Rs_m": D / 2 + H * math.tan(math.radians(22.0))}
    else:  # flat-bottomed: vertical walls, the slot D x B in a floor L x B
        geo = {"shape": "wedge", "alpha_deg": 90.0, "R_m": D / 2, "Rs_m": L / 2, "depth_m": B,
               "front_back_walls": True}
    Hc = 0.0 if kind == "flat" else H
    fill = max(H, Hc + 0.002)
    geo.update(fill_height_m=fill, cylinder_height_m=fill - Hc + 0.02)
    return {"geometry": geo, "numerics": {"level": level}, "run": run}


def check5_scene(alpha: float, level: str) -> dict:
    """Seed 000's plane wedge under a vertical bin: slot 2 cm, bin 18 cm wide (W), head
    above the hopper H_bin = W (H/W > 1 with the hopper's), glass on Lucite."""
    return {"geometry": {"shape": "wedge", "alpha_deg": alpha, "R_m": 0.01, "Rs_m": 0.09,
                         "cylinder_height_m": 0.24, "fill_head_m": 0.18, "depth_m": 0.01},
            "numerics": {"level": level}, "run": {"end_time_s": 3.0}}


def check1_runs(level: str) -> list[tuple[str, float, str, dict]]:
    """Check 1's runs as (name, D_o, rung, scene), in the report's order: the four
    orifices at ``level``, the mu(I)/phi diagnostic, the deeper start (rung
    'fill22') and the ladder (rung = its level)."""
    out = [(f"c1_Do{D * 1e3:g}mm", D, "", check1_scene(D, level)) for D in CHECK1_DO_M]
    out.append(("c1_Do10mm_muphi", 0.010, "",
                merged(check1_scene(0.010, level), CHECK1_DIAGNOSTIC,
                       {"run": {"end_time_s": 1.5}})))  # it starts slowly
    out += [(f"c1_Do{D * 1e3:g}mm_fill22", D, "fill22",
             check1_scene(D, level, CHECK1_DEEP_START_M, 1.2)) for D in (0.010, 0.025)]
    out += [(f"c1_Do{D * 1e3:g}mm_{lv}", D, lv, check1_scene(D, lv))
            for lv in CHECK1_LADDER for D in CHECK1_DO_M]
    return out


FACE_MOMENTUM = {"numerics": {"face_momentum": True}}
"""Check 4's diagnostic: twoPhaseEulerFoam's faceMomentum instead of the plane shapes'
cell-centred momentum (scene.FACE_MOMENTUM_OF_SHAPE); its runs are named *_faceU."""


def check4_runs(level: str) -> dict[str, dict]:
    """Seed 003's three hoppers, and the diagnostics of their W: wall friction, the
    mesh level, the pyramid mesher against the slab, the front and back walls, the
    3D mesh against the planar one (hex layers of 1 and 0.5 mm), and faceMomentum."""
    out = {f"c4_{k}": check4_scene(k, level) for k in ("plane", "space", "flat")}
    # the walls without shear
    out |= {f"c4_{k}_nofriction": merged(check4_scene(k, level), FRICTIONLESS)
            for k in ("space", "flat")}
    # the pyramid's mesh: one level finer, and y walls at 10 deg (nearly the
    # plane-wedged hopper's vertical ones, meshed as a pyramid)
    out["c4_space_fine07"] = merged(check4_scene("space", level), {"numerics": {"level": "fine07"}})
    out["c4_space_ay10"] = merged(check4_scene("space", level), {"geometry": {"alpha_y_deg": 10.0}})
    # the plane-wedged hopper under a bin 6 cm high (its own fill drains in 0.3 s)
    tall = {"geometry": {"fill_height_m": 2.88 * SEED003_D_M + 0.06, "cylinder_height_m": 0.08}}
    out["c4_plane_tall"] = merged(check4_scene("plane", level), tall)
    # without the front and back walls (infinitely deep): planar, and in 3D (hex
    # layers between two symmetry planes, no wall in y), and 2 mm deep (the half
    # depth one layer of 0.5 mm): one flow, three meshes
    deep, in3d = {"geometry": {"front_back_walls": False}}, {"numerics": {"mesh_3d": True}}
    thin = {"geometry": {"depth_m": 0.002}}
    meshes = {"c4_plane_tall_deep": merged(check4_scene("plane", level), tall, deep),
              "c4_flat_deep": merged(check4_scene("flat", level), deep)}
    meshes |= {f"{k}_3d": merged(v, in3d) for k, v in list(meshes.items())}
    meshes["c4_flat_deep_thin"] = merged(meshes["c4_flat_deep"], thin)
    meshes["c4_flat_deep_3d_1layer"] = merged(meshes["c4_flat_deep_3d"], thin)
    out |= meshes
    # all of the above that tell the formulation apart, with faceMomentum
    for k in ("c4_plane", "c4_space", "c4_flat", "c4_plane_tall", *meshes):
        out[f"{k}_faceU"] = merged(out[k], FACE_MOMENTUM)
    return out


def runs(checks: list[int], level: str, level5: str) -> dict[str, dict]:
    """Every run of the checks asked for, by folder name."""
    out: dict[str, dict] = {}
    if 1 in checks:
        out |= {name: sc for name, _, _, sc in check1_runs(level)}
    if 4 in checks:
        out |= check4_runs(level)
    if 2 in checks:
        out |= {f"c2_Do{D * 1e3:g}mm": check2_scene(D, level) for D in CHECK2_DO_M}
        # the bin's width: every orifice again under a bin twice as wide; the 25 mm
        # one diverged there at the default Courant limits (phi 0.725 at 0.5 s, twice)
        out |= {f"c2_Do{D * 1e3:g}mm_wide": merged(check2_scene(D, level), WIDE_BIN,
                                                   WIDE_25 if D == 0.025 else {})
                for D in CHECK2_DO_M}
    if 3 in checks:
        out |= {f"c3_Do{D * 1e3:g}mm_{'walls' if w else 'deep'}": check3_scene(D, w, level)
                for D in CHECK3_DO_M for w in (True, False)}
        # a diagnostic of the pulsation: the glass walls without friction
        out["c3_Do30mm_walls_frontslip"] = merged(
            check3_scene(0.030, True, level), {"granular": {"front_wall_friction_angle_deg": 0.0}})
    if 5 in checks:
        out |= {f"c5_alpha{a:g}": check5_scene(a, level5) for a in CHECK5_ALPHAS}
    return out


def selected_cases(work: Path, scenes: dict[str, dict], every: dict[str, dict],
                   only: list[str]) -> list[batch.Case]:
    """The cases of ``scenes`` whose names match one of the fnmatch patterns ``only``,
    each with the override ``every`` (the command line's --set) on top of its own."""
    return [batch.case_of(work, name, *compose(sets=merged(sets, every)))
            for name, sets in scenes.items()
            if any(fnmatch.fnmatchcase(name, pat) for pat in only)]


def results_of(work: Path, name: str) -> dict:
    path = work / name / RESULTS_JSON
    return json.loads(path.read_text()) if path.exists() else {}


# ---------------------------------------------------------------- check 1: the stresses

def snapshot_stress(case: Path, time: str, scene, shape, centres: np.ndarray,
                    z: np.ndarray) -> dict[str, np.ndarray]:
    """The centreline stresses of one written time (see the module text): the
    instantaneous phi, U, Theta and nut, so that the viscous stress is the time's
    nu times the time's strain rate (a mean nu times a mean strain would not be)."""
    gran, mat = scene.granular, scene.material
    cols_in = {n: series.read_field(case, time, n) for n in
               ("alpha.particles", "U.particles", "Theta.particles", "nut.particles")}
    x, zc, v_x = shape.to_plane(centres, cols_in["U.particles"])
    cols = {"phi": cols_in["alpha.particles"], "theta": cols_in["Theta.particles"],
            "nut": cols_in["nut.particles"], "v_z": cols_in["U.particles"][:, 2], "v_r": v_x}
    key = np.round(np.c_[x, zc], 6)
    uniq, inv = np.unique(key, axis=0, return_inverse=True)
    inv = inv.ravel()
    n = np.bincount(inv)
    pooled = {k: np.bincount(inv, weights=v) / n for k, v in cols.items()}
    plane = sampling.PlaneField(uniq[:, 0], uniq[:, 1], pooled, odd=("v_r",),
                                inside=shape.inside)
    on = {k: plane(k, np.zeros_like(z), z) for k in pooled}
    dx = 0.25 * scene.h0_m  # v_x is odd in x: dv_x/dx at the axis
    dvx_dx = plane("v_r", np.full_like(z, dx), z) / dx
    dvz_dz = np.gradient(on["v_z"], z)
    tr = dvx_dx + dvz_dz
    phi = on["phi"]
    g0 = closures.g0_chialvo_sundaresan(phi, gran.phi_jam, gran.alpha_delta_jam)
    p_kc = closures.granular_pressure_lun(phi, on["theta"], g0, mat.rho_p_kg_m3, mat.e_n)
    p_f = closures.pf_johnson_jackson_fr_phi(phi, gran.Fr0_Pa, gran.phi_min, gran.phi_max)
    mu = mat.rho_p_kg_m3 * phi * on["nut"]
    return {"phi": phi, "p_f_Pa": p_f, "p_kc_Pa": p_kc, "v_r_m_s": on["v_z"],
            "sigma_rr_Pa": p_kc + p_f - 2.0 * mu * (dvz_dz - tr / 3.0),
            "sigma_tt_Pa": p_kc + p_f - 2.0 * mu * (dvx_dx - tr / 3.0),
            "gamma_dot_1_s": np.abs(dvz_dz - dvx_dx)}


def centreline_stress(case: Path, t0: float, t1: float) -> dict[str, np.ndarray]:
    """sigma_rr, sigma_tt, v_r, I and mu along the centreline of a plane wedge: the
    mean of the written times in [t0, t1] (r from the apex)."""
    scene = read_scene(case)
    geo, mat = scene.geometry, scene.material
    shape = shape_of(geo)
    sampling.cell_centres(case)  # writes 0/C once
    centres = series.read_field(case, "0", "C")
    z = np.linspace(0.5 * scene.h0_m, geo.fill_m, 400)
    times = [d.name for d in time_dirs(case) if t0 - 1e-9 <= float(d.name) <= t1 + 1e-9]
    if not times:
        raise ValueError(f"{case}: no written time in {t0:g}-{t1:g} s")
    snaps = [snapshot_stress(case, t, scene, shape, centres, z) for t in times]
    mean = {k: np.mean([sn[k] for sn in snaps], axis=0) for k in snaps[0]}
    s_rr, s_tt = mean["sigma_rr_Pa"], mean["sigma_tt_Pa"]
    P = 0.5 * (s_rr + s_tt)
    with np.errstate(invalid="ignore", divide="ignore"):
        I = mean["gamma_dot_1_s"] * mat.d_p_m * np.sqrt(mat.rho_p_kg_m3 / P)
        mu_eff = (s_tt - s_rr) / (s_tt + s_rr)
    apex = -geo.R_m / math.tan(math.radians(geo.alpha_deg))
    return {**mean, "r_m": z - apex, "z_m": z, "I": I, "mu": mu_eff, "snapshots": len(snaps)}


def check1_rows(work: Path) -> tuple[list[dict], dict]:
    rows, profiles = [], {}
    for name, D, rung, _ in check1_runs("fine"):  # the names and rungs only
        res = results_of(work, name)
        if not res:
            rows.append({"check": 1, "case": name, "status": "not run"})
            continue
        window = surface_window(work / name, CHECK1_SURFACE_BAND_M)
        prof = centreline_stress(work / name, *window)
        if not rung:  # the plot shows the main level's
            profiles[name] = prof
        r, s = prof["r_m"], prof["sigma_rr_Pa"]
        scene = read_scene(work / name)
        r1 = scene.geometry.R_m / math.sin(math.radians(scene.geometry.alpha_deg))
        surface = float(res.get("bed_surface_m", math.nan))
        mid = (r > r1 + 0.25 * (DEM001["r2_m"] - r1)) & (r < r1 + 0.75 * (DEM001["r2_m"] - r1))
        ok = np.isfinite(s)
        k_mid = np.nanmedian((prof["sigma_tt_Pa"] / s)[mid])
        vr_r = np.abs(prof["v_r_m_s"]) * r
        exit_s = float(np.interp(0.0, prof["z_m"][ok], s[ok]))
        high_I = mid & (prof["I"] > DEM001["I_min"])
        mu_dem = DEM001["mu_s"] + DEM001["mu_slope"] * prof["I"]
        savage = RadialFlow(r1, DEM001["r2_m"], DEM001["k"], scene.material.rho_p_kg_m3 * PHI_BULK)
        rr = np.linspace(r1, DEM001["r2_m"], 400)
        # the model's own stress-free surface: where sigma_rr falls below 5 % of its
        # peak beyond it (the loose top carries no frictional pressure)
        top = np.flatnonzero(ok & (r > r[np.nanargmax(s)]) & (s < 0.05 * np.nanmax(s)))
        r2_model = float(r[top[0]]) if len(top) else math.nan
        savage_model = (RadialFlow(r1, r2_model, float(k_mid),
                                   scene.material.rho_p_kg_m3 * PHI_BULK)
                        if math.isfinite(r2_model) and k_mid > 1 else None)
        rr_model = np.linspace(r1, r2_model, 400) if savage_model else rr
        rows.append({
            "check": 1, "case": name, "status": "done", "D_o_m": D, "r1_m": r1,
            "level": scene.numerics.level, "rung": rung,
            "window_s": f"{window[0]:.3f}-{window[1]:.3f}",
            "bed_surface_z_m": surface,
            "peak_sigma_rr_Pa": float(np.nanmax(s)), "peak_at_r_m": float(r[np.nanargmax(s)]),
            "k_mid": float(k_mid), "exit_sigma_rr_Pa": exit_s,
            "exit_over_peak": exit_s / float(np.nanmax(s)),
            "vr_r_mid_m2_s": float(np.nanmean(vr_r[mid])),
            "vr_r_mid_cv": float(np.nanstd(vr_r[mid]) / np.nanmean(vr_r[mid])),
            "pf_share_mid": float(np.nanmean(
                (prof["p_f_Pa"] / (prof["p_f_Pa"] + prof["p_kc_Pa"]))[mid])),
            "mu_minus_dem_mid": float(np.nanmean((prof["mu"] - mu_dem)[high_I]))
            if high_I.any() else math.nan,
            "I_mid_range": f"{np.nanmin(prof['I'][mid]):.3g}-{np.nanmax(prof['I'][mid]):.3g}",
            "savage_peak_Pa": float(np.max(savage.sigma_rr_Pa(rr))),
            "savage_A_m2_s": savage.A_m2_s,
            "r2_model_m": r2_model,
            "savage_model_peak_Pa": float(np.max(savage_model.sigma_rr_Pa(rr_model)))
            if savage_model else math.nan,
            "W_per_depth_kg_s_m": res.get("W_per_depth_kg_s_m", math.nan)})
    return rows, profiles


# ---------------------------------------------------------------- checks 2 and 3: Beverloo

def beverloo_alpha(x: np.ndarray, y: np.ndarray) -> tuple[float, float, float]:
    """y = c (x - alpha) fitted by least squares: alpha, its standard error, c."""
    A = np.c_[x, np.ones_like(x)]
    coef, res, *_ = np.linalg.lstsq(A, y, rcond=None)
    c, b = coef
    n = len(x)
    if n > 2:
        s2 = float(np.sum((A @ coef - y) ** 2)) / (n - 2)
        cov = s2 * np.linalg.inv(A.T @ A)
        # alpha = -b / c; delta method
        g = np.array([b / c**2, -1.0 / c])
        err = float(math.sqrt(g @ cov @ g))
    else:
        err = math.nan
    return -b / c, err, c


def check2_rows(work: Path, check1: list[dict]) -> list[dict]:
    """The DEM's protocol: A from the centreline's v_r r of check 1's runs (r2 = 12 cm
    for every D_o, as the DEM kept it), fitted as A^(2/3) linear in r1; then, as a
    diagnostic, W of the wedge under a bin 4 and 8 cm wide (whose length, and so
    Savage's r2, changes with the bin: W moved 12-25 % with it)."""
    rows = []
    for rung in ("", *CHECK1_LADDER):  # one fit per level of check 1's runs
        mine = [r for r in check1 if r.get("status") == "done" and r.get("rung") == rung
                and not r["case"].endswith("muphi")]
        pts = [(r["r1_m"], r["vr_r_mid_m2_s"]) for r in mine]
        if len(pts) >= 2:
            x, A = np.array(pts).T
            a, err, _ = beverloo_alpha(x / 1e-3, A ** (2.0 / 3.0))  # r1 in d (1 mm)
            rows.append({"check": 2, "case": "fit_A" + (f"_{rung}" if rung else ""),
                         "status": "done", "level": mine[0]["level"], "alpha_d": a,
                         "alpha_d_err": err, "dem_alpha_d": DEM001["alpha_d"],
                         "points": len(pts)})
    for suffix, label in (("", "fit_W_bin4"), ("_wide", "fit_W_bin8")):
        got = []
        for D in CHECK2_DO_M:
            name = f"c2_Do{D * 1e3:g}mm{suffix}"
            res = results_of(work, name)
            p = plateau(work / name) if res else {}
            depth = read_scene(work / name).geometry.depth_m if res else math.nan
            W = p.get("W_plateau_g_s", math.nan) * 1e-3 / depth  # per unit depth
            r1 = D / 2 / math.sin(math.radians(15.0))
            rows.append({"check": 2, "case": name, "status": "done" if res else "not run",
                         "D_o_m": D, "r1_m": r1, "W_per_depth_kg_s_m": W,
                         "W_g_s": p.get("W_plateau_g_s", math.nan),
                         "W_err_g_s": p.get("W_plateau_spread_g_s", math.nan)})
            if math.isfinite(W):
                got.append((r1, W))
        if len(got) >= 2:
            x, W = np.array(got).T
            a, err, _ = beverloo_alpha(x / 1e-3, W ** (2.0 / 3.0))
            rows.append({"check": 2, "case": label, "status": "done", "alpha_d": a,
                         "alpha_d_err": err, "dem_alpha_d": DEM001["alpha_d"],
                         "points": len(got)})
    return rows


def check3_rows(work: Path) -> list[dict]:
    rows = []
    d, rho_p = EXP_MATERIAL["material"]["d_p_m"], EXP_MATERIAL["material"]["rho_p_kg_m3"]
    for walls in (True, False):
        pts = []
        for D in CHECK3_DO_M:
            name = f"c3_Do{D * 1e3:g}mm_{'walls' if walls else 'deep'}"
            res = results_of(work, name)
            p = plateau(work / name) if res else {}
            W = p.get("W_plateau_g_s", math.nan) * 1e-3
            rows.append({"check": 3, "case": name, "status": "done" if res else "not run",
                         "D_o_m": D, "walls": walls, "W_g_s": 1e3 * W,
                         "W_err_g_s": p.get("W_plateau_spread_g_s", math.nan)})
            if math.isfinite(W):
                pts.append((D / d, (W / rho_p) ** (2.0 / 3.0) / d))
        if walls:
            name = "c3_Do30mm_walls_frontslip"
            res = results_of(work, name)
            p = plateau(work / name) if res else {}
            rows.append({"check": 3, "case": name, "status": "done" if res else "not run",
                         "D_o_m": 0.030, "walls": True,
                         "W_g_s": p.get("W_plateau_g_s", math.nan),
                         "W_err_g_s": p.get("W_plateau_spread_g_s", math.nan),
                         "plateau_steady": p.get("plateau_steady", "")})
        if len(pts) >= 2:
            x, y = np.array(pts).T
            a, err, _ = beverloo_alpha(x, y)
            rows.append({"check": 3, "case": f"fit_{'walls' if walls else 'deep'}",
                         "status": "done", "walls": walls, "alpha_d": a, "alpha_d_err": err,
                         "exp_alpha_d": EXP001["alpha_d_walls"] if walls else math.nan,
                         "points": len(pts)})
    return rows


# ---------------------------------------------------------------- check 4: seed 003's ranking

PLATEAU_UNTIL = 0.7
"""The plateau is looked for before this fraction of the fill has left (the emptying
tail after it is no steady discharge)."""
PLATEAU_MIN_WINDOW_S = 0.1


def plateau(case: Path) -> dict:
    """The discharge's steady rate from W(t), for fills that drain within a second or
    two: the project's steady window (analysis.steady_window: the start-up truncated
    by MSER, batch-means error, a drift test) of the series up to PLATEAU_UNTIL of the
    fill discharged, with a window of at least PLATEAU_MIN_WINDOW_S; its start is the
    time the rate settled; and W's relative change from 30 % to 70 % of the fill
    discharged (a rate independent of the fill height changes little)."""
    data = np.genfromtxt(case / "W_t.csv", delimiter=",", names=True)
    t, W, m = data["t_s"], data["W_kg_s"], data["discharged_kg"]
    res = json.loads((case / RESULTS_JSON).read_text())
    M = res.get("mass_initial_kg", math.nan)
    frac = m / M
    upto = frac <= PLATEAU_UNTIL
    win = steady_window(t[upto], W[upto], PLATEAU_MIN_WINDOW_S)
    sel = (frac > 0.3) & (frac < 0.7)
    slope = (np.polyfit(frac[sel], W[sel], 1)[0] if sel.sum() > 3 and frac[-1] >= 0.7
             else math.nan)  # only where the run discharged the whole 30-70 %
    if win is None:
        return {"W_plateau_g_s": math.nan, "W_plateau_spread_g_s": math.nan,
                "discharged_fraction": float(frac[-1]), "fill_kg": M}
    return {"W_plateau_g_s": 1e3 * win.W_kg_s, "W_plateau_spread_g_s": 1e3 * win.W_err_kg_s,
            "plateau_steady": win.steady, "plateau_s": f"{win.t_start_s:.2f}-{win.t_end_s:.2f}",
            "plateau_discharged": f"{np.interp(win.t_start_s, t, frac):.2f}-"
                                  f"{np.interp(win.t_end_s, t, frac):.2f}",
            "t_settled_s": win.t_start_s, "W_change_30_70": 0.4 * slope / win.W_kg_s,
            "discharged_fraction": float(frac[-1]), "fill_kg": M}


FIXED_WINDOW_S = (0.2, 0.3)
"""One window for every mesh of one flow (check 4's planar, 3D and thin-layer runs):
the plateau estimator picks each run's own window of a draining fill, which would
compare different moments of the discharge."""


def fixed_window(case: Path, window_s: tuple[float, float] = FIXED_WINDOW_S,
                 batches: int = 10) -> tuple[float, float]:
    """W per unit depth (kg/s/m) over ``window_s`` of W(t), and its batch-means error
    (``batches`` equal batches in time)."""
    data = np.genfromtxt(case / "W_t.csv", delimiter=",", names=True)
    t, W = data["t_s"], data["W_kg_s"]
    inside = (t >= window_s[0]) & (t <= window_s[1])
    depth = read_scene(case).geometry.depth_m
    means = np.array([b.mean() for b in np.array_split(W[inside], batches)]) / depth
    return float(means.mean()), float(means.std(ddof=1) / math.sqrt(batches))


def check4_rows(work: Path) -> list[dict]:
    rows = []
    for name in check4_runs("fine"):  # the names only
        if not results_of(work, name):
            rows.append({"check": 4, "case": name, "status": "not run"})
            continue
        p = plateau(work / name)
        scale = math.sqrt(9.81 / SEED003_D_M)
        row = {"check": 4, "case": name, "status": "done", **p,
               "t_settled_scaled": p.get("t_settled_s", math.nan) * scale}
        if "_deep" in name:
            row["W_window_kg_s_m"], row["W_window_err_kg_s_m"] = fixed_window(work / name)
        rows.append(row)
    for suffix in ("", "_faceU"):
        mine = [f"c4_{k}{suffix}" for k in ("plane", "space", "flat")]
        done = [r for r in rows if r["status"] == "done" and r["case"] in mine]
        order = [r["case"].removeprefix("c4_").removesuffix(suffix)
                 for r in sorted(done, key=lambda r: -r["W_plateau_g_s"])]
        rows.append({"check": 4, "case": f"ranking{suffix}",
                     "status": "done" if len(done) == 3 else "partial",
                     "ranking": " > ".join(order), "seed_ranking": "plane > space > flat",
                     "reproduced": order == ["plane", "space", "flat"]})
    return rows


# ---------------------------------------------------------------- check 5: flow types

def check5_rows(work: Path) -> list[dict]:
    rows = []
    for a in CHECK5_ALPHAS:
        res = results_of(work, f"c5_alpha{a:g}")
        t1, t2 = TABLE_I_000["theta_w1_deg"], TABLE_I_000["theta_w2_deg"]
        seed = ("mass flow" if a < t1 else "stagnant material" if a > t2 else
                "mass flow or funnel flow (by H/W)")
        jenike = 60.0 if TABLE_I_000["delta_w_deg"] < 30 else 90.0 - TABLE_I_000["delta_w_deg"]
        rows.append({"check": 5, "case": f"c5_alpha{a:g}", "status": "done" if res else "not run",
                     "alpha_deg": a, "model_flow": res.get("flow_regime", ""),
                     "stagnant_fraction": res.get("stagnant_fraction_of_wall_cells", math.nan),
                     "seed000": seed,
                     "jenike": "mass flow" if a < jenike else "funnel flow",
                     "W_per_depth_kg_s_m": res.get("W_per_depth_kg_s_m", math.nan)})
    return rows


# ---------------------------------------------------------------- report

FIELDS = ["check", "case", "status", "level", "rung", "D_o_m", "r1_m", "window_s", "walls",
          "alpha_deg", "W_g_s",
          "W_err_g_s", "W_per_depth_kg_s_m", "peak_sigma_rr_Pa", "peak_at_r_m", "k_mid",
          "exit_sigma_rr_Pa", "exit_over_peak", "vr_r_mid_m2_s", "vr_r_mid_cv",
          "pf_share_mid", "mu_minus_dem_mid", "I_mid_range", "savage_peak_Pa", "savage_A_m2_s",
          "r2_model_m", "savage_model_peak_Pa",
          "bed_surface_z_m", "alpha_d", "alpha_d_err", "dem_alpha_d", "exp_alpha_d", "points",
          "W_plateau_g_s", "W_plateau_spread_g_s", "plateau_steady", "plateau_s",
          "plateau_discharged",
          "t_settled_s", "t_settled_scaled", "W_change_30_70", "W_window_kg_s_m",
          "W_window_err_kg_s_m",
          "discharged_fraction",
          "fill_kg", "ranking", "seed_ranking", "reproduced",
          "model_flow", "stagnant_fraction", "seed000", "jenike"]


def plot(profiles: dict, rows: list[dict], path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 4, figsize=(15, 3.8))
    for name, p in profiles.items():
        r = p["r_m"] * 100
        if not name.endswith("muphi"):  # the diagnostic's jammed bed: 68 kPa, off this scale
            axes[0].plot(r, p["sigma_rr_Pa"], label=f"{name} sigma_rr")
        axes[1].plot(r, p["sigma_tt_Pa"] / p["sigma_rr_Pa"], label=name)
        axes[2].plot(r, np.abs(p["v_r_m_s"]) * p["r_m"] * 1e4, label=name)
        axes[3].plot(p["I"], p["mu"], ".", ms=2, label=name)
    row = next((r for r in rows if r.get("check") == 1 and r.get("status") == "done"), None)
    if row:
        sav = RadialFlow(row["r1_m"], DEM001["r2_m"], DEM001["k"], 2500.0 * PHI_BULK)
        rr = np.linspace(row["r1_m"], DEM001["r2_m"], 200)
        axes[0].plot(rr * 100, sav.sigma_rr_Pa(rr), "k--", lw=1, label="Savage, k = 2.1")
    axes[0].axhline(DEM001["peak_sigma_Pa"], color="gray", lw=0.8, ls=":", label="DEM peak ~500 Pa")
    axes[1].axhline(DEM001["k"], color="gray", lw=0.8, ls=":", label="DEM k ~ 2.1")
    I = np.linspace(0.0, 0.3, 50)
    axes[3].plot(I, DEM001["mu_s"] + DEM001["mu_slope"] * I, "k-", lw=1, label="DEM fit")
    axes[0].set(xlabel="r from apex (cm)", ylabel="sigma_rr (Pa)",
                title="check 1: sigma_rr (mu/phi run off scale)")
    axes[1].set(xlabel="r (cm)", ylabel="k = s_tt / s_rr", ylim=(0, 5), title="stress ratio")
    axes[2].set(xlabel="r (cm)", ylabel="|v_r| r (cm2/s)", title="v_r r (const. in radial flow)")
    axes[3].set(xlabel="I", ylabel="mu", xlim=(0, 0.3), ylim=(0, 1), title="mu(I)")
    for ax in axes:
        ax.legend(fontsize=6)
    records.save_figure(fig, path)


def cell(v, fmt="{:.3g}") -> str:
    if isinstance(v, float) and not math.isfinite(v):
        return "-"
    return fmt.format(v) if isinstance(v, (int, float)) and not isinstance(v, bool) else str(v)


def write_md(rows: list[dict], path: Path, command: str) -> None:
    by = {c: [r for r in rows if r.get("check") == c] for c in range(1, 6)}
    L = ["# The plane-wedge and pyramidal hoppers against their seeds (issue 31)", "",
         f"Made by `{command}`; the runs' commit is in each results.json.  The model is "
         "the scene defaults (the rheology issue's: kinetic theory, Johnson-Jackson "
         "frictional pressure, mu(I) frictional viscosity) with each seed's grains and "
         "geometry; see validation/shapes.py for every input.", ""]
    L += ["## 1. Seed 001's DEM wedge (15 deg, frictionless walls, r2 ~ 12 cm)", "",
          "Centreline stresses of the model while the draining surface passes "
          f"{100 * CHECK1_SURFACE_BAND_M[0]:g}-{100 * CHECK1_SURFACE_BAND_M[1]:g} cm from the "
          f"apex (filled to {100 * CHECK1_R2_START_M:g} cm; the DEM averaged short windows of "
          "30 fill-cut-flow cycles at r2 ~ 12 cm).", "",
          "Savage (model) is the closed form with the model's own k and its own "
          "stress-free surface r2 (where sigma_rr falls below 5 % of the peak).", "",
          "| case | window (s) | peak sigma_rr (Pa) | DEM | Savage (k 2.1) | Savage (model) "
          "| model r2 (cm) | k (mid hopper) "
          "| DEM | exit / peak | DEM | v_r r CV | mu - DEM fit (I > 0.02) | I range |",
          "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in by[1]:
        if r["status"] != "done":
            L.append(f"| {r['case']} | {r['status']} |||||||||||")
            continue
        L.append(f"| {r['case']} | {r['window_s']} | {cell(r['peak_sigma_rr_Pa'], '{:.0f}')} | ~500 | "
                 f"{cell(r['savage_peak_Pa'], '{:.0f}')} | "
                 f"{cell(r['savage_model_peak_Pa'], '{:.0f}')} | "
                 f"{cell(100 * r['r2_model_m'], '{:.1f}')} | {cell(r['k_mid'], '{:.2f}')} | ~2.1 | "
                 f"{cell(r['exit_over_peak'], '{:.2f}')} | 0.10-0.15 | "
                 f"{cell(r['vr_r_mid_cv'], '{:.2f}')} | {cell(r['mu_minus_dem_mid'], '{:+.3f}')} | "
                 f"{r['I_mid_range']} |")
    L += ["", "## 2. The DEM wedge over the orifice: A ~ (r1 - alpha d)^1.5", "",
          "A is the centreline's |v_r| r of check 1's runs (the surface at r2 = 12 cm for every "
          "D_o, the DEM's protocol; its A was fitted to the velocity).", ""]
    for r in by[1]:
        if r.get("status") == "done" and not r["case"].endswith("muphi"):
            L.append(f"- {r['case']} ({r['level']}): r1 = {100 * r['r1_m']:.2f} cm, A = "
                     f"{1e4 * r['vr_r_mid_m2_s']:.1f} cm2/s (v_r r CV {r['vr_r_mid_cv']:.2f})")
    fits = {r["case"]: r for r in by[2] if r["case"].startswith("fit")}
    for name, f in fits.items():
        if name.startswith("fit_A"):
            L += ["", f"**alpha = {f['alpha_d']:.2f} +- {f['alpha_d_err']:.2f} d** at {f['level']} "
                  f"from {f['points']} orifices (A^(2/3) linear in r1); the DEM: "
                  f"{f['dem_alpha_d']:g} d."]
    L += [""]
    L += ["Diagnostic: the same wedge under a bin (W per unit depth, the plateau of W(t)); "
          "the bin ends the wedge, so its width sets Savage's r2:", "",
          "| case | r1 (cm) | W per depth (kg/s/m) |", "|---|---|---|"]
    for r in by[2]:
        if not r["case"].startswith("fit"):
            L.append(f"| {r['case']} | {100 * r['r1_m']:.2f} | "
                     f"{cell(r['W_per_depth_kg_s_m'], '{:.3f}')} |")
    for k in ("fit_W_bin4", "fit_W_bin8"):
        if k in fits:
            L.append(f"\n{k}: alpha = {fits[k]['alpha_d']:.2f} +- {fits[k]['alpha_d_err']:.2f} d "
                     f"({fits[k]['points']} orifices)")
    L += ["", "## 3. Seed 001's quasi-2D experiment: Beverloo's alpha with and without the walls",
          "", "| case | W (g/s), the steady window's (+- its error) |", "|---|---|"]
    for r in by[3]:
        if r["case"].startswith("fit"):
            L.append(f"| **{r['case']}**: alpha = {r['alpha_d']:.2f} +- {r['alpha_d_err']:.2f} d "
                     f"(experiment with walls: {cell(r['exp_alpha_d'])}) | |")
        else:
            L.append(f"| {r['case']} | {cell(r['W_g_s'], '{:.1f}')} +- "
                     f"{cell(r.get('W_err_g_s', math.nan), '{:.1f}')} |")
    L += ["", "## 4. Seed 003's ranking (orifice 20 x 10 mm, L = 3.3 D, H = 2.88 D)", "",
          "| case | fill (g) | W (g/s) | +- (g/s) | steady window (s) | fill out over it "
          "| settled at t sqrt(g/D) | W change 30-70 % discharged | discharged at the end |",
          "|---|---|---|---|---|---|---|---|---|"]
    for r in by[4]:
        if r["case"].startswith("ranking"):
            continue
        if r["status"] == "done":
            L.append(f"| {r['case']} | {1e3 * r['fill_kg']:.0f} | {r['W_plateau_g_s']:.1f} | "
                     f"{r['W_plateau_spread_g_s']:.1f} | {r.get('plateau_s', '-')}"
                     f"{'' if r.get('plateau_steady') else ' (not steady)'} | "
                     f"{r.get('plateau_discharged', '-')} | {cell(r['t_settled_scaled'])} | "
                     f"{cell(100 * r['W_change_30_70'], '{:+.1f}')} % | "
                     f"{100 * r['discharged_fraction']:.0f} % |")
    for r in by[4]:
        if r["case"].startswith("ranking"):
            how = ("faceMomentum" if r["case"].endswith("faceU")
                   else "the plane shapes' own cell-centred momentum")
            L += ["", f"Model, {how}: {r['ranking']}; seed 003: {r['seed_ranking']}; "
                  f"reproduced: {r['reproduced']}."]
    rows4 = {r["case"]: r for r in by[4] if r.get("W_window_kg_s_m") is not None}
    L += ["", f"One flow on three meshes: W per unit depth over {FIXED_WINDOW_S[0]:g}-"
          f"{FIXED_WINDOW_S[1]:g} s (kg/s/m, batch-means error), the infinitely deep hoppers "
          "planar (one cell, empty front and back) and in 3D (hex layers between symmetry "
          "planes; 2 mm deep: one layer of 0.5 mm over the half depth):", "",
          "| flow | momentum | planar | 3D | 3D against planar |", "|---|---|---|---|---|"]
    for flow, planar, in3d in (("plane-wedged", "c4_plane_tall_deep", "c4_plane_tall_deep_3d"),
                               ("flat", "c4_flat_deep", "c4_flat_deep_3d"),
                               ("flat, 2 mm deep", "c4_flat_deep_thin", "c4_flat_deep_3d_1layer")):
        for suffix, how in (("", "cell-centred"), ("_faceU", "faceMomentum")):
            a, b = rows4.get(planar + suffix), rows4.get(in3d + suffix)
            if a and b:
                L.append(f"| {flow} | {how} | {a['W_window_kg_s_m']:.2f} +- "
                         f"{a['W_window_err_kg_s_m']:.2f} | {b['W_window_kg_s_m']:.2f} +- "
                         f"{b['W_window_err_kg_s_m']:.2f} | "
                         f"{100 * (b['W_window_kg_s_m'] / a['W_window_kg_s_m'] - 1):+.1f} % |")
    L += ["", "## 5. Seed 000's flow types of plane wedges under a bin (glass on Lucite)", "",
          "| alpha (deg) | model | stagnant wall cells | seed 000 Table I | Jenike plane limit |",
          "|---|---|---|---|---|"]
    for r in by[5]:
        L.append(f"| {r['alpha_deg']:g} | {r['model_flow'] or r['status']} | "
                 f"{cell(r['stagnant_fraction'], '{:.2f}')} | {r['seed000']} | {r['jenike']} |")
    path.with_suffix(".md").write_text("\n".join(L) + "\n")


def main() -> int:
    ap = batch.driver_parser(__doc__, work="runs/shapes31", out=OUT)
    ap.add_argument("--checks", type=int, nargs="+", default=[1, 2, 3, 4, 5])
    ap.add_argument("--level", default="fine", help="checks 1-4 (fine: 1 d)")
    ap.add_argument("--level5", default="coarse", help="check 5's wide bins (coarse)")
    ap.add_argument("--set", action="append", default=[], metavar="GROUP.FIELD=VALUE",
                    help="scene override of every run (e.g. numerics.face_momentum=false)")
    ap.add_argument("--only", nargs="+", default=["*"], metavar="PATTERN",
                    help="run only the cases whose names match one of these (fnmatch)")
    args = ap.parse_args()
    if not args.report_only:
        cases = selected_cases(args.work, runs(args.checks, args.level, args.level5),
                               parse_sets(args.set), args.only)
        batch.run_cases(batch.unfinished(cases), args.jobs, resume=True)
    rows1, profiles = check1_rows(args.work)
    rows = rows1 + check2_rows(args.work, rows1) + check3_rows(args.work) \
        + check4_rows(args.work) \
        + check5_rows(args.work)
    tables.write_csv(rows, args.out, FIELDS)
    command = " ".join([".venv/bin/python validation/shapes.py", *sys.argv[1:]])
    write_md(rows, args.out, command)
    plot(profiles, rows, args.out.with_suffix(".png"))
    print(f"wrote {args.out}, {args.out.with_suffix('.md')}, {args.out.with_suffix('.png')}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""The flow near and above the orifice of a finished run (seed 002, sections 1.1 and 4).

From the steady-window means of phi and U (:mod:`hopperfoam.sampling`):

- the outlet profiles phi(r), v_z(r), v_r(r) on the orifice plane z = 0 and
  their self-similar fits (v_c, a), (phi_c, b), v_r = s r;
- the centreline v_z(z) from the orifice to 90 % of the bed height, the
  convective acceleration a_z = v_z dv_z/dz and gamma both ways (the
  integral of a_z/g dz/R, and v_c^2/(2 g R));
- the flow-rate law (Eq. 7) from the fits against the W measured at the outlet;
  the orifice integrals are the hopper shape's (:mod:`hopperfoam.shape`), as are
  the wall r(z), the reduction of the cells to the (r, z) plane and the volume weight;
- Nedderman-Tuzun Gaussian fits of v_z(r) at z = 2, 3, 5 and 10 R (B(z));
- the stagnant zone: cells slower than STAGNANT_FRACTION of the centreline
  speed at their height, touching the wall -> funnel flow, else mass flow.

:func:`analyze_fields` works on arrays (tested on synthetic fields);
:func:`analyze` reads a case, writes the CSVs and returns the results.json keys.
"""

from __future__ import annotations

import csv
import math
import sys
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from . import profiles, sampling
from .layout import (
    ALPHA_MEAN,
    BED_CSV,
    BED_PNG,
    CENTRELINE_CSV,
    CENTRELINE_PNG,
    FLOW_MAP_PNG,
    OUTLET_CSV,
    OUTLET_PNG,
    U_MEAN,
)
from .scene import Scene
from .shape import HopperShape, axisymmetric_plane, shape_of

N_OUTLET = 40
"""Outlet samples, r/R = 0, 1/40, ..., 39/40 (the rim itself is the wall)."""
N_CENTRELINE = 200
NT_HEIGHTS_R = (2.0, 3.0, 5.0, 10.0)
"""Heights of the Nedderman-Tuzun fits, in units of R above the orifice."""
STAGNANT_FRACTION = 0.01
"""A cell is stagnant when its speed is below this fraction of the centreline speed."""
BED_PHI = 0.3
"""The bed surface is where the centreline phi first falls below this."""



@dataclass
class FlowAnalysis:
    """Everything measured, with the sampled arrays the figures and CSVs need."""

    keys: dict
    outlet: dict[str, np.ndarray]
    centreline: dict[str, np.ndarray]
    bed: list[dict] = field(default_factory=list)
    plane: sampling.PlaneField | None = None
    stagnant: np.ndarray | None = None
    centres_m: np.ndarray | None = None
    """The cell (then wall-face) centres the analysis read, for the flow map's cells."""


def analyze_fields(scene: Scene, centres_m: np.ndarray, alpha: np.ndarray, U_m_s: np.ndarray,
                   W_measured_kg_s: float, shape: HopperShape | None = None) -> FlowAnalysis:
    """The analysis of cell values (``centres_m`` as the mesh holds them); ``shape``
    defaults to the scene's (:func:`hopperfoam.shape.shape_of`)."""
    geo = scene.geometry
    shape = shape_of(geo, scene.numerics.mesh_3d) if shape is None else shape
    R, rho = geo.R_m, scene.material.rho_p_kg_m3
    plane = sampling.plane_field(centres_m, alpha, U_m_s, inside=shape.inside,
                                 to_plane=shape.to_plane)

    # -- outlet plane, interpolated from the points over the orifice and in the
    # tube only (r <= R), as OpenFOAM interpolates the orifice faces from the
    # cells on either side: the flat bottom's wall (v_z = 0) must not leak in
    orifice = plane.subset(plane.r_m <= R * (1 + 1e-6))
    r = R * np.arange(N_OUTLET) / N_OUTLET
    outlet = {"r_m": r, "r_over_R": r / R, "phi": orifice("phi", r, 0.0),
              "v_z_m_s": orifice("v_z", r, 0.0), "v_r_m_s": orifice("v_r", r, 0.0)}
    ok = np.isfinite(outlet["phi"]) & np.isfinite(outlet["v_z_m_s"]) & np.isfinite(outlet["v_r_m_s"])
    if np.count_nonzero(ok) < 5:
        raise ValueError(f"only {np.count_nonzero(ok)} outlet samples inside the mesh: "
                         "too coarse a mesh for profiles (use a finer --level)")
    fv = profiles.fit_self_similar(r[ok], outlet["v_z_m_s"][ok], R)
    fp = profiles.fit_self_similar(r[ok], outlet["phi"][ok], R)
    fr = profiles.fit_linear_through_origin(r[ok], outlet["v_r_m_s"][ok])
    u = np.clip(1.0 - (r / R) ** 2, 0.0, None)
    outlet["v_z_fit_m_s"] = fv.c * u ** fv.exponent
    outlet["phi_fit"] = fp.c * u ** fp.exponent
    outlet["v_r_fit_m_s"] = fr.slope_per_s * r

    # -- centreline, orifice to 90 % of the bed surface (a few points below for the gradient)
    z_all = np.linspace(-0.5 * geo.tube_length_m, geo.fill_m, 4 * N_CENTRELINE)
    phi_axis = plane("phi", 0.0, z_all)
    above = (z_all > 0) & ~(phi_axis >= BED_PHI)
    surface = float(z_all[np.argmax(above)]) if above.any() else geo.fill_m
    z = np.linspace(-0.5 * geo.tube_length_m, 0.9 * surface, N_CENTRELINE)
    z = np.union1d(z, [0.0])
    centre = {"z_m": z, "z_over_R": z / R, "phi": plane("phi", 0.0, z),
              "v_z_m_s": plane("v_z", 0.0, z)}
    cok = np.isfinite(centre["v_z_m_s"])
    gam = profiles.centreline_gamma(z[cok], centre["v_z_m_s"][cok], R)
    centre["a_z_over_g"] = np.full_like(z, np.nan)
    centre["a_z_over_g"][cok] = gam.a_z_over_g

    # -- the flow-rate law against the measurement
    try:
        W7 = shape.eq7_W_kg_s(rho, gam.gamma_integral, fp.c, fv.exponent, fp.exponent)
    except ValueError:  # gamma < 0: the centreline decelerates towards the orifice
        W7 = math.nan
    W7_vc = shape.self_similar_flux_kg_s(rho, fp.c, abs(fv.c), fv.exponent, fp.exponent)
    W_sampled = _orifice_flux_kg_s(shape, r[ok], outlet["phi"][ok], outlet["v_z_m_s"][ok], rho,
                                   R, fv, fp)

    # -- Nedderman-Tuzun in the bed
    bed = []
    for zr in NT_HEIGHTS_R:
        zz = zr * R
        if zz > 0.9 * surface:
            continue
        rw = float(shape.wall_radius_m(zz))
        rr = rw * np.arange(41) / 41
        vz = plane("v_z", rr, zz)
        good = np.isfinite(vz)
        entry = {"z_over_R": zr, "z_m": zz, "r_m": rr, "v_z_m_s": vz, "B_m": math.nan,
                 "B_err_m": math.nan, "rel_rms": math.nan, "fit_m_s": np.full_like(rr, np.nan)}
        try:
            nt = profiles.fit_gaussian_profile(rr[good], vz[good], zz)
            entry.update(B_m=nt.B_m, B_err_m=nt.B_se_m, rel_rms=nt.rel_rms,
                         fit_m_s=nt.v0_m_s * np.exp(-rr**2 / (4 * nt.B_m * zz)))
        except (ValueError, RuntimeError) as err:
            entry["error"] = str(err)
        bed.append(entry)

    # -- stagnant zone above the orifice, below the bed surface
    in_bed = (plane.z_m > 0) & (plane.z_m < 0.9 * surface)
    speed = plane.values["speed"]

    def centre_speed(zq):
        return np.abs(plane("speed", 0.0, np.asarray(zq, float)))

    flow = profiles.classify_flow(plane.r_m[in_bed], plane.z_m[in_bed], speed[in_bed],
                                  shape.wall_radius_m, centre_speed,
                                  fraction=STAGNANT_FRACTION)
    stagnant = np.zeros(plane.r_m.size, bool)
    stagnant[in_bed] = profiles.stagnant_mask(speed[in_bed], centre_speed(plane.z_m[in_bed]),
                                              STAGNANT_FRACTION)

    keys = {
        "v_c_m_s": abs(fv.c), "v_c_err_m_s": fv.c_se, "a": fv.exponent, "a_err": fv.exponent_se,
        "v_z_fit_rel_rms": fv.rel_rms,
        "phi_c": fp.c, "phi_c_err": fp.c_se, "b": fp.exponent, "b_err": fp.exponent_se,
        "phi_fit_rel_rms": fp.rel_rms,
        "v_r_slope_1_s": fr.slope_per_s, "v_r_slope_err_1_s": fr.slope_se_per_s,
        "v_r_linear_rel_rms": fr.rel_rms,
        "gamma_integral": gam.gamma_integral, "gamma_vc": gam.gamma_vc,
        "gamma_rel_diff": gam.rel_diff, "v_c_axis_m_s": gam.v_c_m_s,
        "bed_surface_m": surface,
        "phi_bulk": bulk_solid_fraction(plane, shape, surface),
        "W_eq7_kg_s": W7, "W_eq7_over_measured": W7 / W_measured_kg_s,
        "W_eq7_vc_kg_s": W7_vc, "W_eq7_vc_over_measured": W7_vc / W_measured_kg_s,
        "W_sampled_kg_s": W_sampled, "W_sampled_over_measured": W_sampled / W_measured_kg_s,
        "nt_z_over_R": [b["z_over_R"] for b in bed],
        "nt_B_m": [b["B_m"] for b in bed], "nt_B_err_m": [b["B_err_m"] for b in bed],
        "flow_regime": flow.verdict, "stagnant_fraction_of_wall_cells": flow.stagnant_wall_fraction,
        "stagnant_z_range_m": [flow.z_min_m, flow.z_max_m],
        "stagnant_rule": f"speed < {STAGNANT_FRACTION:g} x centreline speed at that height, "
                         "touching the wall (r > 0.9 wall radius) -> funnel flow",
    }
    return FlowAnalysis(keys, outlet, centre, bed, plane, stagnant, centres_m)


BULK_MARGIN_M = 0.02
"""The bulk solid fraction is taken this far clear of the hopper top and the bed surface."""


def bulk_solid_fraction(plane: sampling.PlaneField, shape: HopperShape, surface_m: float) -> float:
    """Volume mean (the shape's volume weight) of the time-averaged phi in the
    silo's cylinder, BULK_MARGIN_M clear of the hopper top and of the bed surface
    (what seed 002's phi_b = 0.62 +- 0.02 describes); NaN where the bed is too
    shallow for that."""
    geo = shape.geometry
    z0, z1 = geo.hopper_height_m + BULK_MARGIN_M, surface_m - BULK_MARGIN_M
    if z1 <= z0:
        return math.nan
    n = 60
    r, z = np.meshgrid((np.arange(n) + 0.5) / n * geo.Rs_m, np.linspace(z0, z1, n))
    phi = plane("phi", r, z)
    # between the outermost cell centres and the wall the interpolation has no
    # data: carry the outermost value to the wall (zero-gradient, as the wall is)
    for row in phi:
        ok = np.flatnonzero(np.isfinite(row))
        if ok.size:
            row[ok[-1] + 1:] = row[ok[-1]]
    ok = np.isfinite(phi)
    if not ok.any():
        return math.nan
    w = shape.volume_weight(r)
    return float(np.sum(phi[ok] * w[ok]) / np.sum(w[ok]))


def _orifice_flux_kg_s(shape: HopperShape, r, phi, v_z, rho, R, fv, fp) -> float:
    """The shape's orifice flux of the samples, the last bit to the rim from the
    fitted profiles (which vanish there)."""
    inner = shape.orifice_flux_kg_s(r, v_z, phi, rho)
    rt = np.linspace(r[-1], R * (1 - 1e-9), 50)  # the rim itself (u = 0) is left out
    u = np.clip(1.0 - (rt / R) ** 2, 0.0, None)
    tail = shape.orifice_flux_kg_s(rt, fv.c * u**fv.exponent, fp.c * u**fp.exponent, rho)
    return inner + tail


def analyze(case: Path, scene: Scene, window_s: tuple[float, float],
            W_measured_kg_s: float) -> FlowAnalysis:
    """Read the window means of a case, analyse them and write the three CSVs."""
    case = Path(case)
    means, n_intervals, gap_s = sampling.window_mean(
        case, *window_s, interval_s=scene.run.write_interval_s)
    flow = analyze_fields(scene, sampling.cell_centres(case), means[ALPHA_MEAN],
                          means[U_MEAN], W_measured_kg_s)
    flow.keys["profile_intervals"] = n_intervals
    flow.keys["profile_uncovered_s"] = gap_s
    if gap_s > 0:
        print(f"[hopperfoam] warning: {gap_s:.3g} s of the steady window {window_s[0]:.3g}-"
              f"{window_s[1]:.3g} s has no written mean (a time directory is missing): the "
              f"profiles average over {n_intervals} intervals of the rest", file=sys.stderr)
    _write_table(case / OUTLET_CSV, flow.outlet)
    _write_table(case / CENTRELINE_CSV, flow.centreline)
    rows = {k: np.concatenate([np.full(b["r_m"].size, b[k]) if np.isscalar(b[k]) else b[k]
                               for b in flow.bed]) if flow.bed else np.array([])
            for k in ("z_m", "z_over_R", "r_m", "v_z_m_s", "fit_m_s")}
    _write_table(case / BED_CSV, rows)
    return flow


def _write_table(path: Path, cols: dict[str, np.ndarray]) -> None:
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(list(cols))
        for row in zip(*cols.values()):
            w.writerow([f"{v:.8g}" for v in row])




def plot(flow: FlowAnalysis, case: Path, title: str) -> list[Path]:
    """The paper-style figures of one run; returns the files written."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    k, o, c = flow.keys, flow.outlet, flow.centreline
    written = []

    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(10, 4))
    x = o["r_over_R"]
    ax.plot(x, o["v_z_m_s"] / -k["v_c_m_s"], "o", ms=4, color="C0", label="v_z / v_c (window mean)")
    ax.plot(x, o["v_z_fit_m_s"] / -k["v_c_m_s"], "-", color="C0",
            label=f"(1 - (r/R)²)^a, a = {k['a']:.3f} ± {k['a_err']:.3f}")
    ax.plot(x, o["phi"] / k["phi_c"], "s", ms=4, color="C1", label="phi / phi_c")
    ax.plot(x, o["phi_fit"] / k["phi_c"], "-", color="C1",
            label=f"(1 - (r/R)²)^b, b = {k['b']:.3f} ± {k['b_err']:.3f}")
    ax.set_xlabel("r / R")
    ax.set_ylabel("normalized profile at the orifice")
    ax.set_xlim(0, 1)
    ax.set_ylim(0, 1.15)
    ax.legend(fontsize=7, loc="lower left")
    ax.set_title(f"v_c = {k['v_c_m_s']:.3f} m/s, phi_c = {k['phi_c']:.3f}", fontsize=9)
    ax2.plot(x, o["v_r_m_s"], "o", ms=4, color="C2", label="v_r (window mean)")
    ax2.plot(x, o["v_r_fit_m_s"], "-", color="C2",
             label=f"v_r = s r, s = {k['v_r_slope_1_s']:.2f} 1/s")
    ax2.axhline(0, color="0.7", lw=0.8)
    ax2.set_xlabel("r / R")
    ax2.set_ylabel("radial velocity at the orifice [m/s]")
    ax2.legend(fontsize=7)
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    written.append(_save(fig, case / OUTLET_PNG))

    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(10, 4))
    above = c["z_m"] >= 0
    ax.plot(c["z_over_R"][above], c["a_z_over_g"][above], "-", color="C3")
    ax.axhline(0, color="0.7", lw=0.8)
    ax.set_xlabel("z / R (height above the orifice)")
    ax.set_ylabel("a_z / g on the centreline")
    ax.set_xlim(0, min(20.0, float(np.nanmax(c["z_over_R"]))))
    ax.set_title(f"gamma = {k['gamma_integral']:.3f} (integral), "
                 f"{k['gamma_vc']:.3f} (v_c²/2gR)", fontsize=9)
    ax2.plot(c["z_over_R"], -c["v_z_m_s"], "-", color="C0", label="-v_z")
    ax2.plot(c["z_over_R"], c["phi"], "-", color="C1", label="phi")
    ax2.set_xlabel("z / R")
    ax2.set_ylabel("centreline -v_z [m/s], phi [-]")
    ax2.legend(fontsize=7)
    ax2.set_title(f"Eq. 7 / measured W = {k['W_eq7_over_measured']:.3f} "
                  f"(with v_c: {k['W_eq7_vc_over_measured']:.3f})", fontsize=9)
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    written.append(_save(fig, case / CENTRELINE_PNG))

    if flow.bed:
        fig, ax = plt.subplots(figsize=(6, 4))
        for i, b in enumerate(flow.bed):
            ax.plot(1e3 * b["r_m"], -b["v_z_m_s"], "o", ms=3, color=f"C{i}")
            ax.plot(1e3 * b["r_m"], -b["fit_m_s"], "-", color=f"C{i}",
                    label=f"z = {b['z_over_R']:g} R: B = {1e3 * b['B_m']:.2f} mm")
        ax.set_xlabel("r [mm]")
        ax.set_ylabel("-v_z [m/s]")
        ax.set_title(f"{title}: Nedderman-Tuzun fits", fontsize=9)
        ax.legend(fontsize=7)
        fig.tight_layout()
        written.append(_save(fig, case / BED_PNG))

    if flow.plane is not None and flow.stagnant is not None:
        written.append(_flow_map(flow, case, k["flow_regime"]))
    return written


def _flow_map(flow: FlowAnalysis, case: Path, regime: str) -> Path:
    """The steady-window flow over the (r, z) plane, as ParaView would show it: the
    cells themselves coloured by speed and by solid fraction (their outlines from
    constant/polyMesh: sampling.cell_outlines_rz), the stagnant zone's edge, and
    streamlines of the grains.  A mesh whose outlines cannot be drawn so (3D)
    shows its cell centres as dots."""
    import matplotlib.pyplot as plt
    from matplotlib.collections import PolyCollection
    from matplotlib.colors import Normalize

    p = flow.plane
    assert p is not None and flow.stagnant is not None
    outlines = sampling.cell_outlines_rz(case)
    centres = (flow.centres_m[:len(outlines)]
               if outlines is not None and flow.centres_m is not None else None)
    fig, axes = plt.subplots(1, 2, figsize=(9, 7), sharey=True)
    panels = (("speed", "log10 |U.particles| [m/s] (grains only)", "viridis", Normalize(-4, 0.5)),
              ("phi", "solid fraction phi", "cividis", Normalize(0, 0.65)))

    def shown(name: str, phi: np.ndarray, v: np.ndarray) -> np.ndarray:
        """log10 speed where there are grains (the freeboard's dust masked), or phi."""
        if name == "phi":
            return v
        return np.ma.masked_where(phi < 0.05, np.log10(np.maximum(v, 1e-6)))

    for ax, (name, label, cmap, norm) in zip(axes, panels):
        if outlines is not None and centres is not None:
            r_c, z_c, _ = axisymmetric_plane(centres, np.zeros_like(centres))
            cells = PolyCollection([1e3 * o for o in outlines], cmap=cmap, norm=norm,
                                   array=shown(name, p("phi", r_c, z_c), p(name, r_c, z_c)),
                                   edgecolors="face", linewidths=0.2)
            cells.cmap.set_bad("0.85")
            ax.add_collection(cells)
            fig.colorbar(cells, ax=ax, label=label, shrink=0.7)
        else:
            dense = p.values["phi"] > 0.05
            sc = ax.scatter(1e3 * p.r_m[dense], 1e3 * p.z_m[dense], s=4, cmap=cmap, norm=norm,
                            c=shown(name, p.values["phi"][dense], p.values[name][dense]))
            fig.colorbar(sc, ax=ax, label=label, shrink=0.7)
        _stagnant_edge_and_streamlines(ax, p, flow.stagnant)
        ax.set_xlabel("r [mm]")
        ax.set_aspect("equal")
        ax.autoscale_view()
    axes[0].set_ylabel("z [mm]")
    if axes[0].get_legend_handles_labels()[0]:
        axes[0].legend(fontsize=7, loc="upper right")
    fig.suptitle(f"{regime}: the steady window's mean flow", fontsize=10)
    fig.tight_layout()
    return _save(fig, case / FLOW_MAP_PNG)


def _stagnant_edge_and_streamlines(ax, p: sampling.PlaneField, stagnant: np.ndarray) -> None:
    """The edge of the stagnant zone (the 0.5 level of the stagnant cells' mask on
    the plane's triangulation) and grain streamlines from the interpolated velocity."""
    import matplotlib.tri as mtri

    half = p.r_m >= 0
    if stagnant.any() and (~stagnant).any():
        tri = mtri.Triangulation(1e3 * p.r_m[half], 1e3 * p.z_m[half])
        if p.inside is not None:  # no contour across a wall (below the cone, outside the tube)
            centroid = 1e-3 * np.column_stack([tri.x[tri.triangles].mean(axis=1),
                                               tri.y[tri.triangles].mean(axis=1)])
            tri.set_mask(~p.inside(centroid[:, 0], centroid[:, 1]))
        ax.tricontour(tri, stagnant[half].astype(float), levels=[0.5], colors="r",
                      linewidths=1.2)
        ax.plot([], [], "r-", label="stagnant zone's edge")
    dense = p.values["phi"] > 0.05
    r = np.linspace(0, p.r_m[dense].max(), 40)
    z = np.linspace(p.z_m[dense].min(), p.z_m[dense].max(), 120)
    R, Z = np.meshgrid(r, z)
    v_r, v_z, phi = p("v_r", R, Z), p("v_z", R, Z), p("phi", R, Z)
    moving = np.isfinite(v_r) & np.isfinite(v_z) & (phi > 0.05)
    if moving.sum() > 10:
        ax.streamplot(1e3 * R, 1e3 * Z, np.where(moving, v_r, np.nan), np.where(moving, v_z, np.nan),
                      color="w", linewidth=0.5, density=1.2, arrowsize=0.6)


def _save(fig, path: Path) -> Path:
    import matplotlib.pyplot as plt

    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path

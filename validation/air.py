# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""The interstitial air at and above the orifice (issue 27, item 4).

For each finished case given: the air's pressure field, the gas-solid slip and
the drag law's regime along the axis from the outlet of the free-fall tube up
through the bed, averaged over the written times inside the case's steady
window, and the air's net force on the solids in the zone that sets W.

The air's inertia is negligible, so its momentum balance is
    0 = -alpha_a grad p + alpha_a rho_a g + K (U_p - U_a),
and the air's total force on the solids, drag plus the pressure-gradient
(buoyancy) force -phi grad p, is -(grad p - alpha_a rho_a g) ~ -grad p',
p' = p - rho_a g.x.  Its vertical part over the solids' weight,
    f = -(dp'/dz) / (phi rho_p g),
is the fraction of gravity the air takes off the grains (f > 0 brakes); the
discharge scales as sqrt(g), so the air changes W by about -f/2 where W is set.
The zone is the sphere of radius ``--zone-R`` orifice radii around the orifice's
centre; f there is volume-weighted (sum of -dp'/dz dV over sum of phi rho_p g dV).
The air's volume fluxes through the top and the outlet say where the air that
fills the dilating grains comes from.

    .venv/bin/python validation/air.py CASE [CASE ...] [--zone-R 2] [--out validation/model/air]

Writes <out>.csv (the axis profiles of every case), <out>.md and <out>.png.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

import numpy as np

from hopperfoam import foam, records, sampling
from hopperfoam.folder import read_scene, time_dirs
from hopperfoam.layout import RESULTS_JSON, SCENE_JSON
from hopperfoam.sampling import read_label_list
from hopperfoam.scene import G_M_S2, Material
from hopperfoam.series import read_field

HERE = Path(__file__).resolve().parent
ERGUN_BELOW_ALPHA_AIR = 0.8
"""GidaspowErgunWenYu uses Ergun where the air's fraction is below 0.8."""
FIELDS = ["case", "z_m", "phi", "p_rel_Pa", "v_z_particles_m_s", "v_z_air_m_s", "slip_z_m_s",
          "air_force_fraction"]


def window_times(case: Path) -> list[str]:
    """Written times inside the case's steady window (results.json), or the last
    two written times of an unfinished case (stated in the table)."""
    dirs = [d.name for d in time_dirs(case) if float(d.name) > 0 and (d / "p").exists()]
    res = case / RESULTS_JSON
    if res.exists():
        t0, t1 = json.loads(res.read_text())["steady_window_s"]
        inside = [t for t in dirs if t0 - 1e-9 <= float(t) <= t1 + 1e-9]
        if inside:
            return inside
    if not dirs:
        raise SystemExit(f"{case}: no written time holds p: run the case first")
    return dirs[-2:]


def mean_fields(case: Path, times: list[str], names: tuple[str, ...]) -> dict[str, np.ndarray]:
    out: dict[str, np.ndarray] = {}
    for name in names:
        out[name] = sum(read_field(case, t, name) for t in times) / len(times)
    return out


def force_fraction(dp_dz_Pa_m: np.ndarray, phi: np.ndarray, rho_p_kg_m3: float,
                   volume_m3: np.ndarray | None = None) -> float | np.ndarray:
    """f = -(dp'/dz)/(phi rho_p g): pointwise without volumes, else the
    volume-weighted ratio of the air's vertical force to the solids' weight."""
    weight = np.asarray(phi, float) * rho_p_kg_m3 * G_M_S2
    force = -np.asarray(dp_dz_Pa_m, float)
    if volume_m3 is None:
        return force / np.maximum(weight, 1e-3 * rho_p_kg_m3 * G_M_S2)
    V = np.asarray(volume_m3, float)
    return float(np.sum(force * V) / np.sum(weight * V))


def _ensure(case: Path, times: list[str]) -> None:
    """Cell centres and volumes (time 0) and grad(p) at the window's times, by
    OpenFOAM's own postProcess functions."""
    if not (case / "0" / "C").exists() or not (case / "0" / "V").exists():
        foam.run_step(case, ["postProcess", "-func", "writeCellCentres", "-time", "0"],
                      name="postProcess.C", overwrite=True)
        foam.run_step(case, ["postProcess", "-func", "writeCellVolumes", "-time", "0"],
                      name="postProcess.V", overwrite=True)
    missing = [t for t in times if not (case / t / "grad(p)").exists()]
    if missing:
        foam.run_step(case, ["postProcess", "-func", "grad(p)", "-time", ",".join(missing)],
                      name="postProcess.gradp", overwrite=True)


def _owner_cells(case: Path, patch: str) -> np.ndarray:
    """The cells next to a patch's faces (polyMesh's owner list over the patch's faces)."""
    from PyFoam.RunDictionary.ParsedParameterFile import ParsedBoundaryDict

    poly = case / "constant" / "polyMesh"
    entry = ParsedBoundaryDict(str(poly / "boundary"))[patch]
    start, n = int(entry["startFace"]), int(entry["nFaces"])
    owner = read_label_list(poly / "owner")
    return owner[start:start + n]


def _patch_values(case: Path, time: str, name: str, patch: str) -> np.ndarray:
    """A field's face values on a patch; a zeroGradient patch (no values written)
    takes its cells' values."""
    from PyFoam.RunDictionary.ParsedParameterFile import ParsedParameterFile

    entry = ParsedParameterFile(str(case / time / name))["boundaryField"][patch]
    if "value" not in entry:
        return read_field(case, time, name)[_owner_cells(case, patch)]
    value = entry["value"]
    return np.asarray(value.val, float) if not value.isUniform() else np.full(1, float(value.val))


def patch_flux_m3_s(case: Path, times: list[str], phase: str, patch: str) -> float:
    """The mean outward volume flux of a phase through a patch (its fraction on
    the faces times its velocity flux phi.<phase>, which OpenFOAM writes without
    the fraction), over the times, for the full revolution of a wedge (x 360 /
    wedge angle)."""
    total = 0.0
    for t in times:
        total += float(np.sum(_patch_values(case, t, f"alpha.{phase}", patch)
                              * _patch_values(case, t, f"phi.{phase}", patch)))
    scene = read_scene(case)
    revolve = 1.0 if scene.numerics.mesh_3d else 360.0 / scene.geometry.wedge_angle_deg
    return revolve * total / len(times)


def axis_cells(case: Path, r: np.ndarray) -> np.ndarray:
    """The cells of the column along the axis: on a wedge those with a point on it
    (the first cell of each row, however wide the cone makes it); on a 3D mesh,
    those within 1.5 of the innermost cell centre's radius."""
    outlines = sampling.cell_outlines_rz(case)
    if outlines is None:
        return np.flatnonzero(r < 1.5 * r.min())
    return np.flatnonzero([o[:, 0].min() < 1e-9 for o in outlines])


def analyse(case: Path, zone_R: float) -> tuple[list[dict], dict]:
    scene = read_scene(case)
    mat, geo = scene.material, scene.geometry
    rho_p, rho_a, R = mat.rho_p_kg_m3, mat.air_rho_kg_m3, geo.R_m
    times = window_times(case)
    _ensure(case, times)
    f = mean_fields(case, times, ("p", "grad(p)", "alpha.particles", "U.particles", "U.air"))
    C, V = read_field(case, "0", "C"), read_field(case, "0", "V")
    r, z = np.hypot(C[:, 0], C[:, 1]), C[:, 2]
    phi = f["alpha.particles"]
    dpdz = f["grad(p)"][:, 2] + rho_a * G_M_S2 * (1.0 - phi)   # grad p' = grad p - alpha_a rho_a g
    p_rel = f["p"] - mat.p_Pa + rho_a * G_M_S2 * z
    slip = f["U.air"][:, 2] - f["U.particles"][:, 2]
    axis = axis_cells(case, r)
    axis = axis[np.argsort(z[axis])]
    fa = force_fraction(dpdz[axis], phi[axis], rho_p)
    label = f"{case.parent.name}/{case.name}"
    rows = [{"case": label, "z_m": z[j], "phi": phi[j], "p_rel_Pa": p_rel[j],
             "v_z_particles_m_s": f["U.particles"][j, 2], "v_z_air_m_s": f["U.air"][j, 2],
             "slip_z_m_s": slip[j], "air_force_fraction": fa[i]} for i, j in enumerate(axis)]
    zone = np.hypot(r, z) < zone_R * R
    solids_out = patch_flux_m3_s(case, times, "particles", "outlet")
    summary = {
        "case": str(case), "alpha_deg": geo.alpha_deg, "level": scene.numerics.level,
        "drag": scene.granular.drag, "times": f"{times[0]}-{times[-1]} ({len(times)})",
        "zone_force_fraction": force_fraction(dpdz[zone], phi[zone], rho_p, V[zone]),
        "axis_force_fraction_max": float(np.max(fa[np.abs(z[axis]) < zone_R * R])),
        "p_min_Pa": float(np.min(p_rel[zone])), "p_max_Pa": float(np.max(p_rel[zone])),
        "slip_max_m_s": float(np.max(np.abs(slip[zone]))),
        "air_speed_max_m_s": float(np.max(np.linalg.norm(f["U.air"][zone], axis=1))),
        "ergun_fraction": float(np.mean(1.0 - phi[zone] < ERGUN_BELOW_ALPHA_AIR)),
        "air_out_outlet_m3_s": patch_flux_m3_s(case, times, "air", "outlet"),
        "air_out_top_m3_s": patch_flux_m3_s(case, times, "air", "top"),
        "solids_out_outlet_m3_s": solids_out,
    }
    summary["W_change_estimate"] = -0.5 * summary["zone_force_fraction"]
    return rows, summary


def u_mf_m_s(mat: Material) -> float:
    """Minimum fluidisation velocity of the beads by Wen & Yu's (1966) correlation,
    Re_mf = sqrt(33.7^2 + 0.0408 Ar) - 33.7: the slip at which the air carries
    the bed's weight (a scale for the slips measured)."""
    rho_a, mu, d = mat.air_rho_kg_m3, mat.air_mu_Pa_s, mat.d_p_m
    Ar = rho_a * (mat.rho_p_kg_m3 - rho_a) * G_M_S2 * d ** 3 / mu ** 2
    return (math.sqrt(33.7 ** 2 + 0.0408 * Ar) - 33.7) * mu / (rho_a * d)


def write(rows: list[dict], summaries: list[dict], out: Path, zone_R: float, command: str,
          u_mf: float) -> None:
    records.write_csv(rows, out.with_suffix(".csv"), FIELDS)
    lines = ["# The interstitial air at and above the orifice", "", f"Made by `{command}`.", "",
             "f is the air's net vertical force on the solids (drag and buoyancy) over their "
             f"weight, volume-weighted in the sphere of {zone_R:g} R around the orifice's centre; "
             "W scales as sqrt(g), so the air changes W by about -f/2.  Air fluxes are outward "
             "(negative: in), for the full revolution.  p is p - p0 + rho_a g z.  "
             f"Wen-Yu's minimum fluidisation velocity of the beads: {u_mf:.3f} m/s.", "",
             "| case | alpha | drag | times (s) | f in the zone | f max on the axis | p' in the "
             "zone (Pa) | max slip (m/s) | max air speed (m/s) | Ergun cells | air out: outlet, "
             "top (cm3/s) | solids out (cm3/s) | W change from f |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for s in summaries:
        lines.append(
            f"| {s['case']} | {s['alpha_deg']:g} | {s['drag']} | {s['times']} | "
            f"{s['zone_force_fraction']:+.4f} | {s['axis_force_fraction_max']:+.4f} | "
            f"{s['p_min_Pa']:+.1f} to {s['p_max_Pa']:+.1f} | {s['slip_max_m_s']:.3f} | "
            f"{s['air_speed_max_m_s']:.2f} | {100 * s['ergun_fraction']:.0f} % | "
            f"{1e6 * s['air_out_outlet_m3_s']:+.1f}, {1e6 * s['air_out_top_m3_s']:+.1f} | "
            f"{1e6 * s['solids_out_outlet_m3_s']:+.1f} | {100 * s['W_change_estimate']:+.2f} % |")
    out.with_suffix(".md").write_text("\n".join(lines) + "\n")


def plot(rows: list[dict], out: Path, R_m: float) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 3, figsize=(13, 5), sharey=True)
    for case in dict.fromkeys(r["case"] for r in rows):
        sel = [r for r in rows if r["case"] == case and r["z_m"] < 8 * R_m]
        zR = [r["z_m"] / R_m for r in sel]
        axes[0].plot([r["p_rel_Pa"] for r in sel], zR, label=case)
        axes[1].plot([r["slip_z_m_s"] for r in sel], zR)
        axes[2].plot([r["air_force_fraction"] for r in sel], zR)
    for ax, label in zip(axes, ("p - p0 + rho_a g z (Pa)", "slip v_z,air - v_z,particles (m/s)",
                                "air force / solids' weight")):
        ax.set_xlabel(label)
        ax.axhline(0, color="k", lw=0.5)
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("z / R (orifice at 0), on the axis")
    axes[0].legend(fontsize=7)
    fig.suptitle("The air on the axis, averaged over each case's steady window")
    records.save_figure(fig, out.with_suffix(".png"))


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("cases", type=Path, nargs="+")
    ap.add_argument("--zone-R", type=float, default=2.0,
                    help="radius of the zone around the orifice, in orifice radii")
    ap.add_argument("--out", type=Path, default=HERE / "model" / "air")
    args = ap.parse_args()
    rows, summaries = [], []
    for case in args.cases:
        if not (case / SCENE_JSON).exists():
            raise SystemExit(f"{case}: no {SCENE_JSON}: not a hopperfoam case folder")
        r, s = analyse(case, args.zone_R)
        rows += r
        summaries.append(s)
        print(f"{case}: f = {s['zone_force_fraction']:+.4f} in the zone")
    first = read_scene(args.cases[0])
    command = " ".join([".venv/bin/python validation/air.py", *sys.argv[1:]])
    write(rows, summaries, args.out, args.zone_R, command, u_mf_m_s(first.material))
    plot(rows, args.out, first.geometry.R_m)
    print(f"wrote {args.out}.csv, .md and .png")
    return 0


if __name__ == "__main__":
    sys.exit(main())

# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""The initial fill: at rest and in balance (issue 26), or homogeneous.

"balanced" (the default): the solid fraction phi(z) of the fill is the one at
which the frictional pressure p_f(phi) -- the only particle stress of a bed at
rest (no granular temperature, no kinetic pressure) -- carries the weight of the
bed above, hydrostatically:

    d p_f / d z = -(rho_p - rho_air) phi g,   p_f = 0 at the free surface z_f,

so phi = phi_min at the surface and grows with depth (about 0.59 at 4 kPa).
With depth D(phi) = integral_{phi_min}^{phi} p_f'(u) / ((rho_p - rho_air) g u) du
the profile is phi(z) = D^-1(z_f - z).  Nothing in it is out of balance: the
homogeneous fill at phi_0 = 0.60 held about 16 kPa of frictional pressure against
0 at its surface, erupted, and threw 4.5-4.8 % of the fill out through the top in
the first 0.15 s.  The walls carry no shear in this state (Janssen's arching
comes with the flow).

"homogeneous": phi_0 from the orifice plane to the fill height (setFields), the
start before issue 26.

On the mesh the balance is the solver's own, not the continuum's.  twoPhaseEulerFoam
applies the particle pressure as a face force, the linear interpolate of p_f' =
dp_f/dphi times the face-normal gradient of phi.  p_f is steep and convex, so at a
sharp free surface (phi = 0.57 under air) that force is 35 times the real jump of
p_f.  The surface layer then shot up at 2.7 m/s, even from the continuum-balanced
profile (coarse flat silo).  So every cell's phi is set from the discrete balance
with the cell above it, from the surface down:

    (p_f'(phi_c) + p_f'(phi_u)) (phi_c - phi_u) = (phi_c + phi_u) (rho_p - rho_air) g dz,

dz the distance of the two centres (faces taken midway).  Under air (phi_u = 0) this
reduces to p_f'(phi_c) = (rho_p - rho_air) g dz.  With the consistent force
(numerics.particle_pressure_force, the face difference of p_f; issue 40) the balance is
the exact one of the face:

    p_f(phi_c) - p_f(phi_u) = (phi_c + phi_u) / 2 (rho_p - rho_air) g dz.

The cell the free surface cuts
holds phi_min times its share below the surface (its faces midway between the
centres): no particle pressure, so it rests on the cell below and weighs what the
fill above the orifice plane weighs; the cells below are in balance with it.  The cell centres and
the face neighbours come from OpenFOAM (``postProcess -func writeCellCentres``,
constant/polyMesh/owner and neighbour), so any mesh takes it.
"""

from __future__ import annotations

import re
from collections.abc import Callable
from pathlib import Path

import numpy as np

from . import closures, foam, sampling, series
from .layout import ALPHA_FIELD, CONSTANT_DIR
from .scene import G_M_S2, Scene
from .shape import HopperShape

FILLS = ("balanced", "homogeneous")
SHARE_ROUND_OFF = 1e-5
"""A cell's share below the surface this close to 0 or 1 is 0 or 1 (a surface on a face):
the cell centres come from writeCellCentres to 8 digits, 2e-7 of a coarse cell's height."""


def air_density_kg_m3(scene: Scene) -> float:
    return scene.material.air_rho_kg_m3


def frictional_pressure_Pa(scene: Scene, phi):
    """p_f(phi) of the scene's frictional model (closures)."""
    g = scene.granular
    if g.frictional_model == "JohnsonJacksonFrPhi":
        return closures.pf_johnson_jackson_fr_phi(phi, g.Fr0_Pa, g.phi_min, g.phi_max, g.Fr_eta,
                                                  g.Fr_p, g.alpha_delta_min)
    return closures.pf_johnson_jackson(phi, g.Fr_Pa, g.phi_min, g.phi_max, g.Fr_eta, g.Fr_p,
                                       g.alpha_delta_min)


def depth_table(scene: Scene, n: int = 4001) -> tuple[np.ndarray, np.ndarray]:
    """(phi, depth below the free surface in m) of the balanced bed, phi from phi_min
    up to where p_f carries a column twice the silo's height."""
    g = scene.granular
    weight = (scene.material.rho_p_kg_m3 - air_density_kg_m3(scene)) * G_M_S2
    p_needed = 2.0 * weight * g.phi_max * scene.geometry.top_height_m
    hi = g.phi_max - 1e-6
    while float(frictional_pressure_Pa(scene, hi)) < p_needed:  # the tangent beyond the floor
        hi += 0.05
    phi = g.phi_min + (hi - g.phi_min) * np.linspace(0.0, 1.0, n) ** 2  # dense near phi_min
    p = frictional_pressure_Pa(scene, phi)
    # depth = integral dp / (weight phi), trapezoid in phi
    integrand_dp = np.diff(p) / (weight * 0.5 * (phi[1:] + phi[:-1]))
    depth = np.concatenate([[0.0], np.cumsum(integrand_dp)])
    return phi, depth


def balanced_phi(scene: Scene, z_m) -> np.ndarray:
    """phi at heights z of the balanced fill (0 below its bottom, fill_bottom_m, and
    above the surface)."""
    z = np.asarray(z_m, float)
    z_f = scene.geometry.fill_m
    phi_t, depth_t = depth_table(scene)
    phi = np.interp(z_f - z, depth_t, phi_t)
    return np.where((z >= fill_bottom_m(scene)) & (z <= z_f), phi, 0.0)


def pressure_prime_Pa(scene: Scene, phi):
    """dp_f/dphi of the scene's frictional model (closures; v1912's constant-Fr
    model by a central difference)."""
    g = scene.granular
    if g.frictional_model == "JohnsonJacksonFrPhi":
        return closures.pf_prime_johnson_jackson_fr_phi(phi, g.Fr0_Pa, g.phi_min, g.phi_max,
                                                        g.Fr_eta, g.Fr_p, g.alpha_delta_min)
    step = 1e-7
    return (frictional_pressure_Pa(scene, np.asarray(phi) + step)
            - frictional_pressure_Pa(scene, np.asarray(phi) - step)) / (2 * step)


def upper_neighbours(centres_m: np.ndarray, owner: np.ndarray, neighbour: np.ndarray
                     ) -> np.ndarray:
    """For every cell the face neighbour straight above it (the one reached by the
    most vertical of its connections upward), -1 where there is none."""
    d = centres_m[neighbour] - centres_m[owner[: len(neighbour)]]
    up_is_nei = d[:, 2] > 0
    lower = np.where(up_is_nei, owner[: len(neighbour)], neighbour)
    upper = np.where(up_is_nei, neighbour, owner[: len(neighbour)])
    slope = np.abs(d[:, 2]) / np.maximum(np.hypot(d[:, 0], d[:, 1]), 1e-300)
    keep = slope > 1.0  # more vertical than horizontal
    lower, upper, slope = lower[keep], upper[keep], slope[keep]
    out = np.full(len(centres_m), -1)
    best = np.full(len(centres_m), -np.inf)
    for lo, up, sl in zip(lower, upper, slope):
        if sl > best[lo]:
            best[lo], out[lo] = sl, up
    return out


def discrete_balanced_phi(scene: Scene, centres_m: np.ndarray, upper: np.ndarray
                          ) -> np.ndarray:
    """phi of every cell in the solver's discrete balance (module text), row by row
    from the surface down."""
    z = centres_m[:, 2]
    z_f = scene.geometry.fill_m
    weight = (scene.material.rho_p_kg_m3 - air_density_kg_m3(scene)) * G_M_S2
    share = surface_share(z, upper, z_f, fill_bottom_m(scene))
    phi = np.where(share < 1.0, share * scene.granular.phi_min, 0.0)
    done = share < 1.0
    hi_bound = scene.granular.phi_max + 0.2
    while not done.all():
        # the full cells whose upper neighbour is settled (air, the cut cell, or set)
        ready = ~done & ((upper < 0) | done[np.maximum(upper, 0)])
        if not ready.any():
            raise ValueError("fill: the cells' upward links form a loop")
        cells = np.flatnonzero(ready)
        up = upper[cells]
        phi_u = np.where(up >= 0, phi[np.maximum(up, 0)], 0.0)
        dz = np.where(up >= 0, z[np.maximum(up, 0)] - z[cells],
                      2.0 * (z_f - z[cells]))  # no cell above: the top boundary
        lo = np.maximum(phi_u, scene.granular.phi_min)
        hi = np.full_like(lo, hi_bound)
        residual_of = face_residual(scene, phi_u, weight * dz)
        for _ in range(80):  # bisection of the face balance: negative at lo, convex in phi_c
            mid = 0.5 * (lo + hi)
            residual = residual_of(mid)
            above = residual > 0
            hi = np.where(above, mid, hi)
            lo = np.where(above, lo, mid)
        phi[cells] = 0.5 * (lo + hi)
        done[cells] = True
    return phi


def face_residual(scene: Scene, phi_u, weight_dz_Pa) -> Callable[[np.ndarray], np.ndarray]:
    """phi_c -> the particle-pressure force on the face between a cell (phi_c) and the
    one above it (phi_u) less the weight it carries, weight_dz_Pa = (rho_p - rho_air) g
    dz [Pa], in the scene's form of the force: twice the linearised one's (module
    text), or the consistent one's.  The upper cell's part is evaluated once."""
    if scene.numerics.particle_pressure_force == "consistent":
        pf_u = frictional_pressure_Pa(scene, phi_u)
        return lambda phi_c: (frictional_pressure_Pa(scene, phi_c) - pf_u
                              - 0.5 * (phi_c + phi_u) * weight_dz_Pa)
    pp_u = pressure_prime_Pa(scene, phi_u)
    return lambda phi_c: ((pressure_prime_Pa(scene, phi_c) + pp_u) * (phi_c - phi_u)
                          - (phi_c + phi_u) * weight_dz_Pa)


def fill_bottom_m(scene: Scene) -> float:
    """Where the fill starts: the orifice plane, or with the outlet shut the outlet
    (the bed fills the free-fall tube)."""
    return -scene.geometry.tube_length_m if scene.numerics.particle_outlet == "shut" else 0.0


def surface_share(z_m: np.ndarray, upper: np.ndarray, z_fill_m: float,
                  z_bottom_m: float = 0.0) -> np.ndarray:
    """Each cell's share of its height between the fill's bottom (the orifice plane)
    and the fill height, its faces taken midway between its centre and its upper and
    lower neighbours'."""
    z = np.asarray(z_m, float)
    n = len(z)
    lower = np.full(n, -1)
    has_up = upper >= 0
    lower[upper[has_up]] = np.flatnonzero(has_up)
    up_gap = np.where(has_up, z[np.maximum(upper, 0)] - z, np.nan)
    low_gap = np.where(lower >= 0, z - z[np.maximum(lower, 0)], np.nan)
    up_gap = np.where(np.isnan(up_gap), low_gap, up_gap)  # a top row: as tall as below
    low_gap = np.where(np.isnan(low_gap), up_gap, low_gap)
    top, bottom = z + 0.5 * up_gap, z - 0.5 * low_gap
    with np.errstate(invalid="ignore"):
        share = np.clip((z_fill_m - bottom) / (top - bottom), 0.0, 1.0)
    # a surface on a face (to round-off) cuts no cell: not a cut cell of share 1 - 1.5e-7
    share = np.where(share > 1.0 - SHARE_ROUND_OFF, 1.0,
                     np.where(share < SHARE_ROUND_OFF, 0.0, share))
    share = np.where(np.isnan(share), (z <= z_fill_m).astype(float), share)  # no neighbours
    return np.where(z >= z_bottom_m, share, 0.0)


def fill_phi(scene: Scene, z_m) -> np.ndarray:
    """The scene's initial phi at heights z (either fill)."""
    z = np.asarray(z_m, float)
    if scene.run.fill == "balanced":
        return balanced_phi(scene, z)
    inside = (z >= 0.0) & (z <= scene.geometry.fill_m)  # setFields: not the tube
    return np.where(inside, scene.granular.phi_0, 0.0)


def fill_mass_kg(scene: Scene, shape: HopperShape, n: int = 20001) -> float:
    """The fill's mass, whole hopper: rho_p integral phi(z) A(z) dz (A the shape's section)."""
    z = np.linspace(fill_bottom_m(scene), scene.geometry.fill_m, n)
    area = shape.cross_section_m2(z)
    integrand = fill_phi(scene, z) * area
    return float(scene.material.rho_p_kg_m3 * np.sum(0.5 * (integrand[1:] + integrand[:-1])
                                                      * np.diff(z)))


_INTERNAL = re.compile(r"^internalField\s+[^\n]*$", re.M)


def write_fields(case: Path, scene: Scene) -> None:
    """0/alpha.particles and 0/alpha.air of the scene's fill: setFields for the
    homogeneous fill, else cell by cell from the cell centres."""
    case = Path(case)
    if scene.run.fill == "homogeneous":
        foam.run_step(case, ["setFields"], overwrite=True)
        return
    foam.run_step(case, ["postProcess", "-func", "writeCellCentres", "-time", "0"],
                  overwrite=True)
    centres = series.read_field(case, "0", "C")
    # not left in 0/: a restart needs the first written time to hold what 0/ holds
    # (run.latest_complete_time); the analysis writes 0/C again (sampling.cell_centres)
    for name in ("C", "Cx", "Cy", "Cz"):
        (case / "0" / name).unlink(missing_ok=True)
    mesh = case / CONSTANT_DIR / "polyMesh"
    upper = upper_neighbours(centres, sampling.read_label_list(mesh / "owner"),
                             sampling.read_label_list(mesh / "neighbour"))
    phi = discrete_balanced_phi(scene, centres, upper)
    set_internal_field(case / "0" / ALPHA_FIELD, phi)
    set_internal_field(case / "0" / "alpha.air", 1.0 - phi)


def set_internal_field(path: Path, values: np.ndarray) -> None:
    """Replace the internalField line of an ASCII volScalarField with ``values``."""
    text = Path(path).read_text()
    listing = "\n".join(f"{v:.10g}" for v in values)
    field = f"internalField   nonuniform List<scalar> {len(values)}\n(\n{listing}\n);"
    text, n = _INTERNAL.subn(lambda _: field, text, count=1)
    if n != 1:
        raise foam.FoamError(f"{path}: no internalField entry to replace")
    Path(path).write_text(text)

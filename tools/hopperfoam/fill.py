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

The fields are written cell by cell from the cell centres OpenFOAM computes
(``postProcess -func writeCellCentres``), so any mesh takes it.
"""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np

from . import closures, foam
from .scene import Scene
from .shape import HopperShape

FILLS = ("balanced", "homogeneous")
GAS_CONSTANT_J_KMOL_K = 8314.46
G_M_S2 = 9.81


def air_density_kg_m3(scene: Scene) -> float:
    m = scene.material
    return m.p_Pa * m.air_molar_mass_kg_kmol / (GAS_CONSTANT_J_KMOL_K * m.T_K)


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
    """phi at heights z of the balanced fill (0 below the orifice plane and above
    the surface)."""
    z = np.asarray(z_m, float)
    z_f = scene.geometry.fill_m
    phi_t, depth_t = depth_table(scene)
    phi = np.interp(z_f - z, depth_t, phi_t)
    return np.where((z >= 0.0) & (z <= z_f), phi, 0.0)


def fill_phi(scene: Scene, z_m) -> np.ndarray:
    """The scene's initial phi at heights z (either fill)."""
    z = np.asarray(z_m, float)
    if scene.run.fill == "balanced":
        return balanced_phi(scene, z)
    inside = (z >= 0.0) & (z <= scene.geometry.fill_m)
    return np.where(inside, scene.granular.phi_0, 0.0)


def fill_mass_kg(scene: Scene, shape: HopperShape, n: int = 20001) -> float:
    """The fill's mass, whole hopper: rho_p integral phi(z) pi w(z)^2 dz."""
    z = np.linspace(0.0, scene.geometry.fill_m, n)
    area = math.pi * shape.wall_radius_m(z) ** 2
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
    z = read_vector_field(case / "0" / "C")[:, 2]
    for name in ("C", "Cx", "Cy", "Cz", "V"):
        (case / "0" / name).unlink(missing_ok=True)
    phi = fill_phi(scene, z)
    set_internal_field(case / "0" / "alpha.particles", phi)
    set_internal_field(case / "0" / "alpha.air", 1.0 - phi)


def read_vector_field(path: Path) -> np.ndarray:
    """The internalField of an ASCII volVectorField as an (n, 3) array."""
    text = Path(path).read_text()
    m = re.search(r"internalField\s+nonuniform\s+List<vector>\s*(\d+)\s*\(", text)
    if not m:
        raise foam.FoamError(f"{path}: no nonuniform vector internalField")
    n = int(m.group(1))
    body = text[m.end():]
    values = np.array(body[: body.index("\n)")].replace("(", " ").replace(")", " ").split(),
                      float)
    if values.size != 3 * n:
        raise foam.FoamError(f"{path}: {values.size // 3} vectors where {n} were announced")
    return values.reshape(n, 3)


def set_internal_field(path: Path, values: np.ndarray) -> None:
    """Replace the internalField line of an ASCII volScalarField with ``values``."""
    text = Path(path).read_text()
    listing = "\n".join(f"{v:.10g}" for v in values)
    field = f"internalField   nonuniform List<scalar> {len(values)}\n(\n{listing}\n);"
    text, n = _INTERNAL.subn(lambda _: field, text, count=1)
    if n != 1:
        raise foam.FoamError(f"{path}: no internalField entry to replace")
    Path(path).write_text(text)

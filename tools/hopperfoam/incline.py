# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""Code verification with a flowing exact answer: a bed flowing steadily down an
inclined plane (issue 40).

A layer of depth H on a rough (no-slip) plane inclined at theta, infinitely long:
one column of cells across the layer, periodic along the slope, air above the
bed.  In the steady uniform flow the model's own equations reduce, at each depth
s below the free surface, to two integrals and a local algebraic problem:

    p_s(s) = int_0^s phi (rho_p - rho_air) g cos(theta) ds'    (normal balance)
    tau(s) = int_0^s (phi rho_p + (1 - phi) rho_air) g sin(theta) ds'
    p_s    = p_f(phi) + p_kin(phi, Theta),  tau = phi rho_p nu(phi, gammaDot) gammaDot

with Theta the algebraic temperature of the shear rate and nu the kinetic and
frictional (mu(I)) viscosity of the scene's closures (box.expected, the formulas
the box check verifies against the solver, conduction off); the air moves with
the grains (no slip between them in a uniform flow).  The velocity is
u(y) = int_0^y gammaDot dy' from the plane.  Bagnold's profile is its
incompressible, kinetic-free limit.

:func:`reference` integrates these to round-off; :func:`write` makes the
OpenFOAM column (cases/incline over the silo template) started from them; the
study validation/verification_incline.py runs it on three levels and gives the
observed order of u.

Status (session 26, not yet a verification): the reference is reproducible (n =
500 and 1000 steps agree to 7e-4 of u_s) and the solver's nut and Theta at the
start equal the formulas cell by cell; but the column does not stay on the
reference.  With p_rgh periodic the layer stops (the periodic p_rgh is a pressure
gradient that carries the mixture's weight along the slope: hence the jump,
_periodic_pressure); with the jump it first accelerates, then the particles
move across the layer (v up to 4e-3 m/s) and it decelerates onto the creeping
branch of the capped viscosity (nu = maxNut at low shear: a second steady
solution of the capped equations, u_s ~ 1e-3 m/s), at 2, 1 and 0.5 d alike.  With
the default e_n = 0.97 the steady equations have a collisional branch beside the
dense one (phi 0.53, u_s 1.5 m/s against 0.2).  Measured on 20 cells after 0.4 s:
u_s 0.081 m/s against 0.208; phi evened out over the three rows at the plane
(0.5728/0.5724/0.5719 to 0.5723) and the two under the lid (0.5519/0.5437 to
0.5515), where the boundary faces carry no drop of p_s (alpha zero-gradient), with
v up to -4e-3 m/s there and below 3e-6 m/s between.  Next: a steeper plane away from
the creeping branch's reach, the start's Theta and phi from the discrete balance,
and the lid's particle condition checked against the traction-free surface.
"""

from __future__ import annotations

import dataclasses
import json
import math
import shutil
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from . import box, closures, foam
from .layout import ALPHA_FIELD, CASE_TEMPLATE, ORIG_DIR, REPO, U_FIELD
from .scene import G_M_S2, Scene

INCLINE_TEMPLATE = REPO / "cases" / "incline"


@dataclass(frozen=True)
class Incline:
    theta_deg: float = 13.0
    """Slope of the plane: tan(theta) = 0.231 lies inside the stress ratios the dense
    branch of the default closures takes (phi mu_s = 0.19-0.21 up to about 0.28,
    where the kinetic pressure alone exceeds the bed's)."""
    depth_m: float = 0.02
    """Depth H of the layer (20 d)."""
    air_m: float = 0.0
    """Air above the layer.  0: the layer fills the column up to a slip lid (no shear,
    and in the steady state no load on it: the traction-free surface of the flow
    without the dilute layer the model makes of a free surface in air)."""


def verification_scene(scene: Scene) -> Scene:
    """The scene's closures with the algebraic Theta local (no conduction filter), a
    no-slip plane, and frictional stresses only where the formulas hold."""
    return scene.with_overrides(
        granular={"theta_conduction": False, "wall_model": "partialSlip",
                  "wall_slip_fraction": 1.0},
        numerics={"particle_top": "lid"})


def _local(scene: Scene, phi, gamma_dot) -> tuple[np.ndarray, np.ndarray]:
    """(p_s, tau) at phi and gammaDot in simple shear, the scene's closures (arrays)."""
    mat = scene.material
    phi = np.atleast_1d(np.asarray(phi, float))
    gd = np.atleast_1d(np.asarray(gamma_dot, float))
    c = box.expected(scene, phi, gd)
    e = mat.e_n if scene.granular.kinetic_theory == "ChialvoSundaresanKineticTheory" \
        else mat.e_eff
    p_kin = closures.granular_pressure_lun(phi, c["Theta"], c["gs0"], mat.rho_p_kg_m3, e)
    tau = phi * mat.rho_p_kg_m3 * c["nut"] * gd + (1.0 - phi) * mat.air_mu_Pa_s * gd
    return c["pf"] + p_kin, tau


def local_state(scene: Scene, p_Pa: float, tau_Pa: float, guess: tuple[float, float],
                tol: float = 1e-12) -> tuple[float, float]:
    """(phi, gammaDot) of the dense branch whose p_s and shear stress are p and tau:
    Newton in (phi, ln gammaDot) from ``guess`` (the neighbouring depth's state), its
    Jacobian by central differences, the step halved until the residual falls."""
    x = np.array([guess[0], math.log(guess[1])])

    def miss(v: np.ndarray) -> np.ndarray:
        ps, tau = _local(scene, v[0], math.exp(v[1]))
        return np.array([math.log(ps[0] / p_Pa), math.log(tau[0] / tau_Pa)])

    f = miss(x)
    for _ in range(60):
        if np.abs(f).max() < tol:
            return float(x[0]), math.exp(x[1])
        eps = np.array([1e-7, 1e-6])
        J = np.column_stack([(miss(x + eps[k] * np.eye(2)[k]) - miss(x - eps[k] * np.eye(2)[k]))
                             / (2 * eps[k]) for k in range(2)])
        step = np.linalg.solve(J, -f)
        lam = 1.0
        while lam > 1e-4:
            trial = x + lam * step
            if trial[0] > 0:
                ft = miss(trial)
                if np.all(np.isfinite(ft)) and np.abs(ft).max() < np.abs(f).max():
                    x, f = trial, ft
                    break
            lam *= 0.5
        else:
            break
    raise ValueError(f"incline: no dense state with p_s = {p_Pa:.4g} Pa and tau = {tau_Pa:.4g} Pa "
                     f"near phi {guess[0]:.4g}, gammaDot {guess[1]:.4g} 1/s (residual "
                     f"{np.abs(f).max():.2e}): a steeper plane than this model's dense flow "
                     "takes, or too fine a start")


def _first_state(scene: Scene, p_Pa: float, tau_Pa: float) -> tuple[float, float]:
    """A start for Newton at the shallowest depth: on a grid of (phi, gammaDot) of the
    dense branch, the point of the least relative miss."""
    g = scene.granular
    phi = np.linspace(g.phi_min - 0.02, g.phi_max - g.alpha_delta_min, 300)
    gd = np.exp(np.linspace(math.log(1e-3), math.log(1e3), 300))
    P, G = np.meshgrid(phi, gd, indexing="ij")
    ps, tau = _local(scene, P.ravel(), G.ravel())
    with np.errstate(divide="ignore", invalid="ignore"):
        m = np.abs(np.log(ps / p_Pa)) + np.abs(np.log(tau / tau_Pa))
    i = int(np.nanargmin(m))
    return float(P.ravel()[i]), float(G.ravel()[i])


@dataclass(frozen=True)
class Reference:
    y_m: np.ndarray
    """Heights above the plane, the surface last."""
    phi: np.ndarray
    gamma_dot_1_s: np.ndarray
    u_m_s: np.ndarray

    def at(self, y_m) -> tuple[np.ndarray, np.ndarray]:
        """(phi, u) at heights y (linear in the fine reference grid)."""
        return np.interp(y_m, self.y_m, self.phi), np.interp(y_m, self.y_m, self.u_m_s)


def reference(scene: Scene, incline: Incline, n: int = 1000) -> Reference:
    """The steady profile, integrated from the surface down (midpoint rule in depth,
    the midpoint's phi by fixed point), then u from the plane up.  The air above
    the bed slides with it on the slip top (the air's condition there is zero
    gradient), so its weight along the slope enters as the shear at the surface."""
    mat = scene.material
    th = math.radians(incline.theta_deg)
    rho_a, rho_p = mat.air_rho_kg_m3, mat.rho_p_kg_m3
    ds = incline.depth_m / n
    phi, gd = np.empty(n), np.empty(n)
    p = 0.0
    tau = rho_a * G_M_S2 * math.sin(th) * incline.air_m

    def rates(ph: float) -> tuple[float, float]:
        return (ph * (rho_p - rho_a) * G_M_S2 * math.cos(th),
                (ph * rho_p + (1 - ph) * rho_a) * G_M_S2 * math.sin(th))

    state: tuple[float, float] | None = None  # the last depth's (phi, gammaDot)
    for i in range(n):
        ph = state[0] if state else scene.granular.phi_min
        for _ in range(3):  # the step's midpoint from its own phi
            dp, dtau = rates(ph)
            p_mid, t_mid = p + 0.5 * ds * dp, tau + 0.5 * ds * dtau
            found = local_state(scene, p_mid, t_mid, state or _first_state(scene, p_mid, t_mid))
            ph = found[0]
        state = found
        phi[i], gd[i] = found
        dp, dtau = rates(ph)
        p, tau = p + ds * dp, tau + ds * dtau
    y = incline.depth_m - (np.arange(n) + 0.5)[::-1] * ds  # from the plane up
    phi_up, gd_up = phi[::-1], gd[::-1]
    # u at the midpoints: gammaDot integrated from the no-slip plane (the half step
    # below the first midpoint with gammaDot extrapolated to the plane)
    gd0 = 1.5 * gd_up[0] - 0.5 * gd_up[1]
    u = np.concatenate([[0.25 * ds * (gd0 + gd_up[0])],
                        ds * 0.5 * (gd_up[1:] + gd_up[:-1])]).cumsum()
    return Reference(y, phi_up, gd_up, u)


def _periodic_pressure(case: Path, scene: Scene, phi: np.ndarray, g_x_L: float) -> None:
    """p_rgh = p - rho gh jumps across the slope's periodic faces: the pressure p of
    the infinite layer is the same at x and x + L, gh is not (g has a component
    g_x along the slope).  Without the jump, p_rgh periodic means a pressure
    gradient along the slope that carries the mixture's weight there, and the layer
    stops.  The jump rho_mix g_x L per face, rho_mix from the start's phi (the
    steady state's differs from it by the discretisation error only), with the sign
    of OpenFOAM's fixedJump (the neighbour value across the master patch is the
    cell's plus the jump)."""
    rho = phi * scene.material.rho_p_kg_m3 + (1 - phi) * scene.material.air_rho_kg_m3
    jump = "\n".join(f"{v:.12g}" for v in -rho * g_x_L)
    entries = "".join(
        f"    {patch}\n    {{\n        type            fixedJump;\n        patchType       cyclic;\n"
        f"        jump            nonuniform List<scalar> {len(rho)}\n(\n{jump}\n);\n"
        f"        value           $internalField;\n    }}\n" for patch in ("left", "right"))
    path = case / "0" / "p_rgh"
    text = path.read_text()
    anchor = '    #includeEtc "caseDicts/setConstraintTypes"'
    if text.count(anchor) != 1:
        raise ValueError(f"{path}: no single '{anchor.strip()}' to put the jump before")
    path.write_text(text.replace(anchor, entries + anchor))


def write(scene: Scene, incline: Incline, out: Path, n_cells: int, end_time_s: float,
          ref: Reference | None = None) -> Path:
    """The incline column in ``out`` (must not exist): n_cells across the layer (and as
    many of the same size in the air above), started from the reference profile."""
    out = Path(out)
    if out.exists():
        raise FileExistsError(f"{out} exists: choose a new folder or remove it")
    if n_cells < 4:
        raise ValueError(f"n_cells = {n_cells}: the layer needs at least 4 cells")
    scene = verification_scene(scene)
    ref = ref or reference(scene, incline)
    h = incline.depth_m / n_cells
    n_air = round(incline.air_m / h)
    n = n_cells + n_air
    th = math.radians(incline.theta_deg)
    try:
        box.column_case(scene, out, INCLINE_TEMPLATE, "inclineDict",
                        f"nCells {n};\nh {h:.12g};\nheight {n * h:.12g};\n"
                        f"endTime {end_time_s:g};\ngx {G_M_S2 * math.sin(th):.12g};\n"
                        f"gy {-G_M_S2 * math.cos(th):.12g};\n")
        shutil.copytree(CASE_TEMPLATE / ORIG_DIR, out / ORIG_DIR)
        (out / "incline.json").write_text(json.dumps(
            {**dataclasses.asdict(incline), "n_cells": n_cells, "h_m": h}, indent=2) + "\n")
        foam.run_step(out, ["blockMesh"])
        shutil.copytree(out / ORIG_DIR, out / "0")
        y = (np.arange(n) + 0.5) * h
        phi, u = ref.at(y)
        bed = y < incline.depth_m
        phi = np.where(bed, phi, 0.0)
        u = np.where(bed, u, u[bed][-1])  # the air above (if any) with the surface
        U = np.column_stack([u, np.zeros(n), np.zeros(n)])
        box._set_internal(out / "0" / ALPHA_FIELD, phi)
        box._set_internal(out / "0" / "alpha.air", 1.0 - phi)
        box._set_internal(out / "0" / U_FIELD, U)
        box._set_internal(out / "0" / "U.air", U)
        _periodic_pressure(out, scene, phi, G_M_S2 * math.sin(th) * n * h)
    except BaseException:
        shutil.rmtree(out, ignore_errors=True)
        raise
    return out

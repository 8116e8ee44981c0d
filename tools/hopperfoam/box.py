# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""Box checks of the kinetic-theory closures against their formulas.

A column of cells along y, periodic in x and y, with one solid fraction per
cell and the simple shear U = (gammaDot y, 0, 0) in both phases: twoPhaseEulerFoam runs one time
step of 1e-9 s (the fields stay the initial ones), and what its particle
turbulence model wrote (Theta, nut, nuFric and, with the project's model,
gs0, g0prime, pf, pfPrime) is compared cell by cell with
:mod:`hopperfoam.closures` and with finite differences of its own values.
The case is cases/box (controlDict, blockMeshDict, 0.orig) over the silo
template's constant/ and fvSchemes/fvSolution, with the scene's sceneDict.

    hopperfoam box [--set granular.kinetic_theory=kineticTheory ...]
"""

from __future__ import annotations

import dataclasses
import json
import re
import shutil
import subprocess
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from . import closures, foam
from .case import SCENE_JSON, scene_dict_text
from .folder import time_dirs
from .layout import (
    ALPHA_FIELD,
    CASE_TEMPLATE,
    CONSTANT_DIR,
    ORIG_DIR,
    REPO,
    SCENE_DICT,
    SYSTEM_DIR,
    U_FIELD,
)
from .scene import Scene
from .series import read_field

BOX_TEMPLATE = REPO / "cases" / "box"
DT_S = 1.0e-9
CELL_M = 1.0e-3
FD_STEP = 1.0e-4
"""Solid-fraction step of the finite-difference triples (phi - h, phi, phi + h)."""


def default_phis() -> np.ndarray:
    """Dilute to beyond the frictional tangent point and the g0 jamming cut."""
    return np.array([0.02, 0.10, 0.30, 0.45, 0.50, 0.53, 0.56, 0.58, 0.595, 0.605, 0.615, 0.625])


@dataclass
class Box:
    case: Path
    phi: np.ndarray
    """Cell solid fractions, padding cells included."""
    gamma_dot_1_s: float
    centre: np.ndarray
    """Indices of the middle cell of each triple (phi - h, phi, phi + h): the cells
    compared, whose neighbours differ by only h, so that the one step's
    pressure-gradient flux (p' grad phi) leaves their strain rate exact."""


def cell_values(phis: np.ndarray, h: float = FD_STEP) -> tuple[np.ndarray, np.ndarray]:
    """Each phi as a triple (phi - h, phi, phi + h), two padding cells at each end
    (the shear jumps across the periodic wrap); returns (values, centre indices)."""
    triples = np.concatenate([[p - h, p, p + h] for p in phis])
    pad = 2
    values = np.concatenate([[triples[0]] * pad, triples, [triples[-1]] * pad])
    centre = pad + 1 + 3 * np.arange(len(phis))
    return values, centre


def _set_internal(path: Path, values: np.ndarray) -> None:
    """Replace a field file's uniform internalField by one value (or vector) per cell."""
    if values.ndim == 1:
        items = "\n".join(f"{v:.14g}" for v in values)
        kind = "scalar"
    else:
        items = "\n".join("(" + " ".join(f"{c:.14g}" for c in v) + ")" for v in values)
        kind = "vector"
    text = path.read_text()
    new, n = re.subn(r"internalField\s+uniform[^;]*;",
                     f"internalField   nonuniform List<{kind}>\n{len(values)}\n(\n{items}\n);",
                     text, count=1)
    if n != 1:
        raise ValueError(f"{path}: no uniform internalField to replace")
    path.write_text(new)


def column_case(scene: Scene, out: Path, template: Path, dict_name: str, dict_text: str
                ) -> None:
    """A one-column case in ``out``: the silo template's constant/ and fvSchemes,
    fvSolution under ``template``'s own files, the scene's sceneDict and scene.json,
    and constant/<dict_name> (the column's sizes) that its dictionaries include."""
    shutil.copytree(CASE_TEMPLATE / CONSTANT_DIR, out / CONSTANT_DIR)
    (out / SYSTEM_DIR).mkdir()
    for name in ("fvSchemes", "fvSolution"):
        shutil.copy(CASE_TEMPLATE / SYSTEM_DIR / name, out / SYSTEM_DIR / name)
    shutil.copytree(template, out, dirs_exist_ok=True)
    (out / CONSTANT_DIR / SCENE_DICT).write_text(scene_dict_text(scene))
    (out / CONSTANT_DIR / dict_name).write_text(dict_text)
    (out / SCENE_JSON).write_text(json.dumps(scene.to_dict(), indent=2) + "\n")


def write(scene: Scene, out: Path, phis: np.ndarray | None = None,
          gamma_dot_1_s: float = 10.0, steps: int = 1, dt_s: float = DT_S) -> Box:
    """The box case for ``scene`` in ``out`` (must not exist), meshed and initialised;
    it runs ``steps`` time steps of DT_S (more than one iterates a model's own
    fixed point, the fluidity's, while the flow stays the initial one: take a
    shorter ``dt_s`` for many steps)."""
    out = Path(out)
    if out.exists():
        raise FileExistsError(f"{out} exists: choose a new --out or remove it")
    phis = default_phis() if phis is None else np.asarray(phis, float)
    if np.any(phis <= FD_STEP) or np.any(phis + FD_STEP >= 1.0):
        raise ValueError(f"box solid fractions must lie in ({FD_STEP}, {1 - FD_STEP})")
    if steps < 1:
        raise ValueError(f"steps = {steps}: the box runs at least one time step")
    if not gamma_dot_1_s > 0:
        raise ValueError(f"gamma_dot_1_s = {gamma_dot_1_s}: the shear rate must be positive")
    # the closed box keeps the perfect-gas air: with both phases incompressible its
    # pressure equation had no level to hold on to (GAMG stopped on a floating-point
    # exception); the particle closures the box checks do not depend on the air
    scene = dataclasses.replace(scene, run=dataclasses.replace(scene.run, write_closures=True),
                                material=dataclasses.replace(scene.material,
                                                             air_compressible=True))
    values, centre = cell_values(phis)
    n = len(values)
    try:
        column_case(scene, out, BOX_TEMPLATE, "boxDict",
                    f"nCells {n};\nh {CELL_M:g};\nlength {n * CELL_M:.12g};\ndeltaT {dt_s:g};\n"
                    f"endTime {steps * dt_s:.12g};\nsteps {steps};\n")
        # closed periodic box: the pressure needs a reference
        env = foam.foam_env(out)
        for key, value in (("pRefCell", "0"), ("pRefValue", f"{scene.material.p_Pa:g}")):
            subprocess.run(["foamDictionary", "-case", str(out), "-entry", f"PIMPLE.{key}",
                            "-add", value, str(out / SYSTEM_DIR / "fvSolution")],
                           env=env, check=True, capture_output=True)
        foam.run_step(out, ["blockMesh"])
        shutil.copytree(out / ORIG_DIR, out / "0")
        y = (np.arange(n) + 0.5) * CELL_M
        U = np.column_stack([gamma_dot_1_s * y, np.zeros(n), np.zeros(n)])
        _set_internal(out / "0" / ALPHA_FIELD, values)
        _set_internal(out / "0" / "alpha.air", 1.0 - values)
        _set_internal(out / "0" / U_FIELD, U)
        _set_internal(out / "0" / "U.air", U)
    except BaseException:
        shutil.rmtree(out, ignore_errors=True)
        raise
    return Box(out, values, gamma_dot_1_s, centre)


FIELDS = ("Theta", "nut", "nuFric", "gs0", "g0prime", "pf", "pfPrime")
MODEL_FIELDS = ("fluidity",)
"""Fields of optional models, read where written (not compared by :func:`compare`)."""


def run(box: Box) -> dict[str, np.ndarray]:
    """The solver's steps; the particle closure fields written at the end (those
    the model has)."""
    foam.run_step(box.case, ["twoPhaseEulerFoam"])
    times = [p for p in time_dirs(box.case) if float(p.name) > 0]
    if not times:
        raise foam.FoamError(f"{box.case}: the solver wrote no time directory (log.twoPhaseEulerFoam)")
    t = times[-1].name
    out = {}
    for name in FIELDS + MODEL_FIELDS:
        path = box.case / t / f"{name}.particles"
        if path.exists():
            out[name] = read_field(box.case, t, f"{name}.particles")
    return out


def expected(scene: Scene, phi: np.ndarray, gamma_dot_1_s: float | np.ndarray
             ) -> dict[str, np.ndarray]:
    """The closures of the scene's models at ``phi`` in simple shear, from
    :mod:`hopperfoam.closures` (cap maxNut applied as the solver does)."""
    mat, gran = scene.material, scene.granular
    d, rho = mat.d_p_m, mat.rho_p_kg_m3
    if gran.kinetic_theory == "ChialvoSundaresanKineticTheory":
        e, e_diss = mat.e_n, closures.e_eff(mat.e_n, mat.mu_friction)
    else:
        e = e_diss = mat.e_eff
    if gran.radial_model == "ChialvoSundaresan":
        g0 = closures.g0_chialvo_sundaresan(phi, gran.phi_jam, gran.alpha_delta_jam)
        g0p = closures.g0prime_chialvo_sundaresan(phi, gran.phi_jam, gran.alpha_delta_jam)
    elif gran.radial_model == "SinclairJackson":
        g0, g0p = closures.g0_sinclair_jackson(phi, gran.phi_min, gran.phi_max), None
    else:
        raise ValueError(f"no closure formula for radial_model {gran.radial_model!r}")
    fr = (gran.phi_min, gran.phi_max, gran.Fr_eta, gran.Fr_p, gran.alpha_delta_min)
    if gran.frictional_model == "JohnsonJacksonFrPhi":
        pf = closures.pf_johnson_jackson_fr_phi(phi, gran.Fr0_Pa, *fr)
        pfp = closures.pf_prime_johnson_jackson_fr_phi(phi, gran.Fr0_Pa, *fr)
    else:
        pf, pfp = closures.pf_johnson_jackson(phi, gran.Fr_Pa, *fr), None
    L = (gran.mean_free_path_max_d * d
         if gran.kinetic_theory == "ChialvoSundaresanKineticTheory" else 0.0)
    fl = closures.mean_free_path_factor(phi, g0, d, L)
    theta = np.minimum(closures.theta_algebraic_shear(phi, g0, gamma_dot_1_s, d, e, e_diss, fl),
                       100.0)
    nu_kin = np.minimum(closures.nu_gidaspow(phi, theta, g0, d, e, fl), gran.max_nut_m2_s)
    if gran.frictional_viscosity == "muI":
        p_I = (pf + closures.granular_pressure_lun(phi, theta, g0, rho, e)
               if gran.inertial_pressure == "total" else None)
        nu_f = closures.nu_mu_I(pf, rho, gamma_dot_1_s, d, gran.mu_s, gran.mu_I_slope, p_I,
                                gran.mu_I_low)
    else:
        nu_f = closures.nu_schaeffer(pf, rho, gamma_dot_1_s, mat.friction_angle_deg)
    nu_f = np.where(phi > gran.phi_min, np.minimum(nu_f, gran.max_nut_m2_s - nu_kin), 0.0)
    out = {"Theta": theta, "nut": nu_kin + nu_f, "nuFric": nu_f, "gs0": g0, "pf": pf}
    if g0p is not None:
        out["g0prime"] = g0p
    if pfp is not None:
        out["pfPrime"] = pfp
    return out


@dataclass
class Check:
    field: str
    against: str
    max_rel_err: float
    tol: float

    @property
    def ok(self) -> bool:
        return bool(self.max_rel_err <= self.tol)


def _rel(a: np.ndarray, b: np.ndarray) -> float:
    scale = np.maximum(np.abs(b), 1e-12 * max(np.max(np.abs(b)), 1e-300))
    return float(np.max(np.abs(a - b) / scale))


def compare(box: Box, got: dict[str, np.ndarray], scene: Scene,
            tol: float = 1e-5, fd_tol: float = 2e-3) -> list[Check]:
    """Every written field against its formula (relative, checked cells), and
    the derivatives against central differences of the written values."""
    want = expected(scene, box.phi, box.gamma_dot_1_s)
    i = box.centre
    checks = []
    for name, values in got.items():
        if name in want:
            a, b = values[i], want[name][i]
            keep = np.abs(b) > 0
            err = _rel(a[keep], b[keep]) if keep.any() else float(np.max(np.abs(a)))
            if (~keep).any():  # where the formula is zero, the field must be too
                err = max(err, float(np.max(np.abs(a[~keep]))))
            checks.append(Check(name, "formula", err, tol))
    c = box.centre
    dphi = box.phi[c + 1] - box.phi[c - 1]
    for f, fp in (("gs0", "g0prime"), ("pf", "pfPrime")):
        if f in got and fp in got:
            fd = (got[f][c + 1] - got[f][c - 1]) / dphi
            # central differences are exact only away from the kinks
            smooth = _smooth_mask(scene, box.phi[c], f)
            if smooth.any():
                checks.append(Check(fp, "finite differences", _rel(got[fp][c][smooth], fd[smooth]),
                                    fd_tol))
    return checks


def _smooth_mask(scene: Scene, phi: np.ndarray, field: str) -> np.ndarray:
    g = scene.granular
    kinks = ([g.phi_jam - g.alpha_delta_jam] if field == "gs0"
             else [g.phi_min, g.phi_max - g.alpha_delta_min])
    mask = np.ones_like(phi, dtype=bool)
    for k in kinks:
        mask &= np.abs(phi - k) > 2 * FD_STEP
    if field == "pf":
        mask &= phi > g.phi_min
    return mask


def table(checks: list[Check]) -> str:
    rows = ["| field | against | max relative error | tolerance | ok |", "|---|---|---|---|---|"]
    rows += [f"| {c.field} | {c.against} | {c.max_rel_err:.2e} | {c.tol:g} | "
             f"{'yes' if c.ok else 'NO'} |" for c in checks]
    return "\n".join(rows)


BUILTIN = {"kinetic_theory": "kineticTheory", "radial_model": "SinclairJackson",
           "frictional_model": "JohnsonJacksonSchaeffer", "wall_friction_angle_deg": 0.0,
           "mean_free_path_max_d": 0.0, "theta_conduction": False,
           "frictional_viscosity": "Schaeffer"}
"""v1912's models, as the case ran before the project's library (no frictional
pressure field for the wall friction, no dilute limiter)."""
MODEL_SETS: dict[str, dict] = {
    "project": {"theta_conduction": False},
    "project, Schaeffer": {"theta_conduction": False, "frictional_viscosity": "Schaeffer"},
    "project, I from p_f + p_k": {"theta_conduction": False, "inertial_pressure": "total"},
    "project, Barker-Gray mu(I)": {"theta_conduction": False, "mu_I_low": "BarkerGray"},
    "v1912 built-in": BUILTIN,
}
"""The model sets the box suite checks: granular-field overrides of the defaults.
The conduction filter of Theta is off: the box checks each local closure against
its formula (the filter spreads Theta between the box's cells by design)."""


def suite(work: Path, md: Path | None, gamma_dot_1_s: float = 10.0) -> bool:
    """Every MODEL_SETS entry in its own box under ``work``; a markdown report."""
    work = Path(work)
    lines = ["# Box checks of the kinetic-theory closures", "",
             "Made by `hopperfoam box` (tools/hopperfoam/box.py).  A column of "
             f"{len(default_phis())} cell triples (phi - 1e-4, phi, phi + 1e-4), phi = "
             + ", ".join(f"{p:g}" for p in default_phis())
             + f", in simple shear gammaDot = {gamma_dot_1_s:g} 1/s; twoPhaseEulerFoam "
             f"(the project's build) runs one step of {DT_S:g} s and its particle fields "
             "are compared, at the middle cell of each triple, with the formulas in "
             "tools/hopperfoam/closures.py (written independently from the papers), and "
             "g0prime and pfPrime with central differences of the solver's own g0 and "
             "p_f (away from the kinks at phi_min, phi_max - alphaDeltaMin and "
             "phi_c - alphaDeltaJam).", ""]
    all_ok = True
    for name, overrides in MODEL_SETS.items():
        scene = Scene().with_overrides(granular=overrides)
        case = work / re.sub(r"\W+", "_", name).strip("_")
        if case.exists():
            shutil.rmtree(case)
        b = write(scene, case, gamma_dot_1_s=gamma_dot_1_s)
        checks = compare(b, run(b), scene)
        all_ok &= all(c.ok for c in checks)
        g = scene.granular
        lines += [f"## {name}: {g.kinetic_theory}, {g.radial_model}, {g.frictional_model}"
                  + (f" ({g.frictional_viscosity})" if g.frictional_model == "JohnsonJacksonFrPhi"
                     else ""), "", table(checks), ""]
    if md is not None:
        Path(md).write_text("\n".join(lines))
    return all_ok


def command(work: Path, md: Path, gamma_dot_1_s: float) -> int:
    """``hopperfoam box``: the suite, its report printed; exit code 1 if a check failed."""
    ok = suite(work, md, gamma_dot_1_s)
    print(md.read_text())
    print(f"wrote {md}" + ("" if ok else ": SOME CHECKS FAILED"))
    return 0 if ok else 1

# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""A twoPhaseEulerFoam case directory from the one template in cases/silo.

The template dictionaries are plain OpenFOAM files that ``#include``
constant/sceneDict; this module writes that file (every value with its unit)
from the typed :class:`~hopperfoam.scene.Scene`, copies the template, and
builds the mesh.  No dictionary text lives in Python, and nothing is copied
per angle.
"""

from __future__ import annotations

import json
import shutil
import sys
from pathlib import Path

from . import closures, foam, mesh
from .folder import has_mesh, read_mesh, read_scene
from .layout import (
    CASE_TEMPLATE,
    CONSTANT_DIR,
    MESH_JSON,
    ORIG_DIR,
    SCENE_DICT,
    SCENE_JSON,
    SYSTEM_DIR,
    WRITTEN_SCENE_JSON,
)
from .records import CorruptRecord, read_json, write_json
from .scene import (
    CONVECTION_SCHEMES,
    G_M_S2,
    GRADIENT_SCHEMES,
    ORTHOGONAL_DEG,
    Granular,
    Scene,
    SceneError,
)


def sn_grad_scheme(scene: Scene, non_orthogonality_deg: float | None) -> str:
    """The face-normal gradient scheme of numerics.sn_grad: 'auto' leaves out the
    non-orthogonal correction where the mesh (its checkMesh maximum) is orthogonal
    within ORTHOGONAL_DEG, and keeps it where the mesh is not, or not yet, known."""
    mode = scene.numerics.sn_grad
    if mode == "auto":
        orthogonal = (non_orthogonality_deg is not None
                      and non_orthogonality_deg < ORTHOGONAL_DEG)
        return "uncorrected" if orthogonal else "corrected"
    return mode


def outlet_pressure_Pa(scene: Scene) -> float:
    """The outlet's static pressure (material.outlet_air_pressure): the top's, or the
    still air's p_Pa + rho_air g (top - outlet)."""
    mat, geo = scene.material, scene.geometry
    if mat.outlet_air_pressure == "ambient":
        return mat.p_Pa
    return mat.p_Pa + mat.air_rho_kg_m3 * G_M_S2 * (geo.top_height_m + geo.tube_length_m)


def scene_entries(scene: Scene, non_orthogonality_deg: float | None = None
                  ) -> list[tuple[str, str, str]]:
    """(name, OpenFOAM value, comment) for every template variable; the mesh's
    largest non-orthogonality (deg) where it is known (numerics.sn_grad 'auto')."""
    geo, mat, gran, num, run = (scene.geometry, scene.material, scene.granular,
                                scene.numerics, scene.run)
    return [
        ("g_z", f"{-G_M_S2:g}", "gravity along z, m/s^2"),
        ("d_p", f"{mat.d_p_m:g}", "particle diameter, m"),
        ("rho_p", f"{mat.rho_p_kg_m3:g}", "particle material density, kg/m^3"),
        ("e_eff", f"{mat.e_eff:.6f}",
         f"Chialvo-Sundaresan e_n - 1.5 mu exp(-3 mu), e_n = {mat.e_n:g}, "
         f"mu = tan({mat.friction_angle_deg:g} deg)"),
        ("frictionAngle", f"{mat.friction_angle_deg:g}", "internal friction angle, deg"),
        ("airMu", f"{mat.air_mu_Pa_s:g}", "air dynamic viscosity, Pa s"),
        ("airMolWeight", f"{mat.air_molar_mass_kg_kmol:g}", "air molar mass, kg/kmol"),
        ("airEquationOfState", "perfectGas" if mat.air_compressible else "rhoConst",
         "the air's equation of state"),
        ("airRho", f"{mat.air_rho_kg_m3:.6g}", "air density p M/(R T) (rhoConst), kg/m^3"),
        ("T0", f"{mat.T_K:g}", "temperature of both phases, K"),
        ("p0", f"{mat.p_Pa:g}", "ambient pressure at the top, Pa"),
        ("pOutlet", f"{outlet_pressure_Pa(scene):.10g}",
         f"static pressure at the outlet ({mat.outlet_air_pressure}), Pa"),
        ("alphaMax", f"{gran.phi_max:g}", "packing limit phi_max"),
        ("alphaMinFriction", f"{gran.phi_min:g}", "frictional onset phi_min"),
        ("e_n", f"{mat.e_n:g}", "normal restitution (ChialvoSundaresanKineticTheory stresses)"),
        ("muParticle", f"{mat.mu_friction:.6f}",
         f"friction coefficient of e_eff: tan({mat.friction_angle_deg:g} deg)"),
        ("kineticTheoryModel", gran.kinetic_theory, "phase RAS model"),
        ("radialModel", gran.radial_model, "radial distribution g0"),
        ("alphaJam", f"{gran.phi_jam:g}", "jamming fraction of the ChialvoSundaresan g0"),
        ("alphaDeltaJam", f"{gran.alpha_delta_jam:g}", "ChialvoSundaresan g0 linear within this"),
        ("frictionalModel", gran.frictional_model, "frictional stress model"),
        ("Fr0", f"{gran.Fr0_Pa:g}", "JohnsonJacksonFrPhi: Fr = Fr0 phi, Pa"),
        ("frictionalViscosity", gran.frictional_viscosity, "JohnsonJacksonFrPhi viscosity"),
        ("mus", f"{gran.mu_s:g}", "mu(I): static friction coefficient"),
        ("muISlope", f"{gran.mu_I_slope:g}", "mu(I): slope of mu in I"),
        *mu_I_low_entries(gran),
        ("fluidity", "on" if gran.nonlocal_fluidity else "off",
         "frictional viscosity from the nonlocal granular fluidity"),
        ("fluidityA", f"{gran.fluidity_A:g}", "nonlocal amplitude A of the fluidity"),
        ("fluidityRelax", f"{gran.fluidity_relax:g}", "under-relaxation of each fluidity solve"),
        ("wallViscosity", gran.wall_viscosity,
         "particle viscosity on wall faces: the face's closures or the wall cell's"),
        ("inertialPressure", gran.inertial_pressure,
         "mu(I): I from p_f (frictional) or p_f + p_k (total)"),
        ("Fr", f"{gran.Fr_Pa:g}", "JohnsonJacksonSchaeffer constant prefactor, Pa"),
        ("Fr_eta", f"{gran.Fr_eta:g}", "exponent of (phi - phi_min)"),
        ("Fr_p", f"{gran.Fr_p:g}", "exponent of (phi_max - phi)"),
        ("alphaDeltaMin", f"{gran.alpha_delta_min:g}", "floor of phi_max - phi"),
        ("maxNut", f"{gran.max_nut_m2_s:g}", "cap of the particle viscosity, m^2/s"),
        ("specularity", f"{gran.specularity:g}", "Johnson-Jackson specularity coefficient"),
        ("wallFrictionAngle", f"{gran.wall_friction_angle_deg:g}",
         "angle of wall friction delta_w of the Johnson-Jackson wall, deg"),
        ("frontWallFrictionAngle", f"{gran.front_wall_friction_deg:g}",
         "delta_w of a plane wedge's front and back walls (frontWall), deg"),
        ("eWall", f"{gran.e_wall:g}", "particle-wall restitution coefficient"),
        ("thetaEquilibrium", "off" if gran.theta_model == "transport" else "on",
         "on: algebraic Theta; off: the Theta transport equation"),
        ("frictionalStrainRate", gran.frictional_strain_rate,
         "strain rate of the frictional viscosity (shear or SrivastavaSundaresan)"),
        ("thetaSolver", "PBiCGStab" if gran.theta_model == "transport" else "PCG",
         "linear solver of Theta (transport: asymmetric, convection)"),
        ("thetaPreconditioner", "DILU" if gran.theta_model == "transport" else "DIC",
         "its preconditioner"),
        ("thetaConduction", "on" if gran.theta_conduction else "off",
         "spread the algebraic Theta over the conduction length"),
        ("meanFreePath", f"{gran.mean_free_path_max_d * mat.d_p_m:g}",
         f"largest mean free path of the kinetic transport, m "
         f"({gran.mean_free_path_max_d:g} d; 0 = unlimited)"),
        ("wallSlipFraction", f"{gran.wall_slip_fraction:g}",
         "partialSlip valueFraction (wall model partialSlip only)"),
        ("dragModels", drag_table(gran.drag), "gas-solid drag ('none' = empty)"),
        ("phi0", f"{gran.phi_0:g}", "initial solid fraction of the fill"),
        ("phiAir0", f"{1.0 - gran.phi_0:g}", "initial air fraction of the fill"),
        ("fillHeight", f"{geo.fill_m:.6g}", "initial bed surface above the orifice, m"),
        ("maxCo", f"{num.max_co:g}", "Courant limit"),
        ("maxAlphaCo", f"{num.max_alpha_co:g}", "phase-fraction Courant limit"),
        ("maxDeltaT", f"{num.max_dt_s:g}", "largest time step, s"),
        ("initialDeltaT", f"{num.initial_dt_s:g}", "first time step, s"),
        ("faceMomentum", "yes" if num.face_momentum else "no",
         "momentum at the faces (twoPhaseEulerFoam pUf)"),
        ("particlePressureForce", num.particle_pressure_force,
         "particle-pressure face force: linearised (v1912) or consistent (snGrad p_s)"),
        ("nOuter", f"{num.n_outer:d}", "PIMPLE outer correctors"),
        ("nCorr", f"{num.n_corr:d}", "PIMPLE pressure correctors"),
        ("nAlphaSubCycles", f"{num.n_alpha_subcycles:d}", "alpha sub-cycles"),
        ("divAlpha", CONVECTION_SCHEMES[num.convection][0],
         f"convection of the solid fraction ({num.convection})"),
        ("divU", CONVECTION_SCHEMES[num.convection][1],
         f"convection of the phase momenta ({num.convection})"),
        ("gradScheme", GRADIENT_SCHEMES[num.gradient], f"cell gradients ({num.gradient})"),
        ("snGradScheme", sn_grad_scheme(scene, non_orthogonality_deg),
         f"face-normal gradients (numerics.sn_grad {num.sn_grad}"
         + (f"; mesh non-orthogonality {non_orthogonality_deg:.3g} deg)"
            if non_orthogonality_deg is not None else ")")),
        ("thetaTolerance", f"{num.theta_tolerance:g}", "absolute tolerance of the Theta solve"),
        ("thetaRelTol", f"{num.theta_rel_tol:g}", "its relative tolerance"),
        ("endTime", f"{run.end_time_s:g}", "last simulated time, s (steady stop earlier)"),
        ("writeInterval", f"{run.write_interval_s:g}", "field write interval, s"),
        ("nProcs", f"{run.n_procs:d}", "cores (decomposeParDict)"),
        ("writeClosures", "on" if run.write_closures else "off",
         "write gs0, g0prime, pf, pfPrime (ChialvoSundaresanKineticTheory)"),
    ]


def mu_I_low_entries(gran: Granular) -> list[tuple[str, str, str]]:
    """mu(I) below its well-posedness bound: the form, and for Barker & Gray's
    branch sqrt(alpha/ln(A/I)) its I_N, alpha and A (closures.barker_gray_low_branch;
    the linear law's values are placeholders the solver does not read)."""
    I_N, alpha, A = (closures.barker_gray_low_branch(gran.mu_s, gran.mu_I_slope)
                     if gran.mu_I_low == "BarkerGray" else (0.0, 0.0, 0.0))
    return [("muILow", gran.mu_I_low, "mu(I) below I_N: linear or BarkerGray"),
            ("muIN", f"{I_N:.9g}", "mu(I): the linear law's well-posedness bound I_N"),
            ("muIAlpha", f"{alpha:.9g}", "Barker-Gray alpha (mu and slope matched at I_N)"),
            ("muIA", f"{A:.9g}", "Barker-Gray A")]


def drag_table(model: str) -> str:
    if model == "none":
        return "()"
    return (f"( (particles in air) {{ type {model}; residualRe 1e-3; "
            "swarmCorrection { type none; } } )")


def scene_dict_text(scene: Scene, non_orthogonality_deg: float | None = None) -> str:
    lines = [
        "/* Written by hopperfoam from the scene in ../scene.json: edit the scene,",
        "   not this file.  Included by every dictionary of the case. */",
    ]
    entries = scene_entries(scene, non_orthogonality_deg)
    width = max(len(n) for n, _, _ in entries)
    for name, value, comment in entries:
        lines.append(f"{name:<{width}}  {value};  // {comment}")
    lines.append(f"\n// particle wall conditions ({scene.granular.wall_model}): "
                 "particleWallU, particleWallTheta")
    lines.append(f'#include "$FOAM_CASE/constant/wallModels/{scene.granular.wall_model}"')
    lines.append(f"\n// the silo top for the particles ({scene.numerics.particle_top}): "
                 "particleTopU, particleTopAlpha")
    lines.append(f'#include "$FOAM_CASE/constant/particleTop/{scene.numerics.particle_top}"')
    lines.append(f"\n// the outlet for the particles ({scene.numerics.particle_outlet}): "
                 "particleOutletU")
    lines.append(f'#include "$FOAM_CASE/constant/particleOutlet/{scene.numerics.particle_outlet}"')
    return "\n".join(lines) + "\n"


FILE_NAME_INVALID = frozenset("\"';{}")
"""Characters OpenFOAM's fileName refuses (besides whitespace): quotes, the statement end
and the dictionary braces."""


def check_folder(out: Path, option: str = "--out", own: bool = True) -> Path:
    """``out`` as a case folder OpenFOAM can run in, or a SceneError naming the
    option: not empty, not (``own``: a case is a folder of its own) a filesystem
    root, the home or the current folder, no whitespace (OpenFOAM splits a case path
    at it: gmshToFoam fails deep in stripInvalid)."""
    text = str(out)
    if not text.strip():
        raise SceneError(f"{option} {text!r}: empty; give the case a folder of its own, "
                         "e.g. runs/NAME")
    path = Path(out).expanduser().resolve()
    places = (("the filesystem root", Path(path.anchor)), ("your home folder", Path.home()),
              ("the current folder", Path.cwd()))
    for what, place in places if own else ():
        if path == place.resolve():
            raise SceneError(f"{option} {text}: that is {what}, not a case folder of its own: "
                             "give a new folder, e.g. runs/NAME")
    if any(ch.isspace() for ch in str(path)):
        raise SceneError(f"{option} {text}: the path {path} has whitespace, which OpenFOAM "
                         "cannot take in a case path: choose a path without spaces")
    bad = sorted({ch for ch in str(path) if ch in FILE_NAME_INVALID})
    if bad:
        raise SceneError(f"{option} {text}: the path {path} has {' '.join(bad)}, which OpenFOAM "
                         "cannot take in a file name (an 'invalid fileName' deep in the mesh "
                         "tools): choose a path without quotes, ';', '{' or '}'")
    return Path(out)


def write(scene: Scene, out: Path) -> mesh.MeshReport:
    """Create the case ``out`` for ``scene``: template, sceneDict, mesh."""
    out = check_folder(out)
    if out.exists() and any(out.iterdir()):
        other = ""
        if (out / SCENE_JSON).exists():
            try:
                same = read_scene(out) == scene
                other = (" (written only in part: it has no mesh, its writing was cut short)"
                         if not has_mesh(out) else " (a hopperfoam case of this scene: "
                         "`hopperfoam run` runs it, `all --resume` keeps or continues its run)"
                         if same else " (a hopperfoam case of another scene)")
            except CorruptRecord as err:
                other = f" ({err})"
        raise FileExistsError(f"{out} exists and is not empty{other}: choose a new --out, or "
                              "--force to replace it")
    out.mkdir(parents=True, exist_ok=True)
    try:
        for part in (ORIG_DIR, CONSTANT_DIR, SYSTEM_DIR):
            shutil.copytree(CASE_TEMPLATE / part, out / part)
        for script in ("Allrun", "Allclean"):  # the case's own recipe, as a tutorial has
            shutil.copy(CASE_TEMPLATE / script, out / script)
        (out / CONSTANT_DIR / SCENE_DICT).write_text(scene_dict_text(scene))
        (out / SCENE_JSON).write_text(json.dumps(scene.to_dict(), indent=2) + "\n")
        (out / f"{out.name}.foam").touch()  # ParaView opens the case through this file
        report = mesh.build(scene, out)
        # again with the mesh's non-orthogonality known (numerics.sn_grad auto); the
        # first write is for the mesh tools, whose controlDict includes sceneDict
        (out / CONSTANT_DIR / SCENE_DICT).write_text(
            scene_dict_text(scene, report.max_non_orthogonality_deg))
        write_json(out / WRITTEN_SCENE_JSON, scene.to_dict())
        return report
    except BaseException as err:
        shutil.rmtree(out, ignore_errors=True)  # nothing half-written left behind
        if isinstance(err, foam.FoamError) and str(out) in str(err):  # a log named in it
            raise foam.FoamError(f"{err} (the case was not written: {out} and its logs are "
                                 "removed; the lines above are the log's)") from None
        raise


SOLVER_ONLY = frozenset({"numerics." + n for n in (
    "max_co", "max_alpha_co", "max_dt_s", "initial_dt_s", "face_momentum",
    "particle_pressure_force", "n_outer", "n_corr",
    "n_alpha_subcycles", "convection", "gradient", "sn_grad", "theta_tolerance",
    "theta_rel_tol")})
"""Numerics fields the mesh does not depend on; every other geometry and numerics
field, and the grain size (a level is cells per grain), re-meshes when edited."""


def mesh_non_orthogonality_deg(case: Path) -> float | None:
    """The case's largest non-orthogonality from its mesh.json (None: no mesh yet)."""
    if not (Path(case) / MESH_JSON).exists():
        return None
    return read_mesh(case).get("max_non_orthogonality_deg")


def scene_edits(case: Path) -> list[str]:
    """The fields of scene.json edited since the case's dictionaries and mesh were
    written (``GROUP.FIELD: old -> new``); none for a case from before that record."""
    case = Path(case)
    if not (case / WRITTEN_SCENE_JSON).exists():
        return []
    now = read_scene(case).to_dict()
    then = read_json(case / WRITTEN_SCENE_JSON, "write the case again (`hopperfoam case --force`)")
    return [f"{g}.{k}: {then.get(g, {}).get(k)!r} -> {v!r}" for g, group in now.items()
            for k, v in group.items() if then.get(g, {}).get(k) != v]


def needs_mesh(edits: list[str]) -> bool:
    names = [e.split(":")[0] for e in edits]
    return any(n.startswith("geometry.") or n == "material.d_p_m" or
               (n.startswith("numerics.") and n not in SOLVER_ONLY) for n in names)


def apply_edits(case: Path, out=None) -> list[str]:
    """Bring a case that has not run yet in line with its edited scene.json:
    sceneDict written again, the mesh too where the geometry, the grain size or a
    mesh setting changed.  The edits applied."""
    case, out = Path(case), out or sys.stdout
    edits = scene_edits(case)
    if not edits:
        return []
    scene = read_scene(case)  # a bad value is refused here, with its field named
    print(f"[hopperfoam] {case}: scene.json edited ({'; '.join(edits)}): applying it "
          f"({'mesh and ' if needs_mesh(edits) else ''}constant/{SCENE_DICT} written again)",
          file=out, flush=True)
    (case / CONSTANT_DIR / SCENE_DICT).write_text(scene_dict_text(scene))
    if needs_mesh(edits):
        shutil.rmtree(case / CONSTANT_DIR / "polyMesh", ignore_errors=True)
        mesh.build(scene, case)
    (case / CONSTANT_DIR / SCENE_DICT).write_text(
        scene_dict_text(scene, mesh_non_orthogonality_deg(case)))
    write_json(case / WRITTEN_SCENE_JSON, scene.to_dict())
    return edits


def refuse_edits(case: Path, what: str) -> None:
    """A SceneError naming the fields of scene.json edited after the run started."""
    edits = scene_edits(case)
    if edits:
        raise SceneError(f"{case}: scene.json was edited after its run started ({'; '.join(edits)}): "
                       f"{what} keeps the scene the run was made with: undo the edit, or "
                       "`hopperfoam clean` and `run` to start over with it")


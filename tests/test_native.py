# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""The project's corrected OpenFOAM build (tools/build-native, tools/native/).

Two regression tests for the __restrict__ aliasing defect, each run on the
project's build (must pass) and on the stock build (must show the defect:
these are marked ``stock`` and prove the tests can fail), and the
Johnson-Jackson wall conditions checked face by face against the formulas.
"""

import math
import subprocess
import time

import numpy as np
import pytest
from conftest import needs_openfoam

from hopperfoam import case, foam, folder, run
from hopperfoam.checks import rotated_copy, rotation_about_y
from hopperfoam.layout import REPO
from hopperfoam.series import read_field

pytestmark = [needs_openfoam, pytest.mark.solver]


def test_second_build_call_builds_nothing():
    prefix = foam.native_prefix()
    t0 = time.monotonic()
    out = subprocess.run([str(REPO / "tools" / "build-native")], capture_output=True,
                         text=True, check=True).stdout.strip()
    assert time.monotonic() - t0 < 5.0
    assert out == str(prefix)
    for rel in ("bin/twoPhaseEulerFoam", "lib/libphaseCompressibleTurbulenceModels.so",
                "lib/libcompressibleTwoPhaseSystem.so",
                "lib/libcompressibleEulerianInterfacialModels.so",
                "lib-project/libhopperfoamGranularWalls.so"):
        assert (prefix / rel).is_file(), rel


def test_env_makes_the_corrected_solver_the_one_on_path():
    exports = subprocess.run([str(REPO / ".venv/bin/hopperfoam"), "env"], capture_output=True,
                             text=True, check=True).stdout
    script = exports + "command -v twoPhaseEulerFoam; ldd \"$(command -v twoPhaseEulerFoam)\""
    out = subprocess.run(["bash", "-c", script], capture_output=True, text=True, check=True).stdout
    prefix = str(foam.native_prefix())
    lines = out.splitlines()
    assert lines[0] == f"{prefix}/bin/twoPhaseEulerFoam"
    for lib in ("libphaseCompressibleTurbulenceModels.so", "libcompressibleTwoPhaseSystem.so"):
        resolved = [ln for ln in lines if lib in ln]
        assert resolved and f"{prefix}/lib/{lib}" in resolved[0], resolved


# --- field operators in place (tmp storage reuse) ----------------------------

def _field_operators(mesh_case, variant):
    exe = foam.native_prefix() / "bin" / f"hopperfoamFieldOperatorsTest{variant}"
    return subprocess.run([str(exe)], cwd=mesh_case, env=foam.foam_env(mesh_case),
                          capture_output=True, text=True)


@pytest.fixture(scope="module")
def mesh_case(tmp_path_factory, smoke_scene):
    from hopperfoam import mesh

    path = tmp_path_factory.mktemp("ops") / "mesh"
    mesh.build(smoke_scene, path)
    return path


def test_field_operators_correct_in_project_build(mesh_case):
    proc = _field_operators(mesh_case, "")
    assert proc.returncode == 0, proc.stdout[-2000:]
    assert "ALL CORRECT" in proc.stdout
    assert proc.stdout.count("max error 0 in 0 of") == 6


@pytest.mark.stock
def test_field_operators_wrong_with_stock_flags(mesh_case):
    """The same test compiled with Debian's flags (restrict kept) must fail."""
    proc = _field_operators(mesh_case, "-stock")
    assert proc.returncode == 1
    assert "WRONG RESULTS" in proc.stdout + proc.stderr
    assert "tensor & tmp<vector>: max error 0 in" not in proc.stdout


# --- rotated flat silo: identical physics, one step --------------------------

ROT = rotation_about_y(30.0)


def _one_step_pair(tmp_path, smoke_scene, **numerics):
    """The flat silo and the same silo rotated by 30 deg (mesh and gravity),
    both with the fill set, ready for one 1e-7 s step."""
    scene = smoke_scene.with_overrides(
        numerics={"initial_dt_s": 1e-7, "max_dt_s": 1e-7, **numerics},
        run={"end_time_s": 1e-7, "write_interval_s": 1e-7, "stop_when_steady": False,
             "crash_retries": 0})
    flat, rotated = tmp_path / "flat", tmp_path / "rotated"
    case.write(scene, flat)
    run.prepare(flat)
    rotated_copy(flat, rotated, 30.0)
    return flat, rotated


def _rotated_back_difference(flat, rotated):
    for path in (flat, rotated):
        run.solve(path, poll_s=0.5, report_s=1e9)
    U_flat = read_field(flat, "1e-07", "U.particles")
    U_rot = read_field(rotated, "1e-07", "U.particles") @ ROT  # rotated back: (ROT^T U)^T
    diff = np.linalg.norm(U_rot - U_flat, axis=1)
    return diff, float(np.abs(U_flat).max())


def test_rotated_flat_silo_matches_unrotated(tmp_path, smoke_scene):
    flat, rotated = _one_step_pair(tmp_path, smoke_scene)
    diff, scale = _rotated_back_difference(flat, rotated)
    assert scale > 1e-7  # the step did move the particles
    assert diff.max() < 1e-6 * scale + 1e-9, (diff.max(), scale)


@pytest.mark.stock
def test_flat_silo_is_wrong_with_stock_solver_on_the_quad_mesh(tmp_path, smoke_scene,
                                                               monkeypatch):
    """The quad mesh (the default before issue 26) is unstructured even in the flat silo, its cells not
    aligned with the axes: Debian's binary is wrong there too (one 1e-7 s step,
    against the project's build; measured: 75.8 against 0.02 m/s with cell-centred
    momentum, 2.4e3 m/s with face momentum)."""
    quads = smoke_scene.with_overrides(numerics={"mesher": "quads"})
    flat, _ = _one_step_pair(tmp_path / "project", quads)
    run.solve(flat, poll_s=0.5, report_s=1e9)
    U_project = float(np.abs(read_field(flat, "1e-07", "U.particles")).max())
    monkeypatch.setenv("HOPPERFOAM_BUILD", "stock")
    stock, _ = _one_step_pair(tmp_path / "stock", quads)
    try:
        run.solve(stock, poll_s=0.5, report_s=1e9)
    except run.RunError:
        return  # stopped by the monitor or the solver: no result
    U_stock = float(np.abs(read_field(stock, "1e-07", "U.particles")).max())
    assert U_stock > 1e3 * U_project


@pytest.mark.stock
def test_rotated_flat_silo_is_wrong_with_stock_solver(tmp_path, smoke_scene, monkeypatch):
    """Debian's binary on the blocks mesh with cell-centred momentum (where the
    axis-aligned flat silo still runs right): odd cells of the rotated silo get
    velocities orders of magnitude off.  Debian's solver with Debian's own kinetic-theory
    models and three outer correctors: with two, the wrong odd cells already spoil an
    even neighbour within the step (29 m/s off, against 1e3 m/s in the odd ones), and
    the odd/even contrast this test measures is gone."""
    from hopperfoam.box import BUILTIN

    monkeypatch.setenv("HOPPERFOAM_BUILD", "stock")
    flat, rotated = _one_step_pair(tmp_path, smoke_scene.with_overrides(granular=BUILTIN),
                                   face_momentum=False, mesher="structured", n_outer=3)
    run.solve(flat, poll_s=0.5, report_s=1e9)  # axis-aligned: runs
    try:
        run.solve(rotated, poll_s=0.5, report_s=1e9)
    except run.RunError:
        # the wrong velocities wreck the first step (seen: a negative particle
        # temperature in the energy solve; the monitor: |U| of 567 m/s) -
        # compare what was written, if the step got that far
        if not (rotated / "1e-07" / "U.particles").exists():
            return
    U_flat = read_field(flat, "1e-07", "U.particles")
    diff = np.linalg.norm(read_field(rotated, "1e-07", "U.particles") @ ROT - U_flat, axis=1)
    odd, even = diff[1::2], diff[0::2]
    assert odd.max() > 1e3 * max(float(np.abs(U_flat).max()), 1e-9)
    assert odd.max() > 1e3 * even.max()


# --- Johnson-Jackson wall conditions against the formulas --------------------

def test_wall_conditions_match_johnson_jackson(smoke_run):
    path, _, _ = smoke_run
    exe = foam.native_prefix() / "bin" / "hopperfoamWallCoeffsTest"
    proc = subprocess.run([str(exe)], cwd=path, env=foam.foam_env(path), capture_output=True,
                          text=True)
    assert proc.returncode == 0, proc.stdout[-2000:]
    rows = [ln.split()[1:] for ln in proc.stdout.splitlines() if ln.startswith("WALL ")]
    assert "PATCHES 2" in proc.stdout and len(rows) > 20
    scene = folder.read_scene(path)
    gran = scene.granular
    assert gran.wall_model == "JohnsonJackson" and gran.wall_friction_angle_deg > 0
    data = np.array([[float(v) for v in r[1:]] for r in rows])
    alpha, g0, theta_w, theta_c, nut, _nu_fric, delta, f, pf_c, rho = data[:, :10].T
    U_old, U_c, n, U_new = (data[:, 10 + 3 * k: 13 + 3 * k] for k in range(4))

    assert theta_c.max() > 0 and pf_c.max() > 0

    # slip: the momentum equation's wall stress A (u_c - u_s), A = nu deltaCoeffs
    # (per unit density), equals Johnson & Jackson's k u_s + p_f tan(delta_w)
    # where the wall slides; u_s = 0 where A u_c is below the Coulomb limit
    tangential = U_c - np.sum(U_c * n, axis=1)[:, None] * n
    ut = np.linalg.norm(tangential, axis=1)
    A = nut * delta
    k = (math.pi * math.sqrt(3) / 6 * gran.specularity * alpha * g0 * np.sqrt(theta_c)
         / gran.phi_max)
    T = pf_c * math.tan(math.radians(gran.wall_friction_angle_deg)) / rho
    us = np.maximum(A * ut - T, 0) / (A + k)
    moving = ut > 1e-12
    assert moving.sum() > 20
    assert np.allclose(f[moving], 1 - us[moving] / ut[moving], rtol=1e-6, atol=1e-9)
    # the stress balance itself, where the wall slides
    sliding = moving & (us > 1e-3 * ut)
    assert sliding.any()
    assert np.allclose(A[sliding] * (ut - us)[sliding], k[sliding] * us[sliding] + T[sliding],
                       rtol=1e-6)
    assert 0 <= f.min() and f.max() <= 1
    # the collisional part takes the wall cell's Theta (seed 002, algebraic Theta),
    # not the patch value (which the kinetic theory evaluates on the wall faces)
    k_w = k * np.sqrt(theta_w / np.maximum(theta_c, 1e-300))
    us_w = np.maximum(A * ut - T, 0) / (A + k_w)
    differ = moving & (np.abs(us_w - us) > 1e-3 * ut)
    if differ.any():
        assert not np.allclose(f[differ], 1 - us_w[differ] / ut[differ], rtol=1e-6, atol=1e-9)
    else:  # the conduction solve evaluates the zero-gradient walls: patch = cell
        assert scene.granular.theta_conduction and np.allclose(theta_w, theta_c, rtol=1e-9)

    # the wall velocity is (1 - f) times the tangential cell velocity: the
    # reference value is zero, not uninitialised memory
    assert np.allclose(U_new, (1 - f)[:, None] * tangential, rtol=1e-6, atol=1e-12)


def _outlet_face_cells(path):
    """Owner cells of the outlet patch's faces (polyMesh/boundary and owner)."""
    from PyFoam.RunDictionary.ParsedParameterFile import ParsedBoundaryDict

    bnd = ParsedBoundaryDict(str(path / "constant" / "polyMesh" / "boundary"))
    start, n = int(bnd["outlet"]["startFace"]), int(bnd["outlet"]["nFaces"])
    text = (path / "constant" / "polyMesh" / "owner").read_text()
    body = text[text.index("(", text.index("FoamFile") + 200) + 1:]
    owner = np.array(body[:body.index(")")].split(), dtype=int)
    return owner[start:start + n]


def test_dense_material_leaves_through_the_outlet_without_a_blow_up(tmp_path, smoke_scene):
    """The flat silo at R = 15 mm (smoke): the first material to reach the outlet
    is dense (phi > phi_min), which with the viscosity evaluated on the outlet face
    (mu(I) at the face's strain rate -> maxNut) blew up the outlet's axis cell at
    t = 0.10 s.  On open boundaries nut is the cell's: the run passes t = 0.2 s and
    the outlet's nut equals its cells'."""
    scene = smoke_scene.with_overrides(
        geometry={"R_m": 0.015},
        run={"end_time_s": 0.2, "write_interval_s": 0.2, "stop_when_steady": False,
             "crash_retries": 0})
    path = tmp_path / "R15"
    case.write(scene, path)
    record = run.run(path)
    assert record.status not in ("crashed", "diverged"), record
    nut = read_field(path, "0.2", "nut.particles", ("outlet",))
    cells = _outlet_face_cells(path)
    assert np.allclose(nut[-len(cells):], nut[cells], rtol=1e-9, atol=0)


def test_build_native_names_a_path_without_usr_bin():
    # issue 28 item 6: a PATH without /usr/bin was reported as "openfoam not installed"
    out = subprocess.run(["/bin/bash", str(REPO / "tools" / "build-native")],
                         capture_output=True, text=True, env={"PATH": "/nonexistent"})
    assert out.returncode == 1
    assert "dirname is not on PATH (/nonexistent): put /usr/bin and /bin on PATH" in out.stderr


def test_build_native_refuses_a_cache_it_cannot_write(tmp_path):
    # issue 28 item 6: an unusable HOPPERFOAM_CACHE is said in one line, not found out
    # ten minutes into a build (a regular file where the folder should be: root too
    # cannot make a folder there)
    cache = tmp_path / "not-a-folder"
    cache.write_text("")
    out = subprocess.run([str(REPO / "tools" / "build-native")], capture_output=True, text=True,
                         env={"PATH": "/usr/bin:/bin", "HOPPERFOAM_CACHE": str(cache)})
    assert out.returncode == 1
    assert f"the corrected build for this tree is not in {cache}, and {cache} is not " \
        "writable" in out.stderr

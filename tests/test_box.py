# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""The project's kinetic-theory library inside the solver (tools/native/kineticTheory):
a sheared box (tools/hopperfoam/box.py) against the formulas."""


import numpy as np
import pytest
from conftest import needs_openfoam

from hopperfoam import box, closures
from hopperfoam.scene import Scene

pytestmark = [needs_openfoam, pytest.mark.solver]


@pytest.fixture(scope="module")
def project_box(tmp_path_factory):
    scene = Scene().with_overrides(granular=box.MODEL_SETS["project"])
    b = box.write(scene, tmp_path_factory.mktemp("box") / "project")
    return scene, b, box.run(b)


def test_project_models_match_their_formulas(project_box):
    scene, b, got = project_box
    assert set(got) == set(box.FIELDS)
    checks = box.compare(b, got, scene)
    assert {c.field for c in checks} >= set(box.FIELDS)
    assert all(c.ok for c in checks), box.table(checks)


def test_restitution_is_effective_in_the_dissipation_only(project_box):
    """The check can fail: e_eff everywhere (v1912's way) predicts another Theta."""
    scene, b, got = project_box
    mat = scene.material
    i = b.centre
    g0 = got["gs0"][i]
    fl = closures.mean_free_path_factor(b.phi[i], g0, mat.d_p_m,
                                        scene.granular.mean_free_path_max_d * mat.d_p_m)
    whole = closures.theta_algebraic_shear(b.phi[i], g0, b.gamma_dot_1_s, mat.d_p_m,
                                           mat.e_eff, mat.e_eff, fl)
    split = closures.theta_algebraic_shear(b.phi[i], g0, b.gamma_dot_1_s, mat.d_p_m,
                                           mat.e_n, mat.e_eff, fl)
    assert np.allclose(got["Theta"][i], split, rtol=1e-5)
    assert np.all(np.abs(got["Theta"][i] / whole - 1) > 0.05)


def test_fr_is_proportional_to_phi(project_box):
    scene, b, got = project_box
    g = scene.granular
    i = b.centre[b.phi[b.centre] > g.phi_min + 0.01]
    const = closures.pf_johnson_jackson(b.phi[i], g.Fr0_Pa, g.phi_min, g.phi_max, g.Fr_eta,
                                        g.Fr_p, g.alpha_delta_min)
    inner = b.phi[i] < g.phi_max - g.alpha_delta_min
    assert np.allclose(got["pf"][i][inner] / const[inner], b.phi[i][inner], rtol=1e-6)


@pytest.mark.parametrize("name", ["project, Schaeffer", "project, I from p_f + p_k",
                                  "project, Barker-Gray mu(I)", "v1912 built-in"])
def test_other_model_sets_match_their_formulas(tmp_path, name):
    scene = Scene().with_overrides(granular=box.MODEL_SETS[name])
    b = box.write(scene, tmp_path / "b", gamma_dot_1_s=25.0)
    checks = box.compare(b, box.run(b), scene)
    assert checks and all(c.ok for c in checks), box.table(checks)


def test_bad_box_inputs_are_refused(tmp_path):
    with pytest.raises(ValueError, match="shear rate"):
        box.write(Scene(), tmp_path / "x", gamma_dot_1_s=0.0)
    with pytest.raises(ValueError, match="solid fractions"):
        box.write(Scene(), tmp_path / "y", phis=np.array([0.0, 0.5]))
    assert not (tmp_path / "x").exists() and not (tmp_path / "y").exists()


def test_conduction_spreads_theta_within_the_algebraic_bounds(tmp_path, project_box):
    """The conduction filter (granular.theta_conduction, the default) is a
    Helmholtz filter of the algebraic Theta: it moves Theta where the
    neighbours differ and, by its maximum principle, stays inside the range of
    the algebraic values."""
    _, b0, algebraic = project_box
    scene = Scene().with_overrides(granular={"theta_conduction": True})
    b = box.write(scene, tmp_path / "b")
    got = box.run(b)
    th, th0 = got["Theta"], algebraic["Theta"]
    assert th.min() >= th0.min() * (1 - 1e-6) and th.max() <= th0.max() * (1 + 1e-6)
    assert np.max(np.abs(th / th0 - 1)) > 0.01   # it does something
    assert np.allclose(got["gs0"], algebraic["gs0"], rtol=1e-10)  # g0 is local still


def test_barker_gray_box_has_cells_on_both_branches(tmp_path):
    """The box's densest cells shear below I_N, the others above: both branches of
    the regularised mu(I) are checked, and the low one differs from the line."""
    scene = Scene().with_overrides(granular=box.MODEL_SETS["project, Barker-Gray mu(I)"])
    b = box.write(scene, tmp_path / "bg", gamma_dot_1_s=25.0)
    got = box.run(b)
    g, mat = scene.granular, scene.material
    i = b.centre[got["pf"][b.centre] > 0]
    I = closures.inertial_number(got["pf"][i], mat.rho_p_kg_m3, b.gamma_dot_1_s, mat.d_p_m)
    I_N = closures.barker_gray_low_branch(g.mu_s, g.mu_I_slope)[0]
    assert (I < 0.5 * I_N).any() and (I > I_N).any()
    low = I < 0.5 * I_N
    line = closures.nu_mu_I(got["pf"][i], mat.rho_p_kg_m3, b.gamma_dot_1_s, mat.d_p_m, g.mu_s,
                            g.mu_I_slope)
    assert np.all(got["nuFric"][i][low] < 0.995 * line[low])  # mu falls slowly below I_N


def _shear_rate_of_column(U_x: np.ndarray, dy: float) -> np.ndarray:
    """|dU_x/dy| per cell as Gauss's gradient takes it on the periodic column
    (linear face values; the wrap face joins the last cell to the first)."""
    face = 0.5 * (U_x + np.roll(U_x, -1))  # face i+1/2
    return np.abs(face - np.roll(face, 1)) / dy


def test_fluidity_box_solves_the_nonlocal_equation(tmp_path):
    """Issue 27 (a): 60 steps of the box iterate the fluidity to its fixed point
    with the shear frozen; the same iteration of the equation written in Python
    (closures.fluidity_periodic_column) gives the same g and nu_f, and the
    nonlocal g differs from the local one (A -> 0) where p_f varies."""
    from hopperfoam.folder import time_dirs
    from hopperfoam.series import read_field

    scene = Scene().with_overrides(granular={"theta_conduction": False,
                                             "nonlocal_fluidity": True})
    # dilute at both ends: the dense cells are not coupled across the periodic
    # wrap, where the shear jumps (and accelerates the wrap's cells over 60 steps)
    phis = np.append(box.default_phis(), 0.02)
    b = box.write(scene, tmp_path / "ngf", phis=phis, gamma_dot_1_s=25.0, steps=60,
                  dt_s=1e-13)
    got = box.run(b)
    g, mat = scene.granular, scene.material
    rho, d = mat.rho_p_kg_m3, mat.d_p_m
    t = time_dirs(b.case)[-1].name
    gd = _shear_rate_of_column(read_field(b.case, t, "U.particles")[:, 0], box.CELL_M)
    pfk = got["pf"] / rho
    args = (pfk, pfk, gd, d, box.CELL_M, g.mu_s, g.mu_I_slope)
    lim = (g.max_nut_m2_s, g.fluidity_relax)
    g_ref, nu_ref = closures.fluidity_periodic_column(*args, g.fluidity_A, *lim, iterations=60)
    g_90, _ = closures.fluidity_periodic_column(*args, g.fluidity_A, *lim, iterations=90)
    dense = pfk > 0
    assert dense.sum() > 10
    assert np.allclose(g_ref[dense], g_90[dense], rtol=1e-5)  # the fixed point
    assert np.allclose(got["fluidity"][dense], g_ref[dense], rtol=1e-5)
    nut_k = got["nut"] - got["nuFric"]
    want = np.minimum(nu_ref, g.max_nut_m2_s - nut_k)
    assert np.allclose(got["nuFric"][dense], want[dense], rtol=1e-5)
    g_local, _ = closures.fluidity_periodic_column(*args, 1e-6, *lim, iterations=60)
    assert np.max(np.abs(g_ref[dense] / g_local[dense] - 1)) > 0.05

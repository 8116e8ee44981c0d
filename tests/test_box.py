"""The project's kinetic-theory library inside the solver (tools/native/kineticTheory):
a sheared box (tools/hopperfoam/box.py) against the formulas."""

import dataclasses

import numpy as np
import pytest

from conftest import needs_openfoam
from hopperfoam import box, closures
from hopperfoam.scene import Scene

pytestmark = [needs_openfoam, pytest.mark.solver]


@pytest.fixture(scope="module")
def project_box(tmp_path_factory):
    scene = Scene()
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
    whole = closures.theta_algebraic_shear(b.phi[i], g0, b.gamma_dot_1_s, mat.d_p_m,
                                           mat.e_eff, mat.e_eff)
    split = closures.theta_algebraic_shear(b.phi[i], g0, b.gamma_dot_1_s, mat.d_p_m,
                                           mat.e_n, mat.e_eff)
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


@pytest.mark.parametrize("name", ["project, mu(I)", "v1912 built-in"])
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

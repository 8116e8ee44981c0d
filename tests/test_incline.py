# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""The inclined-plane reference of the model's steady equations (hopperfoam.incline)."""

import math
import shutil

import numpy as np
import pytest

from hopperfoam import incline
from hopperfoam.layout import CASE_TEMPLATE
from hopperfoam.scene import Scene


@pytest.fixture(scope="module")
def scene():
    return incline.verification_scene(Scene().with_overrides(material={"e_n": 0.7}))


def test_reference_carries_the_layer(scene):
    """At every depth the closures' p_s and shear stress equal the weight above."""
    inc = incline.Incline()
    ref = incline.reference(scene, inc, n=200)
    th = math.radians(inc.theta_deg)
    mat = scene.material
    ds = inc.depth_m / 200
    phi_down = ref.phi[::-1]
    weight_n = np.cumsum(phi_down * (mat.rho_p_kg_m3 - mat.air_rho_kg_m3)) * ds * 9.81 \
        * math.cos(th) - 0.5 * ds * phi_down * (mat.rho_p_kg_m3 - mat.air_rho_kg_m3) * 9.81 \
        * math.cos(th)
    ps, _ = incline._local(scene, phi_down, ref.gamma_dot_1_s[::-1])
    assert np.allclose(ps[5:], weight_n[5:], rtol=2e-3)
    assert np.all(np.diff(ref.u_m_s) > 0) and ref.u_m_s[0] < 0.01 * ref.u_m_s[-1]
    assert scene.granular.phi_min < ref.phi[-1] < ref.phi[0] < scene.granular.phi_max


def test_reference_converges_in_its_steps(scene):
    a = incline.reference(scene, incline.Incline(), n=100)
    b = incline.reference(scene, incline.Incline(), n=200)
    assert abs(a.u_m_s[-1] / b.u_m_s[-1] - 1) < 2e-3


def test_too_steep_a_plane_is_refused(scene):
    with pytest.raises(ValueError, match="no dense state"):
        incline.reference(scene, incline.Incline(theta_deg=25.0), n=20)


def test_periodic_pressure_jump_is_written(tmp_path, scene):
    (tmp_path / "0").mkdir()
    shutil.copy(CASE_TEMPLATE / "0.orig" / "p_rgh", tmp_path / "0" / "p_rgh")
    incline._periodic_pressure(tmp_path, scene, np.array([0.5, 0.55]), 0.1)
    text = (tmp_path / "0" / "p_rgh").read_text()
    assert text.count("fixedJump") == 2 and "List<scalar> 2" in text

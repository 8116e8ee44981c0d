# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""The initial fill in balance (no OpenFOAM needed for the profile)."""

import numpy as np
import pytest

from hopperfoam import fill
from hopperfoam.scene import Scene, SceneError
from hopperfoam.shape import shape_of


@pytest.mark.parametrize("alpha", [90, 30, 10])
def test_balanced_fill_is_hydrostatic(alpha):
    """p_f(phi(z)) carries the bed above: d p_f/dz = -(rho_p - rho_air) phi g, and
    p_f = 0 (phi = phi_min) at the free surface."""
    scene = Scene().with_overrides(geometry={"alpha_deg": alpha})
    z_f = scene.geometry.fill_m
    z = np.linspace(0.0, z_f, 400)
    phi = fill.balanced_phi(scene, z)
    assert phi[-1] == pytest.approx(scene.granular.phi_min, abs=1e-6)
    p = fill.frictional_pressure_Pa(scene, phi)
    weight = (scene.material.rho_p_kg_m3 - fill.air_density_kg_m3(scene)) * fill.G_M_S2
    # p_f at each height equals the weight of the column above it
    above = np.array([np.trapezoid(phi[i:], z[i:]) for i in range(len(z))]) * weight
    assert np.allclose(p[:-20], above[:-20], rtol=2e-3)
    assert np.all(np.diff(phi) <= 0)  # denser with depth
    assert phi[0] < scene.granular.phi_max - scene.granular.alpha_delta_min


def test_fill_is_zero_outside_the_bed():
    scene = Scene()
    phi = fill.fill_phi(scene, [-0.01, scene.geometry.fill_m + 0.01])
    assert np.all(phi == 0.0)


def test_homogeneous_fill_mass_is_phi0_times_the_volume():
    scene = Scene().with_overrides(geometry={"alpha_deg": 60}, run={"fill": "homogeneous"})
    shape = shape_of(scene.geometry)
    expected = scene.granular.phi_0 * scene.material.rho_p_kg_m3 * shape.fill_volume_m3()
    assert fill.fill_mass_kg(scene, shape) == pytest.approx(expected, rel=1e-6)


def test_balanced_fill_is_lighter_than_the_homogeneous_one():
    scene = Scene()
    shape = shape_of(scene.geometry)
    balanced = fill.fill_mass_kg(scene, shape)
    homogeneous = fill.fill_mass_kg(scene.with_overrides(run={"fill": "homogeneous"}), shape)
    assert 0.95 < balanced / homogeneous < 0.99  # phi 0.52-0.59 against 0.60


def test_unknown_fill_is_refused():
    with pytest.raises(SceneError, match="fill"):
        Scene().with_overrides(run={"fill": "settled"})


def test_internal_field_is_replaced(tmp_path):
    path = tmp_path / "alpha.particles"
    path.write_text("dimensions [0 0 0 0 0 0 0];\ninternalField   uniform 0;   // x\n"
                    "boundaryField\n{\n}\n")
    fill.set_internal_field(path, np.array([0.1, 0.2]))
    text = path.read_text()
    assert "nonuniform List<scalar> 2\n(\n0.1\n0.2\n);" in text and "boundaryField" in text


def _column(scene, h_m: float):
    """A vertical column of cells of height h from the outlet up, each with the one
    above as its upper neighbour."""
    z = np.arange(-scene.geometry.tube_length_m + 0.5 * h_m, scene.geometry.fill_m + 3 * h_m, h_m)
    centres = np.column_stack([np.zeros_like(z), np.zeros_like(z), z])
    upper = np.append(np.arange(1, len(z)), -1)
    return centres, upper


@pytest.mark.parametrize("force", ["linearised", "consistent"])
def test_discrete_fill_balances_the_scenes_face_force(force):
    """Every face between two full cells carries the weight between their centres in
    the force the solver forms: the linearised interp(p_f') dphi, or the drop of p_f."""
    scene = Scene().with_overrides(geometry={"alpha_deg": 90},
                                   numerics={"particle_pressure_force": force})
    h = 2e-3
    centres, upper = _column(scene, h)
    phi = fill.discrete_balanced_phi(scene, centres, upper)
    weight = (scene.material.rho_p_kg_m3 - fill.air_density_kg_m3(scene)) * fill.G_M_S2
    lo, up = np.arange(len(phi) - 1), np.arange(1, len(phi))
    bed = (phi[up] > scene.granular.phi_min) & (centres[lo, 2] > 0)  # the tube: empty
    pf = fill.frictional_pressure_Pa
    if force == "consistent":
        force_Pa = pf(scene, phi[lo]) - pf(scene, phi[up])
    else:
        pp = fill.pressure_prime_Pa
        force_Pa = 0.5 * (pp(scene, phi[lo]) + pp(scene, phi[up])) * (phi[lo] - phi[up])
    carried = 0.5 * (phi[lo] + phi[up]) * weight * h
    assert np.allclose(force_Pa[bed], carried[bed], rtol=1e-9, atol=1e-9)


def test_the_two_balances_differ_where_p_f_is_curved():
    base = Scene().with_overrides(geometry={"alpha_deg": 90})
    centres, upper = _column(base, 4e-3)
    lin = fill.discrete_balanced_phi(base, centres, upper)
    con = fill.discrete_balanced_phi(
        base.with_overrides(numerics={"particle_pressure_force": "consistent"}), centres, upper)
    assert np.abs(lin - con).max() > 1e-3  # the surface rows: p_f from zero in one cell


def test_shut_outlet_fills_the_tube():
    scene = Scene().with_overrides(geometry={"alpha_deg": 90},
                                   numerics={"particle_outlet": "shut"})
    centres, upper = _column(scene, 2e-3)
    phi = fill.discrete_balanced_phi(scene, centres, upper)
    tube = centres[:, 2] < 0
    assert tube.any() and np.all(phi[tube] > scene.granular.phi_min)
    shape = shape_of(scene.geometry)
    open_ = fill.fill_mass_kg(Scene().with_overrides(geometry={"alpha_deg": 90}), shape)
    assert fill.fill_mass_kg(scene, shape) > open_


def test_a_surface_on_a_face_cuts_no_cell_despite_round_off():
    # issue 40: the bed at rest with its surface moved onto a row face (0.42895467676 m,
    # the coarse 30 deg mesh) found a cut cell of share 1 - 1.5e-7 (the centres written
    # to 8 digits) and erupted
    h = 0.021182404
    z = 0.40777227 + h * np.arange(6) - 0.5 * h  # centres of uniform rows
    upper = np.array([1, 2, 3, 4, 5, -1])
    face = float(z[2] + 0.5 * h)
    for z_f in (face, np.nextafter(face, 0.0), face - 3e-9, face + 3e-9):
        share = fill.surface_share(z, upper, z_f)
        assert list(share) == [1.0, 1.0, 1.0, 0.0, 0.0, 0.0]
    assert fill.surface_share(z, upper, face + 0.25 * h)[3] == pytest.approx(0.25)

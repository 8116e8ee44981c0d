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


def test_vector_field_is_read(tmp_path):
    path = tmp_path / "C"
    path.write_text("internalField   nonuniform List<vector> 2\n(\n(1 2 3)\n(4 5 6e-3)\n)\n;\n")
    assert np.allclose(fill.read_vector_field(path), [[1, 2, 3], [4, 5, 6e-3]])


def test_discrete_fill_of_a_column_is_in_the_solvers_balance():
    """A column of cells 10 mm apart: the cell the surface cuts holds phi_min times
    its share, each full cell below balances the face force with the cell above,
    and the column weighs what the continuum profile weighs (to a fraction of the
    half-cell the discretisation blurs)."""
    scene = Scene()
    dz = 0.01
    z = np.arange(0.005, 0.4, dz)  # centres; the fill height 0.3 m cuts no cell in half
    z_f = scene.geometry.fill_m
    upper = np.append(np.arange(1, len(z)), -1)
    phi = fill.discrete_balanced_phi(scene, np.c_[0 * z, 0 * z, z], upper)
    assert np.all(phi[z > z_f + dz] == 0.0)
    weight = (scene.material.rho_p_kg_m3 - fill.air_density_kg_m3(scene)) * fill.G_M_S2
    full = np.flatnonzero((z < z_f - dz) & (phi > 0))
    pp = fill.pressure_prime_Pa(scene, phi)
    for c in full[:-1]:
        u = c + 1
        lhs = (pp[c] + pp[u]) * (phi[c] - phi[u])
        assert lhs == pytest.approx((phi[c] + phi[u]) * weight * dz, rel=1e-6)
    cont = fill.balanced_phi(scene, np.linspace(0, z_f, 3001))
    assert np.sum(phi) * dz == pytest.approx(np.trapezoid(cont, np.linspace(0, z_f, 3001)),
                                             rel=0.01)


def test_surface_share_cuts_the_top_cell():
    z = np.array([0.005, 0.015, 0.025])
    upper = np.array([1, 2, -1])
    share = fill.surface_share(z, upper, 0.0125)
    assert share == pytest.approx([1.0, 0.25, 0.0])

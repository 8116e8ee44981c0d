import math

import pytest

from hopperfoam.geometry import (fill_volume_m3, full_volume_m3, graded_edge, profile,
                                 wedge_fraction)
from hopperfoam.scene import Geometry


@pytest.mark.parametrize("length,h0,growth,hmax", [
    (0.2, 1.25e-3, 1.08, 0.0108), (0.0765, 2.5e-3, 1.08, 0.0108), (0.43, 6e-4, 1.05, 0.01),
])
def test_graded_edge_respects_first_size_growth_and_cap(length, h0, growth, hmax):
    g = graded_edge(length, h0, growth, hmax)
    sizes = g.sizes(length)
    assert math.isclose(sum(sizes), length, rel_tol=1e-9)
    assert sizes[0] == pytest.approx(h0, rel=1e-6)
    assert g.ratio <= growth + 1e-9
    assert max(sizes) <= hmax * (1 + 1e-6)


def test_graded_edge_uniform_when_short():
    g = graded_edge(0.01, 0.0025, 1.1, 0.01)
    assert g.ratio == pytest.approx(1.0)
    assert g.cells == 4


def test_volumes_flat_and_cone():
    flat = Geometry(alpha_deg=90, cylinder_height_m=0.18, fill_head_m=0.15)
    assert full_volume_m3(flat) == pytest.approx(
        math.pi * 0.01**2 * 0.02 + math.pi * 0.0865**2 * 0.18)
    cone = Geometry(alpha_deg=45, cylinder_height_m=0.18, fill_head_m=0.15)
    Hc = 0.0765
    frustum = math.pi * Hc * (0.01**2 + 0.01 * 0.0865 + 0.0865**2) / 3
    assert full_volume_m3(cone) == pytest.approx(math.pi * 0.01**2 * 0.02 + frustum
                                                 + math.pi * 0.0865**2 * 0.18)
    assert fill_volume_m3(cone) == pytest.approx(frustum + math.pi * 0.0865**2 * 0.15)


def test_wedge_fraction_is_planar_triangle():
    g = Geometry(wedge_angle_deg=5)
    assert wedge_fraction(g) == pytest.approx(math.sin(math.radians(5)) / (2 * math.pi))
    assert wedge_fraction(g) == pytest.approx(5 / 360, rel=2e-3)


def test_profile_cell_size_at_orifice_in_units_of_R():
    g = Geometry()
    p = profile(g, h0_m=g.R_m / 8, growth=1.08, h_max_m=g.Rs_m / 8)
    assert p.radial_core.cells == 8
    assert p.vertical.sizes(g.top_height_m)[0] == pytest.approx(g.R_m / 8, rel=1e-6)
    assert p.points["hopper_top"] == (g.Rs_m, 0.0)

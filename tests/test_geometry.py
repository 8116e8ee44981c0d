# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
import math

import pytest

from hopperfoam.geometry import graded_edge, profile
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


def test_profile_cell_size_at_orifice_in_units_of_R():
    g = Geometry()
    p = profile(g, h0_m=g.R_m / 8, growth=1.08, h_max_m=g.Rs_m / 8)
    assert p.radial_core.cells == 8
    assert p.vertical.sizes(g.top_height_m)[0] == pytest.approx(g.R_m / 8, rel=1e-6)
    assert p.points["hopper_top"] == (g.Rs_m, 0.0)

# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""The structured profile mesh (no OpenFOAM needed): sizes, nesting, topology."""

import math

import numpy as np
import pytest

from hopperfoam import structured
from hopperfoam.scene import LEVELS, Scene
from hopperfoam.shape import shape_of

LADDER = ("coarse", "medium", "fine", "fine07", "fine05")


def grid_of(alpha, level="fine", **numerics):
    scene = Scene().with_overrides(geometry={"alpha_deg": alpha},
                                   numerics={"level": level, **numerics})
    return scene, structured.profile_grid(scene, shape_of(scene.geometry))


def test_size_function_nodes_follow_the_size_and_invert_exactly():
    size = structured.SizeFunction(h_m=1e-3, growth=1.08, h_ref_m=1e-3, max_ratio=10.0)
    s = np.linspace(0.0, 0.4, 50)
    assert np.allclose(size.position(size.cells_to(s)), s, rtol=0, atol=1e-12)
    nodes = size.nodes(0.0, 0.3)
    cells = np.diff(nodes)
    assert cells[0] == pytest.approx(1e-3, rel=0.05)
    assert cells.max() <= 10.0e-3 * 1.05
    assert np.all(cells[1:] / cells[:-1] <= 1.08 * 1.01)  # graded, never faster than growth


@pytest.mark.parametrize("alpha", [10, 30, 45, 50, 60, 90])
def test_each_level_refines_every_cell(alpha):
    """Issue 26: the cells double per sqrt-2 level (1.8-2.2x) and the largest cell
    shrinks with h, because every size is h times a level-independent function."""
    cells, largest, h = [], [], []
    for level in LADDER:
        _, g = grid_of(alpha, level)
        cells.append(g.cells)
        largest.append(g.cell_sizes_m().max())
        h.append(g.h_m)
    growth = np.array(cells[1:]) / np.array(cells[:-1])
    assert np.all((growth > 1.8) & (growth < 2.2)), growth
    shrink = np.array(largest[:-1]) / np.array(largest[1:])
    ratio = np.array(h[:-1]) / np.array(h[1:])
    assert np.allclose(shrink, ratio, rtol=0.12), (shrink, ratio)


@pytest.mark.parametrize("alpha", [10, 30, 45, 50, 60, 80, 90])
def test_the_grid_fills_the_profile_without_folds(alpha):
    scene, g = grid_of(alpha, "coarse")
    assert np.all(g.signed_areas_m2() > 0)
    geo = scene.geometry
    R, Rs, Hc = geo.R_m, geo.Rs_m, geo.hopper_height_m
    # profile area: tube + trapezoid of the cone + cylinder
    area = R * geo.tube_length_m + 0.5 * (R + Rs) * Hc + Rs * geo.cylinder_height_m
    assert g.signed_areas_m2().sum() == pytest.approx(area, rel=1e-9)
    assert set(g.patches) == {"outlet", "tubeWall", "hopperWall", "siloWall", "top", "axis"}
    assert all(len(e) > 0 for e in g.patches.values())
    # the patch edges' lengths add up to the profile's sides
    length = {n: float(np.sum(np.hypot(*np.diff(g.points[e], axis=1)[:, 0].T)))
              for n, e in g.patches.items()}
    assert length["outlet"] == pytest.approx(R)
    assert length["top"] == pytest.approx(Rs)
    assert length["hopperWall"] == pytest.approx(math.hypot(Rs - R, Hc))
    assert length["siloWall"] == pytest.approx(geo.cylinder_height_m)


def test_topology_switches_at_45_degrees():
    assert grid_of(45)[1].topology == "column" and set(grid_of(45)[1].blocks) == {"tube", "column"}
    assert grid_of(50)[1].topology == "band" and set(grid_of(50)[1].blocks) == {"tube", "core", "band"}


def test_orifice_cells_are_the_level_and_the_tube_aspect_is_a_parameter():
    scene, g = grid_of(90, "fine")
    assert g.h_m == pytest.approx(LEVELS["fine"] * scene.material.d_p_m)
    n_r, n_t = g.blocks["tube"]
    assert n_r == 10 and n_t == 20
    _, g2 = grid_of(90, "fine", tube_cell_aspect=2.0)
    assert g2.blocks["tube"] == (10, 10)


def test_a_small_grading_change_moves_the_nodes_little():
    """The mesh is a continuous function of its parameters: growth 1.08 -> 1.07
    keeps the topology and moves the orifice region's nodes by a fraction of a cell."""
    _, a = grid_of(90, "fine")
    _, b = grid_of(90, "fine", growth=1.07)
    assert a.blocks["tube"] == b.blocks["tube"]
    assert 1.0 < b.cells / a.cells < 1.15
    def axis_heights(g):
        on_axis = (g.points[:, 0] == 0.0) & (g.points[:, 1] > 0) & (g.points[:, 1] < 0.01)
        return np.sort(g.points[on_axis, 1])

    za, zb = axis_heights(a), axis_heights(b)
    n = min(len(za), len(zb))
    assert n >= 5
    assert np.max(np.abs(za[:n] - zb[:n])) < 0.3 * a.h_m  # measured 0.21 h at 9 mm


def test_inverted_blocks_are_refused():
    bottom = np.array([[0.0, 0.0], [1.0, 0.0]])
    top = np.array([[0.0, 1.0], [1.0, 1.0]])
    left = np.array([[0.0, 0.0], [0.0, 1.0]])
    right = np.array([[1.0, 0.0], [1.0, 1.0]])
    grid = structured.coons(bottom, top, left, right)
    assert np.allclose(grid[1, 1], [1.0, 1.0])
    with pytest.raises(ValueError, match="do not meet"):
        structured.coons(bottom, top, left, right + 0.5)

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


# ---------------------------------------------------------------- issue 31: hex meshes

def _hex_scene(shape_name: str, alpha: float, level: str = "smoke", **geo):
    from hopperfoam.scene import Scene

    scene = Scene().with_overrides(geometry={"shape": shape_name, "alpha_deg": alpha, **geo},
                                   numerics={"level": level})
    return scene, shape_of(scene.geometry)


def _cell_volumes(points: np.ndarray, cells: np.ndarray, faces: list[list[int]]) -> np.ndarray:
    """Volumes from the faces' triangles about the cell's and the faces' centres
    (positive for the gmsh orientation of the hexes and prisms written)."""
    P = points[cells]
    c = P.mean(axis=1)
    V = np.zeros(len(P))
    for f in faces:
        fc = P[:, f].mean(axis=1)
        for k in range(len(f)):
            a, b = P[:, f[k]], P[:, f[(k + 1) % len(f)]]
            V += np.einsum("ij,ij->i", a - c, np.cross(b - c, fc - c)) / 6
    return V


HEX_FACES = [[0, 3, 2, 1], [4, 5, 6, 7], [0, 1, 5, 4], [1, 2, 6, 5], [2, 3, 7, 6], [3, 0, 4, 7]]
PRISM_FACES = [[0, 2, 1], [3, 4, 5], [0, 1, 4, 3], [1, 2, 5, 4], [2, 0, 3, 5]]


def _corner_jacobians(points: np.ndarray, hexes: np.ndarray) -> np.ndarray:
    corners = [(0, 1, 3, 4), (1, 2, 0, 5), (2, 3, 1, 6), (3, 0, 2, 7), (4, 7, 5, 0),
               (5, 4, 6, 1), (6, 5, 7, 2), (7, 6, 4, 3)]
    P = points[hexes]
    return np.stack([np.einsum("ij,ij->i", P[:, a] - P[:, o],
                               np.cross(P[:, b] - P[:, o], P[:, c] - P[:, o]))
                     for o, a, b, c in corners], axis=1)


@pytest.mark.parametrize("shape_name,geo", [("wedge", {}), ("wedge", {"front_back_walls": True}),
                                            ("pyramid", {}),
                                            ("pyramid", {"alpha_y_deg": None, "R_y_m": 0.006})])
@pytest.mark.parametrize("alpha", [10, 30, 45, 50, 60, 80, 90])
def test_hex_meshes_fill_their_shape_with_positive_cells(shape_name, geo, alpha):
    scene, shape = _hex_scene(shape_name, alpha, **geo)
    if shape.mesh_recipe.kind == "quarter":
        grid = structured.pyramid_grid(scene, shape)
    else:
        grid = structured.extrude(structured.profile_grid(scene, shape),
                                  structured.plane_layers(scene, shape), shape.mesh_recipe.kind)
    assert _corner_jacobians(grid.points, grid.hexes).min() > 0
    volume = _cell_volumes(grid.points, grid.hexes, HEX_FACES).sum()
    if len(grid.prisms):
        assert _cell_volumes(grid.points, grid.prisms, PRISM_FACES).min() > 0
        volume += _cell_volumes(grid.points, grid.prisms, PRISM_FACES).sum()
    # exact for plane walls; the pyramid's crease prisms keep it exact too
    assert volume == pytest.approx(shape.mesh_volume_m3, rel=1e-9)
    patches = ({n for n, f in grid.patches.items() if len(f)}
               | {n for n, f in grid.tri_patches.items() if len(f)})
    from hopperfoam.mesh import patch_types

    assert patches == set(patch_types(shape))


def test_the_pyramid_crease_is_split_into_prisms_only_where_its_walls_meet():
    scene, shape = _hex_scene("pyramid", 60)
    grid = structured.pyramid_grid(scene, shape)
    assert grid.topology == "band" and len(grid.prisms) > 0
    P = grid.points[grid.prisms]
    geo = scene.geometry
    # every prism's nodes lie on the crease's vertical plane or on one side of it,
    # and its bottom triangle touches the crease line x - R = (y - R_y) (Rs - R)/(Rs_y - R_y)
    s = (P[..., 0] - geo.R_m) / (geo.Rs_m - geo.R_m) - (P[..., 1] - geo.R_y) / (geo.Rs_y_m - geo.R_y)
    assert np.all(np.isclose(s, 0, atol=1e-9).sum(axis=1) >= 4)
    column = structured.pyramid_grid(*_hex_scene("pyramid", 30))
    assert column.topology == "column" and len(column.prisms) == 0


def test_the_infinitely_deep_wedge_in_3d_lies_between_two_symmetry_planes():
    from hopperfoam.mesh import patch_types
    from hopperfoam.scene import Scene

    scene = Scene().with_overrides(geometry={"shape": "wedge", "alpha_deg": 30},
                                   numerics={"level": "smoke", "mesh_3d": True})
    shape = shape_of(scene.geometry, scene.numerics.mesh_3d)
    assert shape.mesh_recipe.kind == "slab3d" and shape.mesh_fraction == 0.25
    grid = structured.extrude(structured.profile_grid(scene, shape),
                              structured.plane_layers(scene, shape), "slab3d")
    assert len(structured.plane_layers(scene, shape)) > 2  # layers across the half depth
    types = patch_types(shape)
    assert types["frontPlane"] == types["midDepth"] == "symmetryPlane"
    assert {n for n, f in grid.patches.items() if len(f)} == set(types)
    assert scene.case_name().endswith("_wedge_3d")


def test_either_topology_at_any_angle_for_the_seam_study():
    # issue 41 item 1: the column (up to 45 deg) and the core + band meshes compared
    # on the same angle
    from hopperfoam.scene import compose
    from hopperfoam.shape import shape_of

    for alpha, auto in ((40.0, "column"), (50.0, "band")):
        for choice in ("auto", "column", "band"):
            scene, _ = compose(options={"geometry": {"alpha_deg": alpha}},
                               sets={"numerics": {"profile_topology": choice}})
            grid = structured.profile_grid(scene, shape_of(scene.geometry))
            assert grid.topology == (auto if choice == "auto" else choice)
            assert (grid.signed_areas_m2() > 0).all()

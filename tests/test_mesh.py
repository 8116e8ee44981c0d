# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
import json

import pytest
from conftest import needs_openfoam

from hopperfoam import mesh
from hopperfoam.mesh import PATCH_TYPES, parse_check_mesh


@pytest.fixture(scope="module")
def smoke_mesh(tmp_path_factory, smoke_scene):
    case = tmp_path_factory.mktemp("mesh") / "smoke"
    return case, mesh.build(smoke_scene, case)


@needs_openfoam
def test_check_mesh_passes(smoke_mesh):
    case, rep = smoke_mesh
    assert rep.mesh_ok and rep.failed_checks == 0
    assert rep.max_non_orthogonality_deg < 50.0  # the stated limit (validation/mesh_quality.py)
    assert "Mesh OK." in (case / "log.checkMesh").read_text()


@needs_openfoam
def test_structured_mesher_is_orthogonal_on_the_flat_silo(smoke_mesh):
    _, rep = smoke_mesh  # the default mesher: rectangular blocks at 90 deg
    assert rep.max_non_orthogonality_deg < 1.0


@needs_openfoam
@pytest.mark.parametrize("alpha", [10, 20, 30, 40, 45, 50, 60, 70, 80, 90])
def test_structured_mesher_passes_check_mesh_at_every_angle(tmp_path, smoke_scene, alpha):
    """Issue 26: checkMesh clean from 10 to 90 deg; the corner angles of the two
    topologies (column to 45 deg, core + band above) keep non-orthogonality below
    45 deg (measured 9-43.5 deg at fine, 44.3 at 45 deg fine05; skewness <= 2.1)."""
    scene = smoke_scene.with_overrides(geometry={"alpha_deg": alpha})
    rep = mesh.build(scene, tmp_path / "m")
    assert rep.mesh_ok and rep.failed_checks == 0
    assert abs(rep.volume_error) < 1e-4
    assert rep.max_non_orthogonality_deg < 45
    assert rep.max_skewness < 2.5


@needs_openfoam
def test_volume_matches_analytic_wedge(smoke_mesh):
    _, rep = smoke_mesh
    assert abs(rep.volume_error) < 0.01
    # planar wedge faces: the agreement is much better than 1 %
    assert abs(rep.volume_error) < 1e-4


@needs_openfoam
def test_patch_names_and_types(smoke_mesh):
    from PyFoam.RunDictionary.ParsedParameterFile import ParsedBoundaryDict

    case, _ = smoke_mesh
    boundary = ParsedBoundaryDict(str(case / "constant/polyMesh/boundary"))
    types = {name: boundary[name]["type"] for name in boundary.content}
    assert types == PATCH_TYPES


@needs_openfoam
def test_the_mesh_picture_is_read_from_the_gmsh_file_by_meshio(smoke_mesh, tmp_path):
    """meshio reads the .msh gmsh wrote: as many volume cells as OpenFOAM counts."""
    case, rep = smoke_mesh
    assert (case / mesh.MESH_PNG).stat().st_size > 10_000
    assert mesh.plot_profile(case / "silo.msh", tmp_path / "m.png", "smoke") == rep.cells


@needs_openfoam
def test_mesh_json_written(smoke_mesh):
    case, rep = smoke_mesh
    data = json.loads((case / "mesh.json").read_text())
    assert data["cells"] == rep.cells > 0


@needs_openfoam
def test_msh_is_version_2_ascii(smoke_mesh):
    case, _ = smoke_mesh
    head = (case / "silo.msh").read_text().splitlines()[:2]
    assert head[0] == "$MeshFormat" and head[1].startswith("2.2 0 ")


@needs_openfoam
def test_level_sets_orifice_cells_in_grain_diameters(tmp_path, smoke_scene):
    coarse = smoke_scene.with_overrides(numerics={"level": "coarse"})
    rep = mesh.build(coarse, tmp_path / "coarse")
    assert rep.h0_m == pytest.approx(2.0 * coarse.material.d_p_m)
    assert rep.mesh_ok and abs(rep.volume_error) < 0.01
    # the same level at another orifice keeps the cell size, not h/R
    small = coarse.with_overrides(geometry={"R_m": 0.008})
    assert mesh.build(small, tmp_path / "small").h0_m == pytest.approx(rep.h0_m)


def test_parse_check_mesh_failed_checks():
    text = ("    cells:            10\n    points: 20\n    faces: 30\n"
            "    Min volume = 1e-9. Max volume = 1e-8.  Total volume = 9.9e-05.  Cell volumes OK.\n"
            "    Mesh non-orthogonality Max: 71.5 average: 10\n"
            " ***Max skewness = 4.3, 15 highly skew faces detected\n"
            "Failed 1 mesh checks.\n")
    rep = parse_check_mesh(text, analytic_volume_m3=1e-4, h0_m=1e-3)
    assert not rep.mesh_ok and rep.failed_checks == 1
    assert rep.max_skewness == 4.3 and rep.max_non_orthogonality_deg == 71.5
    assert rep.volume_error == pytest.approx(-0.01)
    assert rep.cells == 10


@needs_openfoam
@pytest.mark.parametrize("alpha", [10, 20, 30, 40, 50, 60, 70, 80, 90])
def test_quad_mesher_passes_check_mesh_at_every_angle(tmp_path, smoke_scene, alpha):
    scene = smoke_scene.with_overrides(geometry={"alpha_deg": alpha},
                                       numerics={"mesher": "quads"})
    rep = mesh.build(scene, tmp_path / "m")
    assert rep.mesh_ok and rep.failed_checks == 0
    assert abs(rep.volume_error) < 0.01
    # limits the quad mesher keeps (measured 20-41 deg, skewness <= 1.0 at smoke..medium)
    assert rep.max_non_orthogonality_deg < 50
    assert rep.max_skewness < 2


@needs_openfoam
@pytest.mark.parametrize("alpha", [90, 10])
def test_full_3d_mesh(tmp_path, smoke_scene, alpha):
    """The 3D mesh: same patches without the wedges, volume within 1 % of the
    full silo (the revolved faces make a polygon of 32 sides at smoke level),
    hex-dominant, no cell on the axis."""
    from PyFoam.RunDictionary.ParsedParameterFile import ParsedBoundaryDict

    scene = smoke_scene.with_overrides(geometry={"alpha_deg": alpha},
                                       numerics={"mesher": "quads", "mesh_3d": True})
    case = tmp_path / "m3d"
    rep = mesh.build(scene, case)
    assert rep.mesh_ok and rep.failed_checks == 0
    assert abs(rep.volume_error) < 0.01
    assert rep.max_non_orthogonality_deg < 50
    boundary = ParsedBoundaryDict(str(case / "constant/polyMesh/boundary"))
    types = {name: boundary[name]["type"] for name in boundary.content}
    assert types == {k: v for k, v in PATCH_TYPES.items() if v != "wedge"}
    log = (case / "log.checkMesh").read_text()
    hexes = int(log.split("hexahedra:")[1].split()[0])
    assert hexes > 0.9 * rep.cells  # hex-dominant (measured 94.6 % at 90 deg, smoke)
    assert "Number of regions: 1 (OK)" in log


@needs_openfoam
def test_full_3d_cone_has_no_cells_below_a_grain(tmp_path, smoke_scene):
    """Issue 20: the 3D core is meshed at the level's cell size.  The former O-grid
    core (a square with as many cells a side as a quarter of the revolution) had
    0.49 mm cells at smoke: 5.9e-10 m3 = 0.59 d^3 = 0.04 h0^3, several levels finer
    than the wedge where the discharge passes, and the 3D W came out 13 % below the
    wedge's at 60 deg.  The paved core's smallest cell is 2.5e-9 m3 (0.16 h0^3)."""
    import re

    scene = smoke_scene.with_overrides(geometry={"alpha_deg": 60},
                                       numerics={"mesher": "quads", "mesh_3d": True})
    case = tmp_path / "m3d60"
    rep = mesh.build(scene, case)
    assert rep.mesh_ok and rep.failed_checks == 0
    assert abs(rep.volume_error) < 0.01
    assert rep.max_non_orthogonality_deg < 50  # measured 40.3
    assert rep.max_skewness < 2  # measured 0.89
    log = (case / "log.checkMesh").read_text()
    v_min = float(re.search(r"Min volume = ([0-9.eE+-]+?)\.\s", log).group(1))
    assert v_min >= scene.material.d_p_m ** 3
    assert v_min >= 0.1 * scene.h0_m ** 3
    hexes = int(log.split("hexahedra:")[1].split()[0])
    assert hexes > 0.9 * rep.cells  # measured 97 %


def test_a_mesh_beyond_the_budget_is_refused_before_it_is_built():
    # issue 42 item 8: a 100 m deep plane wedge with walls was still meshing its
    # layers after two minutes
    import time

    from hopperfoam import mesh as mesh_mod
    from hopperfoam.scene import SceneError, compose
    from hopperfoam.shape import shape_of

    scene, _ = compose(options={"geometry": {"shape": "wedge", "front_back_walls": True,
                                             "depth_m": 100.0}})
    shape = shape_of(scene.geometry)
    t0 = time.monotonic()
    with pytest.raises(SceneError) as err:
        mesh_mod.check_budget(scene, shape)
    assert time.monotonic() - t0 < 5
    text = str(err.value)
    assert "162,750,000 cells" in text and "geometry.depth_m = 100 m" in text
    assert "--set numerics.max_cells=162750000" in text
    mesh_mod.check_budget(scene.with_overrides(numerics={"max_cells": 162_750_000}), shape)
    default, _ = compose()
    cells, _ = mesh_mod.cell_estimate(default, shape_of(default.geometry))
    assert cells == 3255  # the default wedge, exactly (validation/prediction/W_alpha.md)

# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""The hopper shape (issue 19): the conical hopper's profile, volumes, mesh, orifice
integrals and laws, and how records name their shape."""

import math

import numpy as np
import pytest
from conftest import needs_openfoam

from hopperfoam import batch, laws, profiles, shape, tables
from hopperfoam.scene import Geometry
from hopperfoam.shape import ConicalHopper, MeshRecipe, shape_class, shape_of


def test_the_cone_answers_everything_the_protocol_asks():
    cone = shape_of(Geometry())
    assert isinstance(cone, ConicalHopper) and cone.name == "conical"
    members = [m for m in vars(shape.HopperShape) if not m.startswith("_")]
    members += list(shape.HopperShape.__annotations__)
    missing = [m for m in members if not hasattr(cone, m)]
    assert not missing


def test_volumes_flat_and_cone():
    flat = shape_of(Geometry(alpha_deg=90, cylinder_height_m=0.18, fill_head_m=0.15))
    assert flat.full_volume_m3() == pytest.approx(
        math.pi * 0.01**2 * 0.02 + math.pi * 0.0865**2 * 0.18)
    cone = shape_of(Geometry(alpha_deg=45, cylinder_height_m=0.18, fill_head_m=0.15))
    Hc = 0.0765
    frustum = math.pi * Hc * (0.01**2 + 0.01 * 0.0865 + 0.0865**2) / 3
    assert cone.full_volume_m3() == pytest.approx(math.pi * 0.01**2 * 0.02 + frustum
                                                  + math.pi * 0.0865**2 * 0.18)
    assert cone.fill_volume_m3() == pytest.approx(frustum + math.pi * 0.0865**2 * 0.15)


def test_the_wedge_mesh_is_a_planar_triangle_of_the_circle():
    g = Geometry(wedge_angle_deg=5)
    wedge, full = shape_of(g), shape_of(g, full_3d=True)
    assert wedge.mesh_fraction == pytest.approx(math.sin(math.radians(5)) / (2 * math.pi))
    assert wedge.mesh_fraction == pytest.approx(5 / 360, rel=2e-3)
    assert wedge.to_full == 1.0 / wedge.mesh_fraction
    assert wedge.mesh_volume_m3 == wedge.full_volume_m3() * wedge.mesh_fraction
    assert wedge.mesh_recipe == MeshRecipe("wedge", 5.0)
    assert (full.mesh_fraction, full.to_full) == (1.0, 1.0)
    assert full.mesh_recipe.kind == "revolution"


def test_wall_radius_and_inside():
    g = Geometry(alpha_deg=45)
    cone = shape_of(g)
    z = np.array([-0.01, 0.0, 0.02, g.hopper_height_m, g.hopper_height_m + 0.1])
    assert cone.wall_radius_m(z) == pytest.approx([g.R_m, g.R_m, g.R_m + 0.02, g.Rs_m, g.Rs_m])
    flat = shape_of(Geometry(alpha_deg=90))
    assert flat.wall_radius_m([-0.01, 0.0, 0.1]) == pytest.approx([0.01, 0.0865, 0.0865])
    assert cone.inside([0.0, 0.011, 0.03], [0.0, -0.01, 0.02]).tolist() == [True, False, True]
    assert not cone.inside(0.0, g.top_height_m + 0.01)


def test_the_outline_is_the_geometry_profile():
    g = Geometry(alpha_deg=60)
    p = shape_of(g).profile(g.R_m / 8, 1.08, g.Rs_m / 8)
    assert p.points["hopper_top"] == (g.Rs_m, g.hopper_height_m)
    assert p.radial_core.cells == 8


def test_orifice_integrals_of_the_disc():
    g = Geometry()
    cone = shape_of(g)
    R, rho, phi_c, v_c, a, b = g.R_m, 2500.0, 0.56, 0.7, 0.35, 0.1
    r = np.linspace(0.0, R, 4001)
    u = 1.0 - (r / R) ** 2
    sampled = cone.orifice_flux_kg_s(r, -v_c * u**a, phi_c * u**b, rho)
    exact = cone.self_similar_flux_kg_s(rho, phi_c, v_c, a, b)
    assert exact == pytest.approx(math.pi * R**2 * rho * phi_c * v_c / (1 + a + b))
    assert sampled == pytest.approx(exact, rel=1e-3)
    gamma = v_c**2 / (2 * profiles.G * R)
    assert cone.eq7_W_kg_s(rho, gamma, phi_c, a, b) == pytest.approx(exact, rel=1e-12)
    assert cone.volume_weight(r) is r


def test_axisymmetric_plane_of_azimuthal_copies():
    t = np.radians([0.0, 37.0, 200.0])
    centres = np.column_stack([0.02 * np.cos(t), 0.02 * np.sin(t), [0.1] * 3])
    U = np.column_stack([-0.3 * np.cos(t), -0.3 * np.sin(t), [-1.0] * 3])
    r, z, v_r = shape_of(Geometry()).to_plane(centres, U)
    assert r == pytest.approx([0.02] * 3) and z.tolist() == [0.1] * 3
    assert v_r == pytest.approx([-0.3] * 3)
    r0, _, v0 = shape.axisymmetric_plane(np.zeros((1, 3)), np.ones((1, 3)))
    assert (r0[0], v0[0]) == (0.0, 0.0)


def test_the_cone_s_classical_laws():
    g = Geometry(R_m=0.012)
    cone = shape_of(g)
    a = np.array([10.0, 30.0, 61.4, 90.0])
    assert np.array_equal(cone.discharge_ratio(a), laws.brown_richards_ratio(a))
    assert ConicalHopper.discharge_ratio(30.0) == laws.brown_richards_ratio(30.0)
    assert cone.discharge_law == "Brown-Richards"
    assert cone.beverloo_kg_s(1e-3, 1550.0) == laws.beverloo_kg_s(0.024, 1e-3, 1550.0)
    assert cone.mass_flow_limit_deg(15.3, 30.0) == pytest.approx(44.7)


def test_records_name_their_shape():
    assert shape_class([{}, {"alpha_deg": 30.0}]) is ConicalHopper  # records before issue 19
    assert shape_class([{}, {"hopper_shape": "conical"}]) is ConicalHopper
    with pytest.raises(ValueError, match="unknown"):
        shape_class([{"hopper_shape": "hexagonal"}])


def test_a_sweep_table_asks_the_shape_of_its_records(tmp_path):

    def case(alpha, W, **extra):
        results = {"alpha_deg": alpha, "W_g_s": W, "W_err_g_s": 1.0, "steady": True,
                   "commit": "x", **extra}
        return batch.Case(alpha, tmp_path / f"a{alpha:g}", tmp_path / f"a{alpha:g}.log",
                          status="done", results=results)

    old = tables.table([case(90.0, 150.0), case(30.0, 160.0)])  # records before issue 19
    new = tables.table([case(90.0, 150.0, hopper_shape="conical"), case(30.0, 160.0)])
    for rows in (old, new):
        assert [r["hopper_shape"] for r in rows] == ["conical", "conical"]
        assert rows[0]["brown_richards_ratio"] == float(laws.brown_richards_ratio(30.0))
    tables.write_markdown(new, tmp_path / "W.md", "test", 1.0)
    assert (tmp_path / "W.md").read_text().startswith("# W(alpha) against Brown-Richards\n")


# ---------------------------------------------------------------- issue 31: more shapes

def test_every_scene_shape_has_its_class_and_each_class_answers_the_protocol():
    from hopperfoam.scene import HOPPER_SHAPES

    assert set(shape.BY_SCENE) == set(HOPPER_SHAPES)
    members = [m for m in vars(shape.HopperShape) if not m.startswith("_")]
    members += list(shape.HopperShape.__annotations__)
    for name in HOPPER_SHAPES:
        s = shape_of(Geometry(shape=name))
        assert s.scene_shape == name and shape.SHAPES[s.name] is type(s)
        assert not [m for m in members if not hasattr(s, m)], name


def test_plane_wedge_volumes_and_mesh_share():
    g = Geometry(shape="wedge", alpha_deg=30, R_m=0.01, Rs_m=0.05, cylinder_height_m=0.1,
                 fill_head_m=0.05, depth_m=0.02)
    w = shape_of(g)
    Hc = 0.04 / math.tan(math.radians(30))
    full = 0.02 * 2 * (0.01 * 0.02 + 0.5 * (0.01 + 0.05) * Hc + 0.05 * 0.1)
    assert w.full_volume_m3() == pytest.approx(full, rel=1e-12)
    assert w.fill_volume_m3() == pytest.approx(0.02 * 2 * (0.5 * 0.06 * Hc + 0.05 * 0.05))
    assert w.mesh_recipe == MeshRecipe("planar", 0.0) and w.mesh_fraction == 0.5
    slab = shape_of(Geometry(shape="wedge", front_back_walls=True, depth_m=0.02))
    assert slab.mesh_recipe.kind == "slab" and slab.mesh_fraction == 0.25
    assert slab.mesh_depth_m == 0.01 and slab.plane_depth_m == 0.02


def test_pyramid_section_volume_and_its_y_walls():
    g = Geometry(shape="pyramid", alpha_deg=22, alpha_y_deg=28, R_m=0.01, R_y_m=0.005,
                 Rs_m=0.04)
    p = shape_of(g)
    Hc = g.hopper_height_m
    assert g.Rs_y_m == pytest.approx(0.005 + Hc * math.tan(math.radians(28)))
    assert float(p.wall_y_m(Hc)) == pytest.approx(g.Rs_y_m)
    assert float(p.wall_y_m(-0.01)) == 0.005 and float(p.wall_y_m(1.0)) == g.Rs_y_m
    # the frustum of two linear sides: the prismatoid formula
    a0, a1, b0, b1 = 0.01, 0.04, 0.005, g.Rs_y_m
    frustum = 4 * Hc / 6 * (a0 * b0 + 4 * (a0 + a1) * (b0 + b1) / 4 + a1 * b1)
    full = 4 * a0 * b0 * g.tube_length_m + frustum + 4 * a1 * b1 * g.cylinder_height_m
    assert p.full_volume_m3() == pytest.approx(full, rel=1e-12)
    assert p.mesh_fraction == 0.25 and p.mesh_recipe.kind == "quarter"
    assert np.isnan(p.discharge_ratio(30.0))  # no accepted theory (seed 003)


def test_slot_integrals_of_the_plane_wedge():
    w = shape_of(Geometry(shape="wedge", R_m=0.01, depth_m=0.02))
    x = np.linspace(0, 0.01, 2001)
    # uniform profiles: rho phi v over the slot 2 R times the depth
    assert w.orifice_flux_kg_s(x, -np.ones_like(x), 0.6 * np.ones_like(x), 2500.0) == \
        pytest.approx(2500 * 0.6 * 1.0 * 0.02 * 0.02)
    a, b = 0.35, 0.1
    u = 1 - (x / 0.01) ** 2
    numeric = w.orifice_flux_kg_s(x, 1.2 * u**a, 0.55 * u**b, 2500.0)
    assert w.self_similar_flux_kg_s(2500.0, 0.55, 1.2, a, b) == pytest.approx(numeric, rel=2e-3)
    assert shape._slot_profile_integral(0.0, 0.0) == pytest.approx(1.0)
    assert shape._slot_profile_integral(1.0, 0.0) == pytest.approx(2 / 3)


def test_planar_plane_folds_x_and_keeps_the_velocity_away_from_the_midplane():
    c = np.array([[0.01, 0.003, 0.2], [-0.01, 0.007, 0.2]])
    U = np.array([[-0.1, 0.0, -1.0], [0.1, 0.0, -1.0]])
    r, z, v_r = shape.planar_plane(c, U)
    assert list(r) == [0.01, 0.01] and list(v_r) == [-0.1, -0.1] and list(z) == [0.2, 0.2]


def test_plane_and_pyramid_laws():
    w = shape_of(Geometry(shape="wedge", R_m=0.01, depth_m=0.02))
    assert w.discharge_law == "Brown (plane)"
    assert w.discharge_ratio(90.0) == pytest.approx(1.0)
    assert w.beverloo_kg_s(1e-3, 1550.0) == pytest.approx(
        laws.BEVERLOO_SLOT_C * 1550 * math.sqrt(9.81) * 0.02 * (0.02 - 1.5e-3) ** 1.5)
    assert w.mass_flow_limit_deg(15.3, 30.0) == 60.0
    p = shape_of(Geometry(shape="pyramid", R_m=0.01, R_y_m=0.005))
    # the slot form with the short side as the width, the long side less k d as the length
    assert p.beverloo_kg_s(1e-3, 1550.0) == pytest.approx(laws.beverloo_slot_kg_s(
        0.01, 0.02 - 1.5e-3, 1e-3, 1550.0))


SMALL = ["geometry.Rs_m=0.04", "geometry.cylinder_height_m=0.1", "geometry.fill_head_m=0.05",
         "run.end_time_s=0.3", "run.stop_when_steady=false", "run.steady_min_window_s=0.1"]
"""A small bin and 0.3 s: a smoke run of a shape in CI."""


@needs_openfoam
@pytest.mark.parametrize("shape_name,alpha,sets", [
    ("wedge", 30, []),
    ("wedge", 20, ["geometry.front_back_walls=true", "geometry.depth_m=0.012",
                   "granular.front_wall_friction_angle_deg=8.5"]),
    ("pyramid", 60, ["geometry.R_y_m=0.006", "geometry.Rs_m=0.03", "run.end_time_s=0.15",
                     "run.steady_min_window_s=0.05", "run.write_interval_s=0.05"]),  # band, prisms
])
def test_each_shape_meshes_runs_and_is_analysed(tmp_path, shape_name, alpha, sets):
    import json

    from hopperfoam.cli import main

    out = tmp_path / shape_name
    argv = ["all", "--shape", shape_name, "--alpha", str(alpha), "--level", "smoke",
            "--calibration", "none", "--out", str(out)]
    for s in SMALL + sets:
        argv += ["--set", s]
    assert main(argv) in (0, 1)  # 1: a W that is not steady in 0.3 s
    r = json.loads((out / "results.json").read_text())
    m = json.loads((out / "mesh.json").read_text())
    assert m["mesh_ok"] and abs(m["volume_error"]) < 1e-6
    assert r["hopper_shape"] == shape.BY_SCENE[shape_name].name
    assert r["W_g_s"] > 0 and abs(r["mass_balance_error"]) < 1e-3
    assert math.isfinite(r["W_beverloo_g_s"])
    assert math.isfinite(r["W_per_depth_kg_s_m"]) == (shape_name == "wedge")

# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
import math

import numpy as np
import pytest

from hopperfoam.scene import (
    LEVELS,
    Geometry,
    Granular,
    Material,
    Numerics,
    RunControl,
    Scene,
    SceneError,
    chialvo_sundaresan_e_eff,
    compose,
    parse_sets,
)


@pytest.mark.parametrize("alpha", [9.99, 90.01, -5, float("nan")])
def test_alpha_out_of_range_names_the_parameter(alpha):
    with pytest.raises(SceneError, match="alpha_deg"):
        Geometry(alpha_deg=alpha)


@pytest.mark.parametrize("alpha", [10, 45.5, 90])
def test_alpha_in_range_accepted(alpha):
    assert Geometry(alpha_deg=alpha).alpha_deg == alpha


def test_orifice_not_smaller_than_silo():
    with pytest.raises(SceneError, match="R_m"):
        Geometry(R_m=0.1, Rs_m=0.0865)
    with pytest.raises(SceneError, match="R_m"):
        Geometry(R_m=0.0865, Rs_m=0.0865)


def test_fill_below_hopper_top_rejected():
    g = Geometry(alpha_deg=30)
    with pytest.raises(SceneError, match="fill_height_m.*hopper top"):
        Geometry(alpha_deg=30, fill_height_m=0.5 * g.hopper_height_m)


def test_fill_above_silo_top_rejected():
    with pytest.raises(SceneError, match="fill_height_m"):
        Geometry(fill_height_m=0.5, cylinder_height_m=0.2)


@pytest.mark.parametrize("name", ["R_m", "Rs_m", "cylinder_height_m", "tube_length_m",
                                  "wedge_angle_deg", "fill_height_m"])
@pytest.mark.parametrize("value", [0.0, -0.01])
def test_non_positive_sizes_rejected(name, value):
    with pytest.raises(SceneError, match=name):
        Geometry(**{name: value})


@pytest.mark.parametrize("name", ["d_p_m", "rho_p_kg_m3"])
def test_non_positive_material_rejected(name):
    with pytest.raises(SceneError, match=name):
        Material(**{name: 0.0})


def test_phi0_at_or_above_packing_rejected():
    with pytest.raises(SceneError, match="phi_0"):
        Granular(phi_0=0.63, phi_max=0.63)
    with pytest.raises(SceneError, match="phi_0"):
        Granular(phi_0=0.65)


def test_phi_min_above_phi_max_rejected():
    with pytest.raises(SceneError, match="phi_min"):
        Granular(phi_min=0.64)


def test_levels_below_a_grain_need_no_switch_and_step_by_sqrt2():
    """Issue 26: a mesh study goes below 1 d without a special flag; the ladder
    coarse -> fine035 steps by sqrt 2."""
    assert Numerics(level="fine05").h0_over_d == 0.5
    ladder = [LEVELS[k] for k in ("coarse", "medium", "fine", "fine07", "fine05", "fine035")]
    assert np.allclose(np.array(ladder[:-1]) / np.array(ladder[1:]), 2 ** 0.5)
    assert Scene().with_overrides(numerics={"level": "fine"}).h0_m == pytest.approx(1e-3)


def test_wall_friction_and_dilute_limiter_validated():
    with pytest.raises(SceneError, match="wall_friction_angle_deg"):
        Granular(wall_friction_angle_deg=90)
    with pytest.raises(SceneError, match="wall_friction_angle_deg"):
        Granular(wall_friction_angle_deg=-1)
    with pytest.raises(SceneError, match="ChialvoSundaresanKineticTheory"):
        Granular(kinetic_theory="kineticTheory")  # the default wall friction needs p_f
    Granular(kinetic_theory="kineticTheory", wall_friction_angle_deg=0, mean_free_path_max_d=0,
             theta_conduction=False, frictional_viscosity="Schaeffer")
    with pytest.raises(SceneError, match="mean_free_path_max_d"):
        Granular(mean_free_path_max_d=-1)
    assert Granular().wall_friction_angle_deg == 15.3  # seed 000 Table I, Lucite


@pytest.mark.parametrize("field, default, other, unknown", [
    ("mu_I_low", "linear", "BarkerGray", "Barker"),
    ("inertial_pressure", "frictional", "total", "kinetic"),
])
def test_mu_I_switches_validated(field, default, other, unknown):
    """Issue 27: Barker-Gray's low-I branch and I from p_f + p_k both need the muI
    viscosity; an unknown name is refused by name."""
    assert getattr(Granular(), field) == default
    Granular(**{field: other})
    with pytest.raises(SceneError, match=f"{field} = '{unknown}'"):
        Granular(**{field: unknown})
    with pytest.raises(SceneError, match=f"{field} = '{other}'"):
        Granular(**{field: other, "frictional_viscosity": "Schaeffer"})


def test_barker_gray_needs_a_well_posed_window_and_the_fluidity_its_local_limit():
    with pytest.raises(SceneError, match="mu_I_slope = 0"):
        Granular(mu_I_low="BarkerGray", mu_I_slope=0.0)
    assert Granular().nonlocal_fluidity is False
    Granular(nonlocal_fluidity=True)
    for bad in ({"mu_I_low": "BarkerGray"}, {"frictional_viscosity": "Schaeffer"}):
        with pytest.raises(SceneError, match="nonlocal_fluidity = true has the linear mu"):
            Granular(nonlocal_fluidity=True, **bad)
    with pytest.raises(SceneError, match="fluidity_relax"):
        Granular(nonlocal_fluidity=True, fluidity_relax=0.0)
    with pytest.raises(SceneError, match="fluidity_A"):
        Granular(nonlocal_fluidity=True, fluidity_A=-1.0)


def test_theta_transport_and_srivastava_sundaresan_validated():
    """Issue 27 (b): the transported Theta has its own conduction, and the
    Srivastava-Sundaresan strain rate needs it (as MFiX)."""
    g = Granular(theta_model="transport", theta_conduction=False,
                 frictional_strain_rate="SrivastavaSundaresan")
    assert g.theta_model == "transport"
    with pytest.raises(SceneError, match="theta_conduction = false"):
        Granular(theta_model="transport")
    with pytest.raises(SceneError, match="needs theta_model"):
        Granular(frictional_strain_rate="SrivastavaSundaresan")
    with pytest.raises(SceneError, match="theta_model"):
        Granular(theta_model="partial")


def test_wall_viscosity_validated():
    assert Granular().wall_viscosity == "face"
    Granular(wall_viscosity="cell")
    with pytest.raises(SceneError, match="wall_viscosity"):
        Granular(wall_viscosity="wall")


def test_too_few_cells_across_the_orifice_rejected():
    with pytest.raises(SceneError, match="cells across the radius"):
        Scene().with_overrides(numerics={"level": "coarse"}, geometry={"R_m": 0.006})


def test_unknown_drag_and_level_rejected():
    with pytest.raises(SceneError, match="drag"):
        Granular(drag="Stokes")
    with pytest.raises(SceneError, match="level"):
        Numerics(level="ultra")
    with pytest.raises(SceneError, match="end_time_s"):
        RunControl(end_time_s=0)


def test_hopper_height():
    assert Geometry(alpha_deg=90).hopper_height_m == 0.0
    g = Geometry(alpha_deg=10)
    # seed geometry: about 43 cm tall at 10 deg
    assert g.hopper_height_m == pytest.approx((0.0865 - 0.010) / math.tan(math.radians(10)))
    assert 0.42 < g.hopper_height_m < 0.44
    assert g.fill_m == pytest.approx(g.hopper_height_m + g.fill_head_m)


def test_chialvo_sundaresan_value_of_seed_002():
    # reference README: 0.97 - 1.5 tan30 exp(-3 tan30) = 0.817
    assert chialvo_sundaresan_e_eff(0.97, 30.0) == pytest.approx(0.8168, abs=1e-4)
    assert Material().e_eff == pytest.approx(0.816782, abs=1e-6)
    # frictionless particles: no reduction
    assert chialvo_sundaresan_e_eff(0.9, 1e-9) == pytest.approx(0.9)


def test_scene_round_trip_and_overrides():
    s = Scene().with_overrides(geometry={"alpha_deg": 40}, granular={"drag": "none"})
    assert s.geometry.alpha_deg == 40 and s.granular.drag == "none"
    assert Scene.from_dict(s.to_dict()) == s
    assert s.name == "alpha40_R10mm_fine"
    assert s.with_overrides(numerics={"mesher": "quads", "mesh_3d": True}).name == \
        "alpha40_R10mm_fine_3d"


def test_invalid_override_raises():
    with pytest.raises(SceneError, match="alpha_deg"):
        Scene().with_overrides(geometry={"alpha_deg": 5})


def test_fill_head_sets_the_default_fill_and_must_fit():
    g = Geometry(alpha_deg=30, fill_head_m=0.3, cylinder_height_m=0.4)
    assert g.fill_m == pytest.approx(g.hopper_height_m + 0.3)
    with pytest.raises(SceneError, match="fill_head_m"):
        Geometry(fill_head_m=0.2, cylinder_height_m=0.18)


@pytest.mark.parametrize("group, values, message", [
    ("material", {"e_n": "abc"}, r"material.e_n = 'abc': expected a number"),
    ("run", {"n_procs": 1.5}, r"run.n_procs = 1.5: expected an integer"),
    ("run", {"stop_when_steady": "maybe"}, r"run.stop_when_steady = 'maybe': expected true or false"),
    ("geometry", {"R_m": True}, r"geometry.R_m = True: expected a number"),
    ("granular", {"no_such": 1}, r"granular.no_such: no such field"),
])
def test_a_wrongly_typed_value_names_the_field(group, values, message):
    with pytest.raises(SceneError, match=message):
        Scene().with_overrides(**{group: values})


def test_values_take_their_fields_types():
    s = Scene().with_overrides(run={"stop_when_steady": "no", "end_time_s": 3},
                               geometry={"fill_height_m": None})
    assert s.run.stop_when_steady is False and isinstance(s.run.end_time_s, float)
    assert Scene().with_overrides(run={"stop_when_steady": "yes"}).run.stop_when_steady is True
    assert Scene().with_overrides(run={"stop_when_steady": 0}).run.stop_when_steady is False
    assert Scene.from_dict(s.to_dict()) == s


@pytest.mark.parametrize("overrides, message", [
    ({"geometry": {"R_m": 0.002}}, r"R_m = 0.002 m: the orifice \(D = 2R = 4 grains"),
    ({"geometry": {"R_m": 0.0005}}, r"narrower than 5 grains"),
    ({"material": {"d_p_m": 0.05}}, r"narrower than 5 grains.*smaller grains"),
    ({"geometry": {"Rs_m": 0.008, "R_m": 0.003}}, r"Rs_m = 0.008 m: the silo is only 16"),
])
def test_sizes_a_continuum_cannot_describe_are_refused(overrides, message):
    with pytest.raises(SceneError, match=message):
        Scene().with_overrides(**overrides)


def test_grains_far_smaller_than_the_orifice_are_refused_before_meshing():
    """d_p = 1e-9 m made the mesher fill gigabytes without a word."""
    with pytest.raises(SceneError, match=r"would take about .* cells .*larger grains"):
        Scene().with_overrides(material={"d_p_m": 1e-9})
    Scene().with_overrides(material={"d_p_m": 1e-4})  # a fine powder still meshes


def test_a_write_interval_longer_than_the_run_is_refused():
    with pytest.raises(SceneError, match=r"write_interval_s = 0.1 s is longer than end_time_s"):
        Scene().with_overrides(run={"end_time_s": 0.05})


def test_item_six_messages_name_the_real_fault():
    # issue 28 item 6: a misspelt model was told as three errors about other fields,
    # spaces around '=' as a missing field, initial_dt_s = 1 ran no step at all
    from hopperfoam.scene import Scene, SceneError, compose, parse_sets

    with pytest.raises(SceneError, match=r"kinetic_theory = 'Bogus': choose one of"):
        compose(sets=parse_sets(["granular.kinetic_theory=Bogus"]))
    assert parse_sets(["run.end_time_s = 0.3"]) == {"run": {"end_time_s": 0.3}}
    with pytest.raises(SceneError, match=r"initial_dt_s = 1 s: must not exceed max_dt_s"):
        Scene().with_overrides(numerics={"initial_dt_s": 1.0})


def test_3d_needs_the_quad_mesher():
    from hopperfoam.scene import Numerics, Scene, SceneError

    # the cone's (the scene knows the shape; issue 31 moved the check there)
    with pytest.raises(SceneError, match="mesh_3d"):
        Scene(numerics=Numerics(mesh_3d=True, mesher="structured"))


def test_every_driver_names_its_case_folders_through_scene_case_name(tmp_path, monkeypatch):
    """One owner of the format (issue 30): the sweep, calibrate and stability
    name a case alpha<deg>[_R<mm>mm]_<level>[_3d|_quads][_<label>]."""
    from hopperfoam import batch, calibrate, scene, stability

    assert scene.case_name(90, "fine") == Scene().case_name() == "alpha90_fine"
    assert scene.case_name(30, "coarse", 0.015, "3d", "x") == "alpha30_R15mm_coarse_3d_x"
    assert calibrate.run_name({"Fr0_Pa": 0.1}, "fine") == "alpha90_fine_Fr0_Pa0.1"
    ev = calibrate.Evaluator(tmp_path, "coarse")
    assert ev._case({"Fr0_Pa": 0.1}, R_m=0.006).path.name == "alpha90_R6mm_coarse_Fr0_Pa0.1"
    ran = []
    monkeypatch.setattr(batch, "run_cases", lambda cases, *a, **k: ran.extend(cases))
    chosen = [c for c in stability.CASES if c.name in ("phi0_062", "R_5d")]
    stability._pass(chosen, "smoke", 0.5, tmp_path, 1, {}, None)
    assert [c.path.name for c in ran] == ["alpha60_smoke_phi0_062", "alpha90_R5mm_fine_R_5d"]


def test_the_shorter_stop_is_an_option_off_by_default():
    """Issue 29: a 1 s window at 0.5 % stopped a 60 deg run on a window blind to its
    slow wander, so it is not a default; asked for, it joins the 1.5 s rule."""
    rule = Scene().run.stop_rule
    assert rule.short_window_s == rule.min_window_s == 1.5
    asked = Scene().with_overrides(run={"steady_short_window_s": 1.0}).run.stop_rule
    assert (asked.short_window_s, asked.target_rel_err, asked.min_window_s) == (1.0, 0.005, 1.5)
    developed = Scene().with_overrides(run={"steady_short_window_s": 2.0,
                                            "start_from": "x"}).run.stop_rule
    assert developed.short_window_s == developed.min_window_s == 1.0
    with pytest.raises(SceneError, match="steady_short_window_s = -1"):
        Scene().with_overrides(run={"steady_short_window_s": -1.0})


def test_a_3d_mesh_per_shape():
    from hopperfoam.scene import Scene, SceneError

    with pytest.raises(SceneError, match="needs mesher = 'quads'"):
        Scene().with_overrides(numerics={"mesh_3d": True})  # the cone's 3D is the quad one
    Scene().with_overrides(geometry={"shape": "wedge"}, numerics={"mesh_3d": True})
    for geo in ({"shape": "pyramid"}, {"shape": "wedge", "front_back_walls": True}):
        with pytest.raises(SceneError, match="3D already"):
            Scene().with_overrides(geometry=geo, numerics={"mesh_3d": True})
    with pytest.raises(SceneError, match="structured mesher only"):
        Scene().with_overrides(geometry={"shape": "wedge"}, numerics={"mesher": "quads"})


def test_face_momentum_defaults_to_the_shapes_own_and_an_explicit_one_wins():
    from hopperfoam.scene import FACE_MOMENTUM_OF_SHAPE

    assert Numerics().face_momentum is None  # unset until the Scene knows its shape
    for shape, own in FACE_MOMENTUM_OF_SHAPE.items():
        scene, table = compose(sets={"geometry": {"shape": shape}})
        assert scene.numerics.face_momentum is own
        assert table["numerics.face_momentum"] == {"value": own, "source": "default"}
        s, _ = compose(sets={"geometry": {"shape": shape},
                             "numerics": {"face_momentum": not own}})
        assert s.numerics.face_momentum is (not own)
    assert Scene().numerics.face_momentum is True  # the cone's
    # a scene.json of either holds the value it ran with and reads back the same
    wedge = Scene().with_overrides(geometry={"shape": "wedge"})
    assert Scene.from_dict(wedge.to_dict()) == wedge and wedge.numerics.face_momentum is False


def test_a_new_shape_takes_its_own_face_momentum_unless_the_same_call_sets_one():
    wedge = Scene().with_overrides(geometry={"shape": "wedge"})
    assert wedge.with_overrides(geometry={"alpha_deg": 30.0}).numerics.face_momentum is False
    assert wedge.with_overrides(geometry={"shape": "cone"}).numerics.face_momentum is True
    assert Scene().with_overrides(geometry={"shape": "pyramid"},
                                  numerics={"face_momentum": True}).numerics.face_momentum is True
    with pytest.raises(SceneError, match="face_momentum"):
        Scene().with_overrides(numerics={"face_momentum": "sometimes"})


def test_a_misspelt_group_in_a_scene_record_is_refused_with_the_closest_name():
    # issue 42 item 2: {"granualr": {"Fr0_Pa": 5}} was ignored and Fr0 stayed 0.1
    data = Scene().to_dict()
    data["granualr"] = {"Fr0_Pa": 5}
    with pytest.raises(SceneError, match="granualr: no such group, did you mean 'granular'"):
        Scene.from_dict(data)
    with pytest.raises(SceneError, match="did you mean 'mu_I_slope'"):
        parse_sets(["granular.mu_I_slop=1"])


@pytest.mark.parametrize("text", ["NaN", "Infinity", "-Infinity"])
def test_a_non_finite_number_is_refused_at_input_with_the_field_name(text):
    # issue 42 item 9: NaN reached the sceneDict as 'nan;', inf was stored as null
    for field in ("granular.mu_I_slope", "run.steady_window_taus", "geometry.fill_head_m"):
        with pytest.raises(SceneError, match=f"{field} = .*must be a finite number"):
            compose(sets=parse_sets([f"{field}={text}"]))
    data = Scene().to_dict()
    data["granular"]["Fr0_Pa"] = float("nan")
    with pytest.raises(SceneError, match="granular.Fr0_Pa = nan"):
        Scene.from_dict(data)


def test_every_parameter_docstring_is_at_most_six_lines():
    # issue 43 item 4: meaning, unit, source, range and a link; the history of the
    # measurements that chose a value lives in validation/<question>/README.md
    import ast
    from pathlib import Path

    import hopperfoam.scene as scene_mod

    tree = ast.parse(Path(scene_mod.__file__).read_text())
    long = []
    for cls in (n for n in tree.body if isinstance(n, ast.ClassDef)):
        for field, doc in zip(cls.body, cls.body[1:]):
            if isinstance(field, ast.AnnAssign) and isinstance(doc, ast.Expr) \
                    and isinstance(doc.value, ast.Constant) and isinstance(doc.value.value, str):
                lines = doc.end_lineno - doc.lineno + 1
                if lines > 6:
                    long.append(f"{cls.name}.{field.target.id}: {lines} lines")
    assert not long, long


def test_a_record_from_before_the_outlet_field_reads_as_it_ran():
    # issue 40: cases written before material.outlet_air_pressure ran with the outlet at
    # p0; read with today's default they would claim the still air's pressure
    data = Scene().to_dict()
    assert Scene.from_dict(data).material.outlet_air_pressure == "hydrostatic"
    del data["material"]["outlet_air_pressure"]
    assert Scene.from_dict(data).material.outlet_air_pressure == "ambient"

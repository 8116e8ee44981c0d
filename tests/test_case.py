# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
import json
import re
from pathlib import Path

import pytest

from hopperfoam.case import drag_table, scene_dict_text, scene_entries
from hopperfoam.layout import CASE_TEMPLATE
from hopperfoam.scene import Scene, SceneError


def strip_comments(text):
    text = re.sub(r"/\*.*?\*/", "", text, flags=re.S)
    return re.sub(r"//.*", "", text)


WALL_MODELS_DIR = CASE_TEMPLATE / "constant" / "wallModels"


def template_files():
    """The dictionaries of the template (not its scripts, not the wall and top fragments)."""
    return [p for p in CASE_TEMPLATE.rglob("*")
            if p.is_file() and p.name not in ("Allrun", "Allclean") and p.parent not in FRAGMENT_DIRS]


FRAGMENT_DIRS = (WALL_MODELS_DIR, WALL_MODELS_DIR.parent / "particleTop",
                 WALL_MODELS_DIR.parent / "particleOutlet")
"""Fragments sceneDict includes (the particle walls, top and outlet)."""


def wall_model_files():
    return sorted(WALL_MODELS_DIR.iterdir())


def fragment_files():
    return sorted(f for d in FRAGMENT_DIRS for f in d.iterdir())


def test_every_particle_top_defines_both_conditions():
    from hopperfoam.scene import PARTICLE_TOPS

    for name in PARTICLE_TOPS:
        text = (WALL_MODELS_DIR.parent / "particleTop" / name).read_text()
        assert "particleTopU" in text and "particleTopAlpha" in text, name


def test_every_particle_outlet_defines_its_condition():
    from hopperfoam.scene import PARTICLE_OUTLETS

    for name in PARTICLE_OUTLETS:
        text = (WALL_MODELS_DIR.parent / "particleOutlet" / name).read_text()
        assert "particleOutletU" in text, name


def test_every_template_variable_is_defined_by_the_scene():
    defined = {name for name, _, _ in scene_entries(Scene())} | {
        "particleWallU", "particleWallTheta", "particleTopU", "particleTopAlpha",
        "particleOutletU"}
    # OpenFOAM's own macros used in the template (none besides FOAM_CASE)
    used = set()
    for path in template_files() + fragment_files():
        text = strip_comments(path.read_text())
        names = set(re.findall(r"\$([A-Za-z_][A-Za-z0-9_]*)", text))
        local = {n for n in names if re.search(rf"^\s*{n}\s*$|^\s*{n}\s", text, re.M)}
        used |= names - local
    used -= {"FOAM_CASE"}
    assert used, "the template should take its values from sceneDict"
    assert used <= defined, f"undefined in sceneDict: {sorted(used - defined)}"


def test_every_scene_entry_is_used_by_the_template():
    text = "".join(p.read_text() for p in template_files() + fragment_files())
    unused = [n for n, _, _ in scene_entries(Scene()) if f"${n}" not in text]
    assert not unused, f"sceneDict entries no dictionary reads: {unused}"


def test_every_template_dictionary_includes_scene_dict():
    for path in template_files():
        if path.name == "fvOptions":  # it takes every sub-dictionary for an option
            assert "sceneDict\"" not in path.read_text()
            continue
        assert '#include "$FOAM_CASE/constant/sceneDict"' in path.read_text(), path


def test_scene_dict_has_computed_restitution_and_units():
    text = scene_dict_text(Scene())
    assert re.search(r"^e_eff\s+0\.816782;", text, re.M)
    assert "Chialvo-Sundaresan" in text
    for line in text.splitlines()[2:]:
        if line.strip() and not line.startswith(("#include", "//")):
            assert "//" in line, f"entry without a comment/unit: {line}"


def test_drag_none_is_an_empty_table():
    assert drag_table("none") == "()"
    assert "GidaspowErgunWenYu" in drag_table("GidaspowErgunWenYu")


def test_fill_height_follows_geometry():
    s = Scene().with_overrides(geometry={"alpha_deg": 60})
    entries = {n: v for n, v, _ in scene_entries(s)}
    assert float(entries["fillHeight"]) == pytest.approx(
        s.geometry.hopper_height_m + s.geometry.fill_head_m, rel=1e-5)


def test_each_wall_model_defines_both_conditions():
    from hopperfoam.scene import WALL_MODELS

    assert sorted(p.name for p in wall_model_files()) == sorted(WALL_MODELS)
    for path in wall_model_files():
        text = strip_comments(path.read_text())
        for name in ("particleWallU", "particleWallTheta"):
            assert re.search(rf"^{name}\s*$", text, re.M), f"{path.name} lacks {name}"


def test_scene_dict_includes_the_chosen_wall_model():
    for model in ("JohnsonJackson", "partialSlip"):
        text = scene_dict_text(Scene().with_overrides(granular={"wall_model": model}))
        assert f'#include "$FOAM_CASE/constant/wallModels/{model}"' in text


def test_convection_schemes_reach_fv_schemes_and_a_bad_name_is_refused():
    """numerics.convection picks the alpha and U schemes the template's fvSchemes uses."""
    from hopperfoam.scene import CONVECTION_SCHEMES, SceneError

    for name, (alpha, U) in CONVECTION_SCHEMES.items():
        text = scene_dict_text(Scene().with_overrides(numerics={"convection": name}))
        assert f"divAlpha {alpha};" in " ".join(text.split())
        assert f"divU {U};" in " ".join(text.split())
    schemes = (CASE_TEMPLATE / "system" / "fvSchemes").read_text()
    assert '"div\\(phi,alpha.*\\)"            $divAlpha;' in schemes
    assert '"div\\(phi.*,U.*\\)"              $divU;' in schemes
    with pytest.raises(SceneError, match="convection = 'centred'"):
        Scene().with_overrides(numerics={"convection": "centred"})


def test_the_layouts_function_objects_are_the_templates():
    """layout.py names the function objects the case template defines."""
    import re

    from hopperfoam import layout
    from hopperfoam.layout import CASE_TEMPLATE

    text = (CASE_TEMPLATE / "system" / "controlDict").read_text()
    defined = set(re.findall(r"^    (\w+)\s*\n    \{", text, re.M))
    assert set(layout.FUNCTION_OBJECTS) == defined


@pytest.mark.parametrize("out, message", [
    ("", "that is the current folder"),
    (".", "that is the current folder"),
    ("/", "that is the filesystem root"),
    ("~", "that is your home folder"),
    ("a b/c", "has whitespace, which OpenFOAM cannot take in a case path"),
])
def test_a_case_folder_of_its_own_without_spaces(tmp_path, monkeypatch, capsys, out, message):
    # issue 28 items 5-6: --out "" wrote the case into the current folder, --out /
    # left lock files in /, a space failed deep in gmshToFoam
    from hopperfoam.cli import main

    monkeypatch.chdir(tmp_path)
    assert main(["case", "--level", "smoke", "--out", out]) == 2
    assert message in capsys.readouterr().err
    assert list(tmp_path.iterdir()) == []
    assert not list(Path("/").glob(".*.lock"))


def test_a_folder_holding_a_case_written_in_part_is_named_so(tmp_path):
    from hopperfoam import case
    from hopperfoam.scene import Scene

    scene = Scene().with_overrides(numerics={"level": "smoke"})
    (tmp_path / "c").mkdir()
    (tmp_path / "c" / "scene.json").write_text(json.dumps(scene.to_dict()))
    with pytest.raises(FileExistsError, match="written only in part: it has no mesh"):
        case.write(scene, tmp_path / "c")


def test_sn_grad_auto_leaves_out_the_correction_only_on_an_orthogonal_mesh():
    from hopperfoam.case import sn_grad_scheme

    auto = Scene().with_overrides(numerics={"sn_grad": "auto"})
    assert sn_grad_scheme(auto, 0.0) == "uncorrected"     # the flat silo's blocks
    assert sn_grad_scheme(auto, 28.7) == "corrected"      # a 30 deg cone
    assert sn_grad_scheme(auto, None) == "corrected"      # no mesh yet: the safe side
    kept = Scene().with_overrides(numerics={"sn_grad": "corrected"})
    assert sn_grad_scheme(kept, 0.0) == "corrected"      # asked for: kept
    entries = {n: v for n, v, _ in scene_entries(auto, 0.0)}
    assert entries["snGradScheme"] == "uncorrected"
    gauss = Scene().with_overrides(numerics={"gradient": "Gauss", "theta_rel_tol": 0.01})
    entries = {n: v for n, v, _ in scene_entries(gauss)}
    assert entries["gradScheme"] == "Gauss linear" and entries["thetaRelTol"] == "0.01"


@pytest.mark.parametrize("field, value, named", [
    ("gradient", "fourthOrder", "gradient = 'fourthOrder'"),
    ("sn_grad", "limited", "sn_grad = 'limited'"),
    ("theta_rel_tol", 1.0, "theta_rel_tol = 1"),
])
def test_a_bad_numerics_choice_is_named(field, value, named):
    with pytest.raises(SceneError, match=named):
        Scene().with_overrides(numerics={field: value})


def test_scene_dict_carries_the_shapes_momentum_formulation():
    def face(scene):
        return {n: v for n, v, _ in scene_entries(scene)}["faceMomentum"]

    assert face(Scene()) == "yes"  # the cone: faceMomentum
    for shape in ("wedge", "pyramid"):  # the plane shapes: the cell-centred momentum
        assert face(Scene().with_overrides(geometry={"shape": shape})) == "no"
    assert face(Scene().with_overrides(geometry={"shape": "wedge"},
                                       numerics={"face_momentum": True})) == "yes"


def test_the_outlet_pressure_is_the_still_airs():
    # issue 40: with the outlet at the top's pressure the air's weight drove it down
    # through a bed at rest at 3e-4 m/s
    from hopperfoam.case import outlet_pressure_Pa, scene_dict_text
    from hopperfoam.scene import compose

    ambient, _ = compose(sets={"material": {"outlet_air_pressure": "ambient"}})
    assert outlet_pressure_Pa(ambient) == ambient.material.p_Pa
    still, _ = compose()  # the default
    rise = still.geometry.top_height_m + still.geometry.tube_length_m
    assert outlet_pressure_Pa(still) - still.material.p_Pa == pytest.approx(
        still.material.air_rho_kg_m3 * 9.81 * rise)
    assert "pOutlet" in scene_dict_text(still)

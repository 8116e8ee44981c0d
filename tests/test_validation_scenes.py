# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""The validation scripts' cases: the scene each builds through scene.compose
(issue 19: no CLI strings), with the 6 significant digits their scenes always had."""

import importlib.util
import sys

from hopperfoam import stability
from hopperfoam.layout import REPO


def _load(name):
    spec = importlib.util.spec_from_file_location(name, REPO / "validation" / f"{name}.py")
    mod = importlib.util.module_from_spec(spec)
    sys.modules[name] = mod  # dataclasses look their module up
    spec.loader.exec_module(mod)
    return mod


cell_step_cost = _load("cell_step_cost")
error_vs_runtime = _load("error_vs_runtime")
models = _load("models")
sensitivity = _load("sensitivity")


def test_cell_step_cost_meshes_are_short_runs_from_the_fill(tmp_path):
    sets = stability.common_sets(0.15)
    for name in cell_step_cost.MESHES:
        c = cell_step_cost.case_of(tmp_path, name, 0.15)
        assert c.path == cell_step_cost.case_dir(tmp_path, name)
        assert c.log == c.path.with_name(c.path.name + ".log")
        assert c.job.from_fill
        s = c.job.scene
        assert s.geometry.alpha_deg == 90.0
        assert {k: getattr(s.run, k) for k in sets["run"]} == sets["run"]
    s = cell_step_cost.case_of(tmp_path, "fine05_Rs16", 0.15).job.scene
    assert (s.numerics.level, s.numerics.max_cell_over_Rs) == ("fine05", 0.0625)
    assert cell_step_cost.case_of(tmp_path, "coarse", 0.15).job.scene.numerics.level == "coarse"


def test_error_vs_runtime_rungs_and_an_override_of_every_rung(tmp_path):
    c = error_vs_runtime.case_of(tmp_path, 30.0, "fine07", 0.3,
                                 {"numerics": {"max_co": 0.2}, "granular": {"drag": "none"}})
    assert c.path == tmp_path / "alpha30_fine07_co0.3"
    n = c.job.scene.numerics
    assert (n.level, n.max_co, n.max_alpha_co) == \
        ("fine07", 0.2, 0.3)  # the override wins over the rung's own
    assert c.job.scene.granular.drag == "none"
    assert error_vs_runtime.case_of(tmp_path, 30.0, "medium", 0.15).job.scene \
        .numerics.level == "medium"


def test_models_sets_are_their_granular_fields(tmp_path):
    s = models.case_of(tmp_path, 30.0, "v1912", "coarse").job.scene
    assert s.granular.kinetic_theory == "kineticTheory" and s.granular.theta_conduction is False
    assert s.numerics.level == "coarse"
    assert models.case_of(tmp_path, 90.0, "project", "coarse").path \
        == tmp_path / "alpha90_project_coarse"


def test_sensitivity_values_keep_six_significant_digits(tmp_path):
    values = {"Fr0_Pa": 0.0062951234567, "phi_min": 0.5}
    c = sensitivity.case_of(tmp_path, "Fr0_Pa lo", values, 60.0, "fine", tmp_path / "sweep")
    g = c.job.scene.granular
    assert (g.Fr0_Pa, g.phi_min) == (0.00629512, 0.5)
    assert c.job.parameters["granular.Fr0_Pa"]["source"] == "--set"


shapes = _load("shapes")


def test_shapes_selects_cases_by_pattern_and_overrides_every_one(tmp_path):
    scenes = shapes.runs([3, 4], "fine", "coarse")
    cases = shapes.selected_cases(tmp_path, scenes, {"numerics": {"face_momentum": False}},
                                  ["c4_plane", "c3_*walls"])
    names = [c.path.name for c in cases]
    assert names == ["c4_plane", "c3_Do15mm_walls", "c3_Do20mm_walls", "c3_Do25mm_walls",
                     "c3_Do30mm_walls"]
    assert all(c.job.scene.numerics.face_momentum is False for c in cases)
    walls = cases[1].job.scene
    assert walls.geometry.front_back_walls and walls.geometry.shape == "wedge"
    # the case's own fields stay: the override only adds
    assert walls.numerics.level == "fine" and walls.material.d_p_m == 0.00186
    every = shapes.selected_cases(tmp_path, scenes, {}, ["*"])
    assert len(every) == len(scenes)
    # without an override the plane shapes take their own formulation (cell-centred)
    assert every[0].job.scene.numerics.face_momentum is False


def test_shapes_fixed_window_is_w_per_depth_over_the_window_with_its_batch_error(tmp_path):
    import json

    import numpy as np

    from hopperfoam.layout import SCENE_JSON
    from hopperfoam.scene import compose

    scene, _ = compose(sets={"geometry": {"shape": "wedge", "depth_m": 0.02}})
    (tmp_path / SCENE_JSON).write_text(json.dumps(scene.to_dict()))
    t = np.linspace(0.0, 0.5, 501)
    W = np.where(t < 0.2, 0.0, 0.1) + np.where((t > 0.3), 5.0, 0.0)  # only 0.2-0.3 s counts
    W[(t >= 0.2) & (t <= 0.3)] += 0.01 * np.sin(np.linspace(0, 40, ((t >= 0.2) & (t <= 0.3)).sum()))
    np.savetxt(tmp_path / "W_t.csv", np.c_[t, W, np.cumsum(W) * 1e-3], delimiter=",",
               header="t_s,W_kg_s,discharged_kg", comments="")
    mean, err = shapes.fixed_window(tmp_path)
    assert abs(mean - 0.1 / 0.02) < 0.05  # per unit depth (1 %), the noise averaged out
    assert 0 < err < 0.1

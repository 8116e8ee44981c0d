# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""validation/model_form.py: the variants it runs and the table it makes (fake results)."""

import importlib.util
import json
import math

import pytest

from hopperfoam.layout import REPO
from hopperfoam.results import RESULTS_JSON

spec = importlib.util.spec_from_file_location("model_form", REPO / "validation" / "model_form.py")
model_form = importlib.util.module_from_spec(spec)
spec.loader.exec_module(model_form)


def test_each_variant_is_a_valid_scene_that_changes_what_it_says(tmp_path):
    scenes = {}
    for v in model_form.VARIANTS:
        scene = model_form.case_of(tmp_path, v, 30.0, "coarse").job.scene
        assert (scene.geometry.alpha_deg, scene.numerics.level) == (30.0, "coarse")
        scenes[v] = scene.granular
    before = scenes["before"]
    assert (before.wall_model, before.wall_friction_angle_deg, before.mean_free_path_max_d,
            before.max_nut_m2_s) == ("JohnsonJacksonBalance", 0.0, 0.0, 1.0)
    assert scenes["JJ wall"].wall_friction_angle_deg == 15.3
    assert scenes["JJ wall"].wall_model == "JohnsonJackson"
    assert scenes["dilute"].mean_free_path_max_d == 10.0
    assert scenes["cap 10"].max_nut_m2_s == 10.0
    assert scenes["all + conduction"].theta_conduction is True
    assert scenes["all, mu(I)"].frictional_viscosity == "muI"
    # a variant's folder is its own
    assert len({model_form.case_of(tmp_path, v, 30.0, "coarse").path for v in model_form.VARIANTS}) \
        == len(model_form.VARIANTS)


def test_the_table_takes_each_variants_own_flat_silo(tmp_path):
    W = {("before", 90.0): 160.0, ("before", 30.0): 96.0, ("before", 60.0): 150.0,
         ("before", 10.0): 70.0}
    for (v, a), w in W.items():
        p = model_form.case_of(tmp_path, v, a, "coarse").path
        p.mkdir(parents=True)
        (p / RESULTS_JSON).write_text(json.dumps({
            "W_g_s": w, "W_err_g_s": 1.0, "steady": a != 10.0, "retries": [],
            "U_particles_max_m_s": 5.0, "cells": 600, "cpu_time_s": 60.0,
            "viscosity_cap": {"max_nut_m2_s": 1.0, "capped_fraction": 0.5,
                              "capped_speed_median_m_s": 0.004, "free_speed_median_m_s": 0.04}}))
    rows = model_form.rows_of(tmp_path, "coarse", ["before"])
    by = {r["alpha_deg"]: r for r in rows}
    assert by[30.0]["W_over_W90"] == pytest.approx(0.6)
    assert by[90.0]["W_over_W90_err"] == 0.0
    assert by[30.0]["W_over_W90_err"] == pytest.approx(0.6 * math.hypot(1 / 96, 1 / 160))
    out = tmp_path / "mf.csv"
    model_form.write(rows, out, "cmd", "coarse", tmp_path)
    md = out.with_suffix(".md").read_text()
    assert "0.600 +- 0.007" in md and "(not steady)" in md
    assert "| before | 90 | 1 | 50 % | 4.00 | 40.0 |" in md

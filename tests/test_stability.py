# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""The stability suite's cases are valid scenes that change what they say."""

import pytest

from hopperfoam import stability
from hopperfoam.scene import Scene


def scene_of(case, extra=None):
    return stability.scene_of(case, "smoke", 1.0, extra or {})[0]


@pytest.mark.parametrize("case", stability.CASES, ids=stability.NAMES)
def test_each_case_is_a_valid_scene(case):
    s = scene_of(case)
    assert s.geometry.alpha_deg == case.alpha_deg
    assert s.run.crash_retries == 0 and not s.run.stop_when_steady
    rec = scene_of(case, stability.RECOMMENDED)
    assert rec.numerics.max_co == 0.15 and rec.run.crash_retries == 2


def test_the_cases_change_what_they_describe():
    by = {c.name: scene_of(c) for c in stability.CASES}
    base = Scene()
    assert by["phi0_062"].granular.phi_0 == 0.62 and by["phi0_062"].run.fill == "homogeneous"
    assert by["deltamin_0005"].granular.alpha_delta_min == 0.005
    assert by["courant_x2"].numerics.max_co == 2 * base.numerics.max_co
    assert by["R_5d"].geometry.R_m == 5 * base.material.d_p_m
    assert by["R_15mm"].geometry.R_m == 0.015
    alt = by["seed_alt_30"].granular
    assert (alt.phi_min, alt.phi_max, alt.specularity) == (0.57, 0.62, 0.2)


def test_the_wall_and_dilute_cases_of_issue_16():
    by = {c.name: scene_of(c) for c in stability.CASES}
    assert by["smooth_wall_20"].granular.wall_friction_angle_deg == 0
    assert by["smooth_wall_20"].granular.specularity == 0.01
    assert by["rough_wall_10"].granular.wall_friction_angle_deg == 17.7
    assert by["no_drag_30"].granular.drag == "none"
    # the small orifice runs on its own, finer level: 2.5 d smoke cells would
    # leave 2 cells across R = 5 mm
    case = next(c for c in stability.CASES if c.name == "R_5d")
    assert case.level == "fine" and scene_of(case).h0_m == 1e-3
    assert "not steady" in stability.STABLE

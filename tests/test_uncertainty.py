# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""The error columns (tools/hopperfoam/uncertainty.py): which ladder rows belong to
a scene's model, the GCI of its level, the neighbours' GCI between ladder angles,
and the wall-friction band."""

import math

import pytest

from hopperfoam import convergence, uncertainty
from hopperfoam.scene import LEVELS, compose


def scene(alpha=30.0, level="fine", sets=None):
    """A scene of the stored ladders' model: the defaults they were named against
    (uncertainty.ID_REFERENCE), with ``sets`` over them."""
    from hopperfoam.scene import merged

    return compose(options={"geometry": {"alpha_deg": alpha}, "numerics": {"level": level}},
                   sets=merged(uncertainty.ID_REFERENCE, sets or {}))[0]


def ladder_rows(alpha, W_by_level, model="default", err=0.1):
    return [{"alpha_deg": f"{alpha:g}", "level": lv, "h_d": f"{LEVELS[lv]:.6g}",
             "W_g_s": f"{W}", "W_err_g_s": f"{err}", "model": model}
            for lv, W in W_by_level.items()]


def test_model_id_ignores_angle_level_and_run_control_only():
    assert uncertainty.model_id(scene()) == "default"
    assert uncertainty.model_id(scene(alpha=60, level="coarse")) == "default"
    assert uncertainty.model_id(scene(sets={"run": {"end_time_s": 2.0}})) == "default"
    a = uncertainty.model_id(scene(sets={"granular": {"theta_model": "transport",
                                                      "theta_conduction": False}}))
    assert a == "granular.theta_conduction=False granular.theta_model=transport"
    assert uncertainty.model_id(scene(sets={"numerics": {"growth": 1.07}})) != "default"


def test_gci_of_the_level_from_its_own_triplet():
    W = {"coarse": 150.0, "medium": 146.0, "fine": 144.0, "fine07": 143.0}
    rows = ladder_rows(30, W)
    got = uncertainty.numerical_uncertainty(scene(30, "fine"), rows)
    want = convergence.triplet((LEVELS["fine"], LEVELS["medium"], LEVELS["coarse"]),
                               (144.0, 146.0, 150.0))
    assert got.verdict == "converging"
    assert got.gci_rel == pytest.approx(want.gci_fine, rel=1e-3)
    finer = uncertainty.numerical_uncertainty(scene(30, "fine07"), rows)
    assert finer.gci_rel < got.gci_rel
    # the two coarsest levels have no triplet of their own
    assert "no ladder of three levels" in uncertainty.numerical_uncertainty(
        scene(30, "medium"), rows).verdict


def test_no_gci_for_a_diverging_ladder_or_another_model():
    rows = ladder_rows(30, {"coarse": 171.0, "medium": 162.2, "fine": 152.7})  # issue 26
    n = uncertainty.numerical_uncertainty(scene(30, "fine"), rows)
    assert math.isnan(n.gci_rel) and "not converging" in n.verdict
    other = ladder_rows(30, {"coarse": 150.0, "medium": 146.0, "fine": 144.0}, model="x=1")
    n = uncertainty.numerical_uncertainty(scene(30, "fine"), other)
    assert math.isnan(n.gci_rel) and "no ladder of this model" in n.verdict


def test_between_ladder_angles_the_larger_neighbour():
    rows = (ladder_rows(30, {"coarse": 150.0, "medium": 146.0, "fine": 144.0})
            + ladder_rows(60, {"coarse": 140.0, "medium": 134.0, "fine": 131.0}))
    g30 = uncertainty.numerical_uncertainty(scene(30), rows).gci_rel
    g60 = uncertainty.numerical_uncertainty(scene(60), rows).gci_rel
    assert uncertainty.numerical_uncertainty(scene(40), rows).gci_rel == max(g30, g60)
    assert "outside" in uncertainty.numerical_uncertainty(scene(20), rows).verdict


def test_wall_band_of_the_same_model_angle_and_level():
    rows = [{"alpha_deg": "30", "level": "fine", "model": "default",
             "W_15_3_g_s": "150.0", "W_17_7_g_s": "147.5"}]
    band, why = uncertainty.wall_band_g_s(scene(30), rows)
    assert band == pytest.approx(-2.5) and why == "measured"
    # the band's model leaves the wall friction out: a 17.7 deg scene finds it too
    s177 = scene(30, sets={"granular": {"wall_friction_angle_deg": 17.7}})
    assert uncertainty.wall_band_g_s(s177, rows)[0] == pytest.approx(-2.5)
    assert math.isnan(uncertainty.wall_band_g_s(scene(30, "coarse"), rows)[0])


def test_no_gci_where_the_steps_are_within_the_statistical_errors():
    """Issue 26's 10 deg rungs: 184.8 +- 14.2, 205.3 +- 3.2, 211.7 +- 3.4 g/s formally
    converge (e21/e32 = 0.31), but the last step is within twice its error."""
    rows = ladder_rows(10, {"coarse": 184.8, "medium": 205.3, "fine": 211.7}, err=3.4)
    n = uncertainty.numerical_uncertainty(scene(10, "fine"), rows)
    assert math.isnan(n.gci_rel) and "not resolved" in n.verdict
    rows = ladder_rows(10, {"coarse": 184.8, "medium": 205.3, "fine": 211.7}, err=0.5)
    assert uncertainty.numerical_uncertainty(scene(10, "fine"), rows).verdict == "converging"


def test_a_models_ladder_is_found_in_whichever_ladder_file_holds_it(tmp_path, monkeypatch):
    import csv

    def write(name, rows):
        with (tmp_path / name).open("w", newline="") as fh:
            w = csv.DictWriter(fh, fieldnames=list(rows[0]))
            w.writeheader()
            w.writerows(rows)

    wedge = scene(90, "fine", {"geometry": {"shape": "wedge"}})
    model = uncertainty.model_id(wedge)
    assert model == "geometry.shape=wedge numerics.face_momentum=False"  # its own formulation
    W = {"coarse": 163.3, "medium": 155.9, "fine": 150.9}
    write("grid_convergence.csv", ladder_rows(90, {"coarse": 150.0, "medium": 146.0,
                                                    "fine": 144.0}))
    write("grid_wedge.csv", ladder_rows(90, W, model=model))
    # a later file repeating a model, angle and level is not read twice
    write("grid_zz.csv", ladder_rows(90, {"fine": 999.0}, model=model))
    monkeypatch.setattr(uncertainty, "LADDER_CSV", tmp_path / "grid_convergence.csv")
    rows = uncertainty.ladder_rows()
    assert len(rows) == 6
    got = uncertainty.numerical_uncertainty(wedge)
    want = convergence.triplet((LEVELS["fine"], LEVELS["medium"], LEVELS["coarse"]),
                               (150.9, 155.9, 163.3))
    assert got.verdict == "converging" and got.gci_rel == pytest.approx(want.gci_fine, rel=1e-4)
    cone = uncertainty.numerical_uncertainty(scene(90, "fine"))
    assert cone.gci_rel != got.gci_rel  # the default model keeps its own ladder


def test_a_scene_at_a_changed_default_finds_no_ladder_of_the_old_one():
    # issue 40: the outlet's default moved to the still air's pressure; the stored
    # ladders were made at p0 and must not lend it their GCI
    today = compose(options={"geometry": {"alpha_deg": 90.0}})[0]
    assert uncertainty.model_id(today) == "material.outlet_air_pressure=hydrostatic"
    assert uncertainty.model_id(scene(90.0)) == "default"

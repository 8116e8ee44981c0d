# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""validation/sensitivity.py: the sets it runs and the table it makes (fake results)."""

import importlib.util
import json
import math

import pytest

from hopperfoam.layout import REPO
from hopperfoam.results import RESULTS_JSON

spec = importlib.util.spec_from_file_location("sensitivity", REPO / "validation" / "sensitivity.py")
sensitivity = importlib.util.module_from_spec(spec)
spec.loader.exec_module(sensitivity)


def test_an_end_the_calibration_chose_is_not_run_twice():
    sets = sensitivity.sets_of({"phi_min": 0.50, "specularity": 0.2})
    assert set(sets) == {"calibrated", "phi_min hi", "specularity lo", "specularity hi"}
    assert sets["phi_min hi"] == {"phi_min": 0.57, "specularity": 0.2}


def test_ratios_and_changes_come_from_each_sets_own_flat_silo(tmp_path):
    sets = sensitivity.sets_of({"phi_min": 0.50})
    W = {("calibrated", 90.0): 130.0, ("calibrated", 60.0): 117.0, ("calibrated", 30.0): 143.0,
         ("phi_min hi", 90.0): 120.0, ("phi_min hi", 60.0): 114.0, ("phi_min hi", 30.0): 120.0}
    for (label, a), w in W.items():
        c = sensitivity.case_of(tmp_path / "s", label, sets[label], a, "fine", tmp_path / "sweep")
        c.path.mkdir(parents=True)
        (c.path / RESULTS_JSON).write_text(json.dumps({"W_g_s": w, "W_err_g_s": 1.0}))
    # the calibrated set's cases are the sweep's
    assert (tmp_path / "sweep" / "alpha60_fine" / RESULTS_JSON).exists()
    rows = {(r["set"], r["alpha_deg"]): r for r in
            sensitivity.rows_of(sets, tmp_path / "s", "fine", tmp_path / "sweep")}
    assert rows["calibrated", 60.0]["W_over_W90"] == pytest.approx(0.9)
    assert rows["phi_min hi", 60.0]["W_over_W90"] == pytest.approx(0.95)
    assert rows["phi_min hi", 60.0]["change_vs_calibrated"] == pytest.approx(0.05)
    assert rows["phi_min hi", 30.0]["change_vs_calibrated"] == pytest.approx(1.0 - 1.1)
    assert rows["phi_min hi", 90.0]["W_over_W90_err"] == 0.0
    assert math.isclose(rows["calibrated", 30.0]["W_over_W90_err"],
                        1.1 * math.hypot(1 / 143, 1 / 130))
    sensitivity.plot(list(rows.values()), tmp_path / "sensitivity.png", "fine")
    assert (tmp_path / "sensitivity.png").stat().st_size > 10_000


def test_a_run_at_another_level_is_another_case(tmp_path):
    values = {"phi_min": 0.57}
    cases = [sensitivity.case_of(tmp_path, "phi_min hi", values, 30.0, level, tmp_path / "sweep")
             for level in ("medium", "fine")]
    assert cases[0].path != cases[1].path

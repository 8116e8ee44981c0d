# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""validation/wall_band.py: the band from a fake work folder, and that
hopperfoam.uncertainty finds it for the scene at either end of the band."""

import csv
import importlib.util
import json
import math

import pytest

from hopperfoam import uncertainty
from hopperfoam.layout import REPO, RESULTS_JSON

spec = importlib.util.spec_from_file_location("wall_band", REPO / "validation" / "wall_band.py")
wall_band = importlib.util.module_from_spec(spec)
spec.loader.exec_module(wall_band)


def finished(work, alpha, key, W):
    case = work / wall_band.name(alpha, key)
    case.mkdir(parents=True)
    (case / RESULTS_JSON).write_text(json.dumps({"W_g_s": W, "W_err_g_s": 0.1}))


def test_band_rows_and_their_use(tmp_path):
    work = tmp_path / "runs"
    finished(work, 90, "W_15_3", 136.0)
    finished(work, 90, "W_17_7", 137.0)
    finished(work, 30, "W_15_3", 150.0)  # the 17.7 deg end not run
    rows = wall_band.rows_of([90, 30], "fine", work, {})
    assert rows[0]["band_g_s"] == pytest.approx(1.0) and rows[0]["status"] == "done"
    assert rows[0]["model"] == "material.outlet_air_pressure=hydrostatic"  # today's defaults
    assert math.isnan(rows[1]["band_g_s"]) and rows[1]["status"] == "not finished"
    out = tmp_path / "wall_band.csv"
    wall_band.write(rows, out, "test")
    with out.open() as fh:
        read = list(csv.DictReader(fh))
    scene, _ = wall_band.scene_of(90, "fine", 17.7, {})
    assert uncertainty.wall_band_g_s(scene, read) == (pytest.approx(1.0), "measured")
    scene30, _ = wall_band.scene_of(30, "fine", 15.3, {})
    assert math.isnan(uncertainty.wall_band_g_s(scene30, read)[0])

# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""validation/spread.py: the level change, the wall's spread and the band (fake tables)."""

import csv
import importlib.util
import math

import pytest

from hopperfoam.layout import REPO

spec = importlib.util.spec_from_file_location("spread", REPO / "validation" / "spread.py")
spread = importlib.util.module_from_spec(spec)
spec.loader.exec_module(spread)


def table(path, ratios, status=None):
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, ["alpha_deg", "status", "W_over_W90", "W_over_W90_err",
                               "brown_richards_ratio", "flow_regime"])
        w.writeheader()
        for a, r in ratios.items():
            w.writerow({"alpha_deg": a, "status": (status or {}).get(a, "done"), "W_over_W90": r,
                        "W_over_W90_err": 0.01, "brown_richards_ratio": 1.1,
                        "flow_regime": "mass flow"})
    return path


def test_the_band_is_the_fine_ratio_plus_the_spread_at_medium(tmp_path):
    fine = spread.read(table(tmp_path / "f.csv", {30: 0.91, 60: 0.92, 90: 1.0}))
    medium = spread.read(table(tmp_path / "m.csv", {30: 0.90, 60: 0.90, 90: 1.0}))
    # the smooth wall raises 30 deg, lowers 60 deg; its 10 deg run failed
    smooth = spread.read(table(tmp_path / "s.csv", {30: 1.17, 60: 0.85, 90: 1.0, 10: 2.0},
                               status={10: "failed"}))
    rows = {r["alpha_deg"]: r for r in spread.spread(fine, medium, smooth)}
    assert set(rows) == {30.0, 60.0, 90.0}  # the fine table's angles
    r30, r60 = rows[30.0], rows[60.0]
    assert r30["level_change"] == pytest.approx(0.01)
    assert r30["wall_spread"] == pytest.approx(0.27)
    assert (r30["band_lo"], r30["band_hi"]) == (pytest.approx(0.91), pytest.approx(1.18))
    assert (r60["band_lo"], r60["band_hi"]) == (pytest.approx(0.87), pytest.approx(0.92))
    assert rows[90.0]["wall_spread"] == 0.0
    assert math.isnan(r30["smooth_fine"])  # not run at fine


def test_the_smooth_wall_at_fine_is_reported_where_run(tmp_path):
    t = {30: 0.91, 90: 1.0}
    fine, medium = (spread.read(table(tmp_path / n, t)) for n in ("f.csv", "m.csv"))
    smooth = spread.read(table(tmp_path / "s.csv", {30: 1.17, 90: 1.0}))
    smooth_fine = spread.read(table(tmp_path / "sf.csv", {30: 1.12, 90: 1.0}))
    rows = spread.spread(fine, medium, smooth, smooth_fine)
    assert rows[0]["smooth_fine"] == pytest.approx(1.12)
    spread.write(rows, tmp_path / "out.csv", "test")
    md = (tmp_path / "out.md").read_text()
    assert "1.120 +- 0.010" in md and "nan" not in md


def test_an_angle_missing_at_medium_has_no_band(tmp_path):
    fine = spread.read(table(tmp_path / "f.csv", {30: 0.91, 90: 1.0}))
    medium = spread.read(table(tmp_path / "m.csv", {90: 1.0}))
    smooth = spread.read(table(tmp_path / "s.csv", {30: 1.1, 90: 1.0}))
    r30 = spread.spread(fine, medium, smooth)[0]
    assert math.isnan(r30["band_lo"]) and math.isnan(r30["level_change"])
    spread.write(spread.spread(fine, medium, smooth), tmp_path / "out.csv", "test")
    md = (tmp_path / "out.md").read_text()
    assert "| 30 |" in md and "no run" in md and "nan" not in md

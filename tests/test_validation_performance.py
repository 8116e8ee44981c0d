# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""validation/performance.py: its levers are valid scenes, the stop-rule replay
and the table (fake runs)."""

import importlib.util
import json
import math
import sys
from pathlib import Path

import numpy as np

from hopperfoam.layout import REPO
from hopperfoam.results import RESULTS_JSON
from hopperfoam.scene import Scene, compose

spec = importlib.util.spec_from_file_location("performance", REPO / "validation" / "performance.py")
performance = importlib.util.module_from_spec(spec)
sys.modules["performance"] = performance  # its dataclasses look their module up
spec.loader.exec_module(performance)


def test_each_lever_is_a_valid_scene_that_changes_what_it_says(tmp_path):
    """A lever changes the scene, or else the environment (the allocator)."""
    base = performance.case_of(tmp_path, performance.BASELINE, 30.0)
    assert base.job.scene == compose(options={"geometry": {"alpha_deg": 30.0},
                                              "numerics": {"level": performance.LEVEL}})[0]
    assert base.path == performance.case_dir(tmp_path, "baseline", 30.0)
    for lever in performance.LEVERS:
        c = performance.case_of(tmp_path, lever, 30.0)
        assert c.path == performance.case_dir(tmp_path, lever.name, 30.0)
        assert c.env == dict(lever.env)
        assert (c.job.scene != base.job.scene or lever.env != performance.BASELINE.env), lever.name
        if lever.start_from:
            assert c.job.scene.run.start_from == str(
                Path(lever.start_from.format(alpha=30.0, work=tmp_path)).resolve())
    assert dict(performance.BASELINE.env) == {"HOPPERFOAM_ALLOCATOR": "glibc"}


def _fake_case(path, W_of_t, cpu_s=100.0, dt=1e-3, t_end=3.0):
    path.mkdir(parents=True)
    (path / "scene.json").write_text(json.dumps(Scene().to_dict()))
    t = np.arange(dt, t_end + dt / 2, dt)
    W = W_of_t(t)
    np.savetxt(path / "W_t.csv", np.c_[t, W, np.cumsum(W) * dt], delimiter=",",
               header="t_s,W_kg_s,discharged_kg", comments="")
    (path / RESULTS_JSON).write_text(json.dumps(
        {"alpha_deg": 90.0, "R_m": 0.01, "cells": 1000, "time_steps": t.size, "sim_time_s": t_end,
         "cpu_time_s": cpu_s, "wall_time_s": cpu_s, "W_g_s": 1e3 * float(W[t > 1.2].mean()),
         "W_err_g_s": 0.1}))


def test_the_replayed_stop_rule_stops_earlier_on_a_steady_rate_and_costs_less(tmp_path):
    rng = np.random.default_rng(0)
    for a in performance.ALPHAS:
        _fake_case(performance.case_dir(tmp_path, "baseline", a),
                   lambda t: 0.14 + 0.0005 * rng.normal(size=t.size))
    rows = performance.rows_of(tmp_path, [])
    replayed = [r for r in rows if r["lever"] == "stop_0.5s"]
    assert len(replayed) == len(performance.ALPHAS)
    for r in replayed:
        assert r["status"] == "done" and r["sim_time_s"] < 3.0
        assert r["cpu_ratio"] > 1.5 and abs(r["dW_sigma"]) < 3
    # a lever that did not run is a row that says so, not a number
    tube = performance.rows_of(tmp_path, list(performance.LEVERS))
    assert all(r["status"] == "failed" and math.isnan(r["cpu_ratio"])
               for r in tube if r["lever"] == "tube10mm")
    performance.write(tube, list(performance.LEVERS), tmp_path / "perf.csv", "cmd")
    md = (tmp_path / "perf.md").read_text()
    assert "| tube10mm | 10 | failed or not run |" in md and "stop_0.5s" in md
    assert all(r["source_cpu_s"] == 0.0 for r in rows if r["lever"] == "baseline")


def test_two_sweeps_compared_angle_by_angle(tmp_path):
    for folder, W, cpu in (("base", 0.1386, 180.0), ("new", 0.1387, 90.0)):
        _fake_case(tmp_path / folder / "alpha90_fine", lambda t, W=W: W + 0 * t, cpu_s=cpu)
    rows = performance.compare_sweeps(tmp_path / "base", tmp_path / "new", tmp_path / "c.csv", "cmd")
    assert len(rows) == 1 and rows[0]["cpu_ratio"] == 2.0
    assert rows[0]["dW_sigma"] > 0
    assert "Total CPU 90 s against 180 s (2.00x)" in (tmp_path / "c.md").read_text()

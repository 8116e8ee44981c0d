# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""validation/stop_rule.py and validation/paired_levers.py: the replayed stop and
the paired difference, on synthetic W(t) series."""

import importlib.util
import sys

import numpy as np

from hopperfoam.layout import REPO


def _load(name):
    spec = importlib.util.spec_from_file_location(name, REPO / "validation" / f"{name}.py")
    mod = importlib.util.module_from_spec(spec)
    sys.modules[name] = mod  # (its dataclasses look their module up)
    spec.loader.exec_module(mod)
    return mod


stop_rule = _load("stop_rule")
paired = _load("paired_levers")


def series(T=2.0, dt=2e-4, W=0.136, noise=0.002, tau=0.15, seed=1):
    """A start-up (W rising over tau) and then W with white noise, one row a step."""
    rng = np.random.default_rng(seed)
    t = np.arange(dt, T, dt)
    return t, W * (1 - np.exp(-t / tau)) + noise * rng.standard_normal(t.size)


def test_a_target_error_rule_stops_early_and_near_the_whole_runs_W():
    t, W = series()
    n, w = stop_rule.replay(t, W, stop_rule.Rule("0.3 s, 0.5 %", 0.3, 0.005), 0.01)
    assert w is not None and n < 0.8 * len(t)
    assert abs(w.W_kg_s - 0.136) < 0.005 * 0.136


def test_a_rule_the_series_cannot_meet_is_not_reached():
    t, W = series(T=1.0, noise=0.05)
    n, w = stop_rule.replay(t, W, stop_rule.Rule("0.5 s, 0.05 %", 0.5, 0.0005), 0.01)
    assert w is None and n == len(t)


def test_the_paired_difference_cancels_the_motion_both_runs_share():
    t = np.linspace(0, 1.5, 3001)
    swing = 0.005 * np.sin(2 * np.pi * t / 0.75)          # shared by both runs
    m_base = np.cumsum(np.full_like(t, 0.136) + swing) * (t[1] - t[0])
    m_lever = np.cumsum(np.full_like(t, 0.136 * 1.002) + swing) * (t[1] - t[0])
    W0, err0 = paired.batch_mean_and_error(t, m_base)
    dW, dErr = paired.batch_mean_and_error(t, m_lever - m_base)
    assert abs(dW / W0 - 0.002) < 1e-4
    assert dErr < 0.01 * err0                                # the swing is gone from it

# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
import math

import numpy as np
import pytest

from hopperfoam.analysis import (
    StopRule,
    batch_means,
    cumulative,
    mass_balance,
    mser_truncation,
    reported_W_err_g_s,
    steady_window,
    stop_window,
    t95,
    wander_err_kg_s,
)


def irregular_times(t_end, dt_mean=1e-3, seed=0):
    rng = np.random.default_rng(seed)
    dt = dt_mean * rng.uniform(0.5, 1.5, int(2 * t_end / dt_mean))
    t = np.cumsum(dt)
    return t[t <= t_end]


def test_cumulative_integrates_step_rates_exactly():
    t = np.array([0.1, 0.3, 0.35, 1.0])
    rate = np.array([1.0, 2.0, 4.0, 0.5])
    # each rate holds over the step ending at its time
    expected = np.cumsum([0.1 * 1.0, 0.2 * 2.0, 0.05 * 4.0, 0.65 * 0.5])
    assert np.allclose(cumulative(t, rate), expected)


def test_batch_means_of_constant_rate():
    t = irregular_times(2.0)
    m = cumulative(t, np.full_like(t, 0.15))
    means = batch_means(np.r_[0.0, t], np.r_[0.0, m], 0.5, float(t[-1]), 10)
    assert np.allclose(means, 0.15)


def test_mser_cuts_an_initial_transient():
    means = np.r_[np.linspace(5.0, 1.2, 8), np.ones(40)]
    d = mser_truncation(means)
    assert 6 <= d <= 9


def test_steady_window_skips_transient_and_recovers_mean():
    t = irregular_times(3.0)
    rng = np.random.default_rng(1)
    W_true = 0.150
    W = W_true * (1 + 1.5 * np.exp(-t / 0.08) * np.cos(t / 0.03)) + 0.004 * rng.standard_normal(t.size)
    w = steady_window(t, W, min_window_s=0.5)
    assert w.steady
    assert w.t_start_s > 0.2  # the transient (time constant 0.08 s) is cut off
    assert abs(w.W_kg_s - W_true) < 3 * w.W_err_kg_s + 1e-4
    assert w.W_err_kg_s < 0.01 * W_true


def test_uncertainty_matches_scatter_of_independent_batches():
    # white noise at per-step level: the batch-means SE must be close to sigma/sqrt(N)
    t = np.arange(1, 20001) * 1e-4  # 2 s, uniform steps
    rng = np.random.default_rng(7)
    errs, devs = [], []
    for _ in range(40):
        W = 0.2 + 0.02 * rng.standard_normal(t.size)
        w = steady_window(t, W, min_window_s=0.5)
        errs.append(w.W_err_kg_s)
        devs.append((w.W_kg_s - 0.2) / w.W_err_kg_s)
    devs = np.array(devs)
    # normalised deviations ~ Student-t(9): spread of order one
    assert 0.5 < np.std(devs) < 1.8


def test_significant_drift_is_not_steady():
    t = irregular_times(2.0)
    W = 0.15 * (1 + 0.2 * t)  # 20 % per second: clearly a trend
    w = steady_window(t, W, min_window_s=0.5)
    assert not w.steady
    assert abs(w.trend_t) > t95(8)
    assert w.drift_kg_s > 0


def test_small_drift_below_tolerance_counts_as_steady_with_drift_in_error():
    t = irregular_times(2.0)
    W = 0.15 * (1 - 0.004 * t)  # 0.4 %/s, noise-free: significant but negligible
    w = steady_window(t, W, min_window_s=1.0, drift_tol=0.01)
    assert w.steady
    assert w.W_err_kg_s == pytest.approx(math.hypot(w.batch_se_kg_s, w.drift_kg_s / math.sqrt(12)))
    assert w.W_err_kg_s > w.batch_se_kg_s


def test_too_short_series_gives_none():
    t = irregular_times(0.3)
    assert steady_window(t, np.ones_like(t), min_window_s=0.5) is None


def test_mass_balance():
    mb = mass_balance(10.0, 7.0, 3.0)
    assert mb.error == 0.0
    assert mass_balance(10.0, 7.0, 2.9).error == pytest.approx(-0.01)


def test_transient_too_recent_is_not_steady():
    # a transient that ends at 0.3 s, series only 0.65 s long: the steady
    # part (0.35 s) is shorter than the 0.5 s window
    t = irregular_times(0.65)
    W = np.where(t < 0.3, 0.3 - 0.5 * t, 0.15)
    w = steady_window(t, W, min_window_s=0.5)
    assert not w.steady
    t = irregular_times(1.5)
    W = np.where(t < 0.3, 0.3 - 0.5 * t, 0.15)
    w = steady_window(t, W, min_window_s=0.5)
    assert w.steady and w.t_start_s >= 0.29
    assert w.W_kg_s == pytest.approx(0.15, rel=1e-3)


def test_correlated_batches_inflate_the_error_to_honest_coverage():
    # a slowly wandering rate (AR(1) over 0.05 s blocks, coefficient 0.9, i.e. a
    # correlation time of ~0.5 s): neighbouring 0.15 s batches are alike, so the
    # plain batch-means SE is too small; the inflated one must cover the true mean
    from hopperfoam.analysis import autocorrelation_inflation, lag1_autocorrelation

    t = np.arange(1, 15001) * 1e-4  # 1.5 s
    rng = np.random.default_rng(3)
    plain, inflated = [], []
    for _ in range(200):
        x = np.empty(30)
        x[0] = rng.standard_normal() / math.sqrt(1 - 0.81)
        for i in range(1, 30):
            x[i] = 0.9 * x[i - 1] + rng.standard_normal()
        W = 0.3 + 0.01 * np.repeat(x, 500)
        w = window = steady_window(t, W, min_window_s=1.5, drift_tol=10.0)
        dev = abs(window.W_kg_s - 0.3)
        plain.append(dev < 2 * w.batch_se_kg_s / autocorrelation_inflation(w.batch_r1))
        inflated.append(dev < 2 * w.W_err_kg_s)
    assert np.mean(plain) < 0.8  # the plain SE under-covers
    assert np.mean(inflated) > np.mean(plain) + 0.1
    assert lag1_autocorrelation(np.r_[np.ones(5), -np.ones(5)]) > 0.5
    assert lag1_autocorrelation(np.array([1.0, -1.0] * 5)) < -0.5
    assert autocorrelation_inflation(-0.5) == 1.0
    assert autocorrelation_inflation(0.99) == pytest.approx(3.0)


def test_batch_means_that_wander_and_return_are_not_steady():
    # issue 16: 220 -> 450 -> 220 g/s over the window, no net linear trend
    rng = np.random.default_rng(3)
    t = np.arange(1, 4001) * 1e-3
    W = np.where((t > 1.33) & (t < 2.66), 0.450, 0.220) + rng.normal(0, 0.01, t.size)
    w = steady_window(t, W, min_window_s=1.5)
    assert not w.steady and not w.stationary
    assert "thirds" in w.reason


def test_noisy_constant_rate_is_stationary():
    rng = np.random.default_rng(4)
    t = np.arange(1, 4001) * 1e-3
    w = steady_window(t, 0.14 + rng.normal(0, 0.02, t.size), min_window_s=1.5)
    assert w.steady and w.stationary and w.reason == ""
    assert len(w.thirds_kg_s) == 3 and all(e > 0 for e in w.thirds_err_kg_s)


def test_correlation_time_of_an_ar1_rate_and_the_window_it_asks_for():
    """An AR(1) rate with coefficient phi per 5 ms bin has tau = bin (1/2 + phi/(1 - phi))
    (summed up to the first zero crossing, so a little less); a window shorter than
    window_taus x tau is not steady, a long enough one is."""
    from hopperfoam.analysis import TAU_BIN_S, correlation_time_s, cumulative

    rng = np.random.default_rng(3)
    phi, n = 0.9, 4000  # tau = 0.005 (0.5 + 9) = 47.5 ms
    x = np.zeros(n)
    for i in range(1, n):
        x[i] = phi * x[i - 1] + rng.normal(0, 0.01)
    t = TAU_BIN_S * np.arange(1, n + 1)
    W = 0.2 + x
    mass = cumulative(t, W)
    tau = correlation_time_s(t, mass, float(t[0]), float(t[-1]))
    assert 0.030 < tau < 0.050, tau
    # a constant rate has no correlation time to speak of
    assert correlation_time_s(t, 0.2 * t, float(t[0]), float(t[-1])) == 0.0
    short = steady_window(t[:200], W[:200], min_window_s=0.2, window_taus=100)  # 1 s < 100 tau
    assert short is not None and not short.steady and "correlation times" in short.reason
    long = steady_window(t, W, min_window_s=0.2, window_taus=10)
    assert long.tau_s == pytest.approx(tau, rel=0.5) and "correlation" not in long.reason


def _flat(t_end, noise, seed=3, W=0.136):
    t = irregular_times(t_end, seed=seed)
    rng = np.random.default_rng(seed)
    return t, W + noise * rng.standard_normal(t.size)


RULE = StopRule(min_window_s=1.5, rel_err=0.02, short_window_s=1.0, target_rel_err=0.005)


def test_a_well_measured_W_stops_on_the_short_window():
    # (issue 29) 1.45 s of a quiet W: too short for the 1.5 s window, its error well
    # below 0.5 % on the 1 s one
    t, W = _flat(1.45, 0.002)
    w, stop = stop_window(t, W, RULE)
    assert stop and 1.0 <= w.length_s < 1.45
    assert abs(w.W_kg_s - 0.136) < 0.005 * 0.136


def test_a_noisy_W_waits_for_the_long_window_and_its_own_error():
    t, W = _flat(1.2, 0.08)                  # error above 0.5 % on 1 s: no stop yet
    w, stop = stop_window(t, W, RULE)
    assert not stop and w is not None and w.length_s < 1.5
    t, W = _flat(2.0, 0.08)                  # the long window, error < 2 %: stops
    w, stop = stop_window(t, W, RULE)
    assert stop and w.length_s >= 1.5


def test_without_a_shorter_window_the_rule_is_the_long_one():
    t, W = _flat(1.45, 0.002)
    same = StopRule(1.5, 0.02, 1.5, 0.005)
    assert stop_window(t, W, same) == (None, False)
    t, W = _flat(0.5, 0.002)
    assert stop_window(t, W, RULE) == (None, False)  # shorter than both windows


def test_a_window_that_wanders_gets_an_error_that_covers_every_third():
    # issue 41: the 70 deg window of a fresh sweep (thirds 134.1 / 137.5 / 136.3 g/s)
    thirds = [0.1341, 0.1375, 0.1363]
    err = wander_err_kg_s(0.0003, thirds)
    assert err == pytest.approx(sum(thirds) / 3 - 0.1341)
    W = sum(thirds) / 3
    assert all(abs(m - W) <= err for m in thirds)
    assert wander_err_kg_s(0.005, thirds) == 0.005  # the batch error when larger
    steady = {"steady": True, "W_err_g_s": 0.3, "steady_thirds_kg_s": thirds}
    assert reported_W_err_g_s(steady) == 0.3
    assert reported_W_err_g_s({**steady, "steady": False}) == pytest.approx(1.87, abs=0.01)

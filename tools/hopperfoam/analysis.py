# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""Mass flow rate, its steady window and uncertainty, and the solids mass balance.

Plain functions over numpy arrays (the time series the function objects of
the case write), so every rule here is tested on synthetic series.

Steady-window rule (stated once, used by ``run`` to stop and ``analyze`` to
report).  Rates are averaged as the experiment weighs: a batch's mean flow rate
is the mass it discharged divided by its duration.

1. Start-up transient: cut the series into short batches (``min_window / 20``)
   and truncate where the MSER statistic (White's Marginal Standard Error
   Rule: sum of squared deviations of the remaining batch means / (count)^2)
   is smallest, searching the first half of the series only.
2. The window [t_s, t_end] from there on must be at least ``min_window`` long
   and, with ``window_taus`` > 0, at least ``window_taus`` integrated
   correlation times of W(t) (measured on the window itself, detrended, in
   TAU_BIN_S bins), else the series is not (yet) steady.
3. Split it into ``n_batches`` = 10 equal batches: W is the window mean, its
   uncertainty the batch-means standard error (inflated by
   sqrt((1 + r1) / (1 - r1)) when the lag-1 autocorrelation r1 of the batch
   means is positive, r1 capped at 0.8: a slow oscillation makes neighbouring
   batches alike and the plain standard error too small), and the window counts as
   steady when the least-squares trend of the batch means is either not
   significant (|slope / standard error| below the two-sided 95 % Student-t
   value) or negligible (drift across the window below ``drift_tol`` x W).
4. A remaining drift is an uncertainty too: W_err combines the batch-means
   standard error with the drift's standard deviation (range / sqrt 12).

The stop (``stop_window``): a run ends on the first steady window of at least
``min_window`` whose W_err is below ``rel_err`` x W, or, sooner, on a steady window
of at least ``short_window`` whose W_err is below the tighter ``target_rel_err`` x W
(issue 29: a well-measured W needs no fixed 1.5 s).  ``analyze`` reports the same
window the rule stops on.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from scipy import stats


def t95(dof: int) -> float:
    """Two-sided 95 % Student-t quantile for ``dof`` degrees of freedom."""
    return float(stats.t.ppf(0.975, dof))


def cumulative(t: np.ndarray, rate: np.ndarray, t_begin: float = 0.0) -> np.ndarray:
    """Integral of a per-time-step rate: each value holds over the step that ends at t.

    That is how OpenFOAM's function objects report a step's flux (written
    at the step's end time), so the sum reproduces the discrete transport.
    """
    t = np.asarray(t, float)
    rate = np.asarray(rate, float)
    dt = np.diff(t, prepend=t_begin)
    return np.cumsum(rate * dt)


@dataclass
class SteadyWindow:
    steady: bool
    t_start_s: float
    t_end_s: float
    W_kg_s: float
    W_err_kg_s: float
    trend_t: float
    """t-statistic of the batch-means trend over the window."""
    drift_kg_s: float
    """Change of the fitted trend line across the window."""
    batch_se_kg_s: float
    batch_means_kg_s: list[float]
    batch_r1: float = 0.0
    """Lag-1 autocorrelation of the batch means (the SE is inflated when > 0)."""
    thirds_kg_s: list[float] = field(default_factory=list)
    """Mean rate over each third of the window."""
    thirds_err_kg_s: list[float] = field(default_factory=list)
    """Their errors, from the batch means inside each third."""
    stationary: bool = True
    """False when two thirds differ by more than STATIONARY_SIGMA combined errors
    and by more than the drift tolerance: the batch means wander (e.g. 220 ->
    450 -> 220 g/s) beyond their error, a change no linear trend sees."""
    reason: str = ""
    """Why the window is not steady (empty when it is)."""
    tau_s: float = math.nan
    """Integrated correlation time of W(t) in the window (when the rule asks for it)."""

    @property
    def length_s(self) -> float:
        return self.t_end_s - self.t_start_s


def batch_means(t: np.ndarray, mass: np.ndarray, t_start: float, t_end: float,
                n_batches: int) -> np.ndarray:
    """Mean rate of each of ``n_batches`` equal batches of [t_start, t_end]."""
    edges = np.linspace(t_start, t_end, n_batches + 1)
    m = np.interp(edges, t, mass)
    return np.diff(m) / np.diff(edges)


STATIONARY_SIGMA = 3.0
"""Two thirds of a steady window may differ by at most this many combined errors."""
SUB_BATCHES = 10
"""Batches inside each third for its error."""


def thirds(t: np.ndarray, mass: np.ndarray, t_start: float, t_end: float
           ) -> tuple[list[float], list[float]]:
    """Mean rate of each third of [t_start, t_end] and its error (batch means
    inside the third, inflated for their lag-1 autocorrelation)."""
    edges = np.linspace(t_start, t_end, 4)
    means, errs = [], []
    for lo, hi in zip(edges[:-1], edges[1:]):
        sub = batch_means(t, mass, float(lo), float(hi), SUB_BATCHES)
        means.append(float(sub.mean()))
        errs.append(float(np.std(sub, ddof=1) / math.sqrt(SUB_BATCHES))
                    * autocorrelation_inflation(lag1_autocorrelation(sub)))
    return means, errs


def stationarity(means: list[float], errs: list[float], W: float, drift_tol: float
                 ) -> tuple[bool, str]:
    """(stationary, reason): no two thirds differ by more than STATIONARY_SIGMA
    combined errors and drift_tol x W."""
    worst, why = 0.0, ""
    for i in range(len(means)):
        for j in range(i + 1, len(means)):
            diff = abs(means[i] - means[j])
            sigma = math.hypot(errs[i], errs[j])
            z = diff / sigma if sigma > 0 else (math.inf if diff > 0 else 0.0)
            if z > STATIONARY_SIGMA and diff > drift_tol * abs(W) and z > worst:
                worst = z
                why = (f"thirds {i + 1} and {j + 1} of the window differ by {diff:.3g} kg/s "
                       f"({z:.1f} combined errors; thirds {', '.join(f'{m:.4g}' for m in means)} "
                       "kg/s)")
    return not why, why


def window_stats(t: np.ndarray, mass: np.ndarray, t_start: float,
                 n_batches: int = 10, drift_tol: float = 0.01) -> SteadyWindow:
    t_end = float(t[-1])
    means = batch_means(t, mass, t_start, t_end, n_batches)
    W = float((np.interp(t_end, t, mass) - np.interp(t_start, t, mass)) / (t_end - t_start))
    r1 = lag1_autocorrelation(means)
    err = float(np.std(means, ddof=1) / math.sqrt(n_batches)) * autocorrelation_inflation(r1)
    x = np.arange(n_batches, dtype=float)
    x -= x.mean()
    slope = float(np.dot(x, means - means.mean()) / np.dot(x, x))
    resid = means - means.mean() - slope * x
    se = math.sqrt(float(np.dot(resid, resid)) / (n_batches - 2) / float(np.dot(x, x)))
    if se > 0:
        trend = slope / se
    else:
        trend = 0.0 if slope == 0 else math.inf
    drift = slope * n_batches
    significant = abs(trend) >= t95(n_batches - 2)
    no_trend = not significant or abs(drift) < drift_tol * abs(W)
    th, th_err = thirds(t, mass, t_start, t_end)
    stationary, why = stationarity(th, th_err, W, drift_tol)
    if not no_trend:
        why = (f"significant trend: {drift:.3g} kg/s across the window (t = {trend:.1f})"
               + (f"; {why}" if why else ""))
    return SteadyWindow(
        steady=no_trend and stationary,
        t_start_s=float(t_start), t_end_s=t_end, W_kg_s=W,
        W_err_kg_s=math.hypot(err, drift / math.sqrt(12.0)) if significant else err,
        trend_t=trend, drift_kg_s=drift, batch_se_kg_s=err,
        batch_means_kg_s=[float(v) for v in means], batch_r1=r1,
        thirds_kg_s=th, thirds_err_kg_s=th_err, stationary=stationary, reason=why,
    )


def wander_err_kg_s(W_err_kg_s: float, thirds_kg_s: list[float]) -> float:
    """An error of W over a window that is not steady which covers its wander (issue
    41): the larger of the batch-means error and the largest distance of a third's
    mean rate from their mean, so that every third's W lies within W +- the error.
    For three independent thirds that distance is on average 1.7 standard errors of
    their mean, and the interval holds the long-run mean 80 % of the time (measured
    on 2e5 normal triples); a steady window's error is its batch-means error alone."""
    if not thirds_kg_s:
        return W_err_kg_s
    mean = sum(thirds_kg_s) / len(thirds_kg_s)
    return max(W_err_kg_s, max(abs(m - mean) for m in thirds_kg_s))


def reported_W_err_g_s(r: dict) -> float:
    """W's statistical error of a results.json: the batch-means error over a steady
    window; over one that is not steady (its batch means wander), the error that
    covers the wander (wander_err_kg_s; issue 41: before, such a row had
    no W)."""
    err = r.get("W_err_g_s", math.nan)
    if r.get("steady") is False and math.isfinite(err):
        return 1e3 * wander_err_kg_s(1e-3 * err, r.get("steady_thirds_kg_s") or [])
    return err


R1_CAP = 0.8
"""Largest lag-1 autocorrelation used for the inflation (a factor of 3)."""


def lag1_autocorrelation(x: np.ndarray) -> float:
    """Sample lag-1 autocorrelation (0 for a constant series)."""
    d = np.asarray(x, float) - np.mean(x)
    den = float(np.dot(d, d))
    return float(np.dot(d[:-1], d[1:]) / den) if den > 0 else 0.0


def autocorrelation_inflation(r1: float) -> float:
    """Factor on the batch-means standard error for correlated batches (AR(1) model)."""
    r = min(max(r1, 0.0), R1_CAP)
    return math.sqrt((1 + r) / (1 - r))


def mser_truncation(means: np.ndarray) -> int:
    """Index of the first batch kept by MSER (searched over the first half)."""
    means = np.asarray(means, float)
    n = means.size
    best, best_d = math.inf, 0
    for d in range(0, max(1, n // 2)):
        rest = means[d:]
        stat = float(np.sum((rest - rest.mean()) ** 2)) / rest.size**2
        if stat < best:
            best, best_d = stat, d
    return best_d


TAU_BIN_S = 0.005
"""Bin of the W(t) samples the correlation time is measured on."""


def correlation_time_s(t: np.ndarray, mass: np.ndarray, t_start: float, t_end: float,
                       bin_s: float = TAU_BIN_S) -> float:
    """Integrated autocorrelation time of the rate (mass discharged per bin) over
    [t_start, t_end], after removing its linear trend: tau = bin (1/2 + sum of the
    autocorrelation up to its first zero crossing).  0 for a constant rate."""
    n = int((t_end - t_start) / bin_s)
    if n < 8:
        return math.nan
    edges = t_end - bin_s * np.arange(n, -1, -1)
    rate = np.diff(np.interp(edges, t, mass)) / bin_s
    x = np.arange(n, dtype=float)
    resid = rate - np.polyval(np.polyfit(x, rate, 1), x)
    var = float(np.dot(resid, resid)) / n
    if var <= 1e-20 * float(np.mean(rate)) ** 2:  # constant up to round-off
        return 0.0
    ac = np.correlate(resid, resid, "full")[n - 1:] / (n - np.arange(n)) / var
    first_zero = int(np.argmax(ac < 0)) if (ac < 0).any() else n
    return bin_s * (0.5 + float(ac[1:first_zero].sum()))


def steady_window(t: np.ndarray, rate: np.ndarray, min_window_s: float,
                  n_batches: int = 10, t_begin: float = 0.0,
                  drift_tol: float = 0.01, window_taus: float = 0.0) -> SteadyWindow | None:
    """W over the steady window found by the rule of the module doc.

    Returns None when the series is shorter than ``min_window_s``.
    """
    t = np.asarray(t, float)
    rate = np.asarray(rate, float)
    if t.size < 2 * n_batches or t[-1] - t_begin < min_window_s:
        return None
    mass = np.concatenate([[0.0], cumulative(t, rate, t_begin)])
    t = np.concatenate([[t_begin], t])
    short = min_window_s / 20.0
    n_short = int((t[-1] - t_begin) / short)
    t_first = float(t[-1]) - n_short * short  # short batches end exactly at t_end
    d = mser_truncation(batch_means(t, mass, t_first, float(t[-1]), n_short))
    t_s = max(t_first + d * short, t_begin)
    if float(t[-1]) - t_s < min_window_s * (1 - 1e-9):
        # the transient is not over long enough ago: report the shortest
        # window, never as steady
        w = window_stats(t, mass, float(t[-1]) - min_window_s, n_batches, drift_tol)
        w.steady = False
        w.reason = (f"the start-up transient ends too late (MSER cut at {t_s:.3g} s) for a "
                    f"{min_window_s:g} s window" + (f"; {w.reason}" if w.reason else ""))
        return w
    w = window_stats(t, mass, t_s, n_batches, drift_tol)
    if window_taus > 0:
        w.tau_s = correlation_time_s(t, mass, t_s, float(t[-1]))
        need = window_taus * w.tau_s
        if w.length_s < need:
            w.steady = False
            w.reason = (f"the window ({w.length_s:.3g} s) is shorter than {window_taus:g} "
                        f"correlation times of W ({need:.3g} s)"
                        + (f"; {w.reason}" if w.reason else ""))
    return w


@dataclass
class MassBalance:
    initial_kg: float
    final_kg: float
    discharged_kg: float
    error: float
    """(final + discharged - initial) / initial."""


def mass_balance(initial_kg: float, final_kg: float, discharged_kg: float) -> MassBalance:
    err = (final_kg + discharged_kg - initial_kg) / initial_kg
    return MassBalance(initial_kg, final_kg, discharged_kg, err)


def solids_balance(t, W, t_top, top_kg_s, inventory_kg):
    """Balance from the end of the first step (function objects start there):
    inventory(t1) - inventory(t_end) = solids out through outlet + top after t1.
    Returns the balance and the discharged mass at each t."""
    discharged = cumulative(t, W) + np.interp(t, t_top, cumulative(t_top, top_kg_s))
    n = min(len(inventory_kg), len(discharged))  # a running case: the rows of the same steps
    balance = mass_balance(float(inventory_kg[0]), float(inventory_kg[n - 1]),
                           float(discharged[n - 1] - discharged[0]))
    return balance, discharged


@dataclass(frozen=True)
class StopRule:
    """When a run's W is measured well enough to stop (the module doc's stop)."""
    min_window_s: float
    rel_err: float
    short_window_s: float
    target_rel_err: float
    drift_tol: float = 0.01
    window_taus: float = 0.0


def stop_window(t: np.ndarray, rate: np.ndarray, rule: StopRule
                ) -> tuple[SteadyWindow | None, bool]:
    """(the window W is reported on, whether the rule stops the run on it): the
    long window when it is steady with W_err < rel_err W; else the short one when
    it is steady with W_err < target_rel_err W; else the long window (or the short,
    where the series is shorter than the long), not accepted; None where the series
    is shorter than both."""

    def accepted(w: SteadyWindow | None, rel: float) -> bool:
        return w is not None and w.steady and w.W_err_kg_s < rel * abs(w.W_kg_s)

    long = steady_window(t, rate, rule.min_window_s, drift_tol=rule.drift_tol,
                         window_taus=rule.window_taus)
    if accepted(long, rule.rel_err):
        return long, True
    if rule.short_window_s < rule.min_window_s:
        short = steady_window(t, rate, rule.short_window_s, drift_tol=rule.drift_tol,
                              window_taus=rule.window_taus)
        if accepted(short, rule.target_rel_err):
            return short, True
        if long is None:
            return short, False
    return long, False

# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""Outlet/profile analysis (hopperfoam.profiles) on synthetic data with known answers."""

import math

import numpy as np
import pytest

from hopperfoam.profiles import (
    W_from_profiles_kg_s,
    centreline_gamma,
    classify_flow,
    eq7_W_kg_s,
    fit_beverloo,
    fit_gaussian_profile,
    fit_linear_through_origin,
    fit_mankoc,
    fit_self_similar,
    stagnant_mask,
)

G = 9.81
R = 0.01  # outlet radius, m


def uneven_radii(n=20, seed=1):
    """n unevenly spaced radii in [0, R), including the axis."""
    rng = np.random.default_rng(seed)
    return np.sort(np.concatenate([[0.0], rng.uniform(0.0, 0.98 * R, n - 1)]))


def profile(r, c, e):
    return c * (1.0 - (r / R) ** 2) ** e


# ------------------------------------------------------------ 1. self-similar

@pytest.mark.parametrize("c, e", [(-0.42, 0.35), (0.56, 0.1), (0.8, 1.7)])
def test_self_similar_exact_profiles(c, e):
    r = uneven_radii()
    fit = fit_self_similar(r, profile(r, c, e), R)
    assert fit.c == pytest.approx(c, rel=1e-6)
    assert fit.exponent == pytest.approx(e, rel=1e-6)
    assert fit.n_points == 20
    assert fit.rel_rms < 1e-8


def test_self_similar_skips_the_rim_and_beyond():
    r = np.concatenate([uneven_radii(), [R, 1.1 * R]])
    y = np.concatenate([profile(uneven_radii(), -0.4, 0.35), [5.0, 7.0]])  # junk outside
    fit = fit_self_similar(r, y, R)
    assert fit.n_points == 20
    assert fit.c == pytest.approx(-0.4, rel=1e-6)


@pytest.mark.parametrize("c, e", [(-0.42, 0.35), (0.56, 0.1)])
def test_self_similar_noisy_profiles_within_3_se(c, e):
    rng = np.random.default_rng(10)
    r = np.linspace(0.0, 0.97 * R, 60)
    y = profile(r, c, e) + rng.normal(0.0, 0.02 * abs(c), r.size)
    fit = fit_self_similar(r, y, R)
    assert 0 < fit.c_se and 0 < fit.exponent_se
    assert abs(fit.c - c) < 3 * fit.c_se
    assert abs(fit.exponent - e) < 3 * fit.exponent_se
    assert fit.rel_rms == pytest.approx(0.02, rel=0.3)


def test_self_similar_weights_ignore_a_zero_weight_outlier():
    r = uneven_radii()
    y = profile(r, -0.4, 0.35)
    y[5] += 1.0
    w = np.ones_like(r)
    w[5] = 0.0
    assert fit_self_similar(r, y, R, weights=w).exponent == pytest.approx(0.35, rel=1e-6)
    assert abs(fit_self_similar(r, y, R).exponent - 0.35) > 1e-3


def test_self_similar_standard_errors_are_calibrated():
    # over many noise draws the error / SE scatters with unit standard deviation
    r = np.linspace(0.0, 0.97 * R, 40)
    rng = np.random.default_rng(0)
    z = []
    for _ in range(100):
        fit = fit_self_similar(r, profile(r, -0.42, 0.35) + rng.normal(0, 0.01, r.size), R)
        z.append([(fit.c + 0.42) / fit.c_se, (fit.exponent - 0.35) / fit.exponent_se])
    assert np.std(z, axis=0) == pytest.approx([1.0, 1.0], abs=0.25)


# ------------------------------------------------------------ 2. radial velocity

def test_linear_through_origin():
    r = uneven_radii()
    fit = fit_linear_through_origin(r, -3.0 * r)
    assert fit.slope_per_s == pytest.approx(-3.0, rel=1e-12)
    assert fit.slope_se_per_s < 1e-12 and fit.rel_rms < 1e-12
    rng = np.random.default_rng(3)
    noisy = fit_linear_through_origin(r, -3.0 * r + rng.normal(0, 1e-3, r.size))
    assert noisy.slope_se_per_s > 0
    assert abs(noisy.slope_per_s + 3.0) < 3 * noisy.slope_se_per_s
    assert 0.01 < noisy.rel_rms < 0.2


# ------------------------------------------------------------ 3. gamma

def centreline(z, gamma):
    """v_z = -sqrt(2 g R gamma f), f = exp(-z/(2R)): a_z/g = -gamma/2 exp(-z/(2R))."""
    return -np.sqrt(2 * G * R * gamma * np.exp(-z / (2 * R)))


def test_gamma_from_an_exact_centreline_profile():
    gamma = 1.2
    rng = np.random.default_rng(5)
    z = np.concatenate([[0.0, 20 * R], rng.uniform(0.0, 20 * R, 3000)])  # uneven
    z = rng.permutation(z)  # unsorted
    res = centreline_gamma(z, centreline(z, gamma), R)
    assert res.gamma_integral == pytest.approx(gamma, rel=5e-3)
    assert res.gamma_vc == pytest.approx(gamma, rel=5e-3)
    assert res.rel_diff == pytest.approx(0.0, abs=1e-2)
    assert res.v_c_m_s == pytest.approx(math.sqrt(2 * G * R * gamma), rel=1e-9)
    assert np.all(np.diff(res.z_over_R) > 0)
    # the plotted acceleration: downward (negative) and the analytic value
    expected = -gamma / 2 * np.exp(-res.z_over_R / 2)
    assert np.allclose(res.a_z_over_g[5:-5], expected[5:-5], atol=1e-3 * gamma)


def test_gamma_interpolates_z0_and_ignores_samples_below_the_outlet():
    gamma = 0.8
    z = np.linspace(-2 * R, 20 * R, 2201) + 0.3 * R / 100  # z = 0 not sampled
    res = centreline_gamma(z, centreline(z, gamma), R)
    assert res.gamma_integral == pytest.approx(gamma, rel=5e-3)
    assert res.gamma_vc == pytest.approx(gamma, rel=5e-3)


def test_gamma_is_negative_for_a_decelerating_flow():
    z = np.linspace(0, 20 * R, 500)
    v = -np.sqrt(2 * G * R * (1 - 0.5 * np.exp(-z / (2 * R))))  # faster higher up
    assert centreline_gamma(z, v, R).gamma_integral < 0


# ------------------------------------------------------------ 4. flow rate

def test_eq7_closes_on_exact_profiles():
    a, b, gamma, phi_c, rho = 0.35, 0.1, 1.2, 0.56, 2500.0
    v_c = math.sqrt(2 * gamma * G * R)
    r = np.linspace(0.0, R, 200001)
    x2 = (r / R) ** 2
    W_int = W_from_profiles_kg_s(r, -v_c * (1 - x2) ** a, phi_c * (1 - x2) ** b, rho)
    W7 = eq7_W_kg_s(rho, gamma, phi_c, a, b, R)
    assert W7 == pytest.approx(W_int, rel=5e-3)
    assert W7 == pytest.approx(math.pi * R**2 * rho * phi_c * v_c / (1 + a + b), rel=1e-12)
    assert 0.1 < W7 < 0.2  # about 0.15 kg/s
    # the closure is not trivially satisfied: another exponent misses it
    assert abs(eq7_W_kg_s(rho, gamma, phi_c, 0.5, b, R) - W_int) > 0.05 * W_int


def test_W_from_profiles_order_independent():
    r = np.linspace(0, R, 101)
    W = W_from_profiles_kg_s(r, np.ones_like(r), np.ones_like(r), 1.0)
    assert W == pytest.approx(math.pi * R**2, rel=1e-12)
    perm = np.random.default_rng(0).permutation(r.size)
    assert W_from_profiles_kg_s(r[perm], np.ones_like(r), np.ones_like(r), 1.0) == pytest.approx(W)


# ------------------------------------------------------------ 5. Nedderman-Tuzun

Z_NT, B_NT, V0_NT = 0.05, 2.5e-3, -0.3


def nt(r):
    return V0_NT * np.exp(-r**2 / (4 * B_NT * Z_NT))


def test_nt_gaussian_exact():
    r = np.sort(np.random.default_rng(2).uniform(0, 0.05, 40))
    fit = fit_gaussian_profile(r, nt(r), Z_NT)
    assert fit.B_m == pytest.approx(B_NT, rel=1e-6)
    assert fit.v0_m_s == pytest.approx(V0_NT, rel=1e-6)
    assert fit.sigma_m == pytest.approx(math.sqrt(2 * B_NT * Z_NT), rel=1e-6)
    assert fit.Q_m3_s == pytest.approx(4 * math.pi * B_NT * Z_NT * V0_NT, rel=1e-6)
    assert fit.Q_m3_s < 0  # downward flux


def test_nt_gaussian_noisy_within_3_se():
    rng = np.random.default_rng(11)
    r = np.linspace(0, 0.05, 50)
    fit = fit_gaussian_profile(r, nt(r) + rng.normal(0, 0.02 * abs(V0_NT), r.size), Z_NT)
    assert fit.B_se_m > 0 and fit.v0_se_m_s > 0
    assert abs(fit.B_m - B_NT) < 3 * fit.B_se_m
    assert abs(fit.v0_m_s - V0_NT) < 3 * fit.v0_se_m_s


# ------------------------------------------------------------ 6. stagnant zone

H, R0, TAN = 0.1, 0.01, math.tan(math.radians(30))


def wall_r(z):
    return R0 + np.asarray(z) * TAN


def v_centre(z):
    return 0.1 + 0.5 * np.exp(-np.asarray(z) / 0.02)


def bed(dead_band=None):
    """(r, z, speed) on a grid over a 30 deg cone; zero speed in the outer 40 %
    of the radius for z in dead_band, everything moving elsewhere."""
    zs = np.linspace(0.005, H, 20)
    xs = np.linspace(0.0, 1.0, 50)  # r / wall radius; no point exactly at 0.9
    Z, X = np.meshgrid(zs, xs, indexing="ij")
    r = X * wall_r(Z)
    speed = v_centre(Z) * (1 - 0.5 * X**2)
    if dead_band is not None:
        band = (Z >= dead_band[0]) & (Z <= dead_band[1])
        speed = np.where(band, v_centre(Z) * np.maximum(0.0, 1 - (X / 0.6) ** 2), speed)
    return r.ravel(), Z.ravel(), speed.ravel(), zs


def test_stagnant_mask():
    m = stagnant_mask([0.0, 0.009, 0.011, -0.5], 1.0)
    assert m.tolist() == [True, True, False, False]
    assert stagnant_mask([0.04], [1.0], fraction=0.05).tolist() == [True]
    # relative to the local centreline speed, broadcast over heights
    m = stagnant_mask([[0.05], [0.05]], [[10.0], [-1.0]])
    assert m.ravel().tolist() == [True, False]


def test_funnel_flow_and_its_extent():
    r, z, speed, zs = bed(dead_band=(0.03, 0.08))
    res = classify_flow(r, z, speed, wall_r, v_centre)
    in_band = zs[(zs >= 0.03) & (zs <= 0.08)]
    assert res.verdict == "funnel flow" and res.funnel
    assert res.z_min_m == pytest.approx(in_band.min())
    assert res.z_max_m == pytest.approx(in_band.max())
    assert res.stagnant_wall_fraction == pytest.approx(in_band.size / zs.size)
    assert res.n_wall_points == 5 * zs.size  # x = 45/49 .. 1 at every level


def test_mass_flow():
    r, z, speed, _ = bed()
    res = classify_flow(r, z, speed, wall_r, v_centre)
    assert res.verdict == "mass flow" and not res.funnel
    assert res.stagnant_wall_fraction == 0.0
    assert math.isnan(res.z_min_m) and math.isnan(res.z_max_m)


def test_stagnant_points_below_the_outlet_do_not_count():
    r, z, speed, _ = bed()
    r = np.append(r, 0.95 * R0)
    z = np.append(z, -0.001)
    speed = np.append(speed, 0.0)
    assert classify_flow(r, z, speed, wall_r, v_centre).verdict == "mass flow"


# ------------------------------------------------------------ 7. Beverloo

R_SERIES = np.array([6.0, 8.0, 10.0, 12.0, 15.0])  # mm
D_P, RHO_B = 1e-3, 0.62 * 2500


def beverloo(R_m, C=0.58, k=1.5):
    return C * RHO_B * math.sqrt(G) * (2 * R_m - k * D_P) ** 2.5


def test_beverloo_exact():
    fit = fit_beverloo(R_SERIES / 1000, beverloo(R_SERIES / 1000), D_P, RHO_B)
    assert fit.C == pytest.approx(0.58, rel=1e-6)
    assert fit.k == pytest.approx(1.5, rel=1e-6)
    assert fit.rel_rms < 1e-9


def test_beverloo_noisy_within_3_se():
    rng = np.random.default_rng(4)
    W = beverloo(R_SERIES / 1000) * (1 + rng.normal(0, 0.01, R_SERIES.size))
    fit = fit_beverloo(R_SERIES / 1000, W, D_P, RHO_B)
    assert fit.C_se > 0 and fit.k_se > 0
    assert abs(fit.C - 0.58) < 3 * fit.C_se
    assert abs(fit.k - 1.5) < 3 * fit.k_se
    assert 0.001 < fit.rel_rms < 0.03


# ------------------------------------------------------------ 8. Mankoc

MANKOC = (0.561, 0.578, 0.358)


def mankoc(R_mm, phi_inf=MANKOC[0], a1=MANKOC[1], a2=MANKOC[2]):
    return phi_inf * (1 - a1 * np.exp(-a2 * R_mm))


def test_mankoc_recovers_the_seed_values():
    fit = fit_mankoc(R_SERIES, mankoc(R_SERIES))
    got = (fit.phi_inf, fit.alpha1, fit.alpha2_per_mm)
    assert got == pytest.approx(MANKOC, rel=1e-6)
    assert fit.phi_inf_se < 1e-8


def test_mankoc_three_points_is_exact_without_errors():
    R3 = np.array([5.0, 8.0, 15.0])
    fit = fit_mankoc(R3, mankoc(R3))
    assert (fit.phi_inf, fit.alpha1, fit.alpha2_per_mm) == pytest.approx(MANKOC, rel=1e-6)
    assert math.isnan(fit.phi_inf_se) and math.isnan(fit.alpha2_se_per_mm)


# ------------------------------------------------------------ bad inputs

r20 = uneven_radii()
y20 = profile(r20, -0.4, 0.35)
zg = np.linspace(0, 20 * R, 50)


@pytest.mark.parametrize("call, name", [
    (lambda: fit_self_similar(r20[:2], y20[:2], R), "r_m"),
    (lambda: fit_self_similar(np.full(5, 1.2 * R), np.ones(5), R), "r_m"),
    (lambda: fit_self_similar(r20, np.where(r20 > 0.005, np.nan, y20), R), "y"),
    (lambda: fit_self_similar(r20, y20, 0.0), "R_m"),
    (lambda: fit_self_similar(r20, y20, -R), "R_m"),
    (lambda: fit_self_similar(r20, y20, R, weights=-np.ones(20)), "weights"),
    (lambda: fit_self_similar(r20, y20[:-1], R), "r_m"),
    (lambda: fit_linear_through_origin([0.0, 0.0], [1.0, 2.0]), "r_m"),
    (lambda: fit_linear_through_origin([0.1], [1.0]), "r_m"),
    (lambda: centreline_gamma(zg, centreline(zg, 1.0), 0.0), "R_m"),
    (lambda: centreline_gamma(zg + 0.001, centreline(zg, 1.0), R), "z_m"),
    (lambda: centreline_gamma(zg[:2], centreline(zg[:2], 1.0), R), "z_m"),
    (lambda: centreline_gamma(zg, np.full(zg.size, np.nan), R), "v_z_m_s"),
    (lambda: eq7_W_kg_s(2500, 1.2, 0.56, 0.35, 0.1, 0.0), "R_m"),
    (lambda: eq7_W_kg_s(2500, -1.0, 0.56, 0.35, 0.1, R), "gamma"),
    (lambda: W_from_profiles_kg_s([0.0, R], [1.0, np.nan], [1.0, 1.0], 2500), "v_z_m_s"),
    (lambda: fit_gaussian_profile(r20, nt(r20), 0.0), "z_m"),
    (lambda: fit_gaussian_profile(r20[:2], nt(r20[:2]), Z_NT), "r_m"),
    (lambda: stagnant_mask([1.0], [1.0], fraction=0.0), "fraction"),
    (lambda: stagnant_mask([np.nan], [1.0]), "speed"),
    (lambda: classify_flow([0.0], [0.05], [1.0], wall_r, v_centre), "r_m"),
    (lambda: classify_flow([0.0], [0.05], [1.0], lambda z: 0 * z, v_centre), "wall_r_of_z"),
    (lambda: fit_beverloo(R_SERIES[:2] / 1000, beverloo(R_SERIES[:2] / 1000), D_P, RHO_B), "R_m"),
    (lambda: fit_beverloo(R_SERIES / 1000, beverloo(R_SERIES / 1000), 0.0, RHO_B), "d_p_m"),
    (lambda: fit_beverloo(R_SERIES / 1000, -beverloo(R_SERIES / 1000), D_P, RHO_B), "W_kg_s"),
    (lambda: fit_mankoc(R_SERIES[:2], mankoc(R_SERIES[:2])), "R_mm"),
    (lambda: fit_mankoc(R_SERIES, np.full(5, np.nan)), "phi_c"),
    (lambda: fit_mankoc(-R_SERIES, mankoc(R_SERIES)), "R_mm"),
])
def test_bad_inputs_name_the_parameter(call, name):
    with pytest.raises(ValueError, match=name):
        call()

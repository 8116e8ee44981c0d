# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""The Python closures (tools/hopperfoam/closures.py): derivatives against
finite differences, continuity at the cut-offs, limits and published values."""

import math

import numpy as np
import pytest

from hopperfoam import closures

PHI = np.linspace(0.05, 0.628, 400)


def fd(f, x, h=1e-6):
    return (f(x + h) - f(x - h)) / (2 * h)


def test_e_eff_is_seed_002_value():
    assert closures.e_eff(0.97, math.tan(math.radians(30))) == pytest.approx(0.817, abs=5e-4)
    assert closures.e_eff(0.9, 0.0) == 0.9


@pytest.mark.parametrize("phi_c, delta", [(0.63, 0.01), (0.64, 0.005), (0.60, 0.02)])
def test_cs_g0_derivative_is_the_derivative(phi_c, delta):
    x = PHI[np.abs(PHI - (phi_c - delta)) > 1e-4]
    num = fd(lambda p: closures.g0_chialvo_sundaresan(p, phi_c, delta), x)
    ana = closures.g0prime_chialvo_sundaresan(x, phi_c, delta)
    assert np.allclose(num, ana, rtol=1e-5)


def test_cs_g0_limits_and_continuity():
    # dilute: Carnahan-Starling, g0 -> 1
    assert closures.g0_chialvo_sundaresan(1e-9, 0.63) == pytest.approx(1.0, abs=1e-6)
    cs = (1 - 0.25) / 0.5**3 + 0.58 * 0.25 / (0.63 - 0.5) ** 1.5
    assert closures.g0_chialvo_sundaresan(0.5, 0.63) == pytest.approx(cs, rel=1e-12)
    s = 0.62
    below, above = closures.g0_chialvo_sundaresan([s - 1e-9, s + 1e-9], 0.63, 0.01)
    assert above == pytest.approx(below, rel=1e-6)
    # finite and increasing up to and past phi_c
    g = closures.g0_chialvo_sundaresan(np.linspace(0.6, 0.66, 50), 0.63, 0.01)
    assert np.all(np.isfinite(g)) and np.all(np.diff(g) > 0)


def test_cs_g0_derivative_sign_errors_would_show():
    # the published-code pitfall: the phi^2 term's derivative has two positive parts
    phi, pc = 0.55, 0.63
    wrong = (2.5 - phi) / (1 - phi) ** 4 + 0.58 * (2 * phi / (pc - phi) ** 1.5
                                                   - 1.5 * phi**2 / (pc - phi) ** 2.5)
    right = closures.g0prime_chialvo_sundaresan(phi, pc)
    assert right == pytest.approx(fd(lambda p: closures.g0_chialvo_sundaresan(p, pc), phi), rel=1e-6)
    assert abs(wrong - right) / right > 0.5


def test_fr_phi_pressure_derivative_and_continuity():
    args = (0.1, 0.52, 0.63, 2.0, 5.0, 0.03)
    x = PHI[(np.abs(PHI - 0.52) > 1e-4) & (np.abs(PHI - 0.60) > 1e-4)]
    num = fd(lambda p: closures.pf_johnson_jackson_fr_phi(p, *args), x)
    ana = closures.pf_prime_johnson_jackson_fr_phi(x, *args)
    assert np.allclose(num, ana, rtol=1e-5, atol=1e-8)
    lo, hi = closures.pf_johnson_jackson_fr_phi([0.6 - 1e-10, 0.6 + 1e-10], *args)
    assert hi == pytest.approx(lo, rel=1e-6)
    assert closures.pf_johnson_jackson_fr_phi(0.52, *args) == 0.0
    # Eq. 9 at phi = 0.58 by hand: 0.1 * 0.58 * 0.06^2 / 0.05^5
    assert closures.pf_johnson_jackson_fr_phi(0.58, *args) == pytest.approx(
        0.1 * 0.58 * 0.06**2 / 0.05**5, rel=1e-12)


def test_fr_phi_equals_constant_fr_where_fr0_phi_is_that_constant():
    phi = 0.58
    assert closures.pf_johnson_jackson_fr_phi(phi, 0.1, 0.52, 0.63) == pytest.approx(
        closures.pf_johnson_jackson(phi, 0.1 * phi, 0.52, 0.63), rel=1e-12)


def test_frictional_viscosities_give_coulomb_stress_in_shear():
    pf, rho, gd = 2000.0, 2500.0, 7.0
    tau = rho * closures.nu_schaeffer(pf, rho, gd, 30.0) * gd
    assert tau == pytest.approx(0.5 * pf)
    d, mus, a = 1e-3, 0.365, 0.827
    tau = rho * closures.nu_mu_I(pf, rho, gd, d, mus, a) * gd
    I = closures.inertial_number(pf, rho, gd, d)
    assert tau == pytest.approx((mus + a * I) * pf)
    # issue 27: I from p_f + p_k -- smaller I, the same Coulomb part, and a rate
    # part that vanishes with p_f (with p_I = p_f it goes as sqrt(p_f))
    pk = 3000.0
    tau = rho * closures.nu_mu_I(pf, rho, gd, d, mus, a, pf + pk) * gd
    assert tau == pytest.approx((mus + a * closures.inertial_number(pf + pk, rho, gd, d)) * pf)
    small = np.array([1e-6, 1e-2])
    rate_total = closures.nu_mu_I(small, rho, gd, d, 0.0, a, small + pk)
    rate_alone = closures.nu_mu_I(small, rho, gd, d, 0.0, a)
    assert rate_total[0] / rate_total[1] == pytest.approx(1e-4, rel=1e-3)
    assert rate_alone[0] / rate_alone[1] == pytest.approx(1e-2, rel=1e-3)
    assert closures.nu_mu_I(0.0, rho, gd, d, mus, a, pk) == 0.0


def test_algebraic_theta_balances_production_and_dissipation():
    # tau:D = 2 rho nu_shear D:D with nu_shear = K3 sqrt(Theta)/rho ... the
    # closed form must make production = dissipation for any phi
    phi, d, e, ed, gd = 0.5, 1e-3, 0.97, 0.817, 10.0
    g0 = closures.g0_chialvo_sundaresan(phi, 0.63)
    th = closures.theta_algebraic_shear(phi, g0, gd, d, e, ed)
    K3 = 0.5 * d * ((closures.SQRT_PI / (3 * (3 - e))) * (1 + 0.4 * (1 + e) * (3 * e - 1) * phi * g0)
                    + 1.6 * phi * g0 * (1 + e) / closures.SQRT_PI)
    production = 2 * K3 * math.sqrt(th) * (gd**2 / 2)       # 2 mu D:D, mu = K3 sqrt(Theta)
    dissipation = 12 * (1 - ed**2) * g0 * phi * th**1.5 / (d * closures.SQRT_PI)
    assert production == pytest.approx(dissipation, rel=1e-12)
    # less dissipation (e_eff closer to e) -> hotter
    assert closures.theta_algebraic_shear(phi, g0, gd, d, e, 0.9) > th


def test_mean_free_path_factor_keeps_nu_over_phi_finite_in_the_dilute_limit():
    from hopperfoam import closures as c
    d, L = 1e-3, 1e-2
    phi = np.array([1e-6, 1e-4, 1e-2, 0.12, 0.5])
    g0 = c.g0_chialvo_sundaresan(phi, 0.63)
    fl = c.mean_free_path_factor(phi, g0, d, L)
    assert fl[-1] > 0.99 and fl[-2] > 0.85              # dense flow: untouched
    assert np.all(np.diff(fl) > 0) and fl[0] < 1e-3
    theta = 1e-2
    unlimited = c.nu_gidaspow(phi, theta, g0, d, 0.97) / phi
    limited = c.nu_gidaspow(phi, theta, g0, d, 0.97, fl) / phi
    assert unlimited[0] > 1e3 * unlimited[-1]            # the defect: nu/phi ~ 1/phi
    assert limited[0] < 10 * limited[-2]                  # limited: finite as phi -> 0
    assert np.all(c.mean_free_path_factor(phi, g0, d, 0.0) == 1.0)


def test_linear_mu_I_is_well_posed_only_in_a_window():
    """Barker et al. (2015): seed 001's line is ill posed below I ~ 0.016 and above
    I ~ 1.2 (issue 27's review: about 0.017 < I < 1.2)."""
    lo = closures.mu_I_well_posed_bound(0.365, 0.827)
    assert 0.015 < lo < 0.018
    I = np.array([1e-4, 0.5 * lo, 2 * lo, 0.1, 1.0, 2.0])
    mu = 0.365 + 0.827 * I
    c = closures.ill_posedness(mu, 0.827 * I / mu)
    assert list(c > 0) == [True, True, False, False, False, True]
    with pytest.raises(ValueError, match="ill posed at every I"):
        closures.mu_I_well_posed_bound(0.365, 0.0)


def test_barker_gray_branch_is_matched_and_well_posed_below_I_N():
    I_N, alpha, A = closures.barker_gray_low_branch(0.365, 0.827)
    assert I_N == closures.mu_I_well_posed_bound(0.365, 0.827)
    assert 1.9 < alpha <= 2.0
    mu = lambda I: closures.mu_of_I(I, 0.365, 0.827, "BarkerGray")  # noqa: E731
    # continuous in mu and in its slope at I_N
    assert mu(I_N * (1 - 1e-9)) == pytest.approx(0.365 + 0.827 * I_N, rel=1e-8)
    slope_below = (mu(I_N * (1 - 1e-7)) - mu(I_N * (1 - 2e-7))) / (I_N * 1e-7)
    assert slope_below == pytest.approx(0.827, rel=1e-4)
    # the branch's own nu = mu^2/(2 alpha) against a finite difference in ln I
    I = np.logspace(-10, math.log10(I_N), 400)[:-1]
    nu = np.gradient(np.log(mu(I)), np.log(I))
    assert np.allclose(nu[1:-1], mu(I)[1:-1] ** 2 / (2 * alpha), rtol=1e-3)
    assert np.all(closures.ill_posedness(mu(I), mu(I) ** 2 / (2 * alpha)) < 0)
    # no yield stress, but mu falls slowly: still 0.8 mu_s at I = 1e-6
    assert 0.75 * 0.365 < float(mu(1e-6)) < 0.85 * 0.365
    assert mu(0.1) == pytest.approx(0.365 + 0.0827)
    with pytest.raises(ValueError, match="low-I form"):
        closures.mu_of_I(0.1, 0.365, 0.827, "Gray")

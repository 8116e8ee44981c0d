# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""The kinetic-theory closures as plain functions over arrays, in SI units.

Python counterparts of the models the solver runs (v1912's and the project's
tools/native/kineticTheory), written from their formulas, for the box checks
(:mod:`hopperfoam.box`) and for anyone who wants a number without a run.
phi is the solid fraction; pressures in Pa, kinematic viscosities in m^2/s,
strain rates in 1/s, Theta in m^2/s^2.
"""

from __future__ import annotations

import math

import numpy as np

SQRT_PI = math.sqrt(math.pi)


def e_eff(e_n: float, mu: float) -> float:
    """Chialvo-Sundaresan effective restitution e_n - 1.5 mu exp(-3 mu) (seed 002, Eq. 8)."""
    return e_n - 1.5 * mu * math.exp(-3.0 * mu)


# --- radial distribution -----------------------------------------------------

def _cs(phi, phi_c):
    return (1 - 0.5 * phi) / (1 - phi) ** 3 + 0.58 * phi**2 / (phi_c - phi) ** 1.5


def _cs_prime(phi, phi_c):
    return ((2.5 - phi) / (1 - phi) ** 4
            + 0.58 * (2 * phi / (phi_c - phi) ** 1.5 + 1.5 * phi**2 / (phi_c - phi) ** 2.5))


def g0_chialvo_sundaresan(phi, phi_c: float, delta: float = 0.01):
    """(1 - phi/2)/(1 - phi)^3 + 0.58 phi^2/(phi_c - phi)^1.5, continued by its
    tangent beyond phi_c - delta."""
    phi = np.maximum(np.asarray(phi, float), 0.0)
    s = phi_c - delta
    return np.where(phi <= s, _cs(np.minimum(phi, s), phi_c),
                    _cs(s, phi_c) + _cs_prime(s, phi_c) * (phi - s))


def g0prime_chialvo_sundaresan(phi, phi_c: float, delta: float = 0.01):
    """d g0/d phi of :func:`g0_chialvo_sundaresan`."""
    phi = np.clip(np.asarray(phi, float), 0.0, phi_c - delta)
    return _cs_prime(phi, phi_c)


def g0_sinclair_jackson(phi, phi_min: float, phi_max: float):
    """v1912's SinclairJackson: 1/(1 - (min(phi, phi_min)/phi_max)^(1/3))
    (frozen above alphaMinFriction)."""
    return 1.0 / (1.0 - np.cbrt(np.minimum(np.asarray(phi, float), phi_min) / phi_max))


# --- frictional pressure -----------------------------------------------------

def _power(phi, phi_min, phi_max, eta, p):
    return phi * (phi - phi_min) ** eta / (phi_max - phi) ** p


def _power_prime(phi, phi_min, phi_max, eta, p):
    x, y = phi - phi_min, phi_max - phi
    return (x**eta + phi * eta * x ** (eta - 1)) / y**p + p * phi * x**eta / y ** (p + 1)


def pf_johnson_jackson_fr_phi(phi, Fr0_Pa: float, phi_min: float, phi_max: float,
                              eta: float = 2.0, p: float = 5.0, delta: float = 0.03):
    """Fr0 phi (phi - phi_min)^eta/(phi_max - phi)^p above phi_min, its tangent
    beyond phi_max - delta (JohnsonJacksonFrPhi)."""
    phi = np.asarray(phi, float)
    s = phi_max - delta
    inner = np.clip(phi, phi_min, s)
    law = np.where(phi <= s, _power(inner, phi_min, phi_max, eta, p),
                   _power(s, phi_min, phi_max, eta, p)
                   + _power_prime(s, phi_min, phi_max, eta, p) * (phi - s))
    return Fr0_Pa * np.where(phi > phi_min, law, 0.0)


def pf_prime_johnson_jackson_fr_phi(phi, Fr0_Pa: float, phi_min: float, phi_max: float,
                                    eta: float = 2.0, p: float = 5.0, delta: float = 0.03):
    """d p_f/d phi of :func:`pf_johnson_jackson_fr_phi`."""
    phi = np.asarray(phi, float)
    inner = np.clip(phi, phi_min, phi_max - delta)
    return Fr0_Pa * np.where(phi > phi_min, _power_prime(inner, phi_min, phi_max, eta, p), 0.0)


def pf_johnson_jackson(phi, Fr_Pa: float, phi_min: float, phi_max: float,
                       eta: float = 2.0, p: float = 5.0, delta: float = 0.03):
    """v1912's JohnsonJackson(Schaeffer) pressure: Fr (phi - phi_min)^eta /
    max(phi_max - phi, delta)^p, constant Fr."""
    phi = np.asarray(phi, float)
    return (Fr_Pa * np.maximum(phi - phi_min, 0.0) ** eta
            / np.maximum(phi_max - phi, delta) ** p)


# --- frictional viscosity ----------------------------------------------------

def nu_schaeffer(pf_Pa, rho_kg_m3: float, gamma_dot_1_s, friction_angle_deg: float):
    """sin(phi_f) p_f / (rho gammaDot): shear stress = tan-like friction x pressure."""
    return math.sin(math.radians(friction_angle_deg)) * np.asarray(pf_Pa) / rho_kg_m3 \
        / np.asarray(gamma_dot_1_s)


def nu_mu_I(pf_Pa, rho_kg_m3: float, gamma_dot_1_s, d_m: float, mu_s: float, slope: float,
            p_I_Pa=None, low: str = "linear"):
    """mu(I) p_f/(rho gammaDot), mu = mu_s + slope I, I = gammaDot d/sqrt(p_I/rho),
    with p_I = p_f (None) or the pressure given (p_f + p_k: Granular.inertial_pressure
    'total'); below I_N Barker & Gray's branch if ``low`` is 'BarkerGray'
    (:func:`mu_of_I`, Granular.mu_I_low)."""
    pk = np.asarray(pf_Pa) / rho_kg_m3
    pi = pk if p_I_Pa is None else np.maximum(np.asarray(p_I_Pa) / rho_kg_m3, pk)
    gd = np.asarray(gamma_dot_1_s)
    with np.errstate(divide="ignore", invalid="ignore"):
        rate = np.where(pk > 0, pk / np.sqrt(np.where(pi > 0, pi, 1.0)), 0.0)
        nu = mu_s * pk / gd + slope * d_m * rate
        if low == "linear":
            return nu
        inum = gd * d_m / np.sqrt(np.where(pi > 0, pi, 1.0))
        I_N = barker_gray_low_branch(mu_s, slope)[0]
        return np.where((pk > 0) & (inum < I_N), mu_of_I(inum, mu_s, slope, low) * pk / gd, nu)


# --- well-posedness of mu(I) and its low-I regularisation --------------------

def ill_posedness(mu, nu):
    """Barker, Schaeffer, Bohorquez & Gray (2015, J. Fluid Mech. 779): the
    incompressible mu(I) equations are well posed (in two dimensions) where
    4 nu^2 - 4 nu + mu^2 (1 - nu/2)^2 < 0, nu = I mu'(I)/mu = d ln mu/d ln I.
    Returns the left side: negative is well posed, positive ill posed."""
    mu, nu = np.asarray(mu, float), np.asarray(nu, float)
    return 4.0 * nu**2 - 4.0 * nu + mu**2 * (1.0 - 0.5 * nu) ** 2


def _linear_ill_posedness(inum, mu_s: float, slope: float):
    mu = mu_s + slope * inum
    return ill_posedness(mu, slope * inum / mu)


def mu_I_well_posed_bound(mu_s: float, slope: float) -> float:
    """The lowest I where the linear mu = mu_s + slope I is well posed: below it
    (I -> 0, where nu -> 0 and the condition tends to mu_s^2 > 0) the
    equations are ill posed.  With seed 001's fit (0.365, 0.827): I = 0.0164;
    ValueError if the line is nowhere well posed (slope too small for mu_s)."""
    I_hi = float(np.logspace(-4, 1, 2001)[np.argmin(
        _linear_ill_posedness(np.logspace(-4, 1, 2001), mu_s, slope))])
    if _linear_ill_posedness(I_hi, mu_s, slope) >= 0:
        raise ValueError(f"mu(I) = {mu_s:g} + {slope:g} I is ill posed at every I: "
                         "no low-I branch can be matched to it")
    lo, hi = 1e-12, I_hi
    for _ in range(200):
        mid = math.sqrt(lo * hi)
        if _linear_ill_posedness(mid, mu_s, slope) > 0:
            lo = mid
        else:
            hi = mid
    return hi


def barker_gray_low_branch(mu_s: float, slope: float) -> tuple[float, float, float]:
    """(I_N, alpha, A) of Barker & Gray's (2017, J. Fluid Mech. 828) partial
    regularisation of the linear mu(I) at low I: below I_N (the linear law's
    well-posedness bound) mu = sqrt(alpha / ln(A/I)), whose nu = mu^2/(2 alpha);
    alpha and A match mu and its slope at I_N (alpha = mu_N^2/(2 nu_N),
    A = I_N exp(1/(2 nu_N))).  The branch has no yield stress (mu -> 0 as
    I -> 0, so slowly that mu(1e-6) is still about 0.8 mu_s) and is well posed
    for every I < I_N where alpha <= 2."""
    I_N = mu_I_well_posed_bound(mu_s, slope)
    mu_N = mu_s + slope * I_N
    nu_N = slope * I_N / mu_N
    return I_N, mu_N**2 / (2.0 * nu_N), I_N * math.exp(1.0 / (2.0 * nu_N))


def mu_of_I(inum, mu_s: float, slope: float, low: str = "linear"):
    """mu = mu_s + slope I, or ('BarkerGray') Barker & Gray's branch below I_N."""
    inum = np.asarray(inum, float)
    lin = mu_s + slope * inum
    if low == "linear":
        return lin
    if low != "BarkerGray":
        raise ValueError(f"mu(I) low-I form {low!r}: choose 'linear' or 'BarkerGray'")
    I_N, alpha, A = barker_gray_low_branch(mu_s, slope)
    with np.errstate(divide="ignore"):
        bg = np.sqrt(alpha / np.log(A / np.maximum(inum, 1e-300)))
    return np.where(inum < I_N, bg, lin)


# --- nonlocal granular fluidity ----------------------------------------------

FOAM_SMALL = 1.0e-15
"""OpenFOAM's SMALL (double precision)."""


def fluidity_coefficients(g_old_1_s, pf_kin, pI_kin, gamma_dot_1_s, d_m: float, mu_s: float,
                          b: float, A: float, max_nut_m2_s: float):
    """The cell coefficients of the nonlocal fluidity equation as the solver
    linearises it about the last fluidity g_old (ChialvoSundaresanKineticTheory,
    fluidity on): laplacian(chi_f g) - coeff g = -source, with mu = gammaDot/g_old,
    1/xi^2 = chi |mu - mu_s|/(A d)^2, c = sqrt(p_I)/(b d) and, where mu > mu_s,
    g_loc = c (1 - mu_s g/gammaDot) taken implicitly.  Kinematic pressures (m2/s2).
    Returns (chi, coeff, source, g_floor); chi = 1 where p_f > 0."""
    pf = np.asarray(pf_kin, float)
    gd = np.asarray(gamma_dot_1_s, float)
    chi = (pf > 0).astype(float)
    g_floor = pf / max_nut_m2_s + FOAM_SMALL
    c = np.sqrt(np.maximum(np.asarray(pI_kin, float), pf)) / (b * d_m)
    mu = gd / np.maximum(np.asarray(g_old_1_s, float), g_floor)
    flowing = (mu > mu_s).astype(float)
    inv_xi2 = chi * np.abs(mu - mu_s) / (A * d_m) ** 2
    coeff = inv_xi2 * (1.0 + flowing * c * mu_s / (gd + FOAM_SMALL)) + (1.0 - chi) / d_m**2
    return chi, coeff, flowing * inv_xi2 * c, g_floor


def fluidity_periodic_column(pf_kin, pI_kin, gamma_dot_1_s, d_m: float, dy_m: float,
                             mu_s: float, b: float, A: float, max_nut_m2_s: float,
                             relax: float, iterations: int = 100, g0=None):
    """The solver's fluidity iteration on a periodic column of equal cells (the
    box): ``iterations`` linear solves, each about the last g (start 0) and
    under-relaxed, g = g_old + relax (g_solved - g_old).
    Returns (g, nu_f = chi p_f/max(g, g_floor))."""
    pf = np.asarray(pf_kin, float)
    n = len(pf)
    g = np.zeros(n) if g0 is None else np.asarray(g0, float)
    for _ in range(iterations):
        chi, coeff, src, _ = fluidity_coefficients(g, pf, pI_kin, gamma_dot_1_s, d_m,
                                                   mu_s, b, A, max_nut_m2_s)
        # faces i+1/2 (the last wraps to cell 0): coupled only between dense cells
        face = ((chi + np.roll(chi, -1)) / 2 > 0.999).astype(float) / dy_m**2
        M = np.diag(-coeff - face - np.roll(face, 1))
        idx = np.arange(n)
        M[idx, (idx + 1) % n] += face
        M[idx, (idx - 1) % n] += np.roll(face, 1)
        g = g + relax * (np.maximum(np.linalg.solve(M, -src), 0.0) - g)
    return g, (pf > 0) * pf / np.maximum(g, pf / max_nut_m2_s + FOAM_SMALL)


def inertial_number(p_Pa, rho_kg_m3: float, gamma_dot_1_s, d_m: float):
    """gammaDot d / sqrt(p/rho), p the pressure of mu(I) (p_f, or p_f + p_k)."""
    return np.asarray(gamma_dot_1_s) * d_m / np.sqrt(np.asarray(p_Pa) / rho_kg_m3)


# --- kinetic theory (Lun et al. stresses, Gidaspow viscosity) -----------------

def mean_free_path(phi, g0, d_m: float):
    """Mean free path d/(6 sqrt2 phi g0) of hard spheres (Chapman-Enskog)."""
    return d_m / (6.0 * math.sqrt(2.0) * np.asarray(phi, float) * np.asarray(g0, float))


def mean_free_path_factor(phi, g0, d_m: float, L_m: float):
    """f_l = 1/(1 + l/L): the kinetic (streaming) transport with its mean free
    path l limited to about L (ChialvoSundaresanKineticTheory meanFreePathMax);
    1 for L <= 0 (unlimited).  Written as phi/(phi + phi_l), phi_l =
    d/(6 sqrt2 g0 L), so it is finite at phi = 0."""
    phi = np.asarray(phi, float)
    if L_m <= 0:
        return np.ones_like(phi)
    return phi / (phi + d_m / (6.0 * math.sqrt(2.0) * np.asarray(g0, float) * L_m))


def theta_algebraic_shear(phi, g0, gamma_dot_1_s, d_m: float, e: float, e_diss: float,
                          fl=1.0):
    """Algebraic granular temperature in simple shear (div u = 0): production
    tau:D by the shear viscosity = dissipation, i.e. Theta = K3 gammaDot^2/(phi K4)
    with K3 the viscosity coefficient (restitution e; its dilute term times the
    mean-free-path factor ``fl``) and K4 the dissipation coefficient (restitution
    e_diss)."""
    phi, g0 = np.asarray(phi, float), np.asarray(g0, float)
    K3 = 0.5 * d_m * ((SQRT_PI / (3 * (3 - e))) * (fl + 0.4 * (1 + e) * (3 * e - 1) * phi * g0)
                      + 1.6 * phi * g0 * (1 + e) / SQRT_PI)
    K4 = 12 * (1 - e_diss**2) * g0 / (d_m * SQRT_PI)
    return K3 * np.asarray(gamma_dot_1_s) ** 2 / (phi * K4)


def nu_gidaspow(phi, theta, g0, d_m: float, e: float, fl=1.0):
    """Gidaspow's kinetic + collisional kinematic shear viscosity (as v1912),
    its phi-independent dilute term times the mean-free-path factor ``fl``."""
    phi, g0 = np.asarray(phi, float), np.asarray(g0, float)
    return d_m * np.sqrt(theta) * (0.8 * phi**2 * g0 * (1 + e) / SQRT_PI
                                   + SQRT_PI * g0 * (1 + e) * phi**2 / 15
                                   + SQRT_PI * phi / 6
                                   + fl * 10 * SQRT_PI / (96 * (1 + e) * g0))


def granular_pressure_lun(phi, theta, g0, rho_kg_m3: float, e: float):
    """rho phi Theta (1 + 2 (1 + e) phi g0)."""
    phi = np.asarray(phi, float)
    return rho_kg_m3 * phi * np.asarray(theta) * (1 + 2 * (1 + e) * phi * np.asarray(g0))

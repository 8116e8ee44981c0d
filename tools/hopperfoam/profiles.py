# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""Outlet and profile analysis of seed 002 ("The role of the hopper angle in silos").

Plain functions over numpy arrays (no OpenFOAM, no file I/O).  z is measured up
from the outlet plane, r from the axis; v_z < 0 is downward; g = 9.81 m/s2.

1. Self-similar outlet profiles (x = r / R):
       v_z(r) = v_c (1 - x^2)^a,      phi(r) = phi_c (1 - x^2)^b.
2. Radial outlet velocity, nearly linear in r:  v_r = s r.
3. Centreline acceleration a_z = v_z dv_z/dz and
       gamma = (1 / (g R)) int_0^top (-a_z) dz  ( = (v_z(0)^2 - v_z(top)^2) / (2 g R) ),
   positive for material accelerating downward; cross-check gamma_vc = v_c^2 / (2 g R).
4. Flow rate (Eq. 7), from W = int rho_M phi |v_z| 2 pi r dr over the outlet disc
   with the profiles of 1 and v_c = sqrt(2 gamma g R):
       W = pi rho_M sqrt(2 g) sqrt(gamma) phi_c R^2.5 / (1 + a + b).
5. Nedderman-Tuzun kinematic model:  v_z(r, z) = Q / (4 pi B z) exp(-r^2 / (4 B z)),
   at one height a Gaussian v_0 exp(-r^2 / (4 B z)) of width sigma = sqrt(2 B z).
6. Stagnant zone: |v| < fraction x centreline speed at the same height; funnel
   flow when such points touch the wall (r > 0.9 R_wall(z)) above the outlet.
7. Beverloo over outlet radii:  W = C rho_B sqrt(g) (D - k d)^2.5, D = 2 R.
8. Mankoc packing fraction at the outlet centre:  phi_c(R) = phi_inf (1 - alpha1 exp(-alpha2 R)),
   R in mm (seed 002: phi_inf 0.561, alpha1 0.578, alpha2 0.358 / mm).

Nonlinear fits share one least-squares call (:func:`_least_squares`:
scipy.optimize.least_squares, MINPACK's Levenberg-Marquardt, with the analytic
Jacobians); standard errors come from the covariance s^2 (J^T W J)^-1 with the
residual variance s^2 over n - p degrees of freedom.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable

import numpy as np
from scipy import optimize

G = 9.81  # m/s2
_U_MIN = 1e-9  # points with 1 - (r/R)^2 at or below this are left out of the profile fits


# ------------------------------------------------------------ helpers

def _arrays(min_points: int, **named) -> list[np.ndarray]:
    """Each keyword as a finite 1-D float array; all of one length >= ``min_points``."""
    out: list[np.ndarray] = []
    for name, x in named.items():
        a = np.asarray(x, dtype=float).ravel()
        if a.size < min_points:
            raise ValueError(f"{name}: need at least {min_points} points, got {a.size}")
        if not np.all(np.isfinite(a)):
            raise ValueError(f"{name} contains NaN or inf")
        if out and a.size != out[0].size:
            raise ValueError(f"{name} has {a.size} values, {next(iter(named))} has {out[0].size}")
        out.append(a)
    return out


def _positive(value: float, name: str) -> float:
    value = float(value)
    if not (math.isfinite(value) and value > 0):
        raise ValueError(f"{name} must be finite and > 0, got {value}")
    return value


def _data_sign(y: np.ndarray, name: str) -> float:
    """+1 or -1: the sign of the data (a downward v_z is negative)."""
    total = float(np.sum(y))
    if total == 0.0:
        raise ValueError(f"{name} has no sign (all zero or cancelling)")
    return math.copysign(1.0, total)


@dataclass(frozen=True)
class _LSQResult:
    params: np.ndarray
    cov: np.ndarray  # s^2 (J^T W J)^-1; NaN when there are no degrees of freedom left
    residuals: np.ndarray  # model - data, unweighted


_TOL = 1e-15  # ftol, xtol and gtol of MINPACK's lmder (> machine epsilon): converged to rounding


def _least_squares(model: Callable[[np.ndarray], np.ndarray],
                   jacobian: Callable[[np.ndarray], np.ndarray],
                   p0, y: np.ndarray, weights: np.ndarray | None = None) -> _LSQResult:
    """Minimise sum w (model(p) - y)^2 from ``p0`` with the analytic ``jacobian``.

    scipy.optimize.least_squares, method "lm" (MINPACK's Levenberg-Marquardt,
    unconstrained; the damping scaled by the Jacobian's column norms, so it is
    invariant to the parameters' scales).
    """
    sw = np.ones_like(y) if weights is None else np.sqrt(weights)
    res = optimize.least_squares(lambda p: sw * (model(p) - y), np.asarray(p0, dtype=float),
                                 jac=lambda p: sw[:, None] * jacobian(p), method="lm",
                                 x_scale="jac", ftol=_TOL, xtol=_TOL, gtol=_TOL, max_nfev=4000)
    p = res.x
    if not (res.success and np.all(np.isfinite(p)) and np.isfinite(res.cost)):
        raise RuntimeError(f"least-squares fit did not converge: {res.message}")
    n, m = y.size, p.size
    if n > m:  # (J^T W J)^-1 = V S^-2 V^T, J = U S V^T (SVD: no squared condition)
        _, sv, Vt = np.linalg.svd(res.jac, full_matrices=False)
        with np.errstate(divide="ignore"):
            cov = (Vt.T / sv ** 2) @ Vt * (float(res.fun @ res.fun) / (n - m))
    else:
        cov = np.full((m, m), np.nan)
    return _LSQResult(params=p, cov=cov, residuals=model(p) - y)


def _se(cov: np.ndarray) -> np.ndarray:
    return np.sqrt(np.diag(cov))


def _line(x: np.ndarray, y: np.ndarray, w: np.ndarray | None = None) -> tuple[float, float]:
    """(slope, intercept) of the (weighted) least-squares line."""
    slope, intercept = np.polyfit(x, y, 1, w=None if w is None else np.sqrt(w))
    return float(slope), float(intercept)


# ------------------------------------------------------------ 1. self-similar profiles

@dataclass(frozen=True)
class SelfSimilarFit:
    c: float  # prefactor in the units of y (v_c in m/s with the data's sign, or phi_c)
    exponent: float  # a for v_z, b for phi
    c_se: float
    exponent_se: float
    rel_rms: float  # RMS residual / |c|
    n_points: int


def fit_self_similar(r_m, y, R_m: float, weights=None) -> SelfSimilarFit:
    """Fit y = c (1 - (r/R)^2)^e for (c, e) on the points with r < R.

    Points with 1 - (r/R)^2 <= 1e-9 (the rim and beyond) are left out.  ``weights``
    (optional, >= 0, e.g. 1/sigma^2 or cell areas) weight the squared residuals.
    """
    if weights is None:
        weights = np.ones(np.size(r_m))
    r, yy, w = _arrays(1, r_m=r_m, y=y, weights=weights)
    R = _positive(R_m, "R_m")
    if np.any(w < 0):
        raise ValueError("weights must be >= 0")
    u = 1.0 - (r / R) ** 2
    keep = u > _U_MIN
    u, yy, w = u[keep], yy[keep], w[keep]
    if u.size < 3:
        raise ValueError(f"r_m: need at least 3 points with r < R_m, got {u.size}")
    if np.ptp(u) == 0:
        raise ValueError("r_m: need at least 2 distinct radii below R_m")
    # fit the magnitude s*y > 0 (a downward v_z is negative) and give c the data's sign
    s = _data_sign(yy, "y")
    ym = s * yy
    lnu = np.log(u)
    pos = ym > 0
    if np.count_nonzero(pos) >= 2 and np.ptp(lnu[pos]) > 0:
        # start from the line ln y = ln c + e ln u
        e0, lnc0 = _line(lnu[pos], np.log(ym[pos]), w[pos])
    else:
        e0, lnc0 = 1.0, math.log(float(np.max(np.abs(ym))))

    def model(p):
        return p[0] * u ** p[1]

    def jac(p):
        ue = u ** p[1]
        return np.column_stack([ue, p[0] * ue * lnu])

    fit = _least_squares(model, jac, [math.exp(lnc0), e0], ym, w)
    c, e = fit.params
    c_se, e_se = _se(fit.cov)
    rms = float(np.sqrt(np.mean(fit.residuals ** 2)))
    return SelfSimilarFit(c=s * float(c), exponent=float(e), c_se=float(c_se),
                          exponent_se=float(e_se), rel_rms=rms / abs(float(c)),
                          n_points=int(u.size))


# ------------------------------------------------------------ 2. radial velocity

@dataclass(frozen=True)
class LinearFit:
    slope_per_s: float  # dv_r/dr, 1/s
    slope_se_per_s: float
    rel_rms: float  # RMS residual / RMS of v_r


def fit_linear_through_origin(r_m, v_r_m_s) -> LinearFit:
    """Least-squares v_r = s r (no intercept); the SE uses n - 1 degrees of freedom."""
    r, v = _arrays(2, r_m=r_m, v_r_m_s=v_r_m_s)
    srr = float(r @ r)
    if srr == 0:
        raise ValueError("r_m: all radii are zero")
    slope = float(r @ v) / srr
    res = v - slope * r
    se = math.sqrt(float(res @ res) / (r.size - 1) / srr)
    v_rms = float(np.sqrt(np.mean(v ** 2)))
    rms = float(np.sqrt(np.mean(res ** 2)))
    return LinearFit(slope_per_s=slope, slope_se_per_s=se,
                     rel_rms=rms / v_rms if v_rms > 0 else 0.0)


# ------------------------------------------------------------ 3. gamma

@dataclass(frozen=True, eq=False)
class GammaResult:
    gamma_integral: float  # (1/(g R)) int_0^top (-a_z) dz (trapezoid over the samples)
    gamma_vc: float  # v_c^2 / (2 g R)
    v_c_m_s: float  # |v_z| at z = 0 (interpolated)
    rel_diff: float  # (gamma_integral - gamma_vc) / gamma_vc
    z_over_R: np.ndarray  # all samples, sorted by z
    a_z_over_g: np.ndarray


def centreline_gamma(z_m, v_z_m_s, R_m: float, g: float = G) -> GammaResult:
    """gamma from the centreline v_z(z) (samples in any order, any spacing).

    The samples must span z = 0 (none are extrapolated).  a_z = v_z dv_z/dz uses
    np.gradient on the sorted, possibly non-uniform z (second order); samples
    below the outlet only help the gradient at z = 0.
    """
    z, v = _arrays(3, z_m=z_m, v_z_m_s=v_z_m_s)
    R = _positive(R_m, "R_m")
    g = _positive(g, "g")
    order = np.argsort(z, kind="stable")
    z, v = z[order], v[order]
    if np.any(np.diff(z) == 0):
        raise ValueError("z_m has repeated heights")
    if not (z[0] <= 0.0 < z[-1]):
        raise ValueError(f"z_m must span the outlet z = 0, got [{z[0]:g}, {z[-1]:g}]")
    a_z = v * np.gradient(v, z, edge_order=2)
    v_c = abs(float(np.interp(0.0, z, v)))
    # integration grid: z = 0 (interpolated unless sampled) and the samples above it
    above = z > 0.0
    zi = np.concatenate([[0.0], z[above]])
    ai = np.concatenate([[np.interp(0.0, z, a_z)], a_z[above]])
    gamma_int = -float(np.sum(0.5 * (ai[1:] + ai[:-1]) * np.diff(zi))) / (g * R)
    gamma_vc = v_c ** 2 / (2.0 * g * R)
    rel = (gamma_int - gamma_vc) / gamma_vc if gamma_vc > 0 else math.nan
    return GammaResult(gamma_integral=gamma_int, gamma_vc=gamma_vc, v_c_m_s=v_c,
                       rel_diff=rel, z_over_R=z / R, a_z_over_g=a_z / g)


# ------------------------------------------------------------ 4. flow rate

def eq7_W_kg_s(rho_M_kg_m3: float, gamma: float, phi_c: float, a: float, b: float,
               R_m: float, g: float = G) -> float:
    """Eq. 7: W = pi rho_M sqrt(2 g) sqrt(gamma) phi_c R^2.5 / (1 + a + b)."""
    rho = _positive(rho_M_kg_m3, "rho_M_kg_m3")
    R = _positive(R_m, "R_m")
    g = _positive(g, "g")
    if not (math.isfinite(gamma) and gamma >= 0):
        raise ValueError(f"gamma must be finite and >= 0, got {gamma}")
    if not (math.isfinite(a + b) and 1.0 + a + b > 0):
        raise ValueError(f"a, b: need 1 + a + b > 0, got a = {a}, b = {b}")
    return math.pi * rho * math.sqrt(2 * g * gamma) * phi_c * R ** 2.5 / (1.0 + a + b)


def W_from_profiles_kg_s(r_m, v_z_m_s, phi, rho_M_kg_m3: float) -> float:
    """W = int rho_M phi |v_z| 2 pi r dr over the outlet disc (trapezoid, r sorted)."""
    r, v, p = _arrays(2, r_m=r_m, v_z_m_s=v_z_m_s, phi=phi)
    rho = _positive(rho_M_kg_m3, "rho_M_kg_m3")
    if np.any(r < 0):
        raise ValueError("r_m must be >= 0")
    order = np.argsort(r)
    f = (rho * p * np.abs(v) * 2.0 * math.pi * r)[order]
    return float(np.sum(0.5 * (f[1:] + f[:-1]) * np.diff(r[order])))


# ------------------------------------------------------------ 5. Nedderman-Tuzun

@dataclass(frozen=True)
class NTFit:
    v0_m_s: float  # centreline amplitude, with the data's sign
    B_m: float  # kinematic (diffusion) length
    v0_se_m_s: float
    B_se_m: float
    sigma_m: float  # Gaussian width sqrt(2 B z)
    Q_m3_s: float  # implied volumetric flux 4 pi B z v0 (sign of v0)
    rel_rms: float  # RMS residual / |v0|
    n_points: int


def fit_gaussian_profile(r_m, v_z_m_s, z_m: float) -> NTFit:
    """Fit v_z(r) = v0 exp(-r^2 / (4 B z)) at height z for (v0, B).

    Initial values from the line ln|v| = ln|v0| - r^2/(4 B z) through the points
    with |v| > 10 % of the largest |v|.
    """
    r, v = _arrays(3, r_m=r_m, v_z_m_s=v_z_m_s)
    r = np.abs(r)
    z = _positive(z_m, "z_m")
    s = _data_sign(v, "v_z_m_s")
    vm = s * v
    r2 = r ** 2
    big = vm > 0.1 * np.max(vm)
    if np.count_nonzero(big) < 2 or np.ptp(r2[big]) == 0:
        raise ValueError("r_m: need at least 2 distinct radii where |v_z| > 10 % of its maximum")
    slope, lnv0 = _line(r2[big], np.log(vm[big]))
    if slope >= 0:
        raise ValueError("v_z_m_s does not decay with r (no Gaussian profile)")
    B0 = -1.0 / (4.0 * z * slope)

    def model(p):
        return p[0] * np.exp(-r2 / (4.0 * p[1] * z))

    def jac(p):
        e = np.exp(-r2 / (4.0 * p[1] * z))
        return np.column_stack([e, p[0] * e * r2 / (4.0 * p[1] ** 2 * z)])

    fit = _least_squares(model, jac, [math.exp(lnv0), B0], vm)
    v0, B = (float(x) for x in fit.params)
    v0_se, B_se = (float(x) for x in _se(fit.cov))
    rms = float(np.sqrt(np.mean(fit.residuals ** 2)))
    return NTFit(v0_m_s=s * v0, B_m=B, v0_se_m_s=v0_se, B_se_m=B_se,
                 sigma_m=math.sqrt(2.0 * B * z) if B > 0 else math.nan,
                 Q_m3_s=s * 4.0 * math.pi * B * z * v0, rel_rms=rms / v0, n_points=int(r.size))


# ------------------------------------------------------------ 6. stagnant zone

def _fraction(fraction: float) -> float:
    fraction = float(fraction)
    if not (0.0 < fraction < 1.0):
        raise ValueError(f"fraction must be in (0, 1), got {fraction}")
    return fraction


def stagnant_mask(speed, centreline_speed, fraction: float = 0.01) -> np.ndarray:
    """|speed| < fraction x |centreline speed| (broadcast against each other)."""
    sp, sc = np.asarray(speed, dtype=float), np.asarray(centreline_speed, dtype=float)
    for name, a in (("speed", sp), ("centreline_speed", sc)):
        if not np.all(np.isfinite(a)):
            raise ValueError(f"{name} contains NaN or inf")
    return np.abs(sp) < _fraction(fraction) * np.abs(sc)


@dataclass(frozen=True)
class FlowClassification:
    verdict: str
    """"funnel flow" or "mass flow"."""
    stagnant_wall_fraction: float  # stagnant share of the wall-adjacent points above the outlet
    z_min_m: float  # lowest stagnant wall-adjacent point (NaN if none)
    z_max_m: float  # highest stagnant wall-adjacent point (NaN if none)
    n_wall_points: int

    @property
    def funnel(self) -> bool:
        return self.verdict == "funnel flow"


def classify_flow(r_m, z_m, speed_m_s,
                  wall_r_of_z: Callable[[np.ndarray], np.ndarray],
                  centreline_speed_of_z: Callable[[np.ndarray], np.ndarray],
                  fraction: float = 0.01) -> FlowClassification:
    """Mass or funnel flow from the speed at points (r, z) of the granular bed.

    Wall-adjacent: above the outlet (z > 0) and in the outer 10 % of the local
    radius, r > 0.9 wall_r_of_z(z).  Funnel flow when any wall-adjacent point is
    stagnant (:func:`stagnant_mask` against centreline_speed_of_z(z)); the
    z-extent is that of the stagnant wall-adjacent points.
    """
    r, z, sp = _arrays(1, r_m=r_m, z_m=z_m, speed_m_s=speed_m_s)
    r = np.abs(r)
    fraction = _fraction(fraction)
    Rw = np.broadcast_to(np.asarray(wall_r_of_z(z), dtype=float), z.shape)
    vc = np.broadcast_to(np.asarray(centreline_speed_of_z(z), dtype=float), z.shape)
    if not np.all(np.isfinite(Rw) & (Rw > 0)):
        raise ValueError("wall_r_of_z must return finite radii > 0")
    if not np.all(np.isfinite(vc)):
        raise ValueError("centreline_speed_of_z returned NaN or inf")
    wall = (z > 0.0) & (r > 0.9 * Rw)
    n_wall = int(np.count_nonzero(wall))
    if n_wall == 0:
        raise ValueError("r_m, z_m: no points above the outlet within 10 % of wall_r_of_z")
    dead = wall & stagnant_mask(sp, vc, fraction)
    n_dead = int(np.count_nonzero(dead))
    zmin, zmax = (float(z[dead].min()), float(z[dead].max())) if n_dead else (math.nan, math.nan)
    return FlowClassification(verdict="funnel flow" if n_dead else "mass flow",
                              stagnant_wall_fraction=n_dead / n_wall,
                              z_min_m=zmin, z_max_m=zmax, n_wall_points=n_wall)


# ------------------------------------------------------------ 7. Beverloo

@dataclass(frozen=True)
class BeverlooFit:
    C: float
    k: float
    C_se: float
    k_se: float
    rel_rms: float  # RMS of (W_fit - W) / W


def fit_beverloo(R_m, W_kg_s, d_p_m: float, rho_B_kg_m3: float, g: float = G) -> BeverlooFit:
    """Fit W = C rho_B sqrt(g) (2R - k d)^2.5 for (C, k) over >= 3 outlet radii.

    Start: W^0.4 = (C rho_B sqrt g)^0.4 (D - k d) is a line in D, slope A and
    intercept -A k d; then least squares on W itself, in relative residuals
    (W_fit - W) / W, since the rates span an order of magnitude and their
    errors scale with W.
    """
    R, W = _arrays(3, R_m=R_m, W_kg_s=W_kg_s)
    if np.any(R <= 0):
        raise ValueError("R_m must be > 0")
    if np.any(W <= 0):
        raise ValueError("W_kg_s must be > 0")
    if np.ptp(R) == 0:
        raise ValueError("R_m: need at least 2 distinct radii")
    d = _positive(d_p_m, "d_p_m")
    K = _positive(rho_B_kg_m3, "rho_B_kg_m3") * math.sqrt(_positive(g, "g"))
    D = 2.0 * R
    A, b0 = _line(D, W ** 0.4)
    if A <= 0:
        raise ValueError("W_kg_s does not grow with R_m")
    p0 = [A ** 2.5 / K, -b0 / (A * d)]

    def model(p):
        return p[0] * K * np.maximum(D - p[1] * d, 0.0) ** 2.5

    def jac(p):
        h = np.maximum(D - p[1] * d, 0.0)
        return np.column_stack([K * h ** 2.5, -2.5 * p[0] * K * d * h ** 1.5])

    fit = _least_squares(model, jac, p0, W, weights=W ** -2.0)
    C, k = (float(x) for x in fit.params)
    C_se, k_se = (float(x) for x in _se(fit.cov))
    return BeverlooFit(C=C, k=k, C_se=C_se, k_se=k_se,
                       rel_rms=float(np.sqrt(np.mean((fit.residuals / W) ** 2))))


# ------------------------------------------------------------ 8. Mankoc

@dataclass(frozen=True)
class MankocFit:
    phi_inf: float
    alpha1: float
    alpha2_per_mm: float
    phi_inf_se: float
    alpha1_se: float
    alpha2_se_per_mm: float


def fit_mankoc(R_mm, phi_c) -> MankocFit:
    """Fit phi_c(R) = phi_inf (1 - alpha1 exp(-alpha2 R)), R in mm, over >= 3 radii.

    Start: phi_inf = 1.02 x the largest phi_c, then the line
    ln(1 - phi_c/phi_inf) = ln alpha1 - alpha2 R.  With exactly 3 points the fit
    is exact (no degrees of freedom) and the standard errors are NaN.
    """
    R, phi = _arrays(3, R_mm=R_mm, phi_c=phi_c)
    if np.any(R <= 0):
        raise ValueError("R_mm must be > 0")
    if np.any((phi <= 0) | (phi >= 1)):
        raise ValueError("phi_c must be in (0, 1)")
    if np.unique(R).size < 3:
        raise ValueError("R_mm: need at least 3 distinct radii")
    phi_inf0 = 1.02 * float(np.max(phi))
    slope, ln_a1 = _line(R, np.log(1.0 - phi / phi_inf0))
    a2_0 = -slope if slope < 0 else 1.0 / float(np.mean(R))
    p0 = [phi_inf0, math.exp(ln_a1) if slope < 0 else 0.5, a2_0]

    def model(p):
        return p[0] * (1.0 - p[1] * np.exp(-p[2] * R))

    def jac(p):
        e = np.exp(-p[2] * R)
        return np.column_stack([1.0 - p[1] * e, -p[0] * e, p[0] * p[1] * R * e])

    fit = _least_squares(model, jac, p0, phi)
    p = [float(x) for x in fit.params]
    se = [float(x) for x in _se(fit.cov)]
    return MankocFit(phi_inf=p[0], alpha1=p[1], alpha2_per_mm=p[2],
                     phi_inf_se=se[0], alpha1_se=se[1], alpha2_se_per_mm=se[2])

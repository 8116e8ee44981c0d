# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""Classical discharge laws (seeds 000-002; shared/reference/README.md), plain functions.

Angles in degrees from the vertical (90 = flat bottom).  Each law holds for one
hopper shape, and the shape says which applies (:mod:`hopperfoam.shape`:
discharge_ratio, beverloo_kg_s, mass_flow_limit_deg): the conical hopper's
Brown-Richards, Beverloo of a circular orifice and Jenike's conical limit; the
plane wedge's Brown ratio (derived here the way Brown's cone is), the slot form
of Beverloo, Jenike's plane limit and Savage's radial flow (seed 001 Eqs. 3-5,
integrated in closed form).  No accepted law exists for a pyramid (seed 003).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

BEVERLOO_C = 0.58
"""Beverloo's constant of a circular orifice (seed 002; shared/reference)."""
BEVERLOO_SLOT_C = 1.03
"""The constant of the slot form, W = C rho_B sqrt(g) L (D_o - k d)^1.5, as
Nedderman (1992, Statics and kinematics of granular materials, ch. 10) quotes it
for long slots.  Not from the seeds (seed 001 fits only the exponent and the
empty annulus alpha): a literature value to be read with that caveat."""


def brown_richards_ratio(alpha_deg):
    """W(alpha) / W(90) = (1 - cos^1.5 alpha) / sin^2.5 alpha (Brown-Richards, conical hopper)."""
    a = np.radians(np.asarray(alpha_deg, dtype=float))
    return (1.0 - np.cos(a) ** 1.5) / np.sin(a) ** 2.5


def beverloo_kg_s(D_m: float, d_p_m: float, rho_bulk_kg_m3: float, C: float = BEVERLOO_C,
                  k: float = 1.5, g_m_s2: float = 9.81) -> float:
    """Beverloo: W = C rho_B sqrt(g) (D - k d)^2.5 (D the diameter of a circular orifice)."""
    return C * rho_bulk_kg_m3 * math.sqrt(g_m_s2) * max(D_m - k * d_p_m, 0.0) ** 2.5


def jenike_conical_mass_flow_limit_deg(wall_friction_angle_deg: float,
                                       internal_friction_angle_deg: float) -> float:
    """Largest conical-hopper half-angle (from the vertical) that still gives mass
    flow: Jenike's boundary for a conical hopper in the closed form of Arnold &
    McLean (1976), theta_c = 90 - arccos[(1 - sin d_e)/(2 sin d_e)]/2 - delta_w
    (d_e the effective angle of internal friction, delta_w the angle of wall
    friction, degrees).  Above it stagnant zones appear (funnel flow).  Seed 000
    (ch. 4) quotes Jenike's plane-hopper limit min(90 - delta_w, 60) deg, and
    reports that with a vertical bin on top stagnant material appears earlier."""
    de = math.radians(internal_friction_angle_deg)
    arg = (1.0 - math.sin(de)) / (2.0 * math.sin(de))
    if not (0.0 < internal_friction_angle_deg < 90.0) or arg > 1.0:
        raise ValueError(f"internal_friction_angle_deg = {internal_friction_angle_deg}: "
                         "Jenike's conical boundary needs an effective angle of internal "
                         "friction between about 19.5 and 90 deg")
    return 90.0 - 0.5 * math.degrees(math.acos(arg)) - wall_friction_angle_deg


def carleton_air_ratio(D_m: float, d_p_m: float, rho_p_kg_m3: float, rho_air_kg_m3: float,
                       mu_air_Pa_s: float, half_angle_deg: float = 90.0,
                       g_m_s2: float = 9.81) -> float:
    """The interstitial air's effect on the discharge by Carleton's (1972, Powder
    Technol. 6, 91) correlation for the mean particle speed v at the orifice,

        4 v^2 sin(theta)/D + 15 rho_f^(2/3) mu^(1/3) v^(4/3)/(rho_p d^(5/3)) = g,

    the second term the drag of the air drawn through the accelerating bed
    (theta the half-angle, 90 deg for a flat bottom): returns v with air over v
    without it (the air term dropped), which is W's ratio at a fixed outlet
    solid fraction."""
    if not (D_m > 0 and d_p_m > 0 and rho_p_kg_m3 > 0 and 0 < half_angle_deg <= 90):
        raise ValueError("carleton_air_ratio needs D_m, d_p_m, rho_p_kg_m3 > 0 and a "
                         "half-angle in (0, 90] deg")
    a = 4.0 * math.sin(math.radians(half_angle_deg)) / D_m
    b = 15.0 * rho_air_kg_m3 ** (2 / 3) * mu_air_Pa_s ** (1 / 3) / (rho_p_kg_m3 * d_p_m ** (5 / 3))
    v_dry = math.sqrt(g_m_s2 / a)
    lo, hi = 0.0, v_dry
    for _ in range(200):  # a v^2 + b v^(4/3) rises with v: bisection
        v = 0.5 * (lo + hi)
        lo, hi = (v, hi) if a * v * v + b * v ** (4 / 3) < g_m_s2 else (lo, v)
    return 0.5 * (lo + hi) / v_dry


# ------------------------------------------------------------ plane hoppers (seeds 000, 001)

def _sqrt_cos_integral(beta_rad):
    """int_0^beta sqrt(cos t) dt, an incomplete elliptic integral: with t = beta - s^2
    the integrand 2 s sqrt(cos(beta - s^2)) is smooth up to beta = pi/2 (where
    sqrt(cos t) has an infinite slope), so 40 Gauss-Legendre points in s give it to
    round-off."""
    x, w = np.polynomial.legendre.leggauss(40)
    b = np.asarray(beta_rad, float)[..., None]
    top = np.sqrt(b)
    sq = 0.5 * top * (x + 1.0)
    return np.sum(0.5 * top * w * 2.0 * sq * np.sqrt(np.maximum(np.cos(b - sq**2), 0.0)), axis=-1)


def brown_plane_ratio(alpha_deg):
    """W(alpha) / W(90) of a plane wedge by Brown's minimum-energy argument, derived
    here as for the cone: on the arc r0 = R / sin(alpha) through the slot's edges
    the flow is radial, v = A / r (continuity in a wedge), and the energy
    v^2/2 + g r cos(theta) is stationary in r there, so v^2 = g r0 cos(theta).
    The flux per unit depth 2 r0^1.5 sqrt(g) int_0^alpha sqrt(cos t) dt, over its
    value at 90 deg:

        sin(alpha)^-1.5 int_0^alpha sqrt(cos t) dt / int_0^(pi/2) sqrt(cos t) dt.

    (The cone's same steps, v = A / r^2, give v^2 = g r0 cos(theta) / 2 and
    Brown-Richards' (1 - cos^1.5 alpha) / sin^2.5 alpha: seed 000, ch. 2.)"""
    a = np.radians(np.asarray(alpha_deg, dtype=float))
    return _sqrt_cos_integral(a) / np.sin(a) ** 1.5 / _sqrt_cos_integral(math.pi / 2)


def beverloo_slot_kg_s(D_o_m: float, L_m: float, d_p_m: float, rho_bulk_kg_m3: float,
                       C: float = BEVERLOO_SLOT_C, k: float = 1.5,
                       g_m_s2: float = 9.81) -> float:
    """Beverloo's law of a slot of width D_o and length L >> D_o:
    W = C rho_B sqrt(g) L (D_o - k d)^1.5 (the 2D form seed 001 fits, Fig. 12)."""
    return C * rho_bulk_kg_m3 * math.sqrt(g_m_s2) * L_m * max(D_o_m - k * d_p_m, 0.0) ** 1.5


def jenike_plane_mass_flow_limit_deg(wall_friction_angle_deg: float) -> float:
    """Jenike's largest plane-hopper half-angle of mass flow as seed 000 (ch. 4)
    quotes it: min(90 - delta_w, 60) deg, a limit for a hopper without a bin;
    seed 000 measured that a vertical bin on top brings stagnant material at
    smaller angles (its Table I: theta_w1 = 30, theta_w2 = 50 deg for glass beads)."""
    if not 0.0 <= wall_friction_angle_deg < 90.0:
        raise ValueError(f"wall_friction_angle_deg = {wall_friction_angle_deg}: must be in [0, 90)")
    return min(90.0 - wall_friction_angle_deg, 60.0)


def stress_ratio(internal_friction_angle_deg: float) -> float:
    """k = sigma_thetatheta / sigma_rr = (1 + sin beta) / (1 - sin beta) (seed 001 Eq. 4)."""
    s = math.sin(math.radians(internal_friction_angle_deg))
    return (1.0 + s) / (1.0 - s)


def _x_pow_minus_x_over(k: float, x):
    """(x^(k-1) - x) / (k - 2), continuous through k = 2 (where it is x ln x)."""
    x = np.asarray(x, float)
    if abs(k - 2.0) < 1e-12:
        return x * np.log(x)
    return x * np.expm1((k - 2.0) * np.log(x)) / (k - 2.0)


@dataclass(frozen=True)
class RadialFlow:
    """Savage's radial flow in a wedge with frictionless walls and radial gravity
    (seed 001, Eqs. 3-5): v_r = -A / r, sigma_thetatheta = k sigma_rr, and

        d sigma_rr/dr - (k - 1) sigma_rr / r = -rho g + rho A^2 / r^3,

    integrated in closed form (derived here): with the integrating factor
    r^(1-k),

        sigma_rr(r) = rho [ g r / (k - 2) - A^2 / ((k + 1) r^2) + C r^(k-1) ],

    and sigma_rr = 0 at the exit r1 and at the free surface r2 (x = r2 / r1)
    give A^2 = (k + 1) g r1^3 X / (x^(k-1) - x^-2), X = (x^(k-1) - x) / (k - 2)
    (x ln x at k = 2), and C = (A^2 / ((k + 1) r1^2) - g r1 / (k - 2)) r1^(1-k).
    r measured from the wedge's apex; rho the bulk density."""

    r1_m: float
    r2_m: float
    k: float
    rho_kg_m3: float
    g_m_s2: float = 9.81

    def __post_init__(self) -> None:
        if not (0 < self.r1_m < self.r2_m and self.k > 1 and self.rho_kg_m3 > 0):
            raise ValueError(f"RadialFlow needs 0 < r1 < r2 and k > 1 (r1 = {self.r1_m}, "
                             f"r2 = {self.r2_m}, k = {self.k})")

    @property
    def A_m2_s(self) -> float:
        """The constant of v_r = -A / r."""
        k, r1, x = self.k, self.r1_m, self.r2_m / self.r1_m
        X = float(_x_pow_minus_x_over(k, x))
        return math.sqrt((k + 1.0) * self.g_m_s2 * r1**3 * X / (x ** (k - 1.0) - x**-2))

    def sigma_rr_Pa(self, r_m):
        """The radial normal stress (compressive positive) at r."""
        k, r1, g, A2 = self.k, self.r1_m, self.g_m_s2, self.A_m2_s**2
        r = np.asarray(r_m, float)
        a = A2 / (k + 1.0)
        # g r/(k-2) + C r^(k-1) with C from sigma(r1) = 0, written continuously in k:
        # g r1 [(r/r1) - (r/r1)^(k-1)]/(k-2) ... = -g r1 X(r/r1) + a/r1^2 (r/r1)^(k-1)
        xr = r / r1
        return self.rho_kg_m3 * (-g * r1 * _x_pow_minus_x_over(k, xr) - a / r**2
                                 + a / r1**2 * xr ** (k - 1.0))

    def W_kg_s(self, half_angle_deg: float, depth_m: float) -> float:
        """The flux through an arc of the wedge: rho A 2 theta_w b."""
        return self.rho_kg_m3 * self.A_m2_s * 2.0 * math.radians(half_angle_deg) * depth_m

# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""Classical discharge laws (seed 002; shared/reference/README.md), plain functions.

Angles in degrees from the vertical (90 = flat bottom).  Each law holds for one
hopper shape: these are the conical hopper's with its circular orifice.  The
shape says which law applies (:mod:`hopperfoam.shape`: ConicalHopper's
discharge_ratio, beverloo_kg_s, mass_flow_limit_deg), so a plane-wedge hopper's
own forms (Brown-Richards' plane hopper, the 2D Beverloo of a slot, Jenike's
plane limit) join here under their own names, and the analysis asks the shape.
"""

from __future__ import annotations

import math

import numpy as np


def brown_richards_ratio(alpha_deg):
    """W(alpha) / W(90) = (1 - cos^1.5 alpha) / sin^2.5 alpha (Brown-Richards, conical hopper)."""
    a = np.radians(np.asarray(alpha_deg, dtype=float))
    return (1.0 - np.cos(a) ** 1.5) / np.sin(a) ** 2.5


def beverloo_kg_s(D_m: float, d_p_m: float, rho_bulk_kg_m3: float, C: float = 0.58,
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

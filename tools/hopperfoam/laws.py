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

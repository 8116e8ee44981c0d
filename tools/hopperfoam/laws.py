"""Classical discharge laws (seed 002; shared/reference/README.md), plain functions.

Angles in degrees from the vertical (90 = flat bottom).
"""

from __future__ import annotations

import math

import numpy as np


def brown_richards_ratio(alpha_deg):
    """W(alpha) / W(90) = (1 - cos^1.5 alpha) / sin^2.5 alpha (Brown-Richards)."""
    a = np.radians(np.asarray(alpha_deg, dtype=float))
    return (1.0 - np.cos(a) ** 1.5) / np.sin(a) ** 2.5


def beverloo_kg_s(D_m: float, d_p_m: float, rho_bulk_kg_m3: float, C: float = 0.58,
                  k: float = 1.5, g_m_s2: float = 9.81) -> float:
    """Beverloo: W = C rho_B sqrt(g) (D - k d)^2.5 (D the orifice diameter)."""
    return C * rho_bulk_kg_m3 * math.sqrt(g_m_s2) * max(D_m - k * d_p_m, 0.0) ** 2.5

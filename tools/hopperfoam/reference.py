# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""The measurements the model is judged against, in one place (seed 002 and
shared/reference): each value with its error and where it comes from."""

from __future__ import annotations

W90_R_M = 0.010
"""Orifice radius of the measured flat-silo discharge (seed 002)."""
W90_G_S, W90_ERR_G_S = 142.33, 0.47
"""Seed 002, flat silo at R = 10 mm: mean of three runs (142.16, 142.86, 141.97 g/s)
and their standard deviation."""
PHI_BULK, PHI_BULK_ERR = 0.62, 0.02
"""Seed 002: measured bulk solid fraction of the glass beads in the silo."""


W90_SHAPE = "conical"
"""The measured silo's shape (a results record's hopper_shape): a cylinder, here
flat-bottomed (seed 002)."""


def measured_W_g_s(alpha_deg: float, R_m: float, hopper_shape: str = W90_SHAPE) -> float | None:
    """The measured discharge rate of a scene, where there is one (the flat
    cylindrical silo at R = 10 mm), else None (a plane or pyramidal bin of the
    same numbers is another silo)."""
    if hopper_shape != W90_SHAPE:
        return None
    return W90_G_S if alpha_deg == 90.0 and abs(R_m - W90_R_M) < 1e-9 else None

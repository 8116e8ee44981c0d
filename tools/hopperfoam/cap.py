# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""Where the particle viscosity sits at its cap maxNut, and how fast that material moves.

The frictional (Schaeffer) viscosity sin(phi_f) p_f/(rho gammaDot) grows without
bound as the strain rate goes to zero; the kinetic-theory model caps the total
at maxNut.  Capped material is a Newtonian fluid that creeps under the bed's
shear stress instead of standing still, so dead zones and funnel flow blur
(issue 16, item 3).  Plain functions over cell arrays, plus the reader of one
written time of a case.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .folder import time_dirs
from .layout import ALPHA_FIELD, U_FIELD
from .series import read_field

BED_PHI = 0.3
"""Cells with a solid fraction above this count as bed."""
CAP_TOL = 1e-3
"""A cell is at the cap when nut >= (1 - CAP_TOL) maxNut."""


def cap_stats(nut_m2_s: np.ndarray, phi: np.ndarray, U_m_s: np.ndarray, max_nut_m2_s: float,
              bed_phi: float = BED_PHI) -> dict:
    """Fraction of bed cells at the cap and the speeds of capped and free bed cells."""
    nut, phi = np.asarray(nut_m2_s, float), np.asarray(phi, float)
    speed = np.linalg.norm(np.asarray(U_m_s, float), axis=1)
    bed = phi > bed_phi
    capped = bed & (nut >= (1.0 - CAP_TOL) * max_nut_m2_s)
    free = bed & ~capped

    def q(v: np.ndarray, p: float) -> float:
        return float(np.percentile(v, p)) if v.size else float("nan")

    return {
        "max_nut_m2_s": max_nut_m2_s,
        "bed_cells": int(bed.sum()),
        "capped_fraction": float(capped.sum() / max(bed.sum(), 1)),
        "capped_speed_median_m_s": q(speed[capped], 50),
        "capped_speed_p90_m_s": q(speed[capped], 90),
        "free_speed_median_m_s": q(speed[free], 50),
    }


def case_cap_stats(case: Path, max_nut_m2_s: float, time: str | None = None) -> dict:
    """:func:`cap_stats` at a written time of a case (default: the last one)."""
    if time is None:
        times = [d.name for d in time_dirs(case) if (d / "nut.particles").exists()
                 and float(d.name) > 0]
        if not times:
            raise FileNotFoundError(f"no written nut.particles after t = 0 in {case}")
        time = times[-1]
    out = cap_stats(read_field(case, time, "nut.particles"),
                    read_field(case, time, ALPHA_FIELD),
                    read_field(case, time, U_FIELD), max_nut_m2_s)
    out["time_s"] = float(time)
    return out

# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""Grid convergence of a scalar answer over systematically refined meshes.

Celik, Ghia, Roache, Freitas, Coleman & Raad (2008), "Procedure for estimation
and reporting of uncertainty due to discretization in CFD applications", ASME J.
Fluids Eng. 130, 078001: for three meshes with representative cell sizes
h1 < h2 < h3 (1 the finest) and answers f1, f2, f3,

    r21 = h2/h1, r32 = h3/h2, e21 = f2 - f1, e32 = f3 - f2, s = sign(e32/e21),
    p = |ln|e32/e21| + q(p)| / ln r21,  q(p) = ln((r21^p - s)/(r32^p - s)),
    f_ext = (r21^p f1 - f2)/(r21^p - 1),
    GCI_fine = Fs |(f1 - f2)/f1| / (r21^p - 1),  Fs = 1.25.

The triplet converges monotonically when 0 < e21/e32 < 1 (each step changes
the answer less than the one before, with one sign); e21/e32 < 0 is oscillatory,
e21/e32 >= 1 diverging: for both there is no order and no GCI, only the ratio.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

FS = 1.25
"""Celik et al.'s safety factor for three or more meshes."""


@dataclass(frozen=True)
class Triplet:
    """The convergence of three consecutive meshes (1 the finest)."""

    h: tuple[float, float, float]
    f: tuple[float, float, float]
    ratio: float
    """e21/e32: in (0, 1) for monotone convergence."""
    verdict: str
    """'converging', 'oscillatory', 'not converging' or 'unchanged'."""
    order: float = math.nan
    f_ext: float = math.nan
    gci_fine: float = math.nan
    """Relative: a fraction of f1."""


def observed_order(r21: float, r32: float, e21: float, e32: float,
                   iterations: int = 200) -> float:
    """Celik's fixed-point iteration for p (unequal refinement ratios)."""
    s = math.copysign(1.0, e32 / e21)
    p = abs(math.log(abs(e32 / e21))) / math.log(r21)
    for _ in range(iterations):
        q = math.log((r21**p - s) / (r32**p - s))
        p_new = abs(math.log(abs(e32 / e21)) + q) / math.log(r21)
        if abs(p_new - p) < 1e-12:
            return p_new
        p = p_new
    return p


def triplet(h: tuple[float, float, float], f: tuple[float, float, float]) -> Triplet:
    """The convergence of answers ``f`` on meshes of sizes ``h``, finest first."""
    h1, h2, h3 = h
    f1, f2, f3 = f
    if not (h1 < h2 < h3):
        raise ValueError(f"mesh sizes {h} must grow from the finest (1) to the coarsest (3)")
    e21, e32 = f2 - f1, f3 - f2
    if e32 == 0.0:
        return Triplet(h, f, math.nan, "unchanged" if e21 == 0.0 else "not converging")
    ratio = e21 / e32
    if ratio <= 0.0:
        return Triplet(h, f, ratio, "oscillatory" if ratio < 0 else "unchanged")
    if ratio >= 1.0:
        return Triplet(h, f, ratio, "not converging")
    r21, r32 = h2 / h1, h3 / h2
    p = observed_order(r21, r32, e21, e32)
    f_ext = (r21**p * f1 - f2) / (r21**p - 1.0)
    gci = FS * abs((f1 - f2) / f1) / (r21**p - 1.0)
    return Triplet(h, f, ratio, "converging", p, f_ext, gci)


def ladder(h: list[float], f: list[float]) -> list[Triplet]:
    """Every three consecutive meshes of a ladder given in any order, finest
    triplet first."""
    pairs = sorted(zip(h, f))
    out = []
    for i in range(len(pairs) - 2):
        (h1, f1), (h2, f2), (h3, f3) = pairs[i:i + 3]
        out.append(triplet((h1, h2, h3), (f1, f2, f3)))
    return out

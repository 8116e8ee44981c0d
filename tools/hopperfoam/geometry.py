# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""The silo profile in the (r, z) half-plane: corner points, blocks, grading.

Plain functions over a :class:`~hopperfoam.scene.Geometry`; no gmsh here, so
the numbers can be tested on their own.  z = 0 is the orifice plane.  The
outline is the hopper shape's (:mod:`hopperfoam.shape`: ``shape.profile``),
which also says what becomes of it -- revolved, for the conical hopper -- and
holds the volumes, the wall radius r(z) and the mesh's share of the hopper.

Block layout (all four-sided, so every block is a transfinite quad patch)::

      top    z_top  +--------+-------------------+
                    |        |                   |  siloWall (r = Rs)
                    |  core  |      outer        |
                    |        |                 / z = Hc (hopper top)
                    |        |            ---/   hopperWall (cone, or flat at 90 deg)
      orifice z = 0 +--------+ ---------/
                    |  tube  | tubeWall (r = R)
      outlet z=-Lt  +--------+
                   r=0      r=R

The core column r < R runs from the orifice to the top; the outer block lies
between r = R and the hopper + silo walls.  At alpha = 90 deg every block is a
rectangle; for a cone the outer block's corner at the orifice edge has the
angle alpha (issue 4 revisits the topology for steep cones).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .scene import Geometry


@dataclass(frozen=True)
class Grading:
    """Cells along an edge: count and geometric ratio (last / first cell size ^ 1/(n-1))."""

    cells: int
    ratio: float

    def sizes(self, length: float) -> list[float]:
        q = self.ratio
        if abs(q - 1.0) < 1e-12:
            return [length / self.cells] * self.cells
        h0 = length * (q - 1.0) / (q**self.cells - 1.0)
        return [h0 * q**i for i in range(self.cells)]


def graded_edge(length: float, h0: float, growth: float, h_max: float) -> Grading:
    """Fewest cells along an edge starting at size h0, growing by at most ``growth``
    per cell, and never larger than ``h_max``."""
    if length <= h0 * 1.5:
        return Grading(1, 1.0)
    n = max(1, math.ceil(math.log(1.0 + length * (growth - 1.0) / h0) / math.log(growth)))
    while True:
        q = _ratio_for(length, h0, n)
        if h0 * q ** (n - 1) <= h_max * (1 + 1e-9) or q <= 1.0 + 1e-9:
            return Grading(n, max(q, 1.0))
        n += 1


def _ratio_for(length: float, h0: float, n: int) -> float:
    """Ratio q with h0 (q^n - 1)/(q - 1) = length (bisection; q >= 1 when h0*n <= length)."""
    if h0 * n >= length:
        return 1.0
    lo, hi = 1.0 + 1e-12, 2.0
    while h0 * (hi**n - 1.0) / (hi - 1.0) < length:
        hi *= 2.0
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if h0 * (mid**n - 1.0) / (mid - 1.0) < length:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


@dataclass(frozen=True)
class Profile:
    """Corner points (r, z) of the blocks and the cells along each edge."""

    points: dict[str, tuple[float, float]]
    radial_core: Grading  # r in [0, R], uniform
    radial_outer: Grading  # along the hopper wall from the orifice edge outwards
    vertical: Grading  # along r = R from the orifice up to the top
    tube: Grading  # tube length, uniform


def profile(geo: Geometry, h0_m: float, growth: float, h_max_m: float) -> Profile:
    R, Rs, Hc, Lt, Ht = geo.R_m, geo.Rs_m, geo.hopper_height_m, geo.tube_length_m, geo.top_height_m
    pts = {
        "outlet_axis": (0.0, -Lt),
        "outlet_edge": (R, -Lt),
        "orifice_axis": (0.0, 0.0),
        "orifice_edge": (R, 0.0),
        "hopper_top": (Rs, Hc),
        "top_axis": (0.0, Ht),
        "top_core": (R, Ht),
        "top_wall": (Rs, Ht),
    }
    n_r = max(2, math.ceil(R / h0_m - 1e-9))
    hopper_len = math.hypot(Rs - R, Hc)
    return Profile(
        points=pts,
        radial_core=Grading(n_r, 1.0),
        radial_outer=graded_edge(hopper_len, h0_m, growth, h_max_m),
        vertical=graded_edge(Ht, h0_m, growth, h_max_m),
        tube=Grading(max(2, math.ceil(Lt / h0_m - 1e-9)), 1.0),
    )

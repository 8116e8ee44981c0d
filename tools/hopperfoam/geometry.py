"""The silo profile in the (r, z) half-plane: corner points, blocks, grading.

Plain functions over a :class:`~hopperfoam.scene.Geometry`; no gmsh here, so
the numbers can be tested on their own.  z = 0 is the orifice plane.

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

import numpy as np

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


def full_volume_m3(geo: Geometry) -> float:
    """Volume of the full (360 deg) domain: tube + hopper frustum + cylinder."""
    R, Rs, Hc = geo.R_m, geo.Rs_m, geo.hopper_height_m
    tube = math.pi * R**2 * geo.tube_length_m
    frustum = math.pi * Hc * (R**2 + R * Rs + Rs**2) / 3.0
    cylinder = math.pi * Rs**2 * geo.cylinder_height_m
    return tube + frustum + cylinder


def wedge_fraction(geo: Geometry) -> float:
    """Fraction of the full circle that a planar-faced wedge mesh covers.

    The revolved one-cell wedge has flat faces: its cross-section at any height
    is a triangle of area r^2 sin(theta)/2, against pi r^2 for the circle.
    Volumes and patch fluxes of the wedge are this fraction of the full silo's.
    """
    return math.sin(math.radians(geo.wedge_angle_deg)) / (2.0 * math.pi)


def mesh_fraction(geo: Geometry, full_3d: bool) -> float:
    """Fraction of the full silo a mesh covers: 1 in 3D, wedge_fraction for the wedge.
    Patch fluxes and volumes of the mesh divided by it are those of the full silo."""
    return 1.0 if full_3d else wedge_fraction(geo)


def fill_volume_m3(geo: Geometry) -> float:
    """Full-circle volume of the initial fill (orifice plane up to fill height)."""
    R, Rs, Hc, zf = geo.R_m, geo.Rs_m, geo.hopper_height_m, geo.fill_m
    frustum = math.pi * Hc * (R**2 + R * Rs + Rs**2) / 3.0
    return frustum + math.pi * Rs**2 * (zf - Hc)


def wall_radius_m(geo: Geometry, z_m) -> np.ndarray:
    """Radius of the wall at height z (arrays welcome): R in the free-fall tube
    (z < 0), the cone R + z tan(alpha) in the hopper, Rs in the cylinder."""
    z = np.asarray(z_m, float)
    if geo.alpha_deg >= 90.0:
        above = np.full_like(z, geo.Rs_m)
    else:
        above = np.minimum(geo.R_m + np.maximum(z, 0.0) * math.tan(math.radians(geo.alpha_deg)),
                           geo.Rs_m)
    return np.where(z < 0.0, geo.R_m, above)


def inside(geo: Geometry, r_m, z_m) -> np.ndarray:
    """True where (r, z) lies in the fluid region of the profile (boundary included)."""
    r, z = np.asarray(r_m, float), np.asarray(z_m, float)
    eps = 1e-9
    in_z = (z >= -geo.tube_length_m - eps) & (z <= geo.top_height_m + eps)
    return in_z & (np.abs(r) <= wall_radius_m(geo, z) + eps)

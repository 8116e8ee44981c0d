# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""The structured profile mesh (issue 26): quad blocks of the silo's (r, z)
profile whose every cell is the level's orifice cell size h times a function of
position that does not depend on the level.

So one level refines every cell of the one before by the same ratio -- the
largest cells too -- and a small change of a mesh parameter moves the nodes a
little instead of re-meshing the profile (the quad mesher's Frontal-Delaunay
pattern moved W by 3 % for a grading of 1.07 instead of 1.08).

Sizes.  Along a graded edge the cell size at a distance s from its fine end is

    size(s) = h * min(1 + (growth - 1) max(s - s0, 0) / h_ref, max_ratio),

h = R / n_r the orifice cell (n_r = round(R / (level x d)) cells across the
orifice radius), h_ref = 1 d: at the 1 d level neighbouring cells grow by
``growth`` (1.08), at a finer level by less, so the distribution is the same
function sampled more densely.  The largest cell is max_ratio x h
(max_ratio = max_cell_over_Rs x Rs / d: Rs / 8 at 1 d), s0 = 1.5 R the
plateau of cells of h around the orifice (the quad mesher's: the flow
accelerates over about 2 R above the orifice).  The nodes of an edge are uniform
in G(s) = integral ds / size(s), with round(G(L)) cells.

Blocks (z = 0 the orifice plane, O the orifice edge (R, 0), H the hopper top at
the wall (Rs, Hc), Lt the free-fall tube, Ht the silo top):

- ``tube``: r < R, -Lt < z < 0; n_r uniform cells across, cells of
  ``tube_cell_aspect`` x h along z.
- topology "column" (alpha <= 45 deg, steep cones): one block above the
  orifice from the axis to the wall (hopper wall, then silo wall): lines
  z = const from the axis to the wall, cut into n_r equal parts (so the radial
  cells grow with the cone's radius, R tan(alpha) per unit height), heights
  graded from the orifice.  Its corner at O takes the whole angle 90 + alpha
  (<= 135 deg); the wall meets the lines z = const at 90 - alpha.
- topology "band" (alpha > 45 deg, shallow cones and the flat silo): a core
  column r < R (n_r uniform cells across, heights graded from the orifice)
  and a band between r = R and the walls, graded along the hopper wall from O,
  transfinite (Coons) between the line r = R, the hopper wall, the silo wall
  and the top; its corners at O and H take alpha and 180 - alpha.  At 90 deg
  every block is a rectangle and the mesh is orthogonal.

The wedge or 3D recipe then revolves this profile (:mod:`hopperfoam.mesh`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .scene import Scene
from .shape import HopperShape

COLUMN_MAX_ALPHA_DEG = 45.0
"""Largest half-angle meshed with the one-block "column" topology; above it the
core + band topology (its corners at the orifice edge and the hopper top take
alpha and 180 - alpha, both within 45 deg of a right angle from 45 deg on)."""


ORIFICE_PLATEAU_R = 1.5
"""Distance from the orifice, in orifice radii, within which the cells are h."""


@dataclass(frozen=True)
class SizeFunction:
    """size(s) = h min(1 + (growth - 1) max(s - s0, 0) / h_ref, max_ratio), s >= 0
    the distance from the fine end of an edge."""

    h_m: float
    growth: float
    h_ref_m: float
    max_ratio: float
    plateau_m: float = 0.0

    @property
    def _k(self) -> float:
        """d(size/h)/ds."""
        return (self.growth - 1.0) / self.h_ref_m

    @property
    def _s_cap(self) -> float:
        """Where the size reaches its largest value."""
        return max(0.0, (self.max_ratio - 1.0) / self._k)

    def size(self, s):
        grown = np.maximum(np.asarray(s, float) - self.plateau_m, 0.0)
        return self.h_m * np.minimum(1.0 + self._k * grown, self.max_ratio)

    def cells_to(self, s):
        """G(s) = integral_0^s ds / size (fractional cells from the fine end)."""
        s = np.asarray(s, float)
        k, sc = self._k, self._s_cap
        flat = np.minimum(s, self.plateau_m) / self.h_m
        s = np.maximum(s - self.plateau_m, 0.0)
        below = np.log1p(k * np.minimum(s, sc)) / (k * self.h_m)
        above = np.maximum(s - sc, 0.0) / (self.h_m * self.max_ratio)
        return flat + below + above

    def position(self, g):
        """The inverse of :meth:`cells_to`."""
        g = np.asarray(g, float)
        k, sc = self._k, self._s_cap
        g_flat = self.plateau_m / self.h_m
        g_cap = g_flat + np.log1p(k * sc) / (k * self.h_m)
        flat = np.minimum(g, g_flat) * self.h_m
        below = np.expm1(np.clip(g - g_flat, 0.0, g_cap - g_flat) * k * self.h_m) / k
        above = np.maximum(g - g_cap, 0.0) * self.h_m * self.max_ratio
        return flat + below + above

    def nodes(self, s0: float, s1: float) -> np.ndarray:
        """Node distances from s0 to s1 (s1 > s0 >= 0), uniform in G, round(G(s1) - G(s0))
        cells (at least one); the first is s0 and the last s1 exactly."""
        g0, g1 = float(self.cells_to(s0)), float(self.cells_to(s1))
        n = max(1, round(g1 - g0))
        s = self.position(np.linspace(g0, g1, n + 1))
        s[0], s[-1] = s0, s1
        return s


@dataclass
class ProfileGrid:
    """The quad mesh of the (r, z) profile."""

    points: np.ndarray
    """(N, 2) node coordinates r, z in m."""
    quads: np.ndarray
    """(M, 4) node indices, counter-clockwise in (r, z)."""
    patches: dict[str, np.ndarray]
    """Boundary edges (K, 2) by patch name (the axis is not a patch)."""
    blocks: dict[str, tuple[int, int]] = field(default_factory=dict)
    """Cells of each block along its two directions."""
    topology: str = ""
    h_m: float = 0.0
    """The orifice cell size R / n_r."""

    @property
    def cells(self) -> int:
        return len(self.quads)

    def cell_sizes_m(self) -> np.ndarray:
        """sqrt(area) of every quad."""
        p = self.points[self.quads]
        x, y = p[..., 0], p[..., 1]
        area = 0.5 * np.abs(np.sum(x * np.roll(y, -1, axis=1) - np.roll(x, -1, axis=1) * y, axis=1))
        return np.sqrt(area)

    def signed_areas_m2(self) -> np.ndarray:
        p = self.points[self.quads]
        x, y = p[..., 0], p[..., 1]
        return 0.5 * np.sum(x * np.roll(y, -1, axis=1) - np.roll(x, -1, axis=1) * y, axis=1)


def sizes_of(scene: Scene) -> tuple[int, SizeFunction]:
    """n_r (cells across the orifice radius) and the scene's size function."""
    geo, num, d = scene.geometry, scene.numerics, scene.material.d_p_m
    n_r = max(2, round(geo.R_m / scene.h0_m))
    h = geo.R_m / n_r
    return n_r, SizeFunction(h_m=h, growth=num.growth, h_ref_m=d,
                             max_ratio=max(1.0, num.max_cell_over_Rs * geo.Rs_m / d),
                             plateau_m=ORIFICE_PLATEAU_R * geo.R_m)


def topology_of(alpha_deg: float, choice: str = "auto") -> str:
    """The profile's topology: ``choice`` (numerics.profile_topology) where it names
    one, else the column up to COLUMN_MAX_ALPHA_DEG and the band above."""
    if choice != "auto":
        return choice
    return "column" if alpha_deg <= COLUMN_MAX_ALPHA_DEG else "band"


def profile_grid(scene: Scene, shape: HopperShape) -> ProfileGrid:
    """The structured quad mesh of the scene's profile (see the module text)."""
    geo, num = scene.geometry, scene.numerics
    n_r, size = sizes_of(scene)
    pts = shape.profile(scene.h0_m, num.growth, num.max_cell_over_Rs * geo.Rs_m).points
    R, Lt = geo.R_m, geo.tube_length_m
    Hc, Ht, Rs = pts["hopper_top"][1], pts["top_axis"][1], pts["hopper_top"][0]
    topology = topology_of(geo.alpha_deg, num.profile_topology)

    blocks: dict[str, np.ndarray] = {}
    across = np.linspace(0.0, R, n_r + 1)
    n_t = max(1, round(Lt / (size.h_m * num.tube_cell_aspect)))
    z_tube = np.linspace(-Lt, 0.0, n_t + 1)
    blocks["tube"] = coons(_line(across, -Lt), _line(across, 0.0),
                           _vertical(0.0, z_tube), _vertical(R, z_tube))
    if topology == "column":
        # heights graded from the orifice, with a node at the hopper top (the wall's kink)
        z_axis = np.concatenate([size.nodes(0.0, Hc), size.nodes(Hc, Ht)[1:]])
        wall = np.c_[shape.wall_radius_m(z_axis), z_axis]
        blocks["column"] = coons(_line(across, 0.0), _line(np.linspace(0.0, Rs, n_r + 1), Ht),
                                 _vertical(0.0, z_axis), wall)
    else:
        # the core's heights graded from the orifice; the silo wall takes their fractions
        z_core = size.nodes(0.0, Ht)
        frac = z_core / Ht
        z_silo = Hc + frac * (Ht - Hc)
        wall_len = math.hypot(Rs - R, Hc)
        t = size.nodes(0.0, wall_len) / wall_len
        hopper = np.c_[R + t * (Rs - R), t * Hc]
        top = np.c_[R + t * (Rs - R), np.full_like(t, Ht)]
        blocks["core"] = coons(_line(across, 0.0), _line(across, Ht),
                               _vertical(0.0, z_core), _vertical(R, z_core))
        blocks["band"] = coons(hopper, top, _vertical(R, z_core), _vertical(Rs, z_silo))
    return assemble(blocks, shape, geo, topology, size.h_m)


def _line(r: np.ndarray, z: float) -> np.ndarray:
    return np.c_[r, np.full_like(r, z)]


def _vertical(r: float, z: np.ndarray) -> np.ndarray:
    return np.c_[np.full_like(z, r), z]


def _fractions(curve: np.ndarray) -> np.ndarray:
    seg = np.hypot(*np.diff(curve, axis=0).T)
    s = np.concatenate([[0.0], np.cumsum(seg)])
    return s / s[-1]


def coons(bottom: np.ndarray, top: np.ndarray, left: np.ndarray, right: np.ndarray
          ) -> np.ndarray:
    """Transfinite (Coons) interpolation of a four-sided block from its sides'
    nodes: bottom and top (ni + 1, 2) from left to right, left and right
    (nj + 1, 2) from bottom to top; the sides' node spacings are blended across
    (each node's parameters from its row's and column's arc-length fractions).
    Returns (ni + 1, nj + 1, 2)."""
    for a, b in ((bottom[0], left[0]), (bottom[-1], right[0]), (top[0], left[-1]),
                 (top[-1], right[-1])):
        if not np.allclose(a, b, rtol=0, atol=1e-12):
            raise ValueError(f"coons: the sides do not meet ({a} vs {b})")
    if len(bottom) != len(top) or len(left) != len(right):
        raise ValueError("coons: opposite sides need the same number of nodes")
    xb, xt = _fractions(bottom)[:, None], _fractions(top)[:, None]
    el, er = _fractions(left)[None, :], _fractions(right)[None, :]
    den = 1.0 - (xt - xb) * (er - el)
    xi = (xb + el * (xt - xb)) / den
    eta = (el + xb * (er - el)) / den
    xi, eta = xi[..., None], eta[..., None]
    B, T = bottom[:, None, :], top[:, None, :]
    L, Rt = left[None, :, :], right[None, :, :]
    p00, p10, p01, p11 = bottom[0], bottom[-1], top[0], top[-1]
    grid = ((1 - eta) * B + eta * T + (1 - xi) * L + xi * Rt
            - ((1 - xi) * (1 - eta) * p00 + xi * (1 - eta) * p10
               + (1 - xi) * eta * p01 + xi * eta * p11))
    grid[:, 0], grid[:, -1], grid[0, :], grid[-1, :] = bottom, top, left, right
    return grid


def merge_nodes(points: np.ndarray, tol: float) -> tuple[np.ndarray, np.ndarray]:
    """The blocks' nodes with the shared ones (closer than ``tol``) merged, in the
    order of their first appearance, and each input node's new index."""
    keys = np.round(points / tol).astype(np.int64)
    _, first, inverse = np.unique(keys, axis=0, return_index=True, return_inverse=True)
    order = np.argsort(first)  # keep the blocks' node order
    rank = np.empty_like(order)
    rank[order] = np.arange(len(order))
    return points[first[order]], rank[inverse.reshape(-1)]


def assemble(blocks: dict[str, np.ndarray], shape: HopperShape, geo, topology: str,
             h_m: float) -> ProfileGrid:
    """One node list and quad list from the blocks (shared side nodes merged), the
    boundary edges classified into the patches."""
    scale = max(geo.Rs_m, geo.top_height_m)
    tol = 1e-9 * scale
    coords, quads, shapes = [], [], {}
    offset = 0
    for name, block in blocks.items():
        ni, nj = block.shape[0] - 1, block.shape[1] - 1
        shapes[name] = (ni, nj)
        idx = np.arange((ni + 1) * (nj + 1)).reshape(ni + 1, nj + 1) + offset
        coords.append(block.reshape(-1, 2))
        quads.append(np.stack([idx[:-1, :-1], idx[1:, :-1], idx[1:, 1:], idx[:-1, 1:]],
                              axis=-1).reshape(-1, 4))
        offset += (ni + 1) * (nj + 1)
    points, new_id = merge_nodes(np.concatenate(coords), tol)
    points[np.abs(points[:, 0]) < tol, 0] = 0.0
    q = new_id[np.concatenate(quads)]
    grid = ProfileGrid(points=points, quads=q, patches={}, blocks=shapes, topology=topology,
                       h_m=h_m)
    if np.any(grid.signed_areas_m2() <= 0):
        bad = int(np.sum(grid.signed_areas_m2() <= 0))
        raise ValueError(f"structured mesh: {bad} folded or inverted cells "
                         f"({topology} topology at alpha = {geo.alpha_deg:g} deg)")
    grid.patches = classify_boundary(points, q, shape, geo, tol)
    return grid


def classify_boundary(points: np.ndarray, quads: np.ndarray, shape: HopperShape, geo,
                      tol: float) -> dict[str, np.ndarray]:
    """The edges used by one quad only, by patch (from each edge's midpoint)."""
    edges = np.stack([quads, np.roll(quads, -1, axis=1)], axis=-1).reshape(-1, 2)
    key = np.sort(edges, axis=1)
    _, inv, counts = np.unique(key, axis=0, return_inverse=True, return_counts=True)
    boundary = edges[counts[inv.reshape(-1)] == 1]
    mid = points[boundary].mean(axis=1)
    r, z = mid[:, 0], mid[:, 1]
    Lt, Ht, R, Rs, Hc = geo.tube_length_m, geo.top_height_m, geo.R_m, geo.Rs_m, geo.hopper_height_m
    on_wall = np.abs(r - shape.wall_radius_m(z)) < 1e3 * tol
    names = np.full(len(boundary), "", dtype=object)
    names[np.abs(z + Lt) < tol] = "outlet"
    names[np.abs(z - Ht) < tol] = "top"
    names[(r < tol) & (names == "")] = "axis"
    names[(z < 0) & (np.abs(r - R) < tol) & (names == "")] = "tubeWall"
    floor = (np.abs(z) < tol) & (r > R) if Hc <= 0 else (z > 0) & (z < Hc) & on_wall
    names[floor & (names == "")] = "hopperWall"
    names[(np.abs(r - Rs) < tol) & (z > Hc) & (names == "")] = "siloWall"
    if np.any(names == ""):
        raise ValueError(f"structured mesh: boundary edges at {mid[names == ''][:3]} belong "
                         "to no patch")
    return {n: boundary[names == n] for n in ("outlet", "tubeWall", "hopperWall", "siloWall",
                                              "top", "axis")}


# ------------------------------------------------------------------ hexahedral meshes

@dataclass
class HexGrid:
    """A hexahedral mesh: nodes, hexes (gmsh's node order: the bottom face
    counter-clockwise seen from the top face, then the top face) and the boundary
    quads by patch name."""

    points: np.ndarray
    """(N, 3) node coordinates in m."""
    hexes: np.ndarray
    """(M, 8) node indices."""
    patches: dict[str, np.ndarray]
    """(K, 4) node indices of the boundary quads, by patch."""
    blocks: dict[str, tuple[int, ...]] = field(default_factory=dict)
    topology: str = ""
    prisms: np.ndarray = field(default_factory=lambda: np.zeros((0, 6), dtype=np.int64))
    """(P, 6) node indices of triangular prisms: the bottom triangle counter-clockwise
    seen from the top one, then the top."""
    tri_patches: dict[str, np.ndarray] = field(default_factory=dict)
    """(T, 3) node indices of boundary triangles, by patch."""

    @property
    def cells(self) -> int:
        return len(self.hexes) + len(self.prisms)


PLANE_PATCHES = {"planar": ("front", "back"), "slab": ("midDepth", "frontWall"),
                 "slab3d": ("midDepth", "frontPlane")}
"""The faces at y = 0 and at the far y of an extruded plane profile, by recipe: the
infinitely deep wedge's empty front and back, the slab's symmetry plane at
mid-depth and its front wall, or the 3D check's two symmetry planes."""


def extrude(grid: ProfileGrid, y_nodes_m: np.ndarray, recipe: str) -> HexGrid:
    """The (x, z) profile grid extruded along y through ``y_nodes_m`` (the plane
    wedge): every quad a column of hexes, every patch edge a strip of faces, the
    profile's axis edges the symmetry plane ``midPlane`` (x = 0), the first and
    last layers the faces of :data:`PLANE_PATCHES` [recipe]."""
    y = np.asarray(y_nodes_m, float)
    n, layers = len(grid.points), len(y) - 1
    pts = np.concatenate([np.c_[grid.points[:, 0], np.full(n, yk), grid.points[:, 1]]
                          for yk in y])
    q = grid.quads
    # (q0 q3 q2 q1) at y_k, then at y_k+1: counter-clockwise seen from +y
    hexes = np.concatenate([np.c_[q[:, [0, 3, 2, 1]] + k * n, q[:, [0, 3, 2, 1]] + (k + 1) * n]
                            for k in range(layers)])
    patches: dict[str, np.ndarray] = {}
    for name, edges in grid.patches.items():
        if len(edges) == 0:
            continue
        strips = [np.c_[edges[:, 0] + k * n, edges[:, 1] + k * n, edges[:, 1] + (k + 1) * n,
                        edges[:, 0] + (k + 1) * n] for k in range(layers)]
        patches["midPlane" if name == "axis" else name] = np.concatenate(strips)
    first, last = PLANE_PATCHES[recipe]
    patches[first] = q.copy()
    patches[last] = q[:, ::-1] + layers * n
    return HexGrid(pts, hexes, patches, {"profile": (grid.cells,), "layers": (layers,)},
                   grid.topology)


def plane_layers(scene: Scene, shape) -> np.ndarray:
    """The y nodes of a plane wedge's mesh: one layer over the whole depth (planar
    2D, the depth is empty), or the level's cells over half of it from the
    mid-depth symmetry plane to the front wall (slab): uniform, h at the orifice."""
    depth = shape.mesh_depth_m
    if shape.mesh_recipe.kind == "planar":
        return np.array([0.0, depth])
    _, size = sizes_of(scene)
    return np.linspace(0.0, depth, max(2, round(depth / size.h_m)) + 1)


def pyramid_grid(scene: Scene, shape) -> HexGrid:
    """The structured hex mesh of a pyramidal hopper's quarter (x, y >= 0).

    The free-fall channel below the orifice, then one block over the hopper and
    the bin, in the profile mesh's two topologies (the larger half-angle decides):

    - "column" (both <= 45 deg): x = xi a(z), y = eta b(z), z graded from the
      orifice with a node at the hopper top: every horizontal layer the orifice's
      uniform cells scaled with the walls a(z), b(z);
    - "band" (above 45 deg, and the flat bin): the plan (x, y) nodes are the
      orifice's uniform cells, then cells graded out along the walls from the
      orifice's edges to the bin (the same fractions t in x and in y, so the
      crease where the x and y walls meet runs through the nodes (i, i) of the
      band); each column of nodes rises from the floor z_w = Hc max(t_x, t_y) to
      the top with the orifice column's graded heights as fractions.  A plan cell
      on the crease would have a floor bent along its diagonal (warped by
      cot(alpha) / sqrt 2 of its size: open and inverted cells in checkMesh at 50
      and 60 deg): its column is two triangular prisms split along the crease,
      whose faces are plane.
    """
    geo, num = scene.geometry, scene.numerics
    n_r, size = sizes_of(scene)
    h = size.h_m
    R, Ry, Rs, Rsy = geo.R_m, geo.R_y, geo.Rs_m, geo.Rs_y_m
    Lt, Hc, Ht = geo.tube_length_m, geo.hopper_height_m, geo.top_height_m
    n_ry = max(2, round(Ry / h))
    topology = topology_of(max(geo.alpha_deg, geo.alpha_y))
    xi, eta = np.linspace(0.0, 1.0, n_r + 1), np.linspace(0.0, 1.0, n_ry + 1)
    n_t = max(1, round(Lt / (h * num.tube_cell_aspect)))
    z_tube = np.linspace(-Lt, 0.0, n_t + 1)
    X, Y, Z = np.meshgrid(xi * R, eta * Ry, z_tube, indexing="ij")
    blocks = {"tube": np.stack([X, Y, Z], axis=-1)}
    if topology == "column":
        z = np.concatenate([size.nodes(0.0, Hc), size.nodes(Hc, Ht)[1:]]) if Hc > 0 \
            else size.nodes(0.0, Ht)
        a, b = shape.wall_radius_m(z), shape.wall_y_m(z)
        X, Y, Z = np.meshgrid(xi, eta, z, indexing="ij")
        blocks["column"] = np.stack([X * a[None, None, :], Y * b[None, None, :], Z], axis=-1)
    else:
        zeta = size.nodes(0.0, Ht) / Ht
        wall_len = math.hypot(Rs - R, Hc)
        t = size.nodes(0.0, wall_len) / wall_len
        x = np.concatenate([xi * R, R + t[1:] * (Rs - R)])
        y = np.concatenate([eta * Ry, Ry + t[1:] * (Rsy - Ry)])
        tx = np.concatenate([np.zeros(n_r + 1), t[1:]])
        ty = np.concatenate([np.zeros(n_ry + 1), t[1:]])
        zw = Hc * np.maximum(tx[:, None], ty[None, :])
        Z = zw[..., None] + zeta[None, None, :] * (Ht - zw[..., None])
        X = np.broadcast_to(x[:, None, None], Z.shape)
        Y = np.broadcast_to(y[None, :, None], Z.shape)
        blocks["band"] = np.stack([X, Y, Z], axis=-1)
        if Hc > 0:
            n_band = len(t) - 1
            crease = [(n_r + k, n_ry + k) for k in range(n_band)]
            return assemble_hex(blocks, geo, shape, topology, {"band": crease})
    return assemble_hex(blocks, geo, shape, topology)


def assemble_hex(blocks: dict[str, np.ndarray], geo, shape, topology: str,
                 split: dict[str, list[tuple[int, int]]] | None = None) -> HexGrid:
    """One hex mesh from structured blocks (ni+1, nj+1, nk+1, 3) (shared nodes
    merged), its boundary faces classified into the pyramid's patches.  The
    columns (i, j) of ``split`` [block] become two prisms a cell, split along the
    plan diagonal from node (i, j) to (i + 1, j + 1)."""
    split = split or {}
    tol = 1e-9 * max(geo.Rs_m, geo.top_height_m)
    coords: list[np.ndarray] = []
    hexes: list[np.ndarray] = []
    prisms: list[np.ndarray] = [np.zeros((0, 6), dtype=np.int64)]
    offset = 0
    shapes: dict[str, tuple[int, ...]] = {}
    for name, b in blocks.items():
        ni, nj, nk = (d - 1 for d in b.shape[:3])
        shapes[name] = (ni, nj, nk)
        idx = np.arange((ni + 1) * (nj + 1) * (nk + 1)).reshape(ni + 1, nj + 1, nk + 1) + offset
        c = [idx[:-1, :-1, :-1], idx[1:, :-1, :-1], idx[1:, 1:, :-1], idx[:-1, 1:, :-1]]
        top = [idx[:-1, :-1, 1:], idx[1:, :-1, 1:], idx[1:, 1:, 1:], idx[:-1, 1:, 1:]]
        cells = np.stack(c + top, axis=-1)  # (ni, nj, nk, 8)
        keep = np.ones((ni, nj), bool)
        for i, j in split.get(name, []):
            keep[i, j] = False
            col = cells[i, j]  # (nk, 8): b0 b1 b2 b3 t0 t1 t2 t3
            prisms.append(col[:, [0, 1, 2, 4, 5, 6]])
            prisms.append(col[:, [0, 2, 3, 4, 6, 7]])
        hexes.append(cells[keep].reshape(-1, 8))
        coords.append(b.reshape(-1, 3))
        offset += idx.size
    points, new_id = merge_nodes(np.concatenate(coords), tol)
    h = new_id[np.concatenate(hexes)]
    w = new_id[np.concatenate(prisms)]
    quads = np.concatenate([h[:, [0, 3, 2, 1]], h[:, 4:], h[:, [0, 1, 5, 4]], h[:, [1, 2, 6, 5]],
                            h[:, [2, 3, 7, 6]], h[:, [3, 0, 4, 7]],
                            w[:, [0, 1, 4, 3]], w[:, [1, 2, 5, 4]], w[:, [2, 0, 3, 5]]])
    tris = np.concatenate([w[:, [0, 2, 1]], w[:, 3:]])
    # a face is a boundary face when one cell only has it (quads and triangles apart)
    faces = np.concatenate([quads, np.c_[tris, np.full(len(tris), -1)]])
    key = np.sort(faces, axis=1)
    _, inv, counts = np.unique(key, axis=0, return_inverse=True, return_counts=True)
    once = counts[inv.reshape(-1)] == 1
    bq, bt = quads[once[:len(quads)]], tris[once[len(quads):]]
    return HexGrid(points, h, classify_pyramid(points, bq, geo, shape, tol), shapes, topology,
                   prisms=w, tri_patches=classify_pyramid(points, bt, geo, shape, tol))


def classify_pyramid(points: np.ndarray, faces: np.ndarray, geo, shape, tol: float
                     ) -> dict[str, np.ndarray]:
    """The pyramid's boundary faces by patch, from their centres."""
    c = points[faces].mean(axis=1)
    x, y, z = c[:, 0], c[:, 1], c[:, 2]
    Lt, Ht, Hc = geo.tube_length_m, geo.top_height_m, geo.hopper_height_m
    names = np.full(len(faces), "", dtype=object)

    def on(v, ref):
        return np.abs(v - ref) < 1e3 * tol
    names[np.all(np.abs(points[faces][..., 0]) < tol, axis=1)] = "midPlaneX"
    names[np.all(np.abs(points[faces][..., 1]) < tol, axis=1) & (names == "")] = "midPlaneY"
    names[on(z, -Lt) & (names == "")] = "outlet"
    names[on(z, Ht) & (names == "")] = "top"
    names[(z < 0) & (names == "")] = "tubeWall"
    silo = (on(x, geo.Rs_m) | on(y, geo.Rs_y_m)) & (z > Hc - 1e3 * tol)
    names[silo & (names == "")] = "siloWall"
    names[names == ""] = "hopperWall"
    return {n: faces[names == n] for n in ("outlet", "tubeWall", "hopperWall", "siloWall",
                                           "top", "midPlaneX", "midPlaneY")}

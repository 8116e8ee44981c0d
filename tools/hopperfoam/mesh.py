# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""The mesh of the silo with the gmsh Python API, made from the hopper shape's
profile the way the shape says (:attr:`hopperfoam.shape.HopperShape.mesh_recipe`).

Recipe "wedge": recombined quad surfaces of the profile in the x-z plane (three
transfinite blocks, or one unstructured quad-dominant surface for any angle),
rotated by -theta/2 about z and revolved by theta with one layer.  Recipe
"revolution": the quad profile revolved through the full circle around a
paved (unstructured quad) core.  Then physical groups name every boundary
and the volume; MSH 2.2 ASCII (the only format v1912's gmshToFoam reads);
``gmshToFoam``; patch types set in constant/polyMesh/boundary; ``checkMesh``.
Cells of the wedge touching the axis come out as prisms (collapsed hexes), as
in blockMesh wedges: no axis patch."""

from __future__ import annotations

import json
import math
import re
import shutil
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from . import foam, structured
from .geometry import Grading, graded_edge
from .layout import CONSTANT_DIR, MESH_JSON, MESH_MSH, MESH_PNG, MESH_SKELETON, SYSTEM_DIR
from .scene import Scene, SceneError
from .shape import HopperShape, shape_of

PROFILE_PATCH_TYPES = {
    "outlet": "patch",
    "top": "patch",
    "tubeWall": "wall",
    "hopperWall": "wall",
    "siloWall": "wall",
}
"""The patches of the profile's boundary curves, in every mesh."""
RECIPE_PATCH_TYPES = {
    "wedge": {"front": "wedge", "back": "wedge"},
    "revolution": {},
    "planar": {"front": "empty", "back": "empty", "midPlane": "symmetryPlane"},
    "slab": {"midDepth": "symmetryPlane", "frontWall": "wall", "midPlane": "symmetryPlane"},
    "slab3d": {"midDepth": "symmetryPlane", "frontPlane": "symmetryPlane",
               "midPlane": "symmetryPlane"},
    "quarter": {"midPlaneX": "symmetryPlane", "midPlaneY": "symmetryPlane"},
}
"""The patches each recipe adds (the wedge's two planes)."""
PATCH_TYPES = {**PROFILE_PATCH_TYPES, **RECIPE_PATCH_TYPES["wedge"]}
"""The patches of a wedge mesh."""


def patch_types(shape: HopperShape) -> dict[str, str]:
    """The patches of the mesh of ``shape`` and their OpenFOAM types."""
    return {**PROFILE_PATCH_TYPES, **RECIPE_PATCH_TYPES[shape.mesh_recipe.kind]}


@dataclass
class MeshReport:
    cells: int
    points: int
    faces: int
    volume_m3: float
    analytic_volume_m3: float
    volume_error: float
    max_non_orthogonality_deg: float
    max_skewness: float
    max_aspect_ratio: float
    h0_m: float
    mesh_ok: bool
    failed_checks: int

    def write(self, path: Path) -> None:
        Path(path).write_text(json.dumps(asdict(self), indent=2) + "\n")


def write_msh(scene: Scene, path: Path) -> None:
    """Build the mesh of the scene's hopper shape with gmsh and write MSH 2.2 ASCII to ``path``."""
    import gmsh

    shape = shape_of(scene.geometry, scene.numerics.mesh_3d)
    recipe = shape.mesh_recipe
    if recipe.kind == "wedge" and scene.numerics.mesher == "structured":
        write_wedge_msh(structured.profile_grid(scene, shape), recipe.angle_deg, path)
        return
    if recipe.kind in structured.PLANE_PATCHES:
        grid = structured.profile_grid(scene, shape)
        write_hex_msh(structured.extrude(grid, structured.plane_layers(scene, shape), recipe.kind),
                      path)
        return
    if recipe.kind == "quarter":
        write_hex_msh(structured.pyramid_grid(scene, shape), path)
        return
    gmsh.initialize(["-noenv"], readConfigFiles=False)
    try:
        gmsh.option.setNumber("General.Terminal", 0)
        gmsh.model.add("silo")
        if recipe.kind == "revolution":
            _full_3d(gmsh, scene, shape)
            gmsh.model.mesh.generate(3)
            gmsh.model.mesh.removeDuplicateNodes()  # the 360 deg seam and the core interface
        elif recipe.kind == "wedge":
            surfaces, patch_curves = _quad_profile(gmsh, scene, shape)
            _revolve(gmsh, surfaces, patch_curves, recipe.angle_deg)
            gmsh.model.mesh.generate(3)
        else:
            raise ValueError(f"no gmsh recipe {recipe.kind!r} (the {shape.name} hopper's mesh)")
        gmsh.option.setNumber("Mesh.MshFileVersion", 2.2)
        gmsh.option.setNumber("Mesh.Binary", 0)
        gmsh.option.setNumber("Mesh.SaveAll", 0)
        gmsh.write(str(path))
    finally:
        gmsh.finalize()


def _quad_profile(gmsh, scene: Scene, shape: HopperShape, core_r_m: float = 0.0
                  ) -> tuple[list[int], dict[str, list[int]]]:
    """One unstructured, recombined (quad-dominant) surface for any angle.

    Frontal-Delaunay for quads with Blossom recombination; the cell size is
    h0 = level x d within 1.5 R of the orifice edge and along the free-fall
    tube, then grows linearly by (growth - 1) per unit length up to the
    largest cell size.  Quality holds across 10-90 deg (no block corner has
    to take the angle alpha).

    With ``core_r_m`` > 0 (the 3D mesh) the profile starts at r = core_r_m
    instead of the axis; that side is the "core" curve list, with the nodes
    of ``core_layers`` so the extruded core matches it.
    """
    geo, num = scene.geometry, scene.numerics
    h0 = scene.h0_m
    h_max = num.max_cell_over_Rs * geo.Rs_m
    prof = shape.profile(h0, num.growth, h_max)
    g = gmsh.model.geo
    pts = dict(prof.points)
    if core_r_m > 0:
        pts["outlet_axis"] = (core_r_m, -geo.tube_length_m)
        pts["top_axis"] = (core_r_m, geo.top_height_m)
    ring = ["outlet_axis", "outlet_edge", "orifice_edge", "hopper_top", "top_wall", "top_axis"]
    p = {}
    for k in ring:
        r, z = pts[k]
        p[k] = g.addPoint(r, 0.0, z)
    names = ["outlet", "tubeWall", "hopperWall", "siloWall", "top"]
    c = {name: g.addLine(p[ring[i]], p[ring[i + 1]]) for i, name in enumerate(names)}
    if core_r_m > 0:
        # down the core radius in two transfinite pieces: uniform, then graded
        (z_mid, lower), upper = core_layers(scene)
        p_mid = g.addPoint(core_r_m, 0.0, z_mid)
        c_up = g.addLine(p["top_axis"], p_mid)
        g.mesh.setTransfiniteCurve(c_up, upper.cells + 1, "Progression", -upper.ratio)
        c_low = g.addLine(p_mid, p["outlet_axis"])
        g.mesh.setTransfiniteCurve(c_low, lower + 1)
        closing = [c_up, c_low]
    else:
        closing = [g.addLine(p["top_axis"], p["outlet_axis"])]  # the axis
    surface = g.addPlaneSurface([g.addCurveLoop([c[n] for n in names] + closing)])
    g.mesh.setRecombine(2, surface)
    g.synchronize()

    field = gmsh.model.mesh.field
    dist = field.add("Distance")
    field.setNumbers(dist, "PointsList", [p["orifice_edge"]])
    field.setNumbers(dist, "CurvesList", [c["tubeWall"]])
    field.setNumber(dist, "Sampling", 200)
    size = field.add("Threshold")
    field.setNumber(size, "InField", dist)
    field.setNumber(size, "SizeMin", h0)
    field.setNumber(size, "SizeMax", h_max)
    field.setNumber(size, "DistMin", 1.5 * geo.R_m)
    field.setNumber(size, "DistMax", 1.5 * geo.R_m + (h_max - h0) / (num.growth - 1.0))
    field.setAsBackgroundMesh(size)
    for option in ("Mesh.MeshSizeExtendFromBoundary", "Mesh.MeshSizeFromPoints",
                   "Mesh.MeshSizeFromCurvature"):
        gmsh.option.setNumber(option, 0)
    gmsh.option.setNumber("Mesh.Algorithm", 8)  # Frontal-Delaunay for quads
    gmsh.option.setNumber("Mesh.RecombinationAlgorithm", 1)  # Blossom
    return [surface], {name: [c[name]] for name in names}


def core_layers(scene: Scene) -> tuple[tuple[float, int], Grading]:
    """Axial layers of the 3D core: ((z_mid, uniform cells from the outlet to
    z_mid = 2 R), graded cells from z_mid to the top)."""
    geo, num = scene.geometry, scene.numerics
    z_mid = 2.0 * geo.R_m
    lower = math.ceil((z_mid + geo.tube_length_m) / (scene.h0_m) - 1e-9)
    h = (z_mid + geo.tube_length_m) / lower
    upper = graded_edge(geo.top_height_m - z_mid, h, num.growth, num.max_cell_over_Rs * geo.Rs_m)
    return (z_mid, lower), upper


CORE_RADIUS_OVER_R = 0.55
"""Radius of the 3D mesh's core, in orifice radii: the revolved profile starts
there.  0.55 R keeps the mesh within checkMesh's and the project's limits at
every angle 10-90 deg, smoke to medium (non-orthogonality <= 47 deg, skewness
< 1; 0.5 R gave 51.8 deg at 10 deg coarse, 0.6 R 50.6)."""


def _full_3d(gmsh, scene: Scene, shape: HopperShape) -> None:
    """The full silo: the quad profile for r > r_core = 0.55 R revolved in four
    quarters, around a core r < r_core: a disc paved with recombined quads of the
    level's size h0 (Frontal-Delaunay for quads, as the profile), bounded by the
    revolved profile's nodes, extruded along z with the profile's core layers.
    Every cell is a hex or, where a recombination left a triangle, a prism; none
    touches the axis.

    Issue 20: the core was a structured O-grid (a square with its corners on the
    axes and four ring blocks); the square's side takes as many cells as a
    quarter of the revolution (at least 8), so at smoke its cells were 0.49 mm
    across (0.2 h0, half a grain) and 0.04 h0^3 in volume, against 2.5 mm in the
    wedge: the 3D mesh was several levels finer than its level where the
    discharge passes, and W came out 13-14 % below the wedge's (the wedge's W
    falls under refinement too: validation/convergence/README.md, "The mesh error").  The
    paved core's cells are 1-2.5 mm across (0.16-0.6 h0^3) and W agrees with
    the wedge within the wedge's own spread (validation/convergence/axisymmetry.md)."""
    geo = scene.geometry
    h0 = scene.h0_m
    r_core = CORE_RADIUS_OVER_R * geo.R_m
    n_phi = max(8, math.ceil(0.5 * math.pi * geo.R_m / h0))  # cells per quarter
    g = gmsh.model.geo
    [profile_surface], patch_curves = _quad_profile(gmsh, scene, shape, core_r_m=r_core)

    lateral: dict[str, list[int]] = {name: [] for name in patch_curves}
    volumes: list[int] = []
    current = [(2, profile_surface)]
    order = list(patch_curves)  # the profile's boundary starts with the patches, in order
    for _ in range(4):
        out = g.revolve(current, 0, 0, 0, 0, 0, 1, math.pi / 2, numElements=[n_phi], recombine=True)
        current = [out[0]]
        volumes.append(out[1][1])
        for name, (_, tag) in zip(order, out[2:]):
            lateral[name].append(tag)

    # the core's bottom disc, bounded by four arcs with the revolution's nodes; its
    # cell size is the profile's background field: h0 (to 2 %) over the whole disc
    z0 = -geo.tube_length_m
    centre = g.addPoint(0, 0, z0)
    rim = [g.addPoint(r_core * math.cos(k * math.pi / 2), r_core * math.sin(k * math.pi / 2), z0)
           for k in range(4)]
    arcs = [g.addCircleArc(rim[k], centre, rim[(k + 1) % 4]) for k in range(4)]
    for curve in arcs:
        g.mesh.setTransfiniteCurve(curve, n_phi + 1)
    core = [g.addPlaneSurface([g.addCurveLoop(arcs)])]
    g.mesh.setRecombine(2, core[0])

    (z_mid, lower), upper = core_layers(scene)
    out = g.extrude([(2, s) for s in core], 0, 0, z_mid - z0, numElements=[lower], recombine=True)
    middle = [out[i - 1] for i, (d, _) in enumerate(out) if d == 3]
    volumes += [t for d, t in out if d == 3]
    length = geo.top_height_m - z_mid
    sizes = upper.sizes(length)
    heights = [sum(sizes[: i + 1]) / length for i in range(len(sizes))]
    out = g.extrude(middle, 0, 0, length, numElements=[1] * len(sizes), heights=heights,
                    recombine=True)
    tops = [out[i - 1][1] for i, (d, _) in enumerate(out) if d == 3]
    volumes += [t for d, t in out if d == 3]
    g.synchronize()

    lateral["outlet"] += core
    lateral["top"] += tops
    for name, tags in lateral.items():
        gmsh.model.setPhysicalName(2, gmsh.model.addPhysicalGroup(2, tags), name)
    gmsh.model.setPhysicalName(3, gmsh.model.addPhysicalGroup(3, volumes), "silo")


def write_wedge_msh(grid: structured.ProfileGrid, wedge_angle_deg: float, path: Path) -> None:
    """The profile grid revolved into a one-cell wedge, written as MSH 2.2 ASCII:
    the profile at -theta/2 (front) and +theta/2 (back) about z; a node on the axis
    is one node, so a quad with an edge on the axis becomes a prism (as blockMesh's
    collapsed hexes); hexes elsewhere.  Boundary faces: each patch edge swept (a
    triangle where it touches the axis), and the two wedge planes."""
    theta = math.radians(wedge_angle_deg)
    r, z = grid.points[:, 0], grid.points[:, 1]
    n = len(r)
    on_axis = r == 0.0
    off = np.flatnonzero(~on_axis)
    back_id = np.arange(1, n + 1)  # gmsh ids are 1-based; an axis node is its own back copy
    back_id[off] = n + 1 + np.arange(len(off))
    front_id = np.arange(1, n + 1)
    c, s_ = math.cos(theta / 2), math.sin(theta / 2)
    nodes = [(i + 1, r[i] * c, -r[i] * s_, z[i]) for i in range(n)]
    nodes += [(int(back_id[i]), r[i] * c, r[i] * s_, z[i]) for i in off]

    physical = {"outlet": 1, "tubeWall": 2, "hopperWall": 3, "siloWall": 4, "top": 5,
                "front": 6, "back": 7, "silo": 8}
    elements: list[tuple[int, int, list[int]]] = []  # (gmsh type, physical, node ids)
    for q in grid.quads:
        axis = on_axis[q]
        f, b = front_id[q], back_id[q]
        if not axis.any():
            # front face (q0 q3 q2 q1) then back: its normal points into the cell
            elements.append((5, physical["silo"], [f[0], f[3], f[2], f[1], b[0], b[3], b[2], b[1]]))
        else:
            if not (axis[0] and axis[3] and not axis[1] and not axis[2]):
                raise ValueError("structured mesh: a cell touches the axis other than by its "
                                 "left edge")
            # the axis edge is the prism's edge 0-3; its triangles are the z faces
            elements.append((6, physical["silo"], [f[0], f[1], b[1], f[3], f[2], b[2]]))
        elements.append((3, physical["front"], [f[0], f[3], f[2], f[1]]))
        elements.append((3, physical["back"], list(b)))
    for name, edges in grid.patches.items():
        if name == "axis":  # collapsed: the wedge's axis is no patch
            continue
        for p, q in edges:
            if on_axis[p] or on_axis[q]:
                a, o = (p, q) if on_axis[p] else (q, p)
                elements.append((2, physical[name], [front_id[a], front_id[o], back_id[o]]))
            else:
                elements.append((3, physical[name], [front_id[p], front_id[q], back_id[q],
                                                     back_id[p]]))
    write_msh22(path, physical, nodes, elements)


def write_msh22(path: Path, physical: dict[str, int], nodes, elements) -> None:
    """MSH 2.2 ASCII (what v1912's gmshToFoam reads): ``physical`` name -> tag
    ("silo" the volume, the others boundary patches), ``nodes`` (id, x, y, z) with
    1-based ids, ``elements`` (gmsh element type, physical tag, node ids)."""
    lines = ["$MeshFormat", "2.2 0 8", "$EndMeshFormat", "$PhysicalNames", str(len(physical))]
    lines += [f'{3 if k == "silo" else 2} {v} "{k}"' for k, v in physical.items()]
    lines += ["$EndPhysicalNames", "$Nodes", str(len(nodes))]
    lines += [f"{i} {x:.12g} {y:.12g} {zz:.12g}" for i, x, y, zz in nodes]
    lines += ["$EndNodes", "$Elements", str(len(elements))]
    lines += [f"{k} {t} 2 {ph} {ph} {' '.join(str(int(v)) for v in ids)}"
              for k, (t, ph, ids) in enumerate(elements, start=1)]
    lines += ["$EndElements"]
    Path(path).write_text("\n".join(lines) + "\n")


def write_hex_msh(grid: structured.HexGrid, path: Path) -> None:
    """A hex mesh and its boundary quads as MSH 2.2 ASCII, one physical group a
    patch (named) and "silo" the volume."""
    names = [n for n in {**grid.patches, **grid.tri_patches}
             if len(grid.patches.get(n, ())) or len(grid.tri_patches.get(n, ()))]
    physical = {n: i + 1 for i, n in enumerate(names)}
    physical["silo"] = len(physical) + 1
    nodes = [(i, x, y, z) for i, (x, y, z) in enumerate(grid.points, 1)]
    # gmsh element types: 5 hexahedron, 6 prism, 3 quadrangle, 2 triangle
    blocks = [(5, physical["silo"], grid.hexes), (6, physical["silo"], grid.prisms)]
    for n in names:
        blocks += [(3, physical[n], grid.patches.get(n, np.zeros((0, 4), int))),
                   (2, physical[n], grid.tri_patches.get(n, np.zeros((0, 3), int)))]
    write_msh22(path, physical, nodes,
                [(kind, ph, ids) for kind, ph, block in blocks for ids in block + 1])


def _revolve(gmsh, surfaces: list[int], patch_curves: dict[str, list[int]],
             wedge_angle_deg: float) -> None:
    """Rotate the profile by -theta/2, revolve it by theta in one layer, and
    name every boundary (the lateral surface of each patch curve, front, back)."""
    g = gmsh.model.geo
    theta = math.radians(wedge_angle_deg)
    front = [(2, s) for s in surfaces]
    g.rotate(front, 0, 0, 0, 0, 0, 1, -theta / 2)
    out = g.revolve(front, 0, 0, 0, 0, 0, 1, theta, numElements=[1], recombine=True)
    g.synchronize()

    volumes = [t for d, t in out if d == 3]
    back = [out[i - 1][1] for i, (d, _) in enumerate(out) if d == 3]  # copy precedes volume

    def lateral(curve: int) -> list[int]:
        up, _ = gmsh.model.getAdjacencies(1, curve)
        return [s for s in up if s not in surfaces and s not in back]

    groups = {name: [s for c in curves for s in lateral(c)] for name, curves in patch_curves.items()}
    groups.update(front=surfaces, back=back)
    for name, tags in groups.items():
        if not tags:
            raise RuntimeError(f"gmsh: no surface found for patch {name}")
        gmsh.model.setPhysicalName(2, gmsh.model.addPhysicalGroup(2, tags), name)
    gmsh.model.setPhysicalName(3, gmsh.model.addPhysicalGroup(3, volumes), "silo")


def cell_estimate(scene: Scene, shape: HopperShape) -> tuple[int, str]:
    """(cells, what sets them) of the scene's mesh before it is built: exact for the
    structured profile meshes (the profile's quads, times the layers across a plane
    wedge's depth); for the others a lower bound, the mesh's volume in cubes of its
    largest cell."""
    recipe = shape.mesh_recipe
    if scene.numerics.mesher == "structured" and recipe.kind in ("wedge",
                                                                  *structured.PLANE_PATCHES):
        grid = structured.profile_grid(scene, shape)
        if recipe.kind == "wedge":
            return grid.cells, f"{grid.cells} profile cells at the {scene.numerics.level} level"
        layers = len(structured.plane_layers(scene, shape)) - 1
        return (grid.cells * layers,
                f"{grid.cells} profile cells times {layers} layers across "
                f"geometry.depth_m = {scene.geometry.depth_m:g} m")
    largest = scene.numerics.max_cell_over_Rs * scene.geometry.Rs_m * scene.h0_m \
        / scene.material.d_p_m
    n = int(shape.mesh_volume_m3 / largest**3)
    return n, f"at least {n} cells of the largest size {largest * 1e3:.3g} mm in the volume"


def check_budget(scene: Scene, shape: HopperShape) -> None:
    """SceneError before a mesh beyond numerics.max_cells is built (issue 42: a 100 m
    deep plane wedge was still meshing its 20,000 layers after two minutes)."""
    cells, why = cell_estimate(scene, shape)
    budget = scene.numerics.max_cells
    if cells > budget:
        raise SceneError(f"the mesh would have {cells:,} cells ({why}), beyond the budget "
                         f"numerics.max_cells = {budget:,}: make the hopper or the level "
                         f"coarser, or --set numerics.max_cells={cells} to build it anyway")


def poly_mesh_again(scene: Scene, case: Path) -> None:
    """constant/polyMesh written again from the case's own mesh file (silo.msh), as
    build converts it: gmshToFoam, then the patch types (a lost polyMesh before
    `run --resume`).  FileNotFoundError where the mesh file is gone too."""
    case = Path(case)
    if not (case / MESH_MSH).exists():
        raise FileNotFoundError(f"{case}: constant/polyMesh and {MESH_MSH} are both missing: "
                                "`hopperfoam case --force` writes the case again")
    foam.run_step(case, ["gmshToFoam", MESH_MSH], overwrite=True)
    set_patch_types(case, patch_types(shape_of(scene.geometry, scene.numerics.mesh_3d)))


def build(scene: Scene, case: Path) -> MeshReport:
    """Write constant/polyMesh of ``case`` for ``scene`` and check it (within the mesh
    budget, check_budget)."""
    case = Path(case)
    check_budget(scene, shape_of(scene.geometry, scene.numerics.mesh_3d))
    (case / SYSTEM_DIR).mkdir(parents=True, exist_ok=True)
    for skeleton in MESH_SKELETON.iterdir():
        if not (case / SYSTEM_DIR / skeleton.name).exists():
            shutil.copy(skeleton, case / SYSTEM_DIR / skeleton.name)
    shape = shape_of(scene.geometry, scene.numerics.mesh_3d)
    msh = case / MESH_MSH
    write_msh(scene, msh)
    foam.run_step(case, ["gmshToFoam", msh.name], overwrite=True)
    set_patch_types(case, patch_types(shape))
    log = foam.run_step(case, ["checkMesh", "-constant"], overwrite=True)
    report = parse_check_mesh(log.read_text(), analytic_volume_m3=shape.mesh_volume_m3,
                              h0_m=scene.h0_m)
    report.write(case / MESH_JSON)
    plot_profile(msh, case / MESH_PNG, scene.name, shape)
    if not report.mesh_ok:  # its telling lines: the folder may not outlive the error
        failed = [ln.strip() for ln in log.read_text(errors="replace").splitlines()
                  if ln.lstrip().startswith("***")]
        raise foam.FoamError(f"checkMesh failed {report.failed_checks} checks ("
                             + "; ".join(failed[:6]) + f"): see {log}")
    if abs(report.volume_error) > 0.01:
        raise foam.FoamError(
            f"mesh volume {report.volume_m3:.6e} m3 differs from the analytic "
            f"{report.analytic_volume_m3:.6e} m3 by {100 * report.volume_error:.2f} % (> 1 %)"
        )
    return report


_EDGES = {  # meshio's (VTK's) vertex order
    "hexahedron": ((0, 1), (1, 2), (2, 3), (3, 0), (4, 5), (5, 6), (6, 7), (7, 4),
                   (0, 4), (1, 5), (2, 6), (3, 7)),
    "wedge": ((0, 1), (1, 2), (2, 0), (3, 4), (4, 5), (5, 3), (0, 3), (1, 4), (2, 5)),
}


def plot_profile(msh: Path, png: Path, title: str, shape: HopperShape | None = None) -> int:
    """A picture of the mesh in the (r, z) half-plane, read from the gmsh file with
    meshio: every cell edge projected to (r, z) by the shape (``shape.to_plane``;
    axisymmetric without one), so a wedge shows its profile and a 3D mesh the
    profile of its revolved (or extruded) cells.  Returns the number of volume cells."""
    import matplotlib
    import meshio
    import numpy as np

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.collections import LineCollection

    m = meshio.read(msh)
    r = (np.hypot(m.points[:, 0], m.points[:, 1]) if shape is None
         else shape.to_plane(m.points, np.zeros_like(m.points))[0])
    rz = np.c_[r, m.points[:, 2]] * 1e3
    segments, cells = [], 0
    for block in m.cells:
        if block.type in _EDGES:
            cells += len(block.data)
            for a, b in _EDGES[block.type]:
                segments.append(np.stack([rz[block.data[:, a]], rz[block.data[:, b]]], axis=1))
    fig, ax = plt.subplots(figsize=(4.8, 7.2))
    ax.add_collection(LineCollection(np.concatenate(segments), linewidths=0.25, colors="k"))
    ax.set_xlim(0, rz[:, 0].max() * 1.02)
    ax.set_ylim(rz[:, 1].min() - 2, rz[:, 1].max() + 2)
    ax.set_aspect("equal")
    ax.set_xlabel("r (mm)")
    ax.set_ylabel("z (mm)")
    ax.set_title(f"{title}: {cells} cells", fontsize=9)
    fig.tight_layout()
    fig.savefig(png, dpi=150)
    plt.close(fig)
    return cells


def set_patch_types(case: Path, expected: dict[str, str] = PATCH_TYPES) -> None:
    """Give gmshToFoam's patches their ``expected`` types (patch name -> type); drop
    empty leftovers (defaultFaces)."""
    from PyFoam.RunDictionary.ParsedParameterFile import ParsedBoundaryDict

    boundary = ParsedBoundaryDict(str(Path(case) / CONSTANT_DIR / "polyMesh" / "boundary"))
    for name in list(boundary.content):
        patch = boundary[name]
        if int(patch["nFaces"]) == 0:
            del boundary[name]
            continue
        if name not in expected:
            raise foam.FoamError(f"unexpected patch {name!r} from gmshToFoam")
        patch["type"] = expected[name]
        for key in ("physicalType", "inGroups"):
            if key in patch:
                del patch[key]
    missing = set(expected) - set(boundary.content)
    if missing:
        raise foam.FoamError(f"gmshToFoam produced no faces for patches {sorted(missing)}")
    boundary.writeFile()


def _number(pattern: str, text: str, default: float = float("nan")) -> float:
    m = re.search(pattern, text, re.M)
    return float(m.group(1)) if m else default


def parse_check_mesh(text: str, analytic_volume_m3: float, h0_m: float) -> MeshReport:
    volume = _number(r"Total volume = ([0-9]*\.?[0-9]+(?:[eE][+-]?[0-9]+)?)", text)
    failed = int(_number(r"Failed (\d+) mesh checks", text, 0))
    return MeshReport(
        cells=int(_number(r"^\s*cells:\s+(\d+)", text)),
        points=int(_number(r"^\s*points:\s+(\d+)", text)),
        faces=int(_number(r"^\s*faces:\s+(\d+)", text)),
        volume_m3=volume,
        analytic_volume_m3=analytic_volume_m3,
        volume_error=(volume - analytic_volume_m3) / analytic_volume_m3,
        max_non_orthogonality_deg=_number(
            r"Mesh non-orthogonality Max: ([0-9]*\.?[0-9]+(?:[eE][+-]?[0-9]+)?)", text),
        max_skewness=_number(r"Max skewness = ([0-9]*\.?[0-9]+(?:[eE][+-]?[0-9]+)?)", text),
        max_aspect_ratio=_number(r"Max aspect ratio = ([0-9]*\.?[0-9]+(?:[eE][+-]?[0-9]+)?)", text),
        h0_m=h0_m,
        mesh_ok="Mesh OK." in text and failed == 0,
        failed_checks=failed,
    )


"""Axisymmetric wedge mesh of the silo with the gmsh Python API.

Recipe: recombined quad surfaces of the profile in the x-z plane (three
transfinite blocks, or one unstructured quad-dominant surface for any
angle), rotated by -theta/2 about z and revolved by theta with one layer; physical groups name every boundary and the volume; MSH 2.2
ASCII (the only format v1912's gmshToFoam reads); ``gmshToFoam``; patch types
set in constant/polyMesh/boundary; ``checkMesh``.  Cells touching the axis come
out as prisms (collapsed hexes), as in blockMesh wedges: no axis patch.
"""

from __future__ import annotations

import json
import math
import re
import shutil
from dataclasses import asdict, dataclass
from pathlib import Path

from . import MESH_SKELETON, foam
from .geometry import profile, wedge_fraction, full_volume_m3
from .scene import Scene

PATCH_TYPES = {
    "outlet": "patch",
    "top": "patch",
    "tubeWall": "wall",
    "hopperWall": "wall",
    "siloWall": "wall",
    "front": "wedge",
    "back": "wedge",
}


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
    """Build the wedge with gmsh and write MSH 2.2 ASCII to ``path``."""
    import gmsh

    gmsh.initialize(["-noenv"], readConfigFiles=False)
    try:
        gmsh.option.setNumber("General.Terminal", 0)
        gmsh.model.add("silo")
        profile_mesher = {"blocks": _block_profile, "quads": _quad_profile}[scene.numerics.mesher]
        surfaces, patch_curves = profile_mesher(gmsh, scene)
        _revolve(gmsh, surfaces, patch_curves, scene.geometry.wedge_angle_deg)
        gmsh.model.mesh.generate(3)
        gmsh.option.setNumber("Mesh.MshFileVersion", 2.2)
        gmsh.option.setNumber("Mesh.Binary", 0)
        gmsh.option.setNumber("Mesh.SaveAll", 0)
        gmsh.write(str(path))
    finally:
        gmsh.finalize()


def _block_profile(gmsh, scene: Scene) -> tuple[list[int], dict[str, list[int]]]:
    """Three transfinite quad blocks (tube, core r < R, outer r > R), graded
    from the orifice edge; orthogonal at 90 deg (see geometry.py)."""
    geo, num = scene.geometry, scene.numerics
    prof = profile(geo, num.h_over_R * geo.R_m, num.growth, num.max_cell_over_Rs * geo.Rs_m)
    g = gmsh.model.geo
    p = {k: g.addPoint(r, 0.0, z) for k, (r, z) in prof.points.items()}

    def line(a: str, b: str, grading) -> int:
        tag = g.addLine(p[a], p[b])
        g.mesh.setTransfiniteCurve(tag, grading.cells + 1, "Progression", grading.ratio)
        return tag

    c = {
        "outlet": line("outlet_axis", "outlet_edge", prof.radial_core),
        "tubeWall": line("outlet_edge", "orifice_edge", prof.tube),
        "tubeAxis": line("outlet_axis", "orifice_axis", prof.tube),
        "orifice": line("orifice_axis", "orifice_edge", prof.radial_core),
        "coreAxis": line("orifice_axis", "top_axis", prof.vertical),
        "interface": line("orifice_edge", "top_core", prof.vertical),
        "topCore": line("top_axis", "top_core", prof.radial_core),
        "hopperWall": line("orifice_edge", "hopper_top", prof.radial_outer),
        "siloWall": line("hopper_top", "top_wall", prof.vertical),
        "topOuter": line("top_core", "top_wall", prof.radial_outer),
    }

    def block(*loop: int) -> int:
        s = g.addPlaneSurface([g.addCurveLoop(list(loop))])
        g.mesh.setTransfiniteSurface(s)
        g.mesh.setRecombine(2, s)
        return s

    surfaces = [
        block(c["outlet"], c["tubeWall"], -c["orifice"], -c["tubeAxis"]),
        block(c["orifice"], c["interface"], -c["topCore"], -c["coreAxis"]),
        block(c["hopperWall"], c["siloWall"], -c["topOuter"], -c["interface"]),
    ]
    patches = {name: [c[name]] for name in ("outlet", "tubeWall", "hopperWall", "siloWall")}
    patches["top"] = [c["topCore"], c["topOuter"]]
    return surfaces, patches


def _quad_profile(gmsh, scene: Scene) -> tuple[list[int], dict[str, list[int]]]:
    """One unstructured, recombined (quad-dominant) surface for any angle.

    Frontal-Delaunay for quads with Blossom recombination; the cell size is
    h0 = level x R within 1.5 R of the orifice edge and along the free-fall
    tube, then grows linearly by (growth - 1) per unit length up to the
    largest cell size.  Quality holds across 10-90 deg (no block corner has
    to take the angle alpha).
    """
    geo, num = scene.geometry, scene.numerics
    h0 = num.h_over_R * geo.R_m
    h_max = num.max_cell_over_Rs * geo.Rs_m
    prof = profile(geo, h0, num.growth, h_max)
    g = gmsh.model.geo
    ring = ["outlet_axis", "outlet_edge", "orifice_edge", "hopper_top", "top_wall", "top_axis"]
    p = {}
    for k in ring:
        r, z = prof.points[k]
        p[k] = g.addPoint(r, 0.0, z)
    names = ["outlet", "tubeWall", "hopperWall", "siloWall", "top", "axis"]
    c = {name: g.addLine(p[ring[i]], p[ring[(i + 1) % len(ring)]]) for i, name in enumerate(names)}
    surface = g.addPlaneSurface([g.addCurveLoop([c[n] for n in names])])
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
    return [surface], {name: [c[name]] for name in names[:5]}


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


def build(scene: Scene, case: Path) -> MeshReport:
    """Write constant/polyMesh of ``case`` for ``scene`` and check it."""
    case = Path(case)
    (case / "system").mkdir(parents=True, exist_ok=True)
    for skeleton in MESH_SKELETON.iterdir():
        if not (case / "system" / skeleton.name).exists():
            shutil.copy(skeleton, case / "system" / skeleton.name)
    msh = case / "silo.msh"
    write_msh(scene, msh)
    foam.run_step(case, ["gmshToFoam", msh.name], overwrite=True)
    set_patch_types(case)
    log = foam.run_step(case, ["checkMesh", "-constant"], overwrite=True)
    geo = scene.geometry
    report = parse_check_mesh(
        log.read_text(),
        analytic_volume_m3=full_volume_m3(geo) * wedge_fraction(geo),
        h0_m=scene.numerics.h_over_R * geo.R_m,
    )
    report.write(case / "mesh.json")
    if not report.mesh_ok:
        hint = (" (the 'blocks' mesher cannot take steep cones: use --set numerics.mesher=quads)"
                if scene.numerics.mesher == "blocks" and geo.alpha_deg < 90 else "")
        raise foam.FoamError(f"checkMesh failed {report.failed_checks} checks: see {log}{hint}")
    if abs(report.volume_error) > 0.01:
        raise foam.FoamError(
            f"mesh volume {report.volume_m3:.6e} m3 differs from the analytic "
            f"{report.analytic_volume_m3:.6e} m3 by {100 * report.volume_error:.2f} % (> 1 %)"
        )
    return report


def set_patch_types(case: Path) -> None:
    """Give gmshToFoam's patches their types; drop empty leftovers (defaultFaces)."""
    from PyFoam.RunDictionary.ParsedParameterFile import ParsedBoundaryDict

    boundary = ParsedBoundaryDict(str(Path(case) / "constant" / "polyMesh" / "boundary"))
    for name in list(boundary.content):
        patch = boundary[name]
        if int(patch["nFaces"]) == 0:
            del boundary[name]
            continue
        if name not in PATCH_TYPES:
            raise foam.FoamError(f"unexpected patch {name!r} from gmshToFoam")
        patch["type"] = PATCH_TYPES[name]
        for key in ("physicalType", "inGroups"):
            if key in patch:
                del patch[key]
    missing = set(PATCH_TYPES) - set(boundary.content)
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
        max_non_orthogonality_deg=_number(r"Mesh non-orthogonality Max: ([0-9]*\.?[0-9]+(?:[eE][+-]?[0-9]+)?)", text),
        max_skewness=_number(r"Max skewness = ([0-9]*\.?[0-9]+(?:[eE][+-]?[0-9]+)?)", text),
        max_aspect_ratio=_number(r"Max aspect ratio = ([0-9]*\.?[0-9]+(?:[eE][+-]?[0-9]+)?)", text),
        h0_m=h0_m,
        mesh_ok="Mesh OK." in text and failed == 0,
        failed_checks=failed,
    )


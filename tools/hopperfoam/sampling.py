# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""Time-averaged fields of a finished run, sampled anywhere in the (r, z) plane.

Averages are OpenFOAM's: the ``intervalMeans`` fieldAverage function object
(cases/silo/system/controlDict) writes, at every write time, the time mean of
alpha.particles and U.particles over the interval since the previous write
(``restartOnOutput``).  The mean over the steady window is the
length-weighted mean of the intervals that overlap it.

Fields are read with PyFoam at the cell centres OpenFOAM writes
(``writeCellCentres``), together with their face values on the walls (so the
interpolation reaches the walls: without them the half cell next to the slip
wall of the free-fall tube, 12 % of its area at the coarse level, is lost).
Every case is reduced to the (r, z) half-plane by its hopper shape
(``shape.to_plane``; for the axisymmetric hopper a wedge already is the plane,
the cells of a 3D case that share an (r, z) position -- the azimuthal copies of
the revolved profile -- are averaged, which is the azimuthal average). The
points are mirrored about the axis (a symmetric field is even in r, its radial
velocity odd), so the axis lies inside the data, and interpolated linearly on
their Delaunay triangulation (matplotlib.tri); triangles whose centroid lies
outside the silo are masked, so no value is made up across a wall."""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

import numpy as np

from . import foam
from .folder import time_dirs
from .layout import ALPHA_MEAN, CONSTANT_DIR, U_MEAN
from .series import read_field
from .shape import axisymmetric_plane

MEAN_FIELDS = (ALPHA_MEAN, U_MEAN)
"""Written by the intervalMeans function object at every write time."""
WALLS = ("tubeWall", "hopperWall", "siloWall")
"""Patches whose face values join the cell values (the mesh's walls)."""


def window_weights(times: list[float], t_start_s: float, t_end_s: float,
                   interval_s: float = math.inf) -> np.ndarray:
    """Weight of each write time's interval (t_prev, t_k]: its length if it lies
    inside the window (a part-overlapping interval would bring in the start-up),
    else 0.  The first interval starts at 0.  A mean written at t_k covers at most
    ``interval_s`` (the write interval: the means restart at every write), so a
    missing time directory leaves a gap instead of doubling its successor's
    weight (see :func:`uncovered_s`).  Weights sum to 1; ValueError when no
    interval lies inside the window.
    """
    t = np.asarray(times, float)
    prev = np.concatenate([[0.0], t[:-1]])
    tol = 1e-6 * max(t_end_s, 1e-12)
    inside = (prev >= t_start_s - tol) & (t <= t_end_s + tol)
    length = np.where(inside, np.minimum(t - prev, interval_s), 0.0)
    if length.sum() <= 0:
        raise ValueError(f"no written interval lies inside the window [{t_start_s:g}, {t_end_s:g}] s "
                         f"(written times: {', '.join(f'{v:g}' for v in t)}): write more "
                         "often (run.write_interval_s) or run longer")
    return length / length.sum()


def uncovered_s(times: list[float], t_start_s: float, t_end_s: float,
                interval_s: float) -> float:
    """Simulated time inside the window that no written mean covers (a time
    directory deleted or lost): the profiles average over less than the window."""
    t = np.asarray(times, float)
    prev = np.concatenate([[0.0], t[:-1]])
    tol = 1e-6 * max(t_end_s, 1e-12)
    inside = (prev >= t_start_s - tol) & (t <= t_end_s + tol)
    gap = np.where(inside, t - prev - interval_s, 0.0)
    return float(np.sum(gap[gap > 1e-6 * interval_s]))


def window_mean(case: Path, t_start_s: float, t_end_s: float,
                names: tuple[str, ...] = MEAN_FIELDS, interval_s: float = math.inf
                ) -> tuple[dict[str, np.ndarray], int, float]:
    """Cell (then wall-face) values of each field averaged over the window
    (interval means, weighted), the number of intervals used, and the time of the
    window no mean covers (:func:`uncovered_s`)."""
    dirs = [(float(d.name), d.name) for d in time_dirs(case)
            if float(d.name) > 0 and (d / names[0]).exists()]
    if not dirs:
        raise FileNotFoundError(
            f"{case}: no time directory holds {names[0]}: the case ran without the "
            "intervalMeans function object (re-create it with `hopperfoam case`)")
    w = window_weights([t for t, _ in dirs], t_start_s, t_end_s, interval_s)
    gap = (uncovered_s([t for t, _ in dirs], t_start_s, t_end_s, interval_s)
           if math.isfinite(interval_s) else 0.0)
    out: dict[str, np.ndarray] = {}
    for name in names:
        acc: np.ndarray | None = None
        for (_, d), wk in zip(dirs, w):
            if wk == 0:
                continue
            v = wk * read_field(case, d, name, WALLS)
            acc = v if acc is None else acc + v
        if acc is None:
            raise ValueError(f"{case}: no written time of {name} falls in the window "
                             f"{t_start_s:g}-{t_end_s:g} s")
        out[name] = acc
    return out, int(np.count_nonzero(w)), gap


def cell_centres(case: Path) -> np.ndarray:
    """Cell centres then wall face centres (n, 3), in the order of :func:`window_mean`;
    written once by OpenFOAM's writeCellCentres into 0/."""
    path = Path(case) / "0" / "C"
    if not path.exists():
        foam.run_step(case, ["postProcess", "-func", "writeCellCentres", "-time", "0"],
                      overwrite=True)
    return read_field(case, "0", "C", WALLS)


def _foam_list(path: Path) -> str:
    """The body of an ASCII OpenFOAM list file (header and comments dropped):
    ``N ( ... )``."""
    import re

    text = re.sub(r"/\*.*?\*/|//[^\n]*", " ", path.read_text(), flags=re.S)
    return re.sub(r"FoamFile\s*\{[^}]*\}", " ", text).strip()


def read_label_list(path: Path) -> np.ndarray:
    """An ASCII OpenFOAM label list (polyMesh/owner, neighbour): ``N ( l0 l1 ... )``,
    its count checked."""
    count, _, rest = _foam_list(Path(path)).partition("(")
    labels = np.array(rest.rpartition(")")[0].split(), dtype=int)
    if labels.size != int(count):
        raise ValueError(f"{path}: {labels.size} labels where the list says {count.strip()}")
    return labels


def read_poly_mesh(case: Path) -> tuple[np.ndarray, list[list[int]], np.ndarray, np.ndarray]:
    """The case's ASCII constant/polyMesh: points (n, 3), each face's point labels,
    owner and neighbour.  OSError or ValueError where it is missing or not ASCII."""
    import re

    poly = Path(case) / CONSTANT_DIR / "polyMesh"
    points = np.array(re.findall(r"\(([-+0-9.eE]+) ([-+0-9.eE]+) ([-+0-9.eE]+)\)",
                                 _foam_list(poly / "points")), float)
    faces = [list(map(int, f.split()))
             for f in re.findall(r"\d+\(([\d ]+)\)", _foam_list(poly / "faces"))]
    return points, faces, read_label_list(poly / "owner"), read_label_list(poly / "neighbour")


def cell_outlines_rz(case: Path) -> list[np.ndarray] | None:
    """Each cell's outline in the (r, z) half-plane, in OpenFOAM's cell order, from
    constant/polyMesh: the (r, z) of the cell's points, one each, ordered round
    their mean.  For a wedge (a 3D mesh's azimuthal copies overlap in the plane,
    and a binary or compressed mesh is not read here: None)."""
    try:
        points, faces, owner, neighbour = read_poly_mesh(case)
    except (OSError, ValueError):
        return None
    if not len(points) or len(faces) != len(owner):
        return None
    theta = np.arctan2(points[:, 1], points[:, 0])
    if np.ptp(theta) > np.radians(30):  # not a wedge
        return None
    cells: list[set[int]] = [set() for _ in range(owner.max() + 1)]
    for f, face in enumerate(faces):
        cells[owner[f]].update(face)
        if f < len(neighbour):
            cells[neighbour[f]].update(face)
    r, z = np.hypot(points[:, 0], points[:, 1]), points[:, 2]
    out = []
    for cell in cells:
        ids = list(cell)
        rz = np.unique(np.round(np.column_stack([r[ids], z[ids]]), 9), axis=0)
        c = rz.mean(axis=0)
        out.append(rz[np.argsort(np.arctan2(rz[:, 1] - c[1], rz[:, 0] - c[0]))])
    return out


@dataclass
class PlaneField:
    """Scalar fields on the (r, z) half-plane, interpolated linearly (mirrored about the axis)."""

    r_m: np.ndarray
    z_m: np.ndarray
    values: dict[str, np.ndarray]
    odd: tuple[str, ...] = ("v_r",)
    """Fields that change sign under r -> -r."""
    inside: Callable[[np.ndarray, np.ndarray], np.ndarray] | None = None
    """inside(r, z) -> bool array: the silo's fluid region (for masking triangles)."""

    def __post_init__(self) -> None:
        import matplotlib.tri as mtri

        r = np.concatenate([self.r_m, -self.r_m[self.r_m > 0]])
        z = np.concatenate([self.z_m, self.z_m[self.r_m > 0]])
        self._tri = mtri.Triangulation(r, z)
        # degenerate triangles (collinear cell centres, as a 3D mesh's paved core gives)
        # make the interpolator fail ("Triangulation is invalid"): masked, as is what
        # lies outside the profile
        tri = self._tri.triangles
        area = 0.5 * np.abs((r[tri[:, 1]] - r[tri[:, 0]]) * (z[tri[:, 2]] - z[tri[:, 0]])
                            - (r[tri[:, 2]] - r[tri[:, 0]]) * (z[tri[:, 1]] - z[tri[:, 0]]))
        mask = area <= 1e-12
        if self.inside is not None:
            rc, zc = r[tri].mean(axis=1), z[tri].mean(axis=1)
            mask |= ~self.inside(np.abs(rc), zc)
        self._tri.set_mask(mask)
        self._interp = {}
        for name, v in self.values.items():
            mirror = -v[self.r_m > 0] if name in self.odd else v[self.r_m > 0]
            self._interp[name] = mtri.LinearTriInterpolator(self._tri, np.concatenate([v, mirror]))

    def subset(self, keep: np.ndarray) -> "PlaneField":
        """The same fields from the points where ``keep`` holds only."""
        return PlaneField(self.r_m[keep], self.z_m[keep],
                          {k: v[keep] for k, v in self.values.items()}, self.odd, self.inside)

    def __call__(self, name: str, r_m, z_m) -> np.ndarray:
        """Values at the points (NaN outside the data)."""
        r, z = np.broadcast_arrays(np.asarray(r_m, float), np.asarray(z_m, float))
        return np.ma.filled(self._interp[name](r, z).astype(float), np.nan)


def plane_field(centres_m: np.ndarray, alpha: np.ndarray, U: np.ndarray,
                inside: Callable | None = None, decimals: int = 6,
                to_plane: Callable = axisymmetric_plane) -> PlaneField:
    """phi, v_z, v_r and |v| on the (r, z) plane from cell values of a mesh.

    ``to_plane(centres, U) -> (r, z, v_r)`` is the hopper shape's reduction
    (``shape.to_plane``; axisymmetric by default).  Cells at the same (r, z)
    (rounded to ``decimals`` digits in metres, 1 um: the azimuthal copies of a
    revolved mesh) are averaged: the azimuthal mean.
    """
    r, z, v_r = to_plane(centres_m, U)
    cols = {"phi": alpha, "v_z": U[:, 2], "v_r": v_r, "speed": np.linalg.norm(U, axis=1)}
    key = np.round(np.column_stack([r, z]), decimals)
    uniq, inverse, counts = np.unique(key, axis=0, return_inverse=True, return_counts=True)
    inverse = inverse.ravel()
    pooled = {}
    for name, v in cols.items():
        pooled[name] = np.bincount(inverse, weights=v, minlength=len(uniq)) / counts
    r_p = np.bincount(inverse, weights=r, minlength=len(uniq)) / counts
    z_p = np.bincount(inverse, weights=z, minlength=len(uniq)) / counts
    return PlaneField(r_p, z_p, pooled, inside=inside)

# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""The particle-pressure face force against the drop of the particle pressure (issue 40).

The solver's particle phase feels, on each internal face f between cells P and N, a
force per unit volume F_f from its pressure p_s (the project's build writes it at each
write time of a run with run.write_closures, as particleFaceForce.particles beside
ps.particles; tools/native/particlePressure).  Times the face's distance
delta_f = max(n_f . (x_N - x_P), 0.05 |x_N - x_P|) (OpenFOAM's non-orthogonal delta,
the one its face-normal gradients divide by) it should equal the drop
dp_f = p_s,N - p_s,P.  The consistent force is that by construction; the linearised
one, interp(dp_s/dphi) (phi_N - phi_P), is it only where p_s is nearly linear over the
face.  Per written time:

    rel_sum     = sum_f |F_f delta_f - dp_f| / sum_f |dp_f|
    worst face  = the face of the largest |F_f delta_f - dp_f|, with its ratio
                  F_f delta_f / dp_f, the two cells' phi and p_s and where it sits
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from .layout import ALPHA_FIELD
from .sampling import read_poly_mesh
from .series import read_field

FORCE_FIELD = "particleFaceForce.particles"
PRESSURE_FIELD = "ps.particles"
NON_ORTHOGONAL_FLOOR = 0.05
"""OpenFOAM's floor of n.d / |d| in its non-orthogonal delta coefficients."""


@dataclass(frozen=True)
class FaceGeometry:
    owner: np.ndarray
    """Owner cell of each internal face."""
    neighbour: np.ndarray
    centre_m: np.ndarray
    """Face centres (faces, 3)."""
    delta_m: np.ndarray
    """max(n . (x_N - x_P), 0.05 |x_N - x_P|) per internal face."""


def face_geometry(case: Path, cell_centres_m: np.ndarray) -> FaceGeometry:
    """The internal faces of the case's ASCII constant/polyMesh: their cells, centres
    and deltas (cell centres as OpenFOAM computes them, writeCellCentres)."""
    points, all_faces, owner, neighbour = read_poly_mesh(case)
    n_int = len(neighbour)
    faces = [np.array(f) for f in all_faces[:n_int]]
    area = np.empty((n_int, 3))
    centre = np.empty((n_int, 3))
    for i, f in enumerate(faces):  # a polygon's area vector about its point average
        p = points[f]
        c = p.mean(axis=0)
        area[i] = 0.5 * np.cross(p - c, np.roll(p, -1, axis=0) - c).sum(axis=0)
        centre[i] = c
    normal = area / np.linalg.norm(area, axis=1)[:, None]
    d = cell_centres_m[neighbour] - cell_centres_m[owner[:n_int]]
    delta = np.maximum(np.einsum("ij,ij->i", normal, d),
                       NON_ORTHOGONAL_FLOOR * np.linalg.norm(d, axis=1))
    return FaceGeometry(owner[:n_int], neighbour, centre, delta)


@dataclass(frozen=True)
class FaceForce:
    time: str
    faces: int
    rel_sum: float
    worst_ratio: float
    """F delta / dp on the worst face (nan where its dp is zero)."""
    worst_force_Pa: float
    """F delta there."""
    worst_drop_Pa: float
    worst_phi: tuple[float, float]
    """phi of its lower-p_s and its higher-p_s cell."""
    worst_ps_Pa: tuple[float, float]
    worst_r_m: float
    worst_z_m: float

    def to_dict(self) -> dict:
        return asdict(self)


def compare(force_Pa_m: np.ndarray, ps_Pa: np.ndarray, phi: np.ndarray,
            geometry: FaceGeometry, time: str = "") -> FaceForce:
    """The face force F (internal faces) against the face drops of p_s (cells)."""
    g = geometry
    drop = ps_Pa[g.neighbour] - ps_Pa[g.owner]
    force = force_Pa_m * g.delta_m
    miss = np.abs(force - drop)
    total = float(np.abs(drop).sum())
    w = int(np.argmax(miss))
    lo, hi = (g.owner[w], g.neighbour[w]) if drop[w] >= 0 else (g.neighbour[w], g.owner[w])
    return FaceForce(
        time=time, faces=len(drop),
        rel_sum=float(miss.sum()) / total if total > 0 else math.nan,
        worst_ratio=float(force[w] / drop[w]) if drop[w] != 0 else math.nan,
        worst_force_Pa=float(force[w]), worst_drop_Pa=float(drop[w]),
        worst_phi=(float(phi[lo]), float(phi[hi])),
        worst_ps_Pa=(float(ps_Pa[lo]), float(ps_Pa[hi])),
        worst_r_m=float(math.hypot(g.centre_m[w, 0], g.centre_m[w, 1])),
        worst_z_m=float(g.centre_m[w, 2]))


def written_times(case: Path) -> list[str]:
    """The case's times that hold both the face force and p_s, in order."""
    times = [d for d in Path(case).iterdir()
             if d.is_dir() and (d / FORCE_FIELD).exists() and (d / PRESSURE_FIELD).exists()]
    return [d.name for d in sorted(times, key=lambda d: float(d.name))]


def case_face_force(case: Path, time: str | None = None) -> FaceForce:
    """The comparison at ``time`` (default: the last time that has the fields)."""
    from .sampling import cell_centres

    case = Path(case)
    times = written_times(case)
    if not times:
        raise FileNotFoundError(
            f"{case}: no time holds {FORCE_FIELD} and {PRESSURE_FIELD}; run with "
            "--set run.write_closures=true in the project's build")
    time = time or times[-1]
    n_cells = len(read_field(case, time, PRESSURE_FIELD))
    geometry = face_geometry(case, cell_centres(case)[:n_cells])
    return compare(read_field(case, time, FORCE_FIELD), read_field(case, time, PRESSURE_FIELD),
                   read_field(case, time, ALPHA_FIELD), geometry, time)

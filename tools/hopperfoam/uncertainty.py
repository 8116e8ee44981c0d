# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""The uncertainty a user sees beside W (issue 27, item 7), split as ASME V&V 20
(2009) splits a validation uncertainty:

- statistical: the batch-means error of W over its steady window (analysis);
- numerical: the grid convergence index of W at the run's angle and level, from
  the mesh ladder of the same model (validation/convergence/grid_*.csv, each written
  by validation/grid_convergence.py; hopperfoam.convergence), GCI x W;
- input: the band of W over the measured wall friction, 15.3 deg (glass on
  Lucite) to 17.7 deg (on aluminium), seed 000 Table I (validation/prediction/wall_band.csv,
  written by validation/wall_band.py).

The experimental uncertainty (seed 002's standard deviation of W90,
reference.W90_ERR_G_S) is the measurement's, and stays with the measurement.
A ladder or band measured for another model (any scene field but the angle and
the level differing) is not used: the columns are then NaN with the reason.
"""

from __future__ import annotations

import csv
import dataclasses
import math
from dataclasses import dataclass
from pathlib import Path

from . import convergence
from .layout import REPO
from .scene import LEVELS, RECORD_DEFAULTS, WALL_FRICTION_BAND_DEG, Scene

LADDER_CSV = REPO / "validation" / "convergence" / "grid_convergence.csv"
"""The default model's ladder (issue 26)."""
LADDER_GLOB = "grid_*.csv"
"""Every ladder of validation/grid_convergence.py in LADDER_CSV's folder: each row
names its model, so a model's ladder is found whichever file holds it (a plane
wedge's in grid_wedge.csv)."""
WALL_BAND_CSV = REPO / "validation" / "prediction" / "wall_band.csv"
WALL_BAND_DEG = WALL_FRICTION_BAND_DEG
"""The measured wall friction of glass beads (seed 000 Table I: Lucite, aluminium)."""

RESOLVED = 2.0
"""A ladder step counts only where it exceeds this many combined statistical errors."""
LADDER_FREE = ("geometry.alpha_deg", "numerics.level")
"""The fields a ladder varies: every other field is part of the model."""
NOT_MODEL = ("run.",)
"""Run control (end time, steady rule, cores, writes) does not change the model."""


ID_REFERENCE = RECORD_DEFAULTS
"""The defaults the stored ladders' model ids were named against, where a default has
changed since (the former defaults a record without the field meant): a scene at
today's default of such a field is named by it (the outlet at the still air's
pressure, issue 40), so it finds no ladder made at the old one."""


def model_id(scene: Scene, free: tuple[str, ...] = LADDER_FREE) -> str:
    """The scene's fields that differ from the defaults (ID_REFERENCE's where a default
    has changed), 'group.field=value' sorted and joined by spaces, or 'default': which
    model (and mesh pattern) a ladder row belongs to, whatever its angle and level."""
    default = Scene().with_overrides(**ID_REFERENCE)
    out = []
    for part in dataclasses.fields(scene):
        mine, ref = getattr(scene, part.name), getattr(default, part.name)
        for f in dataclasses.fields(mine):
            key = f"{part.name}.{f.name}"
            if key in free or key.startswith(NOT_MODEL):
                continue
            if getattr(mine, f.name) != getattr(ref, f.name):
                out.append(f"{key}={getattr(mine, f.name)}")
    return " ".join(sorted(out)) or "default"


@dataclass(frozen=True)
class Numerical:
    """The numerical uncertainty of W at one angle and level."""

    gci_rel: float
    """GCI_fine of the triplet with this level finest, a fraction of W; NaN if none."""
    verdict: str
    """'converging', or why there is no GCI."""


def read_rows(path: Path) -> list[dict]:
    if not path.exists():
        return []
    with path.open() as fh:
        return list(csv.DictReader(fh))


def _float(row: dict, key: str) -> float:
    try:
        return float(row.get(key, "nan"))
    except ValueError:
        return math.nan


def ladder_rows() -> list[dict]:
    """The rows of every ladder file (LADDER_GLOB), LADDER_CSV's first; a model,
    angle and level a later file repeats is the first file's."""
    out, seen = [], set()
    paths = [LADDER_CSV] + sorted(p for p in LADDER_CSV.parent.glob(LADDER_GLOB) if p != LADDER_CSV)
    for path in paths:
        for r in read_rows(path):  # [] for a missing file
            key = (r.get("model"), r.get("alpha_deg"), r.get("level"))
            if key not in seen:
                seen.add(key)
                out.append(r)
    return out


def ladder_gci(rows: list[dict], model: str, alpha_deg: float, level: str) -> Numerical:
    """The GCI of ``level`` at a ladder angle: the triplet of ``level`` and the
    next two coarser levels of ``model`` at ``alpha_deg``."""
    mine = [r for r in rows if r.get("model") == model and _float(r, "alpha_deg") == alpha_deg
            and math.isfinite(_float(r, "W_g_s"))]
    h = LEVELS[level]
    trio = sorted((r for r in mine if LEVELS.get(r["level"], 0.0) >= h - 1e-12),
                  key=lambda r: LEVELS[r["level"]])[:3]
    if len(trio) < 3 or trio[0]["level"] != level:
        return Numerical(math.nan, f"no ladder of three levels from {level} at {alpha_deg:g} deg")
    h1, h2, h3 = (_float(r, "h_d") for r in trio)
    f1, f2, f3 = (_float(r, "W_g_s") for r in trio)
    s1, s2, s3 = (_float(r, "W_err_g_s") for r in trio)
    # a step within twice its combined statistical error is not measured by the runs
    for step, err in ((f2 - f1, math.hypot(s1, s2)), (f3 - f2, math.hypot(s2, s3))):
        if abs(step) < RESOLVED * err:
            return Numerical(math.nan, f"not resolved at {alpha_deg:g} deg (a step of "
                                       f"{abs(step):.1f} g/s within {RESOLVED:g} x its "
                                       f"statistical error {err:.1f} g/s)")
    t = convergence.triplet((h1, h2, h3), (f1, f2, f3))
    if t.verdict != "converging":
        return Numerical(math.nan, f"{t.verdict} at {alpha_deg:g} deg "
                                   f"(e21/e32 = {t.ratio:+.2f})")
    return Numerical(t.gci_fine, "converging")


def numerical_uncertainty(scene: Scene, rows: list[dict] | None = None) -> Numerical:
    """The GCI at the scene's angle and level.  Between ladder angles the larger
    of the two neighbours' (no interpolation of an uncertainty); outside them, or
    with a neighbour not converging, none."""
    rows = ladder_rows() if rows is None else rows
    model, level, alpha = model_id(scene), scene.numerics.level, scene.geometry.alpha_deg
    angles = sorted({_float(r, "alpha_deg") for r in rows if r.get("model") == model})
    if not angles:
        return Numerical(math.nan, f"no ladder of this model ({model}) in "
                                   f"{LADDER_CSV.parent.name}/{LADDER_GLOB}")
    if alpha in angles:
        return ladder_gci(rows, model, alpha, level)
    below = [a for a in angles if a < alpha]
    above = [a for a in angles if a > alpha]
    if not below or not above:
        return Numerical(math.nan, f"{alpha:g} deg is outside the ladder's angles "
                                   f"{angles[0]:g}-{angles[-1]:g}")
    pair = [ladder_gci(rows, model, a, level) for a in (below[-1], above[0])]
    bad = [n.verdict for n in pair if not math.isfinite(n.gci_rel)]
    if bad:
        return Numerical(math.nan, "; ".join(bad))
    return Numerical(max(n.gci_rel for n in pair), "converging")


def wall_band_g_s(scene: Scene, rows: list[dict] | None = None) -> tuple[float, str]:
    """W at 17.7 deg wall friction minus W at 15.3 deg, g/s, at the scene's angle
    and level (validation/prediction/wall_band.csv), and why not if there is none."""
    rows = read_rows(WALL_BAND_CSV) if rows is None else rows
    model = model_id(scene, LADDER_FREE + ("granular.wall_friction_angle_deg",))
    for r in rows:
        if (r.get("model") == model and _float(r, "alpha_deg") == scene.geometry.alpha_deg
                and r.get("level") == scene.numerics.level):
            band = _float(r, "W_17_7_g_s") - _float(r, "W_15_3_g_s")
            if math.isfinite(band):
                return band, "measured"
    return math.nan, (f"no wall-friction band for {scene.geometry.alpha_deg:g} deg at "
                      f"{scene.numerics.level} of this model in {WALL_BAND_CSV.name}")


def columns(scene: Scene, W_g_s: float, W_err_g_s: float) -> dict:
    """The three error columns of results.json and W_alpha, with the reasons of
    any NaN."""
    num = numerical_uncertainty(scene)
    band, band_why = wall_band_g_s(scene)
    return {"W_err_stat_g_s": W_err_g_s,
            "W_err_num_g_s": num.gci_rel * abs(W_g_s),
            "W_gci": num.gci_rel,
            "W_err_num_source": num.verdict,
            "W_wall_band_g_s": band,
            "W_wall_band_source": band_why}

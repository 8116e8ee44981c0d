# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""Verification cases that test the numerics, not the physics.

``rotated_copy``: the same case with mesh and gravity rotated by an angle
about the y axis.  The physics is identical, so every result (cell
velocities rotated back, the outlet flux) must be too; on Debian's stock
v1912 binaries it is not (cells that are not aligned with the axes get wrong
velocities, see validation/build/README.md).  The fill is copied from the prepared original (the
rotated frame would select other cells with setFields' box).
"""

from __future__ import annotations

import math
import re
import shutil
from pathlib import Path

import numpy as np

from . import foam
from .layout import ALPHA_FIELD, CONSTANT_DIR


def rotation_about_y(angle_deg: float) -> np.ndarray:
    """Rotation matrix taking z to (sin a, 0, cos a)."""
    a = math.radians(angle_deg)
    return np.array([[math.cos(a), 0.0, math.sin(a)],
                     [0.0, 1.0, 0.0],
                     [-math.sin(a), 0.0, math.cos(a)]])


def _vec(v: np.ndarray) -> str:
    return "(" + " ".join(f"{x:.17g}" for x in v) + ")"


def rotated_copy(case: Path, out: Path, angle_deg: float) -> np.ndarray:
    """Copy a prepared case (0/ with the fill) to ``out`` and rotate its mesh
    and gravity by ``angle_deg`` about y.  Returns the rotation matrix."""
    case, out = Path(case), Path(out)
    if not (case / "0" / ALPHA_FIELD).exists():
        raise FileNotFoundError(f"{case}/0 has no fill: prepare the case first")
    shutil.copytree(case, out)
    rot = rotation_about_y(angle_deg)
    z = rot @ np.array([0.0, 0.0, 1.0])
    foam.run_step(out, ["transformPoints", "-rotate", f"((0 0 1) {_vec(z)})"])
    g_file = out / CONSTANT_DIR / "g"
    text, n = re.subn(r"^value\s+.*;", f"value           {_vec(rot @ np.array([0.0, 0.0, -9.81]))};",
                      g_file.read_text(), count=1, flags=re.M)
    if n != 1:
        raise RuntimeError(f"no 'value' entry in {g_file}")
    g_file.write_text(text)
    return rot

"""hopperfoam: granular silo and hopper discharge with OpenFOAM's two-fluid model.

Pipeline, one module each: scene -> geometry -> mesh -> case -> run -> analysis -> report.
"""

from pathlib import Path

from .layout import SYSTEM_DIR

REPO = Path(__file__).resolve().parents[2]
"""The project checkout (the package is installed editable from tools/)."""
CASE_TEMPLATE = REPO / "cases" / "silo"
MESH_SKELETON = REPO / "meshes" / SYSTEM_DIR

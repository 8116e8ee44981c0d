# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""hopperfoam: granular silo and hopper discharge with OpenFOAM's two-fluid model.

Pipeline, one module each: scene -> geometry -> mesh -> case -> run -> analysis -> report.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING

if TYPE_CHECKING:  # the public API, imported on first use (below)
    from .pipeline import Job, analyze, run_case, write_case
    from .results import summary_line
    from .run import RunError
    from .scene import Layers, Scene, SceneError, compose, load_parameter_set, parse_sets
    from .sweep import run as run_sweep

API = {
    "Scene": "scene", "Layers": "scene", "compose": "scene", "parse_sets": "scene",
    "load_parameter_set": "scene", "SceneError": "scene",
    "Job": "pipeline", "run_case": "pipeline", "write_case": "pipeline", "analyze": "pipeline",
    "RunError": "run", "summary_line": "results", "run_sweep": "sweep.run",
}
"""What a user of the package imports from ``hopperfoam`` (name -> module[.attribute]):
a scene, its layers, one case from scene to results, a sweep."""
__all__ = [
    "Scene", "Layers", "compose", "parse_sets", "load_parameter_set", "SceneError",
    "Job", "run_case", "write_case", "analyze", "RunError", "summary_line", "run_sweep",
]

def __getattr__(name: str):
    """The public API's names, each imported from its module on first use (so
    ``import hopperfoam`` stays as light as layout)."""
    if name not in API:
        raise AttributeError(f"module 'hopperfoam' has no attribute {name!r}")
    module, _, attribute = API[name].partition(".")
    return getattr(importlib.import_module(f".{module}", __name__), attribute or name)

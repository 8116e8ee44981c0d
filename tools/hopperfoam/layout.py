"""What a case folder holds, by name: the one place the file names of a case and
the names of its function objects are written (the function objects themselves
are in cases/silo/system/controlDict).  Every module reads them here."""

from __future__ import annotations

# --- records hopperfoam writes ------------------------------------------------
SCENE_JSON = "scene.json"
"""The scene the case was made from (hopperfoam case)."""
PARAMETERS_JSON = "parameters.json"
"""Every scene field's value and where it came from (scene.compose)."""
MESH_JSON = "mesh.json"
"""checkMesh's numbers (hopperfoam mesh)."""
MESH_PNG = "mesh.png"
"""The (r, z) picture of the mesh."""
RUN_JSON = "run.json"
"""How the solver's run went: status, steps, times, restarts, fault."""
VERDICT_JSON = "verdict.json"
"""stable, diverged or crashed, with the time, field and place."""
RESULTS_JSON = "results.json"
"""W with its steady window and error, the mass balance, the profile fits."""
W_CSV, W_PNG = "W_t.csv", "W_t.png"
"""W(t) and the discharged mass."""
OUTLET_CSV, CENTRELINE_CSV, BED_CSV = "outlet_profile.csv", "centreline.csv", "bed_profiles.csv"
"""The steady-window profiles at the outlet, on the axis and across the bed."""

# --- OpenFOAM's output ----------------------------------------------------------
SOLVER_LOG = "log.twoPhaseEulerFoam"

# --- folders beside or inside a case -------------------------------------------
PREVIOUS_DIR = "previous"
"""<parent>/previous/<case>: the finished run `hopperfoam all --force` replaced."""
CORRUPT_DIR = "corrupt"
"""<case>/corrupt/<time>: a time directory with an unreadable field, set aside."""

# --- function objects of the case template (cases/silo/system/controlDict) ------
SOLIDS_OUTLET = "solidsOutlet"
"""Solids mass flow through the outlet patch (kg/s of the wedge)."""
SOLIDS_TOP = "solidsTop"
"""... through the top."""
SOLIDS_INVENTORY = "solidsInventory"
"""Solid volume in the domain, for the mass balance."""
INTERVAL_MEANS = "intervalMeans"
"""alpha.particlesMean and U.particlesMean over each write interval."""
ALPHA_RANGE = "alphaRange"
"""fieldMinMax of alpha.particles, watched by the monitor."""
FUNCTION_OBJECTS = (SOLIDS_OUTLET, SOLIDS_TOP, SOLIDS_INVENTORY, INTERVAL_MEANS, ALPHA_RANGE)

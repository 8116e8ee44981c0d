# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""What a case folder holds, by name: the one place the file names of a case and
the names of its function objects are written (the function objects themselves
are in cases/silo/system/controlDict).  Every module reads them here."""

from __future__ import annotations

from pathlib import Path

# --- where the project is -----------------------------------------------------
REPO = Path(__file__).resolve().parents[2]
"""The project checkout (the package is installed editable from tools/)."""
CASE_TEMPLATE = REPO / "cases" / "silo"
"""The silo case every case is made from (hopperfoam.case)."""

# --- records hopperfoam writes ------------------------------------------------
SCENE_JSON = "scene.json"
"""The scene the case was made from (hopperfoam case)."""
WRITTEN_SCENE_JSON = "written_scene.json"
"""The scene the case's sceneDict and mesh were last written from: `run` applies
an edit of scene.json before the run and refuses one after it started."""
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
OUTLET_PNG, CENTRELINE_PNG, BED_PNG = "outlet_profiles.png", "centreline.png", "bed_profiles.png"
"""... and their figures."""
FLOW_MAP_PNG = "flow_map.png"
"""The steady-window speed over the (r, z) plane, stagnant cells marked."""

VTK_DIR = "VTK"
"""foamToVTK's output (hopperfoam vtk)."""

# --- OpenFOAM's case structure, as the template (cases/silo) has it ---------------
ORIG_DIR = "0.orig"
"""The initial fields, restored to 0/ before each run."""
SYSTEM_DIR, CONSTANT_DIR = "system", "constant"
MESH_SKELETON = REPO / "meshes" / SYSTEM_DIR
"""The mesh tools' system/ files (hopperfoam.mesh)."""
SCENE_DICT = "sceneDict"
"""constant/sceneDict: the scene's values, included by every dictionary of the case."""
MESH_MSH = "silo.msh"
"""The gmsh mesh file gmshToFoam reads."""
ALPHA_FIELD, U_FIELD = "alpha.particles", "U.particles"
"""The solid fraction and the particle velocity."""
ALPHA_MEAN, U_MEAN = "alpha.particlesMean", "U.particlesMean"
"""Their means over each write interval (the intervalMeans function object)."""

# --- OpenFOAM's output ----------------------------------------------------------
SOLVER_LOG = "log.twoPhaseEulerFoam"
POST_PROCESSING_DIR = "postProcessing"
"""postProcessing/<function object>/<start time>/: the function objects' series."""
DISCARDED_DIR = "postProcessing.discarded"
"""Function-object output from past a restart time, set aside (run.discard_output_from)."""
FIELD_MIN_MAX_DAT = "fieldMinMax.dat"
"""The alphaRange function object's file."""

# --- folders beside or inside a case -------------------------------------------
PREVIOUS_DIR = "previous"
"""<parent>/previous/<case>: the finished run `hopperfoam all --force` replaced."""
JOB_SUFFIX = ".job.json"
"""<parent>/<case>.job.json: the job (scene, parameters, restart choices) a driver
hands the case's own process (hopperfoam.pipeline)."""
LOG_SUFFIX = ".log"
"""<parent>/<case>.log: that process's output."""
EXIT_SUFFIX = ".exit"
"""<parent>/<case>.exit: its exit code, written by a Slurm task (hopperfoam.slurm)."""
SLURM_DIR = "slurm"
"""<work>/slurm/: a job array's job list, batch script and Slurm's task output."""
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
FLOW_OUTPUTS = (OUTLET_CSV, CENTRELINE_CSV, BED_CSV, OUTLET_PNG, CENTRELINE_PNG, BED_PNG,
                FLOW_MAP_PNG)
"""The outlet / centreline / bed analysis's files (hopperfoam.outlet)."""
RUN_OUTPUTS = (RUN_JSON, VERDICT_JSON, RESULTS_JSON, W_CSV, W_PNG, *FLOW_OUTPUTS)
"""The files a run and its analysis write into a case folder (beside its time
directories, logs and the folders of RUN_OUTPUT_DIRS): what `hopperfoam clean`
removes, so nothing of a deleted run is left looking like a result."""
RUN_OUTPUT_DIRS = (POST_PROCESSING_DIR, DISCARDED_DIR, CORRUPT_DIR, VTK_DIR)
"""... and the folders."""
KEPT_LOGS = ("log.gmshToFoam", "log.checkMesh")
"""The mesh's logs, which clean keeps with the mesh."""

FUNCTION_OBJECTS = (SOLIDS_OUTLET, SOLIDS_TOP, SOLIDS_INVENTORY, INTERVAL_MEANS, ALPHA_RANGE)

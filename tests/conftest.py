# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""Shared fixtures: a smoke-level mesh/case built once per test session."""

import shutil

import pytest

from hopperfoam.scene import Scene


def have_openfoam() -> bool:
    return shutil.which("twoPhaseEulerFoam") is not None and shutil.which("gmshToFoam") is not None


needs_openfoam = pytest.mark.skipif(not have_openfoam(), reason="OpenFOAM not installed (run ./Alltest)")


@pytest.fixture(scope="session")
def smoke_scene() -> Scene:
    return Scene().with_overrides(numerics={"level": "smoke"})


@pytest.fixture(scope="session")
def smoke_run(tmp_path_factory, smoke_scene):
    """The flat silo on the smoke mesh, 0.3 s of discharge, with the project's
    build and Johnson-Jackson walls: (case path, RunRecord, results dict)."""
    if not have_openfoam():
        pytest.skip("OpenFOAM not installed (run ./Alltest)")
    from hopperfoam import case, results, run

    scene = smoke_scene.with_overrides(
        run={"end_time_s": 0.3, "write_interval_s": 0.1, "stop_when_steady": False,
             "steady_min_window_s": 0.1})
    path = tmp_path_factory.mktemp("run") / "flat_smoke"
    case.write(scene, path)
    record = run.run(path)
    return path, record, results.analyze(path)


def steady_exit(work) -> int:
    """The exit code a sweep or report of ``work`` must give: 0 if every case has a
    W (a window that is not steady has one too, with the error of its wander: issue
    41), else 1."""
    import json
    import math
    from pathlib import Path

    results = [json.loads(p.read_text()) for p in Path(work).glob("*/results.json")]
    assert results, f"no results.json under {work}"
    return 0 if all(math.isfinite(r.get("W_g_s", math.nan)) for r in results) else 1


def pytest_collection_modifyitems(items):
    """A test that needs OpenFOAM is a solver test: `pytest -m "not solver"` is the
    fast tier that runs without it (issue 30)."""
    for item in items:
        if SOLVER_FIXTURES & set(getattr(item, "fixturenames", ())) or any(
                m.name == "skipif" and str(m.kwargs.get("reason", "")).startswith("OpenFOAM")
                for m in item.iter_markers()):
            item.add_marker(pytest.mark.solver)


SOLVER_FIXTURES = {"smoke_run"}
"""Fixtures that run the solver: a test that takes one is a solver test."""

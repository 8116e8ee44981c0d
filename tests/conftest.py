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

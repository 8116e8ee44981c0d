# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""The particle-pressure face force against the drop of p_s (hopperfoam.face_force)."""

import numpy as np
import pytest
from conftest import needs_openfoam

from hopperfoam import face_force
from hopperfoam.scene import Scene, SceneError


def _chain(n: int = 6, h: float = 1e-3) -> face_force.FaceGeometry:
    z = (np.arange(n - 1) + 1.0) * h
    centre = np.column_stack([np.full(n - 1, 2e-3), np.zeros(n - 1), z])
    return face_force.FaceGeometry(np.arange(n - 1), np.arange(1, n), centre,
                                   np.full(n - 1, h))


def test_a_force_equal_to_the_drop_has_no_miss():
    g = _chain()
    ps = np.array([50.0, 30.0, 12.0, 3.0, 0.0, 0.0])
    result = face_force.compare(np.diff(ps) / 1e-3, ps, np.linspace(0.6, 0.5, 6), g)
    assert result.rel_sum == pytest.approx(0.0, abs=1e-12)
    assert result.faces == 5


def test_the_worst_face_is_found_with_its_ratio_and_place():
    g = _chain()
    ps = np.array([50.0, 30.0, 12.0, 3.0, 0.0, 0.0])
    force = np.diff(ps) / 1e-3
    force[3] *= 3.5  # the surface face: p_f 3 -> 0 Pa carried as 10.5
    phi = np.array([0.6, 0.59, 0.58, 0.56, 0.5, 0.0])
    result = face_force.compare(force, ps, phi, g)
    assert result.worst_ratio == pytest.approx(3.5)
    assert result.worst_ps_Pa == (0.0, 3.0) and result.worst_phi == (0.5, 0.56)
    assert result.worst_z_m == pytest.approx(4e-3) and result.worst_r_m == pytest.approx(2e-3)
    assert result.rel_sum == pytest.approx(2.5 * 3 / 50)


def test_an_unknown_force_is_refused():
    with pytest.raises(SceneError, match="particle_pressure_force"):
        Scene().with_overrides(numerics={"particle_pressure_force": "exact"})


@needs_openfoam
@pytest.mark.parametrize("force", ["consistent", "linearised"])
def test_solver_force_against_the_drop_of_p_s(tmp_path, smoke_scene, force):
    """The project's build writes the face force it applies: the consistent one is the
    drop of p_s over every internal face's delta; the linearised one is not where
    p_s is curved over a face."""
    from hopperfoam import case, run

    scene = smoke_scene.with_overrides(
        numerics={"particle_pressure_force": force},
        run={"end_time_s": 0.02, "write_interval_s": 0.01, "stop_when_steady": False,
             "write_closures": True})
    path = tmp_path / force
    case.write(scene, path)
    run.run(path)
    times = face_force.written_times(path)
    assert times, "no time holds the face force"
    for t in times:
        result = face_force.case_face_force(path, t)
        assert result.faces > 100
        if force == "consistent":
            assert result.rel_sum < 1e-6, result
        else:
            assert result.rel_sum > 1e-2, result  # 11 % at 0.02 s (smoke flat silo)

# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""Window means over the written intervals: weights and gaps."""

import numpy as np
import pytest

from hopperfoam.sampling import uncovered_s, window_weights


def test_equal_intervals_weigh_equally():
    w = window_weights([0.1, 0.2, 0.3, 0.4], 0.2, 0.4, interval_s=0.1)
    assert np.allclose(w, [0, 0, 0.5, 0.5])


def test_a_missing_time_directory_leaves_a_gap_not_a_double_weight():
    """0.3 deleted: the mean at 0.4 still covers (0.3, 0.4] only."""
    times = [0.1, 0.2, 0.4, 0.5]
    w = window_weights(times, 0.2, 0.5, interval_s=0.1)
    assert np.allclose(w, [0, 0, 0.5, 0.5])
    assert uncovered_s(times, 0.2, 0.5, 0.1) == pytest.approx(0.1)
    assert uncovered_s([0.1, 0.2, 0.3, 0.4, 0.5], 0.2, 0.5, 0.1) == 0.0


def test_a_short_last_interval_keeps_its_own_length():
    """A steady stop (writeNow) at 0.43 writes a mean over (0.4, 0.43]."""
    w = window_weights([0.2, 0.3, 0.4, 0.43], 0.2, 0.43, interval_s=0.1)
    assert np.allclose(w, np.array([0, 0.1, 0.1, 0.03]) / 0.23)


def _poly_mesh(case, points, faces, owner, neighbour):
    poly = case / "constant" / "polyMesh"
    poly.mkdir(parents=True)
    head = "FoamFile\n{\n    version 2.0;\n    format ascii;\n    class x;\n}\n// * //\n"
    (poly / "points").write_text(head + f"{len(points)}\n(\n"
                                 + "".join(f"({x} {y} {z})\n" for x, y, z in points) + ")\n")
    (poly / "faces").write_text(head + f"{len(faces)}\n(\n"
                                + "".join(f"{len(f)}({' '.join(map(str, f))})\n" for f in faces) + ")\n")
    for name, labels in (("owner", owner), ("neighbour", neighbour)):
        (poly / name).write_text(head + f"{len(labels)}\n(\n" + "\n".join(map(str, labels)) + "\n)\n")


def test_cell_outlines_of_a_wedge_are_its_cells_in_the_plane(tmp_path):
    # issue 30: the flow map draws the cells themselves; two wedge cells stacked in z,
    # the lower one on the axis (a prism: 6 points, 4 distinct in (r, z))
    import math

    from hopperfoam import sampling

    c, s = math.cos(math.radians(2.5)), math.sin(math.radians(2.5))
    pts = []
    for z in (0.0, 1.0, 2.0):
        pts += [(0.0, 0.0, z), (c, -s, z), (c, s, z)]  # axis, front, back
    # faces: lower cell 0 (z 0-1), upper cell 1 (z 1-2); internal face first (z = 1)
    faces = [[3, 4, 5], [0, 2, 1], [6, 7, 8], [0, 1, 4, 3], [0, 3, 5, 2], [1, 2, 5, 4],
             [3, 4, 7, 6], [3, 6, 8, 5], [4, 5, 8, 7]]
    owner = [0, 0, 1, 0, 0, 0, 1, 1, 1]
    _poly_mesh(tmp_path, pts, faces, owner, [1])
    outlines = sampling.cell_outlines_rz(tmp_path)
    assert len(outlines) == 2
    for o, (z0, z1) in zip(outlines, ((0, 1), (1, 2))):
        assert sorted(map(tuple, np.round(o, 9))) == [(0, z0), (0, z1), (1, z0), (1, z1)]
        # ordered round the cell: consecutive corners differ in one coordinate only
        assert all(np.sum(np.abs(o[i] - o[i - 1]) > 1e-9) == 1 for i in range(4))


def test_a_3d_mesh_has_no_plane_outlines(tmp_path):
    from hopperfoam import sampling

    pts = [(1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (-1.0, 0.0, 0.0), (0.0, 0.0, 1.0)]
    _poly_mesh(tmp_path, pts, [[0, 1, 2], [0, 1, 3], [1, 2, 3], [0, 2, 3]], [0, 0, 0, 0], [])
    assert sampling.cell_outlines_rz(tmp_path) is None
    assert sampling.cell_outlines_rz(tmp_path / "nothing") is None

# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
import numpy as np
import pytest

from hopperfoam.cap import cap_stats


def test_cap_stats_counts_bed_cells_at_the_cap_and_their_speed():
    nut = np.array([1.0, 1.0, 0.2, 0.999999, 5.0])
    phi = np.array([0.6, 0.6, 0.6, 0.6, 0.01])    # the last cell is not bed
    U = np.array([[0, 0, -0.004], [0, 0, -0.006], [0, 0, -0.5], [0, 0.003, -0.004],
                  [0, 0, -9.0]])
    s = cap_stats(nut, phi, U, max_nut_m2_s=1.0)
    assert s["bed_cells"] == 4
    assert s["capped_fraction"] == pytest.approx(0.75)
    assert s["capped_speed_median_m_s"] == pytest.approx(0.005)
    assert s["free_speed_median_m_s"] == pytest.approx(0.5)


def test_cap_stats_without_capped_cells():
    s = cap_stats(np.array([0.1]), np.array([0.6]), np.array([[0, 0, -1.0]]), 1.0)
    assert s["capped_fraction"] == 0 and np.isnan(s["capped_speed_median_m_s"])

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

# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""The reference measurements: one module holds them, every other reads them there."""

import re
from pathlib import Path

from hopperfoam import reference

ROOT = Path(__file__).resolve().parents[1]


def test_the_measured_flat_silo_rate_belongs_to_the_flat_silo_only():
    assert reference.measured_W_g_s(90.0, 0.010) == reference.W90_G_S == 142.33
    assert reference.measured_W_g_s(60.0, 0.010) is None
    assert reference.measured_W_g_s(90.0, 0.012) is None


def test_no_other_module_writes_the_reference_values():
    pattern = re.compile(r"142\.33|\b0\.47\b")
    offenders = [str(p.relative_to(ROOT)) for p in [*ROOT.glob("tools/hopperfoam/*.py"),
                                                     *ROOT.glob("validation/*.py")]
                 if p.name != "reference.py" and pattern.search(p.read_text())]
    assert not offenders, offenders


def test_only_the_measured_silos_shape_has_the_measurement():
    from hopperfoam.reference import W90_G_S, measured_W_g_s

    assert measured_W_g_s(90.0, 0.010) == W90_G_S
    assert measured_W_g_s(90.0, 0.010, "conical") == W90_G_S
    assert measured_W_g_s(90.0, 0.010, "plane_wedge") is None
    assert measured_W_g_s(90.0, 0.010, "pyramidal") is None

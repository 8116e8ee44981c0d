# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""validation/air.py: the air's force fraction, the owner list it reads patch
cells from, and Wen-Yu's minimum fluidisation velocity."""

import importlib.util

import numpy as np
import pytest

from hopperfoam.layout import REPO
from hopperfoam.scene import Material

spec = importlib.util.spec_from_file_location("air", REPO / "validation" / "air.py")
air = importlib.util.module_from_spec(spec)
spec.loader.exec_module(air)


def test_a_pressure_rising_downwards_brakes_the_grains():
    # p' falls by 1 Pa per mm upwards through grains at phi 0.5: force 1000 N/m3 up
    f = air.force_fraction(np.array([-1000.0]), np.array([0.5]), 2500.0)
    assert f[0] == pytest.approx(1000.0 / (0.5 * 2500.0 * 9.81))
    assert air.force_fraction(np.array([1000.0]), np.array([0.5]), 2500.0)[0] < 0


def test_the_zone_fraction_is_the_ratio_of_the_integrals():
    dpdz = np.array([-2000.0, 0.0])
    phi = np.array([0.6, 0.3])
    V = np.array([1.0, 3.0])
    expected = 2000.0 / (2500.0 * 9.81 * (0.6 * 1.0 + 0.3 * 3.0))
    assert air.force_fraction(dpdz, phi, 2500.0, V) == pytest.approx(expected)


def test_owner_list_of_a_polymesh(tmp_path):
    (tmp_path / "owner").write_text(
        'FoamFile\n{\n    version 2.0;\n    format ascii;\n    class labelList;\n'
        '    note "nCells:3 nFaces:5";\n    object owner;\n}\n'
        '// * * * //\n\n5\n(\n0\n0\n1\n2\n2\n)\n\n// end\n')
    assert air.read_label_list(tmp_path / "owner").tolist() == [0, 0, 1, 2, 2]
    (tmp_path / "bad").write_text("4\n(\n0\n1\n)\n")
    with pytest.raises(ValueError, match="2 labels where the list says 4"):
        air.read_label_list(tmp_path / "bad")


def test_minimum_fluidisation_of_1mm_glass_in_air():
    # by hand: Ar = 8.40e4 for 1 mm glass (2500 kg/m3) in air at 300 K and 1 bar,
    # Re_mf = sqrt(33.7^2 + 0.0408 Ar) - 33.7 = 33.86, u_mf = Re mu/(rho d) = 0.537 m/s
    assert air.u_mf_m_s(Material()) == pytest.approx(0.537, abs=0.002)

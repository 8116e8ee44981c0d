# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
import numpy as np
import pytest

from hopperfoam.laws import beverloo_kg_s, brown_richards_ratio


def test_brown_richards_table_of_the_reference():
    # shared/reference/README.md
    table = {10: 1.807, 20: 1.302, 30: 1.098, 40: 0.995, 50: 0.944, 60: 0.926,
             70: 0.935, 80: 0.964, 90: 1.0}
    got = brown_richards_ratio(list(table))
    assert np.allclose(got, list(table.values()), atol=6e-4)


def test_brown_richards_minimum_near_61_deg():
    a = np.linspace(40, 89, 4901)
    r = brown_richards_ratio(a)
    assert a[np.argmin(r)] == pytest.approx(61.4, abs=0.1)
    assert r.min() == pytest.approx(0.926, abs=1e-3)


def test_beverloo_order_of_magnitude_for_the_reference_silo():
    # D = 20 mm, d = 1 mm, rho_B = 0.62 * 2500: about 0.16 kg/s
    W = beverloo_kg_s(0.020, 0.001, 0.62 * 2500)
    assert 0.12 < W < 0.20
    assert beverloo_kg_s(0.001, 0.001, 1500) == 0.0


def test_jenike_conical_boundary():
    from hopperfoam.laws import jenike_conical_mass_flow_limit_deg as lim
    # d_e = 30 deg: arccos(0.5)/2 = 30 deg, so theta_c = 60 - delta_w
    assert lim(15.3, 30.0) == pytest.approx(44.7)
    # a rougher wall or a less frictional material narrows the mass-flow range
    assert lim(17.7, 30.0) < lim(15.3, 30.0)
    assert lim(15.3, 25.0) > lim(15.3, 30.0)
    with pytest.raises(ValueError, match="internal_friction"):
        lim(15.3, 10.0)


def test_carleton_air_effect_limits_and_the_1_mm_beads():
    from hopperfoam.laws import carleton_air_ratio
    args = (0.02, 1e-3, 2500.0)
    assert carleton_air_ratio(*args, 0.0, 1.8e-5) == pytest.approx(1.0)  # no air
    r = [carleton_air_ratio(0.02, d, 2500.0, 1.19, 1.8e-5) for d in (0.2e-3, 0.5e-3, 1e-3, 4e-3)]
    assert r == sorted(r) and r[-1] > 0.98  # coarse grains: no air effect
    # 1 mm glass through the reference orifice (D = 20 mm): about -11 %
    assert carleton_air_ratio(*args, 1.19, 1.8e-5) == pytest.approx(0.891, abs=0.002)
    with pytest.raises(ValueError, match="half-angle"):
        carleton_air_ratio(*args, 1.19, 1.8e-5, half_angle_deg=0.0)

# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
import math

import numpy as np
import pytest

from hopperfoam import laws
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


# ---------------------------------------------------------------- plane hoppers (issue 31)

def test_brown_plane_ratio_is_one_flat_and_its_small_angle_limit():
    assert laws.brown_plane_ratio(90.0) == pytest.approx(1.0)
    # alpha -> 0: int_0^a sqrt(cos) ~ a, sin^1.5 a ~ a^1.5: the ratio ~ a^-0.5 / I(pi/2)
    a = math.radians(2.0)
    I90 = float(laws._sqrt_cos_integral(math.pi / 2))
    assert I90 == pytest.approx(1.19814023, rel=1e-7)  # sqrt(2 pi) Gamma(3/4) / Gamma(1/4)
    assert laws.brown_plane_ratio(2.0) == pytest.approx(a**-0.5 / I90, rel=1e-3)
    # a minimum below 1 between 60 and 80 deg, as the cone's near 61 deg
    r = laws.brown_plane_ratio(np.arange(50, 91, 1.0))
    assert 60 <= 50 + int(np.argmin(r)) <= 80 and r.min() < 1.0


def test_radial_flow_meets_its_boundary_conditions_and_its_equation():
    rf = laws.RadialFlow(r1_m=0.0193, r2_m=0.12, k=2.1, rho_kg_m3=1500.0)
    assert float(rf.sigma_rr_Pa(rf.r1_m)) == pytest.approx(0.0, abs=1e-9)
    assert float(rf.sigma_rr_Pa(rf.r2_m)) == pytest.approx(0.0, abs=1e-9)
    r = np.linspace(0.025, 0.11, 50)
    h = 1e-6
    ds = (rf.sigma_rr_Pa(r + h) - rf.sigma_rr_Pa(r - h)) / (2 * h)
    lhs = ds - (rf.k - 1) * rf.sigma_rr_Pa(r) / r
    rhs = -1500.0 * 9.81 + 1500.0 * rf.A_m2_s**2 / r**3
    assert np.allclose(lhs, rhs, rtol=1e-5, atol=1e-3)
    # through k = 2 (x ln x) continuously, and the peak of seed 001's wedge ~ 500 Pa
    near = laws.RadialFlow(0.0193, 0.12, 2.0 + 1e-9, 1500.0)
    at = laws.RadialFlow(0.0193, 0.12, 2.0, 1500.0)
    assert near.A_m2_s == pytest.approx(at.A_m2_s, rel=1e-6)
    assert 400 < float(np.max(rf.sigma_rr_Pa(np.linspace(0.0193, 0.12, 400)))) < 700
    assert rf.W_kg_s(15.0, 0.01) == pytest.approx(1500 * rf.A_m2_s * 2 * math.radians(15) * 0.01)
    with pytest.raises(ValueError):
        laws.RadialFlow(0.1, 0.05, 2.1, 1500.0)


def test_slot_beverloo_stress_ratio_and_jenike_plane():
    assert laws.beverloo_slot_kg_s(0.02, 0.1, 1e-3, 1500.0, C=1.0, k=1.5) == pytest.approx(
        1500 * math.sqrt(9.81) * 0.1 * 0.0185**1.5)
    assert laws.beverloo_slot_kg_s(0.001, 0.1, 1e-3, 1500.0) == 0.0
    assert laws.stress_ratio(30.0) == pytest.approx(3.0)
    assert laws.jenike_plane_mass_flow_limit_deg(15.3) == 60.0
    assert laws.jenike_plane_mass_flow_limit_deg(35.0) == 55.0

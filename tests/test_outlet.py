# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""The outlet / centreline / bed analysis on synthetic fields with known answers."""

import math

import numpy as np
import pytest

from hopperfoam.outlet import analyze_fields
from hopperfoam.profiles import G
from hopperfoam.scene import Scene
from hopperfoam.shape import ConicalHopper, shape_of

A, B_EXP, GAMMA, PHI_C, S_R = 0.35, 0.10, 1.2, 0.56, -3.0


def graded(a, b, h, fine_until, growth=1.12):
    """Edges from a to b: spacing h up to fine_until, then growing."""
    edges = list(np.arange(a, fine_until, h))
    x, dx = edges[-1], h
    while x < b:
        x = min(x + dx, b)
        edges.append(x)
        dx *= growth
    return np.unique(np.asarray(edges))


def flat_silo_centres(scene, h_over_R=1 / 16):
    """Cell centres of a tensor grid filling the flat silo's (r, z) profile."""
    g = scene.geometry
    R = g.R_m
    h = h_over_R * R
    re = graded(0.0, g.Rs_m, h, 2 * R)
    ze = np.unique(np.r_[np.arange(-g.tube_length_m, 0.0, h), graded(0.0, g.top_height_m, h, 3 * R)])
    rc, zc = 0.5 * (re[1:] + re[:-1]), 0.5 * (ze[1:] + ze[:-1])
    rr, zz = np.meshgrid(rc, zc)
    rr, zz = rr.ravel(), zz.ravel()
    keep = shape_of(g).inside(rr, zz)
    return rr[keep], zz[keep]


def self_similar_fields(scene, r, z):
    """phi, v_z, v_r with exactly self-similar outlet profiles, a centreline
    v_z^2 = 2 g R gamma exp(-z / 2R), a flowing core of width R + z^2/R, and a
    stagnant bed beside it."""
    g = scene.geometry
    R = g.R_m
    width = R + np.clip(z, 0.0, None) ** 2 / R  # smooth through the orifice plane
    u = np.clip(1.0 - (r / width) ** 2, 0.0, None)
    v_axis = -math.sqrt(2 * G * R * GAMMA) * np.exp(-z / (4 * R))
    v_z = v_axis * u**A
    bed = PHI_C * u**B_EXP + (0.6 - PHI_C) * (1 - np.exp(-np.clip(z, 0, None) / R))
    phi = np.where(z < g.fill_m, bed, 0.0)
    phi = np.where(r < width, phi, np.where(z < g.fill_m, 0.6, 0.0))
    v_r = S_R * r * np.exp(-(z / R) ** 2) * (r < width)
    return phi, v_z, v_r


def exact_W(scene):
    R, rho = scene.geometry.R_m, scene.material.rho_p_kg_m3
    v_c = math.sqrt(2 * G * R * GAMMA)
    return math.pi * R**2 * rho * PHI_C * v_c / (1 + A + B_EXP)


@pytest.fixture(scope="module")
def flat():
    return Scene()


def wedge_case(scene, noise=0.0, seed=0):
    r, z = flat_silo_centres(scene)
    phi, v_z, v_r = self_similar_fields(scene, r, z)
    if noise:
        rng = np.random.default_rng(seed)
        phi = phi * (1 + noise * rng.standard_normal(phi.size))
        v_z = v_z * (1 + noise * rng.standard_normal(v_z.size))
    centres = np.column_stack([r, np.zeros_like(r), z])
    U = np.column_stack([v_r, np.zeros_like(r), v_z])
    return centres, phi, U


def test_exact_self_similar_fields_are_recovered_on_a_wedge(flat):
    centres, phi, U = wedge_case(flat)
    W = exact_W(flat)
    k = analyze_fields(flat, centres, phi, U, W).keys
    assert k["a"] == pytest.approx(A, rel=0.03)
    assert k["b"] == pytest.approx(B_EXP, abs=0.01)
    assert k["phi_c"] == pytest.approx(PHI_C, rel=0.01)
    assert k["v_c_m_s"] == pytest.approx(math.sqrt(2 * G * flat.geometry.R_m * GAMMA), rel=0.01)
    assert k["v_r_slope_1_s"] == pytest.approx(S_R, rel=0.02)
    assert k["gamma_integral"] == pytest.approx(GAMMA, rel=0.03)
    assert k["gamma_vc"] == pytest.approx(GAMMA, rel=0.02)
    # Eq. 7 closes on exact profiles: a mismatch would be a sampling/fitting error
    assert k["W_eq7_vc_over_measured"] == pytest.approx(1.0, abs=0.02)
    assert k["W_eq7_over_measured"] == pytest.approx(1.0, abs=0.03)
    assert k["W_sampled_over_measured"] == pytest.approx(1.0, abs=0.02)
    # the bed beside the core does not move: a flat silo in funnel flow
    assert k["flow_regime"] == "funnel flow"
    assert k["stagnant_z_range_m"][0] < 0.02


def test_a_3d_case_gives_the_wedge_answers(flat):
    centres, phi, U = wedge_case(flat)
    wedge = analyze_fields(flat, centres, phi, U, exact_W(flat)).keys
    r, z = centres[:, 0], centres[:, 2]
    theta = np.linspace(0, 2 * np.pi, 12, endpoint=False)
    c3, p3, u3 = [], [], []
    for t in theta:  # twelve azimuthal copies, as a revolved mesh has
        c3.append(np.column_stack([r * np.cos(t), r * np.sin(t), z]))
        u3.append(np.column_stack([U[:, 0] * np.cos(t), U[:, 0] * np.sin(t), U[:, 2]]))
        p3.append(phi)
    full = analyze_fields(flat, np.vstack(c3), np.concatenate(p3), np.vstack(u3), exact_W(flat)).keys
    for key in ("a", "b", "phi_c", "v_c_m_s", "gamma_integral", "gamma_vc", "v_r_slope_1_s",
                "W_eq7_over_measured"):
        # equal up to the triangulation: a tensor grid has four co-circular points per
        # cell, whose Delaunay diagonal flips with round-off
        assert full[key] == pytest.approx(wedge[key], rel=2e-3), key


def test_noise_moves_the_fits_within_their_errors(flat):
    centres, phi, U = wedge_case(flat, noise=0.03, seed=4)
    k = analyze_fields(flat, centres, phi, U, exact_W(flat)).keys
    assert abs(k["a"] - A) < max(3 * k["a_err"], 0.05)
    assert abs(k["phi_c"] - PHI_C) < max(3 * k["phi_c_err"], 0.02)
    assert k["a_err"] > 0 and k["phi_c_err"] > 0
    assert k["W_eq7_vc_over_measured"] == pytest.approx(1.0, abs=0.05)


def test_nedderman_tuzun_width_of_a_gaussian_bed_flow(flat):
    r, z = flat_silo_centres(flat)
    B, z0, Q = 2.5e-3, 0.01, 5e-5  # m, virtual origin below the orifice, m3/s
    zs = np.clip(z, 0, None) + z0
    v_z = -Q / (4 * np.pi * B * zs) * np.exp(-r**2 / (4 * B * zs))
    phi = np.where(z < flat.geometry.fill_m, 0.58, 0.0)
    centres = np.column_stack([r, np.zeros_like(r), z])
    U = np.column_stack([np.zeros_like(r), np.zeros_like(r), v_z])
    k = analyze_fields(flat, centres, phi, U, 0.15).keys
    R = flat.geometry.R_m
    assert k["nt_z_over_R"] == [2.0, 3.0, 5.0, 10.0]
    for zr, B_fit in zip(k["nt_z_over_R"], k["nt_B_m"]):
        # v = v0 exp(-r^2 / (4 B (z + z0))) read as exp(-r^2 / (4 B' z))
        assert B_fit == pytest.approx(B * (zr * R + z0) / (zr * R), rel=0.02)


def test_everything_moving_is_mass_flow(flat):
    r, z = flat_silo_centres(flat)
    phi = np.where(z < flat.geometry.fill_m, 0.58, 0.0)
    v_z = -0.5 * (1 + 0.2 * (r < flat.geometry.R_m)) * np.ones_like(r)
    centres = np.column_stack([r, np.zeros_like(r), z])
    U = np.column_stack([np.zeros_like(r), np.zeros_like(r), v_z])
    k = analyze_fields(flat, centres, phi, U, 0.15).keys
    assert k["flow_regime"] == "mass flow"
    assert all(math.isnan(v) for v in k["stagnant_z_range_m"])


def test_bulk_solid_fraction_is_the_volume_mean_over_the_cylinder():
    """phi rising linearly with r: the axisymmetric volume mean weighs r, so it is
    phi(0) + (2/3) (phi(Rs) - phi(0)), not the plain mean of the samples."""
    from hopperfoam import outlet, sampling

    scene = Scene().with_overrides(geometry={"alpha_deg": 60.0})
    g = scene.geometry
    shape = shape_of(g)
    r, z = flat_silo_centres(Scene())  # any dense cloud of points covering the silo
    keep = shape.inside(r, z)
    r, z = r[keep], z[keep]
    phi = 0.55 + 0.1 * r / g.Rs_m  # (the fill's top edge is the caller's surface_m)
    plane = sampling.PlaneField(r, z, {"phi": phi}, inside=shape.inside)
    got = outlet.bulk_solid_fraction(plane, shape, g.fill_m)
    assert got == pytest.approx(0.55 + 0.1 * 2 / 3, abs=2e-3)
    assert math.isnan(outlet.bulk_solid_fraction(plane, shape, g.hopper_height_m + 0.03))


class PlaneStandIn(ConicalHopper):
    """A stand-in plane-wedge (slot) hopper of depth L with the cone's outline, for
    what the outlet analysis asks: cells in the x-z plane, r = |x|, the volume
    weight 1 and the orifice integrals over the slot's width (x < 0 mirrored)."""

    depth_m = 0.05
    name = "plane stand-in"

    def to_plane(self, centres_m, U_m_s):
        return np.abs(centres_m[:, 0]), centres_m[:, 2], np.sign(centres_m[:, 0]) * U_m_s[:, 0]

    def volume_weight(self, r_m):
        return np.ones_like(r_m)

    def orifice_flux_kg_s(self, r_m, v_z_m_s, phi, rho_kg_m3):
        order = np.argsort(r_m)
        f = (rho_kg_m3 * np.asarray(phi) * np.abs(v_z_m_s) * 2.0 * self.depth_m)[order]
        return float(np.sum(0.5 * (f[1:] + f[:-1]) * np.diff(np.asarray(r_m)[order])))

    def self_similar_flux_kg_s(self, rho_kg_m3, phi_c, v_c_m_s, a, b):
        # 2 L R rho phi_c v_c int_0^1 (1 - u^2)^(a + b) du
        n = a + b
        beta = math.gamma(0.5) * math.gamma(n + 1) / (2 * math.gamma(n + 1.5))
        return 2 * self.depth_m * self.geometry.R_m * rho_kg_m3 * phi_c * v_c_m_s * beta

    def eq7_W_kg_s(self, rho_kg_m3, gamma, phi_c, a, b):
        v_c = math.sqrt(2 * G * gamma * self.geometry.R_m)
        return self.self_similar_flux_kg_s(rho_kg_m3, phi_c, v_c, a, b)


def test_another_shape_flows_through_the_outlet_analysis(flat):
    """The analysis asks its shape: a slot hopper's stand-in (the same profile, cells
    on both sides of the mid-plane) gets its own flux integrals and volume mean
    without a line of outlet.py changing."""
    centres, phi, U = wedge_case(flat)
    shape = PlaneStandIn(flat.geometry)
    mirrored = np.vstack([centres, centres * [-1, 1, 1]])
    U2 = np.vstack([U, U * [-1, 1, 1]])
    phi2 = np.concatenate([phi, phi])
    W_slot = shape.self_similar_flux_kg_s(flat.material.rho_p_kg_m3, PHI_C,
                                          math.sqrt(2 * G * flat.geometry.R_m * GAMMA), A, B_EXP)
    k = analyze_fields(flat, mirrored, phi2, U2, W_slot, shape=shape).keys
    cone = analyze_fields(flat, centres, phi, U, exact_W(flat)).keys
    for key in ("a", "b", "phi_c", "v_c_m_s", "v_r_slope_1_s"):  # the same profiles ...
        assert k[key] == pytest.approx(cone[key], rel=1e-6), key
    # ... integrated over the slot: the sampled and Eq. 7 fluxes close on the slot's W
    assert k["W_sampled_over_measured"] == pytest.approx(1.0, abs=0.02)
    assert k["W_eq7_vc_over_measured"] == pytest.approx(1.0, abs=0.02)
    assert k["W_eq7_over_measured"] == pytest.approx(1.0, abs=0.03)
    assert k["W_sampled_kg_s"] != pytest.approx(cone["W_sampled_kg_s"], rel=0.1)
    # a plane hopper's volume mean weighs every r alike (the cone's weighs r)
    assert k["phi_bulk"] != cone["phi_bulk"]

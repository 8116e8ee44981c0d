# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""The hopper's shape, one concept (issue 19).

Whatever depends on the form of the hopper asks its :class:`HopperShape`:

- the profile: the wall's distance r(z) from the axis (the mid-plane, for a
  plane hopper), what lies inside, and the (r, z) outline the mesher meshes;
- the volumes of the whole domain and of the initial fill;
- how the mesh is made from the profile (:class:`MeshRecipe`; the gmsh code of
  each kind is in :mod:`hopperfoam.mesh`) and the share of the whole hopper the
  mesh holds, which scales a patch flux or volume integral of the mesh to the
  whole hopper (``to_full``);
- how the cells of the mesh reduce to the profile plane, and how the outlet flux
  and a volume mean integrate over it (2 pi r dr for an axisymmetric hopper);
- the classical laws that hold for it (W(alpha)/W(90), Beverloo's orifice,
  the mass-flow limit).

:class:`ConicalHopper` is the first implementation: axisymmetric, a cone of
half-angle alpha on a cylinder, flat-bottomed at 90 deg.  Another shape (the
plane-wedge, quasi-2D hopper of seed 001; a pyramid) implements the same
protocol and :func:`shape_of` returns it; the analysis modules only talk to the
protocol.  A results record names its shape (``hopper_shape``), so tables made
from records find the laws again (:func:`shape_class`).
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass
from typing import ClassVar, Protocol

import numpy as np

from . import laws, profiles
from .geometry import Profile, profile
from .scene import Geometry


@dataclass(frozen=True)
class MeshRecipe:
    """How the mesh is made from the profile.

    kind "wedge": the profile revolved by ``angle_deg`` about z in one cell
    layer (OpenFOAM wedge patches front and back); "revolution": revolved
    through the full circle (``angle_deg`` = 360).
    """

    kind: str
    angle_deg: float


class HopperShape(Protocol):
    """What the pipeline asks of a hopper's shape (one line each below)."""

    name: ClassVar[str]
    """Short name, recorded in results.json as ``hopper_shape``."""
    discharge_law: ClassVar[str]
    """Name of the classical W(alpha)/W(90) law of this shape (figure labels)."""

    @property
    def geometry(self) -> Geometry:
        """The scene's geometry."""

    @property
    def full_3d(self) -> bool:
        """The mesh holds the whole hopper (else the thin slice of :attr:`mesh_recipe`)."""

    def wall_radius_m(self, z_m) -> np.ndarray:
        """Distance of the wall from the axis at height z (arrays welcome)."""

    def inside(self, r_m, z_m) -> np.ndarray:
        """True where (r, z) lies in the fluid region of the profile (boundary included)."""

    def profile(self, h0_m: float, growth: float, h_max_m: float) -> Profile:
        """The (r, z) outline the mesher meshes: corner points and edge gradings."""

    def full_volume_m3(self) -> float:
        """Volume of the whole domain (tube, hopper, bin)."""

    def fill_volume_m3(self) -> float:
        """Volume of the initial fill (orifice plane to the fill height), whole hopper."""

    @property
    def mesh_recipe(self) -> MeshRecipe:
        """How the mesh is made from the profile."""

    @property
    def mesh_fraction(self) -> float:
        """Share of the whole hopper the mesh holds."""

    @property
    def to_full(self) -> float:
        """Factor from a patch flux or volume integral of the mesh to the whole hopper."""

    @property
    def mesh_volume_m3(self) -> float:
        """The volume the mesh should have (checkMesh's total against it)."""

    def to_plane(self, centres_m: np.ndarray, U_m_s: np.ndarray
                 ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Cells (n, 3) and velocities (n, 3) of the mesh -> r, z and the velocity along r."""

    def volume_weight(self, r_m: np.ndarray) -> np.ndarray:
        """Weight of a profile-plane point in a volume mean (up to a constant)."""

    def orifice_flux_kg_s(self, r_m, v_z_m_s, phi, rho_kg_m3: float) -> float:
        """Mass flux through the orifice plane of sampled profiles phi(r), v_z(r)."""

    def self_similar_flux_kg_s(self, rho_kg_m3: float, phi_c: float, v_c_m_s: float,
                               a: float, b: float) -> float:
        """The same of the self-similar profiles phi_c u^b, v_c u^a, u = 1 - (r/R)^2."""

    def eq7_W_kg_s(self, rho_kg_m3: float, gamma: float, phi_c: float, a: float,
                   b: float) -> float:
        """Seed 002's Eq. 7: the self-similar flux with v_c = sqrt(2 g gamma R)."""

    @staticmethod
    def discharge_ratio(alpha_deg):
        """The classical W(alpha) / W(90) (arrays welcome)."""

    def beverloo_kg_s(self, d_p_m: float, rho_bulk_kg_m3: float, C: float = 0.58,
                      k: float = 1.5) -> float:
        """Beverloo's discharge rate of this orifice."""

    @staticmethod
    def mass_flow_limit_deg(wall_friction_angle_deg: float,
                            internal_friction_angle_deg: float) -> float:
        """Jenike's largest half-angle that still gives mass flow."""


def axisymmetric_plane(centres_m: np.ndarray, U_m_s: np.ndarray
                       ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """r = sqrt(x^2 + y^2), z, and the radial velocity (0 on the axis): a wedge
    already lies in the plane, the azimuthal copies of a 3D mesh fall onto it."""
    x, y, z = centres_m[:, 0], centres_m[:, 1], centres_m[:, 2]
    r = np.hypot(x, y)
    with np.errstate(invalid="ignore", divide="ignore"):
        v_r = np.where(r > 0, (x * U_m_s[:, 0] + y * U_m_s[:, 1]) / r, 0.0)
    return r, z, v_r


@dataclass(frozen=True)
class ConicalHopper:
    """Axisymmetric: a cone of half-angle alpha from the orifice radius R to the
    cylinder radius Rs (flat bottom at 90 deg), a free-fall tube of radius R below.
    Meshed as a one-cell wedge of geometry.wedge_angle_deg, or in full 3D."""

    geometry: Geometry
    full_3d: bool = False
    name: ClassVar[str] = "conical"
    discharge_law: ClassVar[str] = "Brown-Richards"

    # -- profile
    def wall_radius_m(self, z_m) -> np.ndarray:
        """R in the free-fall tube (z < 0), the cone R + z tan(alpha) in the hopper,
        Rs in the cylinder."""
        geo = self.geometry
        z = np.asarray(z_m, float)
        if geo.alpha_deg >= 90.0:
            above = np.full_like(z, geo.Rs_m)
        else:
            above = np.minimum(geo.R_m + np.maximum(z, 0.0) * math.tan(math.radians(geo.alpha_deg)),
                               geo.Rs_m)
        return np.where(z < 0.0, geo.R_m, above)

    def inside(self, r_m, z_m) -> np.ndarray:
        r, z = np.asarray(r_m, float), np.asarray(z_m, float)
        eps = 1e-9
        in_z = (z >= -self.geometry.tube_length_m - eps) & (z <= self.geometry.top_height_m + eps)
        return in_z & (np.abs(r) <= self.wall_radius_m(z) + eps)

    def profile(self, h0_m: float, growth: float, h_max_m: float) -> Profile:
        return profile(self.geometry, h0_m, growth, h_max_m)

    # -- volumes
    def full_volume_m3(self) -> float:
        """Tube + hopper frustum + cylinder, the full 360 deg."""
        geo = self.geometry
        R, Rs, Hc = geo.R_m, geo.Rs_m, geo.hopper_height_m
        tube = math.pi * R**2 * geo.tube_length_m
        frustum = math.pi * Hc * (R**2 + R * Rs + Rs**2) / 3.0
        cylinder = math.pi * Rs**2 * geo.cylinder_height_m
        return tube + frustum + cylinder

    def fill_volume_m3(self) -> float:
        geo = self.geometry
        R, Rs, Hc, zf = geo.R_m, geo.Rs_m, geo.hopper_height_m, geo.fill_m
        frustum = math.pi * Hc * (R**2 + R * Rs + Rs**2) / 3.0
        return frustum + math.pi * Rs**2 * (zf - Hc)

    # -- the mesh
    @property
    def mesh_recipe(self) -> MeshRecipe:
        if self.full_3d:
            return MeshRecipe("revolution", 360.0)
        return MeshRecipe("wedge", self.geometry.wedge_angle_deg)

    @property
    def mesh_fraction(self) -> float:
        """1 in 3D.  The revolved one-cell wedge has flat faces: its cross-section
        at any height is a triangle of area r^2 sin(theta)/2, against pi r^2 for
        the circle, so sin(theta) / (2 pi)."""
        if self.full_3d:
            return 1.0
        return math.sin(math.radians(self.geometry.wedge_angle_deg)) / (2.0 * math.pi)

    @property
    def to_full(self) -> float:
        return 1.0 / self.mesh_fraction

    @property
    def mesh_volume_m3(self) -> float:
        return self.full_volume_m3() * self.mesh_fraction

    # -- the profile plane and the orifice
    def to_plane(self, centres_m: np.ndarray, U_m_s: np.ndarray
                 ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        return axisymmetric_plane(centres_m, U_m_s)

    def volume_weight(self, r_m: np.ndarray) -> np.ndarray:
        """r (the volume element 2 pi r dr dz)."""
        return r_m

    def orifice_flux_kg_s(self, r_m, v_z_m_s, phi, rho_kg_m3: float) -> float:
        """The integral of rho phi |v_z| 2 pi r dr over the disc."""
        return profiles.W_from_profiles_kg_s(r_m, v_z_m_s, phi, rho_kg_m3)

    def self_similar_flux_kg_s(self, rho_kg_m3: float, phi_c: float, v_c_m_s: float,
                               a: float, b: float) -> float:
        """pi R^2 rho phi_c v_c / (1 + a + b)."""
        R = self.geometry.R_m
        return math.pi * R**2 * rho_kg_m3 * phi_c * v_c_m_s / (1.0 + a + b)

    def eq7_W_kg_s(self, rho_kg_m3: float, gamma: float, phi_c: float, a: float,
                   b: float) -> float:
        """pi rho sqrt(2 g gamma) phi_c R^2.5 / (1 + a + b) (ValueError for gamma < 0)."""
        return profiles.eq7_W_kg_s(rho_kg_m3, gamma, phi_c, a, b, self.geometry.R_m)

    # -- classical laws
    @staticmethod
    def discharge_ratio(alpha_deg):
        """Brown-Richards for a conical hopper: (1 - cos^1.5 alpha) / sin^2.5 alpha."""
        return laws.brown_richards_ratio(alpha_deg)

    def beverloo_kg_s(self, d_p_m: float, rho_bulk_kg_m3: float, C: float = 0.58,
                      k: float = 1.5) -> float:
        """The circular orifice: C rho_B sqrt(g) (D - k d)^2.5 with D = 2 R."""
        return laws.beverloo_kg_s(2.0 * self.geometry.R_m, d_p_m, rho_bulk_kg_m3, C, k)

    @staticmethod
    def mass_flow_limit_deg(wall_friction_angle_deg: float,
                            internal_friction_angle_deg: float) -> float:
        """Jenike's conical boundary (Arnold & McLean's closed form)."""
        return laws.jenike_conical_mass_flow_limit_deg(wall_friction_angle_deg,
                                                       internal_friction_angle_deg)


SHAPES: dict[str, type[HopperShape]] = {ConicalHopper.name: ConicalHopper}
"""Every shape by its name."""


def shape_of(geo: Geometry, full_3d: bool = False) -> HopperShape:
    """The shape of a scene's hopper, meshed in 3D or as the shape's thin slice
    (pass ``scene.numerics.mesh_3d``).  Today's Geometry describes a cone on a
    cylinder: always the ConicalHopper."""
    return ConicalHopper(geo, full_3d)


def shape_class(records: Iterable[dict]) -> type[HopperShape]:
    """The shape class named by the first record (results.json or a sweep row) that
    names one (``hopper_shape``); the cone for records made before issue 19.  Its
    static laws (discharge_ratio, discharge_law) serve tables of finished cases."""
    for r in records:
        name = r.get("hopper_shape") if r else None
        if name:
            if name not in SHAPES:
                raise ValueError(f"hopper_shape {name!r}: unknown (known: {', '.join(SHAPES)})")
            return SHAPES[name]
    return ConicalHopper

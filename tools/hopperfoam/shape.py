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

:class:`ConicalHopper` (axisymmetric, a cone of half-angle alpha on a
cylinder, flat-bottomed at 90 deg), :class:`PlaneWedgeHopper` (a plane wedge with
a slot orifice, infinitely deep or between front and back walls; seeds 000, 001)
and :class:`PyramidalHopper` (a space-wedged hopper to a rectangular orifice, a 3D
quarter; seed 003) implement the protocol; :func:`shape_of` returns the scene's
(``geometry.shape``) and the analysis modules only talk to the protocol.  The
three share the profile of :class:`_SlopedProfile`: the cone's radius, the
wedge's and the pyramid's half-width in x.  A results record names its shape
(``hopper_shape``), so tables made from records find the laws again
(:func:`shape_class`).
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
    scene_shape: ClassVar[str]
    """Its name in the scene (geometry.shape, the CLI's --shape)."""
    discharge_law: ClassVar[str]
    """Name of the classical W(alpha)/W(90) law of this shape (figure labels)."""

    @property
    def geometry(self) -> Geometry:
        """The scene's geometry."""

    @property
    def full_3d(self) -> bool:
        """The mesh holds the whole hopper (else the thin slice of :attr:`mesh_recipe`)."""

    @property
    def plane_depth_m(self) -> float | None:
        """A plane hopper's depth b, whose W per unit depth is W / b (None: not plane)."""

    def wall_radius_m(self, z_m) -> np.ndarray:
        """Distance of the wall from the axis at height z (arrays welcome)."""

    def inside(self, r_m, z_m) -> np.ndarray:
        """True where (r, z) lies in the fluid region of the profile (boundary included)."""

    def profile(self, h0_m: float, growth: float, h_max_m: float) -> Profile:
        """The (r, z) outline the mesher meshes: corner points and edge gradings."""

    def cross_section_m2(self, z_m) -> np.ndarray:
        """Area of the whole hopper's horizontal section at height z (arrays welcome)."""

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

    def beverloo_kg_s(self, d_p_m: float, rho_bulk_kg_m3: float, C: float | None = None,
                      k: float = 1.5) -> float:
        """Beverloo's discharge rate of this orifice (C: the shape's literature value)."""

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


def sloped_wall_m(z_m, R_m: float, Rs_m: float, alpha_deg: float) -> np.ndarray:
    """A wall's distance from the axis or mid-plane: R below the orifice (z < 0),
    R + z tan(alpha) over the hopper, Rs above it (Rs at once for a flat bottom)."""
    z = np.asarray(z_m, float)
    if alpha_deg >= 90.0:
        above = np.full_like(z, Rs_m)
    else:
        above = np.minimum(R_m + np.maximum(z, 0.0) * math.tan(math.radians(alpha_deg)), Rs_m)
    return np.where(z < 0.0, R_m, above)


@dataclass(frozen=True)
class _SlopedProfile:
    """The profile every shape shares in its (r, z) -- or (x, z) -- plane: the wall
    at R below the orifice, sloping at alpha from R to Rs over the hopper, then at
    Rs up to the top (the cone's radius; the plane wedge's and the pyramid's
    half-width in x)."""

    geometry: Geometry
    full_3d: bool = False

    @property
    def plane_depth_m(self) -> float | None:
        return None

    def wall_radius_m(self, z_m) -> np.ndarray:
        """R in the free-fall tube (z < 0), R + z tan(alpha) in the hopper, Rs above."""
        geo = self.geometry
        return sloped_wall_m(z_m, geo.R_m, geo.Rs_m, geo.alpha_deg)

    def inside(self, r_m, z_m) -> np.ndarray:
        r, z = np.asarray(r_m, float), np.asarray(z_m, float)
        eps = 1e-9
        in_z = (z >= -self.geometry.tube_length_m - eps) & (z <= self.geometry.top_height_m + eps)
        return in_z & (np.abs(r) <= self.wall_radius_m(z) + eps)

    def profile(self, h0_m: float, growth: float, h_max_m: float) -> Profile:
        return profile(self.geometry, h0_m, growth, h_max_m)

    @property
    def mesh_volume_m3(self) -> float:
        return self.full_volume_m3() * self.mesh_fraction  # type: ignore[attr-defined]

    @property
    def to_full(self) -> float:
        return 1.0 / self.mesh_fraction  # type: ignore[attr-defined]

    def full_volume_m3(self) -> float:
        """The integral of the cross-section from the outlet to the top."""
        geo = self.geometry
        knots = [-geo.tube_length_m, 0.0, geo.hopper_height_m, geo.top_height_m]
        return _integral(self.cross_section_m2, knots)  # type: ignore[attr-defined]

    def fill_volume_m3(self) -> float:
        geo = self.geometry
        knots = [0.0, geo.hopper_height_m, geo.fill_m]
        return _integral(self.cross_section_m2, knots)  # type: ignore[attr-defined]


def _integral(f, knots: list[float], n: int = 8) -> float:
    """The integral of f(z) between successive knots (Gauss-Legendre of n points
    each: exact for the piecewise polynomials the shapes' sections are)."""
    x, w = np.polynomial.legendre.leggauss(n)
    total = 0.0
    for a, b in zip(knots[:-1], knots[1:]):
        if b > a:
            total += 0.5 * (b - a) * float(np.sum(w * f(0.5 * (b - a) * x + 0.5 * (a + b))))
    return total


@dataclass(frozen=True)
class ConicalHopper(_SlopedProfile):
    """Axisymmetric: a cone of half-angle alpha from the orifice radius R to the
    cylinder radius Rs (flat bottom at 90 deg), a free-fall tube of radius R below.
    Meshed as a one-cell wedge of geometry.wedge_angle_deg, or in full 3D."""

    name: ClassVar[str] = "conical"
    scene_shape: ClassVar[str] = "cone"
    discharge_law: ClassVar[str] = "Brown-Richards"

    # -- volumes
    def cross_section_m2(self, z_m) -> np.ndarray:
        return math.pi * self.wall_radius_m(z_m) ** 2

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

    def beverloo_kg_s(self, d_p_m: float, rho_bulk_kg_m3: float, C: float | None = None,
                      k: float = 1.5) -> float:
        """The circular orifice: C rho_B sqrt(g) (D - k d)^2.5 with D = 2 R (C 0.58)."""
        return laws.beverloo_kg_s(2.0 * self.geometry.R_m, d_p_m, rho_bulk_kg_m3,
                                  laws.BEVERLOO_C if C is None else C, k)

    @staticmethod
    def mass_flow_limit_deg(wall_friction_angle_deg: float,
                            internal_friction_angle_deg: float) -> float:
        """Jenike's conical boundary (Arnold & McLean's closed form)."""
        return laws.jenike_conical_mass_flow_limit_deg(wall_friction_angle_deg,
                                                       internal_friction_angle_deg)


def planar_plane(centres_m: np.ndarray, U_m_s: np.ndarray
                 ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A plane hopper's (x, z) plane: r = |x| (the distance from the mid-plane), z,
    and the velocity away from the mid-plane; the cells a depth apart (the slab's
    layers, the pyramid's y columns) fall onto one point and are averaged there."""
    x = centres_m[:, 0]
    return np.abs(x), centres_m[:, 2], np.sign(x) * U_m_s[:, 0]


def _slot_flux_kg_s(x_m, v_z_m_s, phi, rho_kg_m3: float, length_m: float) -> float:
    """rho int phi |v_z| dx over -R..R (profiles sampled on 0..R) times the slot's length."""
    x, v, p = (np.asarray(a, float) for a in (x_m, v_z_m_s, phi))
    order = np.argsort(x)
    f = (rho_kg_m3 * p * np.abs(v))[order]
    return float(2.0 * length_m * np.sum(0.5 * (f[1:] + f[:-1]) * np.diff(x[order])))


def _slot_profile_integral(a: float, b: float) -> float:
    """int_0^1 (1 - s^2)^(a + b) ds = sqrt(pi) Gamma(n + 1) / (2 Gamma(n + 3/2)), n = a + b."""
    n = a + b
    if not n > -1:
        raise ValueError(f"a, b: need a + b > -1, got a = {a}, b = {b}")
    return 0.5 * math.sqrt(math.pi) * math.exp(math.lgamma(n + 1.0) - math.lgamma(n + 1.5))


@dataclass(frozen=True)
class _PlaneProfile(_SlopedProfile):
    """What the plane wedge and the pyramid share: the (x, z) plane as the profile
    plane, a slot of width 2 R and length ``slot_length_m`` across which the outlet
    profiles are integrated, and seed 002's Eq. 7 across that slot."""

    @property
    def slot_length_m(self) -> float:
        """The orifice's extent normal to the profile plane."""
        raise NotImplementedError

    def to_plane(self, centres_m: np.ndarray, U_m_s: np.ndarray
                 ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        return planar_plane(centres_m, U_m_s)

    def volume_weight(self, r_m: np.ndarray) -> np.ndarray:
        """1 (the volume element L dx dz)."""
        return np.ones_like(np.asarray(r_m, float))

    def orifice_flux_kg_s(self, r_m, v_z_m_s, phi, rho_kg_m3: float) -> float:
        """rho int phi |v_z| dx over the slot's width, times its length (where the
        mesh has cells along it, the profiles are their means)."""
        return _slot_flux_kg_s(r_m, v_z_m_s, phi, rho_kg_m3, self.slot_length_m)

    def self_similar_flux_kg_s(self, rho_kg_m3: float, phi_c: float, v_c_m_s: float,
                               a: float, b: float) -> float:
        """2 R L rho phi_c v_c int_0^1 (1 - s^2)^(a+b) ds (profiles across the slot)."""
        return (2.0 * self.geometry.R_m * self.slot_length_m * rho_kg_m3 * phi_c * v_c_m_s
                * _slot_profile_integral(a, b))

    def eq7_W_kg_s(self, rho_kg_m3: float, gamma: float, phi_c: float, a: float,
                   b: float) -> float:
        """The self-similar flux with v_c = sqrt(2 g gamma R), seed 002's Eq. 7 across a slot."""
        if not (math.isfinite(gamma) and gamma >= 0):
            raise ValueError(f"gamma must be finite and >= 0, got {gamma}")
        v_c = math.sqrt(2.0 * profiles.G * gamma * self.geometry.R_m)
        return self.self_similar_flux_kg_s(rho_kg_m3, phi_c, v_c, a, b)


@dataclass(frozen=True)
class PlaneWedgeHopper(_PlaneProfile):
    """A plane wedge (seeds 000, 001): walls at alpha from the vertical converging
    from a bin of half-width Rs to a slot of half-width R (D_o = 2 R), depth b =
    geometry.depth_m normal to the plane of flow; a free-fall channel of width 2 R
    below.  The mesh holds x >= 0 (a symmetry plane at x = 0): one cell deep with
    empty front and back for the infinitely deep wedge (planar 2D, W per unit depth
    times b), or half the depth between a symmetry plane and a front wall when the
    wedge has front and back walls (geometry.front_back_walls)."""

    name: ClassVar[str] = "plane_wedge"
    scene_shape: ClassVar[str] = "wedge"
    discharge_law: ClassVar[str] = "Brown (plane)"

    @property
    def with_walls(self) -> bool:
        return self.geometry.front_back_walls

    @property
    def plane_depth_m(self) -> float | None:
        return self.geometry.depth_m

    def cross_section_m2(self, z_m) -> np.ndarray:
        return 2.0 * self.wall_radius_m(z_m) * self.geometry.depth_m

    @property
    def mesh_recipe(self) -> MeshRecipe:
        """planar (one cell deep, empty front and back), slab (front and back walls) or
        slab3d (the infinitely deep wedge in 3D, between symmetry planes: full_3d)."""
        if self.with_walls:
            return MeshRecipe("slab", 0.0)
        return MeshRecipe("slab3d" if self.full_3d else "planar", 0.0)

    @property
    def mesh_depth_m(self) -> float:
        """The mesh's extent in y: the whole depth (planar), half of it (slab, slab3d)."""
        if self.mesh_recipe.kind == "planar":
            return self.geometry.depth_m
        return 0.5 * self.geometry.depth_m

    @property
    def mesh_fraction(self) -> float:
        """x >= 0 of the whole depth (planar), of half the depth (slab, slab3d)."""
        return 0.5 * self.mesh_depth_m / self.geometry.depth_m

    @property
    def slot_length_m(self) -> float:
        """The slot's length: the depth b."""
        return self.geometry.depth_m

    @staticmethod
    def discharge_ratio(alpha_deg):
        """Brown's minimum-energy ratio of a plane wedge (laws.brown_plane_ratio)."""
        return laws.brown_plane_ratio(alpha_deg)

    def beverloo_kg_s(self, d_p_m: float, rho_bulk_kg_m3: float, C: float | None = None,
                      k: float = 1.5) -> float:
        """The slot: C rho_B sqrt(g) L (D_o - k d)^1.5, L = b, D_o = 2 R (C 1.03)."""
        geo = self.geometry
        return laws.beverloo_slot_kg_s(2.0 * geo.R_m, geo.depth_m, d_p_m, rho_bulk_kg_m3,
                                       laws.BEVERLOO_SLOT_C if C is None else C, k)

    @staticmethod
    def mass_flow_limit_deg(wall_friction_angle_deg: float,
                            internal_friction_angle_deg: float) -> float:
        """Jenike's plane limit min(90 - delta_w, 60) deg (seed 000, ch. 4)."""
        return laws.jenike_plane_mass_flow_limit_deg(wall_friction_angle_deg)

    def radial_flow(self, r2_m: float, k: float, rho_bulk_kg_m3: float) -> laws.RadialFlow:
        """Savage's radial flow of this wedge (seed 001 Eqs. 3-5), the exit arc at
        r1 = R / sin(alpha) from the apex and the free surface at r2."""
        r1 = self.geometry.R_m / math.sin(math.radians(self.geometry.alpha_deg))
        return laws.RadialFlow(r1, r2_m, k, rho_bulk_kg_m3)


@dataclass(frozen=True)
class PyramidalHopper(_PlaneProfile):
    """A space-wedged (pyramidal) hopper (seed 003): a rectangular bin of half-widths
    Rs (x) and Rs_y (y) on walls converging at alpha in x and alpha_y in y to a
    rectangular orifice of half-sides R and R_y, both pairs reaching the bin at the
    hopper top; a free-fall channel of the orifice's section below.  Meshed in full
    3D, one quarter (symmetry planes x = 0 and y = 0).  Its profile plane is the
    (x, z) plane: the y columns at one (x, z) are averaged there."""

    name: ClassVar[str] = "pyramidal"
    scene_shape: ClassVar[str] = "pyramid"
    discharge_law: ClassVar[str] = "none accepted (seed 003)"

    def wall_y_m(self, z_m) -> np.ndarray:
        """The y walls' distance from the mid-plane y = 0 at height z."""
        geo = self.geometry
        return sloped_wall_m(z_m, geo.R_y, geo.Rs_y_m, geo.alpha_y)

    def cross_section_m2(self, z_m) -> np.ndarray:
        return 4.0 * self.wall_radius_m(z_m) * self.wall_y_m(z_m)

    @property
    def mesh_recipe(self) -> MeshRecipe:
        return MeshRecipe("quarter", 0.0)

    @property
    def mesh_fraction(self) -> float:
        return 0.25

    @property
    def slot_length_m(self) -> float:
        """The orifice's y side 2 R_y (the profiles are the means over y)."""
        return 2.0 * self.geometry.R_y

    @staticmethod
    def discharge_ratio(alpha_deg):
        """No accepted theory of a space-wedged hopper's rate exists (seed 003, Sect.
        7): NaN, so a table shows the model's ratio beside no law."""
        return np.full_like(np.asarray(alpha_deg, float), np.nan)

    def beverloo_kg_s(self, d_p_m: float, rho_bulk_kg_m3: float, C: float | None = None,
                      k: float = 1.5) -> float:
        """The slot form for a rectangular orifice 2 R x 2 R_y, the short side as D_o and
        the long side less k d as L (the form is a slot's; for a 2:1 orifice it is an
        estimate, not a law)."""
        geo = self.geometry
        D_o, L = sorted((2.0 * geo.R_m, 2.0 * geo.R_y))
        return laws.beverloo_slot_kg_s(D_o, max(L - k * d_p_m, 0.0), d_p_m, rho_bulk_kg_m3,
                                       laws.BEVERLOO_SLOT_C if C is None else C, k)

    @staticmethod
    def mass_flow_limit_deg(wall_friction_angle_deg: float,
                            internal_friction_angle_deg: float) -> float:
        """None is accepted for a pyramid; the plane limit bounds its flat walls."""
        return laws.jenike_plane_mass_flow_limit_deg(wall_friction_angle_deg)


BY_SCENE: dict[str, type[HopperShape]] = {
    c.scene_shape: c for c in (ConicalHopper, PlaneWedgeHopper, PyramidalHopper)}
"""Every shape by its scene name (geometry.shape, --shape)."""
SHAPES: dict[str, type[HopperShape]] = {c.name: c for c in BY_SCENE.values()}
"""Every shape by its record name (results.json's hopper_shape)."""


def shape_of(geo: Geometry, full_3d: bool = False) -> HopperShape:
    """The shape of a scene's hopper (geometry.shape), meshed in 3D or as the shape's
    thin slice (pass ``scene.numerics.mesh_3d``; the cone's choice only)."""
    return BY_SCENE[geo.shape](geo, full_3d)  # type: ignore[call-arg]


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

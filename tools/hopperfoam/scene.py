# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""One typed description of a silo-discharge scene.

Every physical quantity carries its unit in its name (``R_m``, ``rho_p_kg_m3``).
Defaults come from ``shared/reference/README.md`` (seed 002: Table 2 and the
experimental geometry).  Each dataclass validates itself on construction and
raises :class:`SceneError` naming the offending parameter and the fix, so an
invalid scene never reaches the disk.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

from . import closures

if TYPE_CHECKING:
    from .analysis import StopRule

GAS_CONSTANT_J_KMOL_K = 8314.46
"""The universal gas constant."""
G_M_S2 = 9.81
"""Gravity, along -z (the case's g, the fill's and the outlet's hydrostatics)."""


class SceneError(ValueError):
    """An impossible or unsupported scene parameter."""


def _positive(name: str, value: float) -> None:
    if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
        raise SceneError(f"{name} = {value!r}: must be a positive finite number")


OUTLET_AIR_PRESSURES = ("ambient", "hydrostatic")
"""material.outlet_air_pressure: the outlet at the top's pressure, or at the still air's."""
RECORD_DEFAULTS = {"material": {"outlet_air_pressure": "ambient"}}
"""What a scene record without a field meant, where the field came after the record:
a case written before issue 40's outlet ran with the outlet at p0."""
MAX_END_TIME_S = 1.0e5
"""run.end_time_s's upper bound: a day of simulated discharge, far past any silo's."""
HOPPER_SHAPES = ("cone", "wedge", "pyramid")
"""geometry.shape: the hopper's shape (its behaviour is hopperfoam.shape's)."""
FACE_MOMENTUM_OF_SHAPE = {"cone": True, "wedge": False, "pyramid": False}
"""numerics.face_momentum's default per geometry.shape.

- The cone: twoPhaseEulerFoam's faceMomentum.  The cone's ladders, calibrations and
  stability suite were all run with it; it ran the coarse 10 and 50 deg cones of the
  pre-issue-16 model, which diverged without it (validation/archive/formulation.md).
  The cell-centred momentum moves the cone's W by 9-39 % at every level of its
  ladder (validation/convergence/grid_cellmom.md).
- The plane wedge and the pyramid: the cell-centred momentum.  faceMomentum's face
  flux divides the face-interpolated explicit part H of the momentum matrix by the
  face-interpolated diagonal A (pUf/pEqn.H), so a face's velocity is its cells' H/A
  weighted by their A, and a 3D mesh's hex layers add their viscous coefficients to
  A.  A flow uniform across the layers then discharges 13-79 % less per depth than
  on the planar mesh, the more the thinner the layers, and pulses; with the
  cell-centred momentum the two agree within 1.7-2.7 % (validation/model/README.md,
  check 4).  Both plane shapes take it, so that the planar, slab and 3D meshes of
  one shape solve one discretisation.
"""


@dataclass(frozen=True)
class Geometry:
    """A silo or bin on a converging hopper; z is measured up from the orifice
    plane, and below the orifice a short free-fall tube ends in the ``outlet``
    patch (see validation/model/README.md).  ``shape`` says which:

    - "cone": a cylinder of radius Rs on a cone of half-angle alpha to a circular
      orifice of radius R, axisymmetric about z (seed 002);
    - "wedge": a plane wedge (seeds 000, 001): a rectangular bin of half-width
      Rs on two walls at alpha to a slot of half-width R (width D_o = 2 R),
      depth ``depth_m`` (b) normal to the plane of flow; infinitely deep (2D,
      W per unit depth times b) or with front and back walls b apart
      (``front_back_walls``);
    - "pyramid": a rectangular bin on a hopper converging in x at alpha to the
      orifice half-width R and in y at alpha_y to R_y (seed 003's space-wedged
      hopper); both pairs of walls reach the bin at the same height.
    """

    shape: str = "cone"
    """The hopper's shape, one of HOPPER_SHAPES."""
    alpha_deg: float = 90.0
    """Hopper half-angle from the vertical: 90 = flat bottom, 10 = steep cone."""
    R_m: float = 0.010
    """Orifice (outlet) radius; a slot's half-width, the pyramid's orifice half-side in x."""
    Rs_m: float = 0.0865
    """Silo (cylinder) inner radius, seed 002; a plane or pyramidal bin's half-width in x."""
    cylinder_height_m: float = 0.36
    """Height of the cylindrical part above the top of the hopper."""
    fill_height_m: float | None = None
    """Initial bed surface above the orifice plane; default hopper height + fill_head_m."""
    fill_head_m: float = 0.30
    """Initial bed surface above the hopper top, used when fill_height_m is unset.
    0.30 m: the flat silo's W is independent of the head from there on
    (validation/archive/fill_height.md: 0.15 m read 5 % high)."""
    tube_length_m: float = 0.02
    """Free-fall tube below the orifice (empty at start), ends in the outlet patch."""
    wedge_angle_deg: float = 5.0
    """Opening angle of the axisymmetric wedge mesh."""
    depth_m: float = 0.01
    """Plane wedge: depth b normal to the plane of flow (the slot's length L)."""
    front_back_walls: bool = False
    """Plane wedge: walls at the front and back, depth_m apart (a 3D slab mesh,
    half the depth with a symmetry plane), else infinitely deep (planar 2D)."""
    alpha_y_deg: float | None = None
    """Pyramid: half-angle of the walls converging in y (None: alpha_deg)."""
    R_y_m: float | None = None
    """Pyramid: orifice half-length in y (None: R_m, a square orifice)."""

    def __post_init__(self) -> None:
        if self.shape not in HOPPER_SHAPES:
            raise SceneError(f"shape = {self.shape!r}: choose one of {', '.join(HOPPER_SHAPES)}")
        a = self.alpha_deg
        if not (isinstance(a, (int, float)) and math.isfinite(a) and 10.0 <= a <= 90.0):
            raise SceneError(
                f"alpha_deg = {a!r}: the hopper half-angle must lie in [10, 90] deg "
                "(90 = flat-bottomed silo)"
            )
        for name in ("R_m", "Rs_m", "cylinder_height_m", "tube_length_m", "wedge_angle_deg",
                     "fill_head_m"):
            _positive(name, getattr(self, name))
        if self.R_m >= self.Rs_m:
            raise SceneError(
                f"R_m = {self.R_m} >= Rs_m = {self.Rs_m}: the orifice radius must be "
                "smaller than the silo radius"
            )
        if self.wedge_angle_deg > 10.0:
            raise SceneError(
                f"wedge_angle_deg = {self.wedge_angle_deg}: an axisymmetric wedge must be "
                "thin (<= 10 deg, OpenFOAM's wedge condition assumes a small angle)"
            )
        _positive("depth_m", self.depth_m)
        if not isinstance(self.front_back_walls, bool):
            raise SceneError(f"front_back_walls = {self.front_back_walls!r}: must be true or false")
        if self.shape != "wedge" and self.front_back_walls:
            raise SceneError(f"front_back_walls = true: only a plane wedge has front and back "
                             f"walls (shape = {self.shape!r}; use shape = 'wedge')")
        if self.shape != "pyramid" and (self.alpha_y_deg is not None or self.R_y_m is not None):
            raise SceneError(f"alpha_y_deg / R_y_m: set only for shape = 'pyramid' (shape = "
                             f"{self.shape!r}); leave them unset")
        if self.shape == "pyramid":
            ay = self.alpha_y
            if not (isinstance(ay, (int, float)) and math.isfinite(ay) and 10.0 <= ay <= 90.0):
                raise SceneError(f"alpha_y_deg = {ay!r}: the y half-angle must lie in [10, 90] deg")
            if (ay >= 90.0) != (a >= 90.0):
                raise SceneError(f"alpha_deg = {a:g}, alpha_y_deg = {ay:g}: a pyramid is flat in "
                                 "both directions or in neither (both walls reach the bin at "
                                 "one height); set both to 90 or both below 90")
            _positive("R_y_m", self.R_y)
            if self.R_y >= self.Rs_y_m:
                raise SceneError(f"R_y_m = {self.R_y:g} >= the bin's y half-width "
                                 f"{self.Rs_y_m:g} m: make the orifice smaller than the bin")
        if self.fill_height_m is not None:
            _positive("fill_height_m", self.fill_height_m)
            if self.fill_height_m <= self.hopper_height_m:
                raise SceneError(
                    f"fill_height_m = {self.fill_height_m} m is below the hopper top at "
                    f"{self.hopper_height_m:.4f} m: fill the cone completely (raise "
                    "fill_height_m or leave it unset for the default)"
                )
            if self.fill_height_m >= self.top_height_m:
                raise SceneError(
                    f"fill_height_m = {self.fill_height_m} m reaches the silo top at "
                    f"{self.top_height_m:.4f} m: lower it or raise cylinder_height_m"
                )
        elif self.fill_head_m >= self.cylinder_height_m:
            raise SceneError(
                f"fill_head_m = {self.fill_head_m} m reaches the silo top "
                f"(cylinder_height_m = {self.cylinder_height_m} m): raise cylinder_height_m"
            )

    @property
    def hopper_height_m(self) -> float:
        """Height of the cone from the orifice to the cylinder (0 for a flat bottom)."""
        if self.alpha_deg >= 90.0:
            return 0.0
        return (self.Rs_m - self.R_m) / math.tan(math.radians(self.alpha_deg))

    @property
    def top_height_m(self) -> float:
        return self.hopper_height_m + self.cylinder_height_m

    @property
    def alpha_y(self) -> float:
        """Pyramid: the y half-angle (alpha_deg unless alpha_y_deg is set)."""
        return self.alpha_deg if self.alpha_y_deg is None else self.alpha_y_deg

    @property
    def R_y(self) -> float:
        """Pyramid: the orifice half-length in y (R_m unless R_y_m is set)."""
        return self.R_m if self.R_y_m is None else self.R_y_m

    @property
    def Rs_y_m(self) -> float:
        """Pyramid: the bin's half-width in y, where the y walls reach the hopper top
        (R_y + Hc tan alpha_y; R_y + Rs - R for a flat bottom or equal angles)."""
        if self.alpha_y == self.alpha_deg or self.alpha_deg >= 90.0:
            return self.R_y + self.Rs_m - self.R_m
        return self.R_y + self.hopper_height_m * math.tan(math.radians(self.alpha_y))

    @property
    def fill_m(self) -> float:
        """Initial bed surface height above the orifice plane."""
        if self.fill_height_m is not None:
            return self.fill_height_m
        return self.hopper_height_m + self.fill_head_m


@dataclass(frozen=True)
class Material:
    """Monodisperse glass beads in air (seed 002)."""

    d_p_m: float = 1.0e-3
    rho_p_kg_m3: float = 2500.0
    """Soda-lime glass; seed 002 gives no density (an assumption, see validation/model/README.md)."""
    e_n: float = 0.97
    """Normal coefficient of restitution of particle collisions."""
    friction_angle_deg: float = 30.0
    """Internal friction angle (also used by the Johnson-Jackson frictional model)."""
    air_mu_Pa_s: float = 1.84e-5
    air_molar_mass_kg_kmol: float = 28.9
    T_K: float = 300.0
    p_Pa: float = 1.0e5
    air_compressible: bool = False
    """The air's density: the perfect-gas law (true) or constant at p M / (R T) =
    1.16 kg/m3 (false, the default: pressure changes of ~100 Pa are 0.1 % of the
    density, and the perfect gas's non-conservative alpha sources destroyed solid
    on the band mesh).  Measured: validation/convergence/README.md#material-air-compressible."""
    outlet_air_pressure: str = "hydrostatic"
    """The outlet's static pressure, one of OUTLET_AIR_PRESSURES: 'hydrostatic' (p_Pa +
    rho_air g (top - outlet), the still atmosphere's, the default) or 'ambient' (p_Pa,
    the top's: before issue 40; the air's weight then drives it down through the bed,
    W30 +1.6 %, W90 +3.9 % at 1 d).  Measured:
    validation/convergence/README.md#the-outlets-air-pressure."""

    def __post_init__(self) -> None:
        for name in ("d_p_m", "rho_p_kg_m3", "air_mu_Pa_s", "air_molar_mass_kg_kmol", "T_K", "p_Pa"):
            _positive(name, getattr(self, name))
        if self.outlet_air_pressure not in OUTLET_AIR_PRESSURES:
            raise SceneError(f"outlet_air_pressure = {self.outlet_air_pressure!r}: choose one of "
                             f"{', '.join(OUTLET_AIR_PRESSURES)}")
        if not 0.0 < self.e_n <= 1.0:
            raise SceneError(f"e_n = {self.e_n}: the restitution coefficient must be in (0, 1]")
        if not 0.0 < self.friction_angle_deg < 90.0:
            raise SceneError(
                f"friction_angle_deg = {self.friction_angle_deg}: must be in (0, 90) deg"
            )

    @property
    def air_rho_kg_m3(self) -> float:
        """p M / (R T): the air's density (constant, or the perfect gas's at p_Pa)."""
        return self.p_Pa * self.air_molar_mass_kg_kmol / (GAS_CONSTANT_J_KMOL_K * self.T_K)

    @property
    def mu_friction(self) -> float:
        """Friction coefficient tan(friction angle), the mu of Eq. 8."""
        return math.tan(math.radians(self.friction_angle_deg))

    @property
    def e_eff(self) -> float:
        """Chialvo-Sundaresan effective restitution (seed 002, Eq. 8)."""
        return chialvo_sundaresan_e_eff(self.e_n, self.friction_angle_deg)


def chialvo_sundaresan_e_eff(e_n: float, friction_angle_deg: float) -> float:
    """e_f = e_n - 1.5 mu exp(-3 mu) with mu = tan(friction angle)."""
    mu = math.tan(math.radians(friction_angle_deg))
    return e_n - 1.5 * mu * math.exp(-3.0 * mu)


@dataclass(frozen=True)
class Granular:
    """Kinetic theory of granular flow with Johnson-Jackson friction (seed 002 Table 2)."""

    phi_0: float = 0.60
    """Initial homogeneous solid fraction of the fill."""
    phi_min: float = 0.52
    """Solid fraction above which frictional stress acts (alphaMinFriction)."""
    phi_max: float = 0.63
    """Packing limit (alphaMax)."""
    kinetic_theory: str = "ChialvoSundaresanKineticTheory"
    """Phase RAS model, one of KINETIC_THEORIES: the project's (normal restitution
    e_n in the stresses, Chialvo-Sundaresan e_eff in the dissipation only) or
    v1912's 'kineticTheory' (one restitution, e_eff, everywhere)."""
    radial_model: str = "ChialvoSundaresan"
    """Radial distribution g0, one of RADIAL_MODELS."""
    alpha_jam: float | None = None
    """Jamming fraction phi_c of the ChialvoSundaresan g0 (None: phi_max)."""
    alpha_delta_jam: float = 0.01
    """ChialvoSundaresan g0 follows its tangent within this of phi_c."""
    frictional_model: str = "JohnsonJacksonFrPhi"
    """Frictional stress, one of FRICTIONAL_MODELS."""
    Fr0_Pa: float = 0.1
    """JohnsonJacksonFrPhi: Fr = Fr0 phi (seed 002 Eq. 9: Fr = 0.1 phi Pa)."""
    frictional_viscosity: str = "muI"
    """JohnsonJacksonFrPhi viscosity: 'muI' (mu(I) p_f / gammaDot, mu = mu_s +
    mu_I_slope I: seed 001's DEM fit in the total mean stress, valid for I > 0.02,
    rate-strengthening) or 'Schaeffer' (sin(phi_f) p_f / gammaDot, rate-independent:
    the steep cones pulsed).  Measured: validation/model/README.md#granular-frictional-viscosity."""
    mu_s: float = 0.365
    """mu(I) static friction coefficient (seed 001, 1 mm glass beads)."""
    mu_I_slope: float = 0.827
    """mu(I) slope a in mu = mu_s + a I (seed 001)."""
    mu_I_low: str = "linear"
    """mu(I) below its well-posedness bound I_N (0.0164 for seed 001's fit; the
    linear law is ill posed for I < I_N, Barker et al. 2015): 'linear' (mu_s +
    mu_I_slope I down to I = 0) or 'BarkerGray' (Barker & Gray 2017's partial
    regularisation sqrt(alpha/ln(A/I)), matched in mu and slope at I_N,
    closures.barker_gray_low_branch: well posed at every I < 1.24, no yield
    stress).  frictional_viscosity 'muI' only.  Issue 27's closure (c)."""
    nonlocal_fluidity: bool = False
    """The frictional viscosity from the nonlocal granular fluidity (Henann & Kamrin
    2013, PNAS 110, 6730): nu_f = (p_f/rho)/g, laplacian(g) = (g - g_loc)/xi^2, xi =
    fluidity_A d/sqrt|mu - mu_s|, local limit the muI viscosity; zero normal gradient
    of g on every boundary (tools/native/kineticTheory).  Needs frictional_viscosity
    'muI', mu_I_low 'linear' and the project's kinetic theory (issue 27's closure a)."""
    fluidity_A: float = 0.48
    """The nonlocal amplitude A: 0.48, Henann & Kamrin's (2013) value for glass
    beads (from split-bottom and other flows of glass beads, not from a hopper)."""
    fluidity_relax: float = 0.3
    """Under-relaxation of each fluidity solve (mu = gammaDot/g is the last g's;
    without it a sheared column flips cells across mu_s with no fixed point)."""
    inertial_pressure: str = "frictional"
    """The pressure p of mu(I)'s inertial number I = gammaDot d / sqrt(p / rho_p):
    'frictional' (p_f alone: I -> infinity as phi -> phi_min) or 'total' (p_f + p_k,
    the kinetic-collisional pressure too; ChialvoSundaresanKineticTheory with the muI
    viscosity only).  Issue 27's first consistency fix."""
    Fr_Pa: float = 0.06
    """JohnsonJacksonSchaeffer (v1912) constant prefactor: seed 002's 0.1 phi Pa
    taken at phi_0 = 0.6."""
    Fr_eta: float = 2.0
    Fr_p: float = 5.0
    alpha_delta_min: float = 0.03
    """Floor of (phi_max - phi) in the frictional pressure (keeps it finite)."""
    specularity: float = 0.1
    """Johnson-Jackson wall specularity coefficient (seed 002 Table 2)."""
    wall_friction_angle_deg: float = 15.3
    """Angle of wall friction delta_w (deg, 0-90) of the Johnson-Jackson wall's Coulomb
    part p_f tan(delta_w); 0 = collisional stress only.  A shear-cell measurement,
    never fitted to W: seed 000 Table I, glass beads on Lucite 15.3 deg (taken for
    the PLA hoppers), on aluminium 17.7 deg (the band WALL_FRICTION_BAND_DEG).
    Why: validation/prediction/README.md#granular-wall-friction-angle-deg."""
    front_wall_friction_angle_deg: float | None = None
    """A plane wedge's front and back walls (geometry.front_back_walls): their own
    angle of wall friction, deg (None: wall_friction_angle_deg).  Seed 001's
    quasi-2D hopper has glass front and back walls on other side walls (its
    calibrated DEM: mu 0.15 on glass, 0.5 on the side walls)."""
    e_wall: float = 0.8
    """Particle-wall restitution (the JohnsonJacksonBalance wall's temperature only)."""
    wall_model: str = "JohnsonJackson"
    """Particle wall conditions, one of WALL_MODELS (cases/silo/constant/wallModels):
    'JohnsonJackson' (collisional stress with the wall cell's Theta plus Coulomb
    friction), 'JohnsonJacksonBalance' (Theta from the wall's own energy balance:
    the pre-issue-16 default) or 'partialSlip' (fixed wall_slip_fraction)."""
    wall_viscosity: str = "face"
    """The particle viscosity on wall faces, through which the momentum equation
    and the Johnson-Jackson slip transmit the wall traction: 'face' (the closures
    evaluated on the face: the frictional mu p_f / |dU/dn| then depends on the slip
    it produces and runs to max_nut) or 'cell' (the wall cell's viscosity, as the
    open boundaries have).  Issue 27's consistency fix of the Coulomb wall."""
    wall_slip_fraction: float = 0.1
    """partialSlip valueFraction (0 = full slip, 1 = no slip), wall_model partialSlip only."""
    mean_free_path_max_d: float = 10.0
    """Largest mean free path of the kinetic (streaming) transport, in particle
    diameters (>= 0; 0: unlimited, v1912's theory).  Unlimited, nu/phi and the
    algebraic Theta blow up in the near-empty cells below the orifice; 10 d is the
    orifice radius R, and the limiter acts below phi ~ 0.01 (phi > 0.12 within 1 %).
    Why: validation/model/README.md#granular-mean-free-path-max-d."""
    theta_model: str = "algebraic"
    """The granular temperature: 'algebraic' (the local balance of production and
    dissipation, seed 002's form) or 'transport' (the fluctuation-energy equation
    with convection, conduction, compression work, e_eff dissipation, the drag's
    damping and the wall flux of the JohnsonJacksonWallTheta condition, with
    wall_model 'JohnsonJacksonBalance'; ChialvoSundaresanKineticTheory only, with
    theta_conduction off).  Issue 27's closure (b)."""
    frictional_strain_rate: str = "shear"
    """The strain rate of the frictional viscosity mu p_f / gammaDot: 'shear' (the
    mean flow's, sqrt(2 D':D')) or 'SrivastavaSundaresan' (sqrt(2 D':D' + Theta/d^2),
    Srivastava & Sundaresan 2003, as MFiX: the fluctuations keep the viscosity
    finite where the mean flow does not shear; theta_model 'transport' only, as
    MFiX refuses it with the algebraic Theta)."""
    theta_conduction: bool = True
    """Spread the algebraic granular temperature over the conduction length (about
    1.4 d in a dense bed): the linearised, convection-free Theta equation with
    Gidaspow's conductivity (tools/native/kineticTheory).  Without it the algebraic
    Theta follows the local strain rate at the orifice edge, which grows as the
    cells shrink.  Measured: validation/convergence/README.md#granular-theta-conduction."""
    max_nut_m2_s: float = 10.0
    """Cap of the particle viscosity, m2/s (> 0).  Frictional viscosities divide by
    the strain rate, so the cap binds in the plug, the dead zones and the upper
    cone: at 10 m2/s 13-27 % of the flat silo's bed cells are capped and creep at
    0.1-0.7 mm/s against the bed's 4.7 mm/s descent.  Measured:
    validation/model/README.md#granular-max-nut-m2-s."""
    drag: str = "GidaspowErgunWenYu"
    """Gas-solid drag model, or 'none' for the paper's decoupled phases."""

    def __post_init__(self) -> None:
        for name in ("Fr_Pa", "Fr_eta", "Fr_p", "alpha_delta_min", "max_nut_m2_s"):
            _positive(name, getattr(self, name))
        if self.front_wall_friction_angle_deg is not None and not (
                0.0 <= self.front_wall_friction_angle_deg < 90.0):
            raise SceneError(f"front_wall_friction_angle_deg = "
                             f"{self.front_wall_friction_angle_deg}: must be in [0, 90) deg")
        if not 0.0 <= self.wall_friction_angle_deg < 90.0:
            raise SceneError(
                f"wall_friction_angle_deg = {self.wall_friction_angle_deg}: must be in [0, 90) "
                "deg (0 = no Coulomb wall friction; glass on Lucite 15.3, aluminium 17.7)")
        if not (math.isfinite(self.mean_free_path_max_d) and self.mean_free_path_max_d >= 0):
            raise SceneError(
                f"mean_free_path_max_d = {self.mean_free_path_max_d}: must be >= 0 particle "
                "diameters (0 = unlimited)")
        # the names first: a misspelt model is told as such, not as what it lacks
        for name, table in (("kinetic_theory", KINETIC_THEORIES), ("radial_model", RADIAL_MODELS),
                            ("frictional_model", FRICTIONAL_MODELS),
                            ("frictional_viscosity", FRICTIONAL_VISCOSITIES)):
            v = getattr(self, name)
            if v not in table:
                raise SceneError(f"{name} = {v!r}: choose one of {', '.join(table)}")
        if self.wall_model not in WALL_MODELS:
            raise SceneError(
                f"wall_model = {self.wall_model!r}: choose one of {', '.join(WALL_MODELS)}"
            )
        # what only the project's kinetic theory provides: (in use, what it is, how to turn it off)
        project_only = (
            (self.wall_friction_angle_deg > 0 and self.wall_model.startswith("JohnsonJackson"),
             "wall_friction_angle_deg > 0 needs the frictional pressure that",
             "granular.wall_friction_angle_deg=0"),
            (self.theta_conduction, "theta_conduction = true is part of",
             "granular.theta_conduction=false"),
            (self.mean_free_path_max_d > 0, "mean_free_path_max_d > 0 is a limiter of",
             "granular.mean_free_path_max_d=0"),
        )
        if self.kinetic_theory != "ChialvoSundaresanKineticTheory":
            for used, what, off in project_only:
                if used:
                    raise SceneError(f"{what} kinetic_theory = 'ChialvoSundaresanKineticTheory' "
                                     f"(the project's): select it, or set {off}")
        if not 0.0 < self.phi_max < 1.0:
            raise SceneError(f"phi_max = {self.phi_max}: must be in (0, 1)")
        if not 0.0 < self.phi_min < self.phi_max:
            raise SceneError(
                f"phi_min = {self.phi_min}: must be positive and below phi_max = {self.phi_max}"
            )
        if not 0.0 < self.phi_0 < self.phi_max:
            raise SceneError(
                f"phi_0 = {self.phi_0} >= phi_max = {self.phi_max}: the initial fill must be "
                "looser than the packing limit (seed 002 uses 0.6)"
            )
        for name in ("specularity", "wall_slip_fraction"):
            v = getattr(self, name)
            if not 0.0 <= v <= 1.0:
                raise SceneError(f"{name} = {v}: must be in [0, 1]")
        if not 0.0 < self.e_wall <= 1.0:
            raise SceneError(f"e_wall = {self.e_wall}: must be in (0, 1]")
        if self.wall_model == "JohnsonJacksonBalance" and self.e_wall >= 1.0:
            raise SceneError(
                f"e_wall = {self.e_wall}: the Johnson-Jackson wall with the algebraic "
                "granular temperature needs e_wall < 1 (no wall dissipation, no balance)"
            )
        if self.frictional_viscosity != "Schaeffer" and self.frictional_model != "JohnsonJacksonFrPhi":
            raise SceneError(
                f"frictional_viscosity = {self.frictional_viscosity!r} needs frictional_model = "
                "'JohnsonJacksonFrPhi' (v1912's models have their own viscosity)")
        for name, table in (("theta_model", THETA_MODELS),
                            ("frictional_strain_rate", FRICTIONAL_STRAIN_RATES)):
            if getattr(self, name) not in table:
                raise SceneError(f"{name} = {getattr(self, name)!r}: choose one of "
                                 f"{', '.join(table)}")
        if self.theta_model == "transport":
            if self.kinetic_theory != "ChialvoSundaresanKineticTheory":
                raise SceneError("theta_model = 'transport' needs kinetic_theory = "
                                 "'ChialvoSundaresanKineticTheory'; or theta_model = 'algebraic'")
            if self.theta_conduction:
                raise SceneError("theta_model = 'transport' conducts through its own "
                                 "equation: set theta_conduction = false (the filter is the "
                                 "algebraic Theta's)")
        if self.frictional_strain_rate == "SrivastavaSundaresan" and self.theta_model != "transport":
            raise SceneError("frictional_strain_rate = 'SrivastavaSundaresan' needs theta_model "
                             "= 'transport' (with the algebraic Theta, Theta/d^2 is about "
                             "gammaDot^2/2 and adds no length); or frictional_strain_rate = "
                             "'shear'")
        if self.wall_viscosity not in WALL_VISCOSITIES:
            raise SceneError(f"wall_viscosity = {self.wall_viscosity!r}: choose one of "
                             f"{', '.join(WALL_VISCOSITIES)}")
        if self.wall_viscosity == "cell" and self.kinetic_theory != "ChialvoSundaresanKineticTheory":
            raise SceneError("wall_viscosity = 'cell' needs kinetic_theory = "
                             "'ChialvoSundaresanKineticTheory'; or set wall_viscosity = 'face'")
        if self.inertial_pressure not in INERTIAL_PRESSURES:
            raise SceneError(f"inertial_pressure = {self.inertial_pressure!r}: choose one of "
                             f"{', '.join(INERTIAL_PRESSURES)}")
        if self.inertial_pressure == "total" and (
                self.frictional_viscosity != "muI"
                or self.kinetic_theory != "ChialvoSundaresanKineticTheory"):
            raise SceneError(
                "inertial_pressure = 'total' needs frictional_viscosity = 'muI' and "
                "kinetic_theory = 'ChialvoSundaresanKineticTheory' (the project's model "
                "passes p_f + p_k to mu(I)); or set inertial_pressure = 'frictional'")
        if self.mu_I_low not in MU_I_LOW_FORMS:
            raise SceneError(f"mu_I_low = {self.mu_I_low!r}: choose one of "
                             f"{', '.join(MU_I_LOW_FORMS)}")
        if self.mu_I_low == "BarkerGray":
            if self.frictional_viscosity != "muI":
                raise SceneError("mu_I_low = 'BarkerGray' regularises the muI viscosity: set "
                                 "frictional_viscosity = 'muI', or mu_I_low = 'linear'")
            try:
                closures.barker_gray_low_branch(self.mu_s, self.mu_I_slope)
            except ValueError as err:
                raise SceneError(f"mu_I_low = 'BarkerGray': {err} (mu_s = {self.mu_s}, "
                                 f"mu_I_slope = {self.mu_I_slope}); raise mu_I_slope or "
                                 "set mu_I_low = 'linear'") from None
        if self.nonlocal_fluidity:
            if (self.frictional_viscosity != "muI" or self.mu_I_low != "linear"
                    or self.kinetic_theory != "ChialvoSundaresanKineticTheory"):
                raise SceneError(
                    "nonlocal_fluidity = true has the linear mu(I) as its local limit: needs "
                    "frictional_viscosity = 'muI', mu_I_low = 'linear' and kinetic_theory = "
                    "'ChialvoSundaresanKineticTheory'; or set nonlocal_fluidity = false")
            _positive("fluidity_A", self.fluidity_A)
            if not 0.0 < self.fluidity_relax <= 1.0:
                raise SceneError(f"fluidity_relax = {self.fluidity_relax}: must be in (0, 1]")
        for name in ("Fr0_Pa", "mu_s", "alpha_delta_jam"):
            _positive(name, getattr(self, name))
        if self.mu_I_slope < 0:
            raise SceneError(f"mu_I_slope = {self.mu_I_slope}: must be >= 0")
        if self.alpha_delta_min >= self.phi_max - self.phi_min:
            raise SceneError(
                f"alpha_delta_min = {self.alpha_delta_min}: must be below phi_max - phi_min = "
                f"{self.phi_max - self.phi_min:g} (the frictional pressure's power law "
                "would vanish)")
        if self.phi_jam <= self.alpha_delta_jam or self.phi_jam >= 1.0:
            raise SceneError(f"alpha_jam = {self.alpha_jam}: must be in (alpha_delta_jam, 1)")
        if self.drag not in DRAG_MODELS:
            raise SceneError(
                f"drag = {self.drag!r}: choose one of {', '.join(sorted(DRAG_MODELS))}"
            )


    @property
    def front_wall_friction_deg(self) -> float:
        """The front and back walls' delta_w (front_wall_friction_angle_deg, else the walls')."""
        if self.front_wall_friction_angle_deg is None:
            return self.wall_friction_angle_deg
        return self.front_wall_friction_angle_deg

    @property
    def phi_jam(self) -> float:
        """Jamming fraction of the ChialvoSundaresan g0."""
        return self.phi_max if self.alpha_jam is None else self.alpha_jam


KINETIC_THEORIES = {
    "ChialvoSundaresanKineticTheory": "the project's (tools/native/kineticTheory): e_n in the "
                                      "stresses, e_eff in the collisional dissipation only",
    "kineticTheory": "v1912's: one restitution coefficient (e_eff) in the whole theory",
}
RADIAL_MODELS = {
    "ChialvoSundaresan": "Chialvo-Sundaresan (2013) near jamming, the project's",
    "SinclairJackson": "v1912: 1/(1 - (phi/phi_max)^(1/3))",
    "CarnahanStarling": "v1912: (1 - phi/2)/(1 - phi)^3",
    "LunSavage": "v1912: (1 - phi/phi_max)^(-2.5 phi_max)",
}
FRICTIONAL_MODELS = {
    "JohnsonJacksonFrPhi": "the project's: Fr = Fr0 phi (seed 002 Eq. 9), exact derivative, "
                           "viscosity over the strain rate (Schaeffer or mu(I))",
    "JohnsonJacksonSchaeffer": "v1912: constant Fr, Schaeffer viscosity",
}
FRICTIONAL_VISCOSITIES = ("Schaeffer", "muI")
INERTIAL_PRESSURES = ("frictional", "total")
MU_I_LOW_FORMS = ("linear", "BarkerGray")
"""mu(I) below its well-posedness bound (Granular.mu_I_low)."""
WALL_VISCOSITIES = ("face", "cell")
THETA_MODELS = ("algebraic", "transport")
FRICTIONAL_STRAIN_RATES = ("shear", "SrivastavaSundaresan")
"""Where the wall faces' particle viscosity comes from (Granular.wall_viscosity)."""
"""The pressure in mu(I)'s inertial number (Granular.inertial_pressure)."""

WALL_FRICTION_BAND_DEG = (15.3, 17.7)
"""Measured angles of wall friction of glass beads on smooth walls (seed 000
Table I: Lucite, aluminium): the band a prediction is reported over."""

WALL_MODELS = {
    "JohnsonJackson": "Johnson-Jackson (1987) wall, the project's own "
                      "(tools/native/granularWalls): collisional stress with the wall cell's "
                      "Theta plus Coulomb friction p_f tan(delta_w)",
    "JohnsonJacksonBalance": "as JohnsonJackson, but Theta from the wall's own energy "
                             "balance (the pre-issue-16 default: a no-slip wall)",
    "partialSlip": "partialSlip with a fixed valueFraction, zero-gradient Theta "
                   "(stand-in, no Johnson-Jackson physics)",
}
"""Particle wall models (cases/silo/constant/wallModels/<name>) and what they are."""
DRAG_MODELS = {"none", "GidaspowErgunWenYu", "SyamlalOBrien", "WenYu", "Ergun"}

MESHERS = ("structured", "quads")
PROFILE_TOPOLOGIES = ("auto", "column", "band")
"""numerics.profile_topology: the angle's own, or one of the two at any angle."""
PARTICLE_TOPS = ("lid", "open")
"""The particle phase at the silo top (cases/silo/constant/particleTop/<name>)."""
PARTICLE_OUTLETS = ("open", "shut")
"""The particle phase at the outlet (cases/silo/constant/particleOutlet/<name>)."""
PARTICLE_PRESSURE_FORCES = ("linearised", "consistent")
"""numerics.particle_pressure_force: the particle phase's face force from its pressure,
as v1912 forms it (interp(pPrime) snGrad(alpha)) or as the face difference of p_s
(tools/native/particlePressure, issue 40)."""

GRADIENT_SCHEMES: dict[str, str] = {"leastSquares": "leastSquares", "Gauss": "Gauss linear"}
"""Cell-gradient schemes (numerics.gradient) and their OpenFOAM entries."""
SN_GRAD_MODES = ("corrected", "uncorrected", "auto")
"""numerics.sn_grad: the non-orthogonal correction of face-normal gradients."""
ORTHOGONAL_DEG = 1.0
"""sn_grad 'auto' leaves out the correction below this non-orthogonality (deg)."""

CONVECTION_SCHEMES: dict[str, tuple[str, str]] = {
    "upwind": ("Gauss upwind", "Gauss upwind"),
    "limited": ("Gauss vanLeer", "Gauss limitedLinearV 1"),
}
"""Convection schemes of the solid fraction and of the phase momenta, (alpha, U):
'upwind' is first order (seed 002's numerics; numerical viscosity |U| h / 2);
'limited' is the TVD pair of OpenFOAM's twoPhaseEulerFoam fluidisedBed tutorial
(vanLeer for alpha, limitedLinearV 1 for U), second order where the field is smooth."""

LEVELS: dict[str, float] = {
    "smoke": 2.5,
    "coarse": 2.0,
    "medium": 2.0 ** -0.5 * 2.0,
    "fine": 1.0,
    "fine07": 2.0 ** -0.5,
    "fine05": 0.5,
    "fine035": 2.0 ** -1.5,
}
"""Resolution levels: cell size at the orifice in particle diameters, a ratio of
sqrt 2 from coarse (2 d) to fine035 (0.35 d); the structured mesher scales every
cell with it (hopperfoam.structured).  A cell smaller than a grain discretises the
continuum equations more finely; it is no claim about grains (whether the
equations describe the grains is a question of the solution's own lengths), and a
mesh study needs those levels to find the numerical limit (issue 26).  Before
issue 26 the levels below 1 d needed a switch, and before issue 16 the levels were
R/4 ... R/32."""
MIN_ORIFICE_CELLS = 4
"""Fewest cells across the orifice radius the quad mesher takes (3 left an
unassigned 'defaultFaces' patch at R = 6 mm, 2 d cells)."""
MIN_ORIFICE_GRAINS = 5.0
"""Narrowest orifice diameter, in grains: below about 5 d real silos clog
intermittently (arches; Zuriguel et al. 2005, To et al. 2001), so there is no
steady discharge for a continuum model to predict."""
MAX_ORIFICE_REGION_CELLS = 2.0e5
"""Most profile cells the orifice and the tube (uniform cells of h0) may take:
grains far smaller than the orifice make the mesher run out of memory."""
MIN_SILO_GRAINS = 20.0
"""Narrowest silo diameter, in grains, that a continuum (cells of 1 d, walls
several cells apart) can describe."""


@dataclass(frozen=True)
class Numerics:
    level: str = "fine"
    """Mesh resolution level, one of LEVELS (cell size at the orifice in particle
    diameters).  fine (1 d): the finest level a two-fluid model describes.  It is not
    mesh-converged: medium -> fine moves W by -2.0 % (90 deg), +1.2 % (60), -4.5 % (30)
    (validation/convergence/error_vs_runtime.md).  coarse or smoke for a quick look."""
    mesher: str = "structured"
    """Profile mesh: 'structured' (quad blocks whose every cell is the level's h times
    a level-independent function of position, so that each level refines every cell
    by the same ratio: the mesh study's mesher, issue 26; hopperfoam.structured) or
    'quads' (unstructured quad-dominant, Frontal-Delaunay + Blossom: its pattern
    changes with any parameter and moved W by up to 3 %; the 3D mesh uses it)."""
    particle_top: str = "open"
    """The silo top for the particle phase, one of PARTICLE_TOPS (the air's top is
    open either way): 'open' (outflow) or 'lid' (a slip wall).  Open: 0.4-0.8 % of
    the fill leaves in the first second at 1 d (the dilute surface's launched
    particles); the lid keeps them but crashed the 60 deg case twice.  Measured:
    validation/model/README.md#numerics-particle-top."""
    particle_outlet: str = "open"
    """The outlet for the particle phase, one of PARTICLE_OUTLETS: 'open' (the
    discharge) or 'shut' (a closed silo whose balanced fill takes the free-fall tube too: the
    bed at rest of the code verification, issue 40; validation/bed_at_rest.py)."""
    mesh_3d: bool = False
    """Full 3D mesh instead of the wedge: the quad profile outside a core radius 0.55 R
    revolved in four quarters, around a core paved with quads of the level's size (no
    cells on the axis; mesh.CORE_RADIUS_OVER_R).  For the infinitely deep plane wedge:
    half its depth in hex layers between two symmetry planes, the 3D check of the
    planar (one cell, empty) mesh."""
    growth: float = 1.08
    """Largest size ratio of neighbouring cells along a graded edge."""
    max_cell_over_Rs: float = 1 / 8
    """Largest cell size, in units of the silo radius, at the 1 d level (the
    structured mesher scales it with the level's h; the quad mesher does not)."""
    tube_cell_aspect: float = 1.0
    """Height over width of the free-fall tube's cells (structured mesher)."""
    profile_topology: str = "auto"
    """The structured profile's blocks, one of PROFILE_TOPOLOGIES: 'auto' (one 'column'
    block up to structured.COLUMN_MAX_ALPHA_DEG, the 'core' + 'band' above), or either
    at any angle: the mesh study of the seam between them (issue 41)."""
    max_cells: int = 1_000_000
    """The mesh budget: a scene whose mesh would have more cells is refused before it
    is built (mesh.check_budget).  The finest ladder rungs have 13k (wedge) to 0.3M
    (3D) cells; a million is days of a 2-core machine.  Raise it to build one anyway."""
    max_co: float = 0.3
    max_alpha_co: float = 0.3
    max_dt_s: float = 1.0e-3
    initial_dt_s: float = 1.0e-5
    """First time step (then adjusted to the Courant limits)."""
    face_momentum: bool | None = None
    """twoPhaseEulerFoam's faceMomentum (momentum at the faces, pUf) if true, the
    cell-centred momentum (pU) if false; None: the hopper shape's own
    (FACE_MOMENTUM_OF_SHAPE: faceMomentum for the cone, the cell-centred momentum for
    the plane wedge and the pyramid), which the Scene writes in: a Scene always holds
    the formulation it runs."""
    particle_pressure_force: str = "linearised"
    """The particle-pressure face force, one of PARTICLE_PRESSURE_FORCES: 'linearised'
    (v1912's interp(dp_s/dphi) snGrad(phi), several times the pressure drop on faces
    where p_f falls to zero within a cell) or 'consistent' (snGrad(p_s), the implicit
    Laplacian of the phi equation kept as a deferred correction).  Issue 40,
    validation/convergence/face_force.md."""
    n_outer: int = 2
    """PIMPLE outer correctors.  2, not 3: 38 % less CPU per cell-step with W within its
    error at 90 and 30 deg; 1 moves W by 4 % (validation/archive/profile.md)."""
    n_corr: int = 1
    n_alpha_subcycles: int = 2
    convection: str = "upwind"
    """Convection schemes, one of CONVECTION_SCHEMES."""
    gradient: str = "leastSquares"
    """Cell gradients, one of GRADIENT_SCHEMES: least squares (exact for a linear
    field on any mesh) or Gauss linear (face interpolation; the fluidisedBed
    tutorial's)."""
    sn_grad: str = "auto"
    """Face-normal gradients of the Laplacians, one of SN_GRAD_MODES: 'corrected'
    (the non-orthogonal correction), 'uncorrected', or 'auto': uncorrected where the
    mesh's largest non-orthogonality is below ORTHOGONAL_DEG, corrected elsewhere
    (on the flat silo W the same, 16-32 % less CPU per cell-step).  Measured:
    validation/cost/README.md#numerics-sn-grad."""
    theta_tolerance: float = 1e-10
    """Absolute tolerance of the Theta solve (the algebraic model's conduction
    filter, or the transport equation)."""
    theta_rel_tol: float = 0.0
    """Its relative tolerance (0: to the absolute one).  Not a free saving: 1e-8 with
    a relative 1 % saved 9 % of a step but let W drift up by 1.3 % over 1.5 s at 90
    deg (and 3.3 % of the fill left through the top, twice the default's; issue 29,
    validation/cost/levers29_parts.md)."""

    def __post_init__(self) -> None:
        if not self.max_cells > 0:
            raise SceneError(f"max_cells = {self.max_cells}: the mesh budget must be positive")
        if self.convection not in CONVECTION_SCHEMES:
            raise SceneError(f"convection = {self.convection!r}: choose one of "
                             f"{', '.join(CONVECTION_SCHEMES)}")
        if self.gradient not in GRADIENT_SCHEMES:
            raise SceneError(f"gradient = {self.gradient!r}: choose one of "
                             f"{', '.join(GRADIENT_SCHEMES)}")
        if self.sn_grad not in SN_GRAD_MODES:
            raise SceneError(f"sn_grad = {self.sn_grad!r}: choose one of "
                             f"{', '.join(SN_GRAD_MODES)}")
        if not (self.theta_tolerance > 0 and 0 <= self.theta_rel_tol < 1):
            raise SceneError(f"theta_tolerance = {self.theta_tolerance:g}, theta_rel_tol = "
                             f"{self.theta_rel_tol:g}: need a tolerance > 0 and a relative "
                             "one in [0, 1)")
        if self.level not in LEVELS:
            raise SceneError(
                f"level = {self.level!r}: choose one of {', '.join(LEVELS)}"
            )
        if self.particle_top not in PARTICLE_TOPS:
            raise SceneError(f"particle_top = {self.particle_top!r}: choose one of "
                             f"{', '.join(PARTICLE_TOPS)}")
        if self.particle_outlet not in PARTICLE_OUTLETS:
            raise SceneError(f"particle_outlet = {self.particle_outlet!r}: choose one of "
                             f"{', '.join(PARTICLE_OUTLETS)}")
        if self.profile_topology not in PROFILE_TOPOLOGIES:
            raise SceneError(f"profile_topology = {self.profile_topology!r}: choose one of "
                             f"{', '.join(PROFILE_TOPOLOGIES)}")
        if self.mesher not in MESHERS:
            raise SceneError(f"mesher = {self.mesher!r}: choose one of {', '.join(MESHERS)}")
        if not 1.0 < self.growth <= 1.3:
            raise SceneError(f"growth = {self.growth}: must be in (1, 1.3]")
        for name in ("max_cell_over_Rs", "tube_cell_aspect", "max_co", "max_alpha_co", "max_dt_s",
                     "initial_dt_s"):
            _positive(name, getattr(self, name))
        if self.initial_dt_s > self.max_dt_s:  # the solver would take no step it can keep
            raise SceneError(f"initial_dt_s = {self.initial_dt_s:g} s: must not exceed max_dt_s = "
                             f"{self.max_dt_s:g} s (the Courant limits shrink it from there; "
                             "the default 1e-5 s)")
        if not isinstance(self.face_momentum, (bool, type(None))):
            raise SceneError(f"face_momentum = {self.face_momentum!r}: must be true, false or "
                             "null (the hopper shape's own)")
        if self.particle_pressure_force not in PARTICLE_PRESSURE_FORCES:
            raise SceneError(f"particle_pressure_force = {self.particle_pressure_force!r}: "
                             f"choose one of {', '.join(PARTICLE_PRESSURE_FORCES)}")
        for name in ("n_outer", "n_corr", "n_alpha_subcycles"):
            v = getattr(self, name)
            if not (isinstance(v, int) and v >= 1):
                raise SceneError(f"{name} = {v!r}: must be an integer >= 1")

    @property
    def h0_over_d(self) -> float:
        """Cell size at the orifice in particle diameters."""
        return LEVELS[self.level]


@dataclass(frozen=True)
class RunControl:
    end_time_s: float = 4.0
    """Upper bound of simulated time; the run stops earlier once W is steady."""
    n_procs: int = 1
    """Cores for the solver (> 1: decomposePar, mpirun, reconstructPar of the last time)."""
    write_interval_s: float = 0.1
    """Field (and interval-mean) write interval: the profiles of a run are averaged
    over the intervals inside its steady window."""
    stop_when_steady: bool = True
    steady_min_window_s: float = 1.5
    """Shortest steady window that may stop the run.  1.5 s: shorter windows open
    before the slow start-up relaxation of W is over (issue 17, validation/
    performance.md: with 1.0 s, W at 40 deg moves by -1.1 %, 4.5 errors)."""
    steady_min_window_developed_s: float = 1.0
    """The same after a developed start (run.start_from): no start-up relaxation to
    outwait, so the window may be shorter.  1.0 s: the nine-angle sweep rerun that way
    has W within 1.5 errors of the baseline at every angle (validation/
    performance_sweep.md); 0.5 s is too short for the funnel flow at 60 deg, whose W
    swings by +-1 % with a period of about a second (from the coarse case: W60 -1.2 %,
    3.3 errors; validation/cost/performance.md, lever from_coarse)."""
    steady_window_taus: float = 10.0
    """The steady window must also span this many integrated correlation times of
    W(t), measured on the window (fine level, detrended: 46 ms at 10 deg, 68 at 30,
    116 at 60, 104 at 90, so within the 1.5 s floor today; 0 = off)."""
    steady_rel_err: float = 0.02
    """Stop once the uncertainty of W (batch means, autocorrelation-corrected) is
    below this fraction of W."""
    steady_drift_tol: float = 0.01
    """A trend whose drift across the window is below this fraction of W is negligible."""
    steady_short_window_s: float = 0.0
    """With a length > 0 (s), the run also stops on a window this long once W's error
    there is below steady_target_rel_err (0: off, the default: in a sweep 1.0 s
    stopped the 60 deg case on a window blind to its slow wander, W 1.9 % low with
    0.48 % claimed).  Measured: validation/cost/README.md#run-steady-short-window-s."""
    steady_target_rel_err: float = 0.005
    """The error of W that makes the short window enough (the answer's 0.5 % budget)."""
    write_closures: bool = False
    """Also write gs0, g0prime, pf and pfPrime of the particles
    (ChialvoSundaresanKineticTheory only; the box checks use them)."""
    fill: str = "balanced"
    """The initial fill, one of fill.FILLS: 'balanced' (phi(z) at rest in hydrostatic
    balance with the frictional pressure, phi_min at the surface: nothing erupts;
    hopperfoam.fill) or 'homogeneous' (granular.phi_0 throughout, the start before
    issue 26: its 16 kPa of frictional pressure threw 4.5-4.8 % of the fill out
    through the top)."""
    start_from: str = ""
    """A finished case of the same geometry (any level) whose fields start this run
    (mapFields, patches by name; the first written time of its steady window) instead
    of the homogeneous fill at rest: a developed start (issue 17: the fine 90 deg case
    from the coarse one's fields opens its steady window at 0.18 s instead of 1.2 s,
    W the same).  `hopperfoam all --force` sets it to the finished run it replaces
    (kept in ../previous/), unless --from-fill.  Empty: the fill."""
    start_from_other_model: bool = False
    """Allow run.start_from to name a case of other material or granular parameters.
    Off, because the flow keeps the other model's memory: the flat silo started from
    the fine case of a wall friction angle of 17.7 instead of 15.3 deg gave W = 135.5
    +- 0.1 g/s over its whole window, against 138.6 from the fill (issue 17,
    validation/cost/performance.md, lever model_change): its stagnant zone, shaped by
    the old friction, does not yield.  For measuring that memory, not for results."""
    crash_retries: int = 2
    """A solver crash (signal or error exit) restarts the run from its latest complete
    time directory, at most this often (0: a crash ends the run)."""
    retry_co_factor: float = 0.5
    """After a crash the Courant limits are multiplied by this ..."""
    retry_calm_s: float = 0.1
    """... until this much simulated time past the crash, then restored."""

    def __post_init__(self) -> None:
        for name in ("end_time_s", "write_interval_s", "steady_min_window_s",
                     "steady_min_window_developed_s", "steady_rel_err", "steady_drift_tol",
                     "steady_target_rel_err"):
            _positive(name, getattr(self, name))
        if self.end_time_s > MAX_END_TIME_S:
            raise SceneError(f"end_time_s = {self.end_time_s:g} s: beyond {MAX_END_TIME_S:g} s "
                             "(the default silo drains in about a minute; OpenFOAM cannot read a "
                             "time near 1e308): choose a shorter end time")
        if self.write_interval_s > self.end_time_s:
            raise SceneError(f"write_interval_s = {self.write_interval_s:g} s is longer than "
                             f"end_time_s = {self.end_time_s:g} s: the run would write no time "
                             "directory (no profiles, nothing to resume or reconstruct from); "
                             "choose write_interval_s <= end_time_s")
        if not self.steady_short_window_s >= 0:
            raise SceneError(f"steady_short_window_s = {self.steady_short_window_s!r}: must be "
                             ">= 0 (0 switches the shorter stop off)")
        if not self.steady_window_taus >= 0:
            raise SceneError(f"steady_window_taus = {self.steady_window_taus!r}: must be >= 0 "
                             "(0 switches the correlation-time rule off)")
        if self.fill not in ("balanced", "homogeneous"):
            raise SceneError(f"fill = {self.fill!r}: choose 'balanced' (at rest, in balance) or "
                             "'homogeneous' (granular.phi_0 throughout)")
        if not (isinstance(self.n_procs, int) and self.n_procs >= 1):
            raise SceneError(f"n_procs = {self.n_procs!r}: must be an integer >= 1")
        if not (isinstance(self.crash_retries, int) and self.crash_retries >= 0):
            raise SceneError(f"crash_retries = {self.crash_retries!r}: must be an integer >= 0")
        if not 0.0 < self.retry_co_factor < 1.0:
            raise SceneError(f"retry_co_factor = {self.retry_co_factor}: must be in (0, 1)")
        _positive("retry_calm_s", self.retry_calm_s)

    @property
    def min_window_s(self) -> float:
        """The shortest steady window of this run: after the fill or a developed start."""
        return self.steady_min_window_developed_s if self.start_from else self.steady_min_window_s

    @property
    def stop_rule(self) -> StopRule:
        """This run's stop (hopperfoam.analysis.stop_window)."""
        from .analysis import StopRule  # (numpy and scipy: not for every scene import)

        short = self.steady_short_window_s
        return StopRule(self.min_window_s, self.steady_rel_err,
                        min(short, self.min_window_s) if short > 0 else self.min_window_s,
                        self.steady_target_rel_err, self.steady_drift_tol,
                        self.steady_window_taus)


GROUPS: dict[str, type] = {"geometry": Geometry, "material": Material, "granular": Granular,
                           "numerics": Numerics, "run": RunControl}
"""The scene's groups (its fields) and their dataclasses."""


def case_name(alpha_deg: float, level: str, R_m: float | None = None, mesh: str = "",
              label: str = "") -> str:
    """The one format of a case folder's name: ``alpha<deg>[_R<mm>mm]_<level>``, then
    what else changes the mesh (``_3d``, the revolved mesh; ``_quads``, the quad
    mesher on a wedge), so a 3D and a wedge sweep in one folder do not share
    folders, then a study's label of the variant (``_Fr0_0.1``, a calibration's
    values; ``_phi0_062``, a stiff case).  Identity is scene.json's; the name is
    for people."""
    radius = f"_R{R_m * 1e3:g}mm" if R_m is not None else ""
    return (f"alpha{alpha_deg:g}{radius}_{level}" + (f"_{mesh}" if mesh else "")
            + (f"_{label}" if label else ""))


@dataclass(frozen=True)
class Scene:
    geometry: Geometry = field(default_factory=Geometry)
    material: Material = field(default_factory=Material)
    granular: Granular = field(default_factory=Granular)
    numerics: Numerics = field(default_factory=Numerics)
    run: RunControl = field(default_factory=RunControl)

    def __post_init__(self) -> None:
        d, g = self.material.d_p_m, self.geometry
        if self.numerics.face_momentum is None:  # the shape's formulation, written in
            object.__setattr__(self, "numerics", dataclasses.replace(
                self.numerics, face_momentum=FACE_MOMENTUM_OF_SHAPE[g.shape]))
        n = self.numerics
        if g.shape == "cone" and n.mesh_3d and n.mesher != "quads":
            raise SceneError("mesh_3d = true needs mesher = 'quads' (the 3D mesh revolves the "
                             "quad profile): add --set numerics.mesher=quads (case and all: "
                             "--3d sets both)")
        if g.shape != "cone" and n.mesher != "structured":
            raise SceneError(f"geometry.shape = {g.shape!r} is meshed by the structured mesher "
                             "only: leave out --3d and --mesher quads (a plane wedge's 3D "
                             "forms: --set geometry.front_back_walls=true, or --set "
                             "numerics.mesh_3d=true for the infinitely deep one in 3D)")
        if n.mesh_3d and (g.shape == "pyramid" or g.front_back_walls):
            raise SceneError("numerics.mesh_3d = true: a pyramid and a walled plane wedge are "
                             "3D already; leave it out")
        if g.shape == "pyramid" and 2.0 * g.R_y < MIN_ORIFICE_GRAINS * d:
            raise SceneError(f"geometry.R_y_m = {g.R_y:g} m: the orifice's y side is narrower than "
                             f"{MIN_ORIFICE_GRAINS:g} grains; make it longer")
        if 2.0 * g.R_m < MIN_ORIFICE_GRAINS * d:
            raise SceneError(
                f"geometry.R_m = {g.R_m:g} m: the orifice (D = 2R = {2 * g.R_m / d:.3g} grains of "
                f"d_p = {d:g} m) is narrower than {MIN_ORIFICE_GRAINS:g} grains, where real silos "
                "clog (arches form) and a continuum of a few grains is not one; use R_m >= "
                f"{MIN_ORIFICE_GRAINS * d / 2:g} m, or smaller grains (material.d_p_m)")
        if 2.0 * g.Rs_m < MIN_SILO_GRAINS * d:
            raise SceneError(
                f"geometry.Rs_m = {g.Rs_m:g} m: the silo is only {2 * g.Rs_m / d:.3g} grains of "
                f"d_p = {d:g} m wide; a continuum model needs grains small against the silo "
                f"(at least {MIN_SILO_GRAINS:g} across): use a larger silo or smaller grains")
        tube_cells = (g.tube_length_m / self.h0_m + g.R_m / self.h0_m) * (g.R_m / self.h0_m)
        if tube_cells > MAX_ORIFICE_REGION_CELLS:
            raise SceneError(
                f"cells of {self.h0_m:.3g} m ({self.numerics.h0_over_d:g} d of d_p = {d:g} m) on "
                f"an orifice of R_m = {g.R_m:g} m would take about {tube_cells:.2g} cells in the "
                f"orifice and the free-fall tube alone, beyond the {MAX_ORIFICE_REGION_CELLS:.0e} "
                "this tool meshes: use larger grains, a smaller orifice or a coarser level")
        cells = self.geometry.R_m / self.h0_m
        if cells < MIN_ORIFICE_CELLS - 1e-9:
            raise SceneError(
                f"level = {self.numerics.level!r} puts cells of {self.h0_m * 1e3:g} mm "
                f"({self.numerics.h0_over_d:g} d) on an orifice of radius R_m = {self.geometry.R_m} "
                f"m: {cells:.2g} cells across the radius, the mesher needs at least "
                f"{MIN_ORIFICE_CELLS}; choose a finer level or a larger orifice")

    @property
    def h0_m(self) -> float:
        """Cell size at the orifice (and along the free-fall tube)."""
        return self.numerics.h0_over_d * self.material.d_p_m

    @property
    def name(self) -> str:
        return self.case_name(with_radius=True)

    def case_name(self, with_radius: bool = False, label: str = "") -> str:
        """This scene's case folder name (:func:`case_name`)."""
        g, n = self.geometry, self.numerics
        mesh = "3d" if n.mesh_3d else ("quads" if n.mesher != Numerics().mesher else "")
        if g.shape != Geometry().shape:  # the shape first: alpha30_R10mm_fine_wedge_walls
            mesh = "_".join(filter(None, [g.shape, "walls" if g.front_back_walls else "", mesh]))
        return case_name(g.alpha_deg, n.level, g.R_m if with_radius else None, mesh, label)

    def to_dict(self) -> dict:
        return dataclasses.asdict(self)

    @classmethod
    def from_dict(cls, data: dict) -> "Scene":
        """A scene record (scene.json); a field it lacks takes the value it had when the
        record was written (RECORD_DEFAULTS), else today's default."""
        data = {g: ({**RECORD_DEFAULTS.get(g, {}), **v} if isinstance(v, dict) else v)
                for g, v in data.items()}
        unknown = [k for k in data if k not in GROUPS]
        if unknown:  # a misspelt group would otherwise be ignored (issue 42)
            raise SceneError("; ".join(
                f"{k}: no such group{closest(k, GROUPS)}" for k in unknown)
                + f" (groups: {', '.join(GROUPS)})")
        parts = {}
        for f in dataclasses.fields(cls):
            sub_cls = GROUPS[f.name]
            parts[f.name] = sub_cls(**typed_values(f.name, sub_cls, data.get(f.name, {})))
        return cls(**parts)

    def with_overrides(self, **groups: dict) -> "Scene":
        """A copy with some fields replaced, e.g. ``geometry={"alpha_deg": 30}``.  A new
        geometry.shape takes its own momentum formulation (numerics.face_momentum)
        unless ``numerics`` sets one too."""
        new_shape = groups.get("geometry", {}).get("shape", self.geometry.shape)
        if new_shape != self.geometry.shape and "face_momentum" not in groups.get("numerics", {}):
            groups = {**groups, "numerics": {**groups.get("numerics", {}), "face_momentum": None}}
        parts = {
            f.name: dataclasses.replace(
                getattr(self, f.name),
                **typed_values(f.name, type(getattr(self, f.name)), groups.get(f.name, {})))
            for f in dataclasses.fields(self)
        }
        return Scene(**parts)


_TRUE, _FALSE = {"true", "yes", "on"}, {"false", "no", "off"}
_EXPECTED = {"bool": "true or false", "int": "an integer", "float": "a number",
             "str": "a text"}


def typed_values(group: str, cls: type, values: dict) -> dict:
    """``values`` (field name -> value) checked against the fields ``cls`` declares
    and converted to their types ('no' -> False for a flag, 1 -> 1.0 for a number);
    a SceneError names the field and what it takes."""
    if not isinstance(values, dict):
        raise SceneError(f"{group}: expected a table of fields, got {values!r}")
    declared = {f.name: f for f in dataclasses.fields(cls)}
    out = {}
    for name, value in values.items():
        if name not in declared:
            raise SceneError(f"{group}.{name}: no such field{closest(name, declared)}; "
                             f"fields: {', '.join(declared)}")
        out[name] = _typed(f"{group}.{name}", str(declared[name].type), value)
    return out


def _typed(name: str, annotation: str, value):
    optional = annotation.replace(" ", "").endswith("|None")
    base = annotation.replace(" ", "").removesuffix("|None")
    if value is None and optional:
        return None
    if base == "bool":
        if isinstance(value, bool):
            return value
        if isinstance(value, str) and value.lower() in _TRUE | _FALSE:
            return value.lower() in _TRUE
        if isinstance(value, int) and value in (0, 1):  # --set x=0 parses as a number
            return bool(value)
    elif base == "int":
        if isinstance(value, int) and not isinstance(value, bool):
            return value
    elif base == "float":
        if isinstance(value, (int, float)) and not isinstance(value, bool):
            if not math.isfinite(value):  # NaN passes a "< 0" check; inf is stored as null
                raise SceneError(f"{name} = {value!r}: must be a finite number")
            return float(value)
    elif base == "str":
        if isinstance(value, str):
            return value
    else:
        return value  # other declared types check themselves
    raise SceneError(f"{name} = {value!r}: expected {_EXPECTED[base]}"
                     f"{' or null' if optional else ''}")


def closest(name: str, names) -> str:
    """', did you mean X?' for the declared name nearest a misspelt one ('' if none is
    near)."""
    import difflib

    near = difflib.get_close_matches(name, list(names), n=1)
    return f", did you mean {near[0]!r}?" if near else ""


def load_parameter_set(path: Path | str | None) -> dict[str, dict]:
    """The overrides of a named parameter set, a calibration TOML's [granular]
    table ({} for None), checked against the scene's fields."""
    from .records import read_toml

    if path is None:
        return {}
    path = Path(path)
    if not path.exists():
        raise SceneError(f"--calibration {path}: no such file (run `hopperfoam calibrate`, "
                         "or leave --calibration out for the defaults)")
    data = read_toml(path, "--calibration")
    granular = data.get("granular", {})
    if not isinstance(granular, dict):
        raise SceneError(f"{path}: [granular] must be a table of fields")
    if not granular and not data.get("calibration") and not data.get("rejected"):
        raise SceneError(f"{path}: no [granular] table (the calibrated parameters), only "
                         f"{', '.join(f'[{k}]' for k in data) or 'nothing'}: not a calibration "
                         "file (make one with `hopperfoam calibrate`, or leave --calibration out)")
    unknown = sorted(set(granular) - {f.name for f in dataclasses.fields(Granular)})
    if unknown:
        raise SceneError(f"{path}: [granular] has unknown fields {', '.join(unknown)}")
    return {"granular": dict(granular)} if granular else {}


def compose(parameter_set: dict[str, dict] | None = None, parameter_set_name: str = "",
            options: dict[str, dict] | None = None, sets: dict[str, dict] | None = None
            ) -> tuple[Scene, dict[str, dict]]:
    """The one layering of a scene, for the Python API and the CLI alike: the
    defaults of this module, then a named parameter set (a calibration), then
    the options (the CLI's --alpha, --level, ...), then the --set overrides, a
    later layer winning.  Returns the scene and, for every field, its value and
    its source ('default', 'parameter set <name>', 'option' or '--set')."""
    source: dict[str, str] = {}
    for name, layer in ((f"parameter set {parameter_set_name}", parameter_set),
                        ("option", options), ("--set", sets)):
        for group, values in (layer or {}).items():
            source.update({f"{group}.{field_name}": name for field_name in values})
    scene = Scene().with_overrides(**merged(parameter_set or {}, options or {}, sets or {}))
    start = scene.run.start_from
    if start and not Path(start).is_absolute():  # given here, read from any folder later
        scene = scene.with_overrides(run={"start_from": str(Path(start).resolve())})
    table = {}
    for part_field in dataclasses.fields(scene):
        part = getattr(scene, part_field.name)
        for f in dataclasses.fields(part):
            key = f"{part_field.name}.{f.name}"
            table[key] = {"value": getattr(part, f.name), "source": source.get(key, "default")}
    return scene, table


@dataclass(frozen=True)
class Layers:
    """What goes over the defaults, in :func:`compose`'s order: a named parameter
    set, the options, the --set overrides.  A sweep holds one and composes each
    case's scene from it with that case's own options (angle, orifice radius)."""

    parameter_set: dict[str, dict] = field(default_factory=dict)
    parameter_set_name: str = ""
    options: dict[str, dict] = field(default_factory=dict)
    sets: dict[str, dict] = field(default_factory=dict)

    def compose(self, **options: dict) -> tuple[Scene, dict[str, dict]]:
        """The scene of these layers with ``options`` (GROUP={FIELD: VALUE}) added
        to the options layer, and each field's value and source."""
        return compose(self.parameter_set, self.parameter_set_name,
                       merged(self.options, options), self.sets)


def merged(*layers: dict[str, dict]) -> dict[str, dict]:
    """The fields of ``layers`` ({GROUP: {FIELD: VALUE}} each) in one layer, a later
    layer winning; the layers themselves are left as they are."""
    out: dict[str, dict] = {}
    for layer in layers:
        for group, values in (layer or {}).items():
            out.setdefault(group, {}).update(values)
    return out


def parse_sets(items: list[str]) -> dict[str, dict]:
    """``GROUP.FIELD=VALUE`` texts (the CLI's --set) as {GROUP: {FIELD: VALUE}},
    each VALUE read as JSON where it is (0.1, true, null), else as text."""
    import json

    groups = {name: [f.name for f in dataclasses.fields(cls)] for name, cls in GROUPS.items()}
    sets: dict[str, dict] = {}
    for item in items:
        key, sep, text = item.partition("=")
        key, text = key.strip(), text.strip()  # "run.end_time_s = 0.3" as a user may type it
        group, _, name = key.partition(".")
        if not sep or not name or group not in groups:
            raise SceneError(f"--set {item!r}: expected GROUP.FIELD=VALUE, GROUP one of "
                             f"{', '.join(groups)}")
        if name not in groups[group]:
            raise SceneError(f"--set {item!r}: {group} has no field {name!r}"
                             f"{closest(name, groups[group])}; "
                             f"fields: {', '.join(groups[group])}")
        try:
            value = json.loads(text)
        except json.JSONDecodeError:
            value = text
        sets.setdefault(group, {})[name] = value
    return sets


def layers_line(parameters: dict[str, dict]) -> str:
    """Which layers made a scene, from compose's table: 'defaults (...) + parameter
    set X (1 field) + option (2 fields) + --set (1 field)'."""
    counts: dict[str, int] = {}
    for entry in parameters.values():
        if entry["source"] != "default":
            counts[entry["source"]] = counts.get(entry["source"], 0) + 1
    return " + ".join(["defaults (tools/hopperfoam/scene.py)",
                       *(f"{name} ({n} field{'s' if n > 1 else ''})" for name, n in counts.items())])


def six_digits(values: dict) -> dict:
    """Numbers to 6 significant digits, the way a run's name and the drivers' former
    --set texts held them: a finished run is reused only where its scene is the same
    to the last digit, so a driver that names runs by their values rounds them so."""
    return {k: float(format(v, ".6g")) if isinstance(v, float) else v for k, v in values.items()}

// SPDX-License-Identifier: GPL-3.0-or-later
// Copyright (C) 2026 the hopperfoam authors; links OpenFOAM (GPL-3.0), written from the equations.
/*---------------------------------------------------------------------------*\
  hopperfoam: kinetic theory of granular flow with Chialvo and Sundaresan's
  effective restitution in the collisional dissipation only (Phys. Fluids 25,
  070603, 2013; seed 002 Eq. 8):

      e_eff = e - 1.5 mu exp(-3 mu)          (mu: interparticle friction)

  The granular pressure, the shear and bulk viscosities, the conductivity
  and the production by compression keep the normal restitution e; only the
  dissipation rate

      gamma = 12 (1 - e_eff^2) g0 rho alpha^2 Theta^1.5 / (d sqrt(pi))

  uses e_eff.  (v1912's kineticTheory has one e for all of them: putting
  e_eff there also lowers the pressure and the viscosities.)

  Granular temperature: algebraic (equilibrium on: production by shear and
  compression = dissipation, the local-equilibrium form seed 002 uses), or
  transported (equilibrium off), the fluctuation-energy balance per unit
  volume (Gidaspow 1994, ch. 9; Lun et al. 1984):

      3/2 [d(alpha rho Theta)/dt + div(alpha rho U Theta)]
          = div(kappa grad Theta) + tau_k:grad U - p_s tr(D) - gamma - 3 K_d Theta,

      tau_k:grad U = rho (2 nu_k D':D' + lambda tr(D)^2),   p_s = PsCoeff Theta,
      gamma        = 12 (1 - e_eff^2) g0 rho alpha^2 Theta^1.5/(d sqrt(pi)),

  with nu_k the kinetic-collisional viscosity (the frictional work is
  dissipated in contacts and does not feed Theta), K_d the gas-particle drag
  coefficient (the drag's damping of the fluctuations) and the wall flux of
  the JohnsonJacksonWallTheta condition.  A zero Theta field is started from
  the algebraic balance (Theta = 0 is a fixed point: nu_k, kappa ~ sqrt(Theta)).
  Production is explicit, compression SuSp, dissipation and drag implicit.  Sub-models are v1912's run-time selected ones
  (viscosityModel, conductivityModel, radialModel, granularPressureModel,
  frictionalStressModel), so the project's ChialvoSundaresan radial model and
  JohnsonJacksonFrPhi frictional stress plug in by name.

  Dictionary (RAS { RASModel ChialvoSundaresanKineticTheory;
                    ChialvoSundaresanKineticTheoryCoeffs { ... } }):
      equilibrium      on;       // required
      e                0.97;     // normal restitution e_n
      muParticle       0.577;    // mu in e_eff (seed 002: tan 30 deg)
      alphaMax, alphaMinFriction, residualAlpha, maxNut  as kineticTheory
      meanFreePathMax  0.01;     // m, L below; 0 or absent: unlimited (v1912)
      conduction       off;      // on: spread the algebraic Theta over the
                                 // conduction length (below)
      inertialNumberPressure frictional; // or total: the mu(I) frictional
                                 // viscosity takes I = gammaDot d/sqrt(p/rho)
                                 // with p = p_f + p_k (needs JohnsonJacksonFrPhi
                                 // with viscosity muI); frictional: p = p_f
      wallViscosity    face;     // or cell: wall faces take the wall cell's
                                 // nut and nuFric (below)
      frictionalStrainRate shear; // or SrivastavaSundaresan: mu p_f/rho over
                                 // sqrt(gammaDot^2 + Theta/d^2) in the frictional
                                 // viscosity (Srivastava & Sundaresan 2003, as
                                 // MFiX; equilibrium off only, as MFiX)

      fluidity         off;      // on: the frictional viscosity from the
      fluidityA        0.48;     // nonlocal granular fluidity (below)
      fluidityRelax    0.3;      // under-relaxation of each fluidity solve
  Nonlocal granular fluidity (Kamrin & Koval 2012; Henann & Kamrin 2013, PNAS
  110, 6730).  The fluidity g = gammaDot/mu obeys
      laplacian(g) = (g - g_loc)/xi^2,   xi = A d/sqrt|mu - mu_s|,
      g_loc = c (mu - mu_s)/mu for mu > mu_s, else 0,   c = sqrt(p_I/rho)/(b d),
  the local limit of which is JohnsonJacksonFrPhi's mu = mu_s + b I (mu_s,
  b = muISlope read from it; p_I as inertialNumberPressure), and the frictional
  viscosity is nu_f = (p_f/rho)/g, so that the frictional stress is
  p_f gammaDot/g = mu p_f.  With mu = gammaDot/g, g_loc = c (1 - mu_s g/gammaDot)
  is linear in g: the source is implicit with gammaDot frozen (the flowing side
  mu > mu_s chosen from the last g), and 1/xi^2 = |mu - mu_s|/(A d)^2 enters, so
  xi needs no bound at mu = mu_s.  Each solve is under-relaxed, g = g_old +
  fluidityRelax (g_solved - g_old): with mu and the flowing side taken from the
  last g, the plain iteration flips cells between the two sides and has no
  fixed point (a sheared column with one fast cell; 0.3 converges it).  g is floored at (p_f/rho)/maxNut (the
  viscosity cap).  Where p_f = 0 there is no frictional stress: the fluidity is
  not coupled across the faces of those cells (no flux between the dense and
  the dilute material) and decays to 0 there.  Every non-constraint boundary
  has zero normal gradient of g (Henann & Kamrin's condition).  A: 0.48, their
  value for glass beads.  Needs a solver entry for fluidity.* in fvSolution.
  Wall viscosity.  On a wall face the frictional viscosity mu p_f/|dU/dn|
  takes the face's strain rate, (u_c - u_s) deltaCoeffs: it depends on the
  slip the wall condition produces from it, and runs to maxNut as the slip
  takes up the cell's velocity.  With wallViscosity cell the wall faces take
  the wall cell's viscosity, so the Johnson-Jackson slip and the momentum
  equation transmit the wall traction with the viscosity of the material
  beside the wall.
      writeDiagnostics off;      // on: also write gs0, g0prime, pf, pfPrime

  The dilute limit.  The kinetic (streaming) transport of the theory is a
  mean free path l = d/(6 sqrt2 alpha g0) times the fluctuation speed; its
  alpha-independent part (Gidaspow's 10 sqrt(pi)/(96 (1 + e) g0) d sqrt(Theta)
  in nu, Lun's sqrt(pi)/(3 (3 - e)) in the algebraic temperature balance)
  keeps the viscosity finite as alpha -> 0, so nu/alpha and the algebraic
  Theta (production ~ nu gammaDot^2, dissipation ~ alpha^2 Theta^1.5) grow
  without bound in near-empty cells.  Chapman-Enskog holds only where l is
  small against the length L over which the mean flow changes; with
  meanFreePathMax = L > 0 the mean free path of those terms is limited,
  l_eff = l L/(l + L), i.e. they are multiplied by

      f_l = 1/(1 + d/(6 sqrt2 alpha g0 L)),

  1 in the dense flow (f_l > 0.99 for alpha > 0.12 with L = 10 d) and
  proportional to alpha in the dilute limit, so nu/alpha and Theta stay
  finite there.  Needs viscosityModel Gidaspow (its dilute term is the one
  subtracted).  pf.particles (the frictional pressure) is always kept, for
  the Johnson-Jackson wall friction.

  Conduction.  The algebraic temperature drops the conduction of the Theta
  equation, so Theta follows the local strain rate: Theta ~ d^2 gammaDot^2,
  and at the orifice edge, where gammaDot ~ v/h, it grows as the cells
  shrink.  With conduction on, the steady, convection-free Theta equation
  0 = div(kappa grad Theta) + P(Theta) - gamma(Theta) is solved linearised
  about the algebraic value Theta_a (P = gamma there; P ~ sqrt(Theta),
  gamma ~ Theta^1.5, so d(gamma - P)/dTheta = gamma/Theta = K4 alpha^2
  sqrt(Theta)):

      K4 alpha^2 Theta - div((kappa/sqrt(Theta)) grad Theta) = K4 alpha^2 Theta_a,

  a Helmholtz filter of Theta_a over the conduction length
  l_c = sqrt(kappa/(K4 alpha^2 sqrt(Theta))), about 1.4 d in a dense bed
  (Gidaspow's kappa; independent of Theta).  Its kinetic, alpha-independent
  term carries the mean-free-path factor f_l as the viscosity does.  Needs
  conductivityModel Gidaspow and a solver entry for Theta.* in fvSolution.
\*---------------------------------------------------------------------------*/

#ifndef hopperfoamChialvoSundaresanKineticTheory_H
#define hopperfoamChialvoSundaresanKineticTheory_H

#include "RASModel.H"
#include "eddyViscosity.H"
#include "phaseCompressibleTurbulenceModel.H"
#include "EddyDiffusivity.H"
#include "phaseModel.H"
#include "viscosityModel.H"
#include "conductivityModel.H"
#include "radialModel.H"
#include "granularPressureModel.H"
#include "frictionalStressModel.H"
#include "particlePressureSource.H"

namespace Foam
{
namespace kineticTheoryModels
{
namespace frictionalStressModels
{
    class JohnsonJacksonFrPhi;
}
}

namespace RASModels
{

class ChialvoSundaresanKineticTheory
:
    public eddyViscosity
    <
        RASModel<EddyDiffusivity<phaseCompressibleTurbulenceModel>>
    >,
    public hopperfoam::particlePressureSource
{
    const phaseModel& phase_;

    autoPtr<kineticTheoryModels::viscosityModel> viscosityModel_;
    autoPtr<kineticTheoryModels::conductivityModel> conductivityModel_;
    autoPtr<kineticTheoryModels::radialModel> radialModel_;
    autoPtr<kineticTheoryModels::granularPressureModel> granularPressureModel_;
    autoPtr<kineticTheoryModels::frictionalStressModel> frictionalStressModel_;

    //- Normal restitution (pressure, viscosities, conductivity)
    dimensionedScalar e_;
    //- Interparticle friction coefficient of e_eff
    dimensionedScalar muParticle_;
    //- e_eff, in the dissipation only
    dimensionedScalar eDissipation_;
    dimensionedScalar alphaMax_;
    dimensionedScalar alphaMinFriction_;
    dimensionedScalar residualAlpha_;
    dimensionedScalar maxNut_;
    //- Largest mean free path of the kinetic transport [m] (0: unlimited)
    dimensionedScalar meanFreePathMax_;
    //- Spread the algebraic Theta over the conduction length
    Switch conduction_;
    //- The inertial number of mu(I) from p_f + p_k (true) or p_f (false)
    bool inertialTotal_;
    //- Wall faces take the wall cell's viscosity (true) or their own (false)
    bool wallViscosityCell_;
    //- Theta transported (equilibrium off) instead of algebraic
    bool transport_;
    //- Srivastava-Sundaresan strain rate sqrt(gammaDot^2 + Theta/d^2) in nu_f
    bool srivastavaSundaresan_;
    //- Nonlocal granular fluidity in the frictional viscosity
    bool fluidity_;
    //- Its nonlocal amplitude A (xi = A d/sqrt|mu - mu_s|)
    scalar fluidityA_;
    //- Under-relaxation of each fluidity solve
    scalar fluidityRelax_;
    //- conductivityModel is Gidaspow's (whose dilute term f_l limits)
    bool gidaspowConductivity_;
    Switch writeDiagnostics_;

    volScalarField Theta_;
    volScalarField lambda_;
    volScalarField gs0_;
    volScalarField kappa_;
    volScalarField nuFric_;
    //- Frictional pressure (kept for the wall friction; written with diagnostics)
    volScalarField pf_;
    //- The granular fluidity g = gammaDot/mu [1/s] (fluidity on only)
    autoPtr<volScalarField> g_;
    // diagnostics (written only with writeDiagnostics on)
    volScalarField g0prime_;
    volScalarField pfPrime_;

    //- The kinetic-collisional shear viscosity at Theta (dilute term limited)
    tmp<volScalarField> nuKinetic
    (
        const volScalarField& alpha,
        const volScalarField& rho,
        const volScalarField& da,
        const volScalarField& fl
    ) const;

    //- The bulk viscosity lambda at Theta
    tmp<volScalarField> lambdaKinetic
    (
        const volScalarField& alpha,
        const volScalarField& da
    ) const;

    //- Solve the fluctuation-energy balance for Theta_ (equilibrium off)
    void solveTheta
    (
        const volScalarField& alpha,
        const volScalarField& rho,
        const volScalarField& da,
        const volScalarField& fl,
        const volSymmTensorField& D,
        const volScalarField& trD,
        const volScalarField& kappaByRootTheta,
        const volScalarField& K4
    );

    //- Solve the nonlocal fluidity equation for g_ and return the frictional
    //  viscosity p_f/(rho g) (fluidity on)
    tmp<volScalarField> fluidityViscosity
    (
        const volScalarField& rho,
        const volScalarField& da,
        const volScalarField& pI,
        const volScalarField& gammaDot
    );
    //- f_l, the dilute limiter of the kinetic transport (1 when unlimited)
    tmp<volScalarField> meanFreePathFactor
    (
        const volScalarField& alpha,
        const volScalarField& da
    ) const;

    void readCoeffs();
    volScalarField diagnostic(const word& name, const dimensionSet& dims) const;

    //- The frictional model where it is JohnsonJacksonFrPhi with the mu(I)
    //  viscosity (what the total inertial pressure and the fluidity need), else null
    const kineticTheoryModels::frictionalStressModels::JohnsonJacksonFrPhi*
    muIFriction() const;

    void correctNut() {}

    ChialvoSundaresanKineticTheory(const ChialvoSundaresanKineticTheory&) = delete;
    void operator=(const ChialvoSundaresanKineticTheory&) = delete;

public:

    TypeName("ChialvoSundaresanKineticTheory");

    ChialvoSundaresanKineticTheory
    (
        const volScalarField& alpha,
        const volScalarField& rho,
        const volVectorField& U,
        const surfaceScalarField& alphaRhoPhi,
        const surfaceScalarField& phi,
        const phaseModel& transport,
        const word& propertiesName = turbulenceModel::propertiesName,
        const word& type = typeName
    );

    virtual ~ChialvoSundaresanKineticTheory() = default;

    //- e - 1.5 mu exp(-3 mu)
    static scalar effectiveRestitution(scalar e, scalar mu);

    virtual bool read();

    virtual tmp<volScalarField> nuEff() const
    {
        return this->nut();
    }

    virtual tmp<scalarField> nuEff(const label patchi) const
    {
        return this->nut(patchi);
    }

    virtual tmp<volScalarField> k() const;
    virtual tmp<volScalarField> epsilon() const;
    virtual tmp<volSymmTensorField> R() const;
    virtual tmp<volScalarField> pPrime() const;
    virtual tmp<surfaceScalarField> pPrimef() const;
    //- p_s = PsCoeff(alpha) Theta + p_f(alpha), the pressure pPrime
    //  differentiates (the consistent face force, particlePressureForce.H)
    virtual tmp<volScalarField> particlePressure() const;
    virtual bool writesDiagnostics() const
    {
        return writeDiagnostics_;
    }
    virtual tmp<volSymmTensorField> devRhoReff() const;
    virtual tmp<fvVectorMatrix> divDevRhoReff(volVectorField& U) const;
    virtual void correct();
};

} // End namespace RASModels
} // End namespace Foam

#endif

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

  Granular temperature: algebraic only (production by shear and compression
  = dissipation, the local-equilibrium form seed 002 uses); equilibrium off
  is refused with a message.  Sub-models are v1912's run-time selected ones
  (viscosityModel, conductivityModel, radialModel, granularPressureModel,
  frictionalStressModel), so the project's ChialvoSundaresan radial model and
  JohnsonJacksonFrPhi frictional stress plug in by name.

  Dictionary (RAS { RASModel ChialvoSundaresanKineticTheory;
                    ChialvoSundaresanKineticTheoryCoeffs { ... } }):
      equilibrium      on;       // required
      e                0.97;     // normal restitution e_n
      muParticle       0.577;    // mu in e_eff (seed 002: tan 30 deg)
      alphaMax, alphaMinFriction, residualAlpha, maxNut  as kineticTheory
      writeDiagnostics off;      // on: also write gs0, g0prime, pf, pfPrime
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

namespace Foam
{
namespace RASModels
{

class ChialvoSundaresanKineticTheory
:
    public eddyViscosity
    <
        RASModel<EddyDiffusivity<phaseCompressibleTurbulenceModel>>
    >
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
    Switch writeDiagnostics_;

    volScalarField Theta_;
    volScalarField lambda_;
    volScalarField gs0_;
    volScalarField kappa_;
    volScalarField nuFric_;
    // diagnostics (written only with writeDiagnostics on)
    volScalarField g0prime_;
    volScalarField pf_;
    volScalarField pfPrime_;

    void readCoeffs();
    volScalarField diagnostic(const word& name, const dimensionSet& dims) const;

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
    virtual tmp<volSymmTensorField> devRhoReff() const;
    virtual tmp<fvVectorMatrix> divDevRhoReff(volVectorField& U) const;
    virtual void correct();
};

} // End namespace RASModels
} // End namespace Foam

#endif

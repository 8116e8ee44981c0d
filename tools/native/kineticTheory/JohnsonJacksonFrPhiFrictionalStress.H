/*---------------------------------------------------------------------------*\
  hopperfoam: Johnson-Jackson frictional pressure with Fr proportional to the
  solid fraction (seed 002, Eq. 9), and a frictional viscosity that divides by
  the strain rate.

      p_f   = Fr0 phi (phi - phi_min)^eta / (phi_max - phi)^p,   phi > phi_min
      p_f   = 0,                                                 phi <= phi_min

  Within alphaDeltaMin of phi_max the power law is replaced by its tangent at
  phi* = phi_max - alphaDeltaMin, so p_f and dp_f/dphi stay finite and
  continuous, and frictionalPressurePrime is the exact derivative of the
  pressure that frictionalPressure returns (v1912's JohnsonJackson clips the
  denominator but keeps the unclipped derivative).

  Frictional kinematic viscosity, strain rate gammaDot = sqrt(2 D':D')
  (gammaDot = du/dy in simple shear u = (gammaDot y, 0, 0)):

      viscosity Schaeffer:  nu_f = sin(phi_f) (p_f/rho) / gammaDot
      viscosity muI:        nu_f = mu(I) (p_f/rho) / gammaDot,
                            mu(I) = mus + muISlope I,  I = gammaDot d / sqrt(p_f/rho)
                            (seed 001: mus = 0.365, muISlope = 0.827 for 1 mm glass)

  so that the frictional shear stress is rho nu_f gammaDot = mu p_f.  On
  non-coupled patches gammaDot is |snGrad U| (as v1912's Schaeffer models).

  Dictionary (JohnsonJacksonFrPhiCoeffs):
      Fr0            0.1;     // Pa
      eta            2;
      p              5;
      phi            30;      // internal friction angle, deg (Schaeffer)
      alphaDeltaMin  0.03;
      viscosity      Schaeffer;   // or muI
      mus            0.365;       // muI only
      muISlope       0.827;       // muI only
\*---------------------------------------------------------------------------*/

#ifndef hopperfoamJohnsonJacksonFrPhi_H
#define hopperfoamJohnsonJacksonFrPhi_H

#include "frictionalStressModel.H"

namespace Foam
{
namespace kineticTheoryModels
{
namespace frictionalStressModels
{

class JohnsonJacksonFrPhi
:
    public frictionalStressModel
{
public:

    //- Frictional viscosity closures
    enum class viscosityType { Schaeffer, muI };

private:

    dictionary coeffDict_;

    dimensionedScalar Fr0_;
    scalar eta_;
    scalar p_;
    scalar phi_;          // friction angle, radians
    scalar alphaDeltaMin_;
    viscosityType viscosity_;
    scalar mus_;
    scalar muISlope_;

    void readCoeffs();

    //- Where the power law ends (phi*) for this call's limits
    scalar alphaStar(scalar alphaMinFriction, scalar alphaMax) const;

    typedef scalar (JohnsonJacksonFrPhi::*pointwiseFn)(scalar, scalar, scalar) const;

    //- Fr0 fn(alpha) on every cell and face
    tmp<volScalarField> field
    (
        const phaseModel& phase,
        const dimensionedScalar& alphaMinFriction,
        const dimensionedScalar& alphaMax,
        const word& name,
        pointwiseFn fn
    ) const;

public:

    TypeName("JohnsonJacksonFrPhi");

    JohnsonJacksonFrPhi(const dictionary& dict);

    virtual ~JohnsonJacksonFrPhi() = default;

    // Pointwise forms (Pa and Pa per unit solid fraction), public for tests

        //- p_f / Fr0 at alpha
        scalar pOverFr0(scalar alpha, scalar alphaMinFriction, scalar alphaMax) const;

        //- d(p_f / Fr0)/d alpha at alpha
        scalar pPrimeOverFr0(scalar alpha, scalar alphaMinFriction, scalar alphaMax) const;

    virtual tmp<volScalarField> frictionalPressure
    (
        const phaseModel& phase,
        const dimensionedScalar& alphaMinFriction,
        const dimensionedScalar& alphaMax
    ) const;

    virtual tmp<volScalarField> frictionalPressurePrime
    (
        const phaseModel& phase,
        const dimensionedScalar& alphaMinFriction,
        const dimensionedScalar& alphaMax
    ) const;

    virtual tmp<volScalarField> nu
    (
        const phaseModel& phase,
        const dimensionedScalar& alphaMinFriction,
        const dimensionedScalar& alphaMax,
        const volScalarField& pf,
        const volSymmTensorField& D
    ) const;

    virtual bool read();
};

} // End namespace frictionalStressModels
} // End namespace kineticTheoryModels
} // End namespace Foam

#endif

// SPDX-License-Identifier: GPL-3.0-or-later
// Copyright (C) 2026 the hopperfoam authors; links OpenFOAM (GPL-3.0), written from the equations.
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
                            mu(I) = mus + muISlope I,  I = gammaDot d / sqrt(p_I/rho)
                            (seed 001: mus = 0.365, muISlope = 0.827 for 1 mm glass)
      muILow BarkerGray:    below I = muIN, mu = sqrt(muIAlpha/ln(muIA/I)), Barker
                            & Gray's (2017) partial regularisation at low I, with
                            the three numbers matched to the line (hopperfoam.
                            closures.barker_gray_low_branch; checked on read)

  p_I, the pressure in the inertial number, is p_f through the virtual nu()
  (v1912's interface) and whatever the caller passes through the overload
  with pI: the kinetic theory passes p_f + p_k (the collisional-kinetic
  pressure) when its inertialNumberPressure is total, so that I stays finite
  as phi -> phi_min (with p_I = p_f, I -> infinity there).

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
      muILow         linear;      // muI only: or BarkerGray, with
      muIN, muIAlpha, muIA        //   the branch's three numbers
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
    bool barkerGray_;     // Barker & Gray's low-I branch below muIN_
    scalar muIN_;
    scalar muIAlpha_;
    scalar muIA_;

    void readCoeffs();
    void readBarkerGray();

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

    //- As nu() with the kinematic pressure of the inertial number, pI
    //  (m2/s2), apart from the frictional pressure pf that mu multiplies,
    //  and, if given, a fluctuation part of the strain rate: gammaDot =
    //  sqrt(2 D':D' + strain2) (Srivastava & Sundaresan: strain2 = Theta/d^2)
    tmp<volScalarField> nu
    (
        const phaseModel& phase,
        const dimensionedScalar& alphaMinFriction,
        const dimensionedScalar& alphaMax,
        const volScalarField& pf,
        const volScalarField& pI,
        const volSymmTensorField& D,
        const volScalarField* strain2 = nullptr
    ) const;

    //- True for the mu(I) viscosity (the one that uses pI)
    bool muI() const { return viscosity_ == viscosityType::muI; }

    //- True if mu(I) has Barker & Gray's low-I branch
    bool barkerGray() const { return barkerGray_; }

    //- mu(I)'s static friction coefficient mu_s and slope b (muI only)
    scalar mus() const { return mus_; }
    scalar muISlope() const { return muISlope_; }

    virtual bool read();
};

} // End namespace frictionalStressModels
} // End namespace kineticTheoryModels
} // End namespace Foam

#endif

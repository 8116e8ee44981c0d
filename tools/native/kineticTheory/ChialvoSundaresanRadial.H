// SPDX-License-Identifier: GPL-3.0-or-later
// Copyright (C) 2026 the hopperfoam authors; links OpenFOAM (GPL-3.0), written from the equations.
/*---------------------------------------------------------------------------*\
  hopperfoam: Chialvo and Sundaresan's radial distribution function near
  jamming (Phys. Fluids 25, 070603, 2013):

      g0(phi) = (1 - phi/2)/(1 - phi)^3 + 0.58 phi^2/(phi_c - phi)^1.5

  and its derivative, derived here term by term:

      d/dphi (1 - phi/2)/(1 - phi)^3 = (2.5 - phi)/(1 - phi)^4
      d/dphi phi^2/(phi_c - phi)^1.5 = 2 phi/(phi_c - phi)^1.5
                                     + 1.5 phi^2/(phi_c - phi)^2.5

  g0 is singular at phi_c; beyond phi_s = phi_c - alphaDeltaJam it is
  continued by its tangent at phi_s (finite, increasing, g0prime continuous
  from the left), so g0prime is the exact derivative of the g0 returned.

  Dictionary (ChialvoSundaresanCoeffs, optional):
      alphaJam        0.63;   // phi_c; default: the model's alphaMax
      alphaDeltaJam   0.01;   // default 0.01
\*---------------------------------------------------------------------------*/

#ifndef hopperfoamChialvoSundaresanRadial_H
#define hopperfoamChialvoSundaresanRadial_H

#include "radialModel.H"

namespace Foam
{
namespace kineticTheoryModels
{
namespace radialModels
{

class ChialvoSundaresan
:
    public radialModel
{
    //- phi_c, or < 0: use alphaMax
    scalar alphaJam_;
    scalar alphaDeltaJam_;

    void readCoeffs();
    scalar jam(scalar alphaMax) const;

    typedef scalar (ChialvoSundaresan::*pointwiseFn)(scalar, scalar) const;

    //- fn(alpha) on every cell and face
    tmp<volScalarField> field
    (
        const volScalarField& alpha,
        const dimensionedScalar& alphaMax,
        const word& name,
        pointwiseFn fn
    ) const;

public:

    TypeName("ChialvoSundaresan");

    ChialvoSundaresan(const dictionary& dict);

    virtual ~ChialvoSundaresan() = default;

    // Pointwise forms, public for tests

        scalar g0(scalar alpha, scalar alphaMax) const;
        scalar g0prime(scalar alpha, scalar alphaMax) const;

    tmp<volScalarField> g0
    (
        const volScalarField& alpha,
        const dimensionedScalar& alphaMinFriction,
        const dimensionedScalar& alphaMax
    ) const;

    tmp<volScalarField> g0prime
    (
        const volScalarField& alpha,
        const dimensionedScalar& alphaMinFriction,
        const dimensionedScalar& alphaMax
    ) const;

    virtual bool read();
};

} // End namespace radialModels
} // End namespace kineticTheoryModels
} // End namespace Foam

#endif

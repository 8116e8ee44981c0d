// SPDX-License-Identifier: GPL-3.0-or-later
// Copyright (C) 2026 the hopperfoam authors; links OpenFOAM (GPL-3.0), written from the equations.
/*---------------------------------------------------------------------------*\
  hopperfoam: see ChialvoSundaresanRadial.H
\*---------------------------------------------------------------------------*/

#include "ChialvoSundaresanRadial.H"
#include "pointwiseField.H"
#include "addToRunTimeSelectionTable.H"

namespace Foam
{
namespace kineticTheoryModels
{
namespace radialModels
{
    defineTypeNameAndDebug(ChialvoSundaresan, 0);
    addToRunTimeSelectionTable(radialModel, ChialvoSundaresan, dictionary);
}
}
}

using Foam::kineticTheoryModels::radialModels::ChialvoSundaresan;


ChialvoSundaresan::ChialvoSundaresan(const dictionary& dict)
:
    radialModel(dict),
    alphaJam_(-1),
    alphaDeltaJam_(0.01)
{
    readCoeffs();
}


void ChialvoSundaresan::readCoeffs()
{
    const dictionary& coeffs = dict_.optionalSubDict(typeName + "Coeffs");
    alphaJam_ = coeffs.lookupOrDefault<scalar>("alphaJam", -1);
    alphaDeltaJam_ = coeffs.lookupOrDefault<scalar>("alphaDeltaJam", 0.01);
    if (alphaDeltaJam_ <= 0 || alphaDeltaJam_ >= 0.3)
    {
        FatalIOErrorInFunction(coeffs)
            << "alphaDeltaJam = " << alphaDeltaJam_ << " must lie in (0, 0.3)"
            << exit(FatalIOError);
    }
    if (alphaJam_ >= 0 && (alphaJam_ <= alphaDeltaJam_ || alphaJam_ >= 1))
    {
        FatalIOErrorInFunction(coeffs)
            << "alphaJam = " << alphaJam_ << " must lie in (alphaDeltaJam, 1)"
            << exit(FatalIOError);
    }
}


Foam::scalar ChialvoSundaresan::jam(scalar alphaMax) const
{
    return alphaJam_ >= 0 ? alphaJam_ : alphaMax;
}


namespace
{
    // (ac - a)^1.5 and ^2.5 as s sqrt(s) and s^2 sqrt(s): one square root, no pow()
    inline Foam::scalar cs(Foam::scalar a, Foam::scalar ac)
    {
        const Foam::scalar s = ac - a;
        return (1 - 0.5*a)/Foam::pow3(1 - a) + 0.58*Foam::sqr(a)/(s*Foam::sqrt(s));
    }

    inline Foam::scalar csPrime(Foam::scalar a, Foam::scalar ac)
    {
        const Foam::scalar s = ac - a, s15 = s*Foam::sqrt(s);
        return (2.5 - a)/Foam::pow4(1 - a)
             + 0.58*(2*a/s15 + 1.5*Foam::sqr(a)/(s15*s));
    }
}


Foam::scalar ChialvoSundaresan::g0(scalar alpha, scalar alphaMax) const
{
    const scalar ac = jam(alphaMax), as = ac - alphaDeltaJam_;
    const scalar a = max(alpha, scalar(0));
    return a <= as ? cs(a, ac) : cs(as, ac) + csPrime(as, ac)*(a - as);
}


Foam::scalar ChialvoSundaresan::g0prime(scalar alpha, scalar alphaMax) const
{
    const scalar ac = jam(alphaMax), as = ac - alphaDeltaJam_;
    return csPrime(min(max(alpha, scalar(0)), as), ac);
}


Foam::tmp<Foam::volScalarField> ChialvoSundaresan::field
(
    const volScalarField& alpha,
    const dimensionedScalar& alphaMax,
    const word& name,
    pointwiseFn fn
) const
{
    const scalar amax = alphaMax.value();
    return hopperfoam::pointwise
    (
        alpha, "ChialvoSundaresan:" + name, dimless,
        [&](scalar a) { return (this->*fn)(a, amax); }
    );
}


Foam::tmp<Foam::volScalarField> ChialvoSundaresan::g0
(
    const volScalarField& alpha,
    const dimensionedScalar&,
    const dimensionedScalar& alphaMax
) const
{
    return field(alpha, alphaMax, "g0", &ChialvoSundaresan::g0);
}


Foam::tmp<Foam::volScalarField> ChialvoSundaresan::g0prime
(
    const volScalarField& alpha,
    const dimensionedScalar&,
    const dimensionedScalar& alphaMax
) const
{
    return field(alpha, alphaMax, "g0prime", &ChialvoSundaresan::g0prime);
}


bool ChialvoSundaresan::read()
{
    readCoeffs();
    return true;
}

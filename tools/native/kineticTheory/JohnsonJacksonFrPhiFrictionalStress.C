// SPDX-License-Identifier: GPL-3.0-or-later
// Copyright (C) 2026 the hopperfoam authors; links OpenFOAM (GPL-3.0), written from the equations.
/*---------------------------------------------------------------------------*\
  hopperfoam: see JohnsonJacksonFrPhiFrictionalStress.H
\*---------------------------------------------------------------------------*/

#include "JohnsonJacksonFrPhiFrictionalStress.H"
#include "pointwiseField.H"
#include "phaseModel.H"
#include "mathematicalConstants.H"
#include "addToRunTimeSelectionTable.H"

namespace Foam
{
namespace kineticTheoryModels
{
namespace frictionalStressModels
{
    defineTypeNameAndDebug(JohnsonJacksonFrPhi, 0);
    addToRunTimeSelectionTable(frictionalStressModel, JohnsonJacksonFrPhi, dictionary);
}
}
}

using Foam::kineticTheoryModels::frictionalStressModels::JohnsonJacksonFrPhi;


Foam::kineticTheoryModels::frictionalStressModels::JohnsonJacksonFrPhi::
JohnsonJacksonFrPhi(const dictionary& dict)
:
    frictionalStressModel(dict),
    coeffDict_(dict.optionalSubDict(typeName + "Coeffs")),
    Fr0_("Fr0", dimPressure, 0.1),
    eta_(2),
    p_(5),
    phi_(0),
    alphaDeltaMin_(0.03),
    viscosity_(viscosityType::Schaeffer),
    mus_(0.365),
    muISlope_(0.827),
    barkerGray_(false),
    muIN_(0),
    muIAlpha_(0),
    muIA_(0)
{
    readCoeffs();
}


void JohnsonJacksonFrPhi::readCoeffs()
{
    Fr0_ = dimensionedScalar("Fr0", dimPressure, coeffDict_);
    eta_ = coeffDict_.get<scalar>("eta");
    p_ = coeffDict_.get<scalar>("p");
    phi_ = coeffDict_.get<scalar>("phi")*constant::mathematical::pi/180.0;
    alphaDeltaMin_ = coeffDict_.get<scalar>("alphaDeltaMin");

    const word visc(coeffDict_.lookupOrDefault<word>("viscosity", "Schaeffer"));
    if (visc == "Schaeffer")
    {
        viscosity_ = viscosityType::Schaeffer;
    }
    else if (visc == "muI")
    {
        viscosity_ = viscosityType::muI;
        mus_ = coeffDict_.get<scalar>("mus");
        muISlope_ = coeffDict_.get<scalar>("muISlope");
        readBarkerGray();
    }
    else
    {
        FatalIOErrorInFunction(coeffDict_)
            << "viscosity " << visc << ": choose Schaeffer or muI"
            << exit(FatalIOError);
    }

    if (Fr0_.value() < 0 || eta_ < 1 || p_ < 0 || alphaDeltaMin_ <= 0)
    {
        FatalIOErrorInFunction(coeffDict_)
            << "need Fr0 >= 0, eta >= 1, p >= 0 and alphaDeltaMin > 0; got Fr0 = "
            << Fr0_.value() << ", eta = " << eta_ << ", p = " << p_
            << ", alphaDeltaMin = " << alphaDeltaMin_ << exit(FatalIOError);
    }
    if (phi_ <= 0 || phi_ >= 0.5*constant::mathematical::pi)
    {
        FatalIOErrorInFunction(coeffDict_)
            << "phi (internal friction angle) must lie in (0, 90) deg"
            << exit(FatalIOError);
    }
}


void JohnsonJacksonFrPhi::readBarkerGray()
{
    const word low(coeffDict_.lookupOrDefault<word>("muILow", "linear"));
    if (low == "linear")
    {
        barkerGray_ = false;
        return;
    }
    if (low != "BarkerGray")
    {
        FatalIOErrorInFunction(coeffDict_)
            << "muILow " << low << ": choose linear or BarkerGray" << exit(FatalIOError);
    }
    barkerGray_ = true;
    muIN_ = coeffDict_.get<scalar>("muIN");
    muIAlpha_ = coeffDict_.get<scalar>("muIAlpha");
    muIA_ = coeffDict_.get<scalar>("muIA");
    if (muIN_ <= 0 || muIAlpha_ <= 0 || muIA_ <= muIN_)
    {
        FatalIOErrorInFunction(coeffDict_)
            << "BarkerGray needs muIN > 0, muIAlpha > 0 and muIA > muIN; got "
            << muIN_ << ", " << muIAlpha_ << ", " << muIA_ << exit(FatalIOError);
    }
    // the branch must meet the line at I_N (hopperfoam writes matched values)
    const scalar gap = sqrt(muIAlpha_/log(muIA_/muIN_)) - (mus_ + muISlope_*muIN_);
    if (mag(gap) > 1e-6)
    {
        FatalIOErrorInFunction(coeffDict_)
            << "BarkerGray branch sqrt(muIAlpha/ln(muIA/I)) misses mus + muISlope I at "
            << "I = muIN by " << gap << ": write muIN, muIAlpha and muIA from "
            << "hopperfoam.closures.barker_gray_low_branch" << exit(FatalIOError);
    }
}


Foam::scalar JohnsonJacksonFrPhi::alphaStar
(
    scalar alphaMinFriction,
    scalar alphaMax
) const
{
    const scalar aStar = alphaMax - alphaDeltaMin_;
    if (aStar <= alphaMinFriction)
    {
        FatalErrorInFunction
            << "alphaMax - alphaDeltaMin = " << aStar << " must exceed alphaMinFriction = "
            << alphaMinFriction << ": lower alphaDeltaMin" << exit(FatalError);
    }
    return aStar;
}


// The power law f(a) = a x^eta / y^p, x = a - amin, y = amax - a, and its
// derivative f' = [x^eta + a eta x^(eta-1)]/y^p + p a x^eta / y^(p+1), written
// with each power taken once (x > 0 and y > 0 where they are called).
namespace
{
    // x^n: repeated products where n is a small whole number (the exponents
    // 2 and 5 of Johnson & Jackson's law), pow() otherwise
    inline Foam::scalar power(Foam::scalar x, Foam::scalar n)
    {
        const int k = static_cast<int>(n);
        if (k == n && k >= 0 && k <= 8)
        {
            Foam::scalar r = 1;
            for (int i = 0; i < k; ++i)
            {
                r *= x;
            }
            return r;
        }
        return Foam::pow(x, n);
    }

    inline Foam::scalar f(Foam::scalar a, Foam::scalar amin, Foam::scalar amax,
                          Foam::scalar eta, Foam::scalar p)
    {
        return a*power(a - amin, eta)/power(amax - a, p);
    }

    inline Foam::scalar fPrime(Foam::scalar a, Foam::scalar amin, Foam::scalar amax,
                               Foam::scalar eta, Foam::scalar p)
    {
        const Foam::scalar x = a - amin, y = amax - a;
        const Foam::scalar xEta = power(x, eta), yP = power(y, p);
        return (xEta + a*eta*xEta/x)/yP + p*a*xEta/(yP*y);
    }
}


Foam::scalar JohnsonJacksonFrPhi::pOverFr0
(
    scalar alpha,
    scalar alphaMinFriction,
    scalar alphaMax
) const
{
    if (alpha <= alphaMinFriction)
    {
        return 0;
    }
    const scalar aStar = alphaStar(alphaMinFriction, alphaMax);
    if (alpha <= aStar)
    {
        return f(alpha, alphaMinFriction, alphaMax, eta_, p_);
    }
    return f(aStar, alphaMinFriction, alphaMax, eta_, p_)
         + fPrime(aStar, alphaMinFriction, alphaMax, eta_, p_)*(alpha - aStar);
}


Foam::scalar JohnsonJacksonFrPhi::pPrimeOverFr0
(
    scalar alpha,
    scalar alphaMinFriction,
    scalar alphaMax
) const
{
    if (alpha <= alphaMinFriction)
    {
        return 0;
    }
    return fPrime(min(alpha, alphaStar(alphaMinFriction, alphaMax)),
                  alphaMinFriction, alphaMax, eta_, p_);
}


Foam::tmp<Foam::volScalarField> JohnsonJacksonFrPhi::field
(
    const phaseModel& phase,
    const dimensionedScalar& alphaMinFriction,
    const dimensionedScalar& alphaMax,
    const word& name,
    pointwiseFn fn
) const
{
    const scalar amin = alphaMinFriction.value(), amax = alphaMax.value();
    return Fr0_.value()*hopperfoam::pointwise
    (
        phase, "JohnsonJacksonFrPhi:" + name, dimPressure,
        [&](scalar a) { return (this->*fn)(a, amin, amax); }
    );
}


Foam::tmp<Foam::volScalarField> JohnsonJacksonFrPhi::frictionalPressure
(
    const phaseModel& phase,
    const dimensionedScalar& alphaMinFriction,
    const dimensionedScalar& alphaMax
) const
{
    return field(phase, alphaMinFriction, alphaMax, "pf", &JohnsonJacksonFrPhi::pOverFr0);
}


Foam::tmp<Foam::volScalarField> JohnsonJacksonFrPhi::frictionalPressurePrime
(
    const phaseModel& phase,
    const dimensionedScalar& alphaMinFriction,
    const dimensionedScalar& alphaMax
) const
{
    return field(phase, alphaMinFriction, alphaMax, "pfPrime", &JohnsonJacksonFrPhi::pPrimeOverFr0);
}


Foam::tmp<Foam::volScalarField> JohnsonJacksonFrPhi::nu
(
    const phaseModel& phase,
    const dimensionedScalar& alphaMinFriction,
    const dimensionedScalar& alphaMax,
    const volScalarField& pf,
    const volSymmTensorField& D
) const
{
    return nu(phase, alphaMinFriction, alphaMax, pf, pf, D);
}


Foam::tmp<Foam::volScalarField> JohnsonJacksonFrPhi::nu
(
    const phaseModel& phase,
    const dimensionedScalar& alphaMinFriction,
    const dimensionedScalar& alphaMax,
    const volScalarField& pf,
    const volScalarField& pI,
    const volSymmTensorField& D,
    const volScalarField* strain2
) const
{
    // pf is the kinematic frictional pressure p_f/rho here (m2/s2), pI the
    // kinematic pressure of the inertial number (pf itself, or p_f + p_k)
    const volScalarField& alpha = phase;
    tmp<volScalarField> td(phase.d());
    const volScalarField& d = td();

    const scalar sinPhi = sin(phi_);
    const viscosityType visc = viscosity_;
    const scalar mus = mus_, slope = muISlope_;
    const bool barkerGray = barkerGray_;
    const scalar IN = muIN_, bgAlpha = muIAlpha_, bgA = muIA_;
    auto nuOf = [=](scalar pk, scalar gammaDot, scalar dp, scalar pInertial)
    {
        if (pk <= 0)
        {
            return scalar(0);
        }
        if (visc == viscosityType::Schaeffer)
        {
            return sinPhi*pk/(gammaDot + SMALL);
        }
        if (barkerGray)
        {
            // Barker & Gray's branch below I_N: mu = sqrt(alpha/ln(A/I))
            const scalar I = gammaDot*dp/sqrt(max(pInertial, pk));
            if (I < IN)
            {
                return sqrt(bgAlpha/log(bgA/max(I, VSMALL)))*pk/(gammaDot + SMALL);
            }
        }
        // mu(I) pk/gammaDot with I = gammaDot d/sqrt(pInertial): no 1/I singularity
        // (pInertial >= pk > 0; pInertial = pk gives slope d sqrt(pk))
        return mus*pk/(gammaDot + SMALL)
             + slope*dp*(pInertial > pk ? pk/sqrt(pInertial) : sqrt(pk));
    };

    tmp<volScalarField> tnu
    (
        new volScalarField
        (
            IOobject
            (
                "JohnsonJacksonFrPhi:nu",
                phase.mesh().time().timeName(),
                phase.mesh(),
                IOobject::NO_READ,
                IOobject::NO_WRITE,
                false
            ),
            phase.mesh(),
            dimensionedScalar(dimViscosity, Zero)
        )
    );
    volScalarField& nuf = tnu.ref();

    const scalar amin = alphaMinFriction.value();
    forAll(D, celli)
    {
        if (alpha[celli] > amin)
        {
            const symmTensor Dd(dev(D[celli]));
            const scalar s2 = strain2 ? max((*strain2)[celli], scalar(0)) : scalar(0);
            nuf[celli] = nuOf(pf[celli], sqrt(2.0*(Dd && Dd) + s2), d[celli], pI[celli]);
        }
    }

    const volVectorField& U = phase.U();
    volScalarField::Boundary& nufBf = nuf.boundaryFieldRef();
    forAll(nufBf, patchi)
    {
        if (!nufBf[patchi].coupled())
        {
            scalarField gammaDot(mag(U.boundaryField()[patchi].snGrad()));
            if (strain2)
            {
                gammaDot = sqrt(sqr(gammaDot) + max(strain2->boundaryField()[patchi], scalar(0)));
            }
            const scalarField& pfp = pf.boundaryField()[patchi];
            const scalarField& dp = d.boundaryField()[patchi];
            const scalarField& pip = pI.boundaryField()[patchi];
            forAll(pfp, facei)
            {
                nufBf[patchi][facei] = nuOf(pfp[facei], gammaDot[facei], dp[facei], pip[facei]);
            }
        }
    }
    nuf.correctBoundaryConditions();

    return tnu;
}


bool JohnsonJacksonFrPhi::read()
{
    coeffDict_ <<= dict_.optionalSubDict(typeName + "Coeffs");
    readCoeffs();
    return true;
}

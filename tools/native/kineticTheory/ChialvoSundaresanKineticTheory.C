// SPDX-License-Identifier: GPL-3.0-or-later
// Copyright (C) 2026 the hopperfoam authors; links OpenFOAM (GPL-3.0), written from the equations.
/*---------------------------------------------------------------------------*\
  hopperfoam: see ChialvoSundaresanKineticTheory.H
\*---------------------------------------------------------------------------*/

#include "ChialvoSundaresanKineticTheory.H"
#include "wallFvPatch.H"
#include "mathematicalConstants.H"
#include "fvc.H"
#include "fvm.H"
#include "JohnsonJacksonFrPhiFrictionalStress.H"
#include "twoPhaseSystem.H"
#include "zeroGradientFvPatchFields.H"

using Foam::RASModels::ChialvoSundaresanKineticTheory;

Foam::scalar ChialvoSundaresanKineticTheory::effectiveRestitution(scalar e, scalar mu)
{
    return e - 1.5*mu*exp(-3.0*mu);
}


Foam::volScalarField ChialvoSundaresanKineticTheory::diagnostic
(
    const word& name,
    const dimensionSet& dims
) const
{
    return volScalarField
    (
        IOobject
        (
            IOobject::groupName(name, phase_.name()),
            U_.time().timeName(),
            U_.mesh(),
            IOobject::NO_READ,
            writeDiagnostics_ ? IOobject::AUTO_WRITE : IOobject::NO_WRITE
        ),
        U_.mesh(),
        dimensionedScalar(dims, Zero)
    );
}


ChialvoSundaresanKineticTheory::ChialvoSundaresanKineticTheory
(
    const volScalarField& alpha,
    const volScalarField& rho,
    const volVectorField& U,
    const surfaceScalarField& alphaRhoPhi,
    const surfaceScalarField& phi,
    const phaseModel& phase,
    const word& propertiesName,
    const word& type
)
:
    eddyViscosity<RASModel<EddyDiffusivity<phaseCompressibleTurbulenceModel>>>
    (
        type, alpha, rho, U, alphaRhoPhi, phi, phase, propertiesName
    ),
    phase_(phase),
    viscosityModel_(kineticTheoryModels::viscosityModel::New(coeffDict_)),
    conductivityModel_(kineticTheoryModels::conductivityModel::New(coeffDict_)),
    radialModel_(kineticTheoryModels::radialModel::New(coeffDict_)),
    granularPressureModel_(kineticTheoryModels::granularPressureModel::New(coeffDict_)),
    frictionalStressModel_(kineticTheoryModels::frictionalStressModel::New(coeffDict_)),
    e_("e", dimless, coeffDict_),
    muParticle_("muParticle", dimless, coeffDict_),
    eDissipation_("eDissipation", dimless, 0),
    alphaMax_("alphaMax", dimless, coeffDict_),
    alphaMinFriction_("alphaMinFriction", dimless, coeffDict_),
    residualAlpha_("residualAlpha", dimless, coeffDict_),
    maxNut_("maxNut", dimViscosity, 1000, coeffDict_),
    meanFreePathMax_("meanFreePathMax", dimLength, 0, coeffDict_),
    conduction_(coeffDict_.lookupOrDefault<Switch>("conduction", false)),
    inertialTotal_(false),
    wallViscosityCell_(false),
    transport_(false),
    srivastavaSundaresan_(false),
    fluidity_(false),
    fluidityA_(0.48),
    fluidityRelax_(0.3),
    gidaspowConductivity_(coeffDict_.get<word>("conductivityModel") == "Gidaspow"),
    writeDiagnostics_(coeffDict_.lookupOrDefault<Switch>("writeDiagnostics", false)),
    Theta_
    (
        IOobject
        (
            IOobject::groupName("Theta", phase.name()),
            U.time().timeName(),
            U.mesh(),
            IOobject::MUST_READ,
            IOobject::AUTO_WRITE
        ),
        U.mesh()
    ),
    lambda_(diagnostic("lambda", dimViscosity)),
    gs0_(diagnostic("gs0", dimless)),
    kappa_(diagnostic("kappa", dimensionSet(1, -1, -1, 0, 0))),
    nuFric_
    (
        IOobject
        (
            IOobject::groupName("nuFric", phase.name()),
            U.time().timeName(),
            U.mesh(),
            IOobject::NO_READ,
            IOobject::AUTO_WRITE
        ),
        U.mesh(),
        dimensionedScalar(dimViscosity, Zero)
    ),
    pf_(diagnostic("pf", dimPressure)),
    g0prime_(diagnostic("g0prime", dimless)),
    pfPrime_(diagnostic("pfPrime", dimPressure))
{
    readCoeffs();
    if (fluidity_)
    {
        // zero normal gradient on every non-constraint patch
        wordList types(U.boundaryField().size(), zeroGradientFvPatchScalarField::typeName);
        forAll(U.boundaryField(), patchi)
        {
            const fvPatch& p = U.boundaryField()[patchi].patch();
            if (polyPatch::constraintType(p.type()))
            {
                types[patchi] = p.type();
            }
        }
        g_.reset
        (
            new volScalarField
            (
                IOobject
                (
                    IOobject::groupName("fluidity", phase.name()),
                    U.time().timeName(),
                    U.mesh(),
                    IOobject::READ_IF_PRESENT,
                    IOobject::AUTO_WRITE
                ),
                U.mesh(),
                dimensionedScalar(inv(dimTime), Zero),
                types
            )
        );
    }
    if (type == typeName)
    {
        printCoeffs(type);
    }
}


void ChialvoSundaresanKineticTheory::readCoeffs()
{
    transport_ = !coeffDict_.get<Switch>("equilibrium");
    const word strain(coeffDict_.lookupOrDefault<word>("frictionalStrainRate", "shear"));
    if (strain != "shear" && strain != "SrivastavaSundaresan")
    {
        FatalIOErrorInFunction(coeffDict_)
            << "frictionalStrainRate " << strain << ": choose shear or SrivastavaSundaresan"
            << exit(FatalIOError);
    }
    srivastavaSundaresan_ = strain == "SrivastavaSundaresan";
    if (srivastavaSundaresan_ && !transport_)
    {
        FatalIOErrorInFunction(coeffDict_)
            << "frictionalStrainRate SrivastavaSundaresan needs the transported granular "
            << "temperature (equilibrium off; MFiX refuses it with the algebraic one too): "
            << "set equilibrium off, or frictionalStrainRate shear" << exit(FatalIOError);
    }
    e_.readIfPresent(coeffDict_);
    muParticle_.readIfPresent(coeffDict_);
    alphaMax_.readIfPresent(coeffDict_);
    alphaMinFriction_.readIfPresent(coeffDict_);
    meanFreePathMax_.readIfPresent(coeffDict_);
    conduction_ = coeffDict_.lookupOrDefault<Switch>("conduction", false);
    gidaspowConductivity_ = coeffDict_.get<word>("conductivityModel") == "Gidaspow";
    if (conduction_ && transport_)
    {
        FatalIOErrorInFunction(coeffDict_)
            << "conduction on filters the algebraic Theta; the transported Theta "
            << "(equilibrium off) conducts through its own equation: set conduction off"
            << exit(FatalIOError);
    }
    if (conduction_ && !gidaspowConductivity_)
    {
        FatalIOErrorInFunction(coeffDict_)
            << "conduction on uses Gidaspow's conductivity (its dilute term is limited "
            << "with the mean free path): set conductivityModel Gidaspow, or conduction off"
            << exit(FatalIOError);
    }
    const word inertial
    (
        coeffDict_.lookupOrDefault<word>("inertialNumberPressure", "frictional")
    );
    if (inertial != "frictional" && inertial != "total")
    {
        FatalIOErrorInFunction(coeffDict_)
            << "inertialNumberPressure " << inertial << ": choose frictional (I from p_f) "
            << "or total (I from p_f + p_k)" << exit(FatalIOError);
    }
    inertialTotal_ = inertial == "total";
    const auto* jj = muIFriction();
    if (inertialTotal_)
    {
        if (!jj)
        {
            FatalIOErrorInFunction(coeffDict_)
                << "inertialNumberPressure total needs frictionalStressModel "
                << "JohnsonJacksonFrPhi with viscosity muI (the only mu(I) viscosity): "
                << "set it, or inertialNumberPressure frictional" << exit(FatalIOError);
        }
    }
    fluidity_ = coeffDict_.lookupOrDefault<Switch>("fluidity", false);
    fluidityA_ = coeffDict_.lookupOrDefault<scalar>("fluidityA", 0.48);
    fluidityRelax_ = coeffDict_.lookupOrDefault<scalar>("fluidityRelax", 0.3);
    if (fluidity_)
    {
        if (!jj || jj->barkerGray())
        {
            FatalIOErrorInFunction(coeffDict_)
                << "fluidity on takes mu_s and b from frictionalStressModel "
                << "JohnsonJacksonFrPhi with viscosity muI and muILow linear (its local "
                << "limit): set them, or fluidity off" << exit(FatalIOError);
        }
        if (fluidityA_ <= 0 || fluidityRelax_ <= 0 || fluidityRelax_ > 1)
        {
            FatalIOErrorInFunction(coeffDict_)
                << "fluidityA = " << fluidityA_ << ", fluidityRelax = " << fluidityRelax_
                << ": the nonlocal amplitude must be > 0 and the relaxation in (0, 1]"
                << exit(FatalIOError);
        }
    }
    const word wallVisc(coeffDict_.lookupOrDefault<word>("wallViscosity", "face"));
    if (wallVisc != "face" && wallVisc != "cell")
    {
        FatalIOErrorInFunction(coeffDict_)
            << "wallViscosity " << wallVisc << ": choose face (the closures on the wall "
            << "face) or cell (the wall cell's viscosity)" << exit(FatalIOError);
    }
    wallViscosityCell_ = wallVisc == "cell";
    eDissipation_.value() = effectiveRestitution(e_.value(), muParticle_.value());
    if (meanFreePathMax_.value() < 0)
    {
        FatalIOErrorInFunction(coeffDict_)
            << "meanFreePathMax = " << meanFreePathMax_.value()
            << " m: must be >= 0 (0: no dilute limiter)" << exit(FatalIOError);
    }
    if
    (
        meanFreePathMax_.value() > 0
     && coeffDict_.get<word>("viscosityModel") != "Gidaspow"
    )
    {
        FatalIOErrorInFunction(coeffDict_)
            << "meanFreePathMax > 0 limits Gidaspow's dilute viscosity term: set "
            << "viscosityModel Gidaspow, or meanFreePathMax 0" << exit(FatalIOError);
    }
    if (e_.value() <= 0 || e_.value() > 1 || muParticle_.value() < 0)
    {
        FatalIOErrorInFunction(coeffDict_)
            << "need 0 < e <= 1 and muParticle >= 0; got e = " << e_.value()
            << ", muParticle = " << muParticle_.value() << exit(FatalIOError);
    }
    if (eDissipation_.value() <= 0 || eDissipation_.value() >= 1)
    {
        FatalIOErrorInFunction(coeffDict_)
            << "e_eff = e - 1.5 muParticle exp(-3 muParticle) = " << eDissipation_.value()
            << " must lie in (0, 1): check e and muParticle" << exit(FatalIOError);
    }
    Info<< typeName << ": e = " << e_.value() << " (pressure, viscosities, conductivity), "
        << "e_eff = " << eDissipation_.value() << " (collisional dissipation), "
        << "mean free path limit " << meanFreePathMax_.value() << " m (0: none), "
        << "conduction " << (conduction_ ? "on" : "off") << ", "
        << "inertial number from " << (inertialTotal_ ? "p_f + p_k" : "p_f") << ", "
        << "wall viscosity of the " << (wallViscosityCell_ ? "wall cell" : "face") << ", "
        << "Theta " << (transport_ ? "transported" : "algebraic") << ", "
        << "frictional strain rate "
        << (srivastavaSundaresan_ ? "sqrt(gammaDot^2 + Theta/d^2)" : "gammaDot") << ", "
        << "frictional viscosity "
        << (fluidity_ ? "p_f/(rho g), nonlocal fluidity with A = " : "local")
        << (fluidity_ ? Foam::name(fluidityA_) : word()) << endl;
}


Foam::tmp<Foam::volScalarField> ChialvoSundaresanKineticTheory::meanFreePathFactor
(
    const volScalarField& alpha,
    const volScalarField& da
) const
{
    if (meanFreePathMax_.value() <= 0)
    {
        return volScalarField::New("meanFreePathFactor", alpha.mesh(), dimensionedScalar("one", dimless, 1.0));
    }
    // 1/(1 + l/L), l = d/(6 sqrt2 alpha g0); written as alpha/(alpha + alpha_l)
    // with alpha_l = d/(6 sqrt2 g0 L), finite at alpha = 0
    const volScalarField alphaL(da/(6.0*sqrt(2.0)*gs0_*meanFreePathMax_));
    return alpha/(alpha + alphaL);
}


Foam::tmp<Foam::volScalarField> ChialvoSundaresanKineticTheory::nuKinetic
(
    const volScalarField& alpha,
    const volScalarField& rho,
    const volScalarField& da,
    const volScalarField& fl
) const
{
    tmp<volScalarField> tnu(viscosityModel_->nu(alpha, Theta_, gs0_, rho, da, e_));
    if (meanFreePathMax_.value() > 0)
    {
        // Gidaspow's alpha-independent (dilute streaming) term, limited by f_l
        const scalar sqrtPi = sqrt(constant::mathematical::pi);
        tnu.ref() -= (1.0 - fl)*da*sqrt(Theta_)*(10.0/96.0)*sqrtPi/((1.0 + e_)*gs0_);
    }
    return tnu;
}


Foam::tmp<Foam::volScalarField> ChialvoSundaresanKineticTheory::lambdaKinetic
(
    const volScalarField& alpha,
    const volScalarField& da
) const
{
    const scalar sqrtPi = sqrt(constant::mathematical::pi);
    return (4.0/3.0)*sqr(alpha)*da*gs0_*(1.0 + e_)*sqrt(Theta_)/sqrtPi;
}


void ChialvoSundaresanKineticTheory::solveTheta
(
    const volScalarField& alpha,
    const volScalarField& rho,
    const volScalarField& da,
    const volScalarField& fl,
    const volSymmTensorField& D,
    const volScalarField& trD,
    const volScalarField& kappaByRootTheta,
    const volScalarField& K4
)
{
    const dimensionedScalar ThetaSmall("ThetaSmall", sqr(dimVelocity), 1e-12);

    // Production by the kinetic-collisional stress, tau_k:D (explicit)
    const volScalarField nuK(min(nuKinetic(alpha, rho, da, fl), maxNut_));
    const volScalarField lambdaK(lambdaKinetic(alpha, da));
    const volSymmTensorField Ddev(dev(D));
    const volScalarField production(rho*(2.0*nuK*(Ddev && Ddev) + lambdaK*sqr(trD)));

    // p_s tr(D) = PsCoeff tr(D) Theta: a sink in compression, a source in dilation
    const volScalarField PsCoeff
    (
        granularPressureModel_->granularPressureCoeff(alpha, gs0_, rho, e_)
    );
    // gamma/Theta and the drag's damping 3 K_d, implicit
    const volScalarField sink
    (
        K4*sqr(alpha)*sqrt(max(Theta_, ThetaSmall)) + 3.0*phase_.fluid().Kd()
    );
    const volScalarField kappa("kappaTheta", kappaByRootTheta*sqrt(Theta_));
    // In near-empty cells every coefficient of the balance vanishes with
    // alpha; a residual heat capacity (residualAlpha rho) keeps the matrix
    // regular there (Theta keeps its value where there is nothing to heat).
    const volScalarField residualRho("residualRho", residualAlpha_*rho);

    fvScalarMatrix ThetaEqn
    (
        1.5
       *(
            fvm::ddt(alpha_, rho, Theta_)
          + fvm::div(alphaRhoPhi_, Theta_)
          - fvc::Sp(fvc::ddt(alpha_, rho) + fvc::div(alphaRhoPhi_), Theta_)
          + fvm::ddt(residualRho, Theta_)
        )
      - fvm::laplacian(kappa, Theta_, "laplacian(kappa,Theta)")
     ==
        production
      - fvm::SuSp(PsCoeff*trD, Theta_)
      - fvm::Sp(sink, Theta_)
    );
    ThetaEqn.relax();
    ThetaEqn.solve();
}


Foam::tmp<Foam::volScalarField> ChialvoSundaresanKineticTheory::fluidityViscosity
(
    const volScalarField& rho,
    const volScalarField& da,
    const volScalarField& pI,
    const volScalarField& gammaDot
)
{
    const auto* jj = muIFriction();     // readCoeffs checked it: the fluidity needs it
    const scalar mus = jj->mus(), b = jj->muISlope();
    if (!g_.valid())
    {
        FatalErrorInFunction
            << "fluidity switched on during a run: start the case again" << exit(FatalError);
    }
    volScalarField& g = g_.ref();

    const dimensionedScalar pSmall("pSmall", sqr(dimVelocity), VSMALL);
    const dimensionedScalar rateSmall("rateSmall", inv(dimTime), SMALL);
    const volScalarField pfk(pf_/rho);
    // dense: where there is a frictional stress to carry
    const volScalarField chi(pos(pfk - pSmall));
    const volScalarField gFloor(pfk/maxNut_ + rateSmall);
    const volScalarField c(sqrt(max(pI, pfk))/(b*da));
    const volScalarField mu(gammaDot/max(g, gFloor));
    const volScalarField flowing(pos(mu - mus));
    const volScalarField invXi2(chi*mag(mu - mus)/sqr(fluidityA_*da));
    const volScalarField coeff
    (
        invXi2*(1.0 + flowing*c*mus/(gammaDot + rateSmall)) + (1.0 - chi)/sqr(da)
    );
    // no coupling across a face with a dilute cell on either side
    const surfaceScalarField chiF(pos(fvc::interpolate(chi) - 0.999));

    const volScalarField gOld("fluidityOld", g);
    fvScalarMatrix gEqn
    (
        fvm::laplacian(chiF, g, "laplacian(fluidity)") - fvm::Sp(coeff, g)
     ==
      - flowing*invXi2*c
    );
    gEqn.solve();
    g.max(0);
    // under-relaxed: mu = gammaDot/g and the flowing side are the last g's, and
    // the plain iteration flips cells between the two sides (box: no fixed point)
    g == gOld + fluidityRelax_*(g - gOld);

    tmp<volScalarField> tnu(chi*pfk/max(g, gFloor));
    tnu.ref().rename("nuFluidity");
    return tnu;
}


const Foam::kineticTheoryModels::frictionalStressModels::JohnsonJacksonFrPhi*
ChialvoSundaresanKineticTheory::muIFriction() const
{
    const auto* jj = dynamic_cast
    <
        const kineticTheoryModels::frictionalStressModels::JohnsonJacksonFrPhi*
    >(frictionalStressModel_.get());
    return jj && jj->muI() ? jj : nullptr;
}


bool ChialvoSundaresanKineticTheory::read()
{
    if
    (
        eddyViscosity<RASModel<EddyDiffusivity<phaseCompressibleTurbulenceModel>>>::read()
    )
    {
        readCoeffs();
        viscosityModel_->read();
        conductivityModel_->read();
        radialModel_->read();
        granularPressureModel_->read();
        frictionalStressModel_->read();
        return true;
    }
    return false;
}


Foam::tmp<Foam::volScalarField> ChialvoSundaresanKineticTheory::k() const
{
    FatalErrorInFunction << typeName << " has no turbulent kinetic energy" << exit(FatalError);
    return nut_;
}


Foam::tmp<Foam::volScalarField> ChialvoSundaresanKineticTheory::epsilon() const
{
    FatalErrorInFunction << typeName << " has no turbulent dissipation" << exit(FatalError);
    return nut_;
}


Foam::tmp<Foam::volSymmTensorField> ChialvoSundaresanKineticTheory::R() const
{
    return volSymmTensorField::New
    (
        IOobject::groupName("R", U_.group()),
      - nut_*dev(twoSymm(fvc::grad(U_))) - (lambda_*fvc::div(phi_))*symmTensor::I
    );
}


Foam::tmp<Foam::volScalarField> ChialvoSundaresanKineticTheory::pPrime() const
{
    // d p_s/d alpha = Theta d(PsCoeff)/d alpha + d p_f/d alpha, with the
    // normal restitution in the kinetic part
    const volScalarField& rho = phase_.rho();
    tmp<volScalarField> tpPrime
    (
        Theta_
       *granularPressureModel_->granularPressureCoeffPrime
        (
            alpha_,
            radialModel_->g0(alpha_, alphaMinFriction_, alphaMax_),
            radialModel_->g0prime(alpha_, alphaMinFriction_, alphaMax_),
            rho,
            e_
        )
      + frictionalStressModel_->frictionalPressurePrime(phase_, alphaMinFriction_, alphaMax_)
    );
    volScalarField::Boundary& bpPrime = tpPrime.ref().boundaryFieldRef();
    forAll(bpPrime, patchi)
    {
        if (!bpPrime[patchi].coupled())
        {
            bpPrime[patchi] == 0;
        }
    }
    return tpPrime;
}


Foam::tmp<Foam::volScalarField> ChialvoSundaresanKineticTheory::particlePressure() const
{
    // the same kinetic (normal restitution e) and frictional parts as pPrime,
    // undifferentiated; the patches from their own alpha and Theta
    const volScalarField& rho = phase_.rho();
    return volScalarField::New
    (
        IOobject::groupName("ps", phase_.name()),
        Theta_
       *granularPressureModel_->granularPressureCoeff
        (
            alpha_,
            radialModel_->g0(alpha_, alphaMinFriction_, alphaMax_),
            rho,
            e_
        )
      + frictionalStressModel_->frictionalPressure(phase_, alphaMinFriction_, alphaMax_)
    );
}


Foam::tmp<Foam::surfaceScalarField> ChialvoSundaresanKineticTheory::pPrimef() const
{
    return fvc::interpolate(pPrime());
}


Foam::tmp<Foam::volSymmTensorField> ChialvoSundaresanKineticTheory::devRhoReff() const
{
    return volSymmTensorField::New
    (
        IOobject::groupName("devRhoReff", U_.group()),
      - (rho_*nut_)*dev(twoSymm(fvc::grad(U_)))
      - ((rho_*lambda_)*fvc::div(phi_))*symmTensor::I
    );
}


Foam::tmp<Foam::fvVectorMatrix> ChialvoSundaresanKineticTheory::divDevRhoReff
(
    volVectorField& U
) const
{
    return
    (
      - fvm::laplacian(rho_*nut_, U)
      - fvc::div
        (
            (rho_*nut_)*dev2(T(fvc::grad(U)))
          + ((rho_*lambda_)*fvc::div(phi_))
           *dimensioned<symmTensor>("I", dimless, symmTensor::I)
        )
    );
}


void ChialvoSundaresanKineticTheory::correct()
{
    const volScalarField alpha(max(alpha_, scalar(0)));
    const volScalarField& rho = phase_.rho();
    tmp<volScalarField> tda(phase_.d());
    const volScalarField& da = tda();
    const scalar sqrtPi = sqrt(constant::mathematical::pi);
    const dimensionedScalar& e = e_;
    const dimensionedScalar& eD = eDissipation_;

    tmp<volTensorField> tgradU(fvc::grad(U_));
    const volTensorField& gradU = tgradU();
    const volSymmTensorField D(symm(gradU));

    gs0_ = radialModel_->g0(alpha, alphaMinFriction_, alphaMax_);
    const volScalarField fl(meanFreePathFactor(alpha, da));

    // Algebraic granular temperature: the balance
    //   -p_s tr(D) + tau:D = gamma,   p_s = PsCoeff Theta,
    // with Lun et al.'s stress (e) and the dissipation (e_eff) is a
    // quadratic in sqrt(Theta); K1..K4 as in v1912's equilibrium branch,
    // K4 carrying e_eff instead of e.
    const volScalarField K1(2.0*(1.0 + e)*rho*gs0_);
    const volScalarField K3
    (
        0.5*da*rho
       *(
            (sqrtPi/(3.0*(3.0 - e)))*(fl + 0.4*(1.0 + e)*(3.0*e - 1.0)*alpha*gs0_)
          + 1.6*alpha*gs0_*(1.0 + e)/sqrtPi
        )
    );
    const volScalarField K2(4.0*da*rho*(1.0 + e)*alpha*gs0_/(3.0*sqrtPi) - 2.0*K3/3.0);
    const volScalarField K4(12.0*(1.0 - sqr(eD))*rho*gs0_/(da*sqrtPi));

    const volScalarField trD(alpha/(alpha + residualAlpha_)*fvc::div(phi_));
    const volScalarField tr2D(sqr(trD));
    const volScalarField trD2(tr(D & D));
    const volScalarField t1(K1*alpha + rho);
    const volScalarField l1(-t1*trD);
    const volScalarField l2(sqr(t1)*tr2D);
    const volScalarField l3(4.0*K4*alpha*(2.0*K3*trD2 + K2*tr2D));

    if (!transport_ || max(Theta_).value() <= 0)
    {
        // the algebraic Theta; with transport, the start of a zero field
        Theta_ = sqr((l1 + sqrt(l2 + l3))/(2.0*max(alpha, residualAlpha_)*K4));
        Theta_.max(0);
        Theta_.min(100);
    }

    // kappa/sqrt(Theta): the conductivity at unit temperature (kappa ~ sqrt(Theta))
    volScalarField kappaByRootTheta
    (
        conductivityModel_->kappa
        (
            alpha,
            volScalarField::New("ThetaUnit", U_.mesh(), dimensionedScalar("one", sqr(dimVelocity), 1.0))(),
            gs0_, rho, da, e
        )/dimensionedScalar("one", dimVelocity, 1.0)
    );
    if (meanFreePathMax_.value() > 0 && gidaspowConductivity_)
    {
        // Gidaspow's alpha-independent (dilute streaming) conduction, limited by f_l
        kappaByRootTheta -= (1.0 - fl)*rho*da*(25.0/64.0)*sqrtPi/((1.0 + e)*gs0_);
    }
    if (transport_)
    {
        solveTheta(alpha, rho, da, fl, D, trD, kappaByRootTheta, K4);
        Theta_.max(0);
        Theta_.min(100);
    }
    else if (conduction_)
    {
        // the linearised, convection-free Theta equation: a Helmholtz filter of
        // the algebraic Theta over the conduction length
        const volScalarField ThetaAlgebraic("ThetaAlgebraic", Theta_);
        const volScalarField a(K4*max(sqr(alpha), residualAlpha_));
        fvScalarMatrix ThetaEqn
        (
            fvm::Sp(a, Theta_) - fvm::laplacian(kappaByRootTheta, Theta_) == a*ThetaAlgebraic
        );
        ThetaEqn.relax();
        ThetaEqn.solve();
        Theta_.max(0);
        Theta_.min(100);
    }

    kappa_ = kappaByRootTheta*sqrt(Theta_);
    nut_ = nuKinetic(alpha, rho, da, fl);
    lambda_ = lambdaKinetic(alpha, da);

    pf_ = frictionalStressModel_->frictionalPressure(phase_, alphaMinFriction_, alphaMax_);
    // the pressure of the inertial number: p_f + PsCoeff Theta (total) or p_f,
    // and Srivastava & Sundaresan's Theta/d^2 in the strain rate (or none)
    const bool muIPressure = inertialTotal_ || srivastavaSundaresan_ || fluidity_;
    tmp<volScalarField> tpI;
    tmp<volScalarField> tStrain2;
    if (muIPressure)
    {
        tpI =
            inertialTotal_
          ? (pf_ + granularPressureModel_->granularPressureCoeff(alpha, gs0_, rho, e_)*Theta_)/rho
          : pf_/rho;
    }
    if (srivastavaSundaresan_)
    {
        tStrain2 = Theta_/sqr(da);
    }
    if (fluidity_)
    {
        const volSymmTensorField Ddev(dev(D));
        volScalarField gammaDot2(2.0*(Ddev && Ddev));
        if (tStrain2.valid())
        {
            gammaDot2 += tStrain2();
        }
        nuFric_ = fluidityViscosity(rho, da, tpI(), sqrt(gammaDot2));
    }
    else if (muIPressure)
    {
        nuFric_ = refCast<const kineticTheoryModels::frictionalStressModels::JohnsonJacksonFrPhi>
        (
            frictionalStressModel_()
        ).nu
        (
            phase_, alphaMinFriction_, alphaMax_, pf_/rho, tpI(), D,
            tStrain2.valid() ? &tStrain2() : nullptr
        );
    }
    else
    {
        nuFric_ = frictionalStressModel_->nu(phase_, alphaMinFriction_, alphaMax_, pf_/rho, D);
    }

    nut_.min(maxNut_);
    nuFric_ = min(nuFric_, maxNut_ - nut_);
    nut_ += nuFric_;

    // Open boundaries (outlet, top): the viscosity of the cell beside them.
    // Evaluated on the face, mu(I) p_f/(rho |D|) takes the face's strain rate,
    // from which the zero-gradient velocity drops the normal derivatives, so
    // dense material at the outlet (phi > phi_min) had nut = maxNut there, and
    // the explicit part of the stress, rho nut dev2(T(grad U)), on the outlet
    // face accelerated the outlet's axis cell by ~1e7 m/s2 in one step (the
    // outlet blow-ups of README "Open").  Walls keep their own face value
    // (wallViscosity face) or take the wall cell's too (wallViscosity cell):
    // the Johnson-Jackson wall conditions read it.
    forAll(nut_.boundaryField(), patchi)
    {
        const fvPatch& p = nut_.boundaryField()[patchi].patch();
        const bool wall = isA<wallFvPatch>(p);
        if (!polyPatch::constraintType(p.type()) && (!wall || wallViscosityCell_))
        {
            nut_.boundaryFieldRef()[patchi] == nut_.boundaryField()[patchi].patchInternalField();
            nuFric_.boundaryFieldRef()[patchi] ==
                nuFric_.boundaryField()[patchi].patchInternalField();
        }
    }

    if (writeDiagnostics_)
    {
        g0prime_ = radialModel_->g0prime(alpha, alphaMinFriction_, alphaMax_);
        pfPrime_ =
            frictionalStressModel_->frictionalPressurePrime(phase_, alphaMinFriction_, alphaMax_);
    }
}

// SPDX-License-Identifier: GPL-3.0-or-later
// Copyright (C) 2026 the hopperfoam authors; links OpenFOAM (GPL-3.0), written from the equations.
#include "JohnsonJacksonWallSlipFvPatchVectorField.H"
#include "addToRunTimeSelectionTable.H"
#include "mathematicalConstants.H"
#include "unitConversion.H"
#include "granularWall.H"

namespace Foam
{
    makePatchTypeField
    (
        fvPatchVectorField,
        JohnsonJacksonWallSlipFvPatchVectorField
    );
}


Foam::JohnsonJacksonWallSlipFvPatchVectorField::
JohnsonJacksonWallSlipFvPatchVectorField
(
    const fvPatch& p,
    const DimensionedField<vector, volMesh>& iF
)
:
    partialSlipFvPatchVectorField(p, iF),
    specularity_(0),
    wallFrictionAngle_(0),
    wallTemperature_(false),
    kineticViscosity_(false)
{
    refValue() = Zero;
}


Foam::JohnsonJacksonWallSlipFvPatchVectorField::
JohnsonJacksonWallSlipFvPatchVectorField
(
    const fvPatch& p,
    const DimensionedField<vector, volMesh>& iF,
    const dictionary& dict
)
:
    partialSlipFvPatchVectorField(p, iF),
    specularity_(granularWall::checked(dict, "specularityCoefficient", 0, 1)),
    wallFrictionAngle_(granularWall::checked(dict, "wallFrictionAngle", 0, 89)),
    wallTemperature_(false),
    kineticViscosity_(false)
{
    const word temp(dict.lookupOrDefault<word>("temperature", "cell"));
    if (temp != "cell" && temp != "wall")
    {
        FatalIOErrorInFunction(dict)
            << "temperature " << temp << ": use cell (the wall cell's Theta) or wall "
            << "(the patch value)" << exit(FatalIOError);
    }
    wallTemperature_ = (temp == "wall");

    const word visc(dict.lookupOrDefault<word>("viscosity", "total"));
    if (visc != "total" && visc != "kinetic")
    {
        FatalIOErrorInFunction(dict)
            << "viscosity " << visc << ": use total or kinetic"
            << exit(FatalIOError);
    }
    kineticViscosity_ = (visc == "kinetic");

    // The wall is at rest: the reference (no-slip) value is zero.  This is
    // the initialisation the stock JohnsonJacksonParticleSlip forgets.
    refValue() = Zero;
    valueFraction() = 0;
    fvPatchVectorField::operator=(vectorField("value", dict, p.size()));
}


Foam::JohnsonJacksonWallSlipFvPatchVectorField::
JohnsonJacksonWallSlipFvPatchVectorField
(
    const JohnsonJacksonWallSlipFvPatchVectorField& ptf,
    const fvPatch& p,
    const DimensionedField<vector, volMesh>& iF,
    const fvPatchFieldMapper& mapper
)
:
    partialSlipFvPatchVectorField(ptf, p, iF, mapper),
    specularity_(ptf.specularity_),
    wallFrictionAngle_(ptf.wallFrictionAngle_),
    wallTemperature_(ptf.wallTemperature_),
    kineticViscosity_(ptf.kineticViscosity_)
{}


Foam::JohnsonJacksonWallSlipFvPatchVectorField::
JohnsonJacksonWallSlipFvPatchVectorField
(
    const JohnsonJacksonWallSlipFvPatchVectorField& ptf
)
:
    partialSlipFvPatchVectorField(ptf),
    specularity_(ptf.specularity_),
    wallFrictionAngle_(ptf.wallFrictionAngle_),
    wallTemperature_(ptf.wallTemperature_),
    kineticViscosity_(ptf.kineticViscosity_)
{}


Foam::JohnsonJacksonWallSlipFvPatchVectorField::
JohnsonJacksonWallSlipFvPatchVectorField
(
    const JohnsonJacksonWallSlipFvPatchVectorField& ptf,
    const DimensionedField<vector, volMesh>& iF
)
:
    partialSlipFvPatchVectorField(ptf, iF),
    specularity_(ptf.specularity_),
    wallFrictionAngle_(ptf.wallFrictionAngle_),
    wallTemperature_(ptf.wallTemperature_),
    kineticViscosity_(ptf.kineticViscosity_)
{}


Foam::tmp<Foam::scalarField>
Foam::JohnsonJacksonWallSlipFvPatchVectorField::coulombLimit() const
{
    const fvPatch& p = patch();
    if (wallFrictionAngle_ <= 0)
    {
        return tmp<scalarField>::New(p.size(), Zero);
    }
    const phaseModel& ph = granularWall::phase(p, internalField().group());
    const word pfName(IOobject::groupName("pf", ph.name()));
    if (!p.boundaryMesh().mesh().foundObject<volScalarField>(pfName))
    {
        FatalErrorInFunction
            << "wallFrictionAngle " << wallFrictionAngle_ << " on patch " << p.name()
            << " needs the frictional pressure " << pfName << ", which the project's "
            << "ChialvoSundaresanKineticTheory provides: select it, or set "
            << "wallFrictionAngle 0" << exit(FatalError);
    }
    const scalarField pf(max(granularWall::field<scalar>(p, ph, "pf").patchInternalField(),
                             scalar(0)));
    const scalarField rho
    (
        p.lookupPatchField<volScalarField, scalar>
        (
            IOobject::groupName("thermo:rho", ph.name())
        )
    );
    return pf*tan(degToRad(wallFrictionAngle_))/rho;
}


Foam::tmp<Foam::scalarField>
Foam::JohnsonJacksonWallSlipFvPatchVectorField::slipValueFraction() const
{
    const fvPatch& p = patch();
    const phaseModel& ph = granularWall::phase(p, internalField().group());
    const scalar alphaMax =
        granularWall::kineticTheoryCoeffs(p, ph).get<scalar>("alphaMax");

    const scalarField alpha(p.lookupPatchField<volScalarField, scalar>(ph.volScalarField::name()));
    const scalarField g0(granularWall::field<scalar>(p, ph, "gs0"));
    const fvPatchScalarField& ThetaP(granularWall::field<scalar>(p, ph, "Theta"));
    scalarField Theta(wallTemperature_ ? scalarField(ThetaP) : ThetaP.patchInternalField()());
    Theta = max(Theta, scalar(0));
    scalarField nu(granularWall::field<scalar>(p, ph, "nut"));
    if (kineticViscosity_)
    {
        nu -= granularWall::field<scalar>(p, ph, "nuFric");
    }

    // Per unit particle density: A = nu deltaCoeffs (the momentum equation's
    // wall stress per unit velocity jump), k (collisional), T (Coulomb limit)
    const scalarField A(max(nu, scalar(0))*p.deltaCoeffs());
    const scalarField k
    (
        constant::mathematical::pi*sqrt(3.0)/6.0
       *specularity_*max(alpha, scalar(0))*g0*sqrt(Theta)/alphaMax
    );
    const scalarField T(coulombLimit());

    // Tangential velocity of the wall cell (the partial slip acts on it)
    const vectorField n(p.nf());
    const vectorField Uc(patchInternalField());
    const scalarField ut(mag(Uc - n*(n & Uc)));

    tmp<scalarField> tf(new scalarField(p.size()));
    scalarField& f = tf.ref();
    forAll(f, facei)
    {
        const scalar Ak = A[facei] + k[facei];
        if (Ak <= VSMALL)
        {
            f[facei] = 0;       // nothing to transmit a stress: free slip
        }
        else if (ut[facei] <= VSMALL)
        {
            f[facei] = T[facei] > 0 ? 1 : k[facei]/Ak;
        }
        else
        {
            const scalar us = max(A[facei]*ut[facei] - T[facei], scalar(0))/Ak;
            f[facei] = 1 - us/ut[facei];
        }
    }
    return tf;
}


void Foam::JohnsonJacksonWallSlipFvPatchVectorField::updateCoeffs()
{
    if (updated())
    {
        return;
    }
    valueFraction() = slipValueFraction();
    partialSlipFvPatchVectorField::updateCoeffs();
}


void Foam::JohnsonJacksonWallSlipFvPatchVectorField::write(Ostream& os) const
{
    fvPatchVectorField::write(os);
    os.writeEntry("specularityCoefficient", specularity_);
    os.writeEntry("wallFrictionAngle", wallFrictionAngle_);
    os.writeEntry("temperature", word(wallTemperature_ ? "wall" : "cell"));
    os.writeEntry("viscosity", word(kineticViscosity_ ? "kinetic" : "total"));
    writeEntry("value", os);
}

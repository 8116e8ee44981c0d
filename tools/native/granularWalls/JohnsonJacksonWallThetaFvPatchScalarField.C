// SPDX-License-Identifier: GPL-3.0-or-later
// Copyright (C) 2026 the hopperfoam authors; links OpenFOAM (GPL-3.0), written from the equations.
#include "JohnsonJacksonWallThetaFvPatchScalarField.H"
#include "addToRunTimeSelectionTable.H"
#include "mathematicalConstants.H"
#include "granularWall.H"

namespace Foam
{
    makePatchTypeField
    (
        fvPatchScalarField,
        JohnsonJacksonWallThetaFvPatchScalarField
    );
}


Foam::JohnsonJacksonWallThetaFvPatchScalarField::
JohnsonJacksonWallThetaFvPatchScalarField
(
    const fvPatch& p,
    const DimensionedField<scalar, volMesh>& iF
)
:
    mixedFvPatchScalarField(p, iF),
    specularity_(0),
    restitution_(0)
{}


Foam::JohnsonJacksonWallThetaFvPatchScalarField::
JohnsonJacksonWallThetaFvPatchScalarField
(
    const fvPatch& p,
    const DimensionedField<scalar, volMesh>& iF,
    const dictionary& dict
)
:
    mixedFvPatchScalarField(p, iF),
    specularity_(granularWall::checked(dict, "specularityCoefficient", 0, 1)),
    restitution_(granularWall::checked(dict, "restitutionCoefficient", SMALL, 1 - SMALL))
{
    fvPatchScalarField::operator=(scalarField("value", dict, p.size()));
    refValue() = *this;
    refGrad() = 0;
    valueFraction() = 1;
}


Foam::JohnsonJacksonWallThetaFvPatchScalarField::
JohnsonJacksonWallThetaFvPatchScalarField
(
    const JohnsonJacksonWallThetaFvPatchScalarField& ptf,
    const fvPatch& p,
    const DimensionedField<scalar, volMesh>& iF,
    const fvPatchFieldMapper& mapper
)
:
    mixedFvPatchScalarField(ptf, p, iF, mapper),
    specularity_(ptf.specularity_),
    restitution_(ptf.restitution_)
{}


Foam::JohnsonJacksonWallThetaFvPatchScalarField::
JohnsonJacksonWallThetaFvPatchScalarField
(
    const JohnsonJacksonWallThetaFvPatchScalarField& ptf
)
:
    mixedFvPatchScalarField(ptf),
    specularity_(ptf.specularity_),
    restitution_(ptf.restitution_)
{}


Foam::JohnsonJacksonWallThetaFvPatchScalarField::
JohnsonJacksonWallThetaFvPatchScalarField
(
    const JohnsonJacksonWallThetaFvPatchScalarField& ptf,
    const DimensionedField<scalar, volMesh>& iF
)
:
    mixedFvPatchScalarField(ptf, iF),
    specularity_(ptf.specularity_),
    restitution_(ptf.restitution_)
{}


bool Foam::JohnsonJacksonWallThetaFvPatchScalarField::equilibrium() const
{
    const phaseModel& ph = granularWall::phase(patch(), internalField().group());
    return granularWall::kineticTheoryCoeffs(patch(), ph).get<bool>("equilibrium");
}


Foam::tmp<Foam::scalarField>
Foam::JohnsonJacksonWallThetaFvPatchScalarField::equilibriumValue() const
{
    const phaseModel& ph = granularWall::phase(patch(), internalField().group());
    // The wall is at rest: the slip velocity is the particles' wall velocity
    const vectorField& Uw = granularWall::field<vector>(patch(), ph, "U");
    return (2.0/3.0)*specularity_*magSqr(Uw)/(1 - sqr(restitution_));
}


void Foam::JohnsonJacksonWallThetaFvPatchScalarField::setEquilibriumValue()
{
    if (!equilibrium())
    {
        return;  // mixed semantics: the balance acts through updateCoeffs
    }
    scalarField::operator=(equilibriumValue());
    refValue() = *this;
    valueFraction() = 1;
}


void Foam::JohnsonJacksonWallThetaFvPatchScalarField::updateCoeffs()
{
    if (updated())
    {
        return;
    }

    const fvPatch& p = patch();
    const phaseModel& ph = granularWall::phase(p, internalField().group());
    const scalar alphaMax =
        granularWall::kineticTheoryCoeffs(p, ph).get<scalar>("alphaMax");
    const scalarField alpha(p.lookupPatchField<volScalarField, scalar>(ph.volScalarField::name()));
    const scalarField g0(granularWall::field<scalar>(p, ph, "gs0"));
    const scalarField kappa(granularWall::field<scalar>(p, ph, "kappa"));
    const scalarField rho
    (
        p.lookupPatchField<volScalarField, scalar>
        (
            IOobject::groupName("thermo:rho", ph.name())
        )
    );
    const scalarField ThetaC(max(patchInternalField(), scalar(0)));

    // Conduction out of the wall into the flow balances the wall source:
    //   kappa (Theta_w - Theta_c) deltaCoeffs = B sqrt(Theta) (Theta_ref - Theta_w)
    // with B = (pi sqrt(3)/4)(1 - e_w^2) rho alpha g0/alpha_max and
    // Theta_ref = A/B |u_s|^2 the conduction-free value; sqrt(Theta) taken
    // in the cell.  So Theta_w = f Theta_ref + (1 - f) Theta_c, f = c/(c + delta).
    const scalar pi = constant::mathematical::pi;
    refValue() = equilibriumValue();
    refGrad() = 0;
    const scalarField c
    (
        pi*sqrt(3.0)/4.0*(1 - sqr(restitution_))*rho*max(alpha, scalar(0))*g0
       *sqrt(ThetaC)/max(alphaMax*kappa, SMALL)
    );
    valueFraction() = c/(c + p.deltaCoeffs());

    mixedFvPatchScalarField::updateCoeffs();
}


void Foam::JohnsonJacksonWallThetaFvPatchScalarField::operator=(const UList<scalar>&)
{
    setEquilibriumValue();
}


void Foam::JohnsonJacksonWallThetaFvPatchScalarField::operator=(const fvPatchScalarField&)
{
    setEquilibriumValue();
}


void Foam::JohnsonJacksonWallThetaFvPatchScalarField::operator=(const scalar&)
{
    setEquilibriumValue();
}


void Foam::JohnsonJacksonWallThetaFvPatchScalarField::write(Ostream& os) const
{
    fvPatchScalarField::write(os);
    os.writeEntry("specularityCoefficient", specularity_);
    os.writeEntry("restitutionCoefficient", restitution_);
    writeEntry("value", os);
}

#include "JohnsonJacksonWallSlipFvPatchVectorField.H"
#include "addToRunTimeSelectionTable.H"
#include "mathematicalConstants.H"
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
    kineticViscosity_(false)
{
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
    kineticViscosity_(ptf.kineticViscosity_)
{}


Foam::tmp<Foam::scalarField>
Foam::JohnsonJacksonWallSlipFvPatchVectorField::slipValueFraction() const
{
    const fvPatch& p = patch();
    const phaseModel& ph = granularWall::phase(p, internalField().group());
    const scalar alphaMax =
        granularWall::kineticTheoryCoeffs(p, ph).get<scalar>("alphaMax");

    const scalarField alpha(p.lookupPatchField<volScalarField, scalar>(ph.volScalarField::name()));
    const scalarField g0(granularWall::field<scalar>(p, ph, "gs0"));
    const scalarField Theta(max(granularWall::field<scalar>(p, ph, "Theta"), scalar(0)));
    scalarField nu(granularWall::field<scalar>(p, ph, "nut"));
    if (kineticViscosity_)
    {
        nu -= granularWall::field<scalar>(p, ph, "nuFric");
    }

    const scalarField c
    (
        constant::mathematical::pi*sqrt(3.0)/6.0
       *specularity_*max(alpha, scalar(0))*g0*sqrt(Theta)
       /max(alphaMax*nu, SMALL)
    );
    return c/(c + p.deltaCoeffs());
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
    os.writeEntry("viscosity", word(kineticViscosity_ ? "kinetic" : "total"));
    writeEntry("value", os);
}

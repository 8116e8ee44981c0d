/*---------------------------------------------------------------------------*\
  hopperfoam: Johnson-Jackson (1987) particle slip at a wall.

Description
    The collisional wall shear stress of Johnson & Jackson (1987),

        tau_w = (pi sqrt(3)/6) phi' rho_p (alpha/alpha_max) g0 sqrt(Theta_w) u_s,

    (phi' the specularity coefficient, u_s the tangential slip velocity of the
    particles, Theta_w the granular temperature at the wall), imposed as a
    partial slip: the stress the momentum equation sees at the wall face,
    rho_p alpha nu (u_c - u_s) deltaCoeffs, equals tau_w when

        u_s = (1 - f) u_c,   f = c/(c + deltaCoeffs),
        c   = pi sqrt(3) phi' alpha g0 sqrt(Theta_w) / (6 alpha_max nu).

    nu is the particle viscosity the momentum equation uses at the wall
    (nut.particles, kinetic + frictional: "viscosity total", the default).
    "viscosity kinetic" uses nut - nuFric, as the stock v1912
    JohnsonJacksonParticleSlip does, which overstates the wall stress by
    nut/(nut - nuFric) where friction dominates.

    Unlike the stock condition, the reference value of the underlying
    partialSlip is initialised (to zero: the wall is at rest): the stock
    dictionary constructor leaves it uninitialised, and the wall velocity
    becomes valueFraction x garbage (a floating-point exception at step 2).

Usage
    wall
    {
        type                    JohnsonJacksonWallSlip;
        specularityCoefficient  0.1;
        viscosity               total;      // or kinetic
        value                   uniform (0 0 0);
    }
\*---------------------------------------------------------------------------*/

#ifndef JohnsonJacksonWallSlipFvPatchVectorField_H
#define JohnsonJacksonWallSlipFvPatchVectorField_H

#include "partialSlipFvPatchFields.H"

namespace Foam
{

class JohnsonJacksonWallSlipFvPatchVectorField
:
    public partialSlipFvPatchVectorField
{
    //- Specularity coefficient phi' in [0, 1]
    scalar specularity_;

    //- Use the kinetic part of the viscosity only (stock behaviour)
    bool kineticViscosity_;

public:

    TypeName("JohnsonJacksonWallSlip");

    JohnsonJacksonWallSlipFvPatchVectorField
    (
        const fvPatch&,
        const DimensionedField<vector, volMesh>&
    );

    JohnsonJacksonWallSlipFvPatchVectorField
    (
        const fvPatch&,
        const DimensionedField<vector, volMesh>&,
        const dictionary&
    );

    JohnsonJacksonWallSlipFvPatchVectorField
    (
        const JohnsonJacksonWallSlipFvPatchVectorField&,
        const fvPatch&,
        const DimensionedField<vector, volMesh>&,
        const fvPatchFieldMapper&
    );

    JohnsonJacksonWallSlipFvPatchVectorField
    (
        const JohnsonJacksonWallSlipFvPatchVectorField&
    );

    JohnsonJacksonWallSlipFvPatchVectorField
    (
        const JohnsonJacksonWallSlipFvPatchVectorField&,
        const DimensionedField<vector, volMesh>&
    );

    virtual tmp<fvPatchVectorField> clone() const
    {
        return tmp<fvPatchVectorField>
        (
            new JohnsonJacksonWallSlipFvPatchVectorField(*this)
        );
    }

    virtual tmp<fvPatchVectorField> clone
    (
        const DimensionedField<vector, volMesh>& iF
    ) const
    {
        return tmp<fvPatchVectorField>
        (
            new JohnsonJacksonWallSlipFvPatchVectorField(*this, iF)
        );
    }

    //- The value fraction f from the current wall fields
    tmp<scalarField> slipValueFraction() const;

    virtual void updateCoeffs();

    virtual void write(Ostream&) const;
};

} // End namespace Foam

#endif

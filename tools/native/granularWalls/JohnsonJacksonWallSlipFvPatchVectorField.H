// SPDX-License-Identifier: GPL-3.0-or-later
// Copyright (C) 2026 the hopperfoam authors; links OpenFOAM (GPL-3.0), written from the equations.
/*---------------------------------------------------------------------------*\
  hopperfoam: Johnson-Jackson (1987) particle slip at a wall.

Description
    The wall shear stress of Johnson & Jackson (1987), a collisional part
    linear in the slip velocity plus a Coulomb (frictional) part,

        tau_w = k u_s + N_f tan(delta_w) u_s/|u_s|,
        k     = (pi sqrt(3)/6) phi' rho_p (alpha/alpha_max) g0 sqrt(Theta),

    (phi' the specularity coefficient, u_s the tangential slip velocity of the
    particles, N_f the frictional normal stress at the wall, here the
    frictional pressure p_f of the wall cell (pf.particles, written by the
    project's ChialvoSundaresanKineticTheory), delta_w the angle of wall
    friction, a material property measured in a shear cell), imposed as a
    partial slip.  The stress the momentum equation sees at the wall face is
    rho_p nu (u_c - u_s) deltaCoeffs = A (u_c - u_s); it equals tau_w when

        |u_s| = max(A |u_c| - N_f tan(delta_w), 0) / (A + k),

    u_c the tangential velocity of the wall cell.  Where the stress needed to
    hold the material at rest, A |u_c|, is below the Coulomb limit, the wall
    holds it (u_s = 0).  Without friction (delta_w = 0) this is
    u_s = (1 - f) u_c, f = c/(c + deltaCoeffs), c = k/(rho_p nu).

    Theta in k: "temperature cell" (the default) takes the granular
    temperature of the wall cell, as seed 002's model does with the
    algebraic temperature; "temperature wall" takes the patch value (the
    JohnsonJacksonWallTheta balance, which with the algebraic model is
    (2/3) phi' |u_s|^2/(1 - e_w^2), 10^3-10^5 times the cell's in a dense,
    slowly sheared hopper: a no-slip wall).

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
        wallFrictionAngle       15.3;       // deg, delta_w (0: collisional only)
        temperature             cell;       // or wall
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

    //- Angle of wall friction delta_w [deg] in [0, 90)
    scalar wallFrictionAngle_;

    //- Take Theta from the patch (wall balance) instead of the wall cell
    bool wallTemperature_;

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

    //- The value fraction f = 1 - |u_s|/|u_c| from the current wall fields
    tmp<scalarField> slipValueFraction() const;

    //- The Coulomb limit N_f tan(delta_w) / rho_p per face [m2/s2]
    tmp<scalarField> coulombLimit() const;

    virtual void updateCoeffs();

    virtual void write(Ostream&) const;
};

} // End namespace Foam

#endif

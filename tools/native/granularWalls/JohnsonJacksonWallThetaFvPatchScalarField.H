// SPDX-License-Identifier: GPL-3.0-or-later
// Copyright (C) 2026 the hopperfoam authors; links OpenFOAM (GPL-3.0), written from the equations.
/*---------------------------------------------------------------------------*\
  hopperfoam: Johnson-Jackson (1987) granular temperature at a wall.

Description
    The wall balance of fluctuation energy of Johnson & Jackson (1987):

        -kappa dTheta/dn = (pi sqrt(3)/6) phi' rho_p (alpha/alpha_max) g0 sqrt(Theta) |u_s|^2
                         - (pi sqrt(3)/4) (1 - e_w^2) rho_p (alpha/alpha_max) g0 Theta^(3/2)

    (generation by slip minus dissipation by inelastic particle-wall
    collisions; phi' specularity, e_w particle-wall restitution, u_s the slip
    velocity).

    With a transported granular temperature (equilibrium off) it is the mixed
    condition that follows from the balance (as in the literature and the
    stock v1912 JohnsonJacksonParticleTheta).

    With the algebraic model (equilibrium on) there is no Theta equation and
    no conduction anywhere: kineticTheoryModel assigns Theta from the local
    production = dissipation balance, and the stock (mixed) condition ignores
    that assignment, so its wall value stays at the 0/ value for the whole
    run.  Dropping the conduction term in the wall balance as well, the wall
    value follows from generation = dissipation:

        Theta_w = (2/3) phi' |u_s|^2 / (1 - e_w^2)

    which this condition sets whenever the model assigns the field (and
    which is the kappa -> 0 limit of the mixed condition).  e_w must be < 1.

Usage
    wall
    {
        type                        JohnsonJacksonWallTheta;
        specularityCoefficient      0.1;
        restitutionCoefficient      0.8;
        value                       uniform 0;
    }
\*---------------------------------------------------------------------------*/

#ifndef JohnsonJacksonWallThetaFvPatchScalarField_H
#define JohnsonJacksonWallThetaFvPatchScalarField_H

#include "mixedFvPatchFields.H"

namespace Foam
{

class JohnsonJacksonWallThetaFvPatchScalarField
:
    public mixedFvPatchScalarField
{
    //- Specularity coefficient phi' in [0, 1]
    scalar specularity_;

    //- Particle-wall restitution coefficient e_w in (0, 1)
    scalar restitution_;

    //- Set the conduction-free wall balance value from the current slip
    void setEquilibriumValue();

    //- Is the phase's granular temperature algebraic (equilibrium on)?
    bool equilibrium() const;

public:

    TypeName("JohnsonJacksonWallTheta");

    JohnsonJacksonWallThetaFvPatchScalarField
    (
        const fvPatch&,
        const DimensionedField<scalar, volMesh>&
    );

    JohnsonJacksonWallThetaFvPatchScalarField
    (
        const fvPatch&,
        const DimensionedField<scalar, volMesh>&,
        const dictionary&
    );

    JohnsonJacksonWallThetaFvPatchScalarField
    (
        const JohnsonJacksonWallThetaFvPatchScalarField&,
        const fvPatch&,
        const DimensionedField<scalar, volMesh>&,
        const fvPatchFieldMapper&
    );

    JohnsonJacksonWallThetaFvPatchScalarField
    (
        const JohnsonJacksonWallThetaFvPatchScalarField&
    );

    JohnsonJacksonWallThetaFvPatchScalarField
    (
        const JohnsonJacksonWallThetaFvPatchScalarField&,
        const DimensionedField<scalar, volMesh>&
    );

    virtual tmp<fvPatchScalarField> clone() const
    {
        return tmp<fvPatchScalarField>
        (
            new JohnsonJacksonWallThetaFvPatchScalarField(*this)
        );
    }

    virtual tmp<fvPatchScalarField> clone
    (
        const DimensionedField<scalar, volMesh>& iF
    ) const
    {
        return tmp<fvPatchScalarField>
        (
            new JohnsonJacksonWallThetaFvPatchScalarField(*this, iF)
        );
    }

    //- Wall value of the conduction-free balance: (2/3) phi' |u_s|^2/(1 - e_w^2)
    tmp<scalarField> equilibriumValue() const;

    //- Mixed coefficients of the full balance (transported Theta)
    virtual void updateCoeffs();

    virtual void write(Ostream&) const;

    // Assignment: the algebraic model assigns Theta; the wall takes its
    // own balance instead (with a transported Theta, mixed semantics: no-op)
    virtual void operator=(const UList<scalar>&);
    virtual void operator=(const fvPatchScalarField&);
    virtual void operator=(const scalar&);
};

} // End namespace Foam

#endif

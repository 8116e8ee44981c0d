// SPDX-License-Identifier: GPL-3.0-or-later
// Copyright (C) 2026 the hopperfoam authors; links OpenFOAM (GPL-3.0), written from the equations.
/*---------------------------------------------------------------------------*\
  hopperfoam: a volScalarField whose every cell and boundary face value is a
  pointwise function of another field's value there (closures of phi only).
\*---------------------------------------------------------------------------*/

#ifndef hopperfoamPointwiseField_H
#define hopperfoamPointwiseField_H

#include "volFields.H"

namespace Foam
{
namespace hopperfoam
{

template<class Op>
tmp<volScalarField> pointwise
(
    const volScalarField& x,
    const word& name,
    const dimensionSet& dims,
    const Op& op
)
{
    tmp<volScalarField> tf
    (
        new volScalarField
        (
            IOobject
            (
                name,
                x.time().timeName(),
                x.mesh(),
                IOobject::NO_READ,
                IOobject::NO_WRITE,
                false
            ),
            x.mesh(),
            dimensionedScalar(dims, Zero)
        )
    );
    volScalarField& f = tf.ref();
    scalarField& fi = f.primitiveFieldRef();
    forAll(fi, celli)
    {
        fi[celli] = op(x[celli]);
    }
    volScalarField::Boundary& fb = f.boundaryFieldRef();
    forAll(fb, patchi)
    {
        const fvPatchScalarField& xp = x.boundaryField()[patchi];
        fvPatchScalarField& fp = fb[patchi];
        forAll(fp, facei)
        {
            fp[facei] = op(xp[facei]);
        }
    }
    return tf;
}

} // End namespace hopperfoam
} // End namespace Foam

#endif

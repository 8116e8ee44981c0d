// SPDX-License-Identifier: GPL-3.0-or-later
// Copyright (C) 2026 the hopperfoam authors; links OpenFOAM (GPL-3.0), written from the equations.
/*---------------------------------------------------------------------------*\
  hopperfoam: what both Johnson-Jackson wall conditions need to know about
  the granular phase of twoPhaseEulerFoam (v1912 API).
\*---------------------------------------------------------------------------*/

#ifndef hopperfoamGranularWall_H
#define hopperfoamGranularWall_H

#include "fvPatchFields.H"
#include "twoPhaseSystem.H"
#include "IOdictionary.H"

namespace Foam
{
namespace granularWall
{

//- The phase whose field this patch field belongs to (U.particles -> particles)
inline const phaseModel& phase(const fvPatch& p, const word& group)
{
    const twoPhaseSystem& fluid =
        p.boundaryMesh().mesh().lookupObject<twoPhaseSystem>("phaseProperties");
    return fluid.phase1().name() == group ? fluid.phase1() : fluid.phase2();
}

//- The coefficients of the phase's kinetic-theory RAS model: <RASModel>Coeffs
//  (kineticTheoryCoeffs for v1912's model, ChialvoSundaresanKineticTheoryCoeffs
//  for the project's), which both hold alphaMax and equilibrium
inline const dictionary& kineticTheoryCoeffs(const fvPatch& p, const phaseModel& ph)
{
    const dictionary& ras = p.boundaryMesh().mesh()
        .lookupObject<IOdictionary>
        (
            IOobject::groupName("turbulenceProperties", ph.name())
        )
        .subDict("RAS");
    return ras.subDict(ras.get<word>("RASModel") + "Coeffs");
}

//- A patch field of the phase, e.g. field(p, ph, "gs0") -> gs0.particles
template<class Type>
inline const fvPatchField<Type>& field(const fvPatch& p, const phaseModel& ph, const word& name)
{
    return p.lookupPatchField<GeometricField<Type, fvPatchField, volMesh>, Type>
    (
        IOobject::groupName(name, ph.name())
    );
}

//- Check a coefficient read from a dictionary against [lo, hi]
inline scalar checked(const dictionary& dict, const word& key, scalar lo, scalar hi)
{
    const scalar v = dict.get<scalar>(key);
    if (v < lo || v > hi)
    {
        FatalIOErrorInFunction(dict)
            << key << " = " << v << " must lie in [" << lo << ", " << hi << "]"
            << exit(FatalIOError);
    }
    return v;
}

} // End namespace granularWall
} // End namespace Foam

#endif

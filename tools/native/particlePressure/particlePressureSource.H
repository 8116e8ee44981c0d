// SPDX-License-Identifier: GPL-3.0-or-later
// Copyright (C) 2026 the hopperfoam authors; links OpenFOAM (GPL-3.0), written from the equations.
/*---------------------------------------------------------------------------*\
  hopperfoam: a particle model that can say what its pressure is.

  twoPhaseEulerFoam's phaseCompressibleTurbulenceModel exposes only the
  derivative pPrime = d p_s/d alpha of the particle pressure.  The consistent
  particle-pressure face force (particlePressureForce.H) needs p_s itself,
  the kinetic part PsCoeff(alpha) Theta plus the frictional p_f(alpha), on the
  cells and, from the patches' own alpha and Theta, on the boundary faces.  A
  model that provides it derives from this interface as well; the solver finds
  it by a cross-cast from its turbulence model.
\*---------------------------------------------------------------------------*/

#ifndef hopperfoamParticlePressureSource_H
#define hopperfoamParticlePressureSource_H

#include "volFields.H"

namespace Foam
{
namespace hopperfoam
{

class particlePressureSource
{
public:

    virtual ~particlePressureSource() = default;

    //- The particle pressure p_s = p_kinetic + p_f [Pa] at the present alpha
    //  and Theta, its boundary values from the patch values
    virtual tmp<volScalarField> particlePressure() const = 0;

    //- Whether the model writes its closures (then the force is written too)
    virtual bool writesDiagnostics() const = 0;
};

} // End namespace hopperfoam
} // End namespace Foam

#endif

// SPDX-License-Identifier: GPL-3.0-or-later
// Copyright (C) 2026 the hopperfoam authors; links OpenFOAM (GPL-3.0), written from the equations.
/*---------------------------------------------------------------------------*\
  hopperfoam: which particle-pressure face force twoPhaseEulerFoam forms, and
  what that means for the phase-fraction equation (issue 40).

  system/fvSolution, PIMPLE { particlePressureForce linearised | consistent; }

  linearised (v1912's, the default when absent): on a face f between cells P
  and N the particle phase feels

      F_f = interpolate(pPrime)_f (alpha_N - alpha_P) |d|^-1,

  pPrime = d p_s/d alpha.  That is the drop of p_s across the face only where
  p_s is nearly linear over it; where the Johnson-Jackson p_f falls from the
  bed's value to zero within one cell (a free surface, the arch over the
  orifice) it is several times the drop, and it leaves out the dp_s/dTheta
  grad(Theta) part of the kinetic pressure.

  consistent: F_f = (p_s,N - p_s,P) |d|^-1 (the face-normal gradient of p_s),
  from the same p_s(alpha, Theta) the model's pPrime differentiates.

  The phase-fraction equation (implicitPhasePressure yes).  v1912 takes the
  explicit linearised force out of the relative flux phir and puts it back as
  an implicit Laplacian of alpha, which is what keeps a stiff p_f stable.
  With the consistent force the relative flux keeps it, and the same Laplacian
  enters as a deferred correction: its flux at the new alpha minus its flux at
  the present alpha, weighted alike, so that it vanishes as alpha converges
  (within a time step's outer correctors, and in any steady state).
\*---------------------------------------------------------------------------*/

#ifndef hopperfoamParticlePressureForm_H
#define hopperfoamParticlePressureForm_H

#include "fvMesh.H"
#include "surfaceFields.H"

namespace Foam
{
namespace hopperfoam
{

//- True for PIMPLE { particlePressureForce consistent; }, false for
//  linearised or no entry; any other word is an error naming the choices
inline bool consistentParticlePressure(const fvMesh& mesh)
{
    const dictionary& pimple = mesh.solutionDict().subDict("PIMPLE");
    const word form(pimple.lookupOrDefault<word>("particlePressureForce", "linearised"));
    if (form == "consistent")
    {
        return true;
    }
    if (form != "linearised")
    {
        FatalIOErrorInFunction(pimple)
            << "particlePressureForce " << form << ": choose linearised (v1912's"
            << " interpolate(pPrime) snGrad(alpha)) or consistent (the face-normal"
            << " gradient of the particle pressure)" << exit(FatalIOError);
    }
    return false;
}


//- The implicit phase pressure's explicit part in the phase-fraction
//  equation.  phiP is the implicit Laplacian's diffusivity times the face
//  gradient of the present alpha (times |Sf|).  linearised: added to the
//  relative flux phir (v1912: it cancels the explicit linearised force there);
//  returns nothing.  consistent: phir is left alone and the deferred flux
//  alpha1alpha2f phiP is returned, to be added to the phase-fraction flux
//  beside the Laplacian, whose own flux has the same weight.
inline tmp<surfaceScalarField> particlePressureAlphaFlux
(
    surfaceScalarField& phir,
    const surfaceScalarField& phiP,
    const surfaceScalarField& alpha1alpha2f
)
{
    if (!consistentParticlePressure(phir.mesh()))
    {
        phir += phiP;
        return tmp<surfaceScalarField>();
    }
    return tmp<surfaceScalarField>::New("alphaPhiPDeferred", alpha1alpha2f*phiP);
}

} // End namespace hopperfoam
} // End namespace Foam

#endif

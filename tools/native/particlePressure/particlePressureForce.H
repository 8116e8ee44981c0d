// SPDX-License-Identifier: GPL-3.0-or-later
// Copyright (C) 2026 the hopperfoam authors; links OpenFOAM (GPL-3.0), written from the equations.
/*---------------------------------------------------------------------------*\
  hopperfoam: the particle phase's particle-pressure face force in
  twoPhaseEulerFoam's momentum, in both formulations (issue 40; the forms are
  described in particlePressureForm.H).

  The solver forms the particle phase's face force, with the particle pressure
  in it as Df snGrad(alpha) |Sf|:

      pU  (cell-centred momentum): phiF = interpolate(rAU (D + pPrime)) snGrad(alpha) |Sf| + ...
      pUf (faceMomentum):          Ff   = interpolate(D + pPrime) snGrad(alpha) |Sf| + ...

  and calls correctParticlePressureForce right after.  With the consistent
  form the linearised particle-pressure part is replaced by

      pU:  interpolate(alpha rAU)/interpolate(alpha) snGrad(p_s) |Sf|
      pUf: snGrad(p_s) |Sf|

  (the turbulent dispersion D, the lift and wall-lubrication parts stay).  At
  a write time of a model that writes its closures, the face force per unit
  volume the particles feel [Pa/m] (particleFaceForce.<phase>: snGrad(p_s), or
  interpolate(pPrime) snGrad(alpha) in the linearised form, rAU-weighted as
  the solver weights it) is written beside the p_s it is compared with
  (ps.<phase>), in either form: hopperfoam.face_force reads them.
\*---------------------------------------------------------------------------*/

#ifndef hopperfoamParticlePressureForce_H
#define hopperfoamParticlePressureForce_H

#include "particlePressureForm.H"
#include "particlePressureSource.H"
#include "phaseModel.H"
#include "phaseCompressibleTurbulenceModel.H"
#include "surfaceInterpolate.H"
#include "fvcSnGrad.H"

namespace Foam
{
namespace hopperfoam
{

//- F: the particle phase's face force as the solver formed it; rAU: the
//  phase's 1/A (pU) or nullptr (pUf, whose force is not rAU-weighted yet)
inline void correctParticlePressureForce
(
    surfaceScalarField& F,
    const phaseModel& phase,
    const surfaceScalarField& snGradAlphaMagSf,
    const volScalarField* rAU
)
{
    const fvMesh& mesh = F.mesh();
    const bool consistent = consistentParticlePressure(mesh);
    const particlePressureSource* source =
        dynamic_cast<const particlePressureSource*>(&phase.turbulence());
    const bool write = source && source->writesDiagnostics() && mesh.time().writeTime();
    if (!consistent && !write)
    {
        return;
    }
    if (!source)
    {
        FatalErrorInFunction
            << "particlePressureForce consistent needs the particle pressure itself:"
            << " phase " << phase.name() << "'s model " << phase.turbulence().type()
            << " does not provide it (hopperfoam's ChialvoSundaresanKineticTheory does);"
            << " use particlePressureForce linearised with this model" << exit(FatalError);
    }

    const volScalarField pPrime(phase.turbulence().pPrime());
    const volScalarField ps(source->particlePressure());
    const surfaceScalarField snGradPs(fvc::snGrad(ps));

    // the weight the solver gives the force on each face, and the linearised
    // particle-pressure part it formed with it
    tmp<surfaceScalarField> tw;
    tmp<surfaceScalarField> tlin;
    if (rAU)
    {
        // the face's 1/A as the solver weights the phase's other face forces
        // (pressure, buoyancy: interpolate(max(alpha, residualAlpha) rAU), per
        // unit face alpha), so that p_s balances them face by face: across a
        // free surface the dense cell's 1/A.  The linear interpolate of 1/A
        // gave the empty cell's, thousands of times the bed's (every
        // cell-centred run diverged within 1e-4 s); the reciprocal of the
        // interpolate of A left a bed at rest moving at 1e-3 to 1e-2 m/s
        const volScalarField alphaBounded(max(phase, phase.residualAlpha()));
        tw = fvc::interpolate(alphaBounded*(*rAU))/fvc::interpolate(alphaBounded);
        tlin = fvc::interpolate((*rAU)*pPrime);
    }
    else
    {
        tw = surfaceScalarField::New("one", mesh, dimensionedScalar("one", dimless, 1.0));
        tlin = fvc::interpolate(pPrime);
    }

    if (consistent)
    {
        F += tw()*snGradPs*mesh.magSf() - tlin()*snGradAlphaMagSf;
    }

    if (write)
    {
        const IOobject io
        (
            IOobject::groupName("particleFaceForce", phase.name()),
            mesh.time().timeName(),
            mesh,
            IOobject::NO_READ,
            IOobject::NO_WRITE,
            false
        );
        surfaceScalarField force
        (
            io,
            consistent ? snGradPs : surfaceScalarField(tlin()/tw()*snGradAlphaMagSf/mesh.magSf())
        );
        force.write();
        volScalarField psOut
        (
            IOobject
            (
                IOobject::groupName("ps", phase.name()),
                mesh.time().timeName(),
                mesh,
                IOobject::NO_READ,
                IOobject::NO_WRITE,
                false
            ),
            ps
        );
        psOut.write();
    }
}

} // End namespace hopperfoam
} // End namespace Foam

#endif

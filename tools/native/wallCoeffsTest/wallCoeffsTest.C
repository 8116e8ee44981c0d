// SPDX-License-Identifier: GPL-3.0-or-later
// Copyright (C) 2026 the hopperfoam authors; links OpenFOAM (GPL-3.0), written from the equations.
/*---------------------------------------------------------------------------*\
  hopperfoam: evaluate the Johnson-Jackson wall conditions on a case and dump
  their inputs and outputs, face by face, for a test to check against the
  published formulas (tests/test_native.py).

  Reads the case at its latest time exactly as twoPhaseEulerFoam does (the
  solver's own createFields.H), corrects the granular phase once (g0, Theta
  with the wall balance, viscosities), then evaluates the slip condition of
  U.particles on every JohnsonJacksonWallSlip patch.  Lines start with
  "WALL" and hold, per face:

    patch alpha g0 Theta_w Theta_c nut nuFric deltaCoeff f pf_c rho
          Uold(3) Uc(3) n(3) Unew(3)

  Theta_w is the patch value of Theta, Theta_c and pf_c the wall cell's
  granular temperature and frictional pressure; Uold is the wall velocity
  before the update, Unew the one the slip condition produces from the cell
  value Uc with value fraction f.
\*---------------------------------------------------------------------------*/

#include "fvCFD.H"
#include "twoPhaseSystem.H"
#include "PhaseCompressibleTurbulenceModel.H"
#include "pimpleControl.H"
#include "fvOptions.H"
#include "JohnsonJacksonWallSlipFvPatchVectorField.H"

using namespace Foam;

int main(int argc, char *argv[])
{
    argList::noParallel();
    #include "setRootCase.H"
    #include "createTime.H"
    #include "createMesh.H"
    #include "createControl.H"
    #include "createFields.H"

    const word group(phase1.name());
    List<vectorField> Uold(mesh.boundary().size());
    forAll(U1.boundaryField(), patchi)
    {
        Uold[patchi] = U1.boundaryField()[patchi];
    }

    fluid.correctTurbulence();

    const volScalarField& gs0 =
        mesh.lookupObject<volScalarField>(IOobject::groupName("gs0", group));
    const volScalarField& Theta =
        mesh.lookupObject<volScalarField>(IOobject::groupName("Theta", group));
    const volScalarField& nut =
        mesh.lookupObject<volScalarField>(IOobject::groupName("nut", group));
    const volScalarField& nuFric =
        mesh.lookupObject<volScalarField>(IOobject::groupName("nuFric", group));
    const volScalarField& pf =
        mesh.lookupObject<volScalarField>(IOobject::groupName("pf", group));
    const volScalarField& rho = phase1.rho();

    label nPatches = 0;
    forAll(U1.boundaryField(), patchi)
    {
        if (!isA<JohnsonJacksonWallSlipFvPatchVectorField>(U1.boundaryField()[patchi]))
        {
            continue;
        }
        ++nPatches;
        auto& Up = refCast<JohnsonJacksonWallSlipFvPatchVectorField>
        (
            U1.boundaryFieldRef()[patchi]
        );
        const fvPatch& p = Up.patch();
        const scalarField f(Up.slipValueFraction());
        Up.updateCoeffs();
        Up.evaluate();
        const vectorField Uc(Up.patchInternalField());
        const vectorField n(p.nf());
        const scalarField ThetaC(Theta.boundaryField()[patchi].patchInternalField());
        const scalarField pfC(pf.boundaryField()[patchi].patchInternalField());

        forAll(p, facei)
        {
            Info<< "WALL " << p.name()
                << ' ' << alpha1.boundaryField()[patchi][facei]
                << ' ' << gs0.boundaryField()[patchi][facei]
                << ' ' << Theta.boundaryField()[patchi][facei]
                << ' ' << ThetaC[facei]
                << ' ' << nut.boundaryField()[patchi][facei]
                << ' ' << nuFric.boundaryField()[patchi][facei]
                << ' ' << p.deltaCoeffs()[facei]
                << ' ' << f[facei]
                << ' ' << pfC[facei]
                << ' ' << rho.boundaryField()[patchi][facei];
            for (const vector& v : {Uold[patchi][facei], Uc[facei], n[facei], Up[facei]})
            {
                Info<< ' ' << v.x() << ' ' << v.y() << ' ' << v.z();
            }
            Info<< nl;
        }
    }
    Info<< "PATCHES " << nPatches << nl << "End" << nl << endl;
    return 0;
}

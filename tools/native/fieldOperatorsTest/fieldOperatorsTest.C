// SPDX-License-Identifier: GPL-3.0-or-later
// Copyright (C) 2026 the hopperfoam authors; links OpenFOAM (GPL-3.0), written from the equations.
/*---------------------------------------------------------------------------*\
  hopperfoam: regression test for the __restrict__ aliasing defect.

  The GeometricField operators of OpenFOAM v1912 return an operand's storage
  as the result when that operand is a tmp (reuseTmp...); the element loops
  then read and write the same memory through pointers declared
  __restrict__.  GCC 12 at -O3 exploits the promise and, e.g., tensor & vector
  overwrites x before computing y and z from it.

  For each operator, the in-place (tmp-reusing) result is compared with a
  plain per-cell loop into separate storage.  Exit status 0: all operators
  agree (to round-off); 1 (a FatalError): at least one is wrong.  Runs on any mesh with the
  usual -case option; the field values are pseudo-random and independent of
  the geometry.
\*---------------------------------------------------------------------------*/

#include "fvCFD.H"
#include "Random.H"

using namespace Foam;

template<class Type>
tmp<GeometricField<Type, fvPatchField, volMesh>> randomField
(
    const fvMesh& mesh,
    const word& name,
    Random& rnd
)
{
    tmp<GeometricField<Type, fvPatchField, volMesh>> tfld
    (
        new GeometricField<Type, fvPatchField, volMesh>
        (
            IOobject(name, mesh.time().timeName(), mesh),
            mesh,
            dimensioned<Type>(dimless, Zero),
            calculatedFvPatchField<Type>::typeName
        )
    );
    auto& fld = tfld.ref();
    forAll(fld, i)
    {
        fld[i] = rnd.sample01<Type>() - 0.5*pTraits<Type>::one;
    }
    forAll(fld.boundaryField(), patchi)
    {
        auto& pf = fld.boundaryFieldRef()[patchi];
        forAll(pf, i)
        {
            pf[i] = rnd.sample01<Type>() - 0.5*pTraits<Type>::one;
        }
    }
    return tfld;
}


//- A tmp copy, whose storage an operator may reuse for its result
template<class Fld>
tmp<Fld> tmpOf(const Fld& fld)
{
    return tmp<Fld>(new Fld(fld.name(), fld));
}


//- Compare an operator's result with a per-cell reference; print the errors
template<class Type, class Reference>
bool check
(
    const word& op,
    const tmp<GeometricField<Type, fvPatchField, volMesh>>& tresult,
    const Reference& reference
)
{
    const auto& result = tresult();
    scalar err = 0;
    label nBad = 0;
    forAll(result, i)
    {
        const scalar e = mag(result[i] - reference(i));
        err = max(err, e);
        if (e > 1e-12) ++nBad;
    }
    Info<< "    " << op << ": max error " << err << " in " << nBad
        << " of " << result.size() << " cells" << nl;
    return err < 1e-12;
}


int main(int argc, char *argv[])
{
    argList::noParallel();
    #include "setRootCase.H"
    #include "createTime.H"
    #include "createMesh.H"

    Random rnd(1234);
    const volTensorField T(randomField<tensor>(mesh, "T", rnd));
    const volTensorField T2(randomField<tensor>(mesh, "T2", rnd));
    const volSymmTensorField S(randomField<symmTensor>(mesh, "S", rnd));
    const volVectorField b(randomField<vector>(mesh, "b", rnd));

    Info<< "GeometricField operators with tmp storage reuse, "
        << mesh.nCells() << " cells:" << nl;
    bool ok = true;

    ok = check("tensor & tmp<vector>", T & tmpOf(b),
               [&](label i){ return T[i] & b[i]; }) && ok;
    ok = check("symmTensor & tmp<vector>", S & tmpOf(b),
               [&](label i){ return S[i] & b[i]; }) && ok;
    ok = check("tmp<vector> & tensor", tmpOf(b) & T,
               [&](label i){ return b[i] & T[i]; }) && ok;
    ok = check("tmp<tensor> & tensor", tmpOf(T) & T2,
               [&](label i){ return T[i] & T2[i]; }) && ok;
    ok = check("tmp<tensor> & symmTensor", tmpOf(T) & S,
               [&](label i){ return T[i] & S[i]; }) && ok;
    // fvc::reconstruct's expression shape: inv(tmp<tensor>) & tmp<vector>
    ok = check("inv(tmp<tensor>) & tmp<vector>", inv(tmpOf(T)) & tmpOf(b),
               [&](label i){ return inv(T[i]) & b[i]; }) && ok;

    if (!ok)
    {
        // (returning 1 from main would not do: ~argList exits with 0)
        FatalErrorInFunction
            << "WRONG RESULTS: an operator disagrees with the reference"
            << exit(FatalError);
    }
    Info<< "ALL CORRECT" << nl << endl;
    return 0;
}

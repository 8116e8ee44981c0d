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


template<class Type>
scalar maxError
(
    const GeometricField<Type, fvPatchField, volMesh>& result,
    const Field<Type>& reference
)
{
    scalar err = 0;
    forAll(reference, i)
    {
        err = max(err, mag(result[i] - reference[i]));
    }
    return err;
}


template<class Type>
bool report(const word& op, const GeometricField<Type, fvPatchField, volMesh>& r, const Field<Type>& ref)
{
    const scalar err = maxError(r, ref);
    label nBad = 0;
    forAll(ref, i)
    {
        if (mag(r[i] - ref[i]) > 1e-12) ++nBad;
    }
    Info<< "    " << op << ": max error " << err << " in " << nBad
        << " of " << ref.size() << " cells" << nl;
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

    {
        vectorField ref(mesh.nCells());
        forAll(ref, i) ref[i] = T[i] & b[i];
        tmp<volVectorField> tb(new volVectorField("b", b));
        ok = report("tensor & tmp<vector>", volVectorField(T & tb), ref) && ok;
    }
    {
        vectorField ref(mesh.nCells());
        forAll(ref, i) ref[i] = S[i] & b[i];
        tmp<volVectorField> tb(new volVectorField("b", b));
        ok = report("symmTensor & tmp<vector>", volVectorField(S & tb), ref) && ok;
    }
    {
        vectorField ref(mesh.nCells());
        forAll(ref, i) ref[i] = b[i] & T[i];
        tmp<volVectorField> tb(new volVectorField("b", b));
        ok = report("tmp<vector> & tensor", volVectorField(tb & T), ref) && ok;
    }
    {
        tensorField ref(mesh.nCells());
        forAll(ref, i) ref[i] = T[i] & T2[i];
        tmp<volTensorField> tT(new volTensorField("T", T));
        ok = report("tmp<tensor> & tensor", volTensorField(tT & T2), ref) && ok;
    }
    {
        tensorField ref(mesh.nCells());
        forAll(ref, i) ref[i] = T[i] & S[i];
        tmp<volTensorField> tT(new volTensorField("T", T));
        ok = report("tmp<tensor> & symmTensor", volTensorField(tT & S), ref) && ok;
    }
    {
        // fvc::reconstruct's exact expression shape: inv(tmp<tensor>) & tmp<vector>
        vectorField ref(mesh.nCells());
        forAll(ref, i) ref[i] = inv(T[i]) & b[i];
        tmp<volTensorField> tT(new volTensorField("T", T));
        tmp<volVectorField> tb(new volVectorField("b", b));
        ok = report("inv(tmp<tensor>) & tmp<vector>", volVectorField(inv(tT) & tb), ref) && ok;
    }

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

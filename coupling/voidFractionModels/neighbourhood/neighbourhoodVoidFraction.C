#include "neighbourhoodVoidFraction.H"
#include "addToRunTimeSelectionTable.H"
#include "CPCCellToCellStencil.H"
#include "extendedCellToFaceStencil.H"
#include "coupledPolyPatch.H"
#include "zeroGradientFvPatchFields.H"

namespace Foam
{
namespace granular
{
namespace voidFractionModels
{
defineTypeNameAndDebug(neighbourhood, 0);
addToRunTimeSelectionTable(voidFractionModel, neighbourhood, dictionary);
}
}
}

Foam::granular::voidFractionModels::neighbourhood::neighbourhood
(
    const fvMesh& mesh,
    const dictionary& coeffs
)
:
    centre(mesh, coeffs),
    tolerance_(coeffs.lookupOrDefault<scalar>("balanceTolerance", 1e-13)),
    d_(),
    block_(),
    map_()
{}


void Foam::granular::voidFractionModels::neighbourhood::buildBlocks() const
{
    for (const polyPatch& pp : mesh_.boundaryMesh())
    {
        if (pp.coupled() && !refCast<const coupledPolyPatch>(pp).parallel())
        {
            FatalErrorInFunction
                << "voidFractionModel neighbourhood: patch " << pp.name()
                << " is a rotational coupled patch; the block average would"
                << " need to rotate vectors. Valid: processor and"
                << " translational cyclic patches" << exit(FatalError);
        }
    }
    const CPCCellToCellStencil stencil(mesh_);
    block_.reset(new labelListList(stencil));
    List<Map<label>> compactMap(Pstream::nProcs());
    map_.reset(new mapDistribute(stencil.globalNumbering(), block_(), compactMap));
}


template<class Type>
Foam::tmp<Foam::Field<Type>>
Foam::granular::voidFractionModels::neighbourhood::blockSum
(
    const Field<Type>& v
) const
{
    // Wall faces in the block carry their cell's value (zeroGradient): a
    // mirror layer, so a block next to a wall holds as many entries as
    // one inside. Coupled faces are not block entries: the map brings the
    // cells behind them.
    GeometricField<Type, fvPatchField, volMesh> f
    (
        IOobject("blockField", mesh_.time().timeName(), mesh_),
        mesh_,
        dimensioned<Type>(dimless, Zero),
        zeroGradientFvPatchField<Type>::typeName
    );
    f.primitiveFieldRef() = v;
    f.correctBoundaryConditions();
    if (!map_.valid())
    {
        buildBlocks();
    }
    List<List<Type>> data;
    extendedCellToFaceStencil::collectData(map_(), block_(), f, data);
    tmp<Field<Type>> ts(new Field<Type>(v.size()));
    Field<Type>& s = ts.ref();
    forAll(s, celli)
    {
        s[celli] = sum(data[celli]);
    }
    return ts;
}


void Foam::granular::voidFractionModels::neighbourhood::balance() const
{
    // Symmetric Sinkhorn scaling of the block relation M (symmetric, with
    // the mirror entries): find d with d_c sum_k M_ck V_k d_k = 1. The
    // spreading weights W_ck = V_c d_c M_ck d_k then sum to one over c
    // (solid volume conserved) and preserve a uniform solid fraction.
    const scalarField& V = mesh_.V().field();
    d_.reset(new scalarField(1/sqrt(blockSum(V)())));
    scalarField& d = d_.ref();
    scalar res = GREAT;
    label iter = 0;
    for (; iter < 500 && res > tolerance_; ++iter)
    {
        const scalarField s(blockSum<scalar>(V*d));
        res = returnReduce(gMax(mag(d*s - 1)), maxOp<scalar>());
        d = sqrt(d/s);
    }
    Info<< "neighbourhood void fraction: block weights balanced to " << res
        << " in " << iter << " iterations" << endl;
    if (res > 1e-8)
    {
        FatalErrorInFunction
            << "block weights did not balance (residual " << res
            << " after " << iter << " iterations); the mesh's cell-point-cell"
            << " blocks are not symmetric" << exit(FatalError);
    }
}


void Foam::granular::voidFractionModels::neighbourhood::porosity
(
    const scalarField& Vs,
    volScalarField& eps
) const
{
    if (!d_.valid())
    {
        balance();
    }
    const scalarField& d = d_();
    eps.primitiveFieldRef() = 1 - d*blockSum<scalar>(d*Vs);
}


Foam::tmp<Foam::volVectorField>
Foam::granular::voidFractionModels::neighbourhood::particleAverage
(
    const tmp<volVectorField>& tf
) const
{
    if (!d_.valid())
    {
        balance();
    }
    // G_k = sum_c W_ck f_c = d_k sum_c M_kc V_c d_c f_c (M symmetric); one
    // stencil exchange for the whole vector
    const scalarField& d = d_();
    tmp<volVectorField> tg(new volVectorField(tf()));
    tg.ref().primitiveFieldRef() =
        d*blockSum<vector>(mesh_.V().field()*d*tf().primitiveField());
    tg.ref().correctBoundaryConditions();
    tf.clear();
    return tg;
}

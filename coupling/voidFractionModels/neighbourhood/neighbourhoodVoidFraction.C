#include "neighbourhoodVoidFraction.H"
#include "addToRunTimeSelectionTable.H"
#include "centredCPCCellToCellStencilObject.H"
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
    d_()
{}


Foam::tmp<Foam::volScalarField>
Foam::granular::voidFractionModels::neighbourhood::blockField
(
    const scalarField& v
) const
{
    // Wall faces in the block carry their cell's value (zeroGradient): a
    // mirror layer, so a block next to a wall holds as many entries as
    // one inside. Processor faces are filled by the stencil's own map.
    tmp<volScalarField> tf
    (
        new volScalarField
        (
            IOobject("blockField", mesh_.time().timeName(), mesh_),
            mesh_,
            dimensionedScalar(dimless, Zero),
            zeroGradientFvPatchScalarField::typeName
        )
    );
    tf.ref().primitiveFieldRef() = v;
    tf.ref().correctBoundaryConditions();
    return tf;
}


Foam::tmp<Foam::scalarField>
Foam::granular::voidFractionModels::neighbourhood::blockSum
(
    const scalarField& v
) const
{
    const extendedCentredCellToCellStencil& stencil =
        centredCPCCellToCellStencilObject::New(mesh_);
    List<List<scalar>> data;
    stencil.collectData(blockField(v)(), data);
    tmp<scalarField> ts(new scalarField(v.size()));
    scalarField& s = ts.ref();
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
        const scalarField s(blockSum(V*d));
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
    eps.primitiveFieldRef() = 1 - d*blockSum(d*Vs);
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
    // G_k = sum_c W_ck f_c = d_k sum_c M_kc V_c d_c f_c (M symmetric)
    const scalarField& d = d_();
    const scalarField Vd(mesh_.V().field()*d);
    tmp<volVectorField> tg(new volVectorField(tf()));
    vectorField& g = tg.ref().primitiveFieldRef();
    for (direction i = 0; i < vector::nComponents; ++i)
    {
        g.replace(i, d*blockSum(Vd*tf().primitiveField().component(i)));
    }
    tg.ref().correctBoundaryConditions();
    tf.clear();
    return tg;
}

#include "neighbourhoodVoidFraction.H"
#include "addToRunTimeSelectionTable.H"
#include "centredCPCCellToCellStencilObject.H"
#include "zeroGradientFvPatchFields.H"
#include "calculatedFvPatchFields.H"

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
    centre(mesh, coeffs)
{}

void Foam::granular::voidFractionModels::neighbourhood::porosity
(
    const scalarField& Vs,
    volScalarField& eps
) const
{
    // Boundary values are zero so wall faces in the stencil add nothing
    volScalarField solid
    (
        IOobject("Vs", mesh_.time().timeName(), mesh_),
        mesh_,
        dimensionedScalar(dimVolume, Zero),
        calculatedFvPatchScalarField::typeName
    );
    solid.primitiveFieldRef() = Vs;
    volScalarField vol
    (
        IOobject("Vcell", mesh_.time().timeName(), mesh_),
        mesh_,
        dimensionedScalar(dimVolume, Zero),
        calculatedFvPatchScalarField::typeName
    );
    vol.primitiveFieldRef() = mesh_.V().field();
    // Coupled patches must carry the neighbour values for the stencil
    solid.boundaryFieldRef() = Zero;
    vol.boundaryFieldRef() = Zero;

    const extendedCentredCellToCellStencil& stencil =
        centredCPCCellToCellStencilObject::New(mesh_);

    List<List<scalar>> sV, vV;
    stencil.collectData(solid, sV);
    stencil.collectData(vol, vV);

    scalarField& e = eps.primitiveFieldRef();
    forAll(e, celli)
    {
        e[celli] = 1 - sum(sV[celli])/max(sum(vV[celli]), VSMALL);
    }
}

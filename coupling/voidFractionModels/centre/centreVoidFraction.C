#include "centreVoidFraction.H"
#include "addToRunTimeSelectionTable.H"
#include "mathematicalConstants.H"

namespace Foam
{
namespace granular
{
namespace voidFractionModels
{
defineTypeNameAndDebug(centre, 0);
addToRunTimeSelectionTable(voidFractionModel, centre, dictionary);
}
}
}

Foam::granular::voidFractionModels::centre::centre
(
    const fvMesh& mesh,
    const dictionary& coeffs
)
:
    voidFractionModel(mesh, coeffs)
{}

void Foam::granular::voidFractionModels::centre::addSolidVolume
(
    const granularParcels& parcels,
    const particleExchange&,
    scalarField& Vs
) const
{
    forAll(parcels.x, k)
    {
        if (parcels.owned[k])
        {
            Vs[parcels.cell[k]] +=
                4.0/3.0*constant::mathematical::pi*pow3(parcels.r[k]);
        }
    }
}

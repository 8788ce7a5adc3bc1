/*---------------------------------------------------------------------------*\
Class
    Foam::granular::voidFractionModels::centre

Description
    SPEC section 4, first method: a particle's whole volume goes to the cell
    holding its centre.
\*---------------------------------------------------------------------------*/

#ifndef granularCentreVoidFraction_H
#define granularCentreVoidFraction_H

#include "voidFractionModel.H"

namespace Foam
{
namespace granular
{
namespace voidFractionModels
{

class centre : public voidFractionModel
{
public:
    TypeName("centre");

    centre(const fvMesh& mesh, const dictionary& coeffs);

    void addSolidVolume
    (
        const granularParcels& parcels,
        const particleExchange& exchange,
        scalarField& Vs
    ) const override;
};

}
}
}

#endif

/*---------------------------------------------------------------------------*\
Class
    Foam::granular::voidFractionModels::divided

Description
    SPEC section 4, third method: each particle's volume is split among the
    cells it overlaps. The sphere is represented by the nPerAxis^3 lattice
    points of its bounding cube that lie inside it, each carrying an equal
    share of the volume (so the particle's total volume is kept exactly);
    a point outside every cell is given to the centre's cell.

    Coeffs: nPerAxis 4 (32 points; 6 gives 136, 8 gives 280)
\*---------------------------------------------------------------------------*/

#ifndef granularDividedVoidFraction_H
#define granularDividedVoidFraction_H

#include "voidFractionModel.H"

namespace Foam
{
namespace granular
{
namespace voidFractionModels
{

class divided : public voidFractionModel
{
    //- Unit-sphere sample offsets
    List<vector> offsets_;

public:
    TypeName("divided");

    divided(const fvMesh& mesh, const dictionary& coeffs);

    scalar halo(scalar rMax) const override { return rMax; }

    void addSolidVolume
    (
        const granularParcels& parcels,
        const particleExchange& exchange,
        scalarField& Vs
    ) const override;

    const List<vector>& offsets() const { return offsets_; }
};

}
}
}

#endif

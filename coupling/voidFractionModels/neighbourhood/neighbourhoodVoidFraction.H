/*---------------------------------------------------------------------------*\
Class
    Foam::granular::voidFractionModels::neighbourhood

Description
    SPEC eq. (11): volumes are counted by centre, then each cell's porosity
    is taken over the block of cells that share a point with it (the 3x3
    block of a one-cell-thick 2-D mesh, 27 cells of a hex mesh in 3-D):
        eps = 1 - sum_block Vs / sum_block V
    On a uniform mesh this is eq. (11) exactly. The block crosses processor
    and cyclic boundaries through OpenFOAM's cell-point-cell stencil.
\*---------------------------------------------------------------------------*/

#ifndef granularNeighbourhoodVoidFraction_H
#define granularNeighbourhoodVoidFraction_H

#include "centreVoidFraction.H"

namespace Foam
{
namespace granular
{
namespace voidFractionModels
{

class neighbourhood : public centre
{
public:
    TypeName("neighbourhood");

    neighbourhood(const fvMesh& mesh, const dictionary& coeffs);

    void porosity(const scalarField& Vs, volScalarField& eps) const override;
};

}
}
}

#endif

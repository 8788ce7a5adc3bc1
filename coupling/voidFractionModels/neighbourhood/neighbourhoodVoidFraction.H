/*---------------------------------------------------------------------------*\
Class
    Foam::granular::voidFractionModels::neighbourhood

Description
    SPEC eq. (11): volumes are counted by centre and spread over the block
    of cells that share a point with the cell (the 3x3 block of a
    one-cell-thick 2-D mesh, 27 cells of a hex mesh in 3-D). A wall face in
    the block counts as a mirror copy of its cell, so a block next to a
    wall is as large as one inside. The spreading weights are
        W_ck = V_c d_c M_ck d_k,   Vs'_c = sum_k W_ck Vs_k,
        eps_c = 1 - Vs'_c / V_c
    with M the (symmetric) block relation and d balanced once per mesh so
    that d_c sum_k M_ck V_k d_k = 1. Then sum_c Vs'_c = sum_k Vs_k to
    round-off and a uniform solid fraction stays uniform up to the walls;
    away from walls of a uniform mesh W = 1/27 (1/9 in 2-D): eq. (11).
    Eq. (11) taken literally (a gather normalised by each block's own size)
    is not volume-conserving next to walls: a particle crossing from a wall
    cell into the interior changes the total solid volume the fluid sees,
    and in a liquid bed that drove the whole column's flux through
    spurious pressure pulses (eq. 3 with d/dt of total eps not zero).
    The block crosses processor boundaries and translational cyclic patches
    through OpenFOAM's cell-point-cell stencil (a periodic liquid bed needs
    the latter); its distribute map is built here because OpenFOAM's
    extended-stencil wrapper refuses any transforming coupled patch.
    Rotational cyclics are refused: a vector would need rotating.
    Entries (neighbourhoodCoeffs): minVoidFraction, balanceTolerance (1e-13).
\*---------------------------------------------------------------------------*/

#ifndef granularNeighbourhoodVoidFraction_H
#define granularNeighbourhoodVoidFraction_H

#include "centreVoidFraction.H"
#include "mapDistribute.H"

namespace Foam
{
namespace granular
{
namespace voidFractionModels
{

class neighbourhood : public centre
{
    scalar tolerance_;

    //- Balanced block weights d (built on first use; the mesh is static)
    mutable autoPtr<scalarField> d_;

    //- Each cell's block in compact (local + received) addressing
    mutable autoPtr<labelListList> block_;

    //- Brings the block entries of other ranks
    mutable autoPtr<mapDistribute> map_;

    void buildBlocks() const;

    //- Sum of v over each cell's block, mirror entries included
    template<class Type>
    tmp<Field<Type>> blockSum(const Field<Type>& v) const;

    void balance() const;

public:
    TypeName("neighbourhood");

    neighbourhood(const fvMesh& mesh, const dictionary& coeffs);

    void porosity(const scalarField& Vs, volScalarField& eps) const override;

    tmp<volVectorField> particleAverage
    (
        const tmp<volVectorField>& f
    ) const override;
};

}
}
}

#endif

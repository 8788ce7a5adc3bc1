/*---------------------------------------------------------------------------*\
Class
    Foam::granular::voidFractionModels::divided

Description
    SPEC section 4, third method: each particle's volume is split among the
    cells it overlaps. The sphere is represented by the nPerAxis^3 lattice
    points of its bounding cube that lie inside it, each carrying an equal
    share of the volume (so the particle's total volume is kept exactly);
    a point outside every cell is given to the centre's cell. A field is
    read at a particle through the same shares (the transpose of the
    spreading), so pairing A's -V_p grad p complements the fluid's
    -eps grad p exactly; a share in another rank's cells reads the
    particle's own cell there.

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

    //- This rank's cells' bounding box (mesh_.bounds() is the global
    //  one in parallel: a sample in another rank's cells then went through
    //  a full cell search, findTet 16 % of a 2-rank liquid bed)
    boundBox localBb_;

    //- The shares of the last addSolidVolume (one coupling step: the
    //  porosity, the drag and the grad p read all use them; locating the
    //  sample points is the model's cost)
    mutable labelListList shareCells_;
    mutable scalarListList shareWeights_;

    //- Per parcel (owned and halo copies): the cells of this rank its
    //  sample points fall in, with their summed shares
    void computeShares
    (
        const granularParcels& parcels,
        const particleExchange& exchange,
        labelListList& cells,
        scalarListList& weights
    ) const;

    //- The cached shares, recomputed when they do not match parcels
    void cachedShares
    (
        const granularParcels& parcels,
        const particleExchange& exchange
    ) const;

    //- Calls op(k, cell, share) for every sample point of every parcel:
    //  cell is the point's cell, its centre's cell when the point lies
    //  past the mesh (a wall overlap), or -1 when it lies in another rank
    template<class Op>
    void forEachShare
    (
        const granularParcels& parcels,
        const particleExchange& exchange,
        const Op& op
    ) const;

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

    void atParticles
    (
        const granularParcels& parcels,
        const particleExchange& exchange,
        const tmp<volVectorField>& f,
        vectorField& fp
    ) const override;

    //- The volume shares of the porosity (SPEC section 4, divided): the
    //  reaction of SPEC eq. (5) is split the way the particle's volume is,
    //  not summed into the centre's cell. With own-cell drag on a divided
    //  porosity the drag coefficient jumps where the porosity does not, and
    //  the cell velocity (U = HbyA - rAU grad p, rAU from the jumping
    //  coefficient) falls below the flux-implied interstitial velocity in
    //  the dense cells: the liquid bed settled 3.8 % too dense at 0.03 m/s
    //  (0.5 % with the shares). Owned parcels and halo copies list their
    //  shares in this rank's cells; a share in another rank's cells is
    //  that rank's halo copy's.
    void dragShares
    (
        const granularParcels& parcels,
        const particleExchange& exchange,
        labelListList& cells,
        scalarListList& weights
    ) const override;

    bool spreadsDrag() const override { return true; }

    const List<vector>& offsets() const { return offsets_; }
};

}
}
}

#endif

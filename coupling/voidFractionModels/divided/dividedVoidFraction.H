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

    On box cells (axis-aligned hexes) the shares can be the exact
    volumes of the sphere inside each cell (sphereBoxOverlap.H): they move
    continuously with the particle, where the sampled shares jump by 1/32
    whenever a point crosses a face, and cost a fifth of the 32 samples'
    search. The sampled points remain for other cells (a
    round pipe's O-grid), for cells smaller than the particle, and for
    particles whose neighbourhood has such cells.

    Coeffs: shares exact | sampled (default sampled); nPerAxis 4 (32
    points; 6 gives 136, 8 gives 280)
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

    //- Every cell's bounding box, and whether the cell is that box (an
    //  axis-aligned hex: its volume fills the box). Locating the samples
    //  with pointInCell was 35 % of a liquid bed's CPU (4.4 of 12.5 s),
    //  1.2 s with the box tests and pointNbrs_, the shares bit for bit the
    //  same; a box test is six comparisons. Other cells (a round pipe's
    //  O-grid) keep the face-plane test.
    List<boundBox> cellBb_;
    boolList boxCell_;

    //- The cells sharing a point with each cell: a sample across an edge
    //  or a corner of the hint cell is in none of its face neighbours, and
    //  the octree search for it (findTet) was 14 % of a liquid bed's run
    labelListList pointNbrs_;

    //- Exact volumes on box cells (shares exact), else sampled points
    bool exact_;

    //- First update's count of face-crossing particles given exact and
    //  sampled shares (reported once: the fallback's reach)
    mutable label nExact_, nSampled_;
    mutable bool reported_;

    //- The mesh's global bounding box: a sphere's part outside it is a
    //  wall overlap or a periodic side (given to the centre's cell, as
    //  the sampled points past the mesh are)
    boundBox meshBb_;

    //- The exact shares of particle k when its cells allow them (box
    //  cells no smaller than the sphere, reached from its cell's point
    //  neighbours); false leaves the particle to the sampled points. A
    //  halo copy (centre in another rank's cells) starts from the local
    //  cell nearest its centre and deposits only its local cells' shares.
    bool exactShares(const granularParcels& parcels, const label k) const;

    //- Which rule gave each parcel's shares in the last update
    enum shareRule : char { wholeInHome, exactRule, sampledRule };
    mutable DynamicList<char> rule_;

    //- The sampled points' shares of parcel k
    void sampledShares
    (
        const granularParcels& parcels,
        const particleExchange& exchange,
        const label k
    ) const;

    //- A particle split between ranks gets one rule on all of them: when
    //  any copy had to sample, the copies that took exact shares sample too
    void agreeShares
    (
        const granularParcels& parcels,
        const particleExchange& exchange
    ) const override;

    bool inCell(const point& p, const label celli) const
    {
        return boxCell_[celli]
            ? cellBb_[celli].contains(p)
            : mesh_.pointInCell(p, celli, polyMesh::FACE_PLANES);
    }

    //- Locates every sample point (the model's cost): a point in this
    //  rank's cells is that cell's share, a point past the mesh (a wall
    //  overlap) the centre's cell's; a point in another rank's cells is
    //  that rank's halo copy's share
    void addShares
    (
        const granularParcels& parcels,
        const particleExchange& exchange,
        const label k
    ) const override;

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

    //- The drag is split the way the particle's volume is, not summed
    //  into the centre's cell (SPEC eq. 5): with own-cell drag on a
    //  divided porosity the drag coefficient jumps where the porosity does
    //  not, and the cell velocity (U = HbyA - rAU grad p, rAU from the
    //  jumping coefficient) falls below the flux-implied interstitial
    //  velocity in the dense cells: the liquid bed settled 3.8 % too dense
    //  at 0.03 m/s (0.5 % with the shares).
    bool spreadsDrag() const override { return true; }

    const List<vector>& offsets() const { return offsets_; }
};

}
}
}

#endif

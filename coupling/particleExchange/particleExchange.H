/*---------------------------------------------------------------------------*\
Class
    Foam::granular::particleExchange

Description
    Rank-local DEM <-> CFD exchange. Each rank sends its own DEM particles
    only to the fluid ranks whose mesh bounding box holds them (plus a halo
    for models that spread a particle's volume), locates them there, and
    receives the fluid force back from the one rank that owns the centre.
    Per coupling step a rank handles O(N/P + halo) particles and O(P)
    message counts; no array of the global particle count exists anywhere.
\*---------------------------------------------------------------------------*/

#ifndef granularParticleExchange_H
#define granularParticleExchange_H

#include "fvMesh.H"
#include "boundBox.H"
#include "globalIndex.H"
#include "granularParcels.H"

namespace Foam
{
namespace granular
{

class particleExchange
{
public:
    //- What this rank sent to other ranks (issue 18: the scaling model is
    //  built from counts, not timings). Payload: the particle rows;
    //  sizes: the per-exchange all-to-all of message sizes that
    //  Pstream::exchange makes (P - 1 labels a call). Self-sends are local
    //  copies and not counted.
    struct traffic
    {
        label steps = 0;           // distribute() calls (coupling steps)
        label calls = 0;           // Pstream::exchange calls
        label messages = 0;        // non-empty payload messages
        double payloadBytes = 0;
        double sizeBytes = 0;
        double localParticles = 0; // DEM particles of this rank, summed
        double hereParticles = 0;  // parcels received for the fluid
        label lastLocal = 0;       // DEM particles of the last step
    };

private:
    const fvMesh& mesh_;

    //- Counts of this rank's traffic since the start
    mutable traffic traffic_;

    template<class Type>
    void countTraffic(const List<Type>& send) const;

    //- Bounding boxes of every fluid rank's cells (P entries)
    List<boundBox> procBb_;

    //- Global mesh bounds
    boundBox meshBb_;

    //- Global cell numbering (the hint a particle carries between steps)
    globalIndex globalCells_;

    //- Hysteresis band for keeping a particle in its previous cell,
    //  as a fraction of the cell size
    scalar hysteresis_;

    //- Unit face normals and each cell's band, computed once: the
    //  particle-in-cell test runs for every particle every coupling step
    //  (the mesh does not move)
    vectorField unitFaceNormals_;
    scalarField cellBand_;

    //- Global cell now holding each local DEM particle
    labelList newHint_;

    //- Per received parcel: which rank/index it came from, for the reply
    labelListList sendIndex_;   // [proc] local DEM indices sent there

    //- Owner (fluid rank) of each local DEM particle, -1 if none
    labelList owner_;

    //- Local DEM particles that no fluid rank located (fatalUnlocated
    //  false)
    labelList unlocated_;

    label locate(const point& p, label hint) const;

    template<class Type>
    void sumCopies(const granularParcels& here, Field<Type>& vals) const;
    bool nearlyInCell(const point& p, label celli) const;

public:
    explicit particleExchange(const fvMesh& mesh);

    const boundBox& meshBounds() const { return meshBb_; }
    const List<boundBox>& procBounds() const { return procBb_; }

    //- Distribute local DEM particles; local.cell carries each particle's
    //  global cell of the last step (-1 if none). halo: distance (>= max radius for
    //  spreading models, 0 otherwise) by which rank boxes are widened.
    //  Fatal error naming the particle when a centre lies in no cell;
    //  with fatalUnlocated false such particles are listed in
    //  unlocated() instead (outsideMesh remove).
    void distribute
    (
        const granularParcels& local,
        scalar halo,
        granularParcels& here,
        const bool fatalUnlocated = true
    );

    //- Local DEM particles of the last distribute() in no rank's cell
    const labelList& unlocated() const { return unlocated_; }

    //- Return width values a parcel of the owned parcels
    //  (rows[width*k + j]) to their DEM rank, in one message a rank pair;
    //  the result is indexed like the local DEM particles of distribute(),
    //  zero where no value came
    void returnRows
    (
        const granularParcels& here,
        const scalarField& rows,
        const label width,
        scalarField& local
    ) const;

    //- Global cell of each local DEM particle after distribute()
    const labelList& newHints() const { return newHint_; }

    //- Sum per-copy values over every fluid rank's copy of each particle
    //  (its owner and its halo copies) and give each copy the total: a
    //  spreading model's partial sums over local cells become the
    //  particle's full sum. Routed through the particle's DEM rank, which
    //  knows where it sent each particle; no global arrays. No-op in
    //  serial.
    void sumOverCopies(const granularParcels& here, scalarField& vals) const;
    void sumOverCopies(const granularParcels& here, vectorField& vals) const;

    //- True when p lies inside another rank's (halo-widened) box
    bool inOtherRank(const point& p, scalar halo) const;

    //- This rank's traffic since the start
    const traffic& trafficCounts() const { return traffic_; }

    //- Per coupling step and rank: messages, bytes and particles, largest
    //  and mean over ranks, beside the bytes an array of the global
    //  particle count on every rank would move (LIGGGHTS couple/cfd's
    //  pattern) for the same data (collective: every rank calls it)
    void reportTraffic(const label rowWidth) const;
};

} // End namespace granular
} // End namespace Foam

#endif

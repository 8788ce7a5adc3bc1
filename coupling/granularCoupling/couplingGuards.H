/*---------------------------------------------------------------------------*\
Class
    Foam::granular::couplingGuards

Description
    The coupling's run-time guards and its policy for a particle outside
    the mesh. Entries in constant/couplingProperties (all optional):

        guards { active yes; maxOverlap 0.5; maxCourant 5; }
        outsideMesh  stop;      // or remove

    Every coupling step checkDEM() looks for a non-finite particle state,
    a particle outside the mesh's bounds (outsideMesh stop) and a
    particle-particle overlap above maxOverlap x the smaller radius;
    checkFluid() after the fluid solve for non-finite fields and a Courant
    number (interstitial velocity) above maxCourant. A trip writes the last
    state that is still finite (fluid and DEM at the step's start,
    restartable with startFrom latestTime) and stops naming the particle
    or cell, the time and the limit.

    A particle outside the mesh (outside every rank's bounding box, or in
    no cell) stops the run with its id (outsideMesh stop, the default), or
    is deleted from the DEM (outsideMesh remove: an outlet) and written
    with its mass and diameter to postProcessing/coupling/removed.dat
    (time id mass diameter x y z; one table for the whole run: a restarted
    run keeps the rows before its start time). The removal is collective:
    every rank finds its own particles, and all delete the same ids.
\*---------------------------------------------------------------------------*/

#ifndef granularCouplingGuards_H
#define granularCouplingGuards_H

#include "fvCFD.H"
#include "OFstream.H"
#include <functional>

namespace gfCoupling
{
class demEngine;
}

namespace Foam
{
namespace granular
{

class couplingGuards
{
public:
    enum class outsidePolicy { stop, remove };

private:
    const fvMesh& mesh_;

    //- Bounds of the whole mesh
    const boundBox& meshBounds_;

    //- Writes the DEM restart and the timing totals (the coupling's write)
    std::function<void()> writeDEM_;

    bool active_;
    scalar maxOverlap_;           // of the smaller radius
    scalar maxCourant_;           // fluid, interstitial velocity
    scalar overlapSeen_;
    scalar courantSeen_;

    outsidePolicy outside_;
    label nRemoved_;              // this run segment, all ranks
    scalar massRemoved_;
    autoPtr<OFstream> removedFile_;

    //- Start removed.dat: a fresh run starts it, a restarted one keeps
    //  the rows of the times before its start
    void openRemovedTable();

public:
    couplingGuards
    (
        const fvMesh& mesh,
        const dictionary& dict,
        const boundBox& meshBounds,
        const std::function<void()>& writeDEM
    );

    bool active() const { return active_; }
    bool removeOutside() const { return outside_ == outsidePolicy::remove; }

    //- DEM state at the start of a fluid step: finite, inside the mesh's
    //  bounds (outsideMesh stop), overlaps below maxOverlap
    void checkDEM(const gfCoupling::demEngine& dem);

    //- After the fluid solve: finite fields and Courant number below
    //  maxCourant; on a trip the fields go back to the step's start
    void checkFluid
    (
        const volScalarField& eps,
        volVectorField& U,
        volScalarField& p,
        surfaceScalarField& phi
    );

    //- outsideMesh remove: delete the local DEM particles listed (this
    //  rank's indices, those no fluid rank located) from the DEM on every
    //  rank and add them to removed.dat at time t. Collective; returns the
    //  number removed over all ranks.
    label remove
    (
        gfCoupling::demEngine& dem,
        const labelList& local,
        const scalar t
    );

    //- Write the current fields (after stepping the clock back to the
    //  time they hold) and the DEM, then stop with the message
    [[noreturn]] void trip(const string& message);

    //- The largest overlap and Courant number of the run (and the removed
    //  particles)
    void report() const;
};

} // End namespace granular
} // End namespace Foam

#endif

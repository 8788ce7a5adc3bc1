/*---------------------------------------------------------------------------*\
Class
    Foam::granular::couplingGuards

Description
    The coupling's run-time guards. Entries in constant/couplingProperties
    (all optional):

        guards { active yes; maxOverlap 0.5; maxCourant 5; }

    Every coupling step checkDEM() looks for a non-finite particle state,
    a particle outside the mesh's bounds and a
    particle-particle overlap above maxOverlap x the smaller radius;
    checkFluid() after the fluid solve for non-finite fields and a Courant
    number (interstitial velocity) above maxCourant. A trip writes the last
    state that is still finite (fluid and DEM at the step's start,
    restartable with startFrom latestTime) and stops naming the particle
    or cell, the time and the limit.
\*---------------------------------------------------------------------------*/

#ifndef granularCouplingGuards_H
#define granularCouplingGuards_H

#include "fvCFD.H"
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

public:
    couplingGuards
    (
        const fvMesh& mesh,
        const dictionary& dict,
        const boundBox& meshBounds,
        const std::function<void()>& writeDEM
    );

    bool active() const { return active_; }

    //- DEM state at the start of a fluid step: finite, inside the mesh's
    //  bounds, overlaps below maxOverlap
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

    //- Write the current fields (after stepping the clock back to the
    //  time they hold) and the DEM, then stop with the message
    [[noreturn]] void trip(const string& message);

    //- The largest overlap and Courant number of the run
    void report() const;
};

} // End namespace granular
} // End namespace Foam

#endif

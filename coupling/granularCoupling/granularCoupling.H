/*---------------------------------------------------------------------------*\
Class
    Foam::granular::granularCoupling

Description
    Couples a LIGGGHTS instance, running inside the solver's processes on
    the same MPI communicator, to the porosity-weighted fluid equations
    (SPEC eqs. (3)-(5)). Per fluid step:
      update(U):  particle data DEM -> CFD at t^n, porosity, drag
                  coefficients, implicit/explicit momentum source;
      (fluid solve to t^{n+1})
      evolve(U,p): particle forces from the final U^{n+1}, CFD -> DEM, then
                  N DEM steps to t^{n+1} with the forces held.
    Run-time guards (couplingProperties, all optional):
      guards { active yes; maxOverlap 0.5; maxCourant 5; }
    check every coupling step for NaN/Inf in particle or fluid data, a
    particle outside the mesh, a particle-particle overlap above
    maxOverlap x the smaller radius and a fluid Courant number (with the
    interstitial velocity) above maxCourant. A trip writes the last state
    that is still finite (fluid and DEM at one time, restartable with
    startFrom latestTime) and stops with the particle or cell, the time
    and the limit.
    Both phases thus receive the same impulse over the same interval, so
    fluid + particle momentum changes only by external forces.

    Pairings (SPEC section 3), keyword modelType:
      A            drag beta (u-v) with beta the pure drag; particles also get
                   -V_p grad p and buoyancy; fluid -eps grad p.
      B (default)  total fluid force (beta/eps)(u-v) (eq. 6) and buoyancy;
                   fluid -grad p.
      studyLiteral eq. (6) without buoyancy; fluid -eps grad p + eps g, as
                   printed in the study.
    In A and B the pressure is the fluid pressure less its hydrostatic part
    rho_f g.x, which reaches the particles as buoyancy -rho_f V_p g, so the
    fluid equation carries no gravity and the budget closes.
\*---------------------------------------------------------------------------*/

#ifndef granularCoupling_H
#define granularCoupling_H

#include "fvCFD.H"
#include "IOdictionary.H"
#include "dragModel.H"
#include "voidFractionModel.H"
#include "particleExchange.H"
#include "OFstream.H"
#include <chrono>
#include <memory>

namespace gfCoupling
{
class demEngine;
}

namespace Foam
{
namespace granular
{

class granularCoupling
{
public:
    enum class pairing { A, B, studyLiteral };

private:
    const fvMesh& mesh_;
    IOdictionary dict_;

    pairing pairing_;
    bool implicit_;
    bool gradPForce_;
    bool buoyancy_;
    scalar rho_;
    scalar nu_;
    vector g_;

    std::unique_ptr<gfCoupling::demEngine> dem_;
    label demStepsPerFluidStep_;
    scalar dtDem_;

    autoPtr<dragModel> drag_;
    autoPtr<voidFractionModel> voidFraction_;
    particleExchange exchange_;

    volScalarField& eps_;
    volScalarField Ksl_;          // implicit coefficient [1/s] (kinematic)
    volVectorField fExpl_;        // explicit source [m/s2] (kinematic)

    granularParcels local_;       // this rank's DEM particles
    granularParcels here_;        // parcels this fluid rank works on
    scalarField epsP_;
    scalarField beta_;            // per parcel, pairing-adjusted [kg/s]
    vectorField fHere_;
    vectorField fDragOld_;
    vectorField fLocal_;

    // Diagnostics
    scalar maxForceMismatch_;
    label nClipped_;
    label nCoupling_;
    autoPtr<OFstream> budgetFile_;
    bool budget_;

    // Run-time guards (sub-dictionary guards): on a trip the last state
    // that is still finite is written and the run stops naming the cause
    bool guards_;
    scalar maxOverlap_;           // of the smaller radius
    scalar maxCourant_;           // fluid, interstitial velocity
    scalar overlapSeen_;
    scalar courantSeen_;

    // Timers [s]
    enum stage { DEM, LOCATE, VOIDFRACTION, FORCES, FLUID, EXCHANGE, NSTAGE };
    scalarList timers_;
    // CPU time per stage as well: the wall split is inflated by whatever
    // else shares the cores, the CPU split is not (benchmarks under load)
    scalarList cpuTimers_;
    double cpuTick_;
    std::chrono::steady_clock::time_point tick_;
    std::chrono::steady_clock::time_point wallStart_;
    // Totals of the earlier segments of a restarted run, from the timing
    // file written next to each DEM restart: the report then covers the
    // whole run, so a run killed and resumed (the end of a session) still
    // reports its cost (the trade study reads it)
    scalar wallBefore_;
    scalar cpuBefore_;
    label nCouplingBefore_;
    label segments_;
    scalarList timersBefore_;
    scalarList cpuTimersBefore_;
    void readTiming(const fileName& file);
    //- This segment's figures plus the earlier ones': wall, cpu (all ranks),
    //  per-stage wall and cpu (max over ranks)
    void totals(scalar& wall, scalar& cpu, scalarList& t, scalarList& c) const;
    // Refuses an explicit coupling step beyond its stable limit
    void checkExplicitStep() const;
    void startTimer();
    void stopTimer(stage s);

    void gatherLocal();
    //- Gather, distribute and locate; stores each particle's cell hint
    void locateParticles();

    void checkDomain() const;
    void restartDEMIfNeeded();

    //- DEM state at the start of a fluid step: finite, inside the mesh,
    //  overlaps below maxOverlap
    void checkDEM();

    //- Write the current fields (after stepping the clock back to the
    //  time they hold) and the DEM, then stop with the message
    [[noreturn]] void trip(const string& message);

public:
    granularCoupling(const fvMesh& mesh, volScalarField& eps);
    ~granularCoupling();

    //- Fluid-side switches for the solver
    bool epsGradP() const { return pairing_ != pairing::B; }
    bool fluidGravity() const { return pairing_ == pairing::studyLiteral; }
    const vector& g() const { return g_; }
    scalar rho() const { return rho_; }
    scalar nu() const { return nu_; }

    //- DEM -> CFD at the start of a fluid step
    void update(const volVectorField& U);

    //- Momentum source for the fluid equation (kinematic)
    tmp<fvVectorMatrix> momentumSource(volVectorField& U) const;

    //- Fluid time derivative start: mark the fluid solve timer
    void startFluid() { startTimer(); }
    void endFluid() { stopTimer(FLUID); }

    //- After the fluid solve: finite fields and Courant number below
    //  maxCourant; on a trip the fields go back to the step's start
    void checkFluid
    (
        volVectorField& U,
        volScalarField& p,
        surfaceScalarField& phi
    );

    //- CFD -> DEM and DEM advance to the new fluid time
    void evolve(const volVectorField& U, const volScalarField& p);

    //- Write DEM restart alongside the fluid time directory
    void write() const;

    //- Momentum of the particles (all ranks)
    vector particleMomentum() const;

    //- Print the stage timing split
    void report() const;

    //- The DEM's screen output (each run's thermo lines and loop time) on
    //  or off from now on; its warnings and errors are always printed
    void printDEM(const bool on);

    const volScalarField& Ksl() const { return Ksl_; }
    const volVectorField& fExpl() const { return fExpl_; }
    label demStepsPerFluidStep() const { return demStepsPerFluidStep_; }
    scalar maxForceMismatch() const { return maxForceMismatch_; }
};

} // End namespace granular
} // End namespace Foam

#endif

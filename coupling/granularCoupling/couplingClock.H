/*---------------------------------------------------------------------------*\
Class
    Foam::granular::couplingClock

Description
    Wall and CPU time of the coupling's stages (DEM, locate, void fraction,
    forces, fluid solve, exchange) and the count of coupling steps. The
    totals are written next to each DEM restart
    (DEM/restart/couplingTiming.<time>) and read back by a restarted run,
    so the report at the end ("Coupling timing ... run total over N
    segments") covers the whole run: a run killed and resumed still
    reports its cost (tutorials/tools/trade_study.py reads it).
\*---------------------------------------------------------------------------*/

#ifndef granularCouplingClock_H
#define granularCouplingClock_H

#include "Time.H"
#include "scalarList.H"
#include <chrono>

namespace Foam
{
namespace granular
{

class couplingClock
{
public:
    enum stage { DEM, LOCATE, VOIDFRACTION, FORCES, FLUID, EXCHANGE, NSTAGE };

private:
    const Time& time_;

    scalarList timers_;
    // CPU time per stage as well: the wall split is inflated by whatever
    // else shares the cores, the CPU split is not (benchmarks under load)
    scalarList cpuTimers_;
    double cpuTick_;
    std::chrono::steady_clock::time_point tick_;
    std::chrono::steady_clock::time_point wallStart_;

    //- Coupling steps of this segment
    label nSteps_;

    // Totals of the earlier segments of a restarted run
    scalar wallBefore_;
    scalar cpuBefore_;
    label nStepsBefore_;
    label segments_;
    scalarList timersBefore_;
    scalarList cpuTimersBefore_;

    //- This segment's figures plus the earlier ones': wall, cpu (all ranks),
    //  per-stage wall and cpu (max over ranks)
    void totals(scalar& wall, scalar& cpu, scalarList& t, scalarList& c) const;

public:
    explicit couplingClock(const Time& runTime);

    //- Start a stage; stop() charges the time since to stage s and starts
    //  the next one
    void start();
    void stop(const stage s);

    //- One coupling step done
    void countStep() { ++nSteps_; }
    label nSteps() const { return nSteps_; }

    //- The earlier segments' totals (a run restarted from file's time);
    //  runs written before the file existed restart without it
    void read(const fileName& file);

    //- The totals so far, for the next segment (master writes)
    void write(const fileName& file) const;

    //- Print the stage timing split
    void report() const;
};

} // End namespace granular
} // End namespace Foam

#endif

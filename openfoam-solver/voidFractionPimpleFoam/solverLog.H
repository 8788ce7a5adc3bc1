/*---------------------------------------------------------------------------*\
Class
    Foam::solverLog

Description
    Decides which fluid steps print their full block to the log, in
    pimpleFoam's form so that foamLog extracts its series: "Time = ", the
    solver performance, continuity and Courant number lines, the DEM's run
    output and "ExecutionTime = ... s  ClockTime = ... s". Every step's
    block is about 1 kB, 21 MB per simulated second of the vertical pipe,
    so by default a block comes every 0.01 s of simulated time, at
    write times and at a run's first and last step, and the other steps
    print nothing of their own (the solverInfo function object keeps every
    step's residuals; the progress line still comes every 10 s of wall
    time). Optional entries of system/controlDict, re-read during the run
    with runTimeModifiable yes:
    \verbatim
        logEveryStep    no;
        logControl      runTime;    // as writeControl: timeStep, runTime,
        logInterval     0.01;       // clockTime, cpuTime
    \endverbatim
    A quiet step switches the SolverPerformance debug switches off (the
    "Solving for" lines; DebugSwitches still set them for the full steps)
    and silences Info and Warning only inside pimpleControl::loop (its
    "PIMPLE: iteration" line) and inside the Time::loop after the quiet step
    (the function objects' lines, fieldAverage's every step once it
    averages). Fatal errors are always printed.

SourceFiles
    solverLog.C
\*---------------------------------------------------------------------------*/

#ifndef solverLog_H
#define solverLog_H

#include "Time.H"
#include "timeControl.H"
#include "pimpleControl.H"

namespace Foam
{

class solverLog
{
    // Private Data

        const Time& runTime_;

        //- logControl and logInterval
        timeControl control_;

        bool everyStep_;

        //- The current step prints its block
        bool full_;

        //- The SolverPerformance switches of the full steps
        int scalarDebug_;
        int vectorDebug_;


    // Private Member Functions

        //- Whether the settings changed
        bool read();

        void report() const;

        //- Info, Warning and Log off for one call on a quiet step
        template<class Control>
        bool quietLoop(Control& control) const;


public:

    // Constructors

        explicit solverLog(const Time& runTime);

        solverLog(const solverLog&) = delete;
        void operator=(const solverLog&) = delete;


    // Member Functions

        //- Time::loop; decides for the step it starts and prints its
        //  Time line
        bool loop(Time& runTime);

        //- pimpleControl::loop
        bool loop(pimpleControl& pimple) const;

        //- The current step prints its block
        bool full() const
        {
            return full_;
        }

        //- Closes the step: the ExecutionTime line, or the switches back
        void end();
};

} // End namespace Foam

#endif

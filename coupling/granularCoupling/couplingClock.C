#include "couplingClock.H"
#include "IFstream.H"
#include "OFstream.H"
#include "dictionary.H"
#include "Pstream.H"
#include <ctime>

namespace
{

const char* stageNames[] =
    {"DEM", "locate", "void fraction", "forces", "fluid solve", "exchange"};

double processCpuSeconds()
{
    timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return ts.tv_sec + 1e-9*ts.tv_nsec;
}

} // namespace


Foam::granular::couplingClock::couplingClock(const Time& runTime)
:
    time_(runTime),
    timers_(NSTAGE, Zero),
    cpuTimers_(NSTAGE, Zero),
    cpuTick_(0),
    wallStart_(std::chrono::steady_clock::now()),
    nSteps_(0),
    wallBefore_(0),
    cpuBefore_(0),
    nStepsBefore_(0),
    segments_(1),
    timersBefore_(NSTAGE, Zero),
    cpuTimersBefore_(NSTAGE, Zero)
{}


void Foam::granular::couplingClock::start()
{
    tick_ = std::chrono::steady_clock::now();
    cpuTick_ = processCpuSeconds();
}


void Foam::granular::couplingClock::stop(const stage s)
{
    const auto now = std::chrono::steady_clock::now();
    timers_[s] += std::chrono::duration<double>(now - tick_).count();
    tick_ = now;
    const double cpuNow = processCpuSeconds();
    cpuTimers_[s] += cpuNow - cpuTick_;
    cpuTick_ = cpuNow;
}


void Foam::granular::couplingClock::read(const fileName& file)
{
    if (!isFile(file)) return;
    IFstream is(file);
    const dictionary d(is);
    wallBefore_ = d.get<scalar>("wall");
    cpuBefore_ = d.get<scalar>("cpu");
    nStepsBefore_ = d.get<label>("nCoupling");
    segments_ = d.get<label>("segments") + 1;
    timersBefore_ = d.get<scalarList>("timers");
    cpuTimersBefore_ = d.get<scalarList>("cpuTimers");
    if (timersBefore_.size() != NSTAGE || cpuTimersBefore_.size() != NSTAGE)
    {
        FatalIOErrorInFunction(d)
            << "timers and cpuTimers need " << label(NSTAGE) << " entries"
            << exit(FatalIOError);
    }
}


void Foam::granular::couplingClock::write(const fileName& file) const
{
    scalar wall, cpu;
    scalarList t, c;
    totals(wall, cpu, t, c);
    if (Pstream::master())
    {
        dictionary d;
        d.add("wall", wall);
        d.add("cpu", cpu);
        d.add("nCoupling", nStepsBefore_ + nSteps_);
        d.add("segments", segments_);
        d.add("timers", t);
        d.add("cpuTimers", c);
        OFstream os(file);
        d.write(os, false);
    }
}


void Foam::granular::couplingClock::totals
(
    scalar& wall,
    scalar& cpu,
    scalarList& t,
    scalarList& c
) const
{
    wall = wallBefore_ + std::chrono::duration<double>
    (
        std::chrono::steady_clock::now() - wallStart_
    ).count();
    // CPU time too: it measures the cost when other runs share the cores
    // (the trade-study tool reads it)
    cpu = time_.elapsedCpuTime();
    reduce(cpu, sumOp<scalar>());
    cpu += cpuBefore_;
    t = timers_;
    c = cpuTimers_;
    forAll(t, s)
    {
        reduce(t[s], maxOp<scalar>());
        reduce(c[s], maxOp<scalar>());
        t[s] += timersBefore_[s];
        c[s] += cpuTimersBefore_[s];
    }
}


void Foam::granular::couplingClock::report() const
{
    scalar wall, cpu;
    scalarList t, c;
    totals(wall, cpu, t, c);
    Info<< nl << "Coupling timing (max over ranks";
    if (segments_ > 1)
    {
        Info<< "; run total over " << segments_ << " segments";
    }
    Info<< ") after " << nStepsBefore_ + nSteps_
        << " coupling steps, wall " << wall << " s, cpu (all ranks) " << cpu
        << " s:" << nl;
    scalar total = 0;
    forAll(t, s) total += t[s];
    forAll(t, s)
    {
        Info<< "    " << stageNames[s] << ": " << t[s] << " s ("
            << 100*t[s]/max(total, VSMALL) << " %), cpu " << c[s] << " s"
            << nl;
    }
}

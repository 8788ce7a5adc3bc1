#include "solverLog.H"
#include "SolverPerformance.H"

// * * * * * * * * * * * * * Private Member Functions  * * * * * * * * * * * //

bool Foam::solverLog::read()
{
    // logControl and logInterval as writeControl and writeInterval, but by
    // default every 0.01 s of simulated time, not timeControl's every step
    const dictionary& controlDict = runTime_.controlDict();
    const entry* control =
        controlDict.findEntry("logControl", keyType::LITERAL);
    const entry* interval =
        controlDict.findEntry("logInterval", keyType::LITERAL);
    dictionary dict(controlDict.name());
    if (control)
    {
        dict.add(*control);
    }
    else
    {
        dict.add("logControl", word("runTime"));
    }
    if (interval)
    {
        dict.add(*interval);
    }
    else if (!control)
    {
        dict.add("logInterval", 0.01);
    }

    const word type(control_.type());
    const scalar oldInterval = control_.interval();
    const bool everyStep = everyStep_;
    control_.read(dict);
    everyStep_ = controlDict.lookupOrDefault<Switch>("logEveryStep", false);
    return
        type != control_.type() || oldInterval != control_.interval()
     || everyStep != everyStep_;
}


void Foam::solverLog::report() const
{
    Info<< "solverLog: ";
    if (everyStep_)
    {
        Info<< "every step";
    }
    else
    {
        Info<< "logControl " << control_.type() << ", logInterval "
            << control_.interval() << ", write times, first and last step"
            << " (logEveryStep yes: every step)";
    }
    Info<< nl << endl;
}


template<class Control>
bool Foam::solverLog::quietLoop(Control& control) const
{
    if (full_)
    {
        return control.loop();
    }
    const int level = messageStream::level;
    messageStream::level = 0;
    const bool more = control.loop();
    messageStream::level = level;
    return more;
}


// * * * * * * * * * * * * * * * * Constructors  * * * * * * * * * * * * * * //

Foam::solverLog::solverLog(const Time& runTime)
:
    runTime_(runTime),
    control_(runTime, "log"),
    everyStep_(false),
    full_(true),
    scalarDebug_(SolverPerformance<scalar>::debug),
    vectorDebug_(SolverPerformance<vector>::debug)
{
    read();
    report();
}


// * * * * * * * * * * * * * * * Member Functions  * * * * * * * * * * * * * //

bool Foam::solverLog::loop(Time& runTime)
{
    // The function objects of the step just ended run in here
    if (!quietLoop(runTime))
    {
        return false;
    }
    // Time::loop's own note of a re-read controlDict is silent after a
    // quiet step
    if (runTime.runTimeModifiable() && read())
    {
        report();
    }

    // Asked every step: it counts the intervals
    const bool due = control_.execute();
    full_ =
        due || everyStep_ || runTime.writeTime()
     || runTime.timeIndex() == runTime.startTimeIndex() + 1
     || runTime.value() > runTime.endTime().value() - 0.5*runTime.deltaTValue();

    if (full_)
    {
        Info<< "Time = " << runTime.timeName() << nl << endl;
    }
    else
    {
        // As set now: DebugSwitches may have been re-read in Time::loop
        scalarDebug_ = SolverPerformance<scalar>::debug;
        vectorDebug_ = SolverPerformance<vector>::debug;
        SolverPerformance<scalar>::debug = 0;
        SolverPerformance<vector>::debug = 0;
    }
    return true;
}


bool Foam::solverLog::loop(pimpleControl& pimple) const
{
    return quietLoop(pimple);
}


void Foam::solverLog::end()
{
    if (full_)
    {
        runTime_.printExecutionTime(Info);
    }
    else
    {
        SolverPerformance<scalar>::debug = scalarDebug_;
        SolverPerformance<vector>::debug = vectorDebug_;
    }
}


// ************************************************************************* //

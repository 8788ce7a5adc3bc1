/*---------------------------------------------------------------------------*\
Application
    voidFractionPimpleFoam

Description
    Transient incompressible laminar flow through moving particles, with the
    porosity-weighted equations of SPEC eqs. (3)-(4) (PIMPLE/PISO) and the
    particles advanced by LIGGGHTS in the same processes (coupling library
    libgranularCoupling, dictionary constant/couplingProperties).
\*---------------------------------------------------------------------------*/

#include "fvCFD.H"
#include "pimpleControl.H"
#include "granularCoupling.H"
#include "clockTime.H"
#include "solverLog.H"

int main(int argc, char *argv[])
{
    argList::addNote
    (
        "Porosity-weighted incompressible PISO solver coupled to LIGGGHTS"
    );

    #include "setRootCaseLists.H"
    #include "createTime.H"
    #include "createMesh.H"

    pimpleControl pimple(mesh);

    #include "createFields.H"

    granular::granularCoupling coupling(mesh, voidfraction);
    if (!phi.headerOk())
    {
        // the flux of the initial U with the initial particles' porosity
        phi = fvc::interpolate(voidfraction)*fvc::flux(U);
    }

    const dimensionedScalar nu("nu", dimViscosity, coupling.nu());
    const dimensionedVector gStudy("g", dimAcceleration, coupling.g());

    // The guards can put the fields back to the step's start
    p.oldTime();
    phi.oldTime();
    scalar sumLocalContErr = 0;
    scalar cumulativeContErr = 0;       // of this run segment
    const scalar tStart = runTime.value();
    const scalar tEnd = runTime.endTime().value();
    clockTime wall;
    scalar nextReport = 0;

    solverLog stepLog(runTime);

    Info<< "\nStarting time loop\n" << endl;

    while (stepLog.loop(runTime))
    {
        coupling.printDEM(stepLog.full());
        coupling.update(U);
        voidfraction.correctBoundaryConditions();

        coupling.startFluid();
        surfaceScalarField nuEps("nuEps", fvc::interpolate(voidfraction)*nu);
        // SPEC eq. (3)'s d(eps)/dt, fixed over the fluid step (the
        // particles move only after it): once a step, not per corrector;
        // zero with the diagnostic dropDdtVoidFraction (the gas then is not
        // displaced by moving particles; the solver warns at start)
        volScalarField ddtEps
        (
            IOobject("ddtEps", runTime.timeName(), mesh),
            mesh,
            dimensionedScalar(dimless/dimTime, Zero)
        );
        if (coupling.ddtVoidFraction())
        {
            ddtEps = fvc::ddt(voidfraction);
        }

        // Outer correctors re-evaluate the lagged H(U) so that the fluid's
        // momentum budget closes to the solver tolerance when asked to;
        // nOuterCorrectors 1 is PISO.
        while (stepLog.loop(pimple))
        {
            #include "UEqn.H"

            while (pimple.correct())
            {
                #include "pEqn.H"
            }
        }
        coupling.endFluid();
        coupling.checkFluid(U, p, phi);
        if (stepLog.full())
        {
            #include "interstitialCourantNo.H"
        }

        coupling.evolve(U, p);

        if (runTime.writeTime())
        {
            coupling.write();
        }
        runTime.write();
        stepLog.end();

        // Progress: simulated time, percent and ETA
        const scalar elapsed = wall.elapsedTime();
        if (elapsed >= nextReport || runTime.value() >= tEnd - 0.5*runTime.deltaTValue())
        {
            const scalar frac =
                (runTime.value() - tStart)/max(tEnd - tStart, VSMALL);
            const scalar eta = frac > 0 ? elapsed*(1 - frac)/frac : 0;
            Info<< "Progress: t = " << runTime.timeName() << " s ("
                << label(100*frac) << " %), wall " << label(elapsed)
                << " s, ETA " << label(eta) << " s, continuity "
                << sumLocalContErr << endl;
            nextReport = elapsed + 10;
        }
    }

    // The end is always restartable, also when a restart from a guard's
    // write has shifted the write times off the end time
    if (runTime.timeIndex() > runTime.startTimeIndex() && !runTime.writeTime())
    {
        runTime.writeNow();
        coupling.write();
    }
    coupling.report();
    Info<< "End\n" << endl;
    return 0;
}

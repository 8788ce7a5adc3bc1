// SPEC eq. (3): d(eps)/dt + div(eps U) = 0 closes the pressure (ddtEps:
// the step's d(eps)/dt, zero with the diagnostic dropDdtVoidFraction)
volScalarField rAU(1.0/UEqn.A());
surfaceScalarField rAUf("rAUf", fvc::interpolate(rAU));
volVectorField HbyA(constrainHbyA(rAU*UEqn.H(), U, p));
surfaceScalarField epsf("epsf", fvc::interpolate(voidfraction));
// Superficial predicted flux; ddtCorr keeps the Rhie-Chow coupling strong
// when rAU ~ dt is small (without it a velocity checkerboard appears)
surfaceScalarField phiHbyA
(
    "phiHbyA",
    epsf*fvc::flux(HbyA)
  + fvc::interpolate(voidfraction*rAU)*fvc::ddtCorr(voidfraction, U, phi)
);

// Coefficient of grad p in the face velocity
surfaceScalarField Dp("Dp", rAUf);
if (coupling.epsGradP())
{
    Dp *= epsf;
}

surfaceScalarField pFlux("pFlux", 0*phi);

while (pimple.correctNonOrthogonal())
{
    fvScalarMatrix pEqn
    (
        fvm::laplacian(epsf*Dp, p)
     ==
        fvc::div(phiHbyA) + ddtEps
    );
    pEqn.setReference(pRefCell, pRefValue);
    pEqn.solve(mesh.solver(p.select(pimple.finalInnerIter())));

    if (pimple.finalNonOrthogonalIter())
    {
        pFlux = pEqn.flux();
        phi = phiHbyA - pFlux;
    }
}

{
    // the error of the equation solved (with the diagnostic: div(phi))
    volScalarField contErr(ddtEps + fvc::div(phi));
    sumLocalContErr = runTime.deltaTValue()*
        mag(contErr)().weightedAverage(mesh.V()).value();
    const scalar globalContErr = runTime.deltaTValue()*
        contErr.weightedAverage(mesh.V()).value();
    cumulativeContErr += globalContErr;
    if (stepLog.full())
    {
        Info<< "time step continuity errors : sum local = " << sumLocalContErr
            << ", global = " << globalContErr
            << ", cumulative = " << cumulativeContErr << endl;
    }
}

// The Gauss gradient sums to zero over a closed or periodic mesh, so this
// update keeps the fluid momentum budget exact (a flux reconstruction
// would not)
if (coupling.epsGradP())
{
    U = HbyA - rAU*voidfraction*fvc::grad(p);
}
else
{
    U = HbyA - rAU*fvc::grad(p);
}
U.correctBoundaryConditions();

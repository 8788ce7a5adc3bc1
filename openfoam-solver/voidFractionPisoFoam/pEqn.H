// SPEC eq. (3): d(eps)/dt + div(eps U) = 0 closes the pressure.
volScalarField rAU(1.0/UEqn.A());
surfaceScalarField rAUf("rAUf", fvc::interpolate(rAU));
volVectorField HbyA(constrainHbyA(rAU*UEqn.H(), U, p));
surfaceScalarField epsf("epsf", fvc::interpolate(voidfraction));
surfaceScalarField phiHbyA("phiHbyA", fvc::flux(HbyA));

// Coefficient of grad p in the face velocity
surfaceScalarField Dp("Dp", rAUf);
if (coupling.epsGradP())
{
    Dp *= epsf;
}

while (piso.correctNonOrthogonal())
{
    fvScalarMatrix pEqn
    (
        fvm::laplacian(epsf*Dp, p)
     ==
        fvc::div(epsf*phiHbyA) + fvc::ddt(voidfraction)
    );
    pEqn.setReference(pRefCell, pRefValue);
    pEqn.solve(mesh.solver(p.select(piso.finalInnerIter())));

    if (piso.finalNonOrthogonalIter())
    {
        phi = epsf*phiHbyA - pEqn.flux();
    }
}

{
    volScalarField contErr(fvc::ddt(voidfraction) + fvc::div(phi));
    sumLocalContErr = runTime.deltaTValue()*
        mag(contErr)().weightedAverage(mesh.V()).value();
}

if (coupling.epsGradP())
{
    U = HbyA - rAU*voidfraction*fvc::grad(p);
}
else
{
    U = HbyA - rAU*fvc::grad(p);
}
U.correctBoundaryConditions();

Info<< "Reading field p (kinematic, hydrostatic part removed)\n" << endl;
volScalarField p
(
    IOobject("p", runTime.timeName(), mesh, IOobject::MUST_READ,
        IOobject::AUTO_WRITE),
    mesh
);

Info<< "Reading field U (interstitial)\n" << endl;
volVectorField U
(
    IOobject("U", runTime.timeName(), mesh, IOobject::MUST_READ,
        IOobject::AUTO_WRITE),
    mesh
);

Info<< "Reading field voidfraction\n" << endl;
volScalarField voidfraction
(
    IOobject("voidfraction", runTime.timeName(), mesh, IOobject::MUST_READ,
        IOobject::AUTO_WRITE),
    mesh
);
voidfraction.oldTime();

// Volumetric (superficial) face flux, eps_f U_f . S_f
surfaceScalarField phi
(
    IOobject("phi", runTime.timeName(), mesh, IOobject::READ_IF_PRESENT,
        IOobject::AUTO_WRITE),
    fvc::interpolate(voidfraction)*fvc::flux(U)
);

label pRefCell = 0;
scalar pRefValue = 0.0;
setRefCell(p, pimple.dict(), pRefCell, pRefValue);
mesh.setFluxRequired(p.name());

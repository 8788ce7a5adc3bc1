// The Courant number with the interstitial velocity, as the guard's
// maxCourant measures it (0.5 sum|phi| dt/(eps V)), in CourantNo.H's form
{
    const scalarField sumPhi
    (
        fvc::surfaceSum(mag(phi))().primitiveField()
       /max(voidfraction.primitiveField(), SMALL)
    );
    const scalarField& V = mesh.V().field();

    Info<< "Courant Number mean: "
        << 0.5*gSum(sumPhi)/gSum(V)*runTime.deltaTValue()
        << " max: " << 0.5*gMax(sumPhi/V)*runTime.deltaTValue() << endl;
}

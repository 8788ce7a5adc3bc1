// SPEC eq. (4) divided by rho_f, in conservative form: the particle
// reaction enters as -Ksl U (implicit) + fParticles (explicit).
fvVectorMatrix UEqn
(
    fvm::ddt(voidfraction, U)
  + fvm::div(phi, U)
  - fvm::laplacian(nuEps, U)
 ==
    coupling.momentumSource(U)
);
if (coupling.fluidGravity())
{
    UEqn -= voidfraction*gStudy;
}

UEqn.relax();

if (pimple.momentumPredictor())
{
    if (coupling.epsGradP())
    {
        solve(UEqn == -voidfraction*fvc::grad(p));
    }
    else
    {
        solve(UEqn == -fvc::grad(p));
    }
}

#include "pressureGradientForce.H"
#include "granularCoupling.H"
#include "addToRunTimeSelectionTable.H"
#include "mathematicalConstants.H"
#include "fvcGrad.H"

namespace Foam
{
namespace granular
{
namespace forceModels
{
defineTypeNameAndDebug(pressureGradientForce, 0);
addToRunTimeSelectionTable(forceModel, pressureGradientForce, dictionary);
}
}
}


Foam::granular::forceModels::pressureGradientForce::pressureGradientForce
(
    const word& name,
    const dictionary& coeffs,
    const granularCoupling& coupling
)
:
    forceModel(name, coeffs, coupling)
{}


void Foam::granular::forceModels::pressureGradientForce::force
(
    const volVectorField&,
    const volScalarField& p,
    vectorField& f
) const
{
    const granularParcels& here = coupling_.parcels();
    vectorField gradpP;
    coupling_.voidFraction().atParticles
    (
        here, coupling_.exchange(), fvc::grad(p), gradpP
    );
    const scalar rho = coupling_.rho();
    f.setSize(here.size());
    forAll(here.x, k)
    {
        if (!here.owned[k])
        {
            f[k] = Zero;
            continue;
        }
        const scalar Vp =
            4.0/3.0*constant::mathematical::pi*pow3(here.r[k]);
        // -V_p rho grad p
        f[k] = -Vp*rho*gradpP[k];
    }
}

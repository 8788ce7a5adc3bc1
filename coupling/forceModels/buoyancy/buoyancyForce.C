#include "buoyancyForce.H"
#include "granularCoupling.H"
#include "addToRunTimeSelectionTable.H"
#include "mathematicalConstants.H"

namespace Foam
{
namespace granular
{
namespace forceModels
{
defineTypeNameAndDebug(buoyancyForce, 0);
addToRunTimeSelectionTable(forceModel, buoyancyForce, dictionary);
}
}
}


Foam::granular::forceModels::buoyancyForce::buoyancyForce
(
    const word& name,
    const dictionary& coeffs,
    const granularCoupling& coupling
)
:
    forceModel(name, coeffs, coupling)
{}


void Foam::granular::forceModels::buoyancyForce::force
(
    const volVectorField&,
    const volScalarField&,
    vectorField& f
) const
{
    const granularParcels& here = coupling_.parcels();
    const scalar rho = coupling_.rho();
    const vector& g = coupling_.g();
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
        // -rho_f V_p g
        f[k] = -(rho*Vp)*g;
    }
}

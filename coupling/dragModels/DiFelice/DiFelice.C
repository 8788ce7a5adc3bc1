#include "DiFelice.H"
#include "addToRunTimeSelectionTable.H"
#include "mathematicalConstants.H"

namespace Foam
{
namespace granular
{
namespace dragModels
{
defineTypeNameAndDebug(DiFelice, 0);
addToRunTimeSelectionTable(dragModel, DiFelice, dictionary);
}
}
}

Foam::granular::dragModels::DiFelice::DiFelice
(
    const dictionary& dict,
    const dictionary& coeffs
)
:
    dragModel(dict, coeffs)
{}

Foam::scalar Foam::granular::dragModels::DiFelice::beta
(
    scalar r,
    scalar eps,
    scalar slip,
    scalar rho,
    scalar mu
) const
{
    const scalar Re = Rep(r, eps, slip, rho, mu);
    // 0.5 Cd0 rho pi r^2 eps^2 |u-v| written as Cd0*Re/slip to stay finite
    // as slip -> 0 (Cd0*Re -> 4.8^2 * Re^0 limit is finite: Stokes-like).
    const scalar CdRe = sqr(0.63*sqrt(Re) + 4.8);
    const scalar fSlip = 0.5*CdRe*(mu/(2*r*eps))*constant::mathematical::pi
        *sqr(r)*sqr(eps);
    return fSlip*pow(eps, -chi(Re));
}

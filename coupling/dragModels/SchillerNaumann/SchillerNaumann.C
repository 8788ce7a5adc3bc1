#include "SchillerNaumann.H"
#include "DiFelice.H"
#include "addToRunTimeSelectionTable.H"
#include "mathematicalConstants.H"

namespace Foam
{
namespace granular
{
namespace dragModels
{
defineTypeNameAndDebug(SchillerNaumann, 0);
addToRunTimeSelectionTable(dragModel, SchillerNaumann, dictionary);
}
}
}

Foam::granular::dragModels::SchillerNaumann::SchillerNaumann
(
    const dictionary& dict,
    const dictionary& coeffs
)
:
    dragModel(dict, coeffs),
    crowding_(coeffs.lookupOrDefault<Switch>("crowding", false))
{}

Foam::scalar Foam::granular::dragModels::SchillerNaumann::beta
(
    scalar r,
    scalar eps,
    scalar slip,
    scalar rho,
    scalar mu
) const
{
    // Single-sphere Reynolds number on the interstitial slip
    const scalar Re = max(2*rho*r*slip/mu, SMALL);
    const scalar CdRe =
        Re < 1000 ? 24*(1 + 0.15*pow(Re, 0.687)) : 0.44*Re;
    // 0.5 Cd rho pi r^2 |u-v| = 0.5 (Cd Re) mu/(2r) pi r^2
    scalar b = 0.5*CdRe*mu/(2*r)*constant::mathematical::pi*sqr(r);
    if (crowding_)
    {
        const scalar ReEps = Rep(r, eps, slip, rho, mu);
        b *= pow(eps, 2 - DiFelice::chi(ReEps));
    }
    return b;
}

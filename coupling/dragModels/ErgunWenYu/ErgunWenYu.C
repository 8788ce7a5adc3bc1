#include "ErgunWenYu.H"
#include "addToRunTimeSelectionTable.H"
#include "mathematicalConstants.H"

namespace Foam
{
namespace granular
{
namespace dragModels
{
defineTypeNameAndDebug(ErgunWenYu, 0);
addToRunTimeSelectionTable(dragModel, ErgunWenYu, dictionary);
}
}
}

Foam::granular::dragModels::ErgunWenYu::ErgunWenYu
(
    const dictionary& dict,
    const dictionary& coeffs
)
:
    dragModel(dict, coeffs),
    epsSwitch_(coeffs.lookupOrDefault<scalar>("epsSwitch", 0.8))
{
    if (epsSwitch_ <= 0 || epsSwitch_ > 1)
    {
        FatalIOErrorInFunction(coeffs)
            << "epsSwitch " << epsSwitch_ << " must lie in (0, 1]"
            << exit(FatalIOError);
    }
}

Foam::scalar Foam::granular::dragModels::ErgunWenYu::B
(
    scalar d,
    scalar eps,
    scalar slip,
    scalar rho,
    scalar mu
) const
{
    const scalar epsS = max(1 - eps, SMALL);
    if (eps < epsSwitch_)
    {
        return 150*sqr(epsS)*mu/(eps*sqr(d)) + 1.75*epsS*rho*slip/d;
    }
    const scalar ReEps = max(eps*rho*d*slip/mu, SMALL);
    const scalar CdRe = 24*(1 + 0.15*pow(ReEps, 0.687));
    // 0.75 Cd eps epsS rho slip / d eps^-2.65 with Cd = CdRe/ReEps
    return 0.75*CdRe*epsS*mu/sqr(d)*pow(eps, -2.65);
}

Foam::scalar Foam::granular::dragModels::ErgunWenYu::beta
(
    scalar r,
    scalar eps,
    scalar slip,
    scalar rho,
    scalar mu
) const
{
    const scalar d = 2*r;
    const scalar Vp = constant::mathematical::pi*pow3(d)/6;
    // Gidaspow's B multiplies the slip in the two-fluid momentum equations
    // that share -eps grad p, i.e. it is already the pure drag of pairing A
    return B(d, eps, slip, rho, mu)*Vp/max(1 - eps, SMALL);
}

/*---------------------------------------------------------------------------*\
Class
    Foam::granular::dragModels::ErgunWenYu

Description
    Gidaspow's blend: Ergun (1952) for eps < epsSwitch (default 0.8), Wen-Yu
    (1966) above. Per particle, beta_i = B V_p / (1 - eps) from the
    volumetric exchange coefficient B, converted to the pure-drag convention
    (B multiplies the superficial-to-interstitial slip once, pairing A).
      Ergun:  B = 150 (1-eps)^2 mu / (eps d^2) + 1.75 (1-eps) rho |u-v| / d
      Wen-Yu: B = 0.75 Cd eps (1-eps) rho |u-v| / d eps^-2.65,
              Cd = 24/(eps Re)(1 + 0.15 (eps Re)^0.687), Re = rho d |u-v|/mu
    In a fixed bed, -dp/dz = B U_s / eps^2 reproduces Ergun's equation.
\*---------------------------------------------------------------------------*/

#ifndef granularErgunWenYu_H
#define granularErgunWenYu_H

#include "dragModel.H"

namespace Foam
{
namespace granular
{
namespace dragModels
{

class ErgunWenYu : public dragModel
{
    scalar epsSwitch_;

public:
    TypeName("ErgunWenYu");

    ErgunWenYu(const dictionary& dict, const dictionary& coeffs);

    scalar beta
    (
        scalar r,
        scalar eps,
        scalar slip,
        scalar rho,
        scalar mu
    ) const override;

    //- Volumetric exchange coefficient B [kg/m3/s]
    scalar B(scalar d, scalar eps, scalar slip, scalar rho, scalar mu) const;
};

} // End namespace dragModels
} // End namespace granular
} // End namespace Foam

#endif

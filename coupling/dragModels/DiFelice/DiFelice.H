/*---------------------------------------------------------------------------*\
Class
    Foam::granular::dragModels::DiFelice

Description
    Di Felice (1994) drag, SPEC eqs. (6)-(10):
        f_d = 0.5 c_d0 rho pi r^2 eps^2 |u-v| (u-v) eps^-chi
    (pure drag, pairing A); pairing B divides by eps, giving eq. (6).
\*---------------------------------------------------------------------------*/

#ifndef granularDiFelice_H
#define granularDiFelice_H

#include "dragModel.H"

namespace Foam
{
namespace granular
{
namespace dragModels
{

class DiFelice : public dragModel
{
public:
    TypeName("DiFelice");

    DiFelice(const dictionary& dict, const dictionary& coeffs);

    scalar beta
    (
        scalar r,
        scalar eps,
        scalar slip,
        scalar rho,
        scalar mu
    ) const override;

    //- SPEC eq. (8)
    static scalar chi(scalar Re)
    {
        return 3.7 - 0.65*exp(-sqr(1.5 - log10(Re))/2);
    }

    //- SPEC eq. (9)
    static scalar Cd0(scalar Re)
    {
        return sqr(0.63 + 4.8/sqrt(Re));
    }
};

} // End namespace dragModels
} // End namespace granular
} // End namespace Foam

#endif

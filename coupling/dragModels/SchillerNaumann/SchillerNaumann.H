/*---------------------------------------------------------------------------*\
Class
    Foam::granular::dragModels::SchillerNaumann

Description
    Single-sphere Schiller-Naumann drag, c_d = 24/Re (1 + 0.15 Re^0.687)
    below Re = 1000 and 0.44 above, with the same eps^(2-chi) crowding
    correction as Di Felice only when crowding is true (default false: the
    dilute-limit law, SPEC section 3 alternative).
\*---------------------------------------------------------------------------*/

#ifndef granularSchillerNaumann_H
#define granularSchillerNaumann_H

#include "dragModel.H"
#include "Switch.H"

namespace Foam
{
namespace granular
{
namespace dragModels
{

class SchillerNaumann : public dragModel
{
    Switch crowding_;

public:
    TypeName("SchillerNaumann");

    SchillerNaumann(const dictionary& dict, const dictionary& coeffs);

    scalar beta
    (
        scalar r,
        scalar eps,
        scalar slip,
        scalar rho,
        scalar mu
    ) const override;
};

} // End namespace dragModels
} // End namespace granular
} // End namespace Foam

#endif

/*---------------------------------------------------------------------------*\
Class
    Foam::granular::forceModels::buoyancyForce

Description
    Archimedes' buoyancy f = -rho_f V_p g, part of f_f,i in SPEC eq. (1)
    for pairings A and B (SPEC section 3): their fluid pressure p is the
    pressure less its hydrostatic part rho_f g.x, which reaches the
    particles as this force, so the fluid equation carries no gravity and
    fluid plus particle momentum changes only by the external forces.
    No settings.
\*---------------------------------------------------------------------------*/

#ifndef granularBuoyancyForce_H
#define granularBuoyancyForce_H

#include "forceModel.H"

namespace Foam
{
namespace granular
{
namespace forceModels
{

class buoyancyForce : public forceModel
{
public:
    TypeName("buoyancy");

    buoyancyForce
    (
        const word& name,
        const dictionary& coeffs,
        const granularCoupling& coupling
    );

    void force
    (
        const volVectorField& U,
        const volScalarField& p,
        vectorField& f
    ) const override;
};

} // End namespace forceModels
} // End namespace granular
} // End namespace Foam

#endif

/*---------------------------------------------------------------------------*\
Class
    Foam::granular::forceModels::pressureGradientForce

Description
    The pressure-gradient force f = -V_p grad p (rho_f times the kinematic
    p), part of f_f,i in SPEC eq. (1) for pairing A (SPEC section 3, whose
    pure drag leaves it out). grad p is read at the particles through the
    transpose of the porosity model's volume spreading
    (voidFractionModel::atParticles), so summed over the particles it
    complements the fluid's -eps grad p exactly and the momentum budget
    closes. No settings.
\*---------------------------------------------------------------------------*/

#ifndef granularPressureGradientForce_H
#define granularPressureGradientForce_H

#include "forceModel.H"

namespace Foam
{
namespace granular
{
namespace forceModels
{

class pressureGradientForce : public forceModel
{
public:
    TypeName("pressureGradient");

    pressureGradientForce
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

/*---------------------------------------------------------------------------*\
Class
    Foam::granular::dragModel

Description
    Fluid-particle drag laws (SPEC section 3). Each model returns the drag
    coefficient beta_i of one particle, f_d = beta_i (u - v), in the
    "pure drag" convention of pairing A (CFDEMcoupling's model A). The
    coupling divides by eps for pairing B, since for every law the total
    fluid force on a particle of a homogeneous suspension is f_d / eps
    (drag plus the pressure-gradient force of that suspension).

    Selected by the keyword dragModel in constant/couplingProperties, with
    the coefficients in <Model>Coeffs.
\*---------------------------------------------------------------------------*/

#ifndef granularDragModel_H
#define granularDragModel_H

#include "dictionary.H"
#include "runTimeSelectionTables.H"
#include "autoPtr.H"
#include "typeInfo.H"

namespace Foam
{
namespace granular
{

class dragModel
{
protected:
    const dictionary& coeffs_;

public:
    TypeName("dragModel");

    declareRunTimeSelectionTable
    (
        autoPtr,
        dragModel,
        dictionary,
        (const dictionary& dict, const dictionary& coeffs),
        (dict, coeffs)
    );

    dragModel(const dictionary& dict, const dictionary& coeffs);

    static autoPtr<dragModel> New(const dictionary& dict);

    virtual ~dragModel() = default;

    //- Drag coefficient beta [kg/s] of one sphere
    //  radius r, local porosity eps, slip speed |u - v|, fluid density
    //  rho and dynamic viscosity mu.
    virtual scalar beta
    (
        scalar r,
        scalar eps,
        scalar slip,
        scalar rho,
        scalar mu
    ) const = 0;

    //- Particle Reynolds number, SPEC eq. (10), guarded for slip -> 0
    static scalar Rep(scalar r, scalar eps, scalar slip, scalar rho, scalar mu)
    {
        return max(2*rho*r*eps*slip/mu, SMALL);
    }
};

} // End namespace granular
} // End namespace Foam

#endif

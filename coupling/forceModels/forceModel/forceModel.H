/*---------------------------------------------------------------------------*\
Class
    Foam::granular::forceModel

Description
    One fluid-particle force, f_f,i of SPEC eq. (1), in CFDEMcoupling's
    forceModels style: the coupling holds the list

        forceModels (drag buoyancy);          // constant/couplingProperties

    (or the list of the pairing named by modelType, couplingPairing.H) and
    asks every model, in the list's order, for its force on each parcel;
    a model's settings are in <name>Coeffs (or the main dictionary).

    A force whose reaction the fluid takes through the momentum source
    (the drag) deposits it in setReaction(), with the fluid at t^n, and
    says so with exchanged(): the coupling then checks that the particles
    got minus what the fluid got. The others act on the particles only;
    their reaction is already in the fluid's pressure (pressure-gradient
    force, buoyancy: SPEC section 3).

    Selected by name through the run-time selection table; a wrong name
    lists the valid ones.
\*---------------------------------------------------------------------------*/

#ifndef granularForceModel_H
#define granularForceModel_H

#include "volFields.H"
#include "runTimeSelectionTables.H"
#include "autoPtr.H"
#include "typeInfo.H"

namespace Foam
{
namespace granular
{

class granularCoupling;

class forceModel
{
protected:
    const word name_;

    //- <name>Coeffs, or the main dictionary without one
    const dictionary& coeffs_;

    //- The parcels, porosity, share store and fluid properties of the
    //  current step
    const granularCoupling& coupling_;

public:
    TypeName("forceModel");

    declareRunTimeSelectionTable
    (
        autoPtr,
        forceModel,
        dictionary,
        (
            const word& name,
            const dictionary& coeffs,
            const granularCoupling& coupling
        ),
        (name, coeffs, coupling)
    );

    forceModel
    (
        const word& name,
        const dictionary& coeffs,
        const granularCoupling& coupling
    );

    //- The model called name, with its coefficients from dict's
    //  <name>Coeffs
    static autoPtr<forceModel> New
    (
        const word& name,
        const dictionary& dict,
        const granularCoupling& coupling
    );

    //- Fatal error listing the valid names unless name is one
    static void checkName(const word& name, const dictionary& dict);

    virtual ~forceModel() = default;

    const word& name() const { return name_; }

    //- Before the fluid solve, with the fluid at t^n: add the fluid's
    //  reaction to the implicit coefficient K [1/s] and the explicit
    //  source S [m/s2] (kinematic, per cell). Default: none.
    virtual void setReaction
    (
        const volVectorField& U,
        scalarField& K,
        vectorField& S
    )
    {}

    //- True when the fluid received minus this force through K and S
    virtual bool exchanged() const { return false; }

    //- True when the force is beta (u_p - v) and the DEM re-evaluates it
    //  from each DEM step's particle velocity (fix couple/granular's drag
    //  part); false: the force of force() is held over the coupling step
    virtual bool followsParticle() const { return false; }

    //- After force(), for a model that follows the particle: beta [kg/s]
    //  and the fluid velocity u_p it used on each parcel of this rank
    virtual void linearisation(scalarField& beta, vectorField& Up) const
    {}

    //- After the fluid solve, with U^{n+1} and p^{n+1}: the force [N] on
    //  each parcel of this rank, zero for halo copies. Collective: every
    //  rank calls it, in the list's order.
    virtual void force
    (
        const volVectorField& U,
        const volScalarField& p,
        vectorField& f
    ) const = 0;
};

} // End namespace granular
} // End namespace Foam

#endif

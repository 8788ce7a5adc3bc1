/*---------------------------------------------------------------------------*\
Class
    Foam::granular::forceModels::dragForce

Description
    The fluid's drag on each particle, f = beta (u - v), SPEC eqs. (6)-(10),
    with beta from the dragModel selection (dragModel.H, in the pure-drag
    convention) and the exponent of the pairing (couplingPairing.H):
      A             f_f0 eps^-chi (net eps^(2-chi)): beta as it is;
      B, study...   eq. (6), f_f0 eps^-(chi+1): beta/eps, the drag plus
                    the pressure-gradient force of a homogeneous suspension.
    beta is computed with the fluid at t^n and deposited through the
    porosity model's shares into the fluid's momentum source (implicit:
    Ksl += w beta/(rho V), fParticles += w beta v/(rho V); explicit: the
    force itself). The particle gets beta (u^{n+1} - v) with v its velocity
    on each DEM step (dragUpdate demStep, the default; the fluid is given
    the difference to beta (u^{n+1} - v^n) at the next step), or
    beta (u^{n+1} - v^n) held (dragUpdate couplingStep), or the kept
    explicit force; both phases receive the same impulse.

    Entries (constant/couplingProperties, or in dragCoeffs):
        dragModel  DiFelice;            // SchillerNaumann, ErgunWenYu
        <dragModel>Coeffs { ... }
\*---------------------------------------------------------------------------*/

#ifndef granularDragForce_H
#define granularDragForce_H

#include "forceModel.H"
#include "dragModel.H"

namespace Foam
{
namespace granular
{
namespace forceModels
{

class dragForce : public forceModel
{
    autoPtr<dragModel> drag_;

    //- Per parcel, with the pairing's exponent [kg/s]
    scalarField beta_;

    //- Explicit coupling: the force that entered the fluid source
    vectorField fDragOld_;

    //- The fluid velocity at each parcel from the last force()
    mutable vectorField Up_;

    //- The explicit step is checked on the first coupling step, where a
    //  bed at rest meets the gas (the largest slip of the run)
    bool checked_;

    //- Refuses an explicit coupling step beyond its stable limit
    void checkExplicitStep() const;

public:
    TypeName("drag");

    dragForce
    (
        const word& name,
        const dictionary& coeffs,
        const granularCoupling& coupling
    );

    void setReaction
    (
        const volVectorField& U,
        scalarField& K,
        vectorField& S
    ) override;

    bool exchanged() const override { return true; }

    //- Implicit coupling with dragUpdate demStep (the default)
    bool followsParticle() const override;

    void linearisation(scalarField& beta, vectorField& Up) const override;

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

/*---------------------------------------------------------------------------*\
Class
    Foam::granular::couplingPairing

Description
    A pairing of the particle force list with the fluid momentum equation
    (SPEC section 3). A drag law only balances a bed's weight together with
    the matching fluid pressure term, so the three valid combinations are
    kept in one table here, and everything else (the force models, the
    solver's UEqn.H/pEqn.H) asks this class:

      modelType     forceModels                        drag           fluid
      A             (drag pressureGradient buoyancy)   f_f0 eps^-chi  -eps grad p
      B (default)   (drag buoyancy)                    eq. (6)        -grad p
      studyLiteral  (drag)                             eq. (6)        -eps grad p + eps g

    Entries in constant/couplingProperties:
        modelType    A | B | studyLiteral;   // shorthand: the list and the fluid form
        forceModels  (drag buoyancy);         // optional: one of the lists above

    With only modelType the list is the pairing's. With only forceModels
    the pairing is the one whose list it is (any order; the forces are
    added in the order given). With both they must match. Any other list
    is refused with the valid combinations. Force models outside the
    table (none yet: a lift, an added mass) may be added to any pairing's
    list. The older switches
    pressureGradientForce and buoyancy (yes/no, without forceModels) still
    edit the pairing's list, with a warning that the pairing is then
    inconsistent (kept to demonstrate what the missing force costs).
\*---------------------------------------------------------------------------*/

#ifndef granularCouplingPairing_H
#define granularCouplingPairing_H

#include "dictionary.H"
#include "wordList.H"

namespace Foam
{
namespace granular
{

class couplingPairing
{
public:
    //- One row of the table above
    struct combination
    {
        const char* name;
        const char* forces;     // the list, as it is written
        bool pureDrag;          // drag f_f0 eps^-chi (else eq. (6), /eps)
        bool epsGradP;          // fluid -eps grad p (else -grad p)
        bool fluidGravity;      // fluid + eps g
        const char* fluid;      // the fluid's pressure form, for messages
    };

    //- The valid combinations: A, B, studyLiteral
    static const combination table[3];

private:
    const combination* pairing_;

    //- The force models in the order they are added
    wordList forces_;

    static wordList words(const char* list);
    static bool sameSet(const wordList& a, const wordList& b);

    //- The valid combinations, one a line, for the messages
    static string combinations();

public:
    explicit couplingPairing(const dictionary& dict);

    //- A, B or studyLiteral
    word name() const { return pairing_->name; }

    //- The forceModels list in use
    const wordList& forceModels() const { return forces_; }

    bool has(const word& force) const { return forces_.found(force); }

    //- Drag in the pure-drag convention f_f0 eps^-chi (pairing A); else
    //  the total fluid force of eq. (6), the drag coefficient over eps
    bool pureDrag() const { return pairing_->pureDrag; }

    //- The fluid's pressure term is -eps grad p (A, studyLiteral), else
    //  -grad p (B)
    bool epsGradP() const { return pairing_->epsGradP; }

    //- The fluid equation carries eps g (studyLiteral only; A and B take
    //  the hydrostatic part out of p and give it to the particles as
    //  buoyancy)
    bool fluidGravity() const { return pairing_->fluidGravity; }

    //- The fluid's pressure form, as printed at start
    const char* fluidForm() const { return pairing_->fluid; }
};

} // End namespace granular
} // End namespace Foam

#endif

/*---------------------------------------------------------------------------*\
Class
    Foam::granular::voidFractionModel

Description
    Local porosity from the particles (SPEC section 4). A model adds each
    particle's volume to the solid-volume field of the cells it assigns it
    to; eps = 1 - Vs/V is then bounded to [minVoidFraction, 1] because a
    packed-bed edge in small cells otherwise gives eps <= 0. The porosity a
    particle sees is that of the cell holding its centre.

    Entries in constant/couplingProperties:
        voidFractionModel  centre | neighbourhood | divided;
        <model>Coeffs { minVoidFraction 0.1; }
\*---------------------------------------------------------------------------*/

#ifndef granularVoidFractionModel_H
#define granularVoidFractionModel_H

#include "volFields.H"
#include "runTimeSelectionTables.H"
#include "granularParcels.H"

namespace Foam
{
namespace granular
{

class particleExchange;

class voidFractionModel
{
protected:
    const fvMesh& mesh_;
    const dictionary& coeffs_;
    scalar minVoidFraction_;

public:
    TypeName("voidFractionModel");

    declareRunTimeSelectionTable
    (
        autoPtr,
        voidFractionModel,
        dictionary,
        (const fvMesh& mesh, const dictionary& coeffs),
        (mesh, coeffs)
    );

    voidFractionModel(const fvMesh& mesh, const dictionary& coeffs);

    static autoPtr<voidFractionModel> New
    (
        const fvMesh& mesh,
        const dictionary& dict
    );

    virtual ~voidFractionModel() = default;

    //- Distance by which a particle may reach into another rank's cells
    virtual scalar halo(scalar rMax) const { return 0; }

    //- Add particle volumes to Vs (cell solid volume, m3)
    virtual void addSolidVolume
    (
        const granularParcels& parcels,
        const particleExchange& exchange,
        scalarField& Vs
    ) const = 0;

    //- Turn cell solid volumes into a porosity field (may smooth)
    virtual void porosity(const scalarField& Vs, volScalarField& eps) const;

    //- Full update: eps field and the porosity each owned parcel sees.
    //  Returns the number of cells clipped at minVoidFraction.
    label update
    (
        const granularParcels& parcels,
        const particleExchange& exchange,
        volScalarField& eps,
        scalarField& epsP
    ) const;

    //- A cell field as the particles of each cell see it: the transpose of
    //  the volume spreading, so that summed over particles V_p f_p equals
    //  sum_c (1 - eps_c) V_c f_c. Pairing A's -V_p grad p then exactly
    //  complements the fluid's -eps grad p (SPEC section 3). Centre takes
    //  the particle's own cell; models that spread per particle (divided)
    //  override atParticles instead.
    virtual tmp<volVectorField> particleAverage
    (
        const tmp<volVectorField>& f
    ) const
    {
        return f;
    }

    //- f as each owned parcel sees it (the transpose above); halo copies
    //  get zero
    virtual void atParticles
    (
        const granularParcels& parcels,
        const particleExchange& exchange,
        const tmp<volVectorField>& f,
        vectorField& fp
    ) const;

    //- The cells each owned parcel exchanges drag with, and their weights
    //  (summing to one): the drag reads the fluid velocity through them and
    //  deposits its coefficient through the same weights, so the exchange
    //  stays equal and opposite (SPEC eq. 5) while the drag coefficient
    //  field is as smooth as the porosity. Default: the parcel's own cell;
    //  halo copies get none. A spreading model lists, for owned parcels
    //  and halo copies alike, the shares in this rank's cells; the
    //  partial sums are completed by particleExchange::sumOverCopies.
    virtual void dragShares
    (
        const granularParcels& parcels,
        const particleExchange& exchange,
        labelListList& cells,
        scalarListList& weights
    ) const;

    //- True when dragShares reaches beyond the own cell (halo copies
    //  carry shares, parallel runs complete the sums across ranks)
    virtual bool spreadsDrag() const { return false; }

    scalar minVoidFraction() const { return minVoidFraction_; }
};

} // End namespace granular
} // End namespace Foam

#endif

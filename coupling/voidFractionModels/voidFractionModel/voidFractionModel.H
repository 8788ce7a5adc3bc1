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
#include "DynamicList.H"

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

    //- The last update's solid volume deposited into the cells before the
    //  floor (sum of Vs) and the owned particles' volume, both summed over
    //  the ranks; computed only when tallyVolumes(true) asked for them (the
    //  momentum budget file's columns: two global sums a coupling step)
    mutable bool tally_;
    mutable scalar depositedVolume_;
    mutable scalar particleVolume_;

    //- Per parcel (owned and halo copies) the cells of this rank it
    //  exchanges drag with and their weights, filled once per coupling
    //  step by update: the porosity, the drag and the field reads all use
    //  this one store. Flat (parcel k's shares are entries
    //  shareStart_[k] to shareStart_[k+1]) so that a step allocates
    //  nothing per particle.
    mutable DynamicList<label> shareStart_;
    mutable DynamicList<label> shareCell_;
    mutable DynamicList<scalar> shareWeight_;

    //- Append parcel k's shares to the store. Default: the own cell with
    //  weight 1 for an owned parcel (SPEC eq. 5), none for a halo copy. A
    //  spreading model (divided) lists, for owned parcels and halo copies
    //  alike, the shares in this rank's cells; the partial sums are
    //  completed by particleExchange::sumOverCopies.
    virtual void addShares
    (
        const granularParcels& parcels,
        const particleExchange& exchange,
        const label k
    ) const;

    //- In a decomposed run, before completeShares: a model whose rule for
    //  a particle's shares depends on the cells a rank sees makes its
    //  copies agree (divided: exact or sampled). Default: nothing.
    virtual void agreeShares
    (
        const granularParcels&,
        const particleExchange&
    ) const
    {}

    //- In a decomposed run, the owner of each particle puts into its
    //  centre's cell what its copies' shares, summed over the ranks, miss
    //  of one (see the .C), so that every particle's shares sum to one
    void completeShares
    (
        const granularParcels& parcels,
        const particleExchange& exchange
    ) const;

    //- Add w to parcel k's share of cell c (a new entry if it has none)
    void addShare(const label k, const label c, const scalar w) const
    {
        for (label i = shareStart_[k]; i < shareCell_.size(); ++i)
        {
            if (shareCell_[i] == c)
            {
                shareWeight_[i] += w;
                return;
            }
        }
        shareCell_.append(c);
        shareWeight_.append(w);
    }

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

    //- Full update: the shares, the eps field and the porosity each
    //  owned parcel sees. Returns the number of cells clipped at
    //  minVoidFraction.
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

    //- The drag shares of the last update (see shareStart_): the drag
    //  reads the fluid velocity through them and deposits its coefficient
    //  through the same weights, so the exchange stays equal and opposite
    //  (SPEC eq. 5) while the drag coefficient field is as smooth as the
    //  porosity. Parcel k's: i from shareBegin(k) to shareEnd(k).
    label shareBegin(const label k) const { return shareStart_[k]; }
    label shareEnd(const label k) const { return shareStart_[k + 1]; }
    label shareCell(const label i) const { return shareCell_[i]; }
    scalar shareWeight(const label i) const { return shareWeight_[i]; }

    //- f read at every parcel through its shares, completed over the
    //  copies of a spreading model: every copy holds the full value
    void readThroughShares
    (
        const granularParcels& parcels,
        const particleExchange& exchange,
        const vectorField& f,
        vectorField& fp
    ) const;

    //- True when the shares reach beyond the own cell (halo copies
    //  carry shares, parallel runs complete the sums across ranks)
    virtual bool spreadsDrag() const { return false; }

    scalar minVoidFraction() const { return minVoidFraction_; }

    //- Ask update for the volume sums below (the budget file's)
    void tallyVolumes(const bool on) const { tally_ = on; }
    //- Solid volume the last update deposited, before the floor clips it
    scalar depositedVolume() const { return depositedVolume_; }
    //- The owned particles' volume at the last update
    scalar particleVolume() const { return particleVolume_; }
};

} // End namespace granular
} // End namespace Foam

#endif

#include "voidFractionModel.H"
#include "particleExchange.H"
#include "mathematicalConstants.H"

namespace Foam
{
namespace granular
{
defineTypeNameAndDebug(voidFractionModel, 0);
defineRunTimeSelectionTable(voidFractionModel, dictionary);
}
}

Foam::granular::voidFractionModel::voidFractionModel
(
    const fvMesh& mesh,
    const dictionary& coeffs
)
:
    mesh_(mesh),
    coeffs_(coeffs),
    minVoidFraction_(coeffs.lookupOrDefault<scalar>("minVoidFraction", 0.1)),
    tally_(false),
    depositedVolume_(0),
    particleVolume_(0)
{
    if (minVoidFraction_ <= 0 || minVoidFraction_ >= 1)
    {
        FatalIOErrorInFunction(coeffs)
            << "minVoidFraction " << minVoidFraction_
            << " must lie in (0, 1)" << exit(FatalIOError);
    }
}

Foam::autoPtr<Foam::granular::voidFractionModel>
Foam::granular::voidFractionModel::New
(
    const fvMesh& mesh,
    const dictionary& dict
)
{
    const word modelType(dict.get<word>("voidFractionModel"));
    auto cstrIter = dictionaryConstructorTablePtr_->cfind(modelType);
    if (!cstrIter.found())
    {
        FatalIOErrorInFunction(dict)
            << "Unknown voidFractionModel " << modelType << nl << nl
            << "Valid voidFractionModel entries are :" << nl
            << dictionaryConstructorTablePtr_->sortedToc()
            << exit(FatalIOError);
    }
    Info<< "Selecting voidFractionModel " << modelType << endl;
    return cstrIter()(mesh, dict.optionalSubDict(modelType + "Coeffs"));
}

void Foam::granular::voidFractionModel::porosity
(
    const scalarField& Vs,
    volScalarField& eps
) const
{
    eps.primitiveFieldRef() = 1 - Vs/mesh_.V().field();
}

Foam::label Foam::granular::voidFractionModel::update
(
    const granularParcels& parcels,
    const particleExchange& exchange,
    volScalarField& eps,
    scalarField& epsP
) const
{
    shareStart_.setSize(parcels.size() + 1);
    shareCell_.clear();
    shareWeight_.clear();
    forAll(parcels.x, k)
    {
        shareStart_[k] = shareCell_.size();
        addShares(parcels, exchange, k);
    }
    shareStart_[parcels.size()] = shareCell_.size();
    if (Pstream::parRun() && spreadsDrag())
    {
        agreeShares(parcels, exchange);
        completeShares(parcels, exchange);
    }

    scalarField Vs(mesh_.nCells(), 0);
    addSolidVolume(parcels, exchange, Vs);
    if (tally_)
    {
        scalar Vp = 0;
        forAll(parcels.x, k)
        {
            if (parcels.owned[k])
            {
                Vp += 4.0/3.0*constant::mathematical::pi*pow3(parcels.r[k]);
            }
        }
        depositedVolume_ = returnReduce(sum(Vs), sumOp<scalar>());
        particleVolume_ = returnReduce(Vp, sumOp<scalar>());
    }
    porosity(Vs, eps);

    label nClip = 0;
    scalarField& e = eps.primitiveFieldRef();
    forAll(e, celli)
    {
        if (e[celli] < minVoidFraction_)
        {
            e[celli] = minVoidFraction_;
            ++nClip;
        }
        e[celli] = min(e[celli], scalar(1));
    }
    eps.correctBoundaryConditions();

    epsP.setSize(parcels.size());
    forAll(epsP, k)
    {
        epsP[k] = parcels.cell[k] >= 0 ? e[parcels.cell[k]] : 1;
    }
    return returnReduce(nClip, sumOp<label>());
}


void Foam::granular::voidFractionModel::atParticles
(
    const granularParcels& parcels,
    const particleExchange&,
    const tmp<volVectorField>& f,
    vectorField& fp
) const
{
    const tmp<volVectorField> g(particleAverage(f));
    fp.setSize(parcels.size());
    forAll(fp, k)
    {
        const label c = parcels.cell[k];
        fp[k] = parcels.owned[k] && c >= 0 ? g()[c] : vector::zero;
    }
}


void Foam::granular::voidFractionModel::completeShares
(
    const granularParcels& parcels,
    const particleExchange& exchange
) const
{
    // A rank leaves a sample point it finds in none of its cells to the
    // rank whose box holds it; when the point lies outside the mesh (a
    // sphere over the round pipe's polygonal wall, next to a cut between
    // ranks) no rank's cell holds it and its volume was lost, with the drag
    // read and given through it (4 ranks on the round pipe: 5e-5 of the
    // solid volume, a 9e-7 drag mismatch). The copies' sums tell the owner
    // what is missing; it goes where the serial run puts a point past the
    // mesh, the centre's cell.
    scalarField total(parcels.size(), 0);
    forAll(parcels.x, k)
    {
        for (label i = shareStart_[k]; i < shareStart_[k + 1]; ++i)
        {
            total[k] += shareWeight_[i];
        }
    }
    exchange.sumOverCopies(parcels, total);

    // most owners hold an entry for their centre's cell: add to it; the
    // store is rebuilt only when one does not
    labelList insert(parcels.size(), 0);
    label nInsert = 0;
    forAll(parcels.x, k)
    {
        const label c = parcels.cell[k];
        const scalar missing = 1 - total[k];
        if (!parcels.owned[k] || c < 0 || missing == 0) continue;
        bool done = false;
        for (label i = shareStart_[k]; i < shareStart_[k + 1]; ++i)
        {
            if (shareCell_[i] == c)
            {
                shareWeight_[i] = max(shareWeight_[i] + missing, scalar(0));
                done = true;
                break;
            }
        }
        if (!done && missing > 0)
        {
            insert[k] = 1;
            ++nInsert;
        }
    }
    if (nInsert == 0) return;
    DynamicList<label> cells(shareCell_.size() + nInsert);
    DynamicList<scalar> weights(shareCell_.size() + nInsert);
    label begin = 0;
    forAll(parcels.x, k)
    {
        const label end = shareStart_[k + 1];
        shareStart_[k] = cells.size();
        for (label i = begin; i < end; ++i)
        {
            cells.append(shareCell_[i]);
            weights.append(shareWeight_[i]);
        }
        if (insert[k])
        {
            cells.append(parcels.cell[k]);
            weights.append(1 - total[k]);
        }
        begin = end;
    }
    shareStart_[parcels.size()] = cells.size();
    shareCell_.transfer(cells);
    shareWeight_.transfer(weights);
}


void Foam::granular::voidFractionModel::addShares
(
    const granularParcels& parcels,
    const particleExchange&,
    const label k
) const
{
    const label c = parcels.cell[k];
    if (parcels.owned[k] && c >= 0)
    {
        shareCell_.append(c);
        shareWeight_.append(1.0);
    }
}


void Foam::granular::voidFractionModel::readThroughShares
(
    const granularParcels& parcels,
    const particleExchange& exchange,
    const vectorField& f,
    vectorField& fp
) const
{
    fp.setSize(parcels.size());
    forAll(fp, k)
    {
        fp[k] = Zero;
        for (label i = shareStart_[k]; i < shareStart_[k + 1]; ++i)
        {
            fp[k] += shareWeight_[i]*f[shareCell_[i]];
        }
    }
    if (spreadsDrag())
    {
        exchange.sumOverCopies(parcels, fp);
    }
}

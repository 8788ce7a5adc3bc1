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

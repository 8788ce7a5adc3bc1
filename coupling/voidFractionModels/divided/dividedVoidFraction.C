#include "dividedVoidFraction.H"
#include "particleExchange.H"
#include "addToRunTimeSelectionTable.H"
#include "mathematicalConstants.H"
#include "HashSet.H"

namespace Foam
{
namespace granular
{
namespace voidFractionModels
{
defineTypeNameAndDebug(divided, 0);
addToRunTimeSelectionTable(voidFractionModel, divided, dictionary);
}
}
}

Foam::granular::voidFractionModels::divided::divided
(
    const fvMesh& mesh,
    const dictionary& coeffs
)
:
    voidFractionModel(mesh, coeffs),
    localBb_(mesh.points(), false),
    cellBb_(mesh.nCells()),
    boxCell_(mesh.nCells(), false),
    pointNbrs_(mesh.nCells())
{
    forAll(cellBb_, celli)
    {
        labelHashSet nbrs;
        for (const label pointi : mesh.cellPoints()[celli])
        {
            nbrs.insert(mesh.pointCells()[pointi]);
        }
        nbrs.erase(celli);
        pointNbrs_[celli] = nbrs.sortedToc();

        const boundBox bb(mesh.points(), mesh.cellPoints()[celli], false);
        cellBb_[celli] = bb;
        const scalar Vbb = cmptProduct(bb.span());
        boxCell_[celli] =
            mesh.cells()[celli].size() == 6
         && mag(mesh.cellVolumes()[celli] - Vbb) <= 1e-9*Vbb;
    }

    const label n = coeffs.lookupOrDefault<label>("nPerAxis", 4);
    if (n < 2 || n > 16)
    {
        FatalIOErrorInFunction(coeffs)
            << "nPerAxis " << n << " must lie in [2, 16]"
            << exit(FatalIOError);
    }
    DynamicList<vector> pts;
    for (label i = 0; i < n; ++i)
    for (label j = 0; j < n; ++j)
    for (label k = 0; k < n; ++k)
    {
        const vector p
        (
            -1 + (2*i + 1.0)/n, -1 + (2*j + 1.0)/n, -1 + (2*k + 1.0)/n
        );
        if (magSqr(p) <= 1) pts.append(p);
    }
    offsets_.transfer(pts);
}

void Foam::granular::voidFractionModels::divided::addShares
(
    const granularParcels& parcels,
    const particleExchange& exchange,
    const label k
) const
{
    const scalar share = 1.0/offsets_.size();
    const scalar r = parcels.r[k];
    const label home = parcels.cell[k];
    if
    (
        home >= 0 && boxCell_[home]
     && cellBb_[home].contains(parcels.x[k] - vector::uniform(r))
     && cellBb_[home].contains(parcels.x[k] + vector::uniform(r))
    )
    {
        // the whole sphere in its own box cell: every sample is there
        addShare(k, home, 1.0);
        return;
    }
    label hint = home;
    for (const vector& o : offsets_)
    {
        const point p = parcels.x[k] + r*o;
        label c = -1;
        if (hint >= 0 && inCell(p, hint))
        {
            c = hint;
        }
        else
        {
            if (hint >= 0)
            {
                for (const label nb : mesh_.cellCells()[hint])
                {
                    if (inCell(p, nb))
                    {
                        c = nb;
                        break;
                    }
                }
            }
            if (c < 0 && home >= 0)
            {
                for (const label nb : pointNbrs_[home])
                {
                    if (inCell(p, nb))
                    {
                        c = nb;
                        break;
                    }
                }
            }
            // a point past the mesh (a wall overlap, a periodic side) is
            // never in a cell: skip the search
            if (c < 0 && localBb_.contains(p))
            {
                c = mesh_.findCell(p);
            }
        }
        if (c >= 0)
        {
            hint = c;
        }
        else if (parcels.owned[k] && !exchange.inOtherRank(p, 0))
        {
            // outside the mesh (a wall overlap): keep the volume
            c = home;
        }
        else
        {
            // in another rank's cells: its halo copy's share
            continue;
        }
        addShare(k, c, share);
    }
}


void Foam::granular::voidFractionModels::divided::addSolidVolume
(
    const granularParcels& parcels,
    const particleExchange&,
    scalarField& Vs
) const
{
    forAll(parcels.x, k)
    {
        const scalar Vp =
            4.0/3.0*constant::mathematical::pi*pow3(parcels.r[k]);
        for (label i = shareBegin(k); i < shareEnd(k); ++i)
        {
            Vs[shareCell_[i]] += shareWeight_[i]*Vp;
        }
    }
}


void Foam::granular::voidFractionModels::divided::atParticles
(
    const granularParcels& parcels,
    const particleExchange& exchange,
    const tmp<volVectorField>& tf,
    vectorField& fp
) const
{
    readThroughShares(parcels, exchange, tf().primitiveField(), fp);
    tf.clear();
    forAll(fp, k)
    {
        if (!parcels.owned[k])
        {
            fp[k] = Zero;
        }
    }
}

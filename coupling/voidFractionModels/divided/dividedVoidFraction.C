#include "dividedVoidFraction.H"
#include "particleExchange.H"
#include "addToRunTimeSelectionTable.H"
#include "mathematicalConstants.H"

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
    localBb_(mesh.points(), false)
{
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

template<class Op>
void Foam::granular::voidFractionModels::divided::forEachShare
(
    const granularParcels& parcels,
    const particleExchange& exchange,
    const Op& op
) const
{
    const scalar share = 1.0/offsets_.size();
    forAll(parcels.x, k)
    {
        const scalar r = parcels.r[k];
        const label home = parcels.cell[k];
        label hint = home;
        for (const vector& o : offsets_)
        {
            const point p = parcels.x[k] + r*o;
            label c = -1;
            if (hint >= 0 && mesh_.pointInCell(p, hint, polyMesh::FACE_PLANES))
            {
                c = hint;
            }
            else
            {
                if (hint >= 0)
                {
                    for (const label nb : mesh_.cellCells()[hint])
                    {
                        if (mesh_.pointInCell(p, nb, polyMesh::FACE_PLANES))
                        {
                            c = nb;
                            break;
                        }
                    }
                }
                // a point past the mesh (a wall overlap, a periodic side)
                // is never in a cell: skip the search
                if (c < 0 && localBb_.contains(p))
                {
                    c = mesh_.findCell(p);
                }
            }
            if (c >= 0)
            {
                op(k, c, share);
                hint = c;
            }
            else if (parcels.owned[k] && !exchange.inOtherRank(p, 0))
            {
                // outside the mesh (a wall overlap): keep the volume
                op(k, home, share);
            }
            else
            {
                op(k, label(-1), share);
            }
        }
    }
}


void Foam::granular::voidFractionModels::divided::addSolidVolume
(
    const granularParcels& parcels,
    const particleExchange& exchange,
    scalarField& Vs
) const
{
    // a new step: the shares are located once here and reused
    computeShares(parcels, exchange, shareCells_, shareWeights_);
    forAll(shareCells_, k)
    {
        const scalar Vp =
            4.0/3.0*constant::mathematical::pi*pow3(parcels.r[k]);
        forAll(shareCells_[k], i)
        {
            Vs[shareCells_[k][i]] += shareWeights_[k][i]*Vp;
        }
    }
}


void Foam::granular::voidFractionModels::divided::cachedShares
(
    const granularParcels& parcels,
    const particleExchange& exchange
) const
{
    if (shareCells_.size() != parcels.size())
    {
        computeShares(parcels, exchange, shareCells_, shareWeights_);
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
    const vectorField& f = tf().primitiveField();
    cachedShares(parcels, exchange);
    const labelListList& cells = shareCells_;
    const scalarListList& weights = shareWeights_;
    fp.setSize(parcels.size());
    forAll(fp, k)
    {
        fp[k] = Zero;
        forAll(cells[k], i)
        {
            fp[k] += weights[k][i]*f[cells[k][i]];
        }
    }
    exchange.sumOverCopies(parcels, fp);
    forAll(fp, k)
    {
        if (!parcels.owned[k])
        {
            fp[k] = Zero;
        }
    }
    tf.clear();
}


void Foam::granular::voidFractionModels::divided::dragShares
(
    const granularParcels& parcels,
    const particleExchange& exchange,
    labelListList& cells,
    scalarListList& weights
) const
{
    cachedShares(parcels, exchange);
    cells = shareCells_;
    weights = shareWeights_;
}


void Foam::granular::voidFractionModels::divided::computeShares
(
    const granularParcels& parcels,
    const particleExchange& exchange,
    labelListList& cells,
    scalarListList& weights
) const
{
    cells.setSize(parcels.size());
    weights.setSize(parcels.size());
    forAll(cells, k)
    {
        cells[k].clear();
        weights[k].clear();
    }
    forEachShare
    (
        parcels,
        exchange,
        [&](label k, label c, scalar share)
        {
            // in another rank's cells: its halo copy's share
            if (c < 0)
            {
                return;
            }
            labelList& cs = cells[k];
            scalarList& ws = weights[k];
            forAll(cs, i)
            {
                if (cs[i] == c)
                {
                    ws[i] += share;
                    return;
                }
            }
            cs.append(c);
            ws.append(share);
        }
    );
}

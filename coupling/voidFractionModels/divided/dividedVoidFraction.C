#include "dividedVoidFraction.H"
#include "particleExchange.H"
#include "addToRunTimeSelectionTable.H"
#include "mathematicalConstants.H"
#include "HashSet.H"
#include "sphereBoxOverlap.H"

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
    pointNbrs_(mesh.nCells()),
    exact_(false),
    nExact_(0),
    nSampled_(0),
    reported_(false),
    meshBb_(mesh.bounds())
{
    const word shares(coeffs.lookupOrDefault<word>("shares", "sampled"));
    exact_ = shares == "exact";
    if (!exact_ && shares != "sampled")
    {
        FatalIOErrorInFunction(coeffs)
            << "Unknown shares " << shares << " in dividedCoeffs" << nl << nl
            << "Valid shares entries are :" << nl << "2(exact sampled)"
            << exit(FatalIOError);
    }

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
    if (k == 0)
    {
        rule_.setSize(parcels.size());
    }
    const scalar r = parcels.r[k];
    const label home = parcels.cell[k];
    if (!reported_ && k + 1 == parcels.x.size())
    {
        // counted before this last particle's own shares: one short at most
        reported_ = true;
        Info<< "divided void fraction: " << nExact_ << " particles across "
            << "cell faces with exact shares, " << nSampled_
            << " sampled (first update, master rank)" << endl;
    }
    if
    (
        home >= 0 && boxCell_[home]
     && cellBb_[home].contains(parcels.x[k] - vector::uniform(r))
     && cellBb_[home].contains(parcels.x[k] + vector::uniform(r))
    )
    {
        // the whole sphere in its own box cell: every sample is there
        addShare(k, home, 1.0);
        rule_[k] = wholeInHome;
        return;
    }
    const bool exact = exact_ && exactShares(parcels, k);
    if (!reported_)
    {
        ++(exact ? nExact_ : nSampled_);
    }
    if (exact)
    {
        rule_[k] = exactRule;
        return;
    }
    rule_[k] = sampledRule;
    sampledShares(parcels, exchange, k);
}


void Foam::granular::voidFractionModels::divided::sampledShares
(
    const granularParcels& parcels,
    const particleExchange& exchange,
    const label k
) const
{
    const scalar share = 1.0/offsets_.size();
    const scalar r = parcels.r[k];
    const label home = parcels.cell[k];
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


void Foam::granular::voidFractionModels::divided::agreeShares
(
    const granularParcels& parcels,
    const particleExchange& exchange
) const
{
    // Each rank chooses from the cells it holds, the serial run from all of
    // a sphere's cells: it samples a sphere when any of them is not a box
    // (the round pipe's inner block against its outer blocks) or when the
    // exact volumes miss or exceed the sphere's by more than 1e-9 (the
    // overlap quadrature's error near a corner), and scales the exact ones
    // to sum to one otherwise. A sphere over a cut got exact shares on one
    // side and sampled ones on the other, or exact ones the serial run
    // rejects (0.02 in a cell's porosity at the first step on 4 ranks).
    // With the copies' flags and sums, every copy follows the serial rule.
    vectorField s(parcels.size(), Zero);
    forAll(s, k)
    {
        s[k].x() = rule_[k] == sampledRule ? 1 : 0;
        for (label i = shareStart_[k]; i < shareStart_[k + 1]; ++i)
        {
            s[k].y() += shareWeight_[i];
        }
    }
    exchange.sumOverCopies(parcels, s);
    boolList redo(parcels.size(), false);
    label nRedo = 0;
    forAll(s, k)
    {
        if (rule_[k] != exactRule) continue;
        if (s[k].x() > 0 || mag(1 - s[k].y()) > 1e-9)
        {
            redo[k] = true;
            ++nRedo;
        }
        else if (s[k].y() > 0)
        {
            for (label i = shareStart_[k]; i < shareStart_[k + 1]; ++i)
            {
                shareWeight_[i] /= s[k].y();
            }
        }
    }
    if (nRedo == 0) return;
    const labelList start(shareStart_);
    const labelList cells(shareCell_);
    const scalarList weights(shareWeight_);
    shareCell_.clear();
    shareWeight_.clear();
    forAll(parcels.x, k)
    {
        shareStart_[k] = shareCell_.size();
        if (redo[k])
        {
            rule_[k] = sampledRule;
            sampledShares(parcels, exchange, k);
            continue;
        }
        for (label i = start[k]; i < start[k + 1]; ++i)
        {
            shareCell_.append(cells[i]);
            shareWeight_.append(weights[i]);
        }
    }
    shareStart_[parcels.size()] = shareCell_.size();
}


bool Foam::granular::voidFractionModels::divided::exactShares
(
    const granularParcels& parcels,
    const label k
) const
{
    const point& x = parcels.x[k];
    const scalar r = parcels.r[k];
    const boundBox sb(x - vector::uniform(r), x + vector::uniform(r));
    label seed = parcels.cell[k];
    if (seed < 0)
    {
        if (parcels.owned[k]) return false;
        // a halo copy: the local cell nearest its centre
        const vector tol(1e-9*localBb_.span());
        point p = x;
        for (direction d = 0; d < 3; ++d)
        {
            p[d] = min
            (
                max(p[d], localBb_.min()[d] + tol[d]),
                localBb_.max()[d] - tol[d]
            );
        }
        seed = mesh_.findCell(p);
        if (seed < 0) return false;
    }
    if (!boxCell_[seed]) return false;

    // at most 3 cells per axis when no cell is smaller than the sphere
    FixedList<label, 27> cells;
    FixedList<scalar, 27> vols;
    label n = 0;
    scalar inCells = 0;
    double lo[3], hi[3];
    const auto overlap = [&](const boundBox& bb)
    {
        for (direction d = 0; d < 3; ++d)
        {
            lo[d] = bb.min()[d] - x[d];
            hi[d] = bb.max()[d] - x[d];
        }
        return sphereBox::boxVolume(lo, hi, r);
    };
    const auto visit = [&](const label c)
    {
        if (!cellBb_[c].overlaps(sb)) return true;
        if (!boxCell_[c] || n == cells.size()) return false;
        const scalar v = overlap(cellBb_[c]);
        if (v > 0)
        {
            cells[n] = c;
            vols[n] = v;
            ++n;
            inCells += v;
        }
        return true;
    };
    if (!visit(seed)) return false;
    for (const label c : pointNbrs_[seed])
    {
        if (!visit(c)) return false;
    }

    // The rest of the sphere lies outside the mesh (a wall overlap, a
    // periodic side: the owner gives it to the centre's cell), in another
    // rank's cells (their halo copies deposit it), or in cells past the
    // point neighbours (cells smaller than the sphere: sampled instead)
    const scalar Vp = 4.0/3.0*constant::mathematical::pi*pow3(r);
    const scalar outside = max(Vp - overlap(meshBb_), scalar(0));
    const scalar missing = Vp - inCells - outside;
    // an excess is never another rank's part (overlapping boxes, or the
    // overlap formula's round-off past its tolerance): the sampled points
    if (missing < -1e-9*Vp) return false;
    // the whole sphere here (its cells, or past the mesh): the shares are
    // scaled to sum to 1 exactly (the overlap formula's round-off, up to
    // 1e-9 of the volume, would otherwise add up over the particles: 6e-10
    // of the solid volume over 400 particles on the round pipe's O-grid)
    const bool addOutside = parcels.owned[k] && outside > 1e-12*Vp;
    scalar scale = 1;
    if (missing > 1e-9*Vp)
    {
        const bool local =
            localBb_.contains(sb.min()) && localBb_.contains(sb.max());
        if (!Pstream::parRun() || local) return false;
    }
    else if (parcels.owned[k] && inCells > 0)
    {
        scale = Vp/(inCells + (addOutside ? outside : 0));
    }
    for (label i = 0; i < n; ++i)
    {
        addShare(k, cells[i], scale*vols[i]/Vp);
    }
    if (addOutside)
    {
        addShare(k, parcels.cell[k], scale*outside/Vp);
    }
    return true;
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

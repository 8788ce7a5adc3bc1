#include "particleExchange.H"
#include "PstreamBuffers.H"
#include "Pstream.H"

Foam::granular::particleExchange::particleExchange(const fvMesh& mesh)
:
    mesh_(mesh),
    procBb_(Pstream::nProcs()),
    meshBb_(mesh.points(), true),
    sendIndex_(Pstream::nProcs()),
    recvCount_(Pstream::nProcs(), 0)
{
    procBb_[Pstream::myProcNo()] = boundBox(mesh.points(), false);
    Pstream::gatherList(procBb_);
    Pstream::scatterList(procBb_);
}


Foam::label Foam::granular::particleExchange::locate
(
    const point& p,
    label hint
) const
{
    if (hint >= 0)
    {
        if (mesh_.pointInCell(p, hint, polyMesh::FACE_PLANES))
        {
            return hint;
        }
        for (const label nb : mesh_.cellCells()[hint])
        {
            if (mesh_.pointInCell(p, nb, polyMesh::FACE_PLANES))
            {
                return nb;
            }
        }
    }
    return mesh_.findCell(p, polyMesh::FACE_PLANES);
}


bool Foam::granular::particleExchange::inOtherRank
(
    const point& p,
    scalar halo
) const
{
    forAll(procBb_, proci)
    {
        if (proci == Pstream::myProcNo()) continue;
        boundBox bb(procBb_[proci]);
        bb.inflate(0);
        bb.min() -= vector::uniform(halo);
        bb.max() += vector::uniform(halo);
        if (bb.contains(p)) return true;
    }
    return false;
}


void Foam::granular::particleExchange::distribute
(
    const granularParcels& local,
    scalar halo,
    granularParcels& here
)
{
    const label nProcs = Pstream::nProcs();
    const scalar tol = 1e-9*mag(meshBb_.span());

    // Destination ranks of each local particle
    forAll(sendIndex_, proci) sendIndex_[proci].clear();
    List<DynamicList<label>> dest(nProcs);
    for (label i = 0; i < local.size(); ++i)
    {
        const point& p = local.x[i];
        bool any = false;
        forAll(procBb_, proci)
        {
            boundBox bb(procBb_[proci]);
            bb.min() -= vector::uniform(halo + tol);
            bb.max() += vector::uniform(halo + tol);
            if (bb.contains(p))
            {
                dest[proci].append(i);
                any = true;
            }
        }
        if (!any)
        {
            FatalErrorInFunction
                << "DEM particle id " << local.tag[i] << " at " << p
                << " (radius " << local.r[i] << ") lies outside the fluid "
                << "mesh, bounds " << meshBb_ << nl
                << "    Check that constant/polyMesh covers the DEM domain "
                << "and the DEM walls keep particles inside it."
                << exit(FatalError);
        }
    }
    forAll(dest, proci) sendIndex_[proci].transfer(dest[proci]);

    // Send
    PstreamBuffers pBufs(Pstream::commsTypes::nonBlocking);
    for (label proci = 0; proci < nProcs; ++proci)
    {
        if (proci == Pstream::myProcNo()) continue;
        const labelList& idx = sendIndex_[proci];
        UOPstream os(proci, pBufs);
        os << labelList(UIndirectList<label>(local.tag, idx))
           << idx
           << pointField(UIndirectList<point>(local.x, idx))
           << vectorField(UIndirectList<vector>(local.v, idx))
           << vectorField(UIndirectList<vector>(local.omega, idx))
           << scalarField(UIndirectList<scalar>(local.r, idx));
    }
    pBufs.finishedSends();

    // Receive (own rank first, without copying through a stream)
    DynamicList<label> tagD, procD, idxD;
    DynamicList<point> xD;
    DynamicList<vector> vD, wD;
    DynamicList<scalar> rD;
    for (label proci = 0; proci < nProcs; ++proci)
    {
        if (proci == Pstream::myProcNo())
        {
            const labelList& idx = sendIndex_[proci];
            for (const label i : idx)
            {
                tagD.append(local.tag[i]); idxD.append(i);
                procD.append(proci);
                xD.append(local.x[i]); vD.append(local.v[i]);
                wD.append(local.omega[i]); rD.append(local.r[i]);
            }
            recvCount_[proci] = idx.size();
            continue;
        }
        UIPstream is(proci, pBufs);
        labelList t, ix; pointField xx; vectorField vv, ww; scalarField rr;
        is >> t >> ix >> xx >> vv >> ww >> rr;
        recvCount_[proci] = t.size();
        tagD.append(t); idxD.append(ix);
        procD.append(labelList(t.size(), proci));
        xD.append(xx); vD.append(vv); wD.append(ww); rD.append(rr);
    }

    here.x.transfer(xD); here.v.transfer(vD); here.omega.transfer(wD);
    here.r.transfer(rD); here.tag.transfer(tagD);
    here.origProc.transfer(procD); here.origIndex.transfer(idxD);

    // Locate; keep the previous cell as a hint when the order is unchanged
    labelList oldCell(here.cell);
    here.cell.setSize(here.size());
    here.owned.setSize(here.size());
    forAll(here.x, k)
    {
        const label hint =
            (k < oldCell.size() && oldCell[k] >= 0) ? oldCell[k] : -1;
        here.cell[k] = locate(here.x[k], hint);
        here.owned[k] = here.cell[k] >= 0;
    }

    // Reply: which fluid rank owns each DEM particle
    PstreamBuffers rBufs(Pstream::commsTypes::nonBlocking);
    List<DynamicList<label>> ownedIdx(nProcs);
    forAll(here.x, k)
    {
        if (here.owned[k]) ownedIdx[here.origProc[k]].append(here.origIndex[k]);
    }
    for (label proci = 0; proci < nProcs; ++proci)
    {
        if (proci == Pstream::myProcNo()) continue;
        UOPstream os(proci, rBufs);
        os << labelList(ownedIdx[proci]);
    }
    rBufs.finishedSends();

    owner_.setSize(local.size());
    owner_ = -1;
    labelList nOwners(local.size(), 0);
    for (label proci = 0; proci < nProcs; ++proci)
    {
        labelList idx;
        if (proci == Pstream::myProcNo())
        {
            idx = ownedIdx[proci];
        }
        else
        {
            UIPstream is(proci, rBufs);
            is >> idx;
        }
        for (const label i : idx)
        {
            if (owner_[i] < 0) owner_[i] = proci;
            ++nOwners[i];
        }
    }
    forAll(owner_, i)
    {
        if (nOwners[i] == 0)
        {
            FatalErrorInFunction
                << "DEM particle id " << local.tag[i] << " at " << local.x[i]
                << " is inside the fluid mesh bounding box but in no cell "
                << "(a hole or a curved boundary of constant/polyMesh)."
                << exit(FatalError);
        }
    }

    // A centre exactly on a face between ranks is claimed twice: keep the
    // lowest rank so the reaction force enters the fluid once.
    if (Pstream::parRun())
    {
        PstreamBuffers oBufs(Pstream::commsTypes::nonBlocking);
        // Tell every rank which of its claims stand: send the list of
        // duplicated indices with the chosen owner to all fluid ranks.
        labelList dupIdx, dupOwner;
        {
            DynamicList<label> a, b;
            forAll(nOwners, i)
            {
                if (nOwners[i] > 1) { a.append(i); b.append(owner_[i]); }
            }
            dupIdx.transfer(a); dupOwner.transfer(b);
        }
        for (label proci = 0; proci < nProcs; ++proci)
        {
            if (proci == Pstream::myProcNo()) continue;
            UOPstream os(proci, oBufs);
            os << dupIdx << dupOwner;
        }
        oBufs.finishedSends();
        for (label proci = 0; proci < nProcs; ++proci)
        {
            labelList di, dw;
            if (proci == Pstream::myProcNo()) { di = dupIdx; dw = dupOwner; }
            else { UIPstream is(proci, oBufs); is >> di >> dw; }
            if (di.empty()) continue;
            Map<label> chosen(2*di.size());
            forAll(di, j) chosen.insert(di[j], dw[j]);
            forAll(here.x, k)
            {
                if (here.owned[k] && here.origProc[k] == proci)
                {
                    const auto iter = chosen.cfind(here.origIndex[k]);
                    if (iter.found() && iter() != Pstream::myProcNo())
                    {
                        here.owned[k] = false;
                        here.cell[k] = -1;
                    }
                }
            }
        }
    }
}


void Foam::granular::particleExchange::returnForces
(
    const granularParcels& here,
    const vectorField& fHere,
    vectorField& fLocal
) const
{
    const label nProcs = Pstream::nProcs();
    List<DynamicList<label>> idx(nProcs);
    List<DynamicList<vector>> val(nProcs);
    forAll(here.x, k)
    {
        if (here.owned[k])
        {
            idx[here.origProc[k]].append(here.origIndex[k]);
            val[here.origProc[k]].append(fHere[k]);
        }
    }

    PstreamBuffers pBufs(Pstream::commsTypes::nonBlocking);
    for (label proci = 0; proci < nProcs; ++proci)
    {
        if (proci == Pstream::myProcNo()) continue;
        UOPstream os(proci, pBufs);
        os << labelList(idx[proci]) << vectorField(val[proci]);
    }
    pBufs.finishedSends();

    fLocal.setSize(owner_.size());
    fLocal = Zero;
    for (label proci = 0; proci < nProcs; ++proci)
    {
        labelList ii;
        vectorField ff;
        if (proci == Pstream::myProcNo())
        {
            ii = idx[proci]; ff = val[proci];
        }
        else
        {
            UIPstream is(proci, pBufs);
            is >> ii >> ff;
        }
        forAll(ii, j) fLocal[ii[j]] = ff[j];
    }
}

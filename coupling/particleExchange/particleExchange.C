#include "particleExchange.H"
#include "Pstream.H"

Foam::granular::particleExchange::particleExchange(const fvMesh& mesh)
:
    mesh_(mesh),
    procBb_(Pstream::nProcs()),
    meshBb_(mesh.points(), true),
    globalCells_(mesh.nCells()),
    hysteresis_(0.02),
    sendIndex_(Pstream::nProcs())
{
    // The octree search's tet decomposition is built with a parallel sync
    // the first time it is needed: build it on every rank now, not on the
    // ranks that happen to search first.
    (void)mesh.tetBasePtIs();
    (void)mesh.cellTree();
    (void)mesh.cellCells();

    procBb_[Pstream::myProcNo()] = boundBox(mesh.points(), false);
    Pstream::gatherList(procBb_);
    Pstream::scatterList(procBb_);

    const vectorField& Sf = mesh.faceAreas();
    unitFaceNormals_.setSize(Sf.size());
    forAll(Sf, facei)
    {
        unitFaceNormals_[facei] = Sf[facei]/(mag(Sf[facei]) + VSMALL);
    }
    cellBand_ = hysteresis_*cbrt(mesh.cellVolumes());
}


bool Foam::granular::particleExchange::nearlyInCell
(
    const point& p,
    label celli
) const
{
    // Inside every face plane of the cell, each widened by a band of
    // hysteresisTol times the cell size
    const scalar band = cellBand_[celli];
    const labelList& cFaces = mesh_.cells()[celli];
    const labelList& own = mesh_.faceOwner();
    const vectorField& Cf = mesh_.faceCentres();
    for (const label facei : cFaces)
    {
        const scalar h = (p - Cf[facei]) & unitFaceNormals_[facei];
        if ((own[facei] == celli ? h : -h) > band) return false;
    }
    return true;
}


Foam::label Foam::granular::particleExchange::locate
(
    const point& p,
    label hint
) const
{
    if (hint >= 0)
    {
        // A centre on a face would hop between two cells every step, and
        // each hop moves a whole particle volume: keep the cell it was in
        // while it stays within a thin band of it.
        if (nearlyInCell(p, hint))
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
        // Further than a neighbour (a coupling step longer than a cell's
        // crossing time): walk across the face the point lies farthest
        // outside of, a few cells at most; the octree search per particle
        // tripled the locate stage at 3e-4 s in the vertical pipe
        const labelList& own = mesh_.faceOwner();
        const labelList& nei = mesh_.faceNeighbour();
        const vectorField& Cf = mesh_.faceCentres();
        label celli = hint;
        for (label step = 0; step < 8; ++step)
        {
            label exitFace = -1;
            scalar hMax = 0;
            for (const label facei : mesh_.cells()[celli])
            {
                const scalar h = (p - Cf[facei]) & unitFaceNormals_[facei];
                const scalar out = own[facei] == celli ? h : -h;
                if (out > hMax)
                {
                    hMax = out;
                    exitFace = facei;
                }
            }
            if (exitFace < 0)
            {
                return celli;
            }
            if (!mesh_.isInternalFace(exitFace))
            {
                break;
            }
            celli = own[exitFace] == celli ? nei[exitFace] : own[exitFace];
        }
    }
    // octree search (FACE_PLANES would search every cell)
    return mesh_.findCell(p);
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
        bb.min() -= vector::uniform(halo);
        bb.max() += vector::uniform(halo);
        if (bb.contains(p)) return true;
    }
    return false;
}


template<class Type>
void Foam::granular::particleExchange::countTraffic(const List<Type>& send) const
{
    if (!Pstream::parRun()) return;
    ++traffic_.calls;
    traffic_.sizeBytes += double(Pstream::nProcs() - 1)*sizeof(label);
    forAll(send, proci)
    {
        if (proci == Pstream::myProcNo() || send[proci].empty()) continue;
        ++traffic_.messages;
        traffic_.payloadBytes +=
            double(send[proci].size())*sizeof(typename Type::value_type);
    }
}


void Foam::granular::particleExchange::reportTraffic
(
    const label rowWidth
) const
{
    const label nGlobal = returnReduce(traffic_.lastLocal, sumOp<label>());
    const scalar steps = max(traffic_.steps, label(1));
    const label nProcs = Pstream::nProcs();
    const scalar v[5] =
    {
        traffic_.messages/steps, traffic_.payloadBytes/steps,
        traffic_.sizeBytes/steps, traffic_.localParticles/steps,
        traffic_.hereParticles/steps
    };
    const char* names[5] =
    {
        "messages", "payload bytes", "size all-to-all bytes",
        "DEM particles", "parcels received"
    };
    Info<< "Coupling: exchange traffic per coupling step and rank over "
        << traffic_.steps << " steps on " << nProcs << " ranks (largest, mean, "
        << "smallest):" << nl;
    for (label k = 0; k < 5; ++k)
    {
        scalar mx = v[k], mn = v[k], sm = v[k];
        reduce(mx, maxOp<scalar>());
        reduce(mn, minOp<scalar>());
        reduce(sm, sumOp<scalar>());
        Info<< "    " << names[k] << ": " << mx << " " << sm/nProcs << " " << mn
            << nl;
    }
    // couple/cfd: every property a global array of N rows on every rank,
    // summed by an allreduce (each rank sends and receives O(N))
    Info<< "    an array of the " << nGlobal << " particles on every rank ("
        << rowWidth << " numbers a particle, LIGGGHTS couple/cfd's arrays as "
        << "CFDEMcoupling fills them) would be "
        << double(nGlobal)*rowWidth*sizeof(scalar)
        << " bytes a rank and step" << endl;
}


void Foam::granular::particleExchange::distribute
(
    const granularParcels& local,
    scalar halo,
    granularParcels& here,
    const bool fatalUnlocated
)
{
    const label nProcs = Pstream::nProcs();
    const scalar tol = 1e-9*mag(meshBb_.span());

    // Destination ranks of each local particle
    forAll(sendIndex_, proci) sendIndex_[proci].clear();
    List<DynamicList<label>> dest(nProcs);
    List<boundBox> wide(procBb_);
    for (boundBox& bb : wide)
    {
        bb.min() -= vector::uniform(halo + tol);
        bb.max() += vector::uniform(halo + tol);
    }
    for (label i = 0; i < local.size(); ++i)
    {
        const point& p = local.x[i];
        bool any = false;
        forAll(wide, proci)
        {
            const boundBox& bb = wide[proci];
            if (bb.contains(p))
            {
                dest[proci].append(i);
                any = true;
            }
        }
        if (!any && fatalUnlocated)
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

    // Send: 16 numbers a particle (tag, index and the global cell that
    // held it last time, all exactly representable)
    const label nPer = 16;
    List<scalarList> sendBuf(nProcs), recvBuf;
    forAll(sendIndex_, proci)
    {
        const labelList& idx = sendIndex_[proci];
        scalarList& buf = sendBuf[proci];
        buf.setSize(nPer*idx.size());
        forAll(idx, j)
        {
            const label i = idx[j];
            scalar* b = &buf[nPer*j];
            b[0] = local.tag[i]; b[1] = i;
            for (direction d = 0; d < 3; ++d)
            {
                b[2 + d] = local.x[i][d];
                b[5 + d] = local.v[i][d];
                b[8 + d] = local.omega[i][d];
            }
            b[11] = local.r[i];
            b[12] = local.cell[i];
            for (direction d = 0; d < 3; ++d)
            {
                b[13 + d] = local.pending[i][d];
            }
        }
    }
    ++traffic_.steps;
    traffic_.localParticles += local.size();
    traffic_.lastLocal = local.size();
    countTraffic(sendBuf);
    Pstream::exchange<scalarList, scalar>(sendBuf, recvBuf);

    DynamicList<label> tagD, procD, idxD, hintD;
    DynamicList<point> xD;
    DynamicList<vector> vD, wD, pD;
    DynamicList<scalar> rD;
    forAll(recvBuf, proci)
    {
        const scalarList& buf = recvBuf[proci];
        const label n = buf.size()/nPer;
        for (label j = 0; j < n; ++j)
        {
            const scalar* b = &buf[nPer*j];
            tagD.append(label(b[0])); idxD.append(label(b[1]));
            procD.append(proci);
            xD.append(point(b[2], b[3], b[4]));
            vD.append(vector(b[5], b[6], b[7]));
            wD.append(vector(b[8], b[9], b[10]));
            rD.append(b[11]);
            pD.append(vector(b[13], b[14], b[15]));
            const label g = label(b[12]);
            hintD.append(g >= 0 && globalCells_.isLocal(g) ? globalCells_.toLocal(g) : -1);
        }
    }

    here.x.transfer(xD); here.v.transfer(vD); here.omega.transfer(wD);
    here.r.transfer(rD); here.tag.transfer(tagD); here.pending.transfer(pD);
    here.origProc.transfer(procD); here.origIndex.transfer(idxD);

    // Locate, starting from the cell that held the particle last time
    here.cell.setSize(here.size());
    here.owned.setSize(here.size());
    forAll(here.x, k)
    {
        here.cell[k] = locate(here.x[k], hintD[k]);
        here.owned[k] = here.cell[k] >= 0;
    }

    // Reply: which fluid rank owns each DEM particle
    List<labelList> ownedSend(nProcs), ownedRecv;
    {
        List<DynamicList<label>> ownedIdx(nProcs);
        forAll(here.x, k)
        {
            if (here.owned[k])
            {
                ownedIdx[here.origProc[k]].append(here.origIndex[k]);
                ownedIdx[here.origProc[k]].append
                (
                    globalCells_.toGlobal(here.cell[k])
                );
            }
        }
        forAll(ownedIdx, proci) ownedSend[proci].transfer(ownedIdx[proci]);
    }
    traffic_.hereParticles += here.size();
    countTraffic(ownedSend);
    Pstream::exchange<labelList, label>(ownedSend, ownedRecv);

    owner_.setSize(local.size());
    owner_ = -1;
    newHint_.setSize(local.size());
    newHint_ = -1;
    labelList nOwners(local.size(), 0);
    forAll(ownedRecv, proci)
    {
        const labelList& rec = ownedRecv[proci];
        for (label j = 0; 2*j + 1 < rec.size(); ++j)
        {
            const label i = rec[2*j];
            // Claimed twice (a centre within the hysteresis band of the
            // cell it was in, across a cut): the rank that kept that cell
            // wins, as the serial run keeps it; else the lowest rank. The
            // lowest rank alone moved such a particle into the next cell,
            // with that cell's porosity in its drag (4 ranks on the round
            // pipe: the fluid velocity off by 2e-3 after 4 steps).
            const bool kept =
                local.cell[i] >= 0 && rec[2*j + 1] == local.cell[i];
            if (owner_[i] < 0 || (kept && newHint_[i] != rec[2*j + 1]))
            {
                owner_[i] = proci;
                newHint_[i] = rec[2*j + 1];
            }
            ++nOwners[i];
        }
    }
    // In no rank's box (not sent anywhere) or in no cell of the ranks
    // that got it
    DynamicList<label> lost;
    forAll(owner_, i)
    {
        if (nOwners[i] == 0 && !fatalUnlocated)
        {
            lost.append(i);
        }
        else if (nOwners[i] == 0)
        {
            FatalErrorInFunction
                << "DEM particle id " << local.tag[i] << " at " << local.x[i]
                << " is inside the fluid mesh bounding box but in no cell "
                << "(a hole or a curved boundary of constant/polyMesh)."
                << exit(FatalError);
        }
    }
    unlocated_.transfer(lost);

    // A centre exactly on a face between ranks is claimed twice: keep the
    // lowest rank so the reaction force enters the fluid once.
    if (Pstream::parRun())
    {
        // Tell every rank which of its claims stand: the duplicated
        // indices with the chosen owner go to all fluid ranks.
        labelList dupIdx, dupOwner;
        {
            DynamicList<label> a, b;
            forAll(nOwners, i)
            {
                if (nOwners[i] > 1) { a.append(i); b.append(owner_[i]); }
            }
            dupIdx.transfer(a); dupOwner.transfer(b);
        }
        labelList packed(2*dupIdx.size());
        forAll(dupIdx, j) { packed[2*j] = dupIdx[j]; packed[2*j+1] = dupOwner[j]; }
        List<labelList> dupSend(nProcs, packed), dupRecv;
        countTraffic(dupSend);
        Pstream::exchange<labelList, label>(dupSend, dupRecv);
        for (label proci = 0; proci < nProcs; ++proci)
        {
            const labelList& pk = dupRecv[proci];
            labelList di(pk.size()/2), dw(pk.size()/2);
            forAll(di, j) { di[j] = pk[2*j]; dw[j] = pk[2*j+1]; }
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


void Foam::granular::particleExchange::returnRows
(
    const granularParcels& here,
    const scalarField& rows,
    const label width,
    scalarField& local
) const
{
    const label nProcs = Pstream::nProcs();
    const label nPer = width + 1;
    labelList count(nProcs, 0);
    forAll(here.x, k)
    {
        if (here.owned[k]) ++count[here.origProc[k]];
    }
    List<scalarList> sendBuf(nProcs), recvBuf;
    forAll(sendBuf, proci)
    {
        sendBuf[proci].setSize(nPer*count[proci]);
    }
    count = 0;
    forAll(here.x, k)
    {
        if (!here.owned[k]) continue;
        const label proci = here.origProc[k];
        scalar* b = &sendBuf[proci][nPer*count[proci]++];
        b[0] = here.origIndex[k];
        for (label j = 0; j < width; ++j) b[1 + j] = rows[width*k + j];
    }
    countTraffic(sendBuf);
    Pstream::exchange<scalarList, scalar>(sendBuf, recvBuf);

    local.setSize(width*owner_.size());
    local = Zero;
    forAll(recvBuf, proci)
    {
        const scalarList& buf = recvBuf[proci];
        for (label j = 0; nPer*j < buf.size(); ++j)
        {
            const scalar* b = &buf[nPer*j];
            const label i = label(b[0]);
            for (label c = 0; c < width; ++c) local[width*i + c] = b[1 + c];
        }
    }
}


template<class Type>
void Foam::granular::particleExchange::sumCopies
(
    const granularParcels& here,
    Field<Type>& vals
) const
{
    if (!Pstream::parRun())
    {
        return;
    }
    const label nProcs = Pstream::nProcs();

    // Copies to their DEM rank, in the order that rank sent them here
    // (distribute keeps each sender's order), so no index travels
    List<List<Type>> toDem(nProcs), fromFluid;
    {
        List<DynamicList<Type>> buf(nProcs);
        forAll(here.x, k)
        {
            buf[here.origProc[k]].append(vals[k]);
        }
        forAll(buf, proci) toDem[proci].transfer(buf[proci]);
    }
    countTraffic(toDem);
    Pstream::exchange<List<Type>, Type>(toDem, fromFluid);

    Field<Type> total(owner_.size(), Zero);
    forAll(fromFluid, proci)
    {
        const labelList& idx = sendIndex_[proci];
        const List<Type>& b = fromFluid[proci];
        if (b.size() != idx.size())
        {
            FatalErrorInFunction
                << "fluid rank " << proci << " returned " << b.size()
                << " values for the " << idx.size()
                << " particles sent to it" << abort(FatalError);
        }
        forAll(b, j)
        {
            total[idx[j]] += b[j];
        }
    }

    // The totals back to every copy
    List<List<Type>> toFluid(nProcs), fromDem;
    forAll(sendIndex_, proci)
    {
        const labelList& idx = sendIndex_[proci];
        List<Type>& b = toFluid[proci];
        b.setSize(idx.size());
        forAll(idx, j)
        {
            b[j] = total[idx[j]];
        }
    }
    countTraffic(toFluid);
    Pstream::exchange<List<Type>, Type>(toFluid, fromDem);

    labelList next(nProcs, 0);
    forAll(here.x, k)
    {
        const label proci = here.origProc[k];
        vals[k] = fromDem[proci][next[proci]++];
    }
}


void Foam::granular::particleExchange::sumOverCopies
(
    const granularParcels& here,
    scalarField& vals
) const
{
    sumCopies(here, vals);
}


void Foam::granular::particleExchange::sumOverCopies
(
    const granularParcels& here,
    vectorField& vals
) const
{
    sumCopies(here, vals);
}

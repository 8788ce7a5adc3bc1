#include "couplingGuards.H"
#include "IFstream.H"
#include "OSspecific.H"
#include "demEngine.h"
#include <algorithm>
#include <sstream>

namespace
{

Foam::string pointName(const Foam::point& p)
{
    return "(" + Foam::name(p.x()) + " " + Foam::name(p.y()) + " "
        + Foam::name(p.z()) + ")";
}

const Foam::fileName removedTable("postProcessing/coupling/removed.dat");

} // namespace


Foam::granular::couplingGuards::couplingGuards
(
    const fvMesh& mesh,
    const dictionary& dict,
    const boundBox& meshBounds,
    const std::function<void()>& writeDEM
)
:
    mesh_(mesh),
    meshBounds_(meshBounds),
    writeDEM_(writeDEM),
    active_(true),
    maxOverlap_(0.5),
    maxCourant_(5),
    overlapSeen_(0),
    courantSeen_(0),
    outside_(outsidePolicy::stop),
    nRemoved_(0),
    massRemoved_(0)
{
    if (dict.found("guards"))
    {
        const dictionary& gd = dict.subDict("guards");
        active_ = gd.lookupOrDefault<Switch>("active", true);
        maxOverlap_ = gd.lookupOrDefault<scalar>("maxOverlap", maxOverlap_);
        maxCourant_ = gd.lookupOrDefault<scalar>("maxCourant", maxCourant_);
        if (maxOverlap_ <= 0 || maxCourant_ <= 0)
        {
            FatalIOErrorInFunction(gd)
                << "guards: maxOverlap " << maxOverlap_ << " and maxCourant "
                << maxCourant_ << " must be positive" << exit(FatalIOError);
        }
    }

    const word om(dict.lookupOrDefault<word>("outsideMesh", "stop"));
    if (om == "remove")
    {
        outside_ = outsidePolicy::remove;
    }
    else if (om != "stop")
    {
        FatalIOErrorInFunction(dict)
            << "Unknown outsideMesh " << om << nl << nl
            << "Valid outsideMesh entries are :" << nl
            << "2(stop remove)" << exit(FatalIOError);
    }

    Info<< "Coupling: guards " << (active_ ? "on" : "off") << ", maxOverlap "
        << maxOverlap_ << " of the smaller radius, maxCourant " << maxCourant_
        << endl;
    Info<< "Coupling: outsideMesh " << om << ": a particle outside the mesh "
        << (removeOutside() ? "is deleted and listed in " + removedTable
                            : string("stops the run")).c_str()
        << endl;

    if (removeOutside())
    {
        openRemovedTable();
    }
}


void Foam::granular::couplingGuards::openRemovedTable()
{
    if (!Pstream::master())
    {
        return;
    }
    // One table for the run: a restarted segment repeats the steps from
    // its start time, so the rows from there on are dropped
    const Time& rt = mesh_.time();
    const scalar t0 = rt.value();
    DynamicList<string> kept;
    if (t0 > 0 && isFile(removedTable))
    {
        IFstream is(removedTable);
        string line;
        while (is.good() && is.getLine(line).good())
        {
            std::istringstream ls(line);
            double t;
            if (line.size() && line[0] != '#' && (ls >> t)
             && t < t0 - 0.5*rt.deltaTValue())
            {
                kept.append(line);
            }
        }
    }
    mkDir(removedTable.path());
    removedFile_.reset(new OFstream(removedTable));
    OFstream& os = removedFile_();
    os.precision(16);
    os  << "# particles deleted outside the mesh (outsideMesh remove): time"
        << " [s] of the state, id, mass [kg], diameter [m], position [m]" << nl
        << "# time id mass diameter x y z" << nl;
    for (const string& l : kept)
    {
        os  << l.c_str() << nl;
    }
    os.flush();
}


void Foam::granular::couplingGuards::checkDEM
(
    const gfCoupling::demEngine& dem
)
{
    if (!active_) return;
    const Time& rt = mesh_.time();
    const scalar t0 = rt.value() - rt.deltaTValue();
    // NaN/Inf: that state cannot be written; the last write is the restart
    const int bad = dem.firstNonFinite();
    label badId = bad >= 0 ? label(dem.tag()[bad]) : -1;
    reduce(badId, maxOp<label>());
    if (badId >= 0)
    {
        FatalErrorInFunction
            << "Run-time guard: particle id " << badId << " has a non-finite"
            << " position or velocity at t = " << t0 << " s; the state is"
            << " not written. Restart from the latest written time"
            << " (startFrom latestTime) with a smaller DEM or fluid step."
            << exit(FatalError);
    }
    // Outside the mesh (a wall gap, or walls that do not enclose the
    // mesh); with outsideMesh remove the location deletes it instead
    const boundBox& bb = meshBounds_;
    label outId = -1;
    point outX(Zero);
    if (!removeOutside())
    {
        double** x = dem.x();
        bool per[3];
        for (int dd = 0; dd < 3; ++dd) per[dd] = dem.periodic(dd);
        const scalar tol = 1e-9*mag(bb.span());
        for (int i = 0; i < dem.nLocal() && outId < 0; ++i)
        {
            for (direction dd = 0; dd < 3; ++dd)
            {
                if (per[dd]) continue;
                if (x[i][dd] < bb.min()[dd] - tol || x[i][dd] > bb.max()[dd] + tol)
                {
                    outId = dem.tag()[i];
                    outX = point(x[i][0], x[i][1], x[i][2]);
                }
            }
        }
    }
    const label outAny = returnReduce(outId, maxOp<label>());
    if (outAny >= 0)
    {
        if (outId != outAny) outX = point::uniform(-GREAT);
        reduce(outX, maxOp<point>());
        trip
        (
            "particle id " + Foam::name(outAny) + " at " + pointName(outX)
          + " has left the fluid mesh (bounds " + pointName(bb.min())
          + " .. " + pointName(bb.max()) + ") at t = " + Foam::name(t0)
          + " s; check that the DEM walls enclose the mesh"
        );
    }
    const scalar ov = dem.maxOverlap();
    overlapSeen_ = max(overlapSeen_, ov);
    if (ov > maxOverlap_)
    {
        long id = 0;
        double xyz[3];
        dem.maxOverlap(&id, xyz);
        trip
        (
            "overlap " + Foam::name(ov) + " of the smaller radius above"
          + " maxOverlap " + Foam::name(maxOverlap_) + " at particle id "
          + Foam::name(label(id)) + " " + pointName(point(xyz[0], xyz[1], xyz[2]))
          + " at t = " + Foam::name(t0) + " s; the contacts are too soft for the impact"
          + " speeds or the DEM step is too long (t_c/20 or less is safe)"
        );
    }
}


void Foam::granular::couplingGuards::checkFluid
(
    const volScalarField& eps,
    volVectorField& U,
    volScalarField& p,
    surfaceScalarField& phi
)
{
    if (!active_) return;
    const Time& rt = mesh_.time();
    const scalarField& V = mesh_.V().field();
    const scalarField sumPhi(fvc::surfaceSum(mag(phi))().primitiveField());
    const scalarField& e = eps.primitiveField();
    const vectorField& Uc = U.primitiveField();
    scalar coMax = 0;
    label cMax = -1;
    label nanCell = -1;
    forAll(Uc, c)
    {
        const scalar co = 0.5*sumPhi[c]/(V[c]*max(e[c], SMALL))*rt.deltaTValue();
        if (!std::isfinite(co) || !std::isfinite(magSqr(Uc[c]))
         || !std::isfinite(p[c]))
        {
            nanCell = c;
            break;
        }
        if (co > coMax)
        {
            coMax = co;
            cMax = c;
        }
    }
    const label nanAny = returnReduce(nanCell, maxOp<label>());
    const scalar coAll = returnReduce(coMax, maxOp<scalar>());
    courantSeen_ = max(courantSeen_, coAll);
    if (nanAny < 0 && coAll <= maxCourant_) return;

    // Where: the cell centre on the rank that found it
    point where = point::uniform(-GREAT);
    if (nanAny >= 0 && nanCell == nanAny) where = mesh_.C()[nanCell];
    if (nanAny < 0 && cMax >= 0 && coMax == coAll) where = mesh_.C()[cMax];
    reduce(where, maxOp<point>());
    const string at =
        " at " + pointName(where) + " at t = " + Foam::name(rt.value()) + " s";

    // Back to the step's start, which the DEM has not left yet
    U == U.oldTime();
    p == p.oldTime();
    phi == phi.oldTime();
    if (nanAny >= 0)
    {
        trip
        (
            "non-finite fluid velocity or pressure in cell "
          + Foam::name(nanAny) + at
        );
    }
    trip
    (
        "fluid Courant number " + Foam::name(coAll) + " above maxCourant "
      + Foam::name(maxCourant_) + at + "; lower deltaT (controlDict)"
    );
}


Foam::label Foam::granular::couplingGuards::remove
(
    gfCoupling::demEngine& dem,
    const labelList& local,
    const scalar t
)
{
    // one reduction a step when nothing leaves
    if (returnReduce(local.size(), sumOp<label>()) == 0)
    {
        return 0;
    }

    // Every rank's rows (id mass diameter x y z) to every rank: all must
    // delete the same ids, and the master writes them
    const label nPer = 6;
    List<scalarList> rows(Pstream::nProcs());
    {
        scalarList& mine = rows[Pstream::myProcNo()];
        mine.setSize(nPer*local.size());
        double** x = dem.x();
        const double* r = dem.radius();
        const double* m = dem.rmass();
        const int* tag = dem.tag();
        forAll(local, j)
        {
            const label i = local[j];
            scalar* b = &mine[nPer*j];
            b[0] = tag[i];
            b[1] = m ? m[i] : 0;
            b[2] = 2*r[i];
            b[3] = x[i][0];
            b[4] = x[i][1];
            b[5] = x[i][2];
        }
    }
    Pstream::gatherList(rows);
    Pstream::scatterList(rows);

    // By id, so that the table does not depend on the decomposition
    DynamicList<label> ids;
    DynamicList<const scalar*> row;
    for (const scalarList& rp : rows)
    {
        for (label j = 0; nPer*j < rp.size(); ++j)
        {
            ids.append(label(rp[nPer*j]));
            row.append(&rp[nPer*j]);
        }
    }
    const labelList order(sortedOrder(ids));
    std::vector<int> del;
    scalar mass = 0;
    for (const label o : order)
    {
        del.push_back(int(ids[o]));
        mass += row[o][1];
    }
    dem.deleteAtoms(del);
    nRemoved_ += order.size();
    massRemoved_ += mass;

    if (removedFile_.valid())
    {
        OFstream& os = removedFile_();
        for (const label o : order)
        {
            const scalar* b = row[o];
            // the time as the time directories name it: the sum of the
            // steps carries round-off that differs between segments
            os  << mesh_.time().timeName(t).c_str() << ' ' << label(b[0])
                << ' ' << b[1] << ' ' << b[2] << ' ' << b[3] << ' ' << b[4]
                << ' ' << b[5] << nl;
        }
        os.flush();
    }
    Info<< "Coupling: removed " << order.size() << " particle"
        << (order.size() > 1 ? "s" : "") << " outside the mesh at t = "
        << mesh_.time().timeName(t).c_str() << " s, " << mass << " kg ("
        << removedTable.c_str() << ")" << endl;
    return order.size();
}


void Foam::granular::couplingGuards::trip(const string& message)
{
    // The fields hold the values of the step's start: put the clock there
    Time& rt = const_cast<Time&>(mesh_.time());
    if (rt.timeIndex() - 1 <= rt.startTimeIndex())
    {
        // The step's start is the case's own start: nothing new to keep,
        // and the start directory (user input) is left as it is
        FatalErrorInFunction
            << "Run-time guard: " << message.c_str() << nl
            << "    Tripped in the first step after t = "
            << rt.startTime().value() << " s; nothing was written."
            << exit(FatalError);
    }
    rt.setTime(rt.value() - rt.deltaTValue(), rt.timeIndex() - 1);
    rt.writeNow();
    writeDEM_();
    FatalErrorInFunction
        << "Run-time guard: " << message.c_str() << nl
        << "    Wrote the last good state at t = " << rt.timeName()
        << " s (fluid and DEM); after changing the setting, rerun the"
        << " solver to restart from it (startFrom latestTime)."
        << exit(FatalError);
    std::abort();
}


void Foam::granular::couplingGuards::report() const
{
    Info<< "Guards: largest overlap " << overlapSeen_
        << " of the smaller radius (limit " << maxOverlap_
        << "), largest fluid Courant number " << courantSeen_ << " (limit "
        << maxCourant_ << ")" << endl;
    if (removeOutside())
    {
        Info<< "Guards: removed " << nRemoved_ << " particles outside the"
            << " mesh in this run segment, " << massRemoved_ << " kg ("
            << removedTable.c_str() << ")" << endl;
    }
}

#include "granularCoupling.H"
#include "IFstream.H"
#include "OFstream.H"
#include <ctime>
#include "demEngine.h"
#include "uniformDimensionedFields.H"
#include "mathematicalConstants.H"
#include "OSspecific.H"
#include "fvm.H"

namespace
{

const char* stageNames[] =
    {"DEM", "locate", "void fraction", "forces", "fluid solve", "exchange"};

Foam::scalar readPositive
(
    const Foam::dictionary& dict,
    const Foam::word& key
)
{
    const Foam::scalar v = dict.get<Foam::scalar>(key);
    if (!(v > 0))
    {
        FatalIOErrorInFunction(dict)
            << "Keyword " << key << " must be positive, got " << v
            << Foam::exit(Foam::FatalIOError);
    }
    return v;
}

double processCpuSeconds()
{
    timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return ts.tv_sec + 1e-9*ts.tv_nsec;
}

} // namespace


void Foam::granular::granularCoupling::startTimer()
{
    tick_ = std::chrono::steady_clock::now();
    cpuTick_ = processCpuSeconds();
}

void Foam::granular::granularCoupling::stopTimer(stage s)
{
    const auto now = std::chrono::steady_clock::now();
    timers_[s] += std::chrono::duration<double>(now - tick_).count();
    tick_ = now;
    const double cpuNow = processCpuSeconds();
    cpuTimers_[s] += cpuNow - cpuTick_;
    cpuTick_ = cpuNow;
}


Foam::granular::granularCoupling::granularCoupling
(
    const fvMesh& mesh,
    volScalarField& eps
)
:
    mesh_(mesh),
    dict_
    (
        IOobject
        (
            "couplingProperties",
            mesh.time().constant(),
            mesh,
            IOobject::MUST_READ,
            IOobject::NO_WRITE
        )
    ),
    pairing_(pairing::B),
    implicit_(true),
    gradPForce_(false),
    buoyancy_(true),
    rho_(0),
    nu_(0),
    g_(Zero),
    demStepsPerFluidStep_(1),
    dtDem_(0),
    drag_(dragModel::New(dict_)),
    voidFraction_(voidFractionModel::New(mesh, dict_)),
    exchange_(mesh),
    eps_(eps),
    Ksl_
    (
        IOobject("Ksl", mesh.time().timeName(), mesh),
        mesh,
        dimensionedScalar(dimless/dimTime, Zero)
    ),
    fExpl_
    (
        IOobject("fParticles", mesh.time().timeName(), mesh),
        mesh,
        dimensionedVector(dimVelocity/dimTime, Zero)
    ),
    maxForceMismatch_(0),
    nClipped_(0),
    nCoupling_(0),
    budget_(false),
    guards_(true),
    maxOverlap_(0.5),
    maxCourant_(5),
    overlapSeen_(0),
    courantSeen_(0),
    timers_(NSTAGE, Zero),
    cpuTimers_(NSTAGE, Zero),
    cpuTick_(0),
    wallBefore_(0),
    cpuBefore_(0),
    nCouplingBefore_(0),
    segments_(1),
    timersBefore_(NSTAGE, Zero),
    cpuTimersBefore_(NSTAGE, Zero)
{
    wallStart_ = std::chrono::steady_clock::now();

    // Pairing and its fluid/particle force set
    const word mt(dict_.lookupOrDefault<word>("modelType", "B"));
    if (mt == "A") pairing_ = pairing::A;
    else if (mt == "B") pairing_ = pairing::B;
    else if (mt == "studyLiteral") pairing_ = pairing::studyLiteral;
    else
    {
        FatalIOErrorInFunction(dict_)
            << "Unknown modelType " << mt << nl << nl
            << "Valid modelType entries are :" << nl
            << "3(A B studyLiteral)" << exit(FatalIOError);
    }
    gradPForce_ = dict_.lookupOrDefault<Switch>
    (
        "pressureGradientForce", pairing_ == pairing::A
    );
    buoyancy_ = dict_.lookupOrDefault<Switch>
    (
        "buoyancy", pairing_ != pairing::studyLiteral
    );
    if (pairing_ == pairing::A && !gradPForce_)
    {
        WarningInFunction
            << "modelType A without pressureGradientForce: the eps^(2-chi) "
            << "drag alone under-supports a suspension by the factor eps "
            << "(an inconsistent pairing, kept only for demonstration)."
            << endl;
    }
    if (pairing_ != pairing::A && gradPForce_)
    {
        WarningInFunction
            << "pressureGradientForce with modelType " << mt << " counts "
            << "the pressure-gradient force twice (inconsistent pairing)."
            << endl;
    }

    const word mc(dict_.lookupOrDefault<word>("momentumCoupling", "implicit"));
    if (mc == "implicit") implicit_ = true;
    else if (mc == "explicit") implicit_ = false;
    else
    {
        FatalIOErrorInFunction(dict_)
            << "Unknown momentumCoupling " << mc << nl << nl
            << "Valid momentumCoupling entries are :" << nl
            << "2(implicit explicit)" << exit(FatalIOError);
    }

    // Fluid properties
    IOdictionary transport
    (
        IOobject
        (
            "transportProperties",
            mesh.time().constant(),
            mesh,
            IOobject::MUST_READ,
            IOobject::NO_WRITE
        )
    );
    rho_ = readPositive(transport, "rho");
    nu_ = readPositive(transport, "nu");
    uniformDimensionedVectorField gField
    (
        IOobject
        (
            "g",
            mesh.time().constant(),
            mesh,
            IOobject::MUST_READ,
            IOobject::NO_WRITE
        )
    );
    g_ = gField.value();

    // DEM inside this process, on this communicator
    fileName demInput(dict_.get<fileName>("demInput"));
    demInput.expand();
    if (!isFile(demInput))
    {
        FatalIOErrorInFunction(dict_)
            << "Keyword demInput: file " << demInput << " not found"
            << exit(FatalIOError);
    }
    std::vector<std::string> args;
    if (dict_.found("demArgs"))
    {
        for (const string& s : dict_.get<List<string>>("demArgs"))
        {
            args.push_back(s);
        }
    }
    const fileName restartDir("DEM/restart");
    const fileName restartFile =
        restartDir/("liggghts.restart." + mesh.time().timeName());
    // A run that starts after t = 0 continues an earlier one (OpenFOAM's
    // timeIndex comes from the time directory, so it cannot tell)
    const bool restarting = mesh.time().value() > 0;
    if (restarting && !isFile(restartFile))
    {
        FatalErrorInFunction
            << "Restarting the fluid at time " << mesh.time().timeName()
            << " but the DEM restart " << restartFile << " is missing."
            << nl << "    Restart from a time that has one (written at "
            << "every fluid write), or start from 0."
            << exit(FatalError);
    }
    if (restarting)
    {
        readTiming(restartDir/("couplingTiming." + mesh.time().timeName()));
    }
    args.push_back("-var"); args.push_back("restart");
    args.push_back(restarting ? "1" : "0");
    args.push_back("-var"); args.push_back("restartFile");
    args.push_back(restarting ? std::string(restartFile) : std::string("none"));
    args.push_back("-log");
    args.push_back(dict_.lookupOrDefault<fileName>("demLog", "log.liggghts"));
    if (!dict_.lookupOrDefault<Switch>("demScreen", true))
    {
        args.push_back("-screen");
        args.push_back
        (
            Pstream::master()
          ? dict_.lookupOrDefault<fileName>("demScreenFile", "log.liggghts.screen")
          : fileName("/dev/null")
        );
    }

    // demPlugins no: the bare engine without the suite's LIGGGHTS styles
    // (tests/bench/modelCost.sh measures what registering them costs)
    dem_.reset
    (
        new gfCoupling::demEngine
        (
            MPI_COMM_WORLD, args, dict_.lookupOrDefault<Switch>("demPlugins", true)
        )
    );
    startTimer();
    dem_->file(demInput);
    dem_->enableCoupling();
    stopTimer(DEM);

    // Time steps: the fluid step must be a whole number of DEM steps
    dtDem_ = dem_->timeStep();
    const scalar dtF = mesh.time().deltaTValue();
    const scalar ratio = dtF/dtDem_;
    demStepsPerFluidStep_ = label(ratio + 0.5);
    if (demStepsPerFluidStep_ < 1 || mag(ratio - demStepsPerFluidStep_) > 1e-6)
    {
        FatalErrorInFunction
            << "The fluid time step (system/controlDict deltaT = " << dtF
            << ") is not a whole number of DEM time steps (timestep "
            << dtDem_ << " in " << demInput << "): ratio " << ratio << nl
            << "    Choose deltaT = N * " << dtDem_ << " with N >= 1."
            << exit(FatalError);
    }
    if (mesh.time().controlDict().lookupOrDefault<Switch>("adjustTimeStep", false))
    {
        FatalIOErrorInFunction(mesh.time().controlDict())
            << "Keyword adjustTimeStep: must be no for a coupled run (the "
            << "DEM step count per fluid step is fixed)" << exit(FatalIOError);
    }
    Info<< "Coupling: modelType " << mt
        << ", momentumCoupling " << mc
        << ", pressureGradientForce " << Switch(gradPForce_)
        << ", buoyancy " << Switch(buoyancy_) << nl
        << "Coupling: DEM dt " << dtDem_ << " s, fluid dt " << dtF
        << " s, " << demStepsPerFluidStep_ << " DEM steps per fluid step, "
        << dem_->nGlobal() << " particles" << endl;

    checkDomain();

    // Explicit time integration of a linear spring is stable for
    // dt < 2 sqrt(m_eff/k) = t_c/1.57 (undamped); refused beyond t_c/3 to
    // leave room for damping and many contacts, warned beyond t_c/20
    // where the restitution of a damped contact drifts (drop test).
    const scalar tc = dem_->contactTime();
    if (tc > 0)
    {
        Info<< "Coupling: DEM dt = t_c/" << tc/dtDem_ << " (t_c = " << tc
            << " s, undamped, lightest particle pair)" << endl;
        if (dtDem_ > tc/3)
        {
            FatalErrorInFunction
                << "DEM time step " << dtDem_ << " s is t_c/" << tc/dtDem_
                << ", beyond the stable limit: with t_c = pi sqrt(m_eff/k_n) = "
                << tc << " s (lightest pair, largest kn) the explicit spring "
                << "integration needs dt < t_c/1.57; this suite refuses "
                << "dt > t_c/3 = " << tc/3 << " s." << nl
                << "    Set the DEM timestep to " << tc/20
                << " s (t_c/20) or less." << exit(FatalError);
        }
        if (dtDem_ > tc/20)
        {
            WarningInFunction
                << "DEM time step " << dtDem_ << " s is t_c/" << tc/dtDem_
                << " (t_c = " << tc << " s): stable, but the restitution of "
                << "damped contacts is off by more than 2 % above t_c/20 = "
                << tc/20 << " s at low e." << endl;
        }
    }

    // A fresh start takes the porosity of the initial particles as its
    // old-time value too: starting from eps = 1 would put a spurious
    // d(eps)/dt into the first continuity equation.
    if (!restarting)
    {
        locateParticles();
        voidFraction_->update(here_, exchange_, eps_, epsP_);
        eps_.oldTime() == eps_;
    }

    if (dict_.found("guards"))
    {
        const dictionary& gd = dict_.subDict("guards");
        guards_ = gd.lookupOrDefault<Switch>("active", true);
        maxOverlap_ = gd.lookupOrDefault<scalar>("maxOverlap", maxOverlap_);
        maxCourant_ = gd.lookupOrDefault<scalar>("maxCourant", maxCourant_);
        if (maxOverlap_ <= 0 || maxCourant_ <= 0)
        {
            FatalIOErrorInFunction(gd)
                << "guards: maxOverlap " << maxOverlap_ << " and maxCourant "
                << maxCourant_ << " must be positive" << exit(FatalIOError);
        }
    }
    Info<< "Coupling: guards " << (guards_ ? "on" : "off") << ", maxOverlap "
        << maxOverlap_ << " of the smaller radius, maxCourant " << maxCourant_
        << endl;

    // The per-step momentum budget costs a global sum and a line of output
    // every coupling step: written only when asked for (the validations)
    budget_ = dict_.lookupOrDefault<Switch>("momentumBudget", false);
    if (budget_ && Pstream::master())
    {
        mkDir("postProcessing/coupling");
        budgetFile_.reset
        (
            new OFstream
            (
                "postProcessing/coupling/momentum_" + mesh.time().timeName()
              + ".dat"
            )
        );
        budgetFile_().precision(16);
        budgetFile_()
            << "# time Ffluid(3) Fparticles(3) Pfluid(3) Pparticles(3)"
            << " nParticles nClippedCells" << nl;
    }
}


Foam::granular::granularCoupling::~granularCoupling()
{}


void Foam::granular::granularCoupling::checkDomain() const
{
    double lo[3], hi[3];
    dem_->boxBounds(lo, hi);
    const boundBox& bb = exchange_.meshBounds();
    const scalar tol = 1e-6*mag(bb.span());
    for (direction d = 0; d < 3; ++d)
    {
        if (lo[d] < bb.min()[d] - tol || hi[d] > bb.max()[d] + tol)
        {
            FatalErrorInFunction
                << "The DEM box " << point(lo[0], lo[1], lo[2]) << " - "
                << point(hi[0], hi[1], hi[2]) << " is not covered by the "
                << "fluid mesh (constant/polyMesh) " << bb << " in direction "
                << label(d) << nl
                << "    Make the DEM region (create_box) lie inside the mesh."
                << exit(FatalError);
        }
    }
}


void Foam::granular::granularCoupling::gatherLocal()
{
    const label n = dem_->nLocal();
    local_.setSize(n);
    double** x = dem_->x();
    double** v = dem_->v();
    double** w = dem_->omega();
    double* r = dem_->radius();
    int* tag = dem_->tag();
    double* hint = dem_->cfdCell();
    // Between re-neighbourings LIGGGHTS lets atoms drift past a periodic
    // box face; map them back so that they are located in the mesh.
    double lo[3], hi[3];
    dem_->boxBounds(lo, hi);
    bool per[3];
    for (int dd = 0; dd < 3; ++dd) per[dd] = dem_->periodic(dd);
    for (label i = 0; i < n; ++i)
    {
        point xi(x[i][0], x[i][1], x[i][2]);
        for (direction dd = 0; dd < 3; ++dd)
        {
            if (!per[dd]) continue;
            const scalar L = hi[dd] - lo[dd];
            if (xi[dd] >= hi[dd]) xi[dd] -= L;
            else if (xi[dd] < lo[dd]) xi[dd] += L;
        }
        local_.x[i] = xi;
        local_.v[i] = vector(v[i][0], v[i][1], v[i][2]);
        local_.omega[i] = w ? vector(w[i][0], w[i][1], w[i][2]) : vector::zero;
        local_.r[i] = r[i];
        local_.tag[i] = tag[i];
        local_.origProc[i] = Pstream::myProcNo();
        local_.origIndex[i] = i;
        local_.cell[i] = hint ? label(hint[i]) : -1;
        local_.owned[i] = true;
    }
}


void Foam::granular::granularCoupling::locateParticles()
{
    gatherLocal();
    scalar rMax = local_.size() ? max(local_.r) : 0;
    reduce(rMax, maxOp<scalar>());
    exchange_.distribute(local_, voidFraction_->halo(rMax), here_);
    double* hint = dem_->cfdCell();
    const labelList& nh = exchange_.newHints();
    forAll(nh, i) hint[i] = nh[i];
}


namespace
{
Foam::string pointName(const Foam::point& p)
{
    return "(" + Foam::name(p.x()) + " " + Foam::name(p.y()) + " "
        + Foam::name(p.z()) + ")";
}
}


void Foam::granular::granularCoupling::trip(const string& message)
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
    write();
    FatalErrorInFunction
        << "Run-time guard: " << message.c_str() << nl
        << "    Wrote the last good state at t = " << rt.timeName()
        << " s (fluid and DEM); after changing the setting, rerun the"
        << " solver to restart from it (startFrom latestTime)."
        << exit(FatalError);
    std::abort();
}


void Foam::granular::granularCoupling::checkDEM()
{
    if (!guards_) return;
    const Time& rt = mesh_.time();
    const scalar t0 = rt.value() - rt.deltaTValue();
    // NaN/Inf: that state cannot be written; the last write is the restart
    const int bad = dem_->firstNonFinite();
    label badId = bad >= 0 ? label(dem_->tag()[bad]) : -1;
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
    // Outside the mesh (a wall gap, or walls that do not enclose the mesh)
    const boundBox& bb = exchange_.meshBounds();
    label outId = -1;
    point outX(Zero);
    {
        double** x = dem_->x();
        bool per[3];
        for (int dd = 0; dd < 3; ++dd) per[dd] = dem_->periodic(dd);
        const scalar tol = 1e-9*mag(bb.span());
        for (int i = 0; i < dem_->nLocal() && outId < 0; ++i)
        {
            for (direction dd = 0; dd < 3; ++dd)
            {
                if (per[dd]) continue;
                if (x[i][dd] < bb.min()[dd] - tol || x[i][dd] > bb.max()[dd] + tol)
                {
                    outId = dem_->tag()[i];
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
    const scalar ov = dem_->maxOverlap();
    overlapSeen_ = max(overlapSeen_, ov);
    if (ov > maxOverlap_)
    {
        long id = 0;
        double xyz[3];
        dem_->maxOverlap(&id, xyz);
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


void Foam::granular::granularCoupling::checkFluid
(
    volVectorField& U,
    volScalarField& p,
    surfaceScalarField& phi
)
{
    if (!guards_) return;
    const Time& rt = mesh_.time();
    const scalarField& V = mesh_.V().field();
    const scalarField sumPhi(fvc::surfaceSum(mag(phi))().primitiveField());
    const scalarField& e = eps_.primitiveField();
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


void Foam::granular::granularCoupling::update(const volVectorField& U)
{
    startTimer();
    checkDEM();
    locateParticles();
    stopTimer(LOCATE);

    nClipped_ = voidFraction_->update(here_, exchange_, eps_, epsP_);
    stopTimer(VOIDFRACTION);

    // Drag coefficients with the fluid velocity at t^n
    const scalar mu = rho_*nu_;
    const vectorField& Uc = U.primitiveField();
    const scalarField& V = mesh_.V().field();
    beta_.setSize(here_.size());
    fDragOld_.setSize(here_.size(), Zero);
    const voidFractionModel& vf = voidFraction_();

    // The owner computes the coefficient with the fluid velocity over all
    // of the particle's shares; every copy (halo copies of a spreading
    // model too) deposits its shares in this rank's cells
    vectorField Up;
    voidFraction_->readThroughShares(here_, exchange_, Uc, Up);
    forAll(here_.x, k)
    {
        beta_[k] = 0;
        if (!here_.owned[k])
        {
            continue;
        }
        const vector slip = Up[k] - here_.v[k];
        scalar b = drag_->beta(here_.r[k], epsP_[k], mag(slip), rho_, mu);
        if (pairing_ != pairing::A)
        {
            b /= epsP_[k];
        }
        beta_[k] = b;
        if (!implicit_)
        {
            fDragOld_[k] = b*slip;
        }
    }
    if (voidFraction_->spreadsDrag())
    {
        exchange_.sumOverCopies(here_, beta_);
    }

    scalarField& K = Ksl_.primitiveFieldRef();
    vectorField& S = fExpl_.primitiveFieldRef();
    K = 0;
    S = Zero;
    forAll(here_.x, k)
    {
        const scalar b = beta_[k];
        for (label i = vf.shareBegin(k); i < vf.shareEnd(k); ++i)
        {
            // (w b) first: a single share of weight 1 gives the own-cell
            // figures bit for bit
            const label c = vf.shareCell(i);
            const scalar bw = vf.shareWeight(i)*b;
            if (implicit_)
            {
                K[c] += bw/(rho_*V[c]);
                S[c] += bw*here_.v[k]/(rho_*V[c]);
            }
            else
            {
                S[c] -= bw*(Up[k] - here_.v[k])/(rho_*V[c]);
            }
        }
    }
    Ksl_.correctBoundaryConditions();
    fExpl_.correctBoundaryConditions();
    if (!implicit_ && nCoupling_ == 0)
    {
        checkExplicitStep();
    }
    stopTimer(FORCES);
}


void Foam::granular::granularCoupling::checkExplicitStep() const
{
    // Explicit coupling advances the gas's relaxation towards the particles,
    // du/dt = -(K/eps)(u - v) with K = sum(beta)/(rho V), by forward Euler:
    // linearly stable for dt K/eps < 2, but beyond 1 the update overshoots
    // the particles' velocity, and with the drag growing with slip that
    // diverges: the vertical pipe at dt K/eps = 1.96 tripped the Courant
    // guard within 8 steps. Refused beyond 1, warned beyond 0.5; checked on
    // the first coupling step, where a packed bed at rest meets the inlet
    // gas (the largest slip of the run).
    const scalarField& V = mesh_.V().field();
    scalarField K(V.size(), Zero);
    const voidFractionModel& vf = voidFraction_();
    forAll(here_.x, k)
    {
        for (label i = vf.shareBegin(k); i < vf.shareEnd(k); ++i)
        {
            const label c = vf.shareCell(i);
            K[c] += vf.shareWeight(i)*beta_[k]/(rho_*V[c]);
        }
    }
    scalar rate = 0;
    forAll(K, c)
    {
        rate = max(rate, K[c]/max(eps_[c], SMALL));
    }
    reduce(rate, maxOp<scalar>());
    if (rate <= 0)
    {
        return;
    }
    const scalar dt = mesh_.time().deltaTValue();
    Info<< "Coupling: explicit momentum coupling, gas relaxation rate "
        << rate << " 1/s, dt*rate = " << dt*rate << endl;
    if (dt*rate > 1)
    {
        FatalErrorInFunction
            << "explicit momentum coupling is unstable at this fluid step: "
            << "the gas relaxes towards the particles at " << rate
            << " 1/s (sum of drag coefficients over rho V eps, densest cell), "
            << "so the explicit update needs dt < 1/rate = " << 1/rate
            << " s; deltaT is " << dt << " s." << nl
            << "    Set deltaT to " << 0.5/rate << " s or less, or "
            << "momentumCoupling implicit (constant/couplingProperties)."
            << exit(FatalError);
    }
    if (dt*rate > 0.5)
    {
        WarningInFunction
            << "explicit momentum coupling: dt*rate = " << dt*rate
            << " > 0.5, close to the limit 1 where the gas overshoots the "
            << "particles' velocity; deltaT below " << 0.5/rate
            << " s keeps the margin" << endl;
    }
}


Foam::tmp<Foam::fvVectorMatrix>
Foam::granular::granularCoupling::momentumSource(volVectorField& U) const
{
    return -fvm::Sp(Ksl_, U) + fExpl_;
}


Foam::vector Foam::granular::granularCoupling::particleMomentum() const
{
    double p[3];
    dem_->momentum(p);
    return vector(p[0], p[1], p[2]);
}


void Foam::granular::granularCoupling::evolve
(
    const volVectorField& U,
    const volScalarField& p
)
{
    startTimer();
    const vectorField& Uc = U.primitiveField();
    const scalarField& V = mesh_.V().field();
    vectorField gradpP;
    if (gradPForce_)
    {
        voidFraction_->atParticles(here_, exchange_, fvc::grad(p), gradpP);
    }

    // Particle forces from the final fluid velocity; the fluid received
    // exactly minus the drag part through Ksl/fExpl evaluated at that U.
    fHere_.setSize(here_.size());
    vector Fp(Zero), Fdrag(Zero);
    vectorField Up;
    voidFraction_->readThroughShares(here_, exchange_, Uc, Up);

    forAll(here_.x, k)
    {
        if (!here_.owned[k])
        {
            fHere_[k] = Zero;
            continue;
        }
        const scalar Vp =
            4.0/3.0*constant::mathematical::pi*pow3(here_.r[k]);
        // Explicit coupling holds the force that entered the fluid source
        const vector f =
            implicit_
          ? beta_[k]*(Up[k] - here_.v[k])
          : fDragOld_[k];
        fHere_[k] = f;
        Fdrag += f;
        if (gradPForce_)
        {
            fHere_[k] -= Vp*rho_*gradpP[k];
        }
        if (buoyancy_)
        {
            fHere_[k] -= rho_*Vp*g_;
        }
        Fp += fHere_[k];
    }
    stopTimer(FORCES);

    exchange_.returnForces(here_, fHere_, fLocal_);
    double** fc = dem_->cfdForce();
    forAll(fLocal_, i)
    {
        fc[i][0] = fLocal_[i].x();
        fc[i][1] = fLocal_[i].y();
        fc[i][2] = fLocal_[i].z();
    }
    stopTimer(EXCHANGE);

    // Budget: fluid reaction of the drag part, summed over cells
    vector Ffluid(Zero);
    forAll(Uc, c)
    {
        Ffluid += rho_*V[c]*(-Ksl_[c]*Uc[c] + fExpl_[c]);
    }
    reduce(Ffluid, sumOp<vector>());
    reduce(Fdrag, sumOp<vector>());
    const scalar scale = max(mag(Fdrag), VSMALL);
    maxForceMismatch_ = max(maxForceMismatch_, mag(Ffluid + Fdrag)/scale);

    // DEM to the new fluid time with the forces held
    dem_->run(demStepsPerFluidStep_);
    stopTimer(DEM);
    ++nCoupling_;

    if (budget_)
    {
        vector Pf(Zero);
        const scalarField& e = eps_.primitiveField();
        forAll(Uc, c) Pf += rho_*e[c]*V[c]*Uc[c];
        reduce(Pf, sumOp<vector>());
        const vector Pp = particleMomentum();
        reduce(Fp, sumOp<vector>());
        if (budgetFile_.valid())
        {
            budgetFile_()
                << mesh_.time().value() << ' '
                << Ffluid.x() << ' ' << Ffluid.y() << ' ' << Ffluid.z() << ' '
                << Fp.x() << ' ' << Fp.y() << ' ' << Fp.z() << ' '
                << Pf.x() << ' ' << Pf.y() << ' ' << Pf.z() << ' '
                << Pp.x() << ' ' << Pp.y() << ' ' << Pp.z() << ' '
                << dem_->nGlobal() << ' ' << nClipped_ << nl;
        }
    }
}


void Foam::granular::granularCoupling::write() const
{
    if (Pstream::master()) mkDir("DEM/restart");
    const fileName dir("DEM/restart");
    const word tn(mesh_.time().timeName());
    dem_->writeRestart(dir/("liggghts.restart." + tn));

    scalar wall, cpu;
    scalarList t, c;
    totals(wall, cpu, t, c);
    if (Pstream::master())
    {
        dictionary d;
        d.add("wall", wall);
        d.add("cpu", cpu);
        d.add("nCoupling", nCouplingBefore_ + nCoupling_);
        d.add("segments", segments_);
        d.add("timers", t);
        d.add("cpuTimers", c);
        OFstream os(dir/("couplingTiming." + tn));
        d.write(os, false);
    }
}


void Foam::granular::granularCoupling::readTiming(const fileName& file)
{
    // Runs written before the timing file existed restart without it
    if (!isFile(file)) return;
    IFstream is(file);
    const dictionary d(is);
    wallBefore_ = d.get<scalar>("wall");
    cpuBefore_ = d.get<scalar>("cpu");
    nCouplingBefore_ = d.get<label>("nCoupling");
    segments_ = d.get<label>("segments") + 1;
    timersBefore_ = d.get<scalarList>("timers");
    cpuTimersBefore_ = d.get<scalarList>("cpuTimers");
    if (timersBefore_.size() != NSTAGE || cpuTimersBefore_.size() != NSTAGE)
    {
        FatalIOErrorInFunction(d)
            << "timers and cpuTimers need " << label(NSTAGE) << " entries"
            << exit(FatalIOError);
    }
}


void Foam::granular::granularCoupling::totals
(
    scalar& wall,
    scalar& cpu,
    scalarList& t,
    scalarList& c
) const
{
    wall = wallBefore_ + std::chrono::duration<double>
    (
        std::chrono::steady_clock::now() - wallStart_
    ).count();
    // CPU time too: it measures the cost when other runs share the cores
    // (the trade-study tool reads it)
    cpu = mesh_.time().elapsedCpuTime();
    reduce(cpu, sumOp<scalar>());
    cpu += cpuBefore_;
    t = timers_;
    c = cpuTimers_;
    forAll(t, s)
    {
        reduce(t[s], maxOp<scalar>());
        reduce(c[s], maxOp<scalar>());
        t[s] += timersBefore_[s];
        c[s] += cpuTimersBefore_[s];
    }
}


void Foam::granular::granularCoupling::report() const
{
    scalar wall, cpu;
    scalarList t, c;
    totals(wall, cpu, t, c);
    Info<< nl << "Coupling timing (max over ranks";
    if (segments_ > 1)
    {
        Info<< "; run total over " << segments_ << " segments";
    }
    Info<< ") after " << nCouplingBefore_ + nCoupling_
        << " coupling steps, wall " << wall << " s, cpu (all ranks) " << cpu
        << " s:" << nl;
    scalar total = 0;
    forAll(t, s) total += t[s];
    forAll(t, s)
    {
        Info<< "    " << stageNames[s] << ": " << t[s] << " s ("
            << 100*t[s]/max(total, VSMALL) << " %), cpu " << c[s] << " s"
            << nl;
    }
    Info<< "Coupling: max relative mismatch fluid/particle drag force "
        << maxForceMismatch_ << endl;
    Info<< "Guards: largest overlap " << overlapSeen_
        << " of the smaller radius (limit " << maxOverlap_
        << "), largest fluid Courant number " << courantSeen_ << " (limit "
        << maxCourant_ << ")" << endl;
}


void Foam::granular::granularCoupling::printDEM(const bool on)
{
    dem_->quiet(!on);
}

#include "granularCoupling.H"
#include "demEngine.h"
#include "uniformDimensionedFields.H"
#include "OSspecific.H"
#include "fvm.H"
#include "IFstream.H"
#include <cstdlib>

namespace
{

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

} // namespace


// * * * * * * * * * * * * * * * * Constructors  * * * * * * * * * * * * * //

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
    clock_(mesh.time()),
    pairing_(dict_),
    implicit_(true),
    dragFollows_(true),
    dropDdtEps_(false),
    rho_(0),
    nu_(0),
    g_(Zero),
    demStepsPerFluidStep_(1),
    dtDem_(0),
    voidFraction_(voidFractionModel::New(mesh, dict_)),
    exchange_(mesh),
    guards_(mesh, dict_, exchange_.meshBounds(), [this]() { write(); }),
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
    Fpending_(Zero),
    maxForceMismatch_(0),
    maxRelaxation_(0),
    nClipped_(0),
    budget_(false)
{
    readMomentumCoupling();
    readDiagnostics();
    readFluidProperties();
    selectForces();
    startDEM();
    checkTimeSteps();
    checkDomain();
    initialPorosity();
    openBudget();
}


Foam::granular::granularCoupling::~granularCoupling()
{}


// * * * * * * * * * * * * * * Constructor steps * * * * * * * * * * * * * //

void Foam::granular::granularCoupling::readMomentumCoupling()
{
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
    const word du(dict_.lookupOrDefault<word>("dragUpdate", "demStep"));
    if (du == "demStep") dragFollows_ = true;
    else if (du == "couplingStep") dragFollows_ = false;
    else
    {
        FatalIOErrorInFunction(dict_)
            << "Unknown dragUpdate " << du << nl << nl
            << "Valid dragUpdate entries are :" << nl
            << "2(demStep couplingStep)" << exit(FatalIOError);
    }
}


void Foam::granular::granularCoupling::readDiagnostics()
{
    dropDdtEps_ = false;
    if (!dict_.found("diagnostics"))
    {
        return;
    }
    if (!dict_.isDict("diagnostics"))
    {
        FatalIOErrorInFunction(dict_)
            << "Keyword diagnostics must be a dictionary, e.g."
            << " diagnostics { dropDdtVoidFraction no; }"
            << exit(FatalIOError);
    }
    const dictionary& d = dict_.subDict("diagnostics");
    // a misspelt switch must not leave the run silently correct
    const wordList known({"dropDdtVoidFraction"});
    for (const entry& e : d)
    {
        if (!known.found(e.keyword()))
        {
            FatalIOErrorInFunction(d)
                << "Unknown diagnostics entry " << e.keyword() << nl << nl
                << "Valid diagnostics entries are :" << nl << known
                << exit(FatalIOError);
        }
    }
    if (d.found("dropDdtVoidFraction"))
    {
        const wordList no({"no", "off", "false"});
        const wordList yes({"yes", "on", "true"});
        ITstream& is = d.lookup("dropDdtVoidFraction");
        const token tok(is);
        const word v(tok.isWord() ? tok.wordToken() : word("?"));
        const bool one = !is.nRemainingTokens();
        if (one && tok.isWord() && yes.found(v))
        {
            dropDdtEps_ = true;
        }
        else if (!(one && tok.isWord() && no.found(v)))
        {
            FatalIOErrorInFunction(d)
                << "Unknown diagnostics dropDdtVoidFraction " << tok << nl
                << nl << "Valid dropDdtVoidFraction entries are :" << nl
                << "6(no yes off on false true)" << exit(FatalIOError);
        }
    }
    if (dropDdtEps_)
    {
        WarningInFunction
            << nl
            << "    DIAGNOSTIC RUN, NOT THE CORRECT EQUATION: "
            << "diagnostics { dropDdtVoidFraction yes; }" << nl
            << "    drops d(voidfraction)/dt from the pressure equation: the "
            << "fluid solves div(phi) = 0" << nl
            << "    instead of SPEC eq. (3), d(eps)/dt + div(eps U) = 0, so "
            << "moving particles do not" << nl
            << "    displace the gas. For testing a hypothesis only; its "
            << "results are not physics." << nl << endl;
    }
}


void Foam::granular::granularCoupling::readFluidProperties()
{
    IOdictionary transport
    (
        IOobject
        (
            "transportProperties",
            mesh_.time().constant(),
            mesh_,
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
            mesh_.time().constant(),
            mesh_,
            IOobject::MUST_READ,
            IOobject::NO_WRITE
        )
    );
    g_ = gField.value();
}


void Foam::granular::granularCoupling::selectForces()
{
    const wordList& names = pairing_.forceModels();
    forces_.setSize(names.size());
    forAll(names, i)
    {
        forces_.set(i, forceModel::New(names[i], dict_, *this));
    }
}


void Foam::granular::granularCoupling::startDEM()
{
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
        restartDir/("liggghts.restart." + mesh_.time().timeName());
    if (restarting() && !isFile(restartFile))
    {
        FatalErrorInFunction
            << "Restarting the fluid at time " << mesh_.time().timeName()
            << " but the DEM restart " << restartFile << " is missing."
            << nl << "    Restart from a time that has one (written at "
            << "every fluid write), or start from 0."
            << exit(FatalError);
    }
    if (restarting())
    {
        clock_.read(restartDir/("couplingTiming." + mesh_.time().timeName()));
    }
    args.push_back("-var"); args.push_back("restart");
    args.push_back(restarting() ? "1" : "0");
    args.push_back("-var"); args.push_back("restartFile");
    args.push_back(restarting() ? std::string(restartFile) : std::string("none"));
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
    clock_.start();
    dem_->file(demInput);
    dem_->enableCoupling();
    clock_.stop(couplingClock::DEM);
}


void Foam::granular::granularCoupling::checkTimeSteps()
{
    // Time steps: the fluid step must be a whole number of DEM steps
    dtDem_ = dem_->timeStep();
    const scalar dtF = mesh_.time().deltaTValue();
    const scalar ratio = dtF/dtDem_;
    demStepsPerFluidStep_ = label(ratio + 0.5);
    if (demStepsPerFluidStep_ < 1 || mag(ratio - demStepsPerFluidStep_) > 1e-6)
    {
        fileName demInput(dict_.get<fileName>("demInput"));
        demInput.expand();
        FatalErrorInFunction
            << "The fluid time step (system/controlDict deltaT = " << dtF
            << ") is not a whole number of DEM time steps (timestep "
            << dtDem_ << " in " << demInput << "): ratio " << ratio << nl
            << "    Choose deltaT = N * " << dtDem_ << " with N >= 1."
            << exit(FatalError);
    }
    if (mesh_.time().controlDict().lookupOrDefault<Switch>("adjustTimeStep", false))
    {
        FatalIOErrorInFunction(mesh_.time().controlDict())
            << "Keyword adjustTimeStep: must be no for a coupled run (the "
            << "DEM step count per fluid step is fixed)" << exit(FatalIOError);
    }
    Info<< "Coupling: modelType " << pairing_.name()
        << ", momentumCoupling " << (implicit_ ? "implicit" : "explicit")
        << ", dragUpdate "
        << (implicit_ && dragFollows_ ? "demStep" : "couplingStep")
        << ", pressureGradientForce "
        << Switch(pairing_.has("pressureGradient"))
        << ", buoyancy " << Switch(pairing_.has("buoyancy")) << nl
        << "Coupling: continuity "
        << (dropDdtEps_
            ? "div(phi) = 0 (DIAGNOSTIC dropDdtVoidFraction: d(eps)/dt "
              "dropped, not SPEC eq. 3)"
            : "d(eps)/dt + div(phi) = 0 (SPEC eq. 3)") << nl
        << "Coupling: forceModels (";
    forAll(forces_, i)
    {
        Info<< (i ? " " : "") << forces_[i].name();
    }
    Info<< "), fluid " << pairing_.fluidForm() << nl
        << "Coupling: DEM dt " << dtDem_ << " s, fluid dt " << dtF
        << " s, " << demStepsPerFluidStep_ << " DEM steps per fluid step, "
        << dem_->nGlobal() << " particles" << endl;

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
}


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


void Foam::granular::granularCoupling::initialPorosity()
{
    // Starting from eps = 1 would put a spurious d(eps)/dt into the first
    // continuity equation
    if (!restarting())
    {
        locateParticles(mesh_.time().value());
        voidFraction_->update(here_, exchange_, eps_, epsP_);
        eps_.oldTime() == eps_;
    }
}


void Foam::granular::granularCoupling::openBudget()
{
    // The per-step momentum budget costs a global sum and a line of output
    // every coupling step: written only when asked for (the validations)
    budget_ = dict_.lookupOrDefault<Switch>("momentumBudget", false);
    voidFraction_->tallyVolumes(budget_);
    if (budget_ && Pstream::master())
    {
        mkDir("postProcessing/coupling");
        budgetFile_.reset
        (
            new OFstream
            (
                "postProcessing/coupling/momentum_" + mesh_.time().timeName()
              + ".dat"
            )
        );
        budgetFile_().precision(16);
        budgetFile_()
            << "# time Ffluid(3) Fparticles(3) Pfluid(3) Pparticles(3)"
            << " nParticles nClippedCells Jpending(3)"
            << " VsDeposited Vparticles" << nl
            << "# Fparticles: coupling force of the last DEM step;"
            << " Jpending: drag impulse the fluid owes the next step;"
            << " VsDeposited: solid volume the void-fraction model put in"
            << " the cells (before minVoidFraction clips it), Vparticles:"
            << " the particles' volume, at the step's update" << nl;
    }
}


// * * * * * * * * * * * * * * * Coupling step * * * * * * * * * * * * * * //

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
    double** drag = dem_->cfdDrag();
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
        local_.pending[i] =
            drag
          ? vector
            (
                drag[i][4] - drag[i][7],
                drag[i][5] - drag[i][8],
                drag[i][6] - drag[i][9]
            )
          : vector::zero;
        local_.owned[i] = true;
    }
}


void Foam::granular::granularCoupling::locateParticles(const scalar t)
{
    // outsideMesh remove: the first pass lists the particles no rank
    // located, which are deleted; the second locates the others again
    // (their indices changed), and now every one must be found
    const bool remove = guards_.removeOutside();
    for (label pass = 0; pass < 2; ++pass)
    {
        gatherLocal();
        scalar rMax = local_.size() ? max(local_.r) : 0;
        reduce(rMax, maxOp<scalar>());
        exchange_.distribute
        (
            local_, voidFraction_->halo(rMax), here_, !remove || pass > 0
        );
        double* hint = dem_->cfdCell();
        const labelList& nh = exchange_.newHints();
        forAll(nh, i) hint[i] = nh[i];
        if (!remove || pass > 0)
        {
            return;
        }
        if (guards_.remove(*dem_, exchange_.unlocated(), t) == 0)
        {
            return;
        }
    }
}


void Foam::granular::granularCoupling::checkFluid
(
    volVectorField& U,
    volScalarField& p,
    surfaceScalarField& phi
)
{
    guards_.checkFluid(eps_, U, p, phi);
}


void Foam::granular::granularCoupling::update(const volVectorField& U)
{
    const Time& rt = mesh_.time();
    clock_.start();
    guards_.checkDEM(*dem_);
    // the particles are at the step's start, t^n
    locateParticles(rt.value() - rt.deltaTValue());
    clock_.stop(couplingClock::LOCATE);

    nClipped_ = voidFraction_->update(here_, exchange_, eps_, epsP_);
    clock_.stop(couplingClock::VOIDFRACTION);

    // The forces' reaction on the fluid, with the fluid at t^n
    scalarField& K = Ksl_.primitiveFieldRef();
    vectorField& S = fExpl_.primitiveFieldRef();
    K = 0;
    S = Zero;
    forAll(forces_, i)
    {
        forces_[i].setReaction(U, K, S);
    }
    // The drag impulse the fluid still owes from the last step's DEM
    // steps, through the porosity model's shares (every copy deposits its
    // cells' shares)
    const scalarField& V = mesh_.V().field();
    const scalar dt = rt.deltaTValue();
    Fpending_ = Zero;
    forAll(here_.x, k)
    {
        const vector& J = here_.pending[k];
        if (here_.owned[k])
        {
            Fpending_ += J/dt;
        }
        if (J == vector::zero)
        {
            continue;
        }
        for (label i = voidFraction_->shareBegin(k); i < voidFraction_->shareEnd(k); ++i)
        {
            const label c = voidFraction_->shareCell(i);
            S[c] += voidFraction_->shareWeight(i)*J/(dt*rho_*V[c]);
        }
    }
    reduce(Fpending_, sumOp<vector>());
    Ksl_.correctBoundaryConditions();
    fExpl_.correctBoundaryConditions();
    clock_.stop(couplingClock::FORCES);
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
    clock_.start();
    const vectorField& Uc = U.primitiveField();
    const scalarField& V = mesh_.V().field();

    // Particle forces from the final fluid velocity, in the list's order.
    // Held forces go to the DEM as they are; a force that follows the
    // particle goes as its beta and u_p, re-evaluated on each DEM step,
    // with the impulse beta (u_p - v^n) dt the fluid took for it. The
    // fluid received exactly minus the exchanged forces (the drag) through
    // Ksl/fExpl evaluated at that U.
    const label n = here_.size();
    const scalar dt = mesh_.time().deltaTValue();
    const label width = 10;  // held force(3), beta, u_p(3), promised(3)
    rowsHere_.setSize(width*n);
    rowsHere_ = 0;
    vector Fexchanged(Zero);
    vectorField fk;
    scalarField beta;
    vectorField Up;
    forAll(forces_, i)
    {
        forces_[i].force(U, p, fk);
        const bool exchanged = forces_[i].exchanged();
        const bool follows = forces_[i].followsParticle();
        if (follows)
        {
            forces_[i].linearisation(beta, Up);
        }
        forAll(here_.x, k)
        {
            if (!here_.owned[k])
            {
                continue;
            }
            scalar* row = &rowsHere_[width*k];
            if (exchanged)
            {
                Fexchanged += fk[k];
            }
            if (!follows)
            {
                for (direction d = 0; d < 3; ++d) row[d] += fk[k][d];
                continue;
            }
            // one force that follows the particle: the DEM has one slot
            if (row[3] != 0)
            {
                FatalErrorInFunction
                    << "forceModels: more than one force follows the "
                    << "particle (" << forces_[i].name() << "); set "
                    << "dragUpdate couplingStep" << exit(FatalError);
            }
            row[3] = beta[k];
            for (direction d = 0; d < 3; ++d)
            {
                row[4 + d] = Up[k][d];
                row[7 + d] = fk[k][d]*dt;
            }
        }
    }
    clock_.stop(couplingClock::FORCES);

    exchange_.returnRows(here_, rowsHere_, width, rowsLocal_);
    double** fc = dem_->cfdForce();
    double** dr = dem_->cfdDrag();
    const label nLocal = dem_->nLocal();
    for (label i = 0; i < nLocal; ++i)
    {
        const scalar* row = &rowsLocal_[width*i];
        for (direction d = 0; d < 3; ++d)
        {
            fc[i][d] = row[d];
        }
        dr[i][0] = row[3];
        for (direction d = 0; d < 6; ++d)
        {
            dr[i][1 + d] = row[4 + d];
        }
        dr[i][7] = dr[i][8] = dr[i][9] = 0;
    }
    if (dragFollows_ && implicit_)
    {
        // SPEC eq. (1) on each DEM step by forward Euler: beyond
        // beta dt/m = 1 the particle overshoots the gas velocity
        const scalar relax = dem_->maxDragRelaxation();
        maxRelaxation_ = max(maxRelaxation_, relax);
        if (relax > 1)
        {
            FatalErrorInFunction
                << "dragUpdate demStep: the drag relaxes a particle at "
                << "beta dt/m = " << relax << " per DEM step (> 1: the "
                << "explicit update overshoots the gas velocity)." << nl
                << "    Reduce the DEM timestep by " << relax << " or more, "
                << "or set dragUpdate couplingStep "
                << "(constant/couplingProperties)." << exit(FatalError);
        }
    }
    clock_.stop(couplingClock::EXCHANGE);

    // Budget: fluid reaction of the exchanged part, summed over cells,
    // less the pending impulse of the last step it also carried
    vector Ffluid(Zero);
    forAll(Uc, c)
    {
        Ffluid += rho_*V[c]*(-Ksl_[c]*Uc[c] + fExpl_[c]);
    }
    reduce(Ffluid, sumOp<vector>());
    reduce(Fexchanged, sumOp<vector>());
    const scalar scale = max(mag(Fexchanged), VSMALL);
    maxForceMismatch_ = max
    (
        maxForceMismatch_,
        mag(Ffluid - Fpending_ + Fexchanged)/scale
    );

    // DEM to the new fluid time
    dem_->run(demStepsPerFluidStep_);
    clock_.stop(couplingClock::DEM);
    clock_.countStep();

    if (budget_)
    {
        vector Pf(Zero);
        const scalarField& e = eps_.primitiveField();
        forAll(Uc, c) Pf += rho_*e[c]*V[c]*Uc[c];
        reduce(Pf, sumOp<vector>());
        const vector Pp = particleMomentum();
        // the force of the last DEM step, which starts the next step's
        // first half-kick
        double f[3], j[3];
        dem_->lastCouplingForce(f);
        dem_->pendingImpulse(j);
        if (budgetFile_.valid())
        {
            budgetFile_()
                << mesh_.time().value() << ' '
                << Ffluid.x() << ' ' << Ffluid.y() << ' ' << Ffluid.z() << ' '
                << f[0] << ' ' << f[1] << ' ' << f[2] << ' '
                << Pf.x() << ' ' << Pf.y() << ' ' << Pf.z() << ' '
                << Pp.x() << ' ' << Pp.y() << ' ' << Pp.z() << ' '
                << dem_->nGlobal() << ' ' << nClipped_ << ' '
                << j[0] << ' ' << j[1] << ' ' << j[2] << ' '
                << voidFraction_->depositedVolume() << ' '
                << voidFraction_->particleVolume() << nl;
        }
    }
}


void Foam::granular::granularCoupling::write() const
{
    if (Pstream::master()) mkDir("DEM/restart");
    const fileName dir("DEM/restart");
    const word tn(mesh_.time().timeName());
    dem_->writeRestart(dir/("liggghts.restart." + tn));
    clock_.write(dir/("couplingTiming." + tn));
}


void Foam::granular::granularCoupling::report() const
{
    clock_.report();
    // Peak resident memory of each rank (VmHWM of /proc/self/status), for
    // the benchmarks' memory figures
    scalar hwm = 0;
    {
        IFstream is("/proc/self/status");
        string line;
        while (is.good() && is.getLine(line))
        {
            if (line.compare(0, 6, "VmHWM:") == 0)
            {
                hwm = std::atof(line.c_str() + 6)/1024.0;
            }
        }
    }
    scalar hwmMax = hwm, hwmSum = hwm;
    reduce(hwmMax, maxOp<scalar>());
    reduce(hwmSum, sumOp<scalar>());
    Info<< "Coupling: peak memory " << hwmMax << " MB (largest rank), "
        << hwmSum << " MB (all " << Pstream::nProcs() << " ranks)" << endl;
    Info<< "Coupling: max relative mismatch fluid/particle drag force "
        << maxForceMismatch_ << endl;
    if (Pstream::parRun())
    {
        // beside couple/cfd's arrays as CFDEMcoupling's standard exchange
        // fills them: radius, x and v pulled, the drag pushed, 10 numbers
        // a particle (measured: liggghts-plugins/bench/coupleCfdTraffic.sh)
        exchange_.reportTraffic(10);
    }
    if (implicit_ && dragFollows_)
    {
        Info<< "Coupling: drag re-evaluated every DEM step, largest "
            << "beta dt_DEM/m " << maxRelaxation_ << " (limit 1)" << endl;
    }
    guards_.report();
    if (dropDdtEps_)
    {
        Info<< "Coupling: DIAGNOSTIC run (dropDdtVoidFraction yes): the "
            << "continuity equation lacked d(eps)/dt; not the correct "
            << "equation" << endl;
    }
}


void Foam::granular::granularCoupling::printDEM(const bool on)
{
    dem_->quiet(!on);
}

#include "dragForce.H"
#include "granularCoupling.H"
#include "addToRunTimeSelectionTable.H"

namespace Foam
{
namespace granular
{
namespace forceModels
{
defineTypeNameAndDebug(dragForce, 0);
addToRunTimeSelectionTable(forceModel, dragForce, dictionary);
}
}
}


Foam::granular::forceModels::dragForce::dragForce
(
    const word& name,
    const dictionary& coeffs,
    const granularCoupling& coupling
)
:
    forceModel(name, coeffs, coupling),
    drag_(dragModel::New(coeffs)),
    checked_(false)
{}


void Foam::granular::forceModels::dragForce::setReaction
(
    const volVectorField& U,
    scalarField& K,
    vectorField& S
)
{
    const granularParcels& here = coupling_.parcels();
    const scalarField& epsP = coupling_.epsP();
    const voidFractionModel& vf = coupling_.voidFraction();
    const particleExchange& exchange = coupling_.exchange();
    const bool implicit = coupling_.implicit();
    const scalar rho = coupling_.rho();
    const scalar mu = rho*coupling_.nu();
    const vectorField& Uc = U.primitiveField();
    const scalarField& V = coupling_.mesh().V().field();
    beta_.setSize(here.size());
    fDragOld_.setSize(here.size(), Zero);

    // The owner computes the coefficient with the fluid velocity over all
    // of the particle's shares; every copy (halo copies of a spreading
    // model too) deposits its shares in this rank's cells
    vectorField Up;
    vf.readThroughShares(here, exchange, Uc, Up);
    forAll(here.x, k)
    {
        beta_[k] = 0;
        if (!here.owned[k])
        {
            continue;
        }
        const vector slip = Up[k] - here.v[k];
        scalar b = drag_->beta(here.r[k], epsP[k], mag(slip), rho, mu);
        if (!coupling_.pairing().pureDrag())
        {
            // SPEC eq. (6): the total fluid force of pairings B and
            // studyLiteral
            b /= epsP[k];
        }
        beta_[k] = b;
        if (!implicit)
        {
            fDragOld_[k] = b*slip;
        }
    }
    if (vf.spreadsDrag())
    {
        exchange.sumOverCopies(here, beta_);
    }

    forAll(here.x, k)
    {
        const scalar b = beta_[k];
        for (label i = vf.shareBegin(k); i < vf.shareEnd(k); ++i)
        {
            // (w b) first: a single share of weight 1 gives the own-cell
            // figures bit for bit
            const label c = vf.shareCell(i);
            const scalar bw = vf.shareWeight(i)*b;
            if (implicit)
            {
                K[c] += bw/(rho*V[c]);
                S[c] += bw*here.v[k]/(rho*V[c]);
            }
            else
            {
                S[c] -= bw*(Up[k] - here.v[k])/(rho*V[c]);
            }
        }
    }
    if (!implicit && !checked_)
    {
        checkExplicitStep();
    }
    checked_ = true;
}


void Foam::granular::forceModels::dragForce::checkExplicitStep() const
{
    // Explicit coupling advances the gas's relaxation towards the particles,
    // du/dt = -(K/eps)(u - v) with K = sum(beta)/(rho V), by forward Euler:
    // linearly stable for dt K/eps < 2, but beyond 1 the update overshoots
    // the particles' velocity, and with the drag growing with slip that
    // diverges: the vertical pipe at dt K/eps = 1.96 tripped the Courant
    // guard within 8 steps. Refused beyond 1, warned beyond 0.5; checked on
    // the first coupling step, where a packed bed at rest meets the inlet
    // gas (the largest slip of the run).
    const fvMesh& mesh = coupling_.mesh();
    const scalarField& V = mesh.V().field();
    const scalar rho = coupling_.rho();
    const granularParcels& here = coupling_.parcels();
    const voidFractionModel& vf = coupling_.voidFraction();
    const volScalarField& eps = coupling_.voidfraction();
    scalarField K(V.size(), Zero);
    forAll(here.x, k)
    {
        for (label i = vf.shareBegin(k); i < vf.shareEnd(k); ++i)
        {
            const label c = vf.shareCell(i);
            K[c] += vf.shareWeight(i)*beta_[k]/(rho*V[c]);
        }
    }
    scalar rate = 0;
    forAll(K, c)
    {
        rate = max(rate, K[c]/max(eps[c], SMALL));
    }
    reduce(rate, maxOp<scalar>());
    if (rate <= 0)
    {
        return;
    }
    const scalar dt = mesh.time().deltaTValue();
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


void Foam::granular::forceModels::dragForce::force
(
    const volVectorField& U,
    const volScalarField&,
    vectorField& f
) const
{
    // The fluid received exactly minus this through Ksl/fParticles
    // evaluated at the final U
    const granularParcels& here = coupling_.parcels();
    vectorField& Up = Up_;
    coupling_.voidFraction().readThroughShares
    (
        here, coupling_.exchange(), U.primitiveField(), Up
    );
    const bool implicit = coupling_.implicit();
    f.setSize(here.size());
    forAll(here.x, k)
    {
        if (!here.owned[k])
        {
            f[k] = Zero;
            continue;
        }
        // Explicit coupling holds the force that entered the fluid source
        f[k] = implicit ? beta_[k]*(Up[k] - here.v[k]) : fDragOld_[k];
    }
}


bool Foam::granular::forceModels::dragForce::followsParticle() const
{
    return coupling_.implicit() && coupling_.dragFollowsParticle();
}


void Foam::granular::forceModels::dragForce::linearisation
(
    scalarField& beta,
    vectorField& Up
) const
{
    beta = beta_;
    Up = Up_;
}

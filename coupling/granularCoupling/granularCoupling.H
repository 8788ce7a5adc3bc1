/*---------------------------------------------------------------------------*\
Class
    Foam::granular::granularCoupling

Description
    Couples a LIGGGHTS instance, running inside the solver's processes on
    the same MPI communicator, to the porosity-weighted fluid equations
    (SPEC eqs. (3)-(5)). Per fluid step:
      update(U):  particle data DEM -> CFD at t^n, porosity, the forces'
                  reaction on the fluid (implicit/explicit momentum source);
      (fluid solve to t^{n+1})
      evolve(U,p): particle forces from the final U^{n+1}, CFD -> DEM, then
                  N DEM steps to t^{n+1} with the forces held.
    Both phases thus receive the same impulse over the same interval, so
    fluid + particle momentum changes only by external forces. With
    dragUpdate demStep (the default) the DEM re-evaluates the drag
    beta (u^{n+1} - v) on each of its steps; the fluid, which took
    beta (u^{n+1} - v^n), gets the difference to the impulse the particles
    actually received as an explicit source over the next fluid step
    (the budget counts it as pending until then).

    Entries (constant/couplingProperties):
        momentumCoupling  implicit;     // explicit
        dragUpdate        demStep;      // couplingStep: drag held
        diagnostics                     // deliberately wrong equations,
        {                               // to test hypotheses; never physics
            dropDdtVoidFraction no;     // yes: continuity div(phi) = 0
        }                               // without d(eps)/dt (a warning)

    The parts:
      couplingPairing  modelType / forceModels: the particle forces and the
                       fluid's pressure form (SPEC section 3);
      forceModel       the list of particle forces (drag, pressureGradient,
                       buoyancy), run-time selected;
      couplingGuards   run-time guards and the policy for a particle
                       outside the mesh (outsideMesh stop | remove);
      couplingClock    the stage timing report.
\*---------------------------------------------------------------------------*/

#ifndef granularCoupling_H
#define granularCoupling_H

#include "fvCFD.H"
#include "IOdictionary.H"
#include "couplingPairing.H"
#include "forceModel.H"
#include "voidFractionModel.H"
#include "particleExchange.H"
#include "couplingGuards.H"
#include "couplingClock.H"
#include "OFstream.H"
#include "PtrList.H"
#include <memory>

namespace gfCoupling
{
class demEngine;
}

namespace Foam
{
namespace granular
{

class granularCoupling
{
    const fvMesh& mesh_;
    IOdictionary dict_;

    couplingClock clock_;

    //- The force list and the fluid form
    couplingPairing pairing_;
    bool implicit_;
    bool dragFollows_;
    //- diagnostics { dropDdtVoidFraction yes; }: the pressure equation
    //  without d(eps)/dt (not SPEC eq. 3; the gas is not displaced)
    bool dropDdtEps_;
    scalar rho_;
    scalar nu_;
    vector g_;

    std::unique_ptr<gfCoupling::demEngine> dem_;
    label demStepsPerFluidStep_;
    scalar dtDem_;

    autoPtr<voidFractionModel> voidFraction_;
    particleExchange exchange_;
    PtrList<forceModel> forces_;
    couplingGuards guards_;

    volScalarField& eps_;
    volScalarField Ksl_;          // implicit coefficient [1/s] (kinematic)
    volVectorField fExpl_;        // explicit source [m/s2] (kinematic)

    granularParcels local_;       // this rank's DEM particles
    granularParcels here_;        // parcels this fluid rank works on
    scalarField epsP_;
    scalarField rowsHere_;
    scalarField rowsLocal_;

    //- The pending impulse given to the fluid this step [N]
    vector Fpending_;

    // Diagnostics
    scalar maxForceMismatch_;
    scalar maxRelaxation_;        // largest beta dt_DEM / m of the run
    label nClipped_;
    autoPtr<OFstream> budgetFile_;
    bool budget_;


    // Constructor steps

        //- momentumCoupling implicit | explicit, dragUpdate demStep |
        //  couplingStep
        void readMomentumCoupling();

        //- diagnostics { dropDdtVoidFraction no; }: unknown entries and
        //  values refused with the valid ones; on, a warning that the run
        //  does not solve SPEC eq. (3)
        void readDiagnostics();

        //- rho, nu (constant/transportProperties), g (constant/g)
        void readFluidProperties();

        //- The forceModels of the pairing, in the list's order
        void selectForces();

        //- LIGGGHTS in this process on the input demInput (a restarted
        //  run reads its restart and the earlier segments' timing)
        void startDEM();

        //- The fluid step a whole number of DEM steps, no adjustTimeStep,
        //  the DEM step within the contact time's limit
        void checkTimeSteps();

        //- The DEM box inside the mesh
        void checkDomain() const;

        //- A fresh start takes the initial particles' porosity as the
        //  old-time value too
        void initialPorosity();

        //- momentumBudget yes: the per-step budget file
        void openBudget();


    // Coupling step parts

        void gatherLocal();

        //- Gather, distribute and locate; stores each particle's cell
        //  hint. With outsideMesh remove the particles that no rank
        //  located are deleted (listed at the state's time t) and the
        //  others located again.
        void locateParticles(const scalar t);

        //- A run that starts after t = 0 continues an earlier one
        //  (OpenFOAM's timeIndex comes from the time directory, so it
        //  cannot tell)
        bool restarting() const { return mesh_.time().value() > 0; }


public:
    granularCoupling(const fvMesh& mesh, volScalarField& eps);
    ~granularCoupling();

    //- Fluid-side switches for the solver: the pairing's pressure form
    bool epsGradP() const { return pairing_.epsGradP(); }
    bool fluidGravity() const { return pairing_.fluidGravity(); }
    //- The continuity equation keeps d(eps)/dt (false only for the
    //  diagnostic dropDdtVoidFraction yes)
    bool ddtVoidFraction() const { return !dropDdtEps_; }
    const vector& g() const { return g_; }
    scalar rho() const { return rho_; }
    scalar nu() const { return nu_; }

    //- What the force models see of the current step
    const fvMesh& mesh() const { return mesh_; }
    const couplingPairing& pairing() const { return pairing_; }
    bool implicit() const { return implicit_; }
    bool dragFollowsParticle() const { return dragFollows_; }
    const granularParcels& parcels() const { return here_; }
    const scalarField& epsP() const { return epsP_; }
    const volScalarField& voidfraction() const { return eps_; }
    const voidFractionModel& voidFraction() const { return voidFraction_(); }
    const particleExchange& exchange() const { return exchange_; }

    //- DEM -> CFD at the start of a fluid step
    void update(const volVectorField& U);

    //- Momentum source for the fluid equation (kinematic)
    tmp<fvVectorMatrix> momentumSource(volVectorField& U) const;

    //- Fluid time derivative start: mark the fluid solve timer
    void startFluid() { clock_.start(); }
    void endFluid() { clock_.stop(couplingClock::FLUID); }

    //- After the fluid solve: finite fields and Courant number below
    //  maxCourant; on a trip the fields go back to the step's start
    void checkFluid
    (
        volVectorField& U,
        volScalarField& p,
        surfaceScalarField& phi
    );

    //- CFD -> DEM and DEM advance to the new fluid time
    void evolve(const volVectorField& U, const volScalarField& p);

    //- Write DEM restart alongside the fluid time directory
    void write() const;

    //- Momentum of the particles (all ranks)
    vector particleMomentum() const;

    //- Print the stage timing split, the drag mismatch and the guards'
    //  maxima
    void report() const;

    //- The DEM's screen output (each run's thermo lines and loop time) on
    //  or off from now on; its warnings and errors are always printed
    void printDEM(const bool on);

    const volScalarField& Ksl() const { return Ksl_; }
    const volVectorField& fExpl() const { return fExpl_; }
    label demStepsPerFluidStep() const { return demStepsPerFluidStep_; }
    scalar maxForceMismatch() const { return maxForceMismatch_; }
};

} // End namespace granular
} // End namespace Foam

#endif

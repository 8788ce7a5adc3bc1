#!/bin/bash
# The speed/accuracy study (results and choices:
# tutorials/tradeStudy/README.md): every numerical setting of tutorials/tools/trade_study.py
# on the vertical conveying scene (SPEC 7 A, alpha 0.16, 14 m/s, 5 s of gas
# flow after the 0.5 s settling), and the coupling interval and void
# fraction on the settling sphere and the fluidized bed. Each stage writes
# trade_<setting>.{csv,md,png} into its run directory; 'post' copies the
# tables and plots into results/ next to this script. 'figures' rebuilds
# every table and plot of results/ from the archived points
# (results/points/) alone, without any run directory (figures.py).
#
# Usage: runTradeStudy.sh [-j N] [-d RUNDIR] [stage ...]
#   stages: demStep stiffness demPerFluid courant voidFraction coupling
#           cellSize settling fluidizedBed fluidizedBedA defaults backward
#           exactShares dragUpdate dragUpdateSeed1 fluidCheap
#           fluidCheapSeed1 pooled post figures
#           (default: all but figures)
#   RUNDIR (default $GF_RUNS/trade or ../../../runs/trade). Every stage
#   resumes: finished runs are kept (also in results/points/, so a new run
#   directory does not redo them), an interrupted run continues from its
#   last write.
cd "${0%/*}" || exit 1
export GF_ROOT="${GF_ROOT:-$(cd ../.. && pwd)}"
. "$GF_ROOT/etc/bashrc"
. "$GF_ROOT/etc/caseFunctions"
gfStudyOptions "${GF_RUNS:-$(cd ../../.. && pwd)/runs}/trade" "$@" ||
    { echo "usage: $0 [-j N] [-d RUNDIR] [stage ...]" >&2; exit 2; }
all="demStep stiffness demPerFluid courant voidFraction coupling cellSize settling fluidizedBed fluidizedBedA defaults backward exactShares dragUpdate dragUpdateSeed1 fluidCheap fluidCheapSeed1 pooled post"
stages="${gfArgs[*]:-$all}"
# every finished run's cost and metrics are kept in results/points/<stage>/
# (committed), so a stage interrupted by the end of a machine's session is
# finished elsewhere without re-running what it had done
here=$PWD
trade() {
    local rd="" prev="" a
    for a in "$@"; do
        [ "$prev" = --run-dir ] && rd=$a
        prev=$a
    done
    "$GF_PYTHON" "$GF_ROOT/tutorials/tools/trade_study.py" -j "$gfJobs" \
        --archive "$here/results/points/$(basename "$rd")" "$@"
}
V="--template $GF_ROOT/tutorials/pneumaticConveying/verticalPipe --scene conveying"
# The conveying stages ran about the cases' settings before this study
# changed them (coupling step 1e-4 s = 20 DEM steps of 5e-6 s, the
# neighbourhood void fraction): pinned, so that every stage varies one
# setting about the same point and the archived points stay valid
B="--set nParticles=1000 --set Ugas=14 --set endTime=5 --set dtFluid=1e-4 --set nDem=20
   --set constant/couplingProperties:shares=sampled --set ddtScheme=Euler"
NB="--set constant/couplingProperties:voidFractionModel=neighbourhood"
# The stages of issue 17 run about the cases' defaults since then: divided
# void fraction with exact shares, coupling step 5e-5 s = 10 DEM steps,
# and the drag re-evaluated on every DEM step (dragUpdate demStep)
D="--set nParticles=1000 --set Ugas=14 --set endTime=5 --set dtFluid=5e-5 --set nDem=10
   --set ddtScheme=Euler --set dragUpdate=demStep"
# the cheaper pressure solve measured against the default one
CHEAP="--set pTolerance=1e-6 --set pSmoother=GaussSeidel"
for s in $stages; do
    case $s in
    demStep) trade $V $B $NB --run-dir "$gfRuns/demStep" --setting demStep --values 5,10,20,50,100,200 ;;
    stiffness) trade $V $B $NB --run-dir "$gfRuns/stiffness" --setting stiffness --values 1e3,5e3,1e4,1e5 ;;
    demPerFluid)
        # at the case's DEM step (5e-6 s) these are fluid Courant numbers
        # 0.035, 0.0875, 0.175, 0.35 (the default), 0.7: the table notes them
        trade $V $B $NB --run-dir "$gfRuns/demPerFluid" --setting demPerFluid --values 2,5,10,20,40 ;;
    courant)
        # With the DEM step held, the fluid step fixes both the Courant number
        # and the DEM steps per fluid step: one axis, measured by the
        # demPerFluid stage (its table gives Co of every point). A Courant
        # study at another DEM step: trade_study.py --setting courant.
        echo "runTradeStudy.sh: courant: the demPerFluid stage's runs (Co 0.035-0.7 at dt_DEM 5e-6 s)" ;;
    voidFraction)
        trade $V $B --run-dir "$gfRuns/voidFraction" --setting voidFraction \
            --values centre,neighbourhood,divided ;;
    coupling) trade $V $B $NB --run-dir "$gfRuns/coupling" --setting coupling --values implicit,explicit ;;
    cellSize)
        # 2 mm cells (0.7 d) are refused by the run-time Courant guard 1.5 ms
        # into the gas flow (Co 5.3; at 5e-5 s the gas still jets at 80-90
        # m/s between cells of porosity 0.3 and 0.54): the reference is 4 mm
        trade $V $B $NB --run-dir "$gfRuns/cellSize" --setting cellSize --values 2,4,8 \
            --reference 4 ;;
    settling)
        trade --template "$GF_ROOT/tutorials/validation/settlingSphere" --scene settling \
            --params-file caseParameters.air --command "./Allrun air" \
            --run-dir "$gfRuns/settling_air_demPerFluid" --setting demPerFluid --values 1,2,5,10,20,50 ;;
    fluidizedBed)
        trade --template "$GF_ROOT/tutorials/validation/fluidizedBed" --scene fluidizedBed \
            --command "./Allrun B:no:0.03" --run-dir "$gfRuns/fluidizedBed_demPerFluid" \
            --setting demPerFluid --values 5,10,20,40 ;;
    fluidizedBedA)
        # pairing A at 0.04 m/s: the validation point that missed its 3 %
        # at the case's 20 DEM steps per fluid step
        trade --template "$GF_ROOT/tutorials/validation/fluidizedBed" --scene fluidizedBed \
            --command "./Allrun A:yes:0.04" --run-dir "$gfRuns/fluidizedBedA_demPerFluid" \
            --setting demPerFluid --values 5,10,20,40 ;;
    defaults)
        # the settings chosen by the stages above, together: the divided
        # void fraction (the reference of the void-fraction stage) at the
        # coupling steps that were within the limits with the neighbourhood
        # model (2.5e-5 and 5e-5 s, 5 and 10 DEM steps of 5e-6 s), against
        # the finest coupling step (1e-5 s) with the same model; the DEM
        # step, stiffness and cells stay the case's
        trade $V $B --set constant/couplingProperties:voidFractionModel=divided \
            --run-dir "$gfRuns/defaults" --setting demPerFluid --values 2,5,10 ;;
    backward)
        # the defaults stage with the second-order backward time scheme:
        # upwind convection with Euler time steps diffuses like a viscosity
        # u dx/2 (1 + Co), so Euler's Q moves with the coupling step through
        # Co; backward drops the Co part to second order
        trade $V $B --set constant/couplingProperties:voidFractionModel=divided \
            --set ddtScheme=backward \
            --run-dir "$gfRuns/backward" --setting demPerFluid --values 2,5,10,20 ;;
    exactShares)
        # the defaults stage with exact shares (each sphere's volume inside
        # its box cells) instead of 32 sampled points
        trade $V $B --set constant/couplingProperties:voidFractionModel=divided \
            --set constant/couplingProperties:shares=exact \
            --run-dir "$gfRuns/exactShares" --setting demPerFluid --values 2,10,20 ;;
    dragUpdate)
        # the drag that follows the particle within a coupling step: the
        # coupling step from 5e-5 to 3e-4 s (10 to 60 DEM steps of 5e-6 s;
        # Co 0.18 to 1.05 at 14 m/s). 5e-4 s is refused by the Courant guard
        # in the first step (Co 5.8 where the gas jets through the lattice)
        trade $V $D --run-dir "$gfRuns/dragUpdate" --setting demPerFluid --values 40,60,10,20 ;;
    dragUpdateSeed1)
        # replicates of the candidate steps (2e-4, 3e-4 s) for the pooled means
        trade $V $D --set seed="${s#dragUpdateSeed}" --run-dir "$gfRuns/$s" \
            --setting demPerFluid --values 40,60 --reference 40 ;;
    fluidCheap|fluidCheapSeed1)
        # the cheaper pressure solve (final tolerance 1e-6 instead of 1e-7,
        # Gauss-Seidel instead of DIC smoothing) at 5e-5 s (the default) and
        # the candidate steps 2e-4 and 3e-4 s
        seed=0; vals=40,60,10; [ "$s" = fluidCheapSeed1 ] && seed=1 && vals=10
        trade $V $D $CHEAP --set seed=$seed --run-dir "$gfRuns/$s" \
            --setting demPerFluid --values $vals --reference 10 ;;
    pooled)
        # every run at 1e-5 / 5e-5 / 1e-4 s (both share methods, replicate
        # seeds) on per-step means: results/coupling_step_pooled.{csv,md}
        "$GF_PYTHON" "$here/pooledSteps.py" "$(dirname "$gfRuns")" ;;
    figures)
        # from results/points/ alone: every stage's table and plot, the
        # pooled coupling-step table; figures.py --help
        "$GF_PYTHON" "$here/figures.py" --results "$here/results" || exit 1 ;;
    post)
        mkdir -p results
        for f in "$gfRuns"/*/trade_*.{csv,md,png}; do
            [ -f "$f" ] && cp "$f" "results/$(basename "$(dirname "$f")")_$(basename "$f")"
        done
        ls results ;;
    *)
        echo "runTradeStudy.sh: unknown stage '$s' (allowed: $all figures)" >&2
        exit 2 ;;
    esac
done

#!/bin/bash
# The conveying study of SPEC 7 A/B at the study's conditions (issue 19):
# restitution 0.1 converted per contact pair, a seeded random packing
# settled for 0.5 s (vertical: on a temporary floor removed at gas start;
# horizontal: a heap on the bottom wall), rolling friction against the
# particle's own rotation, the trade study's defaults (coupling step 5e-5 s,
# 10 DEM steps, divided void fraction, drag per DEM step). Phase diagrams
# (alpha x gas velocity, vertical and horizontal), the hysteresis as two
# one-way runs plus a steady 15 m/s point, the sensitivity to friction
# (both pairs, and each pair alone at 0.8) and to restitution, and the
# continuity diagnostic (d(eps)/dt dropped) at the base point and over the
# friction sweep; then the tables and plots in results/ (next to this
# script). The e = 0.9 lattice-start study that came before is kept as it
# was in results/e0.9-lattice/ (made by runStudy.sh of commit 4bd1a71).
#
# Usage: runStudy.sh [-j N] [-d RUNDIR] [stage ...]
#   stages: vertical friction frictionParticle frictionWall restitution
#           hysteresisUp hysteresisDown steady15 horizontal diagnostic
#           timestep post figures
#   (default: all but timestep and figures, in that order). figures rebuilds
#   the tables and plots of results/ from the committed tables in results/
#   alone, no run directory (collectStudy.py --from-results; what it cannot
#   rebuild: results/README.md). timestep reruns the base point with a DEM
#   step of t_c/113 (nDem 50 at 5e-5 s) against the cases' t_c/22.6. Every
#   stage resumes: points already done are skipped, an interrupted point
#   restarts from its last write.
#   RUNDIR (default $GF_RUNS or ../../../runs/study-e0.1) holds the cases,
#   outside the repository; points already collected into results/ are not
#   run again (delete their rows to rerun them); about 15 min of one core
#   per 10 s point of 1000 particles (README, speed).
cd "${0%/*}" || exit 1
here=$PWD
export GF_ROOT="${GF_ROOT:-$(cd ../.. && pwd)}"
. "$GF_ROOT/etc/bashrc"
. "$GF_ROOT/etc/caseFunctions"
gfStudyOptions "${GF_RUNS:-$(cd ../../.. && pwd)/runs/study-e0.1}" "$@" ||
    { echo "usage: $0 [-j N] [-d RUNDIR] [stage ...]" >&2; exit 2; }
jobs=$gfJobs; runs=$gfRuns; set -- "${gfArgs[@]}"
stages="${*:-vertical friction frictionParticle frictionWall restitution hysteresisUp hysteresisDown steady15 horizontal diagnostic post}"
mkdir -p results
case " $stages " in
    " figures ") ;;  # no run directory needed
    *) mkdir -p "$runs" ;;
esac
tools="$GF_ROOT/tutorials/tools"
# points already in results/<stage>_sweep.csv (collected from an earlier run
# directory, possibly on another machine) are not run again
sweep() {
    local stage=$1
    shift
    "$GF_PYTHON" "$tools/sweep.py" -j "$jobs" --post \
        --collected "$here/results/${stage}_sweep.csv" "$@"
}
# The settings the study ran at, pinned (the defaults of this commit) so
# that a later change of default neither reruns nor alters it
P="--fixed dtFluid=5e-5 --fixed nDem=10 --fixed restitution=0.1 --fixed dampingMode=perPair"
P="$P --fixed rollingLaw=own --fixed settleTime=0.5 --fixed dragUpdate=demStep"
P="$P --fixed pTolerance=1e-6 --fixed pSmoother=GaussSeidel"
# (the void fraction model, divided, is the family template's, not a key)
V="--template $here/verticalPipe $P"
H="--template $here/horizontalPipe $P"
# the base point of the hysteresis, sensitivity and diagnostic runs
B="--set nParticles=1000 --set Ugas=14"
# the hysteresis: 3 s of gas at the start velocity to a steady state, then
# one 0.5 m/s step a second to the other end (SPEC 7 A), 12 s of gas
R="--set rampStart=3.5 --set rampStep=0.5 --set rampInterval=1 --set endTime=12"

for s in $stages; do
    case $s in
    vertical)
        sweep vertical $V --run-dir "$runs/vertical" --set nParticles=500,1000,1500,2000 \
            --set Ugas=14,19,24 --set endTime=10 ;;
    friction)
        # both pairs; 0.3 is the vertical sweep's base point
        sweep friction $V --run-dir "$runs/friction" $B --set friction=0.2,0.4,0.5,0.6,0.8 \
            --set endTime=10 ;;
    frictionParticle)
        sweep frictionParticle $V --run-dir "$runs/frictionParticle" $B --set friction=0.8 \
            --set frictionWall=0.3 --set endTime=10 ;;
    frictionWall)
        sweep frictionWall $V --run-dir "$runs/frictionWall" $B --set friction=0.3 \
            --set frictionWall=0.8 --set endTime=10 ;;
    restitution)
        sweep restitution $V --run-dir "$runs/restitution" $B \
            --set restitution=0.2,0.3,0.5,0.9,1.0 --set endTime=10 ;;
    hysteresisUp)
        sweep hysteresisUp $V --run-dir "$runs/hysteresisUp" --set nParticles=1000 --set Ugas=14 \
            --set rampEnd=18 $R ;;
    hysteresisDown)
        sweep hysteresisDown $V --run-dir "$runs/hysteresisDown" --set nParticles=1000 \
            --set Ugas=18 --set rampEnd=14 $R ;;
    steady15)
        sweep steady15 $V --run-dir "$runs/steady15" --set nParticles=1000 --set Ugas=15 \
            --set endTime=10 ;;
    horizontal)
        sweep horizontal $H --run-dir "$runs/horizontal" --set nParticles=500,1000,1500,2000 \
            --set Ugas=10,20,30 --set endTime=10 ;;
    diagnostic)
        # issue 19 item 6: NOT the correct equation (the gas is not displaced
        # by the moving solids), beside the correct form at the same points
        sweep diagnostic $V --run-dir "$runs/diagnostic" $B --set dropDdtVoidFraction=yes \
            --set friction=0.2,0.3,0.4,0.5,0.6,0.8 --set endTime=10 ;;
    timestep)
        sweep timestep $V --run-dir "$runs/timestep" $B --set nDem=50 \
            --set endTime=10 ;;
    post)
        "$GF_PYTHON" "$here/collectStudy.py" "$runs" results ;;
    figures)
        "$GF_PYTHON" "$here/collectStudy.py" --from-results results results || exit 1 ;;
    *)
        echo "runStudy.sh: unknown stage '$s' (allowed: vertical friction frictionParticle" \
             "frictionWall restitution hysteresisUp hysteresisDown steady15 horizontal" \
             "diagnostic timestep post figures)" >&2
        exit 2 ;;
    esac
done

#!/bin/bash
# The conveying study of SPEC 7 A/B: phase diagrams (alpha x gas velocity,
# vertical and horizontal), the vertical hysteresis run and the vertical
# sensitivity to friction and restitution; then the tables and plots in
# results/ (next to this script).
#
# Usage: runStudy.sh [-j N] [-d RUNDIR] [stage ...]
#   stages: vertical hysteresis friction restitution horizontal timestep post
#           figures
#   (default: all but figures, in that order). figures rebuilds the tables
#   and plots of results/ from the committed tables in results/ alone, no
#   run directory (collectStudy.py --from-results; what it cannot rebuild:
#   results/README.md). timestep reruns the base point with a
#   DEM step of t_c/113 (nDem 100) against the cases' t_c/22.6, the
#   departure from the study's 1e-7 s that these cases make. Every stage resumes: points already
#   done are skipped, an interrupted point restarts from its last write.
#   RUNDIR (default $GF_RUNS or ../../../runs) holds the cases, outside the
#   repository; points already collected into results/ are not run again
#   (delete their rows to rerun them); about 12 min of one core per 10 s point of 1000 particles.
cd "${0%/*}" || exit 1
here=$PWD
export GF_ROOT="${GF_ROOT:-$(cd ../.. && pwd)}"
. "$GF_ROOT/etc/bashrc"
. "$GF_ROOT/etc/caseFunctions"
gfStudyOptions "${GF_RUNS:-$(cd ../../.. && pwd)/runs}" "$@" ||
    { echo "usage: $0 [-j N] [-d RUNDIR] [stage ...]" >&2; exit 2; }
jobs=$gfJobs; runs=$gfRuns; set -- "${gfArgs[@]}"
stages="${*:-vertical hysteresis friction restitution horizontal timestep post}"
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
# The committed study ran at the coupling step 1e-4 s (20 DEM steps) with
# the neighbourhood void fraction, the cases' defaults until the trade
# study (tutorials/tradeStudy) put them 4.3 % and 3.6 % off in flow rate;
# the pins keep these results reproducible, and the case names unchanged
P="--fixed dtFluid=1e-4 --fixed constant/couplingProperties:voidFractionModel=neighbourhood"
V="--template $here/verticalPipe $P --fixed nDem=20"
H="--template $here/horizontalPipe $P --fixed nDem=20"
# the base point of the hysteresis, sensitivity and time-step runs
B="--set nParticles=1000 --set Ugas=14"

for s in $stages; do
    case $s in
    vertical)
        sweep vertical $V --run-dir "$runs/vertical" --set nParticles=500,1000,1500,2000 \
            --set Ugas=14,19,24 --set endTime=10 ;;
    hysteresis)
        # 3 s at 14 m/s to steady flow, then the steps of doc/physics.md 7 A
        sweep hysteresis $V --run-dir "$runs/hysteresis" $B --set rampStart=3.5 --set endTime=20 ;;
    friction)
        sweep friction $V --run-dir "$runs/friction" $B --set friction=0.4,0.5,0.6,0.8 --set endTime=10 ;;
    restitution)
        sweep restitution $V --run-dir "$runs/restitution" $B --set restitution=0.2,0.3,0.9,1.0 \
            --set endTime=10 ;;
    horizontal)
        sweep horizontal $H --run-dir "$runs/horizontal" --set nParticles=500,1000,1500,2000 \
            --set Ugas=10,20,30 --set endTime=10 ;;
    timestep)
        sweep timestep --template "$here/verticalPipe" $P --run-dir "$runs/timestep" $B \
            --set nDem=100 --set endTime=10 ;;
    post)
        "$GF_PYTHON" "$here/collectStudy.py" "$runs" results ;;
    figures)
        "$GF_PYTHON" "$here/collectStudy.py" --from-results results results || exit 1 ;;
    *)
        echo "runStudy.sh: unknown stage '$s' (allowed: vertical hysteresis friction" \
             "restitution horizontal timestep post figures)" >&2
        exit 2 ;;
    esac
done

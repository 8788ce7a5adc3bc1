#!/bin/bash
# The wall-electrostatic scenes of SPEC 7 C and D (issue 20): their sweeps,
# then the tables and plots in results/electrostatics/ (next to this script).
#
# Usage: runElectrostatics.sh [-j N] [-d RUNDIR] [stage ...]
#   stages (default: C Crefine Csens Ccharge D Ddref post, in that order):
#     C        inclined 45 deg, alpha 0.16: Lambda 0 0.5 1 2 5 x gas 2 3 4 5
#              6 8 10 m/s (35 points)
#     Crefine  for each Lambda whose steady Q* changes sign between two
#              gas velocities more than 0.5 m/s apart, the midpoint (read
#              from results/electrostatics/C_sweep.csv; run C and post first)
#     Csens    friction 0.1 0.5 1.0 at 3 m/s, Lambda 1 (0.3 is stage C's point)
#     Ccharge  particle charge 1 2 3 5 x 1e-9 C (particle-particle Coulomb,
#              cut-off 4 d) at 3 m/s, Lambda 1
#     D        vertical, alpha 0.08, twowalls: Lambda 0 1 5 10 x gas 13 16 m/s
#     Ddref    dref W/8 and W/2 at Lambda 5, 13 and 16 m/s (W/4 is stage D's)
#     timestep two short runs at 3 m/s, Lambda 1: coupling step 5e-5 s (10
#              DEM steps) and 1e-4 s (20), 1 s of gas each: a preliminary
#              look at whether the longer step moves Q*(t) (the trade study's
#              rule: flow rate within 2 %, profile within 5 %)
#     post     each done case's scene measures (granularpost.electrostatics
#              post), then collectElectrostatics.py: flow map, Q* against the
#              gas velocity, sensitivity tables, core-annular ratio, costs
# Every stage resumes (tutorials/tools/sweep.py): points already done are
# skipped, an interrupted point restarts from its last write. RUNDIR
# (default $GF_RUNS or ../../../runs) holds the cases, outside the
# repository. 10 s of gas per point; the cost measured on short windows is
# in results/electrostatics/README.md.
# For tests only: GF_ELEC_RESULTS replaces the output directory
# (results/electrostatics), GF_ELEC_EXTRA is appended to every sweep's
# arguments (e.g. "--fixed endTime=0.02 --fixed settleTime=0.05" for a
# pipeline check on short windows; a later --fixed wins).
cd "${0%/*}" || exit 1
here=$PWD
export GF_ROOT="${GF_ROOT:-$(cd ../.. && pwd)}"
. "$GF_ROOT/etc/bashrc"
. "$GF_ROOT/etc/caseFunctions"
gfStudyOptions "${GF_RUNS:-$(cd ../../.. && pwd)/runs}" "$@" ||
    { echo "usage: $0 [-j N] [-d RUNDIR] [stage ...]" >&2; exit 2; }
jobs=$gfJobs; runs=$gfRuns; set -- "${gfArgs[@]}"
all="C Crefine Csens Ccharge D Ddref post"
stages="${*:-$all}"
for s in $stages; do
    case " $all timestep " in *" $s "*) ;; *)
        echo "runElectrostatics.sh: unknown stage '$s' (allowed: $all timestep)" >&2; exit 2 ;;
    esac
done
res=${GF_ELEC_RESULTS:-$here/results/electrostatics}
mkdir -p "$res" "$runs"
tools="$GF_ROOT/tutorials/tools"
sweep() {
    local stage=$1
    shift
    # shellcheck disable=SC2086
    "$GF_PYTHON" "$tools/sweep.py" -j "$jobs" --post \
        --collected "$res/${stage}_sweep.csv" --run-dir "$runs/elec$stage" "$@" ${GF_ELEC_EXTRA:-}
}
# the settings, pinned so that changed defaults do not alter the study: the
# trade study's coupling step 5e-5 s (10 DEM steps of 5e-6 s = t_c/22.6),
# the divided void fraction with exact shares; restitution 0.1 and the
# packed start are the family's defaults (issue 19)
P="--fixed dtFluid=5e-5 --fixed nDem=10 --fixed restitution=0.1 --fixed endTime=10"
C="--template $here/electrostaticInclined $P --fixed wallLambdaMode=constant"
D="--template $here/electrostaticVertical $P --fixed wallLambdaMode=twowalls"
for s in $stages; do
    case $s in
    C)
        sweep C $C --set wallLambda=0,0.5,1,2,5 --set Ugas=2,3,4,5,6,8,10 ;;
    Crefine)
        [ -f "$res/C_sweep.csv" ] || { echo "Crefine: no $res/C_sweep.csv (run C and post first)" >&2; exit 1; }
        "$GF_PYTHON" -m granularpost.electrostatics refine "$res/C_sweep.csv" |
        while read -r lam u; do
            sweep Crefine $C --set wallLambda="$lam" --set Ugas="$u"
        done ;;
    Csens)
        sweep Csens $C --set wallLambda=1 --set Ugas=3 --set friction=0.1,0.5,1.0 ;;
    Ccharge)
        sweep Ccharge $C --set wallLambda=1 --set Ugas=3 --set particleCharge=1e-9,2e-9,3e-9,5e-9 ;;
    D)
        sweep D $D --set wallLambda=0,1,5,10 --set Ugas=13,16 ;;
    Ddref)
        # W = 0.04 m: W/8 = 0.005, W/2 = 0.02 (W/4 = 0.01 is stage D's point)
        sweep Ddref $D --set wallLambda=5 --set Ugas=13,16 --set wallDref=0.005,0.02 ;;
    timestep)
        # the DEM step stays 5e-6 s: 10 and 20 DEM steps per coupling step
        for pair in 5e-5:10 1e-4:20; do
            "$GF_PYTHON" "$tools/sweep.py" -j "$jobs" --run-dir "$runs/elecTimestep/dt${pair%:*}" \
                --template "$here/electrostaticInclined" --fixed restitution=0.1 \
                --set wallLambda=1 --set Ugas=3 --set dtFluid="${pair%:*}" \
                --fixed nDem="${pair#*:}" --fixed endTime=1 --fixed writeInterval=0.05 --post \
                ${GF_ELEC_EXTRA:-}
        done ;;
    post)
        for d in "$runs"/elec*/; do
            [ -f "$d/sweep_status.csv" ] || continue
            stage=${d%/}; stage=${stage##*/elec}
            for c in "$d"*/; do
                [ -f "$c/results/summary.json" ] || continue
                [ -f "$c/results/electrostatics.json" ] && [ "$c/results/electrostatics.json" -nt "$c/results/summary.json" ] && continue
                "$GF_PYTHON" -m granularpost.electrostatics post "$c" >/dev/null || echo "post: $c failed" >&2
            done
            "$GF_PYTHON" "$tools/sweep.py" --post-only --run-dir "$d" >/dev/null &&
                cp "$d/sweep_results.csv" "$res/${stage}_sweep.csv"
        done
        "$GF_PYTHON" "$here/collectElectrostatics.py" "$runs" "$res" ;;
    esac
done

# Shared body of the conveying cases' Allrun (sourced from the case
# directory after etc/caseFunctions, with the Allrun's arguments): a thin
# case takes the family's pipe template (its caseTemplate file), its
# parameters are validated, the run record decides fresh, resume or
# complete, the parameter-dependent files are written (pipecase), the
# solver runs, the case checks itself and is post-processed.
gfCaseOptions "$@"
[ ${#gfRest[@]} = 0 ] || { echo "${PWD##*/}: unknown argument '${gfRest[0]}' (allowed: -fresh, -help)" >&2; exit 2; }
gfLockCase
schema=caseParameters.schema
[ -f "$schema" ] || schema="$GF_ROOT/tutorials/pneumaticConveying/caseParameters.schema"
gfCheckParameters "$schema" || { gfVerdict 1 "${PWD##*/} (bad caseParameters: nothing was run)"; exit 2; }
"$GF_PYTHON" -m granularpost.casecopy instantiate . || { gfVerdict 1 "${PWD##*/} (no template)"; exit 1; }
# nProcs > 1 with a DEM input that cannot run decomposed: stop now
"$GF_PYTHON" -m granularpost.pipecase check . || { gfVerdict 1 "${PWD##*/} (refused: nothing was run)"; exit 2; }
set -- $("$GF_PYTHON" -m granularpost.parameters get caseParameters --schema "$schema" endTime dtFluid)
endT=$1; dtF=$2
gfPrepareRun "$schema" "$endT" "$dtF" || { gfVerdict 1 "${PWD##*/} (refused: nothing was run)"; exit 2; }
# gravity, damping, inlet, the resolved parameters: written from caseParameters
"$GF_PYTHON" -m granularpost.pipecase . || { gfVerdict 1 "${PWD##*/} (bad caseParameters)"; exit 1; }
P=system/parameters
# nProcs > 1: the fluid decomposed along the pipe (system/decomposeParDict,
# written by pipecase), the solver on nProcs ranks (gfSolverSegment), the
# writes reconstructed into the case's time directories after each segment
np=$(gfParam nProcs $P); np=${np:-1}
mkdir -p DEM/post/vtk
[ -f case.foam ] || : >case.foam
case "$gfState" in
complete)
    echo "${PWD##*/}: complete: the outputs reach endTime $endT s with these parameters; nothing to" \
        "compute (./Allrun -fresh runs it again). Re-checking the recorded run."
    # a reconstruction an interruption cut short
    [ "$np" -gt 1 ] && { gfReconstruct || { gfVerdict 1 "${PWD##*/} (reconstructPar failed)"; exit 1; }; }
    ;;
*)
    [ "$gfState" = resume ] && echo "${PWD##*/}: resuming from t = $gfStart s (same parameters)"
    [ -d constant/polyMesh ] || gfBlockMesh || { gfVerdict 1 "${PWD##*/} (run failed)"; exit 1; }
    # for the post-processing tools: cell centres
    [ -f 0/C ] || gfRun postProcess -func writeCellCentres -time 0 >/dev/null
    if [ "$np" -gt 1 ] && [ ! -d processor0 ]; then
        "$GF_PYTHON" -m granularpost.pipecase decompose . || { gfVerdict 1 "${PWD##*/} (run failed)"; exit 1; }
        gfRun -overwrite decomposePar || { gfVerdict 1 "${PWD##*/} (run failed)"; exit 1; }
    fi
    gfSolverSegment "$endT" "$dtF" voidFractionPimpleFoam; src=$?
    # a decomposed run: its writes (a failed segment's too) for the
    # post-processing, the checks and ParaView
    [ "$np" -gt 1 ] && { gfReconstruct || src=1; }
    # the particle series lists what is on disk, a failed segment's writes too
    "$GF_PYTHON" -m granularpost.series .
    [ $src = 0 ] || { gfVerdict 1 "${PWD##*/} (run failed; every earlier write kept: rerun ./Allrun to resume)"; exit 1; }
    ;;
esac
awk -v a="$dtF" -v b="$(gfParam nDem $P)" 'BEGIN{printf "%.10g\n", a/b}' >DEM/post/dt
# Self-check: the run covers 0..endTime, every particle kept, no NaN,
# solids carried, the fluid's void fraction holding the particles' volume
"$GF_PYTHON" "$GF_ROOT/tutorials/pneumaticConveying/checkConveying.py" . ; rc=$?
# The suite's post-processing: flow rate, steady state, profiles, pressure,
# regime, and (with ParaView) snapshots and a contact sheet, in results/
render=""; command -v pvbatch >/dev/null && [ "${GF_RENDER:-1}" = 1 ] && render="--render"
"$GF_PYTHON" "$GF_ROOT/tutorials/tools/postprocess_case.py" . $render >log.postprocess 2>&1 || { echo "post-processing failed, see log.postprocess"; rc=1; }
# wall electrostatics (scenes C, D): their measures in results/electrostatics.json
"$GF_PYTHON" -m granularpost.electrostatics post --if-on . >>log.postprocess 2>&1 ||
    { echo "electrostatics post-processing failed, see log.postprocess"; rc=1; }
"$GF_PYTHON" -m granularpost.headline . || rc=1
gfVerdict $rc "${PWD##*/}"
exit $?

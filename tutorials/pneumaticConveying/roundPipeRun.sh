# Shared body of the round-pipe cases' Allrun (sourced from the case
# directory after etc/caseFunctions): the slab family's conveyingRun.sh on
# the 3-D template (../pipe3D): parameters validated against the round
# pipe's schema, the run record decides fresh, resume or complete, the
# parameter-dependent files and the O-grid's sizes are written
# (granularpost.roundpipe), blockMesh and checkMesh, the solver, then the
# case's own checks, radial profiles and steady state (checkRoundPipe.py),
# with ParaView the snapshots (../../tools/render.sh). nProcs > 1:
# decomposed along the pipe as the slab (conveyingRun.sh), reconstructed
# after each segment.
gfCaseOptions "$@"
[ ${#gfRest[@]} = 0 ] || { echo "${PWD##*/}: unknown argument '${gfRest[0]}' (allowed: -fresh, -help)" >&2; exit 2; }
gfLockCase
schema=caseParameters.schema
[ -f "$schema" ] || schema="$GF_ROOT/tutorials/pneumaticConveying/caseParameters3D.schema"
gfCheckParameters "$schema" || { gfVerdict 1 "${PWD##*/} (bad caseParameters: nothing was run)"; exit 2; }
"$GF_PYTHON" -m granularpost.casecopy instantiate . || { gfVerdict 1 "${PWD##*/} (no template)"; exit 1; }
# nProcs > 1 with a DEM input that cannot run decomposed: stop now
"$GF_PYTHON" -m granularpost.roundpipe check . || { gfVerdict 1 "${PWD##*/} (refused: nothing was run)"; exit 2; }
set -- $("$GF_PYTHON" -m granularpost.parameters get caseParameters --schema "$schema" endTime dtFluid)
endT=$1; dtF=$2
gfPrepareRun "$schema" "$endT" "$dtF" || { gfVerdict 1 "${PWD##*/} (refused: nothing was run)"; exit 2; }
"$GF_PYTHON" -m granularpost.roundpipe . || { gfVerdict 1 "${PWD##*/} (bad caseParameters)"; exit 1; }
P=system/parameters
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
    if [ ! -d constant/polyMesh ]; then
        gfBlockMesh || { gfVerdict 1 "${PWD##*/} (run failed)"; exit 1; }
        gfRun checkMesh >/dev/null 2>&1
        grep -q "^Mesh OK" log.checkMesh || { echo "${PWD##*/}: checkMesh failed (log.checkMesh)"; gfVerdict 1 "${PWD##*/} (bad mesh)"; exit 1; }
        echo "${PWD##*/}: checkMesh: Mesh OK ($(awk '/^ *cells:/{print $2; exit}' log.checkMesh) cells)"
    fi
    # the cell centres and volumes, for the checks (the O-grid's cells differ)
    [ -f 0/C ] || gfRun postProcess -func writeCellCentres -time 0 >/dev/null
    [ -f 0/V ] || gfRun -overwrite postProcess -func writeCellVolumes -time 0 >/dev/null
    if [ "$np" -gt 1 ] && [ ! -d processor0 ]; then
        "$GF_PYTHON" -m granularpost.pipecase decompose . || { gfVerdict 1 "${PWD##*/} (run failed)"; exit 1; }
        gfRun -overwrite decomposePar || { gfVerdict 1 "${PWD##*/} (run failed)"; exit 1; }
    fi
    gfSolverSegment "$endT" "$dtF" voidFractionPimpleFoam; src=$?
    # a decomposed run: its writes (a failed segment's too) for the checks and ParaView
    [ "$np" -gt 1 ] && { gfReconstruct || src=1; }
    "$GF_PYTHON" -m granularpost.series .
    [ $src = 0 ] || { gfVerdict 1 "${PWD##*/} (run failed; every earlier write kept: rerun ./Allrun to resume)"; exit 1; }
    ;;
esac
awk -v a="$dtF" -v b="$(gfParam nDem $P)" 'BEGIN{printf "%.10g\n", a/b}' >DEM/post/dt
"$GF_PYTHON" "$GF_ROOT/tutorials/pneumaticConveying/checkRoundPipe.py" . ; rc=$?
# with ParaView (and GF_RENDER not 0): the snapshots at every fluid write and
# their contact sheet in results/snapshots (render.sh -> render_roundpipe.py);
# a rendering failure fails the verdict, said here, its output in log.postprocess
if command -v pvbatch >/dev/null && [ "${GF_RENDER:-1}" = 1 ]; then
    # at most 48 frames, evenly spaced, as the slab's post-processing
    if "$GF_ROOT/tutorials/tools/render.sh" . results/snapshots --max 48 >log.postprocess 2>&1; then
        echo "${PWD##*/}: snapshots and contact sheet in results/snapshots (log.postprocess)"
    else
        echo "${PWD##*/}: rendering the snapshots failed, see log.postprocess"; rc=1
    fi
fi
gfVerdict $rc "${PWD##*/}"
exit $?

# Shared body of the conveying cases' Allrun (sourced from the case
# directory after etc/bashrc and etc/caseFunctions, with the Allrun's
# arguments); sets rc.
gfCaseOptions "$@"
[ ${#gfRest[@]} = 0 ] || { echo "${PWD##*/}: unknown argument '${gfRest[0]}' (allowed: -fresh, -help)" >&2; exit 2; }
gfLockCase
schema="$GF_ROOT/tutorials/pneumaticConveying/caseParameters.schema"
gfCheckParameters "$schema" || { gfVerdict 1 "${PWD##*/} (bad caseParameters: nothing was run)"; exit 2; }
endT=$(gfParam endTime); dtF=$(gfParam dtFluid)
gfPrepareRun "$schema" "$endT" "$dtF" || { gfVerdict 1 "${PWD##*/} (refused: nothing was run)"; exit 2; }
mkdir -p DEM/post/vtk
gfWriteDemParams
e=$(gfParam restitution); d=$(gfParam d); rho=$(gfParam rhoP); k=$(gfParam kn)
R="$GF_PYTHON -m granularpost.restitution --d $d --rho $rho --k $k --e $e"
{
    echo "variable etaPP equal $($R --pair particle | awk '$1=="eta"{print $2}')"
    echo "variable etaPW equal $($R --pair wall | awk '$1=="eta"{print $2}')"
} >DEM/in.damping
# the pressure average starts inside the run: pAverageFrom, or 0.4 endTime
pav=$(gfParam pAverageFrom)
echo "pAverageStart ${pav:-$(awk -v t="$endT" 'BEGIN{printf "%.10g", 0.4*t}')};" >system/derivedParameters
"$GF_PYTHON" "$GF_ROOT/tutorials/pneumaticConveying/inletSchedule.py" caseParameters >constant/inletVelocity ||
    { gfVerdict 1 "${PWD##*/} (bad caseParameters)"; exit 1; }
# 0/ from the templates in 0.orig/ with every value written out: ParaView's
# OpenFOAM reader stops at 0.orig/U's $Ugas macro (and shows no time 0)
"$GF_PYTHON" -m granularpost.initialfields . || { gfVerdict 1 "${PWD##*/} (bad 0.orig/)"; exit 1; }
[ -f case.foam ] || : >case.foam
case "$gfState" in
complete)
    echo "${PWD##*/}: complete: the outputs reach endTime $endT s with these parameters; nothing to" \
        "compute (./Allrun -fresh runs it again). Re-checking the recorded run."
    ;;
*)
    [ "$gfState" = resume ] && echo "${PWD##*/}: resuming from t = $gfStart s (same parameters)"
    [ -d constant/polyMesh ] || gfRun blockMesh || { gfVerdict 1 "${PWD##*/} (run failed)"; exit 1; }
    # for the post-processing tools: cell centres and the DEM time step
    [ -f 0/C ] || gfRun postProcess -func writeCellCentres -time 0 >/dev/null
    np=$(gfParam nProcs); np=${np:-1}
    if [ "$np" -gt 1 ] && [ ! -d processor0 ]; then
        gfRun decomposePar || { gfVerdict 1 "${PWD##*/} (run failed)"; exit 1; }
    fi
    gfSolverSegment "$endT" "$dtF" voidFractionPimpleFoam; src=$?
    # the particle series lists what is on disk, a failed segment's writes too
    "$GF_PYTHON" -m granularpost.series .
    [ $src = 0 ] || { gfVerdict 1 "${PWD##*/} (run failed; every earlier write kept: rerun ./Allrun to resume)"; exit 1; }
    ;;
esac
awk -v a="$dtF" -v b="$(gfParam nDem)" 'BEGIN{printf "%.10g\n", a/b}' >DEM/post/dt
# Self-check: the run covers 0..endTime, every particle kept, no NaN,
# solids carried, the fluid's void fraction holding the particles' volume
"$GF_PYTHON" "$GF_ROOT/tutorials/pneumaticConveying/checkConveying.py" . ; rc=$?
# The suite's post-processing: flow rate, steady state, profiles, pressure,
# regime, and (with ParaView) snapshots and a contact sheet, in results/
render=""; command -v pvbatch >/dev/null && [ "${GF_RENDER:-1}" = 1 ] && render="--render"
"$GF_PYTHON" "$GF_ROOT/tutorials/tools/postprocess_case.py" . $render >log.postprocess 2>&1 || { echo "post-processing failed, see log.postprocess"; rc=1; }
"$GF_PYTHON" -m granularpost.headline . || rc=1

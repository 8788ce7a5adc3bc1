# Shared body of the conveying cases' Allrun (sourced from the case
# directory after etc/bashrc and etc/caseFunctions); sets rc.
mkdir -p DEM/post
gfWriteDemParams
e=$(gfParam restitution); d=$(gfParam d); rho=$(gfParam rhoP); k=$(gfParam kn)
R="$GF_PYTHON $GF_ROOT/tutorials/validation/common/restitution.py --d $d --rho $rho --k $k --e $e"
{
    echo "variable etaPP equal $($R --pair particle | awk '$1=="eta"{print $2}')"
    echo "variable etaPW equal $($R --pair wall | awk '$1=="eta"{print $2}')"
} >DEM/in.damping
"$GF_PYTHON" "$GF_ROOT/tutorials/pneumaticConveying/inletSchedule.py" caseParameters >constant/inletVelocity ||
    { gfVerdict 1 "${PWD##*/} (bad caseParameters)"; exit 1; }
[ -d constant/polyMesh ] || gfRun blockMesh || { gfVerdict 1 "${PWD##*/} (run failed)"; exit 1; }
# for the post-processing tools: cell centres and the DEM time step
[ -f 0/C ] || gfRun postProcess -func writeCellCentres -time 0 >/dev/null
awk -v a="$(gfParam dtFluid)" -v b="$(gfParam nDem)" 'BEGIN{printf "%.10g\n", a/b}' >DEM/post/dt
np=$(gfParam nProcs); np=${np:-1}
if [ "$np" -gt 1 ]; then
    [ -d processor0 ] || gfRun decomposePar || { gfVerdict 1 "${PWD##*/} (run failed)"; exit 1; }
    gfRunParallel "$np" voidFractionPimpleFoam || { gfVerdict 1 "${PWD##*/} (run failed)"; exit 1; }
else
    gfRun -overwrite voidFractionPimpleFoam || { gfVerdict 1 "${PWD##*/} (run failed)"; exit 1; }
fi
# Self-check: every particle kept, no NaN, solids carried upward
"$GF_PYTHON" "$GF_ROOT/tutorials/pneumaticConveying/checkConveying.py" . ; rc=$?
# The suite's post-processing: flow rate, steady state, profiles, pressure,
# regime, and (with ParaView) snapshots and a contact sheet, in results/
render=""; command -v pvbatch >/dev/null && [ "${GF_RENDER:-1}" = 1 ] && render="--render"
"$GF_PYTHON" "$GF_ROOT/tutorials/tools/postprocess_case.py" . $render >log.postprocess 2>&1 || { echo "post-processing failed, see log.postprocess"; rc=1; }
tail -n 4 log.postprocess | head -n 3

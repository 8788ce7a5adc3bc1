#!/bin/bash
# Benchmark (prints figures, not a test): the study's vertical pipe scene,
# SPEC 7 A, 1000 particles at 14 m/s, pseudo-2D, 0.5 s DEM-only settling
# then 1 s coupled; then OpenFOAM's icoFoam on the same mesh, inlet, schemes,
# solvers and fluid step for the same number of steps (the floor the fluid
# step is compared with). Prints the solver's wall and CPU time, its peak
# memory, the DEM's particle-steps per second, the coupling stages' share
# and the fluid step against icoFoam's.
# Usage: tests/bench/verticalPipe.sh [workdir] [nProcs] [coupled seconds]
#        (further arguments: caseParameters edits key=value)
cd "$(dirname "${BASH_SOURCE[0]}")/../.." || exit 1
. etc/bashrc
work="${1:-$GF_ROOT/build/bench/verticalPipe}"
np="${2:-1}"
tend="${3:-1.0}"
shift 3 2>/dev/null || shift $#
. etc/caseFunctions
rm -rf "$work"; mkdir -p "$(dirname "$work")"
gfCopyCase tutorials/pneumaticConveying/verticalPipe "$work" || exit 1
cd "$work" || exit 1
gfSetParams caseParameters endTime="$tend" settleTime=0.5 "$@"
# nProcs > 1: the case writes its decomposeParDict (slabs along the pipe)
[ "$np" -gt 1 ] && gfSetParams caseParameters nProcs="$np"
load0=$(cut -d' ' -f1 /proc/loadavg)
t0=$(date +%s.%N)
GF_RENDER=0 ./Allrun >log.Allrun 2>&1
t1=$(date +%s.%N)
log=log.voidFractionPimpleFoam
settle=$(sed -n 's/^settleTime[[:space:]]*\([^;]*\);.*/\1/p' caseParameters)
awk -v t0="$t0" -v t1="$t1" -v load0="$load0" -v settle="$settle" '
# the first line only (the next one, "DEM dt = t_c/...", would overwrite the figures)
/^Coupling: DEM dt [0-9]/ { dtd = $4; dtf = $8; nd = $10; np = $(NF-1) }
/coupling steps, wall/ { for (i = 1; i <= NF; i++) { if ($i == "after") nsteps = $(i+1); if ($i == "wall") wall = $(i+1); if ($i == "ranks)") cpu = $(i+1) } }
/^Coupling: peak memory/ { mem = $4; memAll = $8 }
# stage CPU times (the last figure of each stage line): other load on the
# cores does not count
/^    DEM:/ { dem = $(NF-1) } /^    locate:/ { loc = $(NF-1) } /^    void fraction:/ { vf = $(NF-1) }
/^    forces:/ { frc = $(NF-1) } /^    fluid solve:/ { fl = $(NF-1) } /^    exchange:/ { ex = $(NF-1) }
END {
    printf "verticalPipe benchmark: %d particles, DEM dt %g s, fluid dt %g s, %d DEM steps per fluid step\n", np, dtd, dtf, nd
    nset = settle / dtd
    printf "  whole Allrun (mesh, %g s settling, coupled run): %.1f s; solver wall %.1f s, CPU %.1f s (settling included) for %d fluid steps\n", settle, t1 - t0, wall, cpu, nsteps
    printf "  peak memory %s MB (largest rank), %s MB (all ranks)\n", mem, memAll
    printf "  DEM %.1f s for %d steps (settling %d + coupled %d): %.3g particle-steps/s\n", dem, nset + nsteps * nd, nset, nsteps * nd, np * (nset + nsteps * nd) / dem
    printf "  fluid %.1f s: %.2f ms per fluid step\n", fl, 1000 * fl / nsteps
    # the DEM share of the settling taken out (its steps cost what the coupled ones do)
    cc = cpu - dem * nset / (nset + nsteps * nd)
    printf "  coupled run: %.1f CPU s for %g s of gas flow = %.1f CPU s per simulated second (%.1f CPU min per 10 s)\n", cc, nsteps * dtf, cc / (nsteps * dtf), cc / (nsteps * dtf) * 10 / 60
    cpl = loc + vf + frc + ex
    printf "  coupling (locate %.2f + void fraction %.2f + forces %.2f + exchange %.2f) = %.2f s, %.1f %% of the solver CPU time (target 10 %%)\n", loc, vf, frc, ex, cpl, 100 * cpl / cpu
    printf "  stage times are CPU seconds\n"
    printf "  load average at start %s\n", load0
}' "$log"
grep -E "^(PASS|FAIL)" log.Allrun

# The floor: icoFoam on this mesh with this inlet, schemes, solvers and
# fluid step, as many steps as the coupled run
ico=icoFoamFloor
rm -rf "$ico"; mkdir -p "$ico/0" "$ico/constant" "$ico/system"
cp -r constant/polyMesh "$ico/constant/"
cp 0/U 0/p "$ico/0/"
cp system/fvSchemes system/fvSolution system/parameters "$ico/system/"
sed -n 's/^\(nCorrectors\|momentumPredictor\|dtFluid\|endTime\|nuF\)[[:space:]]*\([^;]*\);.*/\1 \2/p' system/parameters >"$ico/p.txt"
par() { awk -v k="$1" '$1 == k { print $2 }' "$ico/p.txt"; }
cat >>"$ico/system/fvSolution" <<EOD
PISO { momentumPredictor $(par momentumPredictor); nCorrectors $(par nCorrectors); nNonOrthogonalCorrectors 0; pRefCell 0; pRefValue 0; }
EOD
cat >"$ico/system/controlDict" <<EOD
FoamFile { version 2.0; format ascii; class dictionary; object controlDict; }
application icoFoam; startFrom startTime; startTime 0; stopAt endTime;
endTime $(par endTime); deltaT $(par dtFluid); writeControl runTime; writeInterval 1e9;
purgeWrite 0; writeFormat binary; writePrecision 8; timeFormat general; timePrecision 8; runTimeModifiable false;
EOD
cat >"$ico/constant/transportProperties" <<EOD
FoamFile { version 2.0; format ascii; class dictionary; object transportProperties; }
nu [0 2 -1 0 0 0 0] $(par nuF);
EOD
(cd "$ico" && icoFoam >log.icoFoam 2>&1) || echo "  icoFoam failed: $work/$ico/log.icoFoam"
awk -v n="$(grep -c '^Time = ' "$ico/log.icoFoam")" '/^ExecutionTime/ { t = $3 }
    END { if (n > 0) printf "  icoFoam on the same mesh, schemes, solvers and step: %.3f ms per step (%d steps, %.1f s)\n", 1000 * t / n, n, t }' "$ico/log.icoFoam"
awk '/coupling steps, wall/ { for (i = 1; i <= NF; i++) if ($i == "after") n = $(i+1) } /^    fluid solve:/ { fl = $(NF-1) } END { print 1000 * fl / n }' "$log" >"$ico/suite.txt"
awk -v n="$(grep -c '^Time = ' "$ico/log.icoFoam")" -v s="$(cat "$ico/suite.txt")" '/^ExecutionTime/ { t = $3 }
    END { if (n > 0 && t > 0) printf "  fluid step / icoFoam step: %.2f (target 1.5)\n", s / (1000 * t / n) }' "$ico/log.icoFoam"

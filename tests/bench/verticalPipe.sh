#!/bin/bash
# Benchmark (prints figures, not a test): the study's vertical pipe scene,
# SPEC 7 A, 1000 particles at 14 m/s, pseudo-2D, 0.5 s DEM-only settling
# then 1 s coupled. Usage: tests/bench/verticalPipe.sh [workdir] [nProcs]
cd "$(dirname "${BASH_SOURCE[0]}")/../.." || exit 1
. etc/bashrc
work="${1:-$GF_ROOT/build/bench/verticalPipe}"
np="${2:-1}"
. etc/caseFunctions
rm -rf "$work"; mkdir -p "$(dirname "$work")"
gfCopyCase tutorials/pneumaticConveying/verticalPipe "$work" || exit 1
cd "$work" || exit 1
gfSetParams caseParameters endTime=1.0 settleTime=0.5
if [ "$np" -gt 1 ]; then
    echo "nProcs $np;" >>caseParameters
    cat >system/decomposeParDict <<EOD
FoamFile { version 2.0; format ascii; class dictionary; object decomposeParDict; }
numberOfSubdomains $np;
method simple;
coeffs { n (1 $np 1); }
EOD
fi
load0=$(cut -d' ' -f1 /proc/loadavg)
t0=$(date +%s.%N)
GF_RENDER=0 ./Allrun >log.Allrun 2>&1
t1=$(date +%s.%N)
log=log.voidFractionPimpleFoam
settle=$(sed -n 's/^settleTime[[:space:]]*\([^;]*\);.*/\1/p' caseParameters)
awk -v t0="$t0" -v t1="$t1" -v load0="$load0" -v settle="$settle" '
# the first line only (the next one, "DEM dt = t_c/...", would overwrite the figures)
/^Coupling: DEM dt [0-9]/ { dtd = $4; dtf = $8; nd = $10; np = $(NF-1) }
/coupling steps, wall/ { nsteps = $7; wall = $11 }
/^    DEM:/ { dem = $2 } /^    locate:/ { loc = $2 } /^    void fraction:/ { vf = $3 }
/^    forces:/ { frc = $2 } /^    fluid solve:/ { fl = $3 } /^    exchange:/ { ex = $2 }
END {
    printf "verticalPipe benchmark: %d particles, DEM dt %g s, fluid dt %g s, %d DEM steps per fluid step\n", np, dtd, dtf, nd
    nset = settle / dtd
    printf "  whole Allrun (mesh, %g s settling, 1 s coupled): %.1f s; solver wall %.1f s (settling included) for %d fluid steps\n", settle, t1 - t0, wall, nsteps
    printf "  DEM %.1f s for %d steps (settling %d + coupled %d): %.3g particle-steps/s\n", dem, nset + nsteps * nd, nset, nsteps * nd, np * (nset + nsteps * nd) / dem
    printf "  fluid %.1f s: %.2f ms per fluid step\n", fl, 1000 * fl / nsteps
    cpl = loc + vf + frc + ex
    printf "  coupling (locate %.2f + void fraction %.2f + forces %.2f + exchange %.2f) = %.2f s, %.1f %% of the solver wall time\n", loc, vf, frc, ex, cpl, 100 * cpl / wall
    printf "  load average at start %s\n", load0
}' "$log"
grep -E "^(PASS|FAIL)" log.Allrun

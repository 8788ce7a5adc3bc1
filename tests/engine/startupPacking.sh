#!/bin/bash
# The conveying start-up of SPEC 7 on the vertical pipe (issue 19), from the
# run's own outputs (particle dumps, DEM log):
#   floor    the settling has a temporary floor at the inlet end (x = 0):
#            at the end of the settling the bed rests on it (every particle
#            above x = 0, mean axial speed below 0.02 m/s, where a free fall
#            through the periodic column would reach g settleTime), and the
#            floor is gone once the gas starts: with a gas too slow to hold
#            the bed (Ugas 0.1 m/s, below minimum fluidisation, about
#            0.9 m/s) the bed falls and particles cross x = 0 through the
#            periodic boundary (re-enter at the outlet end); a resumed run
#            (restart from the gas's write) does not create the floor again:
#            the bed keeps falling and more particles cross, and that
#            segment's DEM log says nothing of a floor
#   network  at the end of the settling one contact network (particles
#            closer than r_i + r_j + 0.01 d; walls and the floor connect
#            nothing) holds at least 95 % of the particles
#   random   the packing is not a lattice: at insertion the nearest-
#            neighbour distances spread (std > 0.05 d; a lattice has 0);
#            after the settling the bond orientational order of the
#            contacts, |<exp(4 i theta)>| and |<exp(6 i theta)>|, stays
#            below 0.7 (1 for a square and a triangular lattice; equal
#            discs settled on a flat floor grow triangular domains aligned
#            with it, so a random packing is not near 0: seeds 0 and 1 give
#            |psi6| 0.10 and 0.46, a 4-layer bed on the horizontal pipe's
#            wall 0.73, which is why the bound is not lower); another
#            seed gives another packing (fewer than 30 % of seed 1's
#            particles within 0.1 d of one of seed 0's; a lattice: all)
# The default nParticles (1000) and settleTime 0.5 s as the cases run it:
# the settling is not shortened. Two runs (seeds 0 and 1), the gas 0.02 +
# 0.02 s (resumed) on seed 0 and 0.005 s on seed 1.
set -u
work="$1"
. "$GF_ROOT/etc/caseFunctions"
rel=tutorials/pneumaticConveying/verticalPipe
rm -rf "$work"; mkdir -p "$work"
a="$work/seed0"; b="$work/seed1"
gfCopyCase "$GF_ROOT/$rel" "$a" >/dev/null || exit 1
gfCopyCase "$GF_ROOT/$rel" "$b" >/dev/null || exit 1
gfSetParams "$a/caseParameters" Ugas=0.1 seed=0 endTime=0.02 writeInterval=0.01
gfSetParams "$b/caseParameters" seed=1 endTime=0.005 writeInterval=0.005
# the slow gas cannot carry the bed up, so the case's own check (solids
# carried up a vertical pipe) fails by design on seed 0: what is required
# here is that every solver segment ran (the run record)
ran() {
    (cd "$1" && GF_RENDER=0 ./Allrun >"$2" 2>&1)
    grep -q "^checkConveying: run record: [0-9]* fluid steps computed" "$1/$2" &&
        ! grep -q "run failed\|refused\|bad caseParameters" "$1/$2" ||
        { tail -5 "$1/$2"; echo "FAIL: startupPacking ($1: the run did not complete)"; exit 1; }
}
ran "$a" log.Allrun
gfSetParams "$a/caseParameters" endTime=0.04
ran "$a" log.Allrun2
grep -q "resuming from t = 0.02" "$a/log.Allrun2" || { echo "FAIL: startupPacking (seed 0 not resumed from 0.02 s)"; exit 1; }
ran "$b" log.Allrun
"$GF_PYTHON" "$GF_ROOT/tests/engine/startup_check.py" "$a" "$b"

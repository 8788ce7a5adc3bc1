#!/bin/bash
# The divided void fraction on the round pipe's O-grid (issue 18 item 1):
# 400 particles at random over a 0.1 m pipe (the uniform insertion: centres
# anywhere the sphere fits, at the wall, where the sphere crosses the
# mesh's polygonal wall, and across the inner block's and the outer
# blocks' interfaces), no settling, 4 fluid steps each written. Passes when
# the case's own check holds (solid volume the fluid sees equal to the
# particles' to 1e-6 at every written time, every particle kept, exchange
# equal and opposite) with no cell at the porosity floor (so the 1e-6 is
# asserted both ways), and the solver's divided model took sampled shares
# for particles touching the O-grid's non-box cells: the figure printed is
# the largest relative gap.
set -u
work="$1"
. "$GF_ROOT/etc/bashrc"; . "$GF_ROOT/etc/caseFunctions"
rm -rf "$work"; mkdir -p "$work"
c="$work/roundPipe3D"
gfCopyCase "$GF_ROOT/tutorials/pneumaticConveying/roundPipe3D" "$c" >/dev/null || exit 1
gfSetParams "$c/caseParameters" nParticles=400 insertion=uniform settleTime=0 \
    pipeLength=0.1 nCellsAxial=25 endTime=2e-4 writeInterval=5e-5 seed=3
(cd "$c" && ./Allrun) >"$work/log.Allrun" 2>&1
cat "$work/log.Allrun" | grep -E "checkRoundPipe|checkMesh|PASS|FAIL"
fail=0
grep -q "^PASS" "$work/log.Allrun" || { echo "FAIL: the case's own check"; fail=1; }
grep -q "solid volume seen by the fluid" "$work/log.Allrun" || { echo "FAIL: no solid volume figure"; fail=1; }
if grep -q "porosity floor" "$work/log.Allrun"; then
    echo "FAIL: cells at the porosity floor: the 1e-6 holds one way only"; fail=1
fi
line=$(grep -m1 "divided void fraction:" "$c/log.voidFractionPimpleFoam")
echo "solver: $line"
ns=$(echo "$line" | sed -n 's/.* \([0-9][0-9]*\) sampled.*/\1/p')
[ -n "$ns" ] && [ "$ns" -gt 0 ] || { echo "FAIL: no particle took sampled shares (the O-grid's outer cells)"; fail=1; }
# where the particles sit: spheres through the mesh's polygonal wall (past
# a chord of the 16-gon) and across the inner square's sides (the box
# cells' and the outer blocks' interface): each must be represented
"$GF_PYTHON" - "$c" <<'PY' || fail=1
import math, os, sys
c = sys.argv[1]
R, a, rp = 0.02, 0.008, 0.0014
pts = [list(map(float, l.split()))[4:7] for l in
       open(os.path.join(c, "DEM", "data.positions")).read().split("Atoms")[1].split("\n") if l.strip()]
def past_chord(y, z):
    # the polygon's inner radius at the particle's angle: chords of 22.5 deg
    t = math.atan2(z, y) % (math.pi / 8) - math.pi / 16
    return math.hypot(y, z) + rp > R * math.cos(math.pi / 16) / math.cos(t)
wall = sum(1 for x, y, z in pts if past_chord(y, z))
inter = sum(1 for x, y, z in pts
            if (abs(abs(y) - a) < rp and abs(z) < a + rp) or (abs(abs(z) - a) < rp and abs(y) < a + rp))
print("positions: %d particles, %d through the mesh's polygonal wall, %d across the inner "
      "block's sides" % (len(pts), wall, inter))
sys.exit(0 if wall >= 10 and inter >= 10 else 1)
PY
# the written times: 4 fluid steps, each written
nt=$(ls "$c"/*/voidfraction 2>/dev/null | grep -vc "/0/voidfraction")
[ "$nt" -ge 4 ] || { echo "FAIL: $nt written times, expected 4"; fail=1; }
[ $fail = 0 ] && echo "PASS: roundPipeConservation" || echo "FAIL: roundPipeConservation"
exit $fail

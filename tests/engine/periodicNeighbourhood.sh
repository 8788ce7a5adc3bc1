#!/bin/bash
# SPEC eq. (11) across translational cyclic patches: the liquid bed's column
# (4 x 4 x 40 cells, cyclic in x and y, inlet and outlet below and above)
# runs 0.004 s with the neighbourhood model, and the void fraction the solver
# wrote then is rebuilt independently from the DEM dump of the same step:
# particle volumes binned by centre, then summed over each cell's
# periodic 3 x 3 x 3 block (the inlet and outlet faces mirror their cells,
# so every block has 27 entries and the weights are exactly 1/27). Passes
# when every cell agrees to 1e-8 (the fields carry 10 digits) and the solid
# volume is conserved. A stencil that stops at the cyclic patches gives
# blocks of 9 to 18 cells next to them, which here is every cell. The
# comparison is refused if a centre lies within the locator's hysteresis
# band (0.02 of the cell size) of a cell face, where the solver may keep a
# particle in the cell it came from.
set -u
work="$1"
. "$GF_ROOT/etc/bashrc"
src="$GF_ROOT/tutorials/validation"
rm -rf "$work"; mkdir -p "$work"
. "$GF_ROOT/etc/caseFunctions"
gfCopyCase "$src/fluidizedBed" "$work/fluidizedBed" >/dev/null || exit 1
gfCopyCase "$src/common" "$work/common" >/dev/null || exit 1
c="$work/fluidizedBed"
sed -i "s/^endTime .*/endTime 0.004;/; s/^writeInterval .*/writeInterval 0.004;/; s/^dumpInterval .*/dumpInterval 0.004;/; s/^averageFrom .*/averageFrom 0.0;/" "$c/caseParameters"
sed -i 's/^voidFractionModel .*/voidFractionModel   neighbourhood;\nneighbourhoodCoeffs { minVoidFraction 0.2; }/' "$c/constant/couplingProperties.in"
# the Allrun's porosity targets do not apply to 0.004 s; only its set-up and run are used
(cd "$c" && ./Allrun B:no:0.05 >log.Allrun 2>&1)
run="$c/run-B-gradPno-Us0.05"
"$GF_PYTHON" - "$run" <<'PY'
import math, os, sys
from granularpost import foamio
run = sys.argv[1]
p = foamio.read_params(os.path.join(run, "caseParameters"))
n, nz = int(p["nxy"]), int(p["nz"])
w, h = p["width"], p["height"]
vcell = (w / n) ** 2 * h / nz
log = open(os.path.join(run, "log.voidFractionPimpleFoam")).read()
if "Selecting voidFractionModel neighbourhood" not in log or "\nEnd" not in log:
    print("FAIL solver did not run the neighbourhood model to the end; see", run)
    sys.exit(1)
step = round(0.004 / (p["dtFluid"] / p["nDem"]))
lines = open(os.path.join(run, "DEM", "post", f"dump.{step}.txt")).read().split("\n")
i = [k for k, l in enumerate(lines) if l.startswith("ITEM: ATOMS")][0]
vs = [[[0.0] * n for _ in range(n)] for _ in range(nz)]
vtot = 0.0
dx, dz = w / n, h / nz
near = 0
for l in lines[i + 1:]:
    if not l.strip():
        continue
    a = l.split()
    x, y, z, r = float(a[2]), float(a[3]), float(a[4]), float(a[8])
    v = 4 / 3 * math.pi * r ** 3
    vtot += v
    vs[min(int(z / h * nz), nz - 1)][int(x / w * n) % n][int(y / w * n) % n] += v
    fx, fy, fz = (x / dx) % 1, (y / dx) % 1, (z / dz) % 1
    near += min(fx, 1 - fx, fy, 1 - fy, fz, 1 - fz) < 0.02
if near:
    print(f"FAIL {near} particle centres lie within the hysteresis band of a cell face: comparison ambiguous")
    sys.exit(1)
# OpenFOAM's blockMesh cell order: x fastest, then y, then z
eps = foamio.read_internal(os.path.join(run, "0.004", "voidfraction"), n * n * nz)
worst = 0.0
for k in range(nz):
    for jy in range(n):
        for ix in range(n):
            s = 0.0
            for dk in (-1, 0, 1):
                kk = min(max(k + dk, 0), nz - 1)  # inlet/outlet: mirror
                for dj in (-1, 0, 1):
                    for di in (-1, 0, 1):
                        s += vs[kk][(ix + di) % n][(jy + dj) % n]
            ref = 1 - s / (27 * vcell)
            worst = max(worst, abs(eps[ix + n * (jy + n * k)] - ref))
gap = foamio.solid_volume_gap(os.path.join(run, "0.004"), n * n * nz, vcell, vtot)
ok = worst < 1e-8 and gap < 1e-6
print(f"{'ok  ' if worst < 1e-8 else 'FAIL'} largest |eps_solver - eps_periodic_block| = {worst:.2e} (target 1e-8)")
print(f"{'ok  ' if gap < 1e-6 else 'FAIL'} solid volume seen by the fluid vs particles {gap:.1e} (target 1e-6)")
print("PASS" if ok else "FAIL")
sys.exit(0 if ok else 1)
PY

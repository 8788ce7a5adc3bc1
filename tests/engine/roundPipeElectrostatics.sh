#!/bin/bash
# Wall electrostatics in the round pipe (issue 18 item 1's option:
# caseParameters wallLambda, fix wall/electrostatic mode cylinder): 400
# particles at random over a 0.1 m vertical pipe, 0.01 s of DEM-only
# settling and two fluid steps (the text dumps are the gas phase's: the
# start is the seeded insertion, DEM/data.positions), once with Lambda 0 and once with Lambda 5.
# Gravity is along the axis, so only the wall force moves the particles
# radially: passes when with Lambda 5 the mean distance from the axis grows
# by more than 1 mm and the mean radial velocity is outward, and with
# Lambda 0 it changes by less than 0.05 mm (the same seeded start).
set -u
work="$1"
. "$GF_ROOT/etc/bashrc"; . "$GF_ROOT/etc/caseFunctions"
rm -rf "$work"; mkdir -p "$work"
for lam in 0 5; do
    c="$work/lambda$lam"
    gfCopyCase "$GF_ROOT/tutorials/pneumaticConveying/roundPipe3D" "$c" >/dev/null || exit 1
    gfSetParams "$c/caseParameters" nParticles=400 insertion=uniform settleTime=0.01 \
        pipeLength=0.1 nCellsAxial=25 endTime=1e-4 writeInterval=5e-5 seed=3 wallLambda=$lam
    # the case's own verdict is not the point (the solids are not carried
    # up after 1e-4 s of gas): the run and its dumps are
    (cd "$c" && ./Allrun) >"$c/log.Allrun" 2>&1
done
grep -m1 "wall/electrostatic" "$work/lambda5/log.liggghts" || { echo "FAIL: no wall/electrostatic fix in the Lambda 5 run"; exit 1; }
"$GF_PYTHON" - "$work" <<'PY'
import glob, os, re, sys
import numpy as np
work = sys.argv[1]
out = {}
for lam in (0, 5):
    files = sorted(glob.glob(os.path.join(work, "lambda%d" % lam, "DEM", "post", "dump.*.txt")),
                   key=lambda f: int(re.findall(r"dump\.(\d+)\.txt", f)[0]))
    if not files:
        print("FAIL: lambda %d: no dumps" % lam); sys.exit(1)
    def read(f):
        lines = open(f).read().split("\n")
        i = [k for k, l in enumerate(lines) if l.startswith("ITEM: ATOMS")][0]
        names = lines[i].split()[2:]
        a = np.array([list(map(float, l.split())) for l in lines[i + 1:] if l.strip()])
        return {n: a[:, k] for k, n in enumerate(names)}
    # the start: the seeded insertion (DEM/data.positions: id type d rho x y z)
    data = open(os.path.join(work, "lambda%d" % lam, "DEM", "data.positions")).read()
    start = np.array([list(map(float, l.split())) for l in data.split("Atoms")[1].split("\n")
                      if l.strip()])
    b = read(files[-1])
    ra, rb = np.hypot(start[:, 5], start[:, 6]), np.hypot(b["y"], b["z"])
    vr = (b["y"] * b["vy"] + b["z"] * b["vz"]) / np.maximum(rb, 1e-12)
    out[lam] = (rb.mean() - ra.mean(), vr.mean(), len(rb))
    print("lambda %d: %d particles, mean distance from the axis %+.3f mm over the run, "
          "mean radial velocity %+.4f m/s" % (lam, len(rb), 1e3 * out[lam][0], out[lam][1]))
ok = out[5][0] > 1e-3 and out[5][1] > 0 and abs(out[0][0]) < 5e-5 and out[0][2] == out[5][2] == 400
print("PASS: roundPipeElectrostatics" if ok else "FAIL: roundPipeElectrostatics")
sys.exit(0 if ok else 1)
PY

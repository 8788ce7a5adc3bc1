#!/bin/bash
# Exact interrupt-and-restart round trip on the vertical pipe: run A goes
# straight from 0 to 0.01 s of coupled flow (writes every 0.005 s); run B is
# the same case stopped at the write at 0.005 s and restarted from it to
# 0.01 s, 100 coupling steps (5e-5 s) after the restart point. A restart
# must continue the run as if it had not stopped: passes when B resumed from
# the DEM restart (no second settling), kept every write and the first
# segment's logs, ended on the same DEM step as A with the same particles,
# every particle's position (by id, from a dedicated full-precision dump)
# within 1e-12 of the domain size of A's and the final fluid fields (U, p,
# phi, voidfraction) within 1e-10 of their largest magnitude.
# With a second argument N (tutorial_restartRoundTrip_np2: 2) both runs
# have caseParameters nProcs N: the resumed segment starts from the
# processor directories' write and the DEM restart file, and the checks
# read the reconstructed case. A third run C is then killed for real
# (SIGTERM to its Allrun's process group, as a terminal's interrupt, after
# its write at 0.005 s is complete), rerun to resume, and held to the same
# targets against A. The 0.005 s between the writes take 0.4 s of wall
# time on an idle machine: the kill must land at once (polled every 0.1 s;
# gfWatchProgress runs its trap without waiting out its sleep).
# Usage: restartRoundTrip.sh WORKDIR [nProcs]
set -u
work="$1"; np="${2:-1}"
. "$GF_ROOT/etc/caseFunctions"
rel=tutorials/pneumaticConveying/verticalPipe
rm -rf "$work"; mkdir -p "$work"
end=0.01
prep() {
    # only the source files (gfCopyCase: tracked files, on the family's
    # template): the source directory may hold earlier outputs
    gfCopyCase "$GF_ROOT/$rel" "$1" >/dev/null || exit 1
    [ -x "$1/Allrun" ] || { echo "FAIL: no tracked Allrun in $rel"; exit 1; }
    gfSetParams "$1/caseParameters" settleTime=0.02 endTime=$2 writeInterval=0.005
    [ "$np" = 1 ] || gfSetParams "$1/caseParameters" nProcs=$np
    # the tutorial's dump has 6 digits: one at every write with all 17
    cat >>"$1/DEM/in.liggghts" <<'EOF'
variable        exactEvery equal round(${writeInterval}/${dtDem})
dump            exact all custom ${exactEvery} DEM/post/exact.*.txt id x y z vx vy vz
dump_modify     exact sort id format "%d %.17g %.17g %.17g %.17g %.17g %.17g"
EOF
}
prep "$work/A" $end
prep "$work/B" 0.005
(cd "$work/A" && GF_RENDER=0 ./Allrun >log.Allrun 2>&1) || { echo "FAIL: run A"; exit 1; }
(cd "$work/B" && GF_RENDER=0 ./Allrun >log.Allrun 2>&1) || { echo "FAIL: run B first segment"; exit 1; }
gfSetParams "$work/B/caseParameters" endTime=$end
(cd "$work/B" && GF_RENDER=0 ./Allrun >log.Allrun2 2>&1) || { echo "FAIL: run B restart"; exit 1; }
if [ "$np" -gt 1 ]; then
    prep "$work/C" $end
    (cd "$work/C" && GF_RENDER=0 exec setsid ./Allrun >log.Allrun 2>&1) &
    cpid=$!
    # the write at 0.005 complete in every processor directory, its DEM
    # restart written (the field files end with OpenFOAM's closing line)
    done5() {
        local k
        for ((k = 0; k < np; k++)); do
            tail -c 200 "$work/C/processor$k/0.005/phi" 2>/dev/null | grep -q '^// \*\*\*' || return 1
        done
        [ -s "$work/C/DEM/restart/couplingTiming.0.005" ]
    }
    # polled every 0.1 s and killed at once (a 0.5 s poll plus 1 s of
    # waiting let an idle CI machine finish a 0.01 s run before the kill)
    for ((n = 0; n < 6000; n++)); do done5 && break; kill -0 $cpid 2>/dev/null || break; sleep 0.1; done
    # the Allrun leads its own process group (setsid): the group is its pid
    kill -TERM -- -"$cpid" 2>/dev/null
    wait $cpid
    (cd "$work/C" && GF_RENDER=0 ./Allrun >log.Allrun2 2>&1) || { echo "FAIL: run C resumed after the kill"; exit 1; }
fi
"$GF_PYTHON" - "$work" "$np" "$end" <<'PY'
import glob, os, re, sys
from granularpost import foamio
w, np, end = sys.argv[1], int(sys.argv[2]), float(sys.argv[3])
ok = True
def check(cond, what):
    global ok
    print(("ok   " if cond else "FAIL ") + what)
    ok = ok and cond
def last_dump(case):
    fs = glob.glob(os.path.join(case, "DEM", "post", "exact.*.txt"))
    f = max(fs, key=lambda p: int(re.findall(r"exact\.(\d+)\.txt", p)[0]))
    L = open(f).read().split("\n")
    i = [k for k, l in enumerate(L) if l.startswith("ITEM: ATOMS")][0]
    box = [tuple(map(float, L[k].split()[:2])) for k in range(i - 3, i)]
    rows = {int(r[0]): [float(v) for v in r[1:]] for r in (l.split() for l in L[i + 1:] if l.strip())}
    return int(L[1]), box, rows
A = os.path.join(w, "A")
sa, box, ra = last_dump(A)
axis = 0  # the pipe case's frame: x along the pipe
size = max(hi - lo for lo, hi in box)
L = box[axis][1] - box[axis][0]
summary = []
for X in ["B", "C"] if np > 1 else ["B"]:
    B = os.path.join(w, X)
    if X == "C":
        segs = [l.split() for l in open(os.path.join(B, "runRecord", "segments")) if l.startswith("end")]
        check(len(segs) == 2 and float(segs[0][1]) < end and segs[0][3] != "complete"
              and segs[1][3] == "complete",
              "C was killed before endTime and resumed (segments %s)"
              % "; ".join(" ".join(e[1:]) for e in segs))
    sb, _, rb = last_dump(B)
    dx = dv = 0.0
    for i in set(ra) & set(rb):
        for k in range(3):
            d = rb[i][k] - ra[i][k]
            if k == axis:  # periodic along the pipe: the nearest image
                d -= L * round(d / L)
            dx = max(dx, abs(d))
            dv = max(dv, abs(rb[i][3 + k] - ra[i][3 + k]))
    vmax = max(max(abs(v) for v in r[3:]) for r in ra.values())
    log = open(os.path.join(B, "log.liggghts")).read()
    check("read_restart" in log and "Created orthogonal box" not in log,
          "%s resumed from the DEM restart (no second settling)" % X)
    check(all(os.path.isdir(os.path.join(B, t)) for t in ("0.005", "0.01")), "%s kept the writes 0.005 and 0.01" % X)
    if np > 1:
        check(all(os.path.isdir(os.path.join(B, "processor%d" % k, t)) for k in range(np)
                  for t in ("0.005", "0.01")), "%s's %d processor directories hold 0.005 and 0.01" % (X, np))
        seg2 = open(os.path.join(B, "log.voidFractionPimpleFoam")).read()
        check(re.search(r"nProcs\s*:\s*%d" % np, seg2) is not None and "Starting time loop" in seg2
              and os.path.isfile(os.path.join(B, "log.reconstructPar")),
              "%s's resumed segment ran on %d ranks and was reconstructed" % (X, np))
    for f in ("log.voidFractionPimpleFoam.1", "log.liggghts.1"):
        check(os.path.isfile(os.path.join(B, f)), "%s: first segment's %s kept" % (X, f))
    check(sa == sb, "%s: final DEM step %d (uninterrupted %d)" % (X, sb, sa))
    check(set(ra) == set(rb), "%s: same particles (%d, uninterrupted %d)" % (X, len(rb), len(ra)))
    print("    %s: max position difference %.3e m = %.3e of the domain size %g m (target 1e-12); "
          "max velocity difference %.3e m/s (%.3e of the largest %.3g m/s)"
          % (X, dx, dx / size, size, dv, dv / vmax, vmax))
    check(dx <= 1e-12 * size, "%s: positions within 1e-12 of the domain size" % X)
    t = foamio.latest_time(A)
    check(t == foamio.latest_time(B), "%s: same final fluid time %s" % (X, t))
    for name in ("U", "p", "phi", "voidfraction"):
        fa = foamio.read_internal(os.path.join(A, t, name))
        fb = foamio.read_internal(os.path.join(B, t, name))
        flat = lambda f: [c for v in f for c in (v if isinstance(v, tuple) else (v,))]
        fa, fb = flat(fa), flat(fb)
        scale = max(max(abs(v) for v in fa), 1e-300)
        dev = max(abs(a - b) for a, b in zip(fa, fb)) / scale if len(fa) == len(fb) else float("inf")
        check(dev <= 1e-10, "%s: final %s within 1e-10 of its largest magnitude (%.3e)" % (X, name, dev))
    summary.append("%s %.3e" % (X, dx / size))
print("restart (nProcs %d): max position difference of the domain size: %s" % (np, ", ".join(summary)))
print("PASS: restartRoundTrip" if ok else "FAIL: restartRoundTrip")
sys.exit(0 if ok else 1)
PY

#!/bin/bash
# The vibrated bed's resume (tutorials/vibratedBed, issue 22): run A goes
# straight through 1.2 s of flow with the base at 3 Hz (writes every 0.6 s);
# run B is the same case stopped at 0.6 s and resumed by a second ./Allrun
# with endTime 1.2. Passes when B resumed from the DEM restart (no second
# settling), its base record (two segments joined) equals A's row by row
# (the base's phase continuous: its law is a function of the step, which
# the restart keeps; LIGGGHTS' own `time` restarts at 0, so the DEM clock
# is step x dt), the beads at the restart and 0.01 s later equal A's within
# 1e-9 m, and both runs pass their own Allrun checks (beads, base, volume,
# analysis). Not bit for bit afterwards: LIGGGHTS does not restore a moving
# mesh's state exactly (2e-7 m after 0.2 s in a DEM-only split, doc/physics.md
# 7 F); the end-of-run gap is printed.
set -u
work="$1"
. "$GF_ROOT/etc/caseFunctions"
rel=tutorials/vibratedBed
rm -rf "$work"; mkdir -p "$work"
prep() {
    gfCopyCase "$GF_ROOT/$rel" "$1" >/dev/null || exit 1
    [ -x "$1/Allrun" ] || { echo "FAIL: no tracked Allrun in $rel"; exit 1; }
    gfSetParams "$1/caseParameters" nParticles=300 settleTime=0.1 endTime=$2 writeInterval=0.6 \
        baseFrequency=3 analysisDiscard=0.02 analysisWindow=0.34 analysisWindows=2 analysisHeights=0.005,0.01
    cat >>"$1/DEM/in.liggghts" <<'EOF'
variable        exactEvery equal round(${writeInterval}/${dtDem})
dump            exact all custom ${exactEvery} DEM/post/exact.*.txt id x y z vx vy vz
dump_modify     exact sort id format "%d %.17g %.17g %.17g %.17g %.17g %.17g"
EOF
}
prep "$work/A" 1.2
prep "$work/B" 0.6
(cd "$work/A" && ./Allrun >log.Allrun 2>&1) || { echo "FAIL: run A"; tail -20 "$work/A/log.Allrun"; exit 1; }
# (B's first segment is too short for the analysis chain's two windows: its
# verdict is not asked for, only its write at 0.6 s)
(cd "$work/B" && ./Allrun >log.Allrun 2>&1)
[ -d "$work/B/0.6" ] || { echo "FAIL: run B first segment"; tail -20 "$work/B/log.Allrun"; exit 1; }
gfSetParams "$work/B/caseParameters" endTime=1.2
(cd "$work/B" && ./Allrun >log.Allrun2 2>&1) || { echo "FAIL: run B resumed"; tail -20 "$work/B/log.Allrun2"; exit 1; }
"$GF_PYTHON" - "$work" <<'PY'
import glob, os, re, sys
from granularpost import foamio
w = sys.argv[1]
A, B = os.path.join(w, "A"), os.path.join(w, "B")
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
    return int(L[1]), {int(r[0]): [float(v) for v in r[1:]] for r in (l.split() for l in L[i + 1:] if l.strip())}
log2 = open(os.path.join(B, "log.Allrun2")).read()
check("resuming from t = 0.6" in log2, "B's second Allrun resumed from t = 0.6")
lig = open(os.path.join(B, "log.liggghts")).read()
check("read_restart" in lig and "Created orthogonal box" not in lig,
      "B's second segment read the DEM restart (no second settling)")
segs = glob.glob(os.path.join(B, "DEM", "post", "base_*.seg"))
check(len(segs) == 2, "B's base record in %d segments (2)" % len(segs))
ra = [l.split() for l in open(os.path.join(A, "DEM", "post", "base.dat")) if not l.startswith("#")]
rb = [l.split() for l in open(os.path.join(B, "DEM", "post", "base.dat")) if not l.startswith("#")]
dz = max(abs(float(a[1]) - float(b[1])) for a, b in zip(ra, rb)) if len(ra) == len(rb) else float("inf")
dt = max(abs(float(a[0]) - float(b[0])) for a, b in zip(ra, rb)) if len(ra) == len(rb) else float("inf")
check(len(ra) == len(rb) and dz == 0 and dt == 0,
      "base record: %d rows (A %d), largest difference %.1e m in z, %.1e s in time (target 0)"
      % (len(rb), len(ra), dz, dt))
def dump(case, step):
    L = open(os.path.join(case, "DEM", "post", "dump.%d.txt" % step)).read().split("\n")
    i = [k for k, l in enumerate(L) if l.startswith("ITEM: ATOMS")][0]
    return {int(r[0]): [float(v) for v in r[1:4]] for r in (l.split() for l in L[i + 1:] if l.strip())}
def gap(a, b):
    return max(abs(a[i][k] - b[i][k]) for i in a for k in range(3)) if set(a) == set(b) else float("inf")
# the restart at flow time 0.6 s: DEM step (settleTime + 0.6) / dt
dt = 2e-4 / 20
s0 = round((0.1 + 0.6) / dt)
for lag in (0, 1000):
    g = gap(dump(A, s0 + lag), dump(B, s0 + lag))
    check(g <= 1e-9, "beads %g s after the restart within 1e-9 m of A's (%.1e m; 9-digit dumps)"
          % (lag * dt, g))
sa, pa = last_dump(A)
sb, pb = last_dump(B)
check(sa == sb and set(pa) == set(pb), "final DEM step %d (A %d), %d beads" % (sb, sa, len(pb)))
# not asked: after 0.6 s the runs have parted (chaotic growth of the
# restart's perturbation, doc/physics.md 7 F); printed for the record
print("    at the end (0.6 s after the restart) the beads differ by up to %.1e m" % gap(pa, pb))
t = foamio.latest_time(A)
check(t == foamio.latest_time(B), "same final fluid time %s" % t)
for c in (A, B):
    txt = open(os.path.join(c, "log.Allrun2" if c == B else "log.Allrun")).read()
    check("PASS: " in txt, "%s: its own Allrun checks pass" % os.path.basename(c))
print("PASS: vibratedRestart" if ok else "FAIL: vibratedRestart")
sys.exit(0 if ok else 1)
PY

#!/bin/bash
# The solver log follows pimpleFoam's conventions and stays small: the
# vertical pipe for 0.02 s (400 fluid steps) prints the full step block
# (Time =, solver performance, continuity, Courant number, ExecutionTime)
# at the first step, every logInterval (0.01 s) and the last
# step only, keeps the progress lines and the end-of-run reports, and
# OpenFOAM's foamLog extracts the Time, Ux, Uy, p and executionTime series
# from it; the solverInfo function object has every step's residuals; with
# logEveryStep yes every step prints its block.
set -u
work="$1"
. "$GF_ROOT/etc/caseFunctions"
src="$GF_ROOT/tutorials/pneumaticConveying/verticalPipe"
rm -rf "$work"; mkdir -p "$work"
for c in default every; do
    gfCopyCase "$src" "$work/$c" >/dev/null || exit 1
    gfSetParams "$work/$c/caseParameters" settleTime=0.02 endTime=0.02 writeInterval=0.01
done
gfSetParams "$work/every/caseParameters" endTime=0.005 writeInterval=0.005
sed -i 's/^logEveryStep .*/logEveryStep yes;/' "$work/every/system/controlDict"
for c in default every; do
    (cd "$work/$c" && GF_RENDER=0 ./Allrun >log.Allrun 2>&1) ||
        { tail -5 "$work/$c/log.Allrun"; echo "FAIL: solverLog ($c run)"; exit 1; }
done
"$GF_PYTHON" - "$work" "$GF_FOAM_SRC/bin/foamLog" <<'PY'
import os, re, subprocess, sys
work, foamlog = sys.argv[1], sys.argv[2]
ok = True
def check(cond, what):
    global ok
    print(("ok   " if cond else "FAIL ") + what)
    ok = ok and cond

def series(case):
    """foamLog's Time, Ux, Uy, p and executionTime series of the case's log"""
    r = subprocess.run([foamlog, "log.voidFractionPimpleFoam"], cwd=case,
                       capture_output=True, text=True)
    out = {}
    for name in ("Time", "Ux", "Uy", "p", "executionTime"):
        f = os.path.join(case, "logs", name + "_0")
        out[name] = [l.split() for l in open(f)] if os.path.isfile(f) else []
    return r.returncode, out

c = os.path.join(work, "default")
logf = os.path.join(c, "log.voidFractionPimpleFoam")
log = open(logf).read()
size = os.path.getsize(logf)
times = re.findall(r"^Time = (\S+)$", log, re.M)
check(times == ["5e-05", "0.01", "0.02"], "full blocks at the first step, 0.01 s and the end: %s" % times)
n = {k: len(re.findall(p, log, re.M)) for k, p in (
    ("exec", r"^ExecutionTime = [0-9.eE+-]+ s  ClockTime = [0-9.eE+-]+ s$"),
    ("solve", r"^\w+:  Solving for (Ux|Uy|p), Initial residual = "),
    ("cont", r"^time step continuity errors : sum local = "),
    ("courant", r"^Courant Number mean: \S+ max: \S+$"),
    ("pimple", r"^PIMPLE: iteration"),
    ("dem", r"^Loop time of "))}
check(n == {"exec": 3, "solve": 12, "cont": 6, "courant": 3, "pimple": 3, "dem": 4},
      "per-step lines only in the three blocks (and the settling run's loop time): %s" % n)
check(re.search(r"^Progress: t = 0.02 s \(100 %\), wall \d+ s, ETA 0 s, continuity \S+$", log, re.M)
      is not None, "progress line in its format")
check(re.search(r"^Coupling timing \(max over ranks\) after 400 coupling steps, wall \S+ s, "
                r"cpu \(all ranks\) \S+ s:$", log, re.M) is not None, "timing report")
check(re.search(r"^Guards: largest overlap \S+ of the smaller radius", log, re.M) is not None
      and log.rstrip().endswith("End"), "guard summary and End")
check(size < 20000, "log %d bytes for 400 steps (every step's block: about 420 kB)" % size)
sfile = os.path.join(c, "postProcessing", "solverInfo", "0", "solverInfo.dat")
rows = [l.split() for l in open(sfile) if not l.startswith("#")] if os.path.isfile(sfile) else []
check(len(rows) == 400, "solverInfo has every step's residuals (%d rows)" % len(rows))
rc, s = series(c)
check(rc == 0 and all(len(v) == 3 for v in s.values()),
      "foamLog extracts Time, Ux, Uy, p, executionTime (%s)" % {k: len(v) for k, v in s.items()})
if rows and s["p"] and s["Ux"]:
    # first step: the log's and solverInfo's first U and p solve agree
    check(float(rows[0][2]) == float(s["Ux"][0][1]) and float(rows[0][10]) == float(s["p"][0][1]),
          "solverInfo's first row matches the log's first block")

e = os.path.join(work, "every")
elog = open(os.path.join(e, "log.voidFractionPimpleFoam")).read()
check(len(re.findall(r"^Time = ", elog, re.M)) == 100, "logEveryStep yes: a block every step (100)")
rc, s = series(e)
check(rc == 0 and len(s["Time"]) == 100 and len(s["executionTime"]) == 100,
      "foamLog: 100 samples with logEveryStep yes")
print("PASS: solverLog" if ok else "FAIL: solverLog")
sys.exit(0 if ok else 1)
PY

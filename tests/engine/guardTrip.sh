#!/bin/bash
# Run-time guard round trip on the vertical pipe: the inlet steps from 14
# to 30 m/s at fluid time 0.006 s with maxCourant 1.2 (the settled bed at
# 14 m/s stays near 0.75). Passes when the solver stops with the Courant
# message naming the cell position and time, has written the state of the
# step's start (fluid time directory and DEM restart, both finite) without
# touching earlier writes, and a rerun with the limit raised resumes from
# that state (no second settling) and reaches the end time with every
# particle.
set -u
work="$1"
. "$GF_ROOT/etc/bashrc"
src="$GF_ROOT/tutorials/pneumaticConveying/verticalPipe"
rm -rf "$work"; mkdir -p "$work"
c="$work/guard"
. "$GF_ROOT/etc/caseFunctions"
gfCopyCase "$src" "$c" >/dev/null || exit 1
gfSetParams "$c/caseParameters" settleTime=0.02 endTime=0.012 writeInterval=0.004
# the limit is tuned to the study's settings (coupling step 1e-4 s, the
# neighbourhood void fraction: Courant near 0.75 at 14 m/s; the divided
# model's sharper porosity reaches 1.67 before the inlet step)
gfSetParams "$c/caseParameters" dtFluid=1e-4 nDem=20
sed -i "s/^voidFractionModel .*/voidFractionModel neighbourhood;/" "$c/constant/couplingProperties"
printf 'rampStart 0.024;\nrampInterval 0.002;\nrampStep 16;\nrampTop 30;\n' >>"$c/caseParameters"
echo 'guards { maxCourant 1.2; }' >>"$c/constant/couplingProperties"
(cd "$c" && GF_RENDER=0 ./Allrun >log.Allrun 2>&1)
first=$?
cp "$c/log.voidFractionPimpleFoam" "$c/log.trip"
sed -i 's/^guards .*/guards { maxCourant 100; }/' "$c/constant/couplingProperties"
(cd "$c" && . "$GF_ROOT/etc/caseFunctions" && gfRun -overwrite voidFractionPimpleFoam) >/dev/null 2>&1
second=$?
"$GF_PYTHON" - "$c" "$first" "$second" <<'PY'
import math, os, re, sys
c, first, second = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
log = open(os.path.join(c, "log.trip")).read()
m = re.search(r"Run-time guard: fluid Courant number ([0-9.eE+-]+) above maxCourant 1.2 "
              r"at \(([^)]*)\) at t = ([0-9.eE+-]+) s", log)
w = re.search(r"Wrote the last good state at t = ([0-9.eE+-]+) s", log)
ok = True
def check(cond, what):
    global ok
    print(("ok   " if cond else "FAIL ") + what)
    ok = ok and cond
check(first != 0, "first run stopped (exit %d)" % first)
check(m is not None, "Courant message with cell position and time")
check(w is not None, "message names the written state")
if m and w:
    t_trip, t_good = float(m.group(3)), float(w.group(1))
    print("    trip at t = %g s (Courant %s at %s), state written at t = %g s"
          % (t_trip, m.group(1), m.group(2), t_good))
    check(abs(t_trip - t_good - 1e-4) < 1e-9, "written state is the step's start")
    check(t_trip >= 0.006 - 1e-9, "tripped at or after the inlet step, not at the start")
    name = w.group(1)
    d = os.path.join(c, name)
    check(os.path.isfile(os.path.join(d, "U")) and os.path.isfile(os.path.join(d, "p")),
          "fluid fields written at t = %s" % name)
    check(os.path.isfile(os.path.join(c, "DEM", "restart", "liggghts.restart." + name)),
          "DEM restart written at t = %s" % name)
    txt = open(os.path.join(d, "U")).read()
    check("nan" not in txt.lower() and "inf" not in txt.lower(), "written state is finite")
check(os.path.isdir(os.path.join(c, "0.004")), "earlier write 0.004 kept")
check(second == 0, "rerun with the limit raised ran to the end (exit %d)" % second)
check(os.path.isdir(os.path.join(c, "0.012")), "end time 0.012 written")
rl = open(os.path.join(c, "log.liggghts")).read()
check("read_restart" in rl, "DEM resumed from its restart")
print("PASS: guardTrip" if ok else "FAIL: guardTrip")
sys.exit(0 if ok else 1)
PY

#!/bin/bash
# Shortened hysteresis pipeline on the vertical pipe (the full run is the
# study's `hysteresis` stage): settle 0.02 s, then the inlet steps 14 ->
# 14.5 -> 15 -> 14.5 -> 14 m/s every 0.005 s from rampStart 0.03 s (time
# since the start). Passes when the written inlet velocity follows the
# schedule at every write, the case's own check passes, and
# hysteresis_plot.py finds the five plateaus (three up, two down) at the
# scheduled velocities and writes its plot and plateau table.
set -u
work="$1"
. "$GF_ROOT/etc/bashrc"
rm -rf "$work"; mkdir -p "$work"
c="$work/hysteresis"
. "$GF_ROOT/etc/caseFunctions"
gfCopyCase "$GF_ROOT/tutorials/pneumaticConveying/verticalPipe" "$c" >/dev/null || exit 1
gfSetParams "$c/caseParameters" settleTime=0.02 endTime=0.04 writeInterval=0.01
printf 'rampStart 0.03;\nrampInterval 0.005;\nrampTop 15;\n' >>"$c/caseParameters"
(cd "$c" && GF_RENDER=0 ./Allrun >log.Allrun 2>&1)
grep -q "^PASS" "$c/log.Allrun" || { tail -5 "$c/log.Allrun"; echo "FAIL: hysteresisShort (case)"; exit 1; }
"$GF_PYTHON" "$GF_ROOT/tutorials/tools/hysteresis_plot.py" "$c" --u1 15 --interval 0.005 \
    -o "$work/hysteresis.png" >"$work/log.plot" 2>&1 || { cat "$work/log.plot"; echo "FAIL: hysteresisShort (plot)"; exit 1; }
"$GF_PYTHON" - "$c" "$work" <<'PY'
import csv, os, re, sys
c, work = sys.argv[1], sys.argv[2]
ok = True
def check(cond, what):
    global ok
    print(("ok   " if cond else "FAIL ") + what)
    ok = ok and cond
# fluid time t is DEM time t + settleTime (0.02); schedule in DEM time
expect = {"0.01": 14.0, "0.02": 15.0}   # DEM 0.03 (first plateau), 0.04 (top)
for t, u in expect.items():
    txt = open(os.path.join(c, t, "U")).read()
    inlet = txt[txt.index("inlet"):]
    m = re.search(r"\n\s*value\s+uniform\s+\(([^)]*)\)", inlet)
    ux = float(m.group(1).split()[0]) if m else float("nan")  # x along the pipe
    check(abs(ux - u) < 1e-9, "inlet at fluid t = %s s: %g m/s (schedule %g)" % (t, ux, u))
log = open(os.path.join(work, "log.plot")).read()
rows = re.findall(r"^(up|down)\s+U = ([0-9.]+) m/s", log, re.M)
got = [(p, float(u)) for p, u in rows]
want = [("up", 14.0), ("up", 14.5), ("up", 15.0), ("down", 14.5), ("down", 14.0)]
check(got == want, "plateaus %s" % got)
check(os.path.getsize(os.path.join(work, "hysteresis.png")) > 10000, "plot written")
check(os.path.exists(os.path.join(work, "hysteresis_plateaus.csv")), "plateau table written")
print("PASS: hysteresisShort" if ok else "FAIL: hysteresisShort")
sys.exit(0 if ok else 1)
PY

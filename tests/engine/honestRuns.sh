#!/bin/bash
# What a user sees when a case is rerun, changed, broken or interrupted, on
# a short vertical pipe (0.02 s settling, 0.005 s of gas, writes every
# 0.0025 s). Each check prints ok
# or FAIL; the test passes when all do:
#  - a second ./Allrun finds the case complete, computes nothing, re-checks
#  - a changed parameter or dictionary is refused, named, nothing touched
#  - endTime extended: resumes, keeps the first segment's log
#  - a time directory cut short by a kill is set aside, the run resumes
#  - a misspelt key stops before anything runs, naming file and key
#  - a solver that advances no step cannot PASS
#  - LIGGGHTS' own error line reaches the terminal
#  - a case path with a space (OpenFOAM cannot take one) is refused
#  - a second Allrun in the same case is stopped by the lock
#  - -help prints usage and runs nothing; a bad option is named
#  - a case copied out of the tree finds the suite (or says how)
#  - a non-root user runs a case it owns
#  - a full disk is named; after freeing space the run resumes to PASS
set -u
work="$1"
. "$GF_ROOT/etc/bashrc"
. "$GF_ROOT/etc/caseFunctions"
rm -rf "$work"; mkdir -p "$work"
c="$work/vp"
gfCopyCase "$GF_ROOT/tutorials/pneumaticConveying/verticalPipe" "$c" >/dev/null || exit 1
gfSetParams "$c/caseParameters" settleTime=0.02 endTime=0.005 writeInterval=0.0025
export GF_RENDER=0
fails=0
check() {
    if eval "$2"; then echo "ok   $1"; else echo "FAIL $1"; fails=$((fails + 1)); fi
}
run() { (cd "$c" && ./Allrun "$@") >"$work/out" 2>&1; echo $? >"$work/rc"; }
out() { grep -q -- "$1" "$work/out"; }
rc() { [ "$(cat "$work/rc")" = "$1" ]; }
# every file of the case but the ones the test edits: path, size, time
snapshot() { (cd "$c" && find . -type f ! -name caseParameters ! -name couplingProperties ! -name '.Allrun*' -printf '%p %s %T@\n' | sort); }

run
check "first run passes" 'rc 0 && out "^PASS: vp"'
check "the run record counts its steps" 'out "100 fluid steps computed in 1 segment"'

run
check "a second Allrun: complete, nothing computed, re-checked" \
    'rc 0 && out "complete: the outputs reach endTime" && out "^PASS" && [ ! -e "$c/log.voidFractionPimpleFoam.1" ]'

before=$(snapshot)
gfSetParams "$c/caseParameters" Ugas=19
run
check "a changed parameter is refused and named" 'rc 2 && out "Ugas 14 -> 19" && out "Allrun -fresh" && out "^FAIL"'
check "  ... and nothing earlier was touched" '[ "$(snapshot)" = "$before" ]'
gfSetParams "$c/caseParameters" Ugas=14
sed -i 's/^dragModel .*/dragModel           ErgunWenYu;/' "$c/constant/couplingProperties"
run
check "a changed dictionary is refused and the change shown" 'rc 2 && out "couplingProperties changed" && out "ErgunWenYu"'
sed -i 's/^dragModel .*/dragModel           DiFelice;/' "$c/constant/couplingProperties"

gfSetParams "$c/caseParameters" endTime=0.01
# a kill while the last write was on its way: its pressure file cut short
head -c 300 "$c/0.005/p" >"$c/p.cut" && mv "$c/p.cut" "$c/0.005/p"
run
check "a half-written time directory is set aside with a message" \
    'out "time 0.005 is an incomplete write (p cut short" && [ -f "$c/runRecord/incomplete/0.005/p" ]'
check "  ... the run resumes from the write before it and passes" \
    'rc 0 && out "resuming from t = 0.0025" && out "^PASS" && out "in 2 segments"'
cp "$work/out" "$work/out.halfWritten"
full_kb=$(du -sk "$c" | cut -f1)   # what a run to 0.01 s writes
check "  ... the first segment's solver log is kept" '[ -f "$c/log.voidFractionPimpleFoam.1" ]'

before=$(snapshot)
echo "rampStrat 3.5;" >>"$c/caseParameters"
run
check "a misspelt key stops before anything runs" \
    'rc 2 && out "caseParameters:[0-9]*: unknown keyword rampStrat; did you mean rampStart" && [ "$(snapshot)" = "$before" ]'
cp "$work/out" "$work/out.badKey"
sed -i '/^rampStrat/d' "$c/caseParameters"

# a solver that returns without a step (here a stand-in on PATH)
mkdir -p "$work/stub"
printf '#!/bin/sh\necho "stand-in solver: no step"\nexit 0\n' >"$work/stub/voidFractionPimpleFoam"
chmod +x "$work/stub/voidFractionPimpleFoam"
(PATH="$work/stub:$PATH" run -fresh)
check "a solver that advances 0 steps cannot PASS" 'rc 1 && out "advanced 0 fluid steps" && ! out "^PASS"'

# OpenFOAM cannot take a path with a space: said before anything runs
sp="$work/with space"; mkdir -p "$sp"
gfCopyCase "$c" "$sp/vp" >/dev/null
(cd "$sp/vp" && ./Allrun) >"$work/out" 2>&1; echo $? >"$work/rc"
check "a case path with a space is refused and explained" 'rc 2 && out "contains a space" && [ ! -d "$sp/vp/runRecord" ]'

# a LIGGGHTS input error: its own ERROR line must reach the terminal
sed -i 's/^fix             integr/fix             bogus all no\/such\/style\nfix             integr/' "$c/DEM/in.liggghts"
grep -q "no/such/style" "$c/DEM/in.liggghts" || echo "(could not edit the DEM input)"
run -fresh
check "LIGGGHTS' error line reaches the terminal" 'rc 1 && out "ERROR: .*[Ff]ix style" && out "^FAIL"'
cp "$GF_ROOT/tutorials/pneumaticConveying/pipe/DEM/in.liggghts" "$c/DEM/in.liggghts"

(cd "$c" && exec 9>>.Allrun.lock && flock 9 && sleep 20) &
holder=$!
sleep 1
run -fresh
check "a second Allrun in the same case is stopped by the lock" 'rc 1 && out "another Allrun is running"'
kill $holder 2>/dev/null; wait $holder 2>/dev/null

(cd "$c" && ./Allclean)
run -help
check "-help prints usage and runs nothing" 'rc 0 && out "fresh" && [ ! -d "$c/runRecord" ] && [ ! -d "$c/constant/polyMesh" ]'
run -frsh
check "a bad option is named" 'rc 2 && out "unknown argument .-frsh."'

# out of the tree, without GF_ROOT: found through Allwmake's record, or told
home="$work/home"; mkdir -p "$home/.config/granular-suite"
echo "$GF_ROOT" >"$home/.config/granular-suite/root"
(cd "$c" && env -u GF_ROOT HOME="$home" XDG_CONFIG_HOME= ./Allrun -help) >"$work/out" 2>&1
check "a copied case finds the suite without GF_ROOT" 'out "Common options"'
(cd "$c" && env -u GF_ROOT HOME="$work/nohome" XDG_CONFIG_HOME= ./Allrun) >"$work/out" 2>&1
check "  ... or says how to" 'out "cannot find the suite: run its Allwmake, or source"'

# another user (no source tree of OpenFOAM of their own, no write access to
# the suite): runs a copy of the case it owns
if [ "$(id -u)" = 0 ] && id nobody >/dev/null 2>&1; then
    u="$work/user"; gfCopyCase "$c" "$u" >/dev/null; chown -R nobody "$u"
    runuser -u nobody -- env GF_ROOT="$GF_ROOT" HOME=/nonexistent GF_RENDER=0 bash -c "cd '$u' && ./Allrun" >"$work/out" 2>&1
    echo $? >"$work/rc"
    check "a non-root user runs a case of its own" 'rc 0 && out "^PASS"'
else
    echo "skip a non-root user: not running as root"
fi

# a full disk: the case on a small tmpfs
mnt="$work/disk"; mkdir -p "$mnt"
# sized to fill after the first writes of gas flow (most of the bytes are
# particle dumps, written evenly in time)
if mount -t tmpfs -o size=$((full_kb * 85 / 100))k tmpfs "$mnt" 2>/dev/null; then
    gfCopyCase "$c" "$mnt/vp" >/dev/null
    gfSetParams "$mnt/vp/caseParameters" endTime=0.01
    (cd "$mnt/vp" && ./Allrun) >"$work/out" 2>&1; echo $? >"$work/rc"
    check "a full disk is named" '! rc 0 && out "disk holding .* is full" && ! out "^PASS"'
    mount -o remount,size=60m "$mnt"
    (cd "$mnt/vp" && ./Allrun) >"$work/out" 2>&1; echo $? >"$work/rc"
    check "  ... after freeing space the run resumes and passes" 'rc 0 && out "^PASS" && out "resuming from t = 0.00"'
    cp "$work/out" "$work/out.disk"
    umount "$mnt"
else
    echo "skip a full disk: this machine does not allow a tmpfs mount"
fi

echo "honestRuns: $fails failed"
[ $fails = 0 ] && echo "PASS: honestRuns" || { echo "FAIL: honestRuns"; exit 1; }

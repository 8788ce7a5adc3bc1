#!/bin/bash
# A wall-electrostatic tutorial (scene C or D, issue 20) on a short window:
# runs it through runCase.sh (its Allrun's own checks, the electrostatic
# ones included, must PASS), then shows that those checks can fail: the
# recorded electrostatic force off by 1e-8 of the group's weight M g in one
# budget line (1e-8/Lambda of Lambda M g, above the 1e-10 target for
# Lambda up to 100),
# one particle missing from a position dump, and the momentum budget
# without the electrostatic force (the check's printed figure, about
# Lambda for constant mode) must each give FAIL.
# Usage: electrostaticShort.sh CASE WORK [key=value ...]
set -u
case="$1"; top="$2"; shift 2
"$(dirname "$0")/runCase.sh" "$case" "$top" "$@" || { echo "FAIL: the tutorial's Allrun did not PASS"; exit 1; }
. "$GF_ROOT/etc/bashrc"
work="$top/$(basename "$case")"
cd "$work" || exit 1
check() { "$GF_PYTHON" "$GF_ROOT/tutorials/pneumaticConveying/checkConveying.py" . >"$1" 2>&1; }
rc=0
b=$(ls DEM/post/budget_*.dat | head -1)
d=$(ls DEM/post/elec.*.txt | sort -t. -k2 -n | tail -1)
s=${d##*elec.}; s=${s%.txt}
cp "$b" "$b.orig"
# Fel_y (column 10) plus 1e-8 M g (M column 2) on the line of the last position dump's step
awk -v s="$s" '$1 == s { $10 = sprintf("%.17g", $10 + 1e-8 * $2 * 9.81) } { print }' "$b.orig" >"$b"
cmp -s "$b" "$b.orig" && { echo "FAIL: no budget line at step $s to alter"; exit 1; }
if check log.tamperForce; then echo "FAIL: an error of 1e-8 M g in the electrostatic force passed the check"; rc=1
else echo "tamper electrostatic force: check fails as it must: $(grep -m1 'wall force on the group' log.tamperForce)"; fi
cp "$b.orig" "$b"; rm "$b.orig"
cp "$d" "$d.orig"
# the last particle's line gone, and the atom count with it (a readable dump)
head -n -1 "$d.orig" | awk 'prev == "ITEM: NUMBER OF ATOMS" { $0 = $0 - 1 } { prev = $0; print }' >"$d"
if check log.tamperDump; then echo "FAIL: a missing particle passed the check"; rc=1
else echo "tamper position dump: check fails as it must: $(grep -m1 'particles kept' log.tamperDump)"; fi
mv "$d.orig" "$d"
check log.recheck || { echo "FAIL: the restored run no longer passes"; rc=1; }
grep -m1 "momentum budget" log.recheck
[ $rc = 0 ] && echo "PASS: $(basename "$case") short run and its failing variants"
exit $rc

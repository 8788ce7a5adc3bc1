#!/bin/bash
# Runs a tutorial case in a scratch copy (the source tree stays clean),
# optionally overriding caseParameters entries: runCase.sh CASE WORK [key=value ...]
# Passes when the case's Allrun ends with PASS.
set -u
case="$1"; work="$2"; shift 2
rm -rf "$work"; mkdir -p "$(dirname "$work")"
cp -r "$case" "$work"
# validation checkers import the shared references from ../common
[ -d "$(dirname "$case")/common" ] && cp -r "$(dirname "$case")/common" "$(dirname "$work")/"
rm -rf "$work"/run-* "$work"/run "$work"/log.*
for kv in "$@"; do
    k="${kv%%=*}"; v="${kv#*=}"
    grep -q "^$k[[:space:]]" "$work/caseParameters" ||
        { echo "runCase: no key $k in $work/caseParameters"; exit 2; }
    sed -i "s|^$k[[:space:]].*|$k $v;|" "$work/caseParameters"
done
out="$work/log.Allrun"
(cd "$work" && ./Allrun) 2>&1 | tee "$out"
grep -q "^PASS" "$out"

#!/bin/bash
# Runs a tutorial case in a scratch copy (the source tree stays clean),
# optionally overriding caseParameters entries: runCase.sh CASE WORK [key=value ...]
# Passes when the case's Allrun ends with PASS.
set -u
case="$1"; work="$2"; shift 2
. "$GF_ROOT/etc/bashrc"; . "$GF_ROOT/etc/caseFunctions"
rm -rf "$work"; mkdir -p "$(dirname "$work")"
# the case's source files only, whatever earlier runs left in the tree
gfCopyCase "$case" "$work" || exit 1
# validation checkers import the shared references from ../common
if [ -d "$(dirname "$case")/common" ]; then
    rm -rf "$(dirname "$work")/common"
    gfCopyCase "$(dirname "$case")/common" "$(dirname "$work")/common" || exit 1
fi
for kv in "$@"; do
    k="${kv%%=*}"; v="${kv#*=}"
    grep -q "^$k[[:space:]]" "$work/caseParameters" ||
        { echo "runCase: no key $k in $work/caseParameters"; exit 2; }
    sed -i "s|^$k[[:space:]].*|$k $v;|" "$work/caseParameters"
done
out="$work/log.Allrun"
(cd "$work" && ./Allrun) 2>&1 | tee "$out"
grep -q "^PASS" "$out"

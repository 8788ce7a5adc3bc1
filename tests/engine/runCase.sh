#!/bin/bash
# Runs a tutorial case in a scratch copy (the source tree stays clean),
# optionally overriding caseParameters entries: runCase.sh CASE WORK [key=value ...]
# The copy is WORK/<case name>, beside its own copy of the family's common/
# (so tests running at once share nothing). Passes when the case's Allrun
# ends with PASS.
set -u
case="$1"; top="$2"; shift 2
. "$GF_ROOT/etc/bashrc"; . "$GF_ROOT/etc/caseFunctions"
rm -rf "$top"; mkdir -p "$top"
work="$top/$(basename "$case")"
# the case's source files only, whatever earlier runs left in the tree
gfCopyCase "$case" "$work" || exit 1
# validation cases read the family's shared files from ../common
if [ -d "$(dirname "$case")/common" ]; then
    gfCopyCase "$(dirname "$case")/common" "$top/common" || exit 1
fi
# (a key the case does not list is appended; the case's schema refuses an
# unknown one before anything runs)
[ $# = 0 ] || gfSetParams "$work/caseParameters" "$@"
out="$work/log.Allrun"
(cd "$work" && ./Allrun) 2>&1 | tee "$out"
grep -q "^PASS" "$out"

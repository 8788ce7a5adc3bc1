#!/bin/bash
# parallelConsistency reads ../fluidizedBed: copy both into the scratch tree
set -u
src="$1"; work="$2"
. "$GF_ROOT/etc/bashrc"; . "$GF_ROOT/etc/caseFunctions"
rm -rf "$work"; mkdir -p "$work"
for c in common fluidizedBed parallelConsistency; do
    gfCopyCase "$src/$c" "$work/$c" >/dev/null || exit 1
done
(cd "$work/parallelConsistency" && ./Allrun) 2>&1 | tee "$work/log.Allrun"
grep -q "^PASS" "$work/log.Allrun"

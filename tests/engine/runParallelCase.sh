#!/bin/bash
# parallelConsistency reads ../fluidizedBed: copy both into the scratch tree
set -u
src="$1"; work="$2"
rm -rf "$work"; mkdir -p "$work"
cp -r "$src/common" "$src/fluidizedBed" "$src/parallelConsistency" "$work/"
rm -rf "$work"/fluidizedBed/run-* "$work"/parallelConsistency/run-*
(cd "$work/parallelConsistency" && ./Allrun) 2>&1 | tee "$work/log.Allrun"
grep -q "^PASS" "$work/log.Allrun"

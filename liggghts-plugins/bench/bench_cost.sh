#!/bin/bash
# Prints the loop time of a 1000-sphere DEM run without and with each plugin
# style, and each style's share of the loop: (T_with - T_without) / T_with.
# LIGGGHTS 3.8 books fix time under "Other", so the share is measured by
# difference. usage: bench_cost.sh [granularDEM] [repeats]
EXE=${1:-$(dirname "$0")/../../platforms/bin/granularDEM}
REP=${2:-3}
IN=$(cd "$(dirname "$0")" && pwd)/bench.in
WORK=$(mktemp -d)
cd "$WORK" || exit 1
loop() { # best of REP runs: loop time of the second (timed) run
  local best=""
  for r in $(seq "$REP"); do
    t=$("$EXE" -in "$IN" -log none "$@" 2>&1 | awk '/^Loop time/{t=$4} END{print t}')
    if [ -z "$best" ] || awk "BEGIN{exit !($t < $best)}"; then best=$t; fi
  done
  echo "$best"
}
base=$(loop)
printf "%-40s %10s %8s\n" "case (1000 spheres, 20000 steps)" "loop [s]" "share"
if command -v liggghts >/dev/null; then
  # registering the styles adds no per-step work: same scene, stock binary
  stock=$(EXE=liggghts loop)
  printf "%-40s %10.3f %7.1f%%\n" "stock liggghts, no plugin style" "$stock" \
    "$(awk "BEGIN{print 100*($base-$stock)/$base}")"
fi
printf "%-40s %10.3f %8s\n" "granularDEM, no plugin style" "$base" "-"
while read -r name args; do
  t=$(loop $args)
  printf "%-40s %10.3f %7.1f%%\n" "$name" "$t" "$(awk "BEGIN{print 100*($t-$base)/$t}")"
done <<'CASES'
wall/electrostatic_constant -var elec 1
wall/electrostatic_twowalls -var elec 2
wall/electrostatic_constant+coulomb -var elec 3
rolling/cdt_(pp+5_walls,_law_own) -var roll 1
rolling/cdt_(pp+5_walls,_law_relative) -var roll 2
breakage/ghadiri_(no_events) -var brk 1
all_three -var elec 1 -var roll 1 -var brk 1
CASES
rm -rf "$WORK"

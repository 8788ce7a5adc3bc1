#!/bin/bash
# Benchmark (prints figures, not a test): the speed figures of the README in
# one run.
#   1. the vertical scene (SPEC 7 A, 1000 particles, 14 m/s) at the case's
#      defaults: CPU per simulated second, DEM particle-steps per second,
#      coupling stages' share, fluid step against icoFoam's on the same mesh,
#      peak memory (tests/bench/verticalPipe.sh);
#   2. the same scene with 20 000 particles in a pipe 4 m long and 0.16 m
#      wide (40 x 1000 cells, solid fraction 0.13): peak memory and cost per
#      step over a short window;
#   3. the DPMFoam peer benchmark at DPMFoam's fluid step: the suite's CPU
#      time against DPMFoam's over the same window and mesh
#      (tutorials/peerBenchmark/DPMFoamVerticalPipe).
# Usage: tests/bench/speed.sh [workdir] [coupled seconds of part 1]
cd "$(dirname "${BASH_SOURCE[0]}")/../.." || exit 1
. etc/bashrc
. etc/caseFunctions
work="${1:-$GF_ROOT/build/bench/speed}"
tend="${2:-1.0}"
rm -rf "$work"; mkdir -p "$work"
echo "== 1. vertical scene, 1000 particles, $tend s of gas flow"
tests/bench/verticalPipe.sh "$work/vertical1000" 1 "$tend"
echo "== 2. 20 000 particles (4 m x 0.16 m pipe, 40 x 1000 cells), 0.01 s settling + 0.01 s of gas flow"
tests/bench/verticalPipe.sh "$work/vertical20000" 1 0.01 nParticles=20000 \
    pipeLength=4 pipeWidth=0.16 nCellsX=1000 nCellsY=40 settleTime=0.01 |
    grep -v "icoFoam\|fluid step / icoFoam"
echo "== 3. DPMFoam peer benchmark (same window, mesh and fluid step)"
peer="$work/peer"
# its tracked files only (no earlier run-* directories or results)
gfCopyCase tutorials/peerBenchmark/DPMFoamVerticalPipe "$peer" >/dev/null || exit 1
(cd "$peer" && ./Allrun >log.Allrun 2>&1)
sed -n '/^peer benchmark/,$p' "$peer/log.Allrun"
awk '$1 == "run-suite-DiFelice" { s = $3 } $1 == "run-DPMFoam" { d = $3 }
     END { if (s > 0) printf "  DPMFoam CPU / suite (Di Felice) CPU: %.1f (target 15)\n", d / s }' "$peer/log.Allrun"

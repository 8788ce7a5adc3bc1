#!/bin/bash
# Benchmark (prints figures, not a test; issue 18 item 5): a large 3-D case
# on 2 ranks, the round pipe of tutorials/pneumaticConveying/roundPipe3D
# widened to 120 mm (30 cells across, 576 a section, 144 000 cells over
# 1 m) with 100 800 particles of 2.8 mm (alpha 0.16, the same solid fraction
# as the 40 mm tutorial), gas at 14 m/s, from a dispersed start. Prints the
# particle-steps per second of the DEM stage, the fluid's milliseconds per
# step, the coupling stages, peak memory per rank and the case's own
# checks (every particle kept, solid volume, equal and opposite exchange).
# Usage: tests/bench/largePipe.sh [workdir] [nProcs] [gas seconds] [key=value ...]
#        (defaults: build/bench/largePipe, 2, 0.02)
cd "$(dirname "${BASH_SOURCE[0]}")/../.." || exit 1
. etc/bashrc
. etc/caseFunctions
work="${1:-$GF_ROOT/build/bench/largePipe}"
np="${2:-2}"
tend="${3:-0.02}"
shift 3 2>/dev/null || shift $#
rm -rf "$work"; mkdir -p "$(dirname "$work")"
gfCopyCase tutorials/pneumaticConveying/roundPipe3D "$work" >/dev/null || exit 1
cd "$work" || exit 1
gfSetParams caseParameters pipeDiameter=0.12 nCellsAcross=30 nParticles=100800 \
    insertion=uniform settleTime=0.002 endTime="$tend" writeInterval="$tend" "$@"
[ "$np" = 1 ] || gfSetParams caseParameters nProcs="$np"
load0=$(cut -d' ' -f1-3 /proc/loadavg)
t0=$(date +%s.%N)
GF_RENDER=0 ./Allrun >log.Allrun 2>&1
t1=$(date +%s.%N)
"$GF_PYTHON" - log.voidFractionPimpleFoam "$t0" "$t1" "$load0" <<'PY'
import re, sys
log = open(sys.argv[1]).read()
t0, t1, load0 = float(sys.argv[2]), float(sys.argv[3]), sys.argv[4]
par = dict(re.findall(r"^(\w+)\s+([^;\s]+);", open("system/parameters").read(), re.M))
n, dtf, nd = int(par["nParticles"]), float(par["dtFluid"]), int(par["nDem"])
settle, tend = float(par["settleTime"]), float(par["endTime"])
m = re.search(r"after (\d+) coupling steps, wall ([0-9.eE+-]+) s, cpu \(all ranks\) ([0-9.eE+-]+) s", log)
steps, wall, cpu = int(m.group(1)), float(m.group(2)), float(m.group(3))
st = {k: float(re.search(r"\n    %s: ([0-9.eE+-]+) s \([^)]*\), cpu ([0-9.eE+-]+) s" % k, log).group(1))
      for k in ("DEM", "locate", "void fraction", "forces", "fluid solve", "exchange")}
mem = re.search(r"peak memory ([0-9.]+) MB \(largest rank\), ([0-9.]+) MB \(all (\d+) ranks\)", log)
cells = re.search(r"nCells\s+(\d+);", open("system/parameters").read())
dem_steps = round(settle / (dtf / nd)) + steps * nd
print("largePipe benchmark: %d particles, %s cells, %s ranks, %g s settling + %g s of gas "
      "(%d fluid steps of %g s, %d DEM steps each)" % (n, cells.group(1) if cells else "?",
                                                       mem.group(3), settle, tend, steps, dtf, nd))
print("  whole Allrun %.1f s (mesh, insertion, decomposition, run, reconstruction, checks); "
      "solver wall %.1f s, CPU %.1f s (all ranks)" % (t1 - t0, wall, cpu))
print("  DEM %.1f s wall (largest rank) for %d steps: %.3g particle-steps/s (%.3g a rank)"
      % (st["DEM"], dem_steps, n * dem_steps / st["DEM"], n * dem_steps / st["DEM"] / int(mem.group(3))))
print("  fluid %.1f s: %.1f ms per fluid step" % (st["fluid solve"], 1000 * st["fluid solve"] / steps))
cpl = st["locate"] + st["void fraction"] + st["forces"] + st["exchange"]
print("  coupling stages (locate %.1f, void fraction %.1f, forces %.1f, exchange %.2f s) %.1f %% of "
      "the solver's wall time" % (st["locate"], st["void fraction"], st["forces"], st["exchange"],
                                  100 * cpl / wall))
print("  peak memory %s MB (largest rank), %s MB (all %s ranks)" % mem.groups())
print("  load average at start %s" % load0)
tr = log.rfind("exchange traffic per coupling step")
if tr >= 0:
    print("  " + "\n  ".join(log[tr:tr + 1200].splitlines()[:7]))
PY
grep -E "^checkRoundPipe: (dump|solid volume|momentum)|^(PASS|FAIL)" log.Allrun

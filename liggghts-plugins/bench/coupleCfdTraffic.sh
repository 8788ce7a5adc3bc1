#!/bin/bash
# The MPI traffic of LIGGGHTS' own couple/cfd data exchange (fix couple/cfd
# ... mpi, driven as CFDEMcoupling's twoWayMPI drives it) per coupling step
# and rank, at 1, 2, 4 and 8 ranks (oversubscribed) on two particle counts:
# the 3-D round pipe's 11 200 particles of 2.8 mm in a 40 mm x 1 m pipe and
# 4x as many in a 4 m pipe (same solid fraction), periodic along x, DEM
# `processors P 1 1`. Counts, not timings (doc/scaling.md).
# usage: coupleCfdTraffic.sh [coupleCfdTraffic] [coupling steps] [DEM steps
#        a coupling step]        (defaults: platforms/bin, 20, 10)
# Extra options for the driver (e.g. -implicit) through CCFD_OPTS.
HERE=$(cd "$(dirname "$0")" && pwd)
EXE=${1:-$HERE/../../platforms/bin/coupleCfdTraffic}
STEPS=${2:-20}
EVERY=${3:-10}
RANKS=${CCFD_RANKS:-1 2 4 8}
[ -x "$EXE" ] || { echo "no $EXE: run ./Allwmake first" >&2; exit 1; }
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
cd "$WORK" || exit 1

# random sequential addition without overlap inside r <= R - d/2, periodic
# along x (what granularpost.roundpipe does for the case, seeded)
positions() { # N L file
  python3 - "$@" <<'PY'
import math, random, sys
n, length, out = int(sys.argv[1]), float(sys.argv[2]), sys.argv[3]
d, R, rho = 2.8e-3, 0.02, 1123.0
rmax = R - 0.5 * d - 1e-5
rng = random.Random(0)
nc = int(length / d)
cell = length / nc
grid = {}
pts = []
while len(pts) < n:
    x = rng.uniform(0.0, length)
    y, z = rng.uniform(-rmax, rmax), rng.uniform(-rmax, rmax)
    if y * y + z * z > rmax * rmax:
        continue
    key = (int(x / cell) % nc, int((y + R) / d), int((z + R) / d))
    ok = True
    for i in (-1, 0, 1):
        for j in (-1, 0, 1):
            for k in (-1, 0, 1):
                for (a, b, c) in grid.get(((key[0] + i) % nc, key[1] + j, key[2] + k), ()):
                    dx = abs(a - x)
                    dx = min(dx, length - dx)
                    if dx * dx + (b - y) ** 2 + (c - z) ** 2 < d * d:
                        ok = False
                        break
                if not ok: break
            if not ok: break
        if not ok: break
    if ok:
        grid.setdefault(key, []).append((x, y, z))
        pts.append((x, y, z))
with open(out, "w") as f:
    f.write("coupleCfdTraffic: %d particles of %g m in a %g m x %g m pipe\n\n" % (n, d, 2 * R, length))
    f.write("%d atoms\n2 atom types\n\n" % n)
    f.write("0 %.17g xlo xhi\n%g %g ylo yhi\n%g %g zlo zhi\n\nAtoms\n\n" % (length, -R, R, -R, R))
    for i, (x, y, z) in enumerate(pts):
        f.write("%d 1 %g %g %.10g %.10g %.10g\n" % (i + 1, d, rho, x, y, z))
PY
}

positions 11200 1.0 data.11200 || exit 1
positions 44800 4.0 data.44800 || exit 1

for n in 11200 44800; do
  for p in $RANKS; do
    nice -n 10 mpirun --oversubscribe --allow-run-as-root -np "$p" "$EXE" \
      -steps "$STEPS" -every "$EVERY" $CCFD_OPTS -in "$HERE/coupleCfdTraffic.in" \
      -var dataFile "data.$n" -log none -screen none >"out.$n.$p" 2>&1 ||
      { cat "out.$n.$p"; exit 1; }
    grep -q '^CCFD ' "out.$n.$p" || { cat "out.$n.$p"; exit 1; }
    if [ "$n" = 11200 ] && [ "$p" = 2 ]; then
      echo "# the driver's report, N = $n, P = $p:"
      grep -v '^CCFD ' "out.$n.$p"
      echo
    fi
  done
done

echo "# LIGGGHTS couple/cfd (mpi${CCFD_OPTS:+, $CCFD_OPTS}), per coupling step and rank over $STEPS steps of $EVERY DEM steps; largest / mean / smallest over the ranks"
echo "| P | N | allreduce calls | bytes contributed per rank (largest / mean / smallest) | bytes / N | exchange wall time [ms] (largest / mean / smallest) | DEM particles (largest / smallest) |"
echo "|---|---|---|---|---|---|---|"
for n in 11200 44800; do
  for p in $RANKS; do
    awk '/^CCFD /{printf "| %d | %d | %s | %s / %s / %s | %.1f | %.2f / %.2f / %.2f | %s / %s |\n",
      $3, $5, $7, $11, $12, $13, $11 / $5, 1e3 * $15, 1e3 * $16, 1e3 * $17, $19, $21}' "out.$n.$p"
  done
done

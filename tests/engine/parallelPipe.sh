#!/bin/bash
# Parallel from the case (issue 18 item 2): the vertical pipe tutorial run
# serial and with caseParameters nProcs 2 (the case writes its
# decomposeParDict, decomposes, runs mpirun -np 2 and reconstructs), each
# through its own ./Allrun and its own check (PASS), then compared.
#   short (the default): settleTime 0.02 s, then endTime 0.02 s of gas
#          (4000 + 4000 DEM steps), the linear solvers converged close to
#          round-off (pTolerance 1e-12, pRelTol 0, UTolerance 1e-12; GAMG
#          stalls near 5e-15 and 1e-15 costs 1000 iterations a solve) so
#          that the two runs differ only by the order of their sums (the
#          parallel solves' reductions and agglomeration). The decomposition
#          must be the one asked for (2 slabs along the pipe, processors
#          2 1 1); the same particles (by id, 17-digit dumps) must sit
#          within 1e-9 of the particle diameter d of the serial run's at
#          the end of the settling (DEM only) and after 0.01 s of gas, the
#          fluid fields within 1e-9 of their largest magnitude at 0.01 and
#          0.02 s, and the positions within 1e-7 d at 0.02 s: the contacts
#          of the packed bed amplify the fluid's round-off about e-fold
#          every 2 ms (measured: 0 at the settling end, 8e-12 d at 0.01 s,
#          1.4e-9 d at 0.02 s), so a fixed 1e-9 d holds over the first
#          0.01 s only; a force lost or doubled at the cut for one coupling
#          step would move a particle by ~ g dt^2 / 2 = 4e-6 d.
#   long:  (argument "long"; not in the default set) settleTime 0.5 s, then
#          2 s of gas with the tutorial's own solver tolerances: the mean
#          solids flow rate (sum m vx / L of the dumps, every 0.005 s) over
#          the second second agrees within 3 combined standard errors (10
#          batch means each).
# A third argument names another conveying tutorial (horizontalPipe: its
# bed lies along the whole pipe, so particles sit on both DEM ranks, cross
# the cut at x = L/2 and the periodic ends, and get halo copies on both
# fluid ranks; roundPipe3D: the 3-D round pipe, O-grid, 11 200 particles,
# the same cuts along x), a fourth the ranks (default 2; more than the
# machine's cores run oversubscribed, for correctness, not speed).
# Usage: parallelPipe.sh WORKDIR [short|long] [verticalPipe|horizontalPipe|roundPipe3D] [nProcs]
set -u
work="$1"; kind="${2:-short}"; tut="${3:-verticalPipe}"; npar="${4:-2}"
. "$GF_ROOT/etc/caseFunctions"
rel=tutorials/pneumaticConveying/$tut
rm -rf "$work"; mkdir -p "$work"
if [ "$kind" = short ]; then
    set -- settleTime=0.02 endTime=0.02 writeInterval=0.01 pTolerance=1e-12 pRelTol=0 UTolerance=1e-12
    # the round pipe from a dispersed start: particles on every rank, at
    # every cut and across the periodic ends from the first step
    [ "$tut" = roundPipe3D ] && set -- "$@" insertion=uniform
else
    set -- settleTime=0.5 endTime=2.0 writeInterval=0.05
fi
prep() { # dir nProcs
    gfCopyCase "$GF_ROOT/$rel" "$1" >/dev/null || exit 1
    gfSetParams "$1/caseParameters" "${@:3}"
    [ "$2" = 1 ] || gfSetParams "$1/caseParameters" nProcs=$2
    # the tutorial's dump has 6 digits: one at every write with all 17
    cat >>"$1/DEM/in.liggghts" <<'EOF'
variable        exactEvery equal round(${writeInterval}/${dtDem})
dump            exact all custom ${exactEvery} DEM/post/exact.*.txt id x y z vx vy vz
dump_modify     exact sort id format "%d %.17g %.17g %.17g %.17g %.17g %.17g"
EOF
}
status=0
for np in 1 $npar; do
    prep "$work/np$np" $np "$@"
    t0=$(date +%s)
    (cd "$work/np$np" && GF_RENDER=0 ./Allrun >log.Allrun 2>&1) || status=1
    echo "np$np: ./Allrun $(( $(date +%s) - t0 )) s wall: $(grep -E '^(PASS|FAIL)' "$work/np$np/log.Allrun")"
done
[ $status = 0 ] || { grep -h -A3 -E 'FAIL|failed|Error|ERROR' "$work"/np*/log.Allrun | head -30; echo "FAIL: parallelPipe $kind $tut np$npar (a run failed)"; exit 1; }
"$GF_PYTHON" - "$work" "$kind" "$tut" "$npar" <<'PY'
import glob, math, os, re, sys
from granularpost import foamio
w, kind, tut, npar = sys.argv[1], sys.argv[2], sys.argv[3], int(sys.argv[4])
S, P = os.path.join(w, "np1"), os.path.join(w, "np%d" % npar)
ok = True
def check(cond, what):
    global ok
    print(("ok   " if cond else "FAIL ") + what)
    ok = ok and cond
par = foamio.read_params(os.path.join(S, "system", "parameters"))
d = par["d"]
dpd = open(os.path.join(P, "system", "decomposeParDict")).read()
check(re.search(r"numberOfSubdomains\s+%d;" % npar, dpd) and re.search(r"method\s+manual;", dpd),
      "system/decomposeParDict: %d subdomains, manual (constant/cellDecomposition)" % npar)
# whole columns: every cell of a column (section) on one rank, the ranks in
# order along x
xs = [c[0] for c in foamio.read_internal(os.path.join(P, "0", "C"))]
cd = open(os.path.join(P, "constant", "cellDecomposition")).read()
ranks = [int(v) for v in cd[cd.index("(") + 1:cd.rindex(")")].split()]
col = {}
for x, r in zip(xs, ranks):
    col.setdefault(round(x, 9), set()).add(r)
order = [min(col[x]) for x in sorted(col)]
check(len(ranks) == len(xs) and all(len(v) == 1 for v in col.values()) and order == sorted(order)
      and set(ranks) == set(range(npar)),
      "%d slabs of whole cell columns along the pipe (%d columns)" % (npar, len(col)))
check(os.path.isdir(os.path.join(P, "processor%d" % (npar - 1)))
      and not os.path.isdir(os.path.join(P, "processor%d" % npar)), "%d processor directories" % npar)
lig = open(os.path.join(P, "log.liggghts")).read()
check(re.search(r"%d by 1 by 1 MPI processor grid" % npar, lig) is not None,
      "LIGGGHTS on a %d by 1 by 1 processor grid" % npar)
check(not os.path.exists(os.path.join(S, "system", "decomposeParDict")) and not glob.glob(os.path.join(S, "processor*")),
      "the serial run has no decomposition")
times = lambda c: sorted((t for t in os.listdir(c) if re.match(r"^[0-9.eE+-]+$", t) and t != "0"), key=float)
check(times(S) == times(P), "the same reconstructed writes %s (serial %s)" % (times(P), times(S)))

def series(case):
    """mean solids flow rate rows (t, Q) from the dumps after the settling"""
    out = []
    for f in glob.glob(os.path.join(case, "DEM", "post", "dump.*.txt")):
        L = open(f).read().split("\n")
        step = int(L[1])
        t = step * par["dtFluid"] / par["nDem"] - par["settleTime"]
        if t <= 0:
            continue
        i = [k for k, l in enumerate(L) if l.startswith("ITEM: ATOMS")][0]
        rows = [l.split() for l in L[i + 1:] if l.strip()]
        out.append((t, sum(float(r[9]) * float(r[5]) for r in rows) / par["pipeLength"]))
    return sorted(out)

if kind == "short":
    def dump(case, step):
        L = open(os.path.join(case, "DEM", "post", "exact.%d.txt" % step)).read().split("\n")
        i = [k for k, l in enumerate(L) if l.startswith("ITEM: ATOMS")][0]
        box = [tuple(map(float, L[k].split()[:2])) for k in range(i - 3, i)]
        return box, {int(r[0]): [float(v) for v in r[1:]]
                     for r in (l.split() for l in L[i + 1:] if l.strip())}
    steps = lambda c: sorted(int(re.findall(r"exact\.(\d+)\.txt", p)[0])
                             for p in glob.glob(os.path.join(c, "DEM", "post", "exact.*.txt")))
    check(steps(S) == steps(P), "the same full-precision dumps, DEM steps %s" % steps(P))
    dt_dem = par["dtFluid"] / par["nDem"]
    n_settle = int(round(par["settleTime"] / dt_dem))
    # the settling end, then each fluid write: 1e-9 d over the first
    # 0.01 s of gas; 1e-7 d over the whole window, where the contacts have
    # amplified the fluid solves' round-off (see the header)
    limits = {0.0: 1e-9, 0.01: 1e-9, par["endTime"]: 1e-7}
    summary = []
    for st in steps(S):
        tg = (st - n_settle) * dt_dem
        lim = next((v for t, v in limits.items() if abs(t - tg) < 0.5 * dt_dem), None)
        if lim is None:
            continue
        box, rs = dump(S, st)
        _, rp = dump(P, st)
        check(set(rs) == set(rp), "t_gas %g s: the same particles by id (%d, serial %d)" % (tg, len(rp), len(rs)))
        Lx = box[0][1] - box[0][0]
        dx = dv = 0.0
        for i in set(rs) & set(rp):
            for k in range(3):
                e = rp[i][k] - rs[i][k]
                if k == 0:  # periodic along the pipe: the nearest image
                    e -= Lx * round(e / Lx)
                dx = max(dx, abs(e))
                dv = max(dv, abs(rp[i][3 + k] - rs[i][3 + k]))
        vmax = max(max(abs(v) for v in r[3:]) for r in rs.values())
        check(dx <= lim * d, "t_gas %g s (DEM step %d): max position difference %.3e m = %.3e d "
              "(target %g d); velocity %.3e m/s = %.3e of the largest %.3g m/s"
              % (tg, st, dx, dx / d, lim, dv, dv / max(vmax, 1e-300), vmax))
        summary.append("%g s %.2e d" % (tg, dx / d))
        if tg > 0:
            tn = "%g" % tg
            for name in ("U", "p", "phi", "voidfraction"):
                fa = foamio.read_internal(os.path.join(S, tn, name))
                fb = foamio.read_internal(os.path.join(P, tn, name))
                flat = lambda f: [c for v in f for c in (v if isinstance(v, tuple) else (v,))]
                fa, fb = flat(fa), flat(fb)
                scale = max(max(abs(v) for v in fa), 1e-300)
                dev = max(abs(a - b) for a, b in zip(fa, fb)) / scale if len(fa) == len(fb) else float("inf")
                check(dev <= 1e-9, "t_gas %s s: %s within 1e-9 of its largest magnitude (%.3e)" % (tn, name, dev))
    xs = [r[0] for r in dump(S, steps(S)[-1])[1].values()]
    print("    particles at x %.4f .. %.4f m (the DEM ranks' cuts at x = %s m, and x = 0 = L periodic)"
          % (min(xs), max(xs), ", ".join("%g" % (k * par["pipeLength"] / npar) for k in range(1, npar))))
    print("parallelPipe short: max position difference serial vs %d ranks at t_gas %s"
          % (npar, ", ".join(summary)))
else:
    end = par["endTime"]
    res = []
    for c in (S, P):
        q = [v for t, v in series(c) if t > end / 2 + 1e-9]
        n = len(q)
        m = sum(q) / n
        # successive dumps are correlated: the standard error from the
        # spread of 10 batch means
        nb = 10
        bm = [sum(q[k * n // nb:(k + 1) * n // nb]) / len(q[k * n // nb:(k + 1) * n // nb])
              for k in range(nb)]
        sd = math.sqrt(sum((v - m) ** 2 for v in bm) / (nb - 1))
        res.append((m, sd / math.sqrt(nb), n))
    (ms, es, n1), (mp, ep, n2) = res
    se = math.hypot(es, ep)
    print("    mean solids flow rate over t = %g..%g s: serial %.5f +- %.5f kg/s (%d dumps), %d ranks "
          "%.5f +- %.5f kg/s (%d); difference %.5f, 3 SE %.5f" % (end / 2, end, ms, es, n1, npar, mp, ep, n2,
                                                                 abs(ms - mp), 3 * se))
    check(abs(ms - mp) <= 3 * se, "flow rates within 3 combined standard errors")
print(("PASS: parallelPipe %s %s np%d" if ok else "FAIL: parallelPipe %s %s np%d") % (kind, tut, npar))
sys.exit(0 if ok else 1)
PY

#!/bin/bash
# outsideMesh remove: particles that leave the mesh are deleted from the
# DEM and listed in postProcessing/coupling/removed.dat, and the run goes
# on. Four beads in the settling-sphere column of water (one cell across,
# 30 high; no DEM wall at the top, and the DEM's z boundary shrink-wrapped
# so that LIGGGHTS keeps a bead that leaves until the coupling sees it;
# soft contacts, kn 50 N/m, for a DEM step of 1e-5 s, though the beads
# never touch): three lighter than water (500 kg/m3; 2 mm at z = 297 mm,
# 1.5 mm at 280 mm, 1 mm at 265 mm) rise out through the open top, the
# fluid's outlet patch; a 1 mm glass bead at 150 mm settles beside them and
# stays. Run serial in two segments (0-0.3 s, then resumed to 0.6 s), then
# once more from the write at 0.4 s, and on two ranks (fluid and DEM split
# in z: the beads leave from rank 1, the master writes the table) in one.
# Passes when each run lists exactly the three leavers, once each, with
# their masses and diameters, ends at 0.6 s with the fourth bead, reports
# the removals at the end, the segment resumed from 0.4 s leaves the table
# as it was (the row after 0.4 s dropped and written again, not doubled),
# the parallel table equals the serial one (times, ids, masses, diameters;
# positions to 1e-9 m), and without outsideMesh remove (the default, stop)
# the first bead out stops the run with its id.
set -u
work="$1"
. "$GF_ROOT/etc/caseFunctions"
src="$GF_ROOT/tutorials/validation/settlingSphere"
rm -rf "$work"; mkdir -p "$work"

prep() { # dir endTime
    local c="$1"
    gfCopyCase "$src" "$c" >/dev/null || exit 1
    cp "$c/caseParameters.water" "$c/caseParameters"
    gfSetParams "$c/caseParameters" endTime=$2 writeInterval=0.1 nDem=10
    echo 'outsideMesh         remove;' >>"$c/constant/couplingProperties"
    cat >"$c/system/decomposeParDict" <<'EOF'
FoamFile { version 2.0; format ascii; class dictionary; object decomposeParDict; }
numberOfSubdomains 2;
method          simple;
coeffs          { n (1 1 2); }
EOF
    # the tutorial's input with four beads and an open, shrink-wrapped
    # top (LIGGGHTS would drop a bead outside a fixed boundary at its next
    # re-neighbouring)
    cat >"$c/DEM/in.liggghts" <<'EOF'
include         DEM/in.params
atom_style      granular
atom_modify     map array
boundary        f f m
newton          off
communicate     single vel yes
units           si
processors      1 1 *
if "${restart} == 1" then "read_restart ${restartFile}" else &
   "region box block 0 ${width} 0 ${width} 0 ${height} units box" &
   "create_box 1 box"
neighbor        2e-3 bin
neigh_modify    delay 0
fix             m1 all property/global kn peratomtypepair 1 50
fix             m2 all property/global kt peratomtypepair 1 50
fix             m3 all property/global gamman_abs peratomtypepair 1 0.02
fix             m4 all property/global gammat_abs peratomtypepair 1 0.02
fix             m5 all property/global coefficientFriction peratomtypepair 1 0.3
pair_style      gran model hooke/stiffness tangential history absolute_damping on tangential_damping on
pair_coeff      * *
variable        dtDem equal ${dtFluid}/${nDem}
timestep        ${dtDem}
fix             grav all gravity 9.81 vector 0 0 -1
variable        xc equal ${width}/2
# beads 1-3 lighter than water, rising out through the open top (the
# fluid's outlet patch, on the upper rank of a two-rank run); bead 4,
# glass, settles beside their path
variable        xl equal 0.25*${width}
variable        xr equal 0.75*${width}
if "${restart} == 0" then &
   "create_atoms 1 single ${xl} ${xc} 0.297 units box" &
   "create_atoms 1 single ${xl} ${xc} 0.280 units box" &
   "create_atoms 1 single ${xl} ${xc} 0.265 units box" &
   "create_atoms 1 single ${xr} ${xc} 0.150 units box" &
   "set atom 1 diameter 2.0e-3 density 500" &
   "set atom 2 diameter 1.5e-3 density 500" &
   "set atom 3 diameter 1.0e-3 density 500" &
   "set atom 4 diameter 1.0e-3 density ${rhoP}"
fix             integr all nve/sphere
thermo          1000
EOF
    (cd "$c" && gfWriteDemParams && gfRun blockMesh >/dev/null) || exit 1
}

prep "$work/serial" 0.3
(cd "$work/serial" && gfRun voidFractionPimpleFoam >/dev/null)
first=$?
gfSetParams "$work/serial/caseParameters" endTime=0.6
(cd "$work/serial" && gfWriteDemParams && gfRun -overwrite voidFractionPimpleFoam >/dev/null)
second=$?
# a segment resumed from an earlier write repeats the steps from there:
# the rows after its start are dropped and written again, not doubled
cp "$work/serial/postProcessing/coupling/removed.dat" "$work/removed.first"
rm -rf "$work/serial/0.5" "$work/serial/0.6"
(cd "$work/serial" && gfRun -overwrite voidFractionPimpleFoam >/dev/null)
third=$?
prep "$work/np2" 0.6
(cd "$work/np2" && gfRun decomposePar >/dev/null && gfRunParallel 2 voidFractionPimpleFoam >/dev/null)
par=$?
# the default, outsideMesh stop: the first bead out stops the run
prep "$work/stop" 0.6
sed -i '/^outsideMesh/d' "$work/stop/constant/couplingProperties"
(cd "$work/stop" && gfRun voidFractionPimpleFoam >/dev/null 2>&1)
stop=$?

"$GF_PYTHON" - "$work" "$first" "$second" "$third" "$par" "$stop" <<'PY'
import math, os, re, sys
w = sys.argv[1]
first, second, third, par, stop = map(int, sys.argv[2:7])
ok = True
def check(cond, what):
    global ok
    print(("ok   " if cond else "FAIL ") + what)
    ok = ok and cond
rho = 500.0
leavers = {1: 2.0e-3, 2: 1.5e-3, 3: 1.0e-3}
def table(case):
    f = os.path.join(case, "postProcessing", "coupling", "removed.dat")
    if not os.path.isfile(f):
        return None
    rows = [l.split() for l in open(f) if l.strip() and not l.startswith("#")]
    return [(float(r[0]), int(r[1]), float(r[2]), float(r[3]), tuple(map(float, r[4:7])))
            for r in rows]
tabs = {}
for name, rcs in (("serial", (first, second, third)), ("np2", (par,))):
    c = os.path.join(w, name)
    check(all(rc == 0 for rc in rcs), "%s: solver ran (exit %s)" % (name, rcs))
    t = table(c)
    check(t is not None, "%s: removed.dat written" % name)
    if t is None:
        continue
    tabs[name] = t
    ids = [r[1] for r in t]
    check(sorted(ids) == sorted(leavers), "%s: removed ids %s (expected %s, once each)"
          % (name, ids, sorted(leavers)))
    for tm, i, m, d, x in t:
        d0 = leavers.get(i, 0)
        m0 = rho * math.pi / 6 * d0 ** 3
        print("    t = %.4f s  id %d  mass %.6e kg  d %.3e m  z %.6f m" % (tm, i, m, d, x[2]))
        check(abs(d - d0) <= 1e-12 and abs(m - m0) <= 1e-9 * m0,
              "%s: id %d with its mass %.4e kg and diameter %.1e m" % (name, i, m0, d0))
        check(x[2] > 0.3 and 0 < tm <= 0.6, "%s: id %d above the top face (z %.6f m) at t %.4f s"
              % (name, i, x[2], tm))
    check([r[0] for r in t] == sorted(r[0] for r in t), "%s: rows in time order" % name)
    check(os.path.isdir(os.path.join(c, "0.6") if name == "serial" else os.path.join(c, "processor0", "0.6")),
          "%s: end time 0.6 written" % name)
    logs = sorted(f for f in os.listdir(c) if f.startswith("log.voidFractionPimpleFoam"))
    last = open(os.path.join(c, "log.voidFractionPimpleFoam")).read()
    rep = re.findall(r"Guards: removed (\d+) particles outside the mesh in this run segment, ([0-9.eE+-]+) kg", last)
    check(len(rep) == 1, "%s: end report of the removals (%s)" % (name, rep))
    n = sum(int(x) for x in re.findall(r"Coupling: removed (\d+) particles? outside the mesh",
                                       "".join(open(os.path.join(c, f)).read() for f in logs)))
    n0 = 4 if name == "serial" else 3  # the resumed segment removes id 3 again
    check(n == n0, "%s: %d removals logged over the segments (%d)" % (name, n0, n))
    na = re.findall(r"^Loop time of .* with (\d+) atoms", open(os.path.join(c, "log.liggghts")).read(), re.M)
    check(na[-1:] == ["1"], "%s: the DEM goes on to the end with the one bead left (%s atoms)"
          % (name, na[-1] if na else "no"))
if "serial" in tabs:
    s = tabs["serial"]
    check(any(r[0] > 0.3 for r in s) and any(r[0] < 0.3 for r in s),
          "serial: removals in both segments (the resumed segment kept the first's rows)")
if "serial" in tabs:
    check(open(os.path.join(w, "removed.first")).read()
          == open(os.path.join(w, "serial", "postProcessing", "coupling", "removed.dat")).read(),
          "serial: resumed from 0.4 s, the table is as before (the row after 0.4 s not doubled)")
log = open(os.path.join(w, "stop", "log.voidFractionPimpleFoam")).read()
m = re.search(r"Run-time guard: particle id (\d+) at \(\S+ \S+ (\S+)\) has left the fluid mesh .* at t = (\S+) s", log)
check(stop != 0 and m is not None and m.group(1) == "1",
      "outsideMesh stop (default): the run stops naming particle 1 (%s)"
      % (m.group(0)[:90] if m else "no message"))
if len(tabs) == 2:
    s, p = tabs["serial"], tabs["np2"]
    same = len(s) == len(p) and all(a[:4] == b[:4] and max(abs(u - v) for u, v in zip(a[4], b[4])) < 1e-9
                                    for a, b in zip(s, p))
    check(same, "two ranks list the same removals as serial")
print("PASS: outsideMeshRemove" if ok else "FAIL: outsideMeshRemove")
sys.exit(0 if ok else 1)
PY

#!/usr/bin/python3
"""Peer benchmark figures: the suite's vertical pipe against DPMFoam.

  compare.py --positions SUITE_RUN OUT   DPMFoam injection positions from the
                                         suite's first particle dump
  compare.py SUITE_RUN [SUITE_RUN ...] DPMFOAM_RUN

Solids flow rate Q(t) = m sum(v_axial) / L (the rate through a cross-section
averaged over the pipe), from the suite's dumps and DPMFoam's written
lagrangian velocities, both every 0.01 s. Particles leave through DPMFoam's
outlet while the suite recycles them, so Q is compared over the window
before the first particle reaches the outlet (y + r >= L in the suite's
dumps, or the first DPMFoam parcel escaping), at most endTime. Cost: the
suite's coupling report (wall and CPU of the whole solver run) and DPMFoam's
final ExecutionTime (CPU) / ClockTime (wall).
"""
import math
import os
import re
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
import numpy as np
from granularpost import caseio, tradestudy


def write_positions(suite_run, out):
    """The suite's pipe runs along x (bottom wall y = 0), this DPMFoam
    case's along y: x and y swap."""
    dump = os.path.join(suite_run, "DEM", "post", "dump.0.txt")
    fr = caseio.read_dump(dump)[-1]
    with open(out, "w") as fh:
        fh.write("FoamFile { version 2.0; format ascii; class vectorField; "
                 "object kinematicCloudPositions; }\n%d\n(\n" % len(fr))
        for x, y, z in zip(fr.col("x"), fr.col("y"), fr.col("z")):
            fh.write("(%.12g %.12g %.12g)\n" % (y, x, z))
        fh.write(")\n")
    print("compare: %d positions from %s" % (len(fr), dump))
    return 0


def suite_series(run, p):
    frames = caseio.load_frames(run)
    L, r = float(p["pipeLength"]), 0.5 * float(p["d"])
    t, q, n, fin, texit = [], [], [], True, None
    m = float(p["rhoP"]) * math.pi / 6 * float(p["d"]) ** 3
    for fr in frames:
        # the suite's pipe axis is x
        vy, y = fr.col("vx"), fr.col("x")
        fin &= bool(np.all(np.isfinite(vy)))
        t.append(fr.time)
        q.append(m * vy.sum() / L)
        n.append(len(vy))
        if texit is None and (y + r).max() >= L:
            texit = fr.time
    return np.array(t), np.array(q), np.array(n), fin, texit


def read_vector_list(path):
    txt = open(path).read()
    m = re.search(r"\n(\d+)\s*\(", txt)
    if not m:
        return np.zeros((0, 3))
    body = txt[m.end():]
    nums = re.findall(r"\(([^()]*)\)", body)
    return np.array([[float(v) for v in s.split()] for s in nums[:int(m.group(1))]])


def dpm_series(run, p):
    L = float(p["pipeLength"])
    m = float(p["rhoP"]) * math.pi / 6 * float(p["d"]) ** 3
    t, q, n, fin = [], [], [], True
    for tt, d in caseio.foam_time_dirs(run):
        if tt == 0:
            continue
        f = os.path.join(d, "lagrangian", "kinematicCloud", "U")
        u = read_vector_list(f) if os.path.exists(f) else np.zeros((0, 3))
        fin &= bool(np.all(np.isfinite(u)))
        t.append(tt)
        q.append(m * u[:, 1].sum() / L if len(u) else 0.0)
        n.append(len(u))
    log = open(os.path.join(run, "log.DPMFoam"), errors="replace").read()
    et = re.findall(r"ExecutionTime = ([0-9.eE+-]+) s\s+ClockTime = ([0-9.eE+-]+) s", log)
    sub = [int(s) for s in re.findall(r"(\d+) move-collide subCycles", log)]
    # first step with a parcel gone through the outlet
    texit = None
    for blk in re.split(r"\nTime = ", log)[1:]:
        mm = re.search(r"patch outlet \(number, mass\)\s*\n\s*- escape\s*=\s*(\d+)", blk)
        if mm and int(mm.group(1)) > 0:
            texit = float(blk.split("\n", 1)[0])
            break
    cost = (float(et[-1][1]), float(et[-1][0])) if et else (None, None)
    return np.array(t), np.array(q), np.array(n), fin, texit, cost, sub


def main(argv):
    if len(argv) == 3 and argv[0] == "--positions":
        return write_positions(argv[1], argv[2])
    if len(argv) < 2:
        sys.exit(__doc__)
    suites, dpm = argv[:-1], argv[-1]
    p = caseio.read_case_parameters(os.path.join(HERE, "caseParameters"), defaults=False)
    n0 = int(p["nParticles"])
    ok = True
    series = {}
    for s in suites:
        t, q, n, fin, texit = suite_series(s, p)
        cpu, wall = tradestudy.solver_cost(s) or (None, None)
        series[s] = (t, q, n, fin, texit, (wall, cpu))
    t, q, n, fin, texit, cost, sub = dpm_series(dpm, p)
    series[dpm] = (t, q, n, fin, texit, cost)
    exits = [v[4] for v in series.values() if v[4] is not None]
    tw = min(exits) if exits else min(v[0][-1] for v in series.values())
    print("peer benchmark: vertical pipe, %d particles, %s m/s, %s s simulated, fluid dt %s s"
          % (n0, p["Ugas"], p["endTime"], p["dtFluid"]))
    if sub:
        print("  DPMFoam collision sub-cycles per fluid step: %d..%d (sub-step %.3g..%.3g s)"
              % (min(sub), max(sub), float(p["dtFluid"]) / max(sub), float(p["dtFluid"]) / min(sub)))
    print("  window before the first particle reaches the outlet: 0..%.3g s" % tw)
    ref_cpu = series[dpm][5][1]
    print("  %-24s %10s %10s %14s %14s %12s" % ("run", "wall s", "cpu s", "DPMFoam cpu/it",
                                                  "mean Q kg/s", "Q at end"))
    rows = []
    for name, (tt, qq, nn, ff, te, (wall, cpu)) in series.items():
        sel = (tt > 0) & (tt <= tw + 1e-9)
        if not sel.any():
            print("  %s: no samples in the window" % name)
            ok = False
            continue
        qm = float(qq[sel].mean())
        kept = bool(np.all(nn[sel] == n0))
        ok &= ff and kept and wall is not None
        ratio = (ref_cpu / cpu) if (cpu and ref_cpu) else float("nan")
        rows.append((name, qm))
        print("  %-24s %10.1f %10.1f %14.2f %14.5g %12.5g%s"
              % (os.path.basename(name.rstrip("/")), wall or float("nan"), cpu or float("nan"),
                 ratio, qm, qq[-1], "" if (ff and kept) else "  (particles lost or not finite)"))
    qd = dict(rows).get(dpm)
    for name, qm in rows:
        if name != dpm and qd:
            print("  flow rate %s vs DPMFoam over the window: %+.1f %%"
                  % (os.path.basename(name.rstrip("/")), 100 * (qm - qd) / qd))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

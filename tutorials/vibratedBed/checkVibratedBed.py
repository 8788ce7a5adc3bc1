"""Self-checks of the vibrated liquid-fluidized bed (SPEC 7 F, issue 22;
tutorials/vibratedBed/Allrun), each printed with its target, PASS/FAIL by
the exit code:

* the base record: the run segments' DEM/post/base_<first step>.seg joined
  into DEM/post/base.dat (rows of a segment after the next segment's start
  were redone by it and are dropped; the row at the start is the earlier
  segment's, as fix print writes none at a run's first step);
* every bead kept: every dump holds the nParticles ids 1..N;
* the base's imposed motion reproduced: the record after the settling
  fitted by granularpost.vibratedbed.fit_harmonic, frequency and amplitude
  within 1e-6 (relative) of baseFrequency and baseAmplitude, its mean
  within 1e-6 baseAmplitude of zBase0 (baseFrequency 0: the record equal
  to zBase0); and the record equal to the base mesh itself (the DEM's
  ASCII STL dumps of it at every write, 6 significant digits) within
  1e-8 m;
* the fluid's void fraction holding the beads' volume: sum (1 - eps) V
  against N V_p within 1e-6 at every written time;
* baseFrequency 0 (the control): the bed's mean porosity (middle half of
  the bed above the base, dumps from averageFrom) within 3 % of the
  homogeneous Di Felice balance (granularpost.references, as the
  fluidized-bed validation);
* the CPU cost per simulated second of flow, from the solver log
  (results/check/metrics.json, with the control's porosity).

--analysis: the analysis chain's results/metrics.json holds the drive's
frequency and amplitude from the base's own record, within 1e-6.
"""
import glob
import json
import math
import os
import re
import sys

import numpy as np

from granularpost import foamio, metrics
from granularpost import references as ref
from granularpost import vibratedbed, vibratedcase

TOL = 1e-6


def lines(path):
    with open(path, errors="replace") as fh:
        return fh.read().splitlines()


def join_base(case, dt):
    segs = []
    for f in glob.glob(os.path.join(case, "DEM", "post", "base_*.seg")):
        s = int(re.findall(r"base_(\d+)\.seg", f)[0])
        rows = [l.split() for l in lines(f) if l.strip() and not l.startswith("#")]
        segs.append((s * dt, [(float(a), float(b)) for a, b in rows]))
    segs.sort()
    out = []
    for k, (t0, rows) in enumerate(segs):
        end = segs[k + 1][0] if k + 1 < len(segs) else math.inf
        out += [r for r in rows if r[0] < end + 0.5 * dt]
    with open(os.path.join(case, "DEM", "post", "base.dat"), "w") as fh:
        fh.write("# time zBase\n")
        fh.writelines("%.12g %.15g\n" % r for r in out)
    return np.array([r[0] for r in out]), np.array([r[1] for r in out]), len(segs)


def dumps(case):
    fs = glob.glob(os.path.join(case, "DEM", "post", "dump.*.txt"))
    return sorted(fs, key=lambda f: int(re.findall(r"dump\.(\d+)\.txt", f)[0]))


def base_model(p, step, dt):
    """The base height at a DEM step (DEM/in.liggghts): zBase0 +
    A sin(2 pi f n dt), n = step - nSettle."""
    n = step - round(p["settleTime"] / dt)
    if n <= 0:
        return p["zBase0"]
    return p["zBase0"] + p["baseAmplitude"] * math.sin(2 * math.pi * p["baseFrequency"] * n * dt)


def cost(case, p):
    """(CPU s per simulated second of flow, settle CPU s, flow s timed)
    from the latest solver log's Time and ExecutionTime lines."""
    log = os.path.join(case, "log.voidFractionPimpleFoam")
    if not os.path.exists(log):
        return None
    t, e, pairs = None, None, []
    for line in lines(log):
        m = re.match(r"^Time = (\S+)", line)
        if m:
            t = float(m.group(1))
        m = re.match(r"^ExecutionTime = (\S+) s", line)
        if m and t is not None:
            pairs.append((t, float(m.group(1))))
    if len(pairs) < 2:
        return None
    (t0, e0), (t1, e1) = pairs[0], pairs[-1]
    return (e1 - e0) / (t1 - t0), e0, t1 - t0


def main(case):
    p = vibratedcase.resolved(case)
    dt = p["dtFluid"] / p["nDem"]
    n, d = int(p["nParticles"]), p["d"]
    vp = math.pi * d ** 3 / 6
    ok = True

    def verdict(name, good, text):
        nonlocal ok
        ok = ok and good
        print("%s: %s -> %s" % (name, text, "ok" if good else "MISS"))

    # every bead kept
    files = dumps(case)
    bad = []
    for f in files:
        _, _, c = vibratedbed.read_dump_fast(f, need=("id", "z"))
        ids = np.sort(c["id"].astype(int))
        if len(ids) != n or np.any(ids != np.arange(1, n + 1)):
            bad.append(os.path.basename(f))
    verdict("beads", bool(files) and not bad,
            "%d dumps, each with the %d beads (target: all)%s"
            % (len(files), n, "; missing in " + ", ".join(bad[:3]) if bad else ""))

    # the base's motion
    t, z, nseg = join_base(case, dt)
    flow = t > p["settleTime"] + 0.5 * dt
    f, a = p["baseFrequency"], p["baseAmplitude"]
    if flow.sum() < 8:
        verdict("base", False, "%d base samples after the settling (need 8)" % flow.sum())
    elif f > 0:
        fit = vibratedbed.fit_harmonic(t[flow], z[flow], f0=f)
        ef, ea = abs(fit["frequency"] - f) / f, abs(fit["amplitude"] - a) / a
        ec = abs(fit["mean"] - p["zBase0"]) / a
        verdict("base", ef < TOL and ea < TOL and ec < TOL,
                "%d samples from %d segment(s): fitted %.10g Hz (%.1e), %.10g m (%.1e), mean "
                "%.10g m (%.1e of A) (target %g relative)"
                % (flow.sum(), nseg, fit["frequency"], ef, fit["amplitude"], ea, fit["mean"],
                   ec, TOL))
    else:
        e = float(np.max(np.abs(z - p["zBase0"])))
        verdict("base", e < TOL * max(a, d), "the control: base at %.10g m, largest departure "
                "%.1e m (target %.0e m)" % (p["zBase0"], e, TOL * max(a, d)))
    # the record against the base mesh the DEM dumped (ASCII STL, 6 digits)
    worst, nstl = 0.0, 0
    for s in glob.glob(os.path.join(case, "DEM", "post", "base_*.stl")):
        step = int(re.findall(r"base_(\d+)\.stl", s)[0])
        zs = [float(l.split()[3]) for l in lines(s) if l.strip().startswith("vertex")]
        if zs:
            nstl += 1
            worst = max(worst, max(abs(v - base_model(p, step, dt)) for v in zs))
    verdict("base mesh", nstl > 0 and worst < 1e-8,
            "%d mesh dumps against the record's law: largest gap %.1e m (target 1e-8 m, the "
            "STL's 6 digits)" % (nstl, worst))

    # the fluid's void fraction against the beads' volume
    ncell = int(p["nx"]) * int(p["nz"])
    vcell = p["width"] * p["thickness"] * p["height"] / ncell
    gaps = []
    for name in os.listdir(case):
        try:
            tw = float(name)
        except ValueError:
            continue
        if tw > 0:
            g = foamio.solid_volume_gap(os.path.join(case, name), ncell, vcell, n * vp)
            if g is not None:
                gaps.append(g)
    verdict("volume", bool(gaps) and max(gaps) < TOL,
            "solid volume seen by the fluid vs the beads' over %d writes: %.1e (target %g)"
            % (len(gaps), max(gaps) if gaps else float("nan"), TOL))

    # the control's porosity against the homogeneous Di Felice balance
    entries = {}
    if f == 0:
        area = p["width"] * p["thickness"]
        vals = []
        for fl in files:
            step = int(re.findall(r"dump\.(\d+)\.txt", fl)[0])
            if step * dt - p["settleTime"] < p["averageFrom"] - 0.5 * dt:
                continue
            _, _, c = vibratedbed.read_dump_fast(fl, need=("id", "z"))
            zz = c["z"] - p["zBase0"]
            h = 2 * zz.mean()
            m = np.sum((zz >= 0.25 * h) & (zz < 0.75 * h))
            vals.append(1 - m * vp / (area * 0.5 * h))
        mu = p["rhoF"] * p["nuF"]
        e_bal = ref.homogeneous_bed_porosity(p["Usup"], d, p["rhoP"], p["rhoF"], mu,
                                             g=foamio.gravity(case))
        if vals:
            eps = float(np.mean(vals))
            err = abs(eps - e_bal) / e_bal
            verdict("porosity", err < 0.03,
                    "control bed eps %.4f +- %.4f (%d dumps from %g s) against the balance "
                    "%.4f: %.2f %% (target 3 %%)" % (eps, float(np.std(vals)), len(vals),
                                                     p["averageFrom"], e_bal, 100 * err))
            entries["porosity"] = metrics.entry(eps, "-", "bed porosity, middle half above "
                                                "the base, mean of the dumps after averageFrom")
            entries["porosityBalance"] = metrics.entry(e_bal, "-", "homogeneous Di Felice "
                                                       "balance at Usup")
        else:
            verdict("porosity", False, "no dumps from averageFrom %g s" % p["averageFrom"])
    else:
        print("porosity: vibrated run (baseFrequency %g Hz): the balance check is the "
              "control's (baseFrequency 0) -> n/a" % f)

    c = cost(case, p)
    if c:
        print("cost: %.1f CPU s per simulated second of flow (over %.3g s of flow in the "
              "latest segment; its first step, with the DEM settling of a fresh run, %.1f CPU s)"
              % (c[0], c[2], c[1]))
        entries["cpuPerSimulatedSecond"] = metrics.entry(c[0], "s/s", "CPU seconds per "
                                                         "simulated second of flow")
        entries["cpuStartup"] = metrics.entry(c[1], "s", "CPU seconds to the first fluid step "
                                              "(DEM settling included)")
    if entries:
        metrics.write(os.path.join(case, "results", "check"), "vibratedBedCheck", case, entries)
    return 0 if ok else 1


def analysis(case):
    p = vibratedcase.resolved(case)
    with open(os.path.join(case, "results", "metrics.json")) as fh:
        m = json.load(fh)
    flat = json.dumps(m)
    f, a = p["baseFrequency"], p["baseAmplitude"]

    def find(obj, key):
        if isinstance(obj, dict):
            for k, v in obj.items():
                if k == key:
                    return v.get("value", v) if isinstance(v, dict) else v
                r = find(v, key)
                if r is not None:
                    return r
        return None

    fr, am = find(m, "baseFrequency"), find(m, "baseAmplitude")
    if f == 0:
        print("analysis: the control (no drive): metrics.json written (%d bytes) -> ok"
              % len(flat))
        return 0
    good = (fr is not None and am is not None and abs(fr - f) / f < TOL
            and abs(am - a) / a < TOL)
    print("analysis: granularpost.vibratedbed on the base's record: %s Hz, %s m (target "
          "%g Hz, %g m within %g) -> %s" % (fr, am, f, a, TOL, "ok" if good else "MISS"))
    return 0 if good else 1


if __name__ == "__main__":
    if sys.argv[1] == "--analysis":
        sys.exit(analysis(sys.argv[2]))
    sys.exit(main(sys.argv[1]))

"""Self-check of a 3-D round-pipe run (issue 18 item 1), printing each
figure and its target; exit 0 only when all hold:

1. run record: the solver segments computed every fluid step 0..endTime
2. particles: the last dump keeps every particle (nParticles), each inside
   the pipe (r <= R; along the periodic x within the neighbour skin d of
   0..L), no NaN/Inf; in a vertical pipe the solids
   move up (mass-mean axial velocity > 0)
3. solid volume: at every written time, sum over the cells of (1 - eps) V_c
   (V_c from 0/V, the O-grid's cells are not of one volume) equals the
   volume of the particles' spheres to 1e-6 relative. Cells at the
   void-fraction floor clip the solid by design: then only "no more than
   the particles" is asserted, and it is said; and at every coupling
   step the solid volume the divided model deposited before the floor
   (postProcessing/coupling/momentum_*.dat, momentumBudget yes) equals the
   particles' to 1e-6
4. momentum exchange: the solver's max relative mismatch between the drag
   the fluid took and the particles' (log, "max relative mismatch") below
   1e-10: equal and opposite
5. continuity bound: the flow rate Q* = v/U (v the particles' mass-mean
   axial velocity over the gas frames of the second half of the window)
   at most 1/(1 - phi), phi the pipe's mean solid fraction as the fluid
   sees it (solid volume over the mesh's volume; doc/physics.md's bound
   holds for any cross-section: the total volume flux U A + S0 is the same
   at every section, so Q* <= 1/(1 - phi) in the time mean)

and writes results/radialProfiles.csv (granularpost.radial, annuli of equal
area over the gas frames of the window's second half, each sphere's volume
split over them), its plot
radialProfiles.png, flowRate.csv (Q* and the solids' mass flux of every gas
dump), pressure.csv (the section-mean pressure along the pipe) and
results/roundPipe.json with the figures; and the steady flow rate as the
slab scenes' post-processing finds it (granularpost.stats, MSER-5 on the
Q* series of flowRate.csv, batch-means standard error; steady_verdict
refuses a series too short or still drifting): tSteady, Q* steady and its
standard error, or "no steady state found" and why (the default 0.02 s
window is far too short). Informational: it does not change the verdict."""
import glob
import json
import math
import os
import re
import sys

import numpy as np

from granularpost import foamio, radial, regime, runrecord, stats

FLOOR_DEFAULT = 0.1


def dumps(case):
    files = glob.glob(os.path.join(case, "DEM", "post", "dump.*.txt"))
    return sorted(files, key=lambda f: int(re.findall(r"dump\.(\d+)\.txt", f)[0]))


def read_dump(path):
    """(step, columns dict of arrays) of a LIGGGHTS dump custom file."""
    lines = open(path).read().split("\n")
    step = int(lines[lines.index("ITEM: TIMESTEP") + 1])
    i = [k for k, l in enumerate(lines) if l.startswith("ITEM: ATOMS")][0]
    names = lines[i].split()[2:]
    rows = np.array([list(map(float, l.split())) for l in lines[i + 1:] if l.strip()])
    rows = rows.reshape(-1, len(names))
    return step, {n: rows[:, k] for k, n in enumerate(names)}


def porosity_floor(case):
    txt = open(os.path.join(case, "constant", "couplingProperties")).read()
    model = re.search(r"^\s*voidFractionModel\s+(\w+)\s*;", txt, re.M).group(1)
    m = re.search(model + r"Coeffs\s*\{[^}]*minVoidFraction\s+([0-9.eE+-]+)", txt)
    return float(m.group(1)) if m else FLOOR_DEFAULT


def written_times(case):
    out = []
    for name in os.listdir(case):
        try:
            t = float(name)
        except ValueError:
            continue
        if t > 0 and os.path.isfile(os.path.join(case, name, "voidfraction")):
            out.append((t, name))
    return [n for _, n in sorted(out)]


def outputs(case, par, gas, n_settle, dt_dem, V, res):
    """The slab scenes' series and profiles that apply to the round pipe:
    results/flowRate.csv (every gas dump: time, Q*, the solids' mass flux
    sum m v / L in kg/s), results/pressure.csv (the section-mean pressure
    along the pipe, Pa, at the latest write and its time average pMean
    where written) and results/radialProfiles.png (matplotlib, when
    present). Returns the flow-rate series (times, Q*)."""
    out = os.path.join(case, "results")
    ts, qs = [], []
    with open(os.path.join(out, "flowRate.csv"), "w") as fh:
        fh.write("# gas time (s), Q* = mass-mean axial velocity / Ugas, solids mass flux "
                 "(kg/s) over the pipe (checkRoundPipe.py)\ntime,Qstar,massFlux\n")
        for s, f in gas:
            _, c = read_dump(f)
            m = c["mass"]
            v = float(np.sum(m * c["vx"]) / np.sum(m))
            ts.append((s - n_settle) * dt_dem)
            qs.append(v / par["Ugas"])
            fh.write("%.8g,%.8g,%.8g\n" % ((s - n_settle) * dt_dem, v / par["Ugas"],
                                           float(np.sum(m * c["vx"])) / par["pipeLength"]))
    t = foamio.latest_time(case)
    cfile = os.path.join(case, "0", "C")
    if t != "0" and os.path.isfile(cfile):
        C = np.array(foamio.read_internal(cfile), float)
        x = np.round(C[:, 0] / (1e-9 * par["pipeLength"])).astype(np.int64)
        keys, inv = np.unique(x, return_inverse=True)
        vol = np.bincount(inv, weights=V)
        xs = np.bincount(inv, weights=V * C[:, 0]) / vol
        cols, names = [xs], ["x"]
        for field in ("p", "pMean"):
            path = os.path.join(case, t, field)
            if os.path.isfile(path):
                pf = np.array(foamio.read_internal(path, len(V)), float) * par["rhoF"]
                cols.append(np.bincount(inv, weights=V * pf) / vol)
                names.append(field + "_Pa")
        with open(os.path.join(out, "pressure.csv"), "w") as fh:
            fh.write("# section-mean (volume-weighted) pressure along the pipe at t = %s s "
                     "(p kinematic x rhoF; pMean the average over every fluid step from "
                     "pAverageStart)\n%s\n" % (t, ",".join(names)))
            for row in zip(*cols):
                fh.write(",".join("%.8g" % v for v in row) + "\n")
        if len(cols) > 1:
            res["pressureDrop"] = float(cols[-1][0] - cols[-1][-1])
    prof_csv = os.path.join(out, "radialProfiles.csv")
    if not os.path.isfile(prof_csv):
        return ts, qs
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return ts, qs
    rows = [l.split(",") for l in open(prof_csv) if l[0].isdigit()]
    r = [1e3 * float(q[2]) for q in rows]
    fig, ax = plt.subplots(1, 2, figsize=(8, 3.2))
    ax[0].step([1e3 * float(q[0]) for q in rows] + [1e3 * float(rows[-1][1])],
               [float(q[3]) for q in rows] + [float(rows[-1][3])], where="post")
    ax[0].set_xlabel("r (mm)")
    ax[0].set_ylabel("solid fraction")
    ax[1].plot(r, [float(q[4]) for q in rows], "o-")
    ax[1].set_xlabel("r (mm)")
    ax[1].set_ylabel("axial particle velocity (m/s)")
    fig.suptitle("round pipe, annuli of equal area, t = %.4g..%.4g s"
                 % tuple(res.get("window", (0, 0))), fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "radialProfiles.png"), dpi=100)
    plt.close(fig)
    return ts, qs


def steady_flow(ts, qs, res):
    """The steady flow rate of the Q* series (gas time from 0), printed
    and put into res: tSteady, QstarSteady, QstarSteadySE (None when no
    steady state is found) and steadyState (the detector's details)."""
    st = stats.steady_verdict(ts, qs)
    span = "%d gas frames, t = %.4g..%.4g s" % (len(ts), ts[0], ts[-1]) if ts else "no gas frame"
    det = {"found": bool(st["steady"]), "reason": st["reason"], "method": "MSER-5",
           "samples": len(ts), "warning": st.get("warning", "")}
    if st["steady"]:
        res.update(tSteady=st["t_steady"], QstarSteady=st["mean"], QstarSteadySE=st["se"])
        det.update(kept=st["n"], batchSize=st["batch_size"], tauInt=st["tau_int"])
        print("checkRoundPipe: steady state (MSER-5 on Q* of results/flowRate.csv, %s): "
              "from t = %.4g s, Q* = %.4f +/- %.4f (batch-means standard error, %d samples, "
              "batch size %d, tau_int %.3g samples)%s"
              % (span, st["t_steady"], st["mean"], st["se"], st["n"], st["batch_size"],
                 st["tau_int"], ("; " + st["warning"]) if st.get("warning") else ""))
    else:
        res.update(tSteady=None, QstarSteady=None, QstarSteadySE=None)
        print("checkRoundPipe: no steady state found in Q* of results/flowRate.csv (%s): %s; "
              "a longer window (endTime) is needed for a steady flow rate"
              % (span, st["reason"]))
    res["steadyState"] = det


def regime_label(case, par, gas, n_settle, dt_dem, R, L, res):
    """The slab's vertical regime rules on the round pipe (regime.classify_round):
    the gas frames from the steady state on (the window's second half when
    none was found), at most 40 of them evenly spaced; informational (the
    verdict does not depend on it), written to results/regime.json."""
    t_from = res.get("tSteady")
    sel = [(s, f) for s, f in gas if t_from is None or (s - n_settle) * dt_dem >= t_from]
    if t_from is None:
        sel = gas[len(gas) // 2:]
    if not sel:
        return
    sel = sel[::max(1, len(sel) // 40)]
    frames = []
    for s, f in sel:
        _, c = read_dump(f)
        frames.append(((s - n_settle) * dt_dem, np.column_stack([c["x"], c["y"], c["z"]]),
                       c["radius"]))
    out = regime.classify_round(frames, L, R)
    with open(os.path.join(case, "results", "regime.json"), "w") as fh:
        json.dump(out, fh, indent=1)
    sh = out["label_shares"]
    print("checkRoundPipe: regime %s (%s; the slab's vertical rules on %d frames from t = %.4g s: "
          "plug %.2f, transition %.2f, dispersed %.2f of the frames; largest cluster's section "
          "coverage %.2f, its share of the particles %.2f, mean)"
          % (out["regime"], out["rule"], out["n_frames"], frames[0][0], sh["plug"],
             sh["transition"], sh["dispersed"], out["averaged_metrics"]["largest_coverage"],
             out["averaged_metrics"]["largest_fraction"]))
    res["regime"] = out["regime"]


def main(case):
    par = foamio.read_params(os.path.join(case, "system", "parameters"))
    ok = True
    res = {}
    covered, msg = runrecord.coverage(case, par["endTime"], par["dtFluid"])
    print("checkRoundPipe: run record: %s" % msg)
    if not covered:
        return 1
    files = dumps(case)
    if not files:
        print("checkRoundPipe: no particle dump")
        return 1
    R, L = par["pipeRadius"], par["pipeLength"]
    n_expect = int(par["nParticles"])
    step, last = read_dump(files[-1])
    pos = np.column_stack([last["x"], last["y"], last["z"]])
    vel = np.column_stack([last["vx"], last["vy"], last["vz"]])
    r = np.hypot(pos[:, 1], pos[:, 2])
    bad = int(np.sum(~np.isfinite(np.column_stack([pos, vel]))))
    # periodic along x: LIGGGHTS maps a centre back into 0..L when it
    # rebuilds its neighbour lists, so between rebuilds it may stand up to
    # the skin (neighbor d) past either end
    skin = par["d"]
    outside = int(np.sum((r > R) | (pos[:, 0] < -skin) | (pos[:, 0] > L + skin)))
    va = float(np.sum(last["mass"] * vel[:, 0]) / np.sum(last["mass"]))
    kept = len(pos) == n_expect and bad == 0 and outside == 0
    print("checkRoundPipe: %s: %d particles (expected %d), %d outside the pipe, %d "
          "non-finite values, mass-mean axial velocity %.4f m/s, max r %.5f m (R %.5f)"
          % (os.path.basename(files[-1]), len(pos), n_expect, outside, bad, va, r.max(), R))
    carried = va > 0 or par["inclination"] <= 45
    if not carried:
        print("checkRoundPipe: the solids are not carried up the vertical pipe")
    ok &= kept and carried
    res.update(particles=len(pos), expected=n_expect, outside=outside, nonFinite=bad,
               axialVelocity=va)

    # 3. the solid volume the fluid sees, at every written time
    vfile = os.path.join(case, "0", "V")
    V = np.array(foamio.read_internal(vfile), float)
    v_part = float(np.sum(4.0 / 3.0 * math.pi * last["radius"] ** 3))
    floor = porosity_floor(case)
    worst, worst_t, nfloor_any = 0.0, None, 0
    times = written_times(case)
    for t in times:
        eps = np.array(foamio.read_internal(os.path.join(case, t, "voidfraction"), len(V)), float)
        gap = (float(np.sum((1.0 - eps) * V)) - v_part) / v_part
        nfloor = int(np.sum(eps <= floor + 1e-9))
        nfloor_any += nfloor
        if worst_t is None or abs(gap) > abs(worst):
            worst, worst_t = gap, t
    if worst_t is None:
        print("checkRoundPipe: no written time with a void fraction")
        ok = False
    else:
        if nfloor_any:
            cons = worst < 1e-6
            note = ("; %d cell-times at the porosity floor %g, which clips the solid by design: "
                    "asserted only that the fluid sees no more than the particles"
                    % (nfloor_any, floor))
        else:
            cons = abs(worst) < 1e-6
            note = ""
        print("checkRoundPipe: solid volume seen by the fluid vs the particles' %.6e m3: "
              "largest relative gap %+.2e at t = %s over %d written times (%d cells, mesh "
              "volume %.6e m3 = %.4f pi R^2 L; target |gap| < 1e-6)%s"
              % (v_part, worst, worst_t, len(times), len(V), V.sum(),
                 V.sum() / (math.pi * R * R * L), note))
        ok &= cons
        res.update(solidVolumeGap=worst, cellsAtFloor=nfloor_any, cells=len(V))
    # ... and at every coupling step, before the floor: the volume the
    # void-fraction model deposited against the particles' (the budget
    # file's last two columns, momentumBudget yes)
    budget = sorted(glob.glob(os.path.join(case, "postProcessing", "coupling", "momentum_*.dat")))
    dep = []
    for b in budget:
        for line in open(b):
            if line.startswith("#"):
                continue
            c = line.split()
            if len(c) >= 20:
                dep.append((float(c[0]), float(c[18]), float(c[19]), int(float(c[14]))))
    if not dep:
        print("checkRoundPipe: no deposited-volume columns in postProcessing/coupling/"
              "momentum_*.dat (couplingProperties momentumBudget yes)")
        ok = False
    else:
        gaps = [(vs - vp) / vp for _, vs, vp, _ in dep]
        k = int(np.argmax(np.abs(gaps)))
        clipped = sum(1 for d in dep if d[3] > 0)
        print("checkRoundPipe: solid volume the void fraction deposited vs the particles' at "
              "every coupling step (before the floor): largest relative gap %+.2e at t = %g "
              "over %d steps (target |gap| < 1e-6); %d steps had cells clipped at the floor"
              % (gaps[k], dep[k][0], len(dep), clipped))
        ok &= abs(gaps[k]) < 1e-6
        res.update(depositedGap=gaps[k], couplingSteps=len(dep), stepsClipped=clipped)

    # 4. equal and opposite exchange
    mismatch = None
    logf = os.path.join(case, "log.voidFractionPimpleFoam")
    if os.path.isfile(logf):
        for line in open(logf, errors="replace"):
            if "max relative mismatch" in line:
                mismatch = float(line.split()[-1])
    if mismatch is None:
        print("checkRoundPipe: no 'max relative mismatch' in %s" % logf)
        ok = False
    else:
        print("checkRoundPipe: momentum exchange: max relative mismatch fluid/particle drag "
              "%.3e (target < 1e-10: equal and opposite)" % mismatch)
        ok &= mismatch < 1e-10
        res.update(momentumMismatch=mismatch)

    # 5. the flow rate against the continuity bound, and the radial profiles
    dt_dem = par["dtFluid"] / par["nDem"]
    n_settle = int(round(par["settleTime"] / dt_dem))
    gas = []
    for f in files:
        s = int(re.findall(r"dump\.(\d+)\.txt", f)[0])
        if s > n_settle:
            gas.append((s, f))
    half = gas[len(gas) // 2:] if gas else []
    frames, qs = [], []
    for s, f in half:
        _, c = read_dump(f)
        p = np.column_stack([c["x"], c["y"], c["z"]])
        v = np.column_stack([c["vx"], c["vy"], c["vz"]])
        frames.append({"pos": p, "vel": v, "radius": c["radius"], "mass": c["mass"]})
        qs.append(float(np.sum(c["mass"] * v[:, 0]) / np.sum(c["mass"])) / par["Ugas"])
    if not frames:
        print("checkRoundPipe: no gas-phase dump for the flow rate")
        ok = False
    else:
        phi = v_part / float(V.sum())
        bound = 1.0 / (1.0 - phi)
        q = float(np.mean(qs))
        below = q <= bound
        t0 = (half[0][0] - n_settle) * dt_dem
        t1 = (half[-1][0] - n_settle) * dt_dem
        print("checkRoundPipe: flow rate Q* = v/U = %.4f over %d gas frames (t = %.4g..%.4g s), "
              "continuity bound 1/(1 - phi) = %.4f (phi = %.4f, solid volume over the mesh's): "
              "%s" % (q, len(qs), t0, t1, bound, phi,
                      "below" if below else "ABOVE CONTINUITY BOUND"))
        if t1 < 0.5:
            print("checkRoundPipe: (a short window: the solids are still accelerating, Q* is "
                  "not yet the steady flow rate)")
        ok &= below
        prof = radial.profiles(frames, R, L, n=8, equal="area", split=True)
        os.makedirs(os.path.join(case, "results"), exist_ok=True)
        radial.write_csv(os.path.join(case, "results", "radialProfiles.csv"), prof)
        print("checkRoundPipe: radial profiles (8 annuli of equal area, each sphere split "
              "over them by 136 points) in results/radialProfiles.csv:")
        for k in range(len(prof["r_mid"])):
            print("  r %.4f..%.4f m: concentration %.4f, axial velocity %.3f m/s (%d)"
                  % (prof["edges"][k], prof["edges"][k + 1], prof["concentration"][k],
                     prof["velocity"][k], prof["count"][k]))
        res.update(Qstar=q, phi=phi, bound=bound, window=[t0, t1])
    os.makedirs(os.path.join(case, "results"), exist_ok=True)
    ts, qs = outputs(case, par, gas, n_settle, dt_dem, V, res)
    steady_flow(ts, qs, res)
    regime_label(case, par, gas, n_settle, dt_dem, R, L, res)
    res["pass"] = bool(ok)
    with open(os.path.join(case, "results", "roundPipe.json"), "w") as fh:
        json.dump(res, fh, indent=1)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else "."))

#!/usr/bin/python3
"""Post-process the restitution drop test (validation 4, SPEC section 1).

Each run wrote <file> ("time z vz fz" of the sphere centre) and
<file>.params ("e .. eta .. d .. h0 .. dt .. limitForce .."), see
DEM/in.liggghts.  Heights are those of the sphere's bottom, z - d/2, above
the wall plane z = 0, at release (h0) and at the apex of the first rebound
(h).  The check is |(h/h0)/e^2 - 1| <= tol for each run.

Usage: checkDrop.py [--tol 0.02] [--tol-e1 0.01] file [file ...]
Prints one line per run and a summary line "SUMMARY ok|bad <text>" that
Allrun passes to gfVerdict; exit status 0 if every run passed.
"""
import argparse
import math
import sys

G = 9.81


def read_run(path):
    with open(path + ".params") as f:
        w = f.read().split()
    par = dict(zip(w[0::2], w[1::2]))
    rows = []
    with open(path) as f:
        for line in f:
            if line.startswith("#") or not line.strip():
                continue
            rows.append(tuple(float(x) for x in line.split()[:3]))
    return par, rows


def analyse(par, rows):
    """Return a dict with the measured rebound, or raise ValueError."""
    r = 0.5 * float(par["d"])
    h0 = float(par["h0"])
    if not rows:
        raise ValueError("no samples")
    if any(not math.isfinite(v) for row in rows for v in row):
        raise ValueError("non-finite value (NaN/inf) in the trajectory")
    b = [z - r for _, z, _ in rows]           # bottom of the sphere
    vz = [v for _, _, v in rows]
    # release height as run (sample 0 is one output interval after t = 0:
    # add back the free-fall drop so far, exact under constant gravity)
    h_rel = b[0] + vz[0] ** 2 / (2 * G)
    try:
        # first sample in contact (or, if the output interval skipped the
        # whole contact, the first one moving up)
        i_in = next(i for i in range(len(b)) if b[i] < 0 or vz[i] > 0)
    except StopIteration:
        raise ValueError("the sphere never reached the wall")
    try:
        i_out = next(i for i in range(i_in, len(b)) if b[i] > 0)  # left wall
    except StopIteration:
        raise ValueError("no rebound (the sphere stayed on the wall)")
    if vz[i_out] <= 0:
        raise ValueError("left the wall moving down (vz=%g)" % vz[i_out])
    # apex: highest sample of the first flight, which must turn over
    try:
        i_end = next(i for i in range(i_out, len(b)) if b[i] < 0)
    except StopIteration:
        i_end = len(b)
    i_apex = max(range(i_out, i_end), key=lambda i: b[i])
    if i_apex == i_end - 1 or vz[i_apex + 1] >= 0:
        raise ValueError("run ended before the apex of the first rebound")
    h = b[i_apex]
    # cross-checks: ballistic apex from the first free-flight sample, and
    # e from the normal speeds at z - R = 0 (no gravity in contact counted)
    h_ball = b[i_out] + vz[i_out] ** 2 / (2 * G)
    v_in = math.sqrt(vz[i_in - 1] ** 2 + 2 * G * b[i_in - 1])
    v_out = math.sqrt(vz[i_out] ** 2 + 2 * G * b[i_out])
    return dict(h0=h0, h_rel=h_rel, h=h, h_ball=h_ball, ratio=h / h0,
                e_speed=v_out / v_in, t_apex=rows[i_apex][0])


def main(argv=None):
    p = argparse.ArgumentParser()
    p.add_argument("--tol", type=float, default=0.02,
                   help="relative tolerance on h/h0 vs e^2 (default 0.02)")
    p.add_argument("--tol-e1", type=float, default=0.01,
                   help="relative tolerance for e = 1 (default 0.01)")
    p.add_argument("files", nargs="+")
    a = p.parse_args(argv)
    ok = True
    parts = []
    print("%-6s %-4s %-11s %-11s %-11s %-9s %-9s %s"
          % ("e", "lim", "eta[Ns/m]", "h/h0", "e^2", "rel.err", "e_speed", "result"))
    for path in a.files:
        try:
            par, rows = read_run(path)
        except (OSError, ValueError, KeyError) as err:
            ok = False
            print("%s: FAIL (unreadable: %s)" % (path, err))
            parts.append("%s unreadable" % path)
            continue
        e = float(par["e"])
        tol = a.tol_e1 if e == 1.0 else a.tol
        try:
            m = analyse(par, rows)
        except ValueError as err:
            ok = False
            print("%-6g %-4s %-11s FAIL (%s)" % (e, par.get("limitForce"), par.get("eta"), err))
            parts.append("e=%g: %s" % (e, err))
            continue
        rel = m["ratio"] / (e * e) - 1
        good = abs(rel) <= tol and abs(m["h_rel"] / m["h0"] - 1) < 1e-6
        ok = ok and good
        print("%-6g %-4s %-11.5g %-11.6g %-11.6g %+-9.4f %-9.5f %s"
              % (e, par.get("limitForce"), float(par["eta"]), m["ratio"], e * e,
                 100 * rel, m["e_speed"], "ok" if good else "FAIL"))
        print("       (h0 as run %.9g m, apex %.9g m at t = %.5f s, ballistic %.9g m)"
              % (m["h_rel"], m["h"], m["t_apex"], m["h_ball"]))
        parts.append("e=%g h/h0=%.5g vs e^2=%.5g (%+.2f %%)"
                     % (e, m["ratio"], e * e, 100 * rel))
    print("SUMMARY %s %s; tol %g %%" % ("ok" if ok else "bad", ", ".join(parts), 100 * a.tol))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())

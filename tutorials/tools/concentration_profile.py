#!/usr/bin/python3
"""Solid concentration profile across the pipe (strips parallel to the axis),
time-averaged over the developed flow. Writes concentration_profile.csv/.png."""
import argparse
import os
import sys

from granularpost import pipeline


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("case", help="case directory (caseParameters, DEM/post/dump.*.txt)")
    ap.add_argument("--tstart", type=float, default=None,
                    help="average over dumps at t >= TSTART (s); default: the steady-state "
                         "time of the flow-rate detector")
    ap.add_argument("--strips", type=int, default=20, help="number of strips (default 20)")
    ap.add_argument("--centre-count", action="store_true",
                    help="assign each particle's volume to the strip of its centre "
                         "(default: split spheres exactly between strips)")
    ap.add_argument("--dt", type=float, default=None, help="DEM time step (default DEM/post/dt)")
    ap.add_argument("--out", default=None, help="output directory (default <case>/results)")
    a = ap.parse_args(argv)
    case = pipeline.Case(a.case, dt=a.dt)
    t0 = a.tstart
    if t0 is None:
        _, st = pipeline.flow_rate_step(case, a.out)
        t0 = st["t_steady"]
    prof = pipeline.concentration_step(case, a.out, t_start=t0, n_strips=a.strips,
                                       split=not a.centre_count)
    print("averaged %d frames from t = %.4g s; mean solid fraction %.4g; written to %s"
          % (prof["n_frames"], prof["t_first"], prof["phi"].mean(), case.outdir(a.out)))
    return 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/python3
"""All per-case outputs of a conveying case into <case>/results/: solid flow
rate and steady state, concentration profile, pressure along the pipe (if
fluid fields exist), regime; optionally snapshots (pvbatch) with --render."""
import argparse
import os
import sys

from granularpost import pipeline


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("case", help="case directory")
    ap.add_argument("--out", default=None, help="output directory (default <case>/results)")
    ap.add_argument("--dt", type=float, default=None, help="DEM time step (default DEM/post/dt)")
    ap.add_argument("--rho", type=float, default=None,
                    help="fluid density (default: the case's rhoF)")
    ap.add_argument("--pa", action="store_true", help="pressure field is in Pa already")
    ap.add_argument("--strips", type=int, default=20, help="concentration strips (20)")
    ap.add_argument("--method", choices=["mser", "band"], default="mser",
                    help="steady-state detector (mser)")
    ap.add_argument("--max-frames", type=int, default=100,
                    help="dumps used by the regime classifier (100)")
    ap.add_argument("--render", action="store_true",
                    help="also render snapshots with pvbatch (render.sh)")
    a = ap.parse_args(argv)
    pipeline.postprocess(a.case, outdir=a.out, dt=a.dt, render=a.render, rho=a.rho,
                         kinematic=not a.pa, n_strips=a.strips, method=a.method,
                         max_frames=a.max_frames)
    return 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/python3
"""Flow-regime classifier: metrics per dump (axial non-uniformity,
bottom/top asymmetry, largest cluster length and cross-section coverage,
contact fraction), per-dump labels and the run's label (vertical:
dispersed / plug / transition; horizontal: homogeneous / stratified /
moving dunes / slug). Prints the metrics and writes regime.json.
Metrics and thresholds: tutorials/tools/README.md."""
import argparse
import os
import sys

from granularpost import pipeline


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("case", help="case directory")
    ap.add_argument("--tstart", type=float, default=None,
                    help="use dumps at t >= TSTART (default: steady-state time of the "
                         "flow-rate detector)")
    ap.add_argument("--max-frames", type=int, default=100,
                    help="at most this many dumps, evenly spaced (default 100)")
    ap.add_argument("--contact-factor", type=float, default=1.05,
                    help="contact distance / (r_i + r_j) for clusters (default 1.05)")
    ap.add_argument("--axial-bins", type=int, default=20, help="axial bins (default 20)")
    ap.add_argument("--dt", type=float, default=None, help="DEM time step (default DEM/post/dt)")
    ap.add_argument("--out", default=None, help="output directory (default <case>/results)")
    a = ap.parse_args(argv)
    case = pipeline.Case(a.case, dt=a.dt)
    t0 = a.tstart
    if t0 is None:
        _, st = pipeline.flow_rate_step(case, a.out)
        t0 = st["t_steady"]
    res = pipeline.regime_step(case, a.out, t_start=t0, max_frames=a.max_frames,
                               contact_factor=a.contact_factor, n_axial=a.axial_bins)
    print(pipeline.format_regime(res))
    return 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/python3
"""Pressure along the pipe: cross-section average of the fluid pressure
versus axial position, per time directory and time-averaged. Writes
pressure_along_pipe.csv/.png."""
import argparse
import os
import sys

from granularpost import pipeline


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("case", help="case directory with OpenFOAM time directories and cell "
                                 "centres C (postProcess -func writeCellCentres)")
    ap.add_argument("--field", default="p", help="pressure field name (default p)")
    ap.add_argument("--rho", type=float, default=None,
                    help="fluid density to convert kinematic pressure (default: the case's rhoF)")
    ap.add_argument("--pa", action="store_true",
                    help="the field is already in Pa (do not multiply by rho)")
    ap.add_argument("--tstart", type=float, default=None,
                    help="time-average over times >= TSTART (default: all times)")
    ap.add_argument("--bins", type=int, default=None,
                    help="average in this many axial bins (default: per cell-centre "
                         "coordinate, exact for uniform meshes)")
    ap.add_argument("--out", default=None, help="output directory (default <case>/results)")
    a = ap.parse_args(argv)
    case = pipeline.Case(a.case, dt=1.0)
    pr = pipeline.pressure_step(case, a.out, t_start=a.tstart, rho=a.rho,
                                kinematic=not a.pa, field=a.field, n_bins=a.bins)
    print("%d time directories, %d axial positions; time-averaged drop inlet-outlet "
          "%.5g Pa" % (len(pr["times"]), len(pr["x"]), pr["p_mean"][0] - pr["p_mean"][-1]))
    return 0


if __name__ == "__main__":
    sys.exit(main())

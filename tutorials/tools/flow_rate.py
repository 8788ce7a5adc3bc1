#!/usr/bin/python3
"""Solid mass flow rate through a cross-section versus time (kg/s and
dimensionless), time to steady state and steady value with its standard
error (batch means). Writes flow_rate.csv/.png and steady_state.json."""
import argparse
import os
import sys

from granularpost import pipeline, profiles


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("case", help="case directory")
    ap.add_argument("--ugas", type=float, default=None,
                    help="gas inlet velocity for the dimensionless rate (default: Ugas of "
                         "caseParameters)")
    ap.add_argument("--schedule", default=None,
                    help="CSV with columns time,Ugas: piecewise-constant gas velocity "
                         "(for the dimensionless rate of ramped runs)")
    ap.add_argument("--method", choices=["mser", "band"], default="mser",
                    help="steady-state detector (default mser = MSER-5)")
    ap.add_argument("--batches", type=int, default=20, help="number of batch means (20)")
    ap.add_argument("--tstart", type=float, default=None,
                    help="search the steady state from this time (default settleTime)")
    ap.add_argument("--dt", type=float, default=None, help="DEM time step (default DEM/post/dt)")
    ap.add_argument("--out", default=None, help="output directory (default <case>/results)")
    a = ap.parse_args(argv)
    case = pipeline.Case(a.case, dt=a.dt)
    ug = profiles.read_schedule_csv(a.schedule) if a.schedule else a.ugas
    ser, st = pipeline.flow_rate_step(case, a.out, ugas=ug, method=a.method,
                                      n_batches=a.batches, t_start=a.tstart)
    print("steady from t = %.4g s: Q = %.6g +/- %.2g kg/s, Q* = %.4g +/- %.2g "
          "(%d samples, batch size %d, tau_int %.3g samples) %s"
          % (st["t_steady"], st["mean"], st["se"], st.get("mean_star", float("nan")),
             st.get("se_star", float("nan")), st["n"], st["batch_size"], st["tau_int"],
             st["warning"]))
    return 0


if __name__ == "__main__":
    sys.exit(main())

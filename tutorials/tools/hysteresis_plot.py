#!/usr/bin/python3
"""Hysteresis plot: solid flow rate versus time for the up and the down path
of a stepped gas velocity on one plot, the gas velocity on a second axis,
and the plateau-mean flow rate versus gas velocity for both paths.

Either one case whose gas velocity is stepped: a loop (rampTop: default
14 -> 18 m/s by 0.5 m/s every 1 s from --t0, then back down) or a one-way
path (rampEnd: SPEC 7 A's runs, one up from a steady 14 m/s, one down from
a steady 18 m/s; give the second with --down-case); or two flow-rate CSVs
(flow_rate.py output) given with --up and --down. The plateau table is
written as CSV next to the PNG."""
import argparse
import os
import sys

import numpy as np

from granularpost import pipeline, plots, profiles


PLATEAU_COMMENT = ("plateau means Q of the solid flow rate, first 30 % of each plateau "
                   "skipped; Q_se = sd sqrt(tau_int / n), tau_int from the residuals "
                   "about the plateau means")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("case", nargs="?", help="case directory of a stepped run")
    ap.add_argument("--down-case", help="case directory of the one-way down path (rampEnd < "
                    "Ugas), with a one-way up-path case as the first argument")
    ap.add_argument("--up", help="flow_rate.csv of the up path (alternative to case)")
    ap.add_argument("--down", help="flow_rate.csv of the down path")
    ap.add_argument("--u0", type=float, default=14.0, help="lowest gas velocity (14)")
    ap.add_argument("--u1", type=float, default=18.0, help="highest gas velocity (18)")
    ap.add_argument("--step", type=float, default=0.5, help="velocity step (0.5 m/s)")
    ap.add_argument("--interval", type=float, default=1.0, help="time per step (1 s)")
    ap.add_argument("--t0", type=float, default=None,
                    help="time of the first step (default: caseParameters rampStart, "
                         "else the steady-state time of the run)")
    ap.add_argument("--schedule", default=None,
                    help="CSV time,Ugas giving the schedule instead of u0/u1/step/interval "
                         "(the up path ends at the maximum)")
    ap.add_argument("--dt", type=float, default=None, help="DEM time step")
    ap.add_argument("-o", "--output", default=None,
                    help="PNG (default <case>/results/hysteresis.png or ./hysteresis.png)")
    a = ap.parse_args(argv)
    paths = {}
    plateaus = None
    if a.case and ("rampEnd" in pipeline.Case(a.case, dt=a.dt).params or a.down_case):
        # SPEC 7 A: two one-way runs, each its own clock and schedule
        plateaus = []
        for c in [a.case] + ([a.down_case] if a.down_case else []):
            case = pipeline.Case(c, dt=a.dt)
            p = case.params
            if "rampEnd" not in p or "rampStart" not in p:
                ap.error("%s: caseParameters has no one-way path (keywords rampStart and rampEnd)"
                         % c)
            u0, u1 = float(p["Ugas"]), float(p["rampEnd"])
            t0 = float(p["rampStart"])
            uf, pl = profiles.step_schedule(u0, u1, float(p.get("rampStep", 0.5)),
                                            float(p.get("rampInterval", 1.0)), t0, back=False)
            name = pl[0][3]
            if name in paths:
                ap.error("%s: a second %s path; give one up (rampEnd > Ugas) and one down" % (c, name))
            ser = profiles.flow_rate_series(case.frames, case.geom, uf)
            t, q = ser["time"], ser["Q"]
            u = np.array([uf(x) for x in t])
            paths[name] = (t, q, u)
            plateaus += pl
        out = a.output or os.path.join(pipeline.Case(a.case, dt=a.dt).outdir(), "hysteresis.png")
    elif a.case:
        case = pipeline.Case(a.case, dt=a.dt)
        t0 = a.t0
        if t0 is None and "rampStart" in case.params:
            t0 = float(case.params["rampStart"])
        if a.schedule:
            uf = profiles.read_schedule_csv(a.schedule)
        else:
            if t0 is None:
                _, st = pipeline.flow_rate_step(case)
                t0 = st["t_steady"]
            uf, plateaus = profiles.step_schedule(a.u0, a.u1, a.step, a.interval, t0)
        ser = profiles.flow_rate_series(case.frames, case.geom, uf)
        t, q = ser["time"], ser["Q"]
        u = np.array([uf(x) for x in t])
        if plateaus:
            t_top = plateaus[int(round((a.u1 - a.u0) / a.step))][1]
            t_begin = t0
        else:
            t_top = t[int(np.argmax(u))]
            t_begin = t[0]
        up = (t >= t_begin) & (t < t_top)
        down = t >= t_top
        paths["up"] = (t[up], q[up], u[up])
        paths["down"] = (t[down], q[down], u[down])
        out = a.output or os.path.join(case.outdir(), "hysteresis.png")
    else:
        if not (a.up and a.down):
            ap.error("give a case or both --up and --down")
        for name, f in (("up", a.up), ("down", a.down)):
            rows = plots.read_csv(f)
            t = np.array([r["time"] for r in rows])
            q = np.array([r["Q"] for r in rows])
            if a.schedule:
                uf = profiles.read_schedule_csv(a.schedule)
                u = np.array([uf(x) for x in t])
            elif "Ugas" in rows[0]:
                u = np.array([r["Ugas"] for r in rows])
            else:
                ap.error("%s has no Ugas column; give --schedule" % f)
            paths[name] = (t, q, u)
        out = a.output or "hysteresis.png"
    table = plots.hysteresis_plot(paths, out, plateaus=plateaus)
    if table:
        plots.write_csv(os.path.splitext(out)[0] + "_plateaus.csv",
                        ["path", "Ugas", "Q", "Q_se", "n", "tau_int"], table,
                        header_comment=PLATEAU_COMMENT)
        for row in table:
            print("%-5s U = %5.2f m/s  Q = %.5g +/- %.2g kg/s" % row[:4])
    print("written %s" % out)
    return 0


if __name__ == "__main__":
    sys.exit(main())

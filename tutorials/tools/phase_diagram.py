#!/usr/bin/python3
"""Phase diagram: solid concentration alpha x gas velocity with one marker
per regime, from a sweep results table (CSV with columns alpha (or
nParticles), Ugas, regime, Q, ...; e.g. sweep.py --post output; tables
with the old column names, flowRate, ..., are read too)."""
import argparse
import os
import sys

from granularpost import caseio, plots


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("table", nargs="+", help="results CSV file(s)")
    ap.add_argument("-o", "--output", default="phase_diagram.png", help="PNG to write")
    ap.add_argument("--title", default="", help="plot title")
    ap.add_argument("--no-annotate", action="store_true",
                    help="do not print the flow rate next to each marker")
    a = ap.parse_args(argv)
    rows = []
    for t in a.table:
        for r in plots.read_csv(t):
            if not isinstance(r.get("alpha"), float) and isinstance(r.get("nParticles"), float):
                # the table's own d and pipe when it has them, else SPEC's
                p = dict(caseio.DEFAULT_PARAMETERS, pipeAxis="y")
                p.update({k: r[k] for k in ("d", "pipeWidth", "pipeLength")
                          if isinstance(r.get(k), float)})
                r["alpha"] = caseio.Geometry(p).alpha_of(r["nParticles"])
            if not isinstance(r.get("alpha"), float) or not isinstance(r.get("Ugas"), float):
                continue
            if not r.get("regime"):
                r["regime"] = "unknown"
            rows.append(r)
    if not rows:
        print("no rows with alpha and Ugas", file=sys.stderr)
        return 1
    regs = plots.phase_diagram(rows, a.output, title=a.title,
                               annotate=None if a.no_annotate else "Q")
    print("%d points, regimes %s -> %s" % (len(rows), ", ".join(regs), a.output))
    return 0


if __name__ == "__main__":
    sys.exit(main())

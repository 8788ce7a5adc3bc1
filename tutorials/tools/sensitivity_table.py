#!/usr/bin/python3
"""Sensitivity table: steady flow rate +/- standard error, dimensionless
rate and regime versus a varied parameter (friction or restitution), from a
sweep results table. Writes <prefix>.csv, <prefix>.md and <prefix>.png."""
import argparse
import os
import sys

from granularpost import csvio, plots


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("table", help="results CSV (sweep.py --post: sweep_results.csv)")
    ap.add_argument("--param", required=True, help="the varied column, e.g. friction")
    ap.add_argument("-o", "--prefix", default=None,
                    help="output prefix (default sensitivity_<param> next to the table)")
    a = ap.parse_args(argv)
    rows = plots.read_csv(a.table)
    rows = [r for r in rows if isinstance(r.get(a.param), float)]
    if not rows:
        print("no rows with a numeric %r column" % a.param, file=sys.stderr)
        return 1
    prefix = a.prefix or os.path.join(os.path.dirname(os.path.abspath(a.table)),
                                      "sensitivity_%s" % a.param)
    # the varied column's unit from the table's own units line
    unit = csvio.read_units(a.table).get(a.param)
    units = {a.param: unit} if unit else None
    try:
        lines = plots.sensitivity_table(rows, a.param, prefix + ".csv", prefix + ".md",
                                        prefix + ".png", units=units)
    except csvio.UnitError as e:
        print("sensitivity_table: %s (or give the table a '# units:' line)" % e,
              file=sys.stderr)
        return 2
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())

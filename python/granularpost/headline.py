"""The figures a conveying run reports next to its PASS/FAIL line, from
``results/summary.json``: the steady solid flow rate with its standard
error, Q*, the continuity bound 1/(1 - phi) and the local one (an 'ABOVE
CONTINUITY BOUND' line for each exceeded), the regime, and whether a steady
state was reached. A mean over
a run that never became steady is labelled so, never as the steady value.

    python3 -m granularpost.headline CASE      (exit 1 without a summary)
"""

import json
import math
import os
import sys

from . import continuity


def _f(x):
    return x if isinstance(x, (int, float)) and math.isfinite(x) else float("nan")


def headline(summary):
    st = summary.get("steady_state") or {}
    q, se = _f(st.get("mean")), _f(st.get("se"))
    qs, qse = _f(st.get("mean_star")), _f(st.get("se_star"))
    ts = _f(st.get("t_steady"))
    steady = bool(st.get("ok")) and math.isfinite(ts)
    regime = summary.get("regime", "unknown")
    lines = []
    if steady:
        lines.append("  steady solid flow rate Q = %.5g +/- %.2g kg/s, Q* = %.4g +/- %.2g "
                     "(steady from t = %.3g s)" % (q, se, qs, qse, ts))
    else:
        lines.append("  NOT STEADY within the run: mean solid flow rate %.5g +/- %.2g kg/s, "
                     "Q* %.4g (not a steady-state figure; run longer)" % (q, se, qs))
    if st.get("warning"):
        lines.append("  steady-state note: %s" % st["warning"])
    # SPEC 7: every result against the continuity bound (ABOVE CONTINUITY
    # BOUND lines when exceeded)
    lines.extend(continuity.lines(summary.get("continuity")))
    lines.append("  regime: %s" % regime)
    pr = summary.get("pressure") or {}
    if "dp_inlet_outlet" in pr:
        lines.append("  pressure drop inlet-outlet %.4g Pa (%s)" % (pr["dp_inlet_outlet"],
                                                                 pr.get("dp_from", "")))
    return lines


def read_summary(case, what):
    """(results/summary.json of the case, its path); (None, path) with a
    line 'what: path (reason)' printed when it cannot be read."""
    path = os.path.join(case, "results", "summary.json")
    try:
        with open(path) as fh:
            return json.load(fh), path
    except (OSError, ValueError) as e:
        print("  %s: %s (%s)" % (what, path, e))
        return None, path


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    summary, _ = read_summary(argv[0] if argv else ".", "no headline figures")
    if summary is None:
        return 1
    print("\n".join(headline(summary)))
    return 0


if __name__ == "__main__":
    sys.exit(main())

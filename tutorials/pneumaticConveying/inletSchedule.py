"""Writes the gas inlet boundary condition of a conveying case to stdout
(the body of 0/U's inlet entry, included from constant/inletVelocity).

Without rampStart in caseParameters: a fixed inlet velocity Ugas.
With rampStart (the hysteresis run, doc/physics.md 7 A): Ugas until rampStart,
then +rampStep every rampInterval up to rampTop, then -rampStep every
rampInterval back to Ugas, held to the end. rampStart is on the time axis
of the post-processing tools (time since the DEM started, settling
included); the fluid's clock starts after settleTime, so the table is
shifted by settleTime. Steps take 1e-6 s (within one fluid step)."""
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
from granularpost import foamio
from granularpost.profiles import step_schedule


def fail(path, key, msg):
    sys.stderr.write("%s: keyword %s: %s\n" % (path, key, msg))
    sys.exit(1)


def schedule(u0, top, step, interval, t0, shift):
    """(time, U) corners of the fluid's inlet table: the plateaus that
    hysteresis_plot.py rebuilds (step_schedule, on the post-processing time
    axis), moved onto the fluid's clock by -shift."""
    _, plateaus = step_schedule(u0, top, step, interval, t0)
    pts = [(0.0, u0)]
    for (a, _, u, _), (_, _, uprev, _) in zip(plateaus[1:], plateaus[:-1]):
        pts.append((a - shift - 1e-6, uprev))
        pts.append((a - shift, u))
    return pts


def main(path):
    p = foamio.read_params(path)
    for key in ("Ugas", "pipeAxis"):
        if key not in p:
            fail(path, key, "missing")
    axis = p["pipeAxis"]
    if axis not in ("x", "y"):
        fail(path, "pipeAxis", "'%s' is not one of x, y" % axis)
    vec = "(%.10g 0 0)" if axis == "x" else "(0 %.10g 0)"
    u0 = p["Ugas"]
    if "rampStart" not in p:
        print("type fixedValue; value uniform %s;" % (vec % u0))
        return 0
    settle = p.get("settleTime", 0.0)
    if p["rampStart"] <= settle:
        fail(path, "rampStart", "%g must be later than settleTime %g" % (p["rampStart"], settle))
    top = p.get("rampTop", 18.0)
    step = p.get("rampStep", 0.5)
    interval = p.get("rampInterval", 1.0)
    if step <= 0 or interval <= 0:
        fail(path, "rampStep/rampInterval", "must be positive")
    if top <= u0 or abs((top - u0) / step - round((top - u0) / step)) > 1e-9:
        fail(path, "rampTop", "%g must exceed Ugas %g by a whole number of rampStep %g" % (top, u0, step))
    pts = schedule(u0, top, step, interval, p["rampStart"], settle)
    if p.get("endTime", 0) < pts[-1][0]:
        sys.stderr.write("%s: warning: endTime %g ends before the schedule (%g)\n"
                         % (path, p.get("endTime", 0), pts[-1][0]))
    print("type uniformFixedValue;")
    print("uniformValue table")
    print("(")
    for t, u in pts:
        print("    (%.10g %s)" % (t, vec % u))
    print(");")
    print("value uniform %s;" % (vec % u0))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else "caseParameters"))

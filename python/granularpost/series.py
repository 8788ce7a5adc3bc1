"""ParaView's series files of a conveying case's particles, on the fluid's clock.

LIGGGHTS writes the particles at every fluid write (``dump custom/vtk`` in
DEM/in.liggghts: legacy binary VTK, ``DEM/post/vtk/particles_<step>.vtk``,
numbered by DEM step). The DEM clock includes the settling (settleTime,
DEM only, before the gas starts); the fluid's clock starts at 0 when the
gas starts. A frame's time in the series is the fluid's:

    t = (step - round(settleTime / dtDem)) * dtDem,   dtDem = dtFluid / nDem

rounded to 1e-12 s, so that it equals the time ParaView's OpenFOAM reader
parses from the time directory's name (0.0025, not 0.0025000000000000005).

Two series:

* ``DEM/post/particles.vtk.series``: the coupled run, t > 0, one frame per
  fluid write, each listed only when the fluid's time directory for it
  exists (in the case or in processor0/). Opened with ``case.foam``, the
  animation steps through the fluid's writes and both show the same
  instant. Time 0 is left out as ParaView's OpenFOAM reader leaves out 0/
  by default (Skip Zero Time): 0/ holds the initial fields (the gas at its
  inlet velocity, void fraction 1), not the solver's state over the settled
  bed.
* ``DEM/post/settling.vtk.series``: the settling, -settleTime <= t <= 0 (the
  last frame is the settled bed the gas starts on). Its own series because
  the fluid has no state there: in one series with case.foam, ParaView would
  show every settling frame over the fluid's first write, a gas flow that
  never met those particles.

Both are rebuilt from the files on disk each time (the Allrun after every
solver segment, the post-processing, or by hand while a run goes on), so a
resumed run's series lists every segment's frames; a file is rewritten
only when its contents change, through a rename (ParaView never reads half
a file).

    python3 -m granularpost.series CASE
"""

import json
import os
import re
import sys

from . import foamio

VTK_DIR = os.path.join("DEM", "post", "vtk")
MAIN = os.path.join("DEM", "post", "particles.vtk.series")
SETTLING = os.path.join("DEM", "post", "settling.vtk.series")
_FRAME = re.compile(r"^particles_(\d+)\.vtk$")


def clock(case):
    """(DEM time step, settling steps) of a case, from its caseParameters."""
    # every parameter of the run (a pipe case's system/parameters), else the
    # case's own file
    path = os.path.join(case, "system", "parameters")
    if not os.path.exists(path):
        path = os.path.join(case, "caseParameters")
    p = foamio.read_params(path)
    for k in ("dtFluid", "nDem", "settleTime"):
        if not isinstance(p.get(k), float):
            raise ValueError("%s/caseParameters: keyword %s missing or not a number (the "
                           "particle frames' times need it)" % (case, k))
    dt = p["dtFluid"] / p["nDem"]
    # LIGGGHTS: variable nSettle equal round(${settleTime}/${dtDem})
    return dt, int(round(p["settleTime"] / dt))


def fluid_time(step, dt, n_settle):
    return round((step - n_settle) * dt, 12) + 0.0  # + 0.0: no -0.0


def frames(case):
    """[(step, path relative to DEM/post)] of the particle VTK files, by step."""
    d = os.path.join(case, VTK_DIR)
    out = []
    if os.path.isdir(d):
        for name in os.listdir(d):
            m = _FRAME.match(name)
            if m:
                out.append((int(m.group(1)), "vtk/" + name))
    return sorted(out)


def fluid_times(case):
    """The fluid's written times (the case's and processor0's directories)."""
    out = set()
    for d in (case, os.path.join(case, "processor0")):
        if not os.path.isdir(d):
            continue
        for name in os.listdir(d):
            try:
                t = float(name)
            except ValueError:
                continue
            if os.path.isdir(os.path.join(d, name)):
                out.add(t)
    return out


def build(case):
    """{'main': [...], 'settling': [...], 'unmatched': [...]}: lists of
    {"name", "time"} (and the coupled frames with no fluid write yet)."""
    dt, n_settle = clock(case)
    written = fluid_times(case)
    tol = 0.25 * dt
    main, settling, unmatched = [], [], []
    for step, name in frames(case):
        t = fluid_time(step, dt, n_settle)
        entry = {"name": name, "time": t}
        if t <= tol:
            settling.append(entry)
        elif any(abs(t - w) <= tol for w in written):
            main.append(entry)
        else:
            unmatched.append(entry)
    return {"main": main, "settling": settling, "unmatched": unmatched}


def _write_series(path, files):
    text = json.dumps({"file-series-version": "1.0", "files": files}, indent=1) + "\n"
    if os.path.exists(path):
        with open(path) as fh:
            if fh.read() == text:
                return False
    tmp = path + ".tmp"
    with open(tmp, "w") as fh:
        fh.write(text)
    os.replace(tmp, path)
    return True


def write(case, log=print):
    """Writes (or refreshes) both series files; returns build()'s lists.
    A case without particle VTK files gets none (nothing is written)."""
    s = build(case)
    if not (s["main"] or s["settling"] or s["unmatched"]):
        return s
    changed = [_write_series(os.path.join(case, MAIN), s["main"]),
               _write_series(os.path.join(case, SETTLING), s["settling"])]
    if any(changed):
        log("series: %s (%d frames, t = %s .. %s s) and %s (%d frames)" % (
            MAIN, len(s["main"]), _t(s["main"], 0), _t(s["main"], -1), SETTLING,
            len(s["settling"])))
    if s["unmatched"]:
        log("series: %d particle frame%s with no fluid write yet left out (t = %s s)" % (
            len(s["unmatched"]), "" if len(s["unmatched"]) == 1 else "s",
            ", ".join("%g" % e["time"] for e in s["unmatched"][:5])))
    return s


def _t(files, k):
    return "%g" % files[k]["time"] if files else "-"


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    if len(argv) != 1:
        sys.stderr.write(__doc__)
        return 2
    try:
        write(argv[0])
    except (OSError, ValueError) as e:
        sys.stderr.write("series: %s\n" % e)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())

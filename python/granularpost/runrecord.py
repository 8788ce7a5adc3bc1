"""What a case's outputs were made with, and whether a run may resume.

Every coupled run keeps ``runRecord/`` in its case directory:

* ``parameters``: the caseParameters entries the outputs depend on (the
  schema's ``fresh`` keys, defaults filled in)
* ``files/<path>``: copies of the dictionaries and DEM inputs that change
  physics or numerics, as they were when the run started
* ``segments``: one line per solver segment, ``start <t0> <date>`` when it
  starts and ``end <t1> <steps> <status>`` when it stops; a segment killed
  before its end line is closed by the next ``prepare`` at the time it
  resumes from
* ``incomplete/``: time directories a kill left half-written, moved aside

``prepare`` decides, before anything runs: a fresh start, a resume from
the latest complete write (same parameters), a case already complete, or
a refusal (the outputs came from other parameters, or run past endTime).
``finish`` records a segment and fails it when the solver advanced fewer
steps than it was asked for. ``coverage`` is what a case's check asserts:
the recorded segments run contiguously from 0 to endTime.
"""

import datetime
import difflib
import os
import re
import shutil
import sys

from . import parameters

# the inputs whose edits change a run's physics or numerics
# (files written from the parameters, such as 0/U and constant/g of a pipe
# case, are covered by the parameters themselves)
RECORDED = ["constant/couplingProperties", "constant/transportProperties",
            "system/fvSchemes", "system/fvSolution", "system/blockMeshDict",
            "system/controlDict", "system/decomposeParDict", "DEM/in.liggghts",
            "DEM/in.insert", "0/p", "0/voidfraction"]
# a file with this mark is written from caseParameters (a pipe case's
# system/decomposeParDict, from nProcs): covered by the parameters, and
# written after the record is made, so not compared
FROM_PARAMETERS = "written by granularpost.pipecase from caseParameters"
TRAILER = b"// ******"
# entries that change what a run reports or when it stops, not its results:
# they may change between segments (a guard limit raised to resume)
FREE_ENTRIES = re.compile(r"^\s*(guards|momentumBudget|demScreen\w*|demLog|log\w*)\b")
RECORD = "runRecord"


def _processor_dirs(case):
    """processor0, processor1, ... of a decomposed case, [] when serial."""
    return sorted((d for d in os.listdir(case) if re.match(r"^processor\d+$", d)
                   and os.path.isdir(os.path.join(case, d))), key=lambda d: int(d[9:]))


def _times(case):
    """Written times (float, name), 0 excluded. A decomposed case's writes
    are its processor directories' (a time any of them holds; the case's
    own time directories are reconstructions of them, for the
    post-processing)."""
    procs = _processor_dirs(case)
    if procs:
        names = set()
        for p in procs:
            names |= {tn for _, tn in _own_times(os.path.join(case, p))}
        return sorted((float(tn), tn) for tn in names)
    return _own_times(case)


def _own_times(case):
    out = []
    for name in os.listdir(case):
        if name == "0" or not os.path.isdir(os.path.join(case, name)):
            continue
        try:
            out.append((float(name), name))
        except ValueError:
            pass
    return sorted(out)


def _fields(case):
    """The fields every written time must hold: those of 0/ that the solver
    writes (generated cell-centre and cell-volume files excluded), and U and phi (a pipe
    case writes its 0/U when a run starts)."""
    names = set()
    d = os.path.join(case, "0")
    if os.path.isdir(d):
        names |= {f for f in os.listdir(d) if os.path.isfile(os.path.join(d, f))
                  and not re.match(r"^(C[xyz]?|V)$", f) and not f.endswith((".orig", ".tmp"))}
    return sorted(names | {"phi", "U"})


def _fields_reason(t, fields, prefix=""):
    for f in fields:
        p = os.path.join(t, f)
        if not os.path.isfile(p):
            return "%s%s missing" % (prefix, f)
        size = os.path.getsize(p)
        with open(p, "rb") as fh:
            fh.seek(max(0, size - 200))
            if TRAILER not in fh.read():
                return "%s%s cut short (%d bytes, no closing line)" % (prefix, f, size)
    if not os.path.isfile(os.path.join(t, "uniform", "time")):
        return "%suniform/time missing" % prefix
    return None


def incomplete_reason(case, name, fields):
    """None if time directory ``name`` is a complete write, else why not
    (a decomposed case: in every processor directory)."""
    procs = _processor_dirs(case)
    for p in procs or [""]:
        why = _fields_reason(os.path.join(case, p, name), fields, p and p + "/")
        if why:
            return why
    rst = os.path.join(case, "DEM", "restart", "liggghts.restart." + name)
    if not os.path.isfile(rst) or os.path.getsize(rst) == 0:
        return "its DEM restart DEM/restart/liggghts.restart.%s is missing or empty" % name
    return None


def has_outputs(case):
    return bool(_times(case)) or any(os.path.exists(os.path.join(case, p)) for p in (
        "DEM/restart", "DEM/post", "log.voidFractionPimpleFoam", "postProcessing",
        "processor0"))


def stale_reconstructions(case, fields):
    """Time directories of a decomposed case that reconstructPar must write
    again: those whose processor write is gone (set aside) and those a
    killed reconstructPar left incomplete."""
    if not _processor_dirs(case):
        return []
    written = {tn for _, tn in _times(case)}
    return [tn for _, tn in _own_times(case)
            if tn not in written or _fields_reason(os.path.join(case, tn), fields) is not None]


def _read(path):
    with open(path) as fh:
        return fh.read()


def _strip(text):
    text = re.sub(r"/\*.*?\*/", " ", text, flags=re.S)
    text = re.sub(r"//[^\n]*", "", text)
    return [l.rstrip() for l in text.split("\n") if l.strip() and not FREE_ENTRIES.match(l)]


def _file_changes(case):
    """[(path, [changed lines])] between the recorded copies and the case."""
    out = []
    for rel in RECORDED:
        rec = os.path.join(case, RECORD, "files", rel)
        cur = os.path.join(case, rel)
        if not os.path.exists(rec) and not os.path.exists(cur):
            continue
        ta = _read(rec) if os.path.exists(rec) else ""
        tb = _read(cur) if os.path.exists(cur) else ""
        if FROM_PARAMETERS in ta or FROM_PARAMETERS in tb:
            continue
        a, b = _strip(ta), _strip(tb)
        if a == b:
            continue
        diff = [l for l in difflib.unified_diff(a, b, lineterm="", n=0)
                if l[:1] in "+-" and not l.startswith(("---", "+++"))]
        out.append((rel, diff or ["(added)" if not a else "(removed)"]))
    return out


def _param_changes(old, new):
    o = dict(l.split(None, 1) for l in old if l.strip())
    n = dict(l.split(None, 1) for l in new if l.strip())
    ch = []
    for k in sorted(set(o) | set(n)):
        if o.get(k) != n.get(k):
            ch.append("%s %s -> %s" % (k, o.get(k, "(unset)"), n.get(k, "(unset)")))
    return ch


def _write_record(case, fp):
    rec = os.path.join(case, RECORD)
    os.makedirs(os.path.join(rec, "files"), exist_ok=True)
    with open(os.path.join(rec, "parameters"), "w") as fh:
        fh.write("\n".join(fp) + "\n")
    for rel in RECORDED:
        src = os.path.join(case, rel)
        if os.path.isfile(src):
            dst = os.path.join(rec, "files", rel)
            os.makedirs(os.path.dirname(dst), exist_ok=True)
            shutil.copyfile(src, dst)


def read_segments(case):
    """[[t0, t1 or None, steps or None, status]] in order."""
    path = os.path.join(case, RECORD, "segments")
    segs = []
    if not os.path.exists(path):
        return segs
    for line in _read(path).split("\n"):
        w = line.split()
        if not w:
            continue
        if w[0] == "start":
            segs.append([float(w[1]), None, None, "running"])
        elif w[0] == "end" and segs:
            segs[-1][1:] = [float(w[1]), int(w[2]), w[3]]
    return segs


def _append_segment_line(case, text):
    with open(os.path.join(case, RECORD, "segments"), "a") as fh:
        fh.write(text + "\n")


def prepare(case, schema, end_time, dt, log=print):
    """Returns (state, start time): state 'fresh', 'resume', 'complete' or
    'refuse' (the reasons already printed)."""
    name = os.path.basename(os.path.abspath(case))
    fp = parameters.fingerprint(os.path.join(case, "caseParameters"), schema)
    rec = os.path.join(case, RECORD, "parameters")
    if not has_outputs(case):
        shutil.rmtree(os.path.join(case, RECORD, "segments"), ignore_errors=True)
        _write_record(case, fp)
        return "fresh", 0.0
    if not os.path.exists(rec):
        log("%s: refusing to run: the case holds outputs of an earlier run (time directories, "
            "DEM/restart or logs) whose parameters were not recorded. ./Allrun -fresh clears "
            "them and starts again; ./Allclean clears them only." % name)
        return "refuse", None
    changes = _param_changes(_read(rec).split("\n"), fp)
    files = _file_changes(case)
    if changes or files:
        log("%s: refusing to run: the outputs here were made with other parameters:" % name)
        for c in changes:
            log("    caseParameters: %s" % c)
        for rel, diff in files:
            log("    %s changed:" % rel)
            for l in diff[:6]:
                log("        %s" % l)
            if len(diff) > 6:
                log("        ... (%d more lines)" % (len(diff) - 6))
        log("  ./Allrun -fresh clears the old run and starts with the new parameters (or undo "
            "the change to resume the old run).")
        return "refuse", None
    # half-written time directories (a kill during a write): moved aside
    fields = _fields(case)
    times = _times(case)
    while times:
        t, tn = times[-1]
        why = incomplete_reason(case, tn, fields)
        if why is None:
            break
        # a decomposed case: every processor directory's copy (those that
        # hold it), and the reconstruction if any
        for p in _processor_dirs(case) or [""]:
            src = os.path.join(case, p, tn)
            if not os.path.isdir(src):
                continue
            dst = os.path.join(case, RECORD, "incomplete", p, tn)
            if os.path.exists(dst):
                shutil.rmtree(dst)
            os.makedirs(os.path.dirname(dst), exist_ok=True)
            shutil.move(src, dst)
        prev = times[-2][1] if len(times) > 1 else "0"
        log("%s: time %s is an incomplete write (%s; the run was killed while writing?): moved "
            "to %s/incomplete/%s; resuming from %s" % (name, tn, why, RECORD, tn, prev))
        times.pop()
    for tn in stale_reconstructions(case, fields):
        # derived from the processor directories: written again after the run
        shutil.rmtree(os.path.join(case, tn))
    latest = times[-1][0] if times else 0.0
    segs = read_segments(case)
    if segs and segs[-1][1] is None:
        # the last segment was killed before it recorded its end
        steps = int(round((latest - segs[-1][0]) / dt))
        _append_segment_line(case, "end %.12g %d interrupted" % (latest, steps))
    if latest > end_time + 0.5 * dt:
        log("%s: refusing to run: the outputs reach t = %g s, past endTime %g s. ./Allrun -fresh "
            "clears them and runs to endTime %g s." % (name, latest, end_time, end_time))
        return "refuse", None
    if latest > end_time - 0.5 * dt:
        return "complete", latest
    if latest == 0.0:
        # nothing complete was written: the earlier attempt counts for nothing
        if os.path.exists(os.path.join(case, RECORD, "segments")):
            os.remove(os.path.join(case, RECORD, "segments"))
        return "fresh", 0.0
    return "resume", latest


def finish(case, start, end_time, dt, solver_rc, log=print):
    """Record the segment from ``start``; 0 if it reached end_time."""
    times = _times(case)
    fields = _fields(case)
    done = [t for t, tn in times if incomplete_reason(case, tn, fields) is None]
    latest = done[-1] if done else 0.0
    steps = int(round((latest - start) / dt))
    ok = solver_rc == 0 and latest > end_time - 0.5 * dt
    _append_segment_line(case, "end %.12g %d %s" % (latest, max(steps, 0),
                                                   "complete" if ok else "stopped"))
    if steps <= 0:
        log("the solver advanced 0 fluid steps from t = %g s (asked for %d to endTime %g s)"
            % (start, int(round((end_time - start) / dt)), end_time))
        return 1
    if not ok:
        log("the solver stopped at t = %g s after %d of the %d fluid steps asked for (endTime "
            "%g s)" % (latest, steps, int(round((end_time - start) / dt)), end_time))
        return 1
    return 0


def coverage(case, end_time, dt):
    """(ok, message): the recorded segments run from 0 to end_time without a
    gap, and each advanced. A segment that restarts from an earlier write
    (a later one was set aside) supersedes what came after that write."""
    segs = read_segments(case)
    if not segs:
        return False, "no solver segment recorded (runRecord/segments): nothing was computed"
    chain = []
    for t0, t1, steps, status in segs:
        if t1 is None:
            return False, "a segment from t = %g s is still open (running, or killed)" % t0
        while chain and chain[-1][0] >= t0 - 0.5 * dt:
            chain.pop()
        if chain and chain[-1][1] > t0 + 0.5 * dt:
            a = chain[-1]
            chain[-1] = [a[0], t0, int(round((t0 - a[0]) / dt)), "resumed earlier"]
        chain.append([t0, t1, steps, status])
    t, total, parts = 0.0, 0, []
    for t0, t1, steps, status in chain:
        if abs(t0 - t) > 0.5 * dt:
            return False, "segments leave a gap from t = %g to %g s" % (t, t0)
        if steps is None or steps <= 0:
            return False, "a segment from t = %g s advanced 0 steps" % t0
        total += steps
        parts.append("%g-%g s (%d steps%s)" % (t0, t1, steps,
                                                "" if status == "complete" else ", " + status))
        t = t1
    expect = int(round(end_time / dt))
    if abs(t - end_time) > 0.5 * dt or total != expect:
        return False, ("segments reach t = %g s with %d fluid steps; endTime %g s needs %d"
                       % (t, total, end_time, expect))
    return True, "%d fluid steps computed in %d segment%s: %s" % (
        total, len(parts), "" if len(parts) == 1 else "s", ", ".join(parts))


def main(argv=None):
    import argparse
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("cmd", choices=["prepare", "start", "finish", "coverage"])
    ap.add_argument("case")
    ap.add_argument("--schema")
    ap.add_argument("--end", type=float, required=True)
    ap.add_argument("--dt", type=float, required=True)
    ap.add_argument("--from", dest="start", type=float, default=0.0)
    ap.add_argument("--rc", type=int, default=0)
    a = ap.parse_args(argv)
    if a.cmd == "prepare":
        try:
            # the verdict goes to stdout (the caller reads it), the reasons to
            # the terminal
            state, t = prepare(a.case, a.schema, a.end, a.dt,
                               log=lambda m: sys.stderr.write(m + "\n"))
        except ValueError as e:
            sys.stderr.write("%s\n" % e)
            return 2
        print("%s %s" % (state, "" if t is None else "%.12g" % t))
        return 0
    if a.cmd == "start":
        _append_segment_line(a.case, "start %.12g %s" % (
            a.start, datetime.datetime.now().isoformat(timespec="seconds")))
        return 0
    if a.cmd == "finish":
        return finish(a.case, a.start, a.end, a.dt, a.rc,
                      log=lambda m: sys.stderr.write(m + "\n"))
    ok, msg = coverage(a.case, a.end, a.dt)
    print(msg)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())

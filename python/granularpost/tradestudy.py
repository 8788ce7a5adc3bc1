"""Speed/accuracy trade study: run one case at several values of one
numerical setting, measure the cost of each run and its error against a
reference run (the finest value), and write a table and a cost-versus-error
(Pareto) plot.

A *setting* maps one value to the case edits it implies, so the other
numerical parameters follow it the way a user would keep them consistent:

=================  ==========================================================
demStep            DEM step as a fraction of the collision time t_c
                   (value 20 means dt_DEM = t_c/20). t_c = pi sqrt(m_eff/kn),
                   m_eff = m/2 (SPEC section 1, the coupling's start-up
                   check). The fluid step is kept, nDem = ceil(dtFluid/dt).
stiffness          spring stiffness kn (N/m); the DEM step follows t_c at the
                   case's own fraction t_c/dt_DEM (nDem recomputed).
demPerFluid        DEM steps per fluid step; the DEM step is kept and the
                   fluid step is nDem times it.
courant            nominal fluid Courant number Ugas dtFluid / dy (inlet
                   velocity over the axial cell size); dtFluid rounded to a
                   whole number of the case's DEM steps.
voidFraction       centre | neighbourhood | divided (SPEC eq. 10-12).
coupling           implicit | explicit momentum coupling (SPEC eq. 4).
cellSize           cell size in mm, square cells across and along the pipe.
=================  ==========================================================

Cost is the CPU time of the coupled loop (the coupling's timing report at
the end of the solver log, summed over restart segments), which unlike the
wall time is not inflated when other runs share the cores; the wall time is
kept alongside.

Errors against the reference, per scene (``metrics``):

conveying       steady solid flow rate Q (QError, relative), concentration
                profile (profileError, relative L2 of phi over the strips),
                pressure drop dp inlet to outlet (dpError, relative); the
                combined standard error of the two flow rates relative to
                the reference's (QNoise) is the noise floor of QError.
settling        terminal velocity (relative) and velocity history (largest
                difference over the common times, relative to the
                reference's terminal velocity).
fluidizedBed    mean bed porosity (relative).

Names: the suite's one name per quantity (granularpost.csvio): Q, Q_se, dp,
QError, ... Archives and tables written before used flowRate, flowRateSE,
pressureDrop, flowRateError, ...: they are read under the new names.

Archive (``--archive DIR``, tutorials/tradeStudy/results/points/<stage>/):
``<case>.json`` per finished run (cost, metrics, numerics note) and
``_stage.json``, the stage's definition (scene, setting, reference, limits,
every value with its note and status), from which ``rebuild`` writes the
stage's tables and plot without any run directory.
"""

import glob
import json
import math
import os
import re

from . import caseio, csvio, metrics

SETTINGS = ("demStep", "stiffness", "demPerFluid", "courant", "voidFraction",
            "coupling", "cellSize")
CATEGORICAL = {"voidFraction": ("centre", "neighbourhood", "divided"),
               "coupling": ("implicit", "explicit")}
# the direction of "finer": the reference is the finest numeric value
FINER = {"demStep": max, "stiffness": max, "demPerFluid": min, "courant": min,
         "cellSize": min}
REFERENCE = {"voidFraction": "divided", "coupling": "implicit"}
COUPLING_FILE = "constant/couplingProperties"


class SettingError(ValueError):
    pass


def _need(params, keys, setting, path):
    miss = [k for k in keys if k not in params]
    if miss:
        raise SettingError("%s: setting '%s' needs the keys %s, missing: %s"
                           % (path, setting, ", ".join(keys), ", ".join(miss)))


def contact_time(params):
    """t_c = pi sqrt(m_eff/kn), m_eff = m/2 (two equal spheres, undamped)."""
    m = float(params["rhoP"]) * math.pi / 6.0 * float(params["d"]) ** 3
    return math.pi * math.sqrt(0.5 * m / float(params["kn"]))


def _axial_cells(params):
    """The key of the cell count along the pipe: nCellsX in the pipe case's
    frame (x along the pipe), nCellsY in runs made before it (axis y)."""
    return "nCellsX" if "inclination" in params else "nCellsY"


def courant_number(params, dt):
    """Nominal fluid Courant number Ugas dt / dx_axial (axial cell size)."""
    return float(params["Ugas"]) * dt / (float(params["pipeLength"])
                                         / float(params[_axial_cells(params)]))


def edits_for(setting, value, params, path="caseParameters"):
    """The case edits of one value: a dict of caseParameters keys, plus keys
    of the form 'constant/couplingProperties:<entry>' for that file, and a
    'note' describing the resulting numerics."""
    if setting not in SETTINGS:
        raise SettingError("unknown setting '%s'; valid settings: %s"
                           % (setting, ", ".join(SETTINGS)))
    if setting in CATEGORICAL:
        if value not in CATEGORICAL[setting]:
            raise SettingError("setting '%s': value '%s' not allowed; valid values: %s"
                               % (setting, value, ", ".join(CATEGORICAL[setting])))
        key = "voidFractionModel" if setting == "voidFraction" else "momentumCoupling"
        return {COUPLING_FILE + ":" + key: value, "note": "%s %s" % (key, value)}
    try:
        v = float(value)
    except ValueError:
        raise SettingError("setting '%s' takes a number, got '%s'" % (setting, value))
    if v <= 0:
        raise SettingError("setting '%s' takes a positive number, got '%s'" % (setting, value))
    if setting in ("demStep", "stiffness", "demPerFluid", "courant"):
        _need(params, ["dtFluid", "nDem"], setting, path)
    dtf, ndem = float(params.get("dtFluid", 0)), int(params.get("nDem", 1))
    if setting == "demStep":
        _need(params, ["d", "rhoP", "kn"], setting, path)
        tc = contact_time(params)
        n = max(1, int(math.ceil(dtf / (tc / v) - 1e-9)))
        return {"nDem": n, "note": "dt_DEM = t_c/%.4g (t_c %.4g s, %d per fluid step)"
                % (tc * n / dtf, tc, n)}
    if setting == "stiffness":
        _need(params, ["d", "rhoP", "kn"], setting, path)
        frac = contact_time(params) / (dtf / ndem)
        p2 = dict(params, kn=v)
        tc = contact_time(p2)
        n = max(1, int(math.ceil(dtf / (tc / frac) - 1e-9)))
        return {"kn": "%g" % v, "nDem": n,
                "note": "kn %g N/m, t_c %.4g s, dt_DEM = t_c/%.4g" % (v, tc, tc * n / dtf)}
    if setting == "demPerFluid":
        n = int(round(v))
        if abs(n - v) > 1e-9:
            raise SettingError("setting 'demPerFluid' takes a whole number, got '%s'" % value)
        dtd = dtf / ndem
        note = "dtFluid %.4g s = %d x dt_DEM %.4g s" % (n * dtd, n, dtd)
        # at a fixed DEM step this is also the fluid Courant axis
        if all(k in params for k in ("Ugas", "pipeLength", _axial_cells(params))):
            note += " (Co %.3g)" % courant_number(params, n * dtd)
        return {"nDem": n, "dtFluid": "%.10g" % (n * dtd), "note": note}
    if setting == "courant":
        _need(params, ["Ugas", "pipeLength", _axial_cells(params)], setting, path)
        dtd = dtf / ndem
        # dtFluid for Courant v, rounded to whole DEM steps
        n = max(1, int(round(v / courant_number(params, dtd))))
        return {"nDem": n, "dtFluid": "%.10g" % (n * dtd),
                "note": "Co %.3g: dtFluid %.4g s = %d DEM steps"
                % (courant_number(params, n * dtd), n * dtd, n)}
    if setting == "cellSize":
        _need(params, ["pipeWidth", "pipeLength"], setting, path)
        h = v * 1e-3
        nx = int(round(float(params["pipeWidth"]) / h))
        ny = int(round(float(params["pipeLength"]) / h))
        if nx < 1 or abs(nx * h - float(params["pipeWidth"])) > 1e-9 or \
                abs(ny * h - float(params["pipeLength"])) > 1e-9:
            raise SettingError("setting 'cellSize': %s mm does not divide the pipe (%s x %s m)"
                               % (value, params["pipeWidth"], params["pipeLength"]))
        if "inclination" in params:
            # x along the pipe: nCellsX = L/h, nCellsY = W/h
            return {"nCellsX": ny, "nCellsY": nx, "note": "%d x %d cells of %g mm" % (ny, nx, v)}
        return {"nCellsX": nx, "nCellsY": ny, "note": "%d x %d cells of %g mm" % (nx, ny, v)}
    raise SettingError(setting)  # pragma: no cover


def apply_edits(case, edits, params_file="caseParameters"):
    """Write the edits into the case; returns the caseParameters keys that
    had to be appended."""
    own = {k: v for k, v in edits.items() if ":" not in k and k != "note"}
    appended = caseio.set_case_parameters(os.path.join(case, params_file), own)
    by_file = {}
    for k, v in edits.items():
        if ":" in k:
            f, key = k.split(":", 1)
            by_file.setdefault(f, {})[key] = v
    for f, upd in by_file.items():
        path = os.path.join(case, f)
        if not os.path.exists(path):
            raise SettingError("%s: file not found (needed for %s)" % (path, ", ".join(upd)))
        caseio.set_case_parameters(path, upd)
    return appended


def reference_value(setting, values):
    if setting in FINER:
        return FINER[setting](values, key=float)
    ref = REFERENCE[setting]
    return ref if ref in values else values[0]


# ------------------------------------------------------------------ cost
_TIMING = re.compile(r"^Coupling timing .* wall ([0-9.eE+-]+) s(?:, cpu \(all ranks\) "
                     r"([0-9.eE+-]+) s)?:", re.M)


_PROGRESS = re.compile(r"^Progress: t = ([0-9.eE+-]+) s .*?wall ([0-9.eE+-]+) s", re.M)


def _progress_span(log):
    """(first, last) simulated time and the last wall figure of the
    progress lines of one log segment, or None."""
    first = last = wall = None
    with open(log, "rb") as fh:
        head = fh.read(1 << 20).decode(errors="replace")
        m = _PROGRESS.search(head)
        if m:
            first = float(m.group(1))
        fh.seek(max(0, os.path.getsize(log) - (1 << 20)))
        for m in _PROGRESS.finditer(fh.read().decode(errors="replace")):
            last, wall = float(m.group(1)), float(m.group(2))
    return None if first is None or last is None else (first, last, wall)


def _segment_cost(logs):
    """(cpu, wall, n_estimated) of one run's log segments, or None."""
    cpu = wall = 0.0
    found, have_cpu = False, True
    unreported, rep_span = [], 0.0
    for log in logs:
        # the report closes the log, which runs to many MB over a 10 s case
        with open(log, "rb") as fh:
            fh.seek(max(0, os.path.getsize(log) - 65536))
            tail = fh.read().decode(errors="replace")
        last = None
        for m in _TIMING.finditer(tail):
            last = m
        if last and "run total over" in last.group(0):
            # the coupling carried the earlier segments' totals over the
            # restart: this report is the whole run's
            c = None if last.group(2) is None else float(last.group(2))
            return c, float(last.group(1)), 0
        span = _progress_span(log)
        if last:
            found = True
            wall += float(last.group(1))
            if last.group(2) is None:
                have_cpu = False
            else:
                cpu += float(last.group(2))
            if span:
                rep_span += span[1] - span[0]
        elif span and span[1] > span[0]:
            unreported.append(span)
    if not found:
        return None
    n_est = 0
    if unreported and have_cpu and rep_span > 0:
        rate = cpu / rep_span
        for first, lastt, w in unreported:
            cpu += rate * (lastt - first)
            wall += w or 0.0
            n_est += 1
    return (cpu if have_cpu else None), wall, n_est


def solver_cost(case, solver="voidFractionPimpleFoam", detail=False):
    """(cpu_s, wall_s) of the coupled loop from the coupling's timing report,
    summed over the log segments (a restarted run keeps the earlier ones as
    log.<solver>.<k>) and over the runs of a multi-run case (run-*/); cpu is
    None when a log predates the cpu figure; None when no log reports.

    A report marked "run total over K segments" already holds the earlier
    segments (the coupling reads them back at a restart). Without it (runs
    older than that), a segment killed before its report is costed at the
    CPU per simulated second of the run's reported segments over the
    simulated time its progress lines cover, its wall from its last progress
    line; detail=True adds the number of segments so estimated."""
    runs = [[os.path.join(case, "log." + solver)] +
            sorted(glob.glob(os.path.join(case, "log." + solver + ".[0-9]*")))]
    runs += [[log] for log in sorted(glob.glob(os.path.join(case, "run-*", "log." + solver)))]
    cpu, wall, n_est, found, have_cpu = 0.0, 0.0, 0, False, True
    for logs in runs:
        r = _segment_cost([log for log in logs if os.path.isfile(log)])
        if r is None:
            continue
        found = True
        if r[0] is None:
            have_cpu = False
        else:
            cpu += r[0]
        wall += r[1]
        n_est += r[2]
    if not found:
        return None
    out = ((cpu if have_cpu else None), wall)
    return out + (n_est,) if detail else out


# --------------------------------------------------------------- metrics
def conveying_metrics(case):
    """Steady flow rate (+SE), concentration profile and pressure drop from
    the suite's post-processing (results/ of postprocess_case.py)."""
    try:
        _, m = metrics.read(case)
        return {"Q": metrics.value(m, "Q"), "Q_se": metrics.value(m, "Q", "se"),
                "profile": metrics.value(m, "phiProfile") or [],
                "dp": metrics.value(m, "dp")}
    except FileNotFoundError:
        pass
    # runs post-processed before metrics.json existed
    with open(os.path.join(case, "results", "summary.json")) as fh:
        s = json.load(fh)
    ss = s.get("steady_state", {})
    phi = [float(r["phi"]) for r in
           csvio.read_rows(os.path.join(case, "results", "concentration_profile.csv"))]
    return {"Q": ss.get("mean"), "Q_se": ss.get("se"),
            "profile": phi, "dp": s.get("pressure", {}).get("dp_inlet_outlet")}


def canonical_metrics(m):
    """A run's metrics under the suite's names (archives written before
    carry flowRate, flowRateSE, pressureDrop)."""
    out = csvio.canonical_row(m or {})
    if "history" in out and out["history"] is not None:
        out["history"] = tuple(out["history"])
    return out


def settling_metrics(case):
    """Terminal velocity and history from DEM/post/velocity.dat (t, v)."""
    files = sorted(glob.glob(os.path.join(case, "run-*", "DEM", "post", "velocity.dat")))
    path = files[0] if files else os.path.join(case, "DEM", "post", "velocity.dat")
    t, v = [], []
    with open(path) as fh:
        for line in fh:
            p = line.split()
            if len(p) >= 2 and not line.startswith("#"):
                try:
                    t.append(float(p[0]))
                    v.append(float(p[-1]))
                except ValueError:
                    pass
    return {"terminalVelocity": v[-1] if v else None, "history": (t, v)}


def fluidized_metrics(case):
    """Mean bed porosity from the checker's results/metrics.json."""
    _, m = metrics.read(case)
    return {"porosity": metrics.value(m, "porosity")}


SCENES = {"conveying": conveying_metrics, "settling": settling_metrics,
          "fluidizedBed": fluidized_metrics}


def _rel(a, b):
    if a is None or b is None or b == 0:
        return None
    return abs(float(a) - float(b)) / abs(float(b))


def errors(scene, m, ref):
    """Errors of metrics m against the reference metrics ref."""
    m, ref = canonical_metrics(m), canonical_metrics(ref)
    if scene == "conveying":
        e = {"QError": _rel(m.get("Q"), ref.get("Q")),
             "dpError": _rel(m.get("dp"), ref.get("dp"))}
        mp, rp = m.get("profile") or [], ref.get("profile") or []
        if mp and len(mp) == len(rp):
            num = sum((a - b) ** 2 for a, b in zip(mp, rp))
            den = sum(b ** 2 for b in rp)
            e["profileError"] = math.sqrt(num / den) if den > 0 else None
        else:
            e["profileError"] = None
        se = [x for x in (m.get("Q_se"), ref.get("Q_se")) if x is not None]
        if se and ref.get("Q"):
            e["QNoise"] = math.sqrt(sum(x * x for x in se)) / abs(ref["Q"])
        return e
    if scene == "settling":
        e = {"terminalVelocityError": _rel(m.get("terminalVelocity"),
                                           ref.get("terminalVelocity"))}
        (t, v), (tr, vr) = m.get("history") or ([], []), ref.get("history") or ([], [])
        if t and tr and ref["terminalVelocity"]:
            import numpy as np
            lo, hi = max(t[0], tr[0]), min(t[-1], tr[-1])
            tt = np.linspace(lo, hi, 200)
            d = np.interp(tt, t, v) - np.interp(tt, tr, vr)
            e["historyError"] = float(np.max(np.abs(d)) / abs(ref["terminalVelocity"]))
        return e
    if scene == "fluidizedBed":
        return {"porosityError": _rel(m["porosity"], ref["porosity"])}
    raise SettingError("unknown scene '%s'; valid scenes: %s" % (scene, ", ".join(SCENES)))


ERROR_KEYS = {"conveying": ["QError", "profileError", "dpError", "QNoise"],
              "settling": ["terminalVelocityError", "historyError"],
              "fluidizedBed": ["porosityError"]}
PRIMARY = {"conveying": "QError", "settling": "terminalVelocityError",
           "fluidizedBed": "porosityError"}


def pareto(rows, cost="cpu", err=None):
    """Names of the rows on the cost/error Pareto front (no other row is
    both cheaper and at least as accurate)."""
    pts = [(r[cost], r[err], r["value"]) for r in rows
           if r.get(cost) is not None and r.get(err) is not None]
    front = []
    for c, e, v in pts:
        if not any((c2 <= c and e2 <= e) and (c2 < c or e2 < e) for c2, e2, _ in pts):
            front.append(v)
    return front


def cheapest_within(rows, limits, cost="cpu"):
    """The cheapest row whose errors are all under their limits
    ({error_key: limit}); None when no row qualifies."""
    ok = [r for r in rows if r.get(cost) is not None and
          all(r.get(k) is not None and r[k] <= lim for k, lim in limits.items())]
    return min(ok, key=lambda r: r[cost]) if ok else None


# ---------------------------------------------------------------- tables
# the unit of a setting's values (the tables' value column)
SETTING_UNITS = {"demStep": "-", "stiffness": "N/m", "demPerFluid": "-", "courant": "-",
                 "voidFraction": "-", "coupling": "-", "cellSize": "mm"}
# the figures a table shows next to the errors, and their units
FIGURES = ("Q", "Q_se", "dp", "terminalVelocity", "porosity")
STAGE_FILE = "_stage.json"
LABELS = {"QError": "flow rate Q", "profileError": "concentration profile",
          "dpError": "pressure drop dp", "terminalVelocityError": "terminal velocity",
          "historyError": "velocity history", "porosityError": "bed porosity"}


def canonical_limits(limits):
    """{error: fraction} under the suite's names (flowRateError=0.02 is
    QError=0.02)."""
    return {csvio.canonical_name(k): v for k, v in limits.items()}


def archived(archive, name):
    """The archived figures of a finished run (see collect), or None; the
    metrics under the suite's names, whatever names the archive used."""
    if not archive:
        return None
    path = os.path.join(archive, name + ".json")
    if not os.path.exists(path):
        return None
    with open(path) as fh:
        rec = json.load(fh)
    rec["metrics"] = canonical_metrics(rec.get("metrics"))
    if rec.get("errors"):
        rec["errors"] = csvio.canonical_row(rec["errors"])
    return rec


def archive_run(archive, name, row, metrics):
    """Keeps a finished run's cost, metrics and numerics note in
    archive/<case>.json (a directory in the repository), so that the study
    can be finished in another run directory or on another machine without
    re-running it, and its tables rebuilt without any run directory."""
    os.makedirs(archive, exist_ok=True)
    rec = {"value": row["value"], "status": "done", "cpu": row.get("cpu"),
           "wall": row.get("wall"), "cpu_is_wall": bool(row.get("cpu_is_wall")),
           "cpu_estimated": int(row.get("cpu_estimated") or 0),
           "metrics": canonical_metrics(metrics)}
    if row.get("note"):
        rec["note"] = row["note"]
    tmp = os.path.join(archive, name + ".json.tmp")
    with open(tmp, "w") as fh:
        json.dump(rec, fh, indent=1)
    os.replace(tmp, os.path.join(archive, name + ".json"))


def write_stage(archive, scene, setting, ref, limits, rows):
    """archive/_stage.json: what the stage's table is made of (scene,
    setting, reference, limits, and every value in the table's order with
    its numerics note and status), so that rebuild() redoes the table from
    the archive alone."""
    os.makedirs(archive, exist_ok=True)
    rec = {"scene": scene, "setting": setting, "reference": ref,
           "limits": canonical_limits(limits),
           "values": [{"value": r["value"], "case": r["case"], "note": r.get("note", ""),
                       "status": r.get("status", "missing")} for r in rows]}
    tmp = os.path.join(archive, STAGE_FILE + ".tmp")
    with open(tmp, "w") as fh:
        json.dump(rec, fh, indent=1)
    os.replace(tmp, os.path.join(archive, STAGE_FILE))


def read_stage(archive):
    """The stage record of an archive (see write_stage), or None."""
    path = os.path.join(archive, STAGE_FILE)
    if not os.path.exists(path):
        return None
    with open(path) as fh:
        st = json.load(fh)
    st["limits"] = canonical_limits(st.get("limits", {}))
    return st


def finish_rows(rows, metrics, scene, ref, limits, recorded=None):
    """Errors against the reference, the figures, speedup, Pareto front and
    the cheapest value within the limits, in place. recorded: {value:
    errors} kept with a point whose inputs to the errors are gone (a run
    recovered from a table): used as they are."""
    recorded = recorded or {}
    if ref not in metrics:
        return rows
    for row in rows:
        m = metrics.get(row["value"])
        if m is None:
            continue
        if row["value"] in recorded:
            row.update({k: v for k, v in recorded[row["value"]].items()
                        if k in ERROR_KEYS[scene]})
        else:
            row.update(errors(scene, m, metrics[ref]))
        for k in FIGURES:
            if k in m:
                row[k] = m[k]
    refcpu = next((r["cpu"] for r in rows if r["reference"]), None)
    for row in rows:
        if refcpu and row.get("cpu"):
            row["speedup"] = refcpu / row["cpu"]
    done = [r for r in rows if r["value"] in metrics]
    front = pareto(done, err=PRIMARY[scene])
    best = cheapest_within(done, limits)
    for row in rows:
        row["pareto"] = row["value"] in front
        row["chosen"] = best is not None and row["value"] == best["value"]
    return rows


def collect(rundir, scene, setting, values, ref, edits, limits, archive=None):
    """One row per value: status, numerics note, cost, metrics, errors
    against the reference; the cheapest value within the limits and the
    Pareto front flagged. With archive, a finished run's figures are kept
    there, and a run missing from rundir is taken from there; the stage's
    definition is written there too (write_stage)."""
    limits = canonical_limits(limits)
    status = {}
    spath = os.path.join(rundir, "sweep_status.csv")
    if os.path.exists(spath):
        status = {r["case"]: r for r in csvio.read_rows(spath, canonical=False)}
    from .sweeprun import case_name
    metrics, rows = {}, []
    for v in values:
        name = case_name([(setting, v)])
        case = os.path.join(rundir, name)
        st = status.get(name, {})
        row = {"value": v, "case": name, "status": st.get("status", "missing"),
               "note": edits[v].get("note", ""), "reference": v == ref}
        cost = solver_cost(case, detail=True) if os.path.isdir(case) else None
        row["cpu"], row["wall"], row["cpu_estimated"] = cost if cost else (None, None, 0)
        if row["cpu"] is None and row["wall"] is not None:
            row["cpu_is_wall"] = True
            row["cpu"] = row["wall"]
        # a validation case exits non-zero when its own target misses (the
        # point the study is about): its figures still count
        failed = row["status"] == "failed" and os.path.isdir(case)
        if row["status"] == "done" or failed:
            try:
                metrics[v] = SCENES[scene](case)
                if failed:
                    row["status"] = "done"
                    row["note"] += " (the case's own check: FAIL)"
                if archive:
                    archive_run(archive, name, row, metrics[v])
            except (OSError, ValueError, KeyError) as e:
                if not failed:
                    row["status"] = "no results (%s)" % e
        kept = archived(archive, name) if row["status"] != "done" else None
        if kept:
            row.update(status="done", cpu=kept.get("cpu"), wall=kept.get("wall"),
                       cpu_is_wall=kept.get("cpu_is_wall", False),
                       cpu_estimated=kept.get("cpu_estimated", 0))
            if kept.get("note"):
                row["note"] = kept["note"]
            metrics[v] = kept["metrics"]
        rows.append(row)
    finish_rows(rows, metrics, scene, ref, limits)
    if archive:
        write_stage(archive, scene, setting, ref, limits, rows)
    return rows


def collect_archived(archive):
    """(stage record, rows) of a stage from its archive alone (the stage
    record and the points), as collect made them; rows finished."""
    st = read_stage(archive)
    if st is None:
        raise FileNotFoundError("%s: no %s (the stage's definition; written by "
                                "trade_study.py --archive)" % (archive, STAGE_FILE))
    scene, ref = st["scene"], st["reference"]
    metrics, recorded, rows = {}, {}, []
    for item in st["values"]:
        v = item["value"]
        row = {"value": v, "case": item["case"], "status": item.get("status", "missing"),
               "note": item.get("note", ""), "reference": v == ref,
               "cpu": None, "wall": None, "cpu_estimated": 0}
        rec = archived(archive, item["case"])
        if rec is not None and rec.get("status", "done") == "done":
            row.update(status="done", cpu=rec.get("cpu"), wall=rec.get("wall"),
                       cpu_is_wall=rec.get("cpu_is_wall", False),
                       cpu_estimated=rec.get("cpu_estimated", 0))
            metrics[v] = rec["metrics"]
            if rec.get("errors") and rec.get("reference", ref) == ref:
                recorded[v] = rec["errors"]
        rows.append(row)
    finish_rows(rows, metrics, scene, ref, st["limits"], recorded)
    return st, rows


def rebuild(archive, outdir, name=None):
    """Writes <outdir>/<name>_trade_<setting>.{csv,md,png} (name: the
    archive's directory name, the stage) from the archive alone."""
    st, rows = collect_archived(archive)
    name = name or os.path.basename(os.path.normpath(archive))
    base = os.path.join(outdir, "%s_trade_%s" % (name, st["setting"]))
    return write_outputs(None, st["scene"], st["setting"], rows, st["reference"],
                         st["limits"], base=base, stage=name)


def _f(x, fmt="%.4g"):
    return "" if x is None else (fmt % x if isinstance(x, float) else str(x))


def write_outputs(rundir, scene, setting, rows, ref, limits, base=None, stage=None):
    """trade_<setting>.{csv,md,png} in rundir (or base.{csv,md,png});
    stage names the stage in the plot's title."""
    limits = canonical_limits(limits)
    keys = ["value", "note", "status", "cpu", "wall", "speedup"] + \
        [k for k in FIGURES if any(k in r for r in rows)] + ERROR_KEYS[scene] + \
        ["pareto", "chosen"]
    base = base or os.path.join(rundir, "trade_" + setting)
    csvio.write_csv(base + ".csv", keys,
                    [[_f(r.get(k), "%.6g") for k in keys] for r in rows],
                    header_comment="trade study: %s (%s scene), reference %s; errors are "
                    "fractions of the reference's figure" % (setting, scene, ref),
                    units={"value": SETTING_UNITS.get(setting, "-")})
    lim = ", ".join("%s <= %g %%" % (k, 100 * v) for k, v in limits.items())
    lines = ["# Trade study: %s (%s scene), reference %s" % (setting, scene, ref), "",
             "Cost: CPU s of the coupled loop%s. Errors relative to the reference run. "
             "Chosen: the cheapest value with %s." % (
                 " (wall s where the log has no CPU figure)"
                 if any(r.get("cpu_is_wall") for r in rows) else "", lim), ""]
    if any(r.get("cpu_estimated") for r in rows):
        lines[-1:-1] = ["", "Costs marked ~ include a log segment killed before its timing "
                        "report (the run resumed from its last write): that segment is "
                        "costed at the CPU per simulated second of the reported ones."]
    head = ["value", "numerics", "status", "cost (s)", "speedup"] + \
        [k.replace("Error", " err %").replace("Noise", " noise %") for k in ERROR_KEYS[scene]] + \
        ["Pareto", "chosen"]
    lines.append("| " + " | ".join(head) + " |")
    lines.append("|" + "---|" * len(head))
    for r in rows:
        cells = [r["value"] + (" (ref)" if r["reference"] else ""), r["note"], r["status"],
                 ("~" if r.get("cpu_estimated") else "") + _f(r.get("cpu"), "%.1f"),
                 _f(r.get("speedup"), "%.2f")]
        cells += [_f(None if r.get(k) is None else 100 * r[k], "%.2f") for k in ERROR_KEYS[scene]]
        cells += ["yes" if r.get("pareto") else "", "**yes**" if r.get("chosen") else ""]
        lines.append("| " + " | ".join(cells) + " |")
    with open(base + ".md", "w") as fh:
        fh.write("\n".join(lines) + "\n")
    pts = [r for r in rows if r.get("cpu") and r.get(PRIMARY[scene]) is not None]
    if pts:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(figsize=(6, 4.2))
        for k, mk in zip(ERROR_KEYS[scene][:3], "osd"):
            if k.endswith("Noise"):
                continue
            xs = [r["cpu"] for r in pts if r.get(k) is not None]
            ys = [max(100 * r[k], 1e-3) for r in pts if r.get(k) is not None]
            if xs:
                ax.scatter(xs, ys, marker=mk, label=LABELS.get(k, k))
        front = sorted((r["cpu"], max(100 * r[PRIMARY[scene]], 1e-3)) for r in pts
                       if r.get("pareto"))
        if front:
            ax.plot(*zip(*front), "k--", lw=0.8,
                    label="Pareto front (%s)" % LABELS.get(PRIMARY[scene], PRIMARY[scene]))
        for r in pts:
            ax.annotate(r["value"], (r["cpu"], max(100 * r[PRIMARY[scene]], 1e-3)),
                        textcoords="offset points", xytext=(4, 4), fontsize=8)
        for k, v in limits.items():
            ax.axhline(100 * v, color="grey", lw=0.6, ls=":")
        ax.set_xscale("log")
        ax.set_yscale("log")
        # costs often span less than a decade: ticks at 1, 2, 5 x 10^k
        from matplotlib import ticker
        ax.xaxis.set_major_locator(ticker.LogLocator(subs=(1.0, 2.0, 5.0)))
        ax.xaxis.set_major_formatter(ticker.FuncFormatter(lambda x, _: "%g" % x))
        ax.xaxis.set_minor_formatter(ticker.NullFormatter())
        ax.set_xlabel("cost: CPU s of the coupled run")
        ax.set_ylabel("relative error against the reference (%)")
        unit = SETTING_UNITS.get(setting, "-")
        ax.set_title("%s%s scene: %s%s (reference %s)" % (
            "stage %s, " % stage if stage else "", scene, setting,
            "" if unit == "-" else " (%s)" % unit, ref), fontsize=10)
        ax.legend(fontsize=7)
        fig.tight_layout()
        fig.savefig(base + ".png", dpi=120)
        plt.close(fig)
    return {"csv": base + ".csv", "md": base + ".md", "png": base + ".png"}

"""Parameter sweeps: copy a template case per grid point, edit its
caseParameters, run ``./Allrun`` with up to j cases at once, keep a status
table, resume an interrupted sweep.

Status table ``<rundir>/sweep_status.csv``: one row per point with the case
name, the parameter values, status (pending / running / done / failed),
return code, wall time (s) and start/end times (UTC).  A point is *done*
when its Allrun returned 0; the runner then also writes the marker file
``<case>/.sweep_done``.  On a re-run:

* done points (status done and marker present) are skipped;
* interrupted points (status running: the sweep was stopped or killed
  while the case ran) continue in place -- ``./Allrun`` is run again in the
  existing case directory, and the cases restart from their last write;
  the status table then counts the run's segments and sums their wall
  times (a segment killed without notice is timed up to the newest file it
  wrote);
* pending points, failed points and done points whose marker is missing are
  run from a fresh copy of the template (the old case directory is moved to
  ``<case>.old<k>``, or removed with --clean); failed points are kept as
  they are with --skip-failed; --clean also restarts interrupted points
  from scratch.
"""

import datetime
import itertools
import os
import re
import shlex
import shutil
import signal
import subprocess
import sys
import threading
import time
from concurrent.futures import ThreadPoolExecutor

from . import casecopy, caseio, csvio, metrics

STATUS_FILE = "sweep_status.csv"
SUITE_ROOT = os.path.abspath(os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                          "..", "..", ".."))
MARKER = ".sweep_done"
BASE_COLUMNS = ["case", "status", "returncode", "wall_time", "start", "end"]


def parse_set(specs):
    """['nParticles=500,1000', 'Ugas=14,18'] -> [('nParticles', ['500',
    '1000']), ('Ugas', ['14', '18'])] (order kept)."""
    out = []
    for s in specs:
        if "=" not in s:
            raise ValueError("--set expects KEY=V1,V2,...: %r" % s)
        k, v = s.split("=", 1)
        k = k.strip()
        vals = [x.strip() for x in v.split(",") if x.strip()]
        if not re.match(r"^[A-Za-z_]\w*$", k) or not vals:
            raise ValueError("bad --set %r" % s)
        out.append((k, vals))
    return out


def _token(v):
    return re.sub(r"[^A-Za-z0-9.+-]", "_", str(v))


def case_name(point, prefix=""):
    """Case name encoding the point, e.g. nParticles500_Ugas14."""
    name = "_".join("%s%s" % (k, _token(v)) for k, v in point)
    return (prefix + "_" + name) if prefix else name


def grid(sets):
    keys = [k for k, _ in sets]
    for combo in itertools.product(*[v for _, v in sets]):
        yield list(zip(keys, combo))


def _now():
    return datetime.datetime.utcnow().strftime("%Y-%m-%dT%H:%M:%SZ")


class Sweep(object):
    def __init__(self, template, rundir, sets, jobs=None, prefix="", command="./Allrun",
                 skip_failed=False, clean=False, timeout=None, log=print, edit=None,
                 params_file="caseParameters", collected=()):
        self.template = os.path.abspath(template)
        self.rundir = os.path.abspath(rundir)
        self.sets = sets
        self.keys = [k for k, _ in sets]
        self.jobs = jobs or os.cpu_count() or 1
        self.prefix = prefix
        self.command = command
        self.skip_failed = skip_failed
        self.clean = clean
        self.timeout = timeout
        self.log = log
        # edit(case_dir, point) writes a point into a fresh copy; default:
        # the point's keys are caseParameters entries
        self.edit = edit
        self.params_file = params_file
        self.lock = threading.Lock()
        self.table = {}
        self.order = []
        self.procs = {}
        self.interrupted = False
        self.resume = set()
        # points finished in an earlier run directory and already collected
        # (a results table kept in the repository): not re-run here
        self.collected = set(collected)
        if not os.path.isdir(self.template):
            raise FileNotFoundError("template case %s not found" % self.template)
        if not os.path.exists(os.path.join(self.template, params_file)):
            raise FileNotFoundError("template %s has no %s" % (self.template, params_file))

    # ---------------------------------------------------------------- table
    @property
    def status_path(self):
        return os.path.join(self.rundir, STATUS_FILE)

    def load_table(self):
        self.table = {}
        if os.path.exists(self.status_path):
            for row in csvio.read_rows(self.status_path, canonical=False):
                self.table[row["case"]] = row

    def units(self):
        """{column: unit} of the swept keys, from the template's schema."""
        if not hasattr(self, "_units"):
            self._units = csvio.schema_units(os.path.join(self.template,
                                                          self.params_file + ".schema"))
            if not self._units:
                self._units = csvio.schema_units(os.path.join(self.template,
                                                              "caseParameters.schema"))
        return self._units

    def save_table(self):
        cols = BASE_COLUMNS[:1] + self.keys + BASE_COLUMNS[1:]
        extra = sorted({k for r in self.table.values() for k in r} - set(cols))
        cols += extra
        names = ([n for n in self.order if n in self.table]
                 + sorted(set(self.table) - set(self.order)))
        # written atomically; a key neither the schema nor the suite's
        # table knows gets the unit '?'
        csvio.write_csv(self.status_path, cols, [self.table[n] for n in names],
                        header_comment="sweep status: one row per point of the grid",
                        units=self.units(), strict=False)

    def update(self, name, **kw):
        with self.lock:
            self.table.setdefault(name, {"case": name}).update(
                {k: ("" if v is None else str(v)) for k, v in kw.items()})
            self.save_table()

    # --------------------------------------------------------------- points
    def points(self):
        return [(case_name(p, self.prefix), p) for p in grid(self.sets)]

    def is_done(self, name):
        row = self.table.get(name)
        return (row is not None and row.get("status") == "done"
                and os.path.exists(os.path.join(self.rundir, name, MARKER)))

    def _segment_wall(self, name):
        """Wall time already spent on an interrupted point: as recorded when
        the sweep stopped it, else (killed without notice) the earlier
        segments' total plus the last segment's start to the newest file in
        the case directory."""
        row = self.table.get(name, {})
        if row.get("wall_time"):
            return float(row["wall_time"])
        try:
            t0 = datetime.datetime.strptime(row.get("segment_start") or row.get("start", ""),
                                            "%Y-%m-%dT%H:%M:%SZ")
        except ValueError:
            return float(row.get("wall_before") or 0.0)
        t0 = t0.replace(tzinfo=datetime.timezone.utc).timestamp()
        newest = t0
        for root, _, files in os.walk(os.path.join(self.rundir, name)):
            for f in files:
                try:
                    newest = max(newest, os.path.getmtime(os.path.join(root, f)))
                except OSError:
                    pass
        return float(row.get("wall_before") or 0.0) + max(0.0, newest - t0)

    def prepare(self, name, point):
        dst = os.path.join(self.rundir, name)
        if name in self.resume:
            return dst
        if os.path.exists(dst):
            if self.clean:
                shutil.rmtree(dst)
            else:
                k = 1
                while os.path.exists("%s.old%d" % (dst, k)):
                    k += 1
                os.rename(dst, "%s.old%d" % (dst, k))
        # the template's source files only (never an earlier run's outputs)
        casecopy.copy_case(self.template, dst)
        if self.edit is not None:
            appended = self.edit(dst, point)
        else:
            appended = caseio.set_case_parameters(os.path.join(dst, self.params_file),
                                                  dict(point))
        if appended:
            self.log("warning: %s: keys %s not in the template's caseParameters; appended"
                     % (name, ", ".join(appended)))
        return dst

    def run_one(self, name, point):
        if self.interrupted:
            return name, "pending"
        resumed = name in self.resume
        before = self._segment_wall(name) if resumed else 0.0
        segments = int(self.table.get(name, {}).get("segments") or 1) + 1 if resumed else 1
        dst = self.prepare(name, point)
        t0 = time.time()
        start = self.table[name].get("start") if resumed else ""
        self.update(name, status="running", start=start or _now(), end="", returncode="",
                    wall_time="", segments=segments, segment_start=_now(),
                    wall_before="%.3f" % before, **dict(point))
        self.log("[sweep] %s %s" % ("resume" if resumed else "start", name))
        with open(os.path.join(dst, "log.sweep"), "a" if resumed else "w") as logf:
            try:
                # no intermediate shell: Allrun is our child (reaped by wait),
                # in its own process group (stopped as a whole on interrupt)
                argv = shlex.split(self.command)
                if (len(argv) == 1 and os.path.isfile(os.path.join(dst, argv[0]))
                        and not os.access(os.path.join(dst, argv[0]), os.X_OK)):
                    argv = ["/bin/sh"] + argv  # script without the exec bit
                p = subprocess.Popen(argv, cwd=dst, stdout=logf,
                                     stderr=subprocess.STDOUT, start_new_session=True)
            except OSError as e:
                logf.write("cannot start: %s\n" % e)
                self.update(name, status="failed", returncode=-1, end=_now(),
                            wall_time="%.3f" % (time.time() - t0))
                return name, "failed"
            with self.lock:
                self.procs[name] = p
            try:
                rc = p.wait(timeout=self.timeout)
            except subprocess.TimeoutExpired:
                self._kill(p)
                rc = p.wait()
                logf.write("\n[sweep] timeout after %s s\n" % self.timeout)
            with self.lock:
                self.procs.pop(name, None)
        wall = time.time() - t0 + before
        if self.interrupted and rc != 0:
            self.update(name, status="running", returncode=rc, wall_time="%.3f" % wall)
            return name, "interrupted"
        status = "done" if rc == 0 else "failed"
        if status == "done":
            with open(os.path.join(dst, MARKER), "w") as fh:
                fh.write("%s %.3f\n" % (_now(), wall))
        self.update(name, status=status, returncode=rc, end=_now(), wall_time="%.3f" % wall)
        self.log("[sweep] %s %s (%.1f s)" % (status, name, wall))
        return name, status

    @staticmethod
    def _kill(p):
        try:
            os.killpg(p.pid, signal.SIGTERM)
        except (ProcessLookupError, PermissionError):
            pass

    def run(self):
        os.makedirs(self.rundir, exist_ok=True)
        # the cases' Allrun find the suite through GF_ROOT
        os.environ.setdefault("GF_ROOT", SUITE_ROOT)
        # validation cases read the family's shared files from ../common
        common = os.path.join(os.path.dirname(self.template), "common")
        if os.path.isdir(common):
            casecopy.ensure_copy(common, os.path.join(self.rundir, "common"))
        self.load_table()
        pts = self.points()
        self.order = [n for n, _ in pts]
        todo = []
        summary = {"skipped_done": [], "skipped_failed": [], "skipped_collected": [],
                   "run": []}
        for name, point in pts:
            if name in self.collected and not self.is_done(name):
                summary["skipped_collected"].append(name)
                continue
            if self.is_done(name):
                summary["skipped_done"].append(name)
                continue
            row = self.table.get(name)
            if (not self.clean and row is not None and row.get("status") == "running"
                    and os.path.exists(os.path.join(self.rundir, name, self.params_file))):
                self.resume.add(name)
                todo.append((name, point))
                continue
            if self.skip_failed and row is not None and row.get("status") == "failed":
                summary["skipped_failed"].append(name)
                continue
            if row is None or row.get("status") not in ("failed",):
                self.table.setdefault(name, {"case": name}).update(
                    dict(point, status="pending"))
            todo.append((name, point))
        with self.lock:
            self.save_table()
        self.log("[sweep] %d points: %d done (skipped), %d collected earlier (skipped), "
                 "%d to run, %d failed kept; %d at once"
                 % (len(pts), len(summary["skipped_done"]), len(summary["skipped_collected"]),
                    len(todo), len(summary["skipped_failed"]), self.jobs))
        pool = ThreadPoolExecutor(max_workers=self.jobs)
        futs = [pool.submit(self.run_one, n, p) for n, p in todo]
        try:
            for f in futs:
                summary["run"].append(f.result())
        except KeyboardInterrupt:
            self.interrupted = True
            with self.lock:
                for p in list(self.procs.values()):
                    self._kill(p)
            pool.shutdown(wait=True)
            raise
        pool.shutdown(wait=True)
        return summary


def run_until_interrupted(sweep, tag="sweep"):
    """sweep.run() with SIGTERM taken as an interrupt like Ctrl-C (the
    running cases are stopped and stay resumable); None when interrupted."""
    def _term(signum, frame):
        raise KeyboardInterrupt
    old = signal.signal(signal.SIGTERM, _term)
    try:
        return sweep.run()
    except KeyboardInterrupt:
        print("[%s] interrupted; re-run the same command to resume" % tag, file=sys.stderr)
        return None
    finally:
        signal.signal(signal.SIGTERM, old)


def collected_cases(paths):
    """Case names listed as done in earlier results tables (CSV with
    'case' and 'status' columns); missing files are ignored."""
    names = set()
    for path in paths:
        if not os.path.exists(path):
            continue
        names |= {r["case"] for r in csvio.read_rows(path) if r.get("status") == "done"}
    return names


RESULT_COLUMNS = ["case", "alpha", "Ugas", "regime", "Q", "Q_se", "Qstar", "Qstar_se",
                  "tSteady", "status", "wall_time"]


def collect(rundir, out_csv=None, post=True, log=print):
    """Collect each done point's steady flow rate Q (+ its SE Q_se), the
    dimensionless rate Qstar (+ Qstar_se), regime and wall time into
    ``<rundir>/sweep_results.csv`` (units on its '# units:' line).  With
    post=True the per-case outputs are (re)computed when missing."""
    import json
    from . import pipeline
    status = os.path.join(rundir, STATUS_FILE)
    if not os.path.exists(status):
        raise FileNotFoundError(status)
    rows = csvio.read_rows(status, canonical=False)
    out_rows = []
    units = {}
    for r in rows:
        case = os.path.join(rundir, r["case"])
        if not units:
            units = csvio.schema_units(os.path.join(case, "caseParameters.schema"))
        rec = dict(r)
        rec.update(Q="", Q_se="", Qstar="", Qstar_se="",
                   tSteady="", regime="failed" if r.get("status") == "failed" else "")
        try:
            params = caseio.case_parameters(case)
            geom = caseio.Geometry(params)
            for k in ("nParticles", "Ugas", "friction", "frictionWall", "restitution"):
                if k in params and k not in rec:
                    rec[k] = params[k]
            rec["alpha"] = "%.4g" % geom.alpha_of(float(params["nParticles"]))
            rec["orientation"] = "horizontal" if geom.horizontal else "vertical"
        except Exception as e:  # noqa: BLE001
            log("collect: %s: %s" % (r["case"], e))
        if r.get("status") == "done":
            summ = os.path.join(case, "results", "summary.json")
            try:
                if post and not os.path.exists(summ):
                    pipeline.postprocess(case, log=lambda *a: None)
                with open(summ) as fh:
                    s = json.load(fh)
                ss = s.get("steady_state", {})
                rec.update(Q=ss.get("mean"), Q_se=ss.get("se"),
                           Qstar=ss.get("mean_star"), Qstar_se=ss.get("se_star"),
                           tSteady=ss.get("t_steady"), regime=s.get("regime", ""),
                           steadyOk=ss.get("ok"), seBatches=ss.get("n_batches"),
                           tauInt=ss.get("tau_int"))
                # every other figure of the run's metrics.json, whatever its
                # scene, under its own name (one name per quantity)
                try:
                    _, m = metrics.read(case)
                    for name, e in m.items():
                        if not isinstance(e.get("value"), (list, dict)):
                            rec.setdefault(name, e.get("value"))
                except FileNotFoundError:
                    pass
            except Exception as e:  # noqa: BLE001
                log("collect: post-processing %s failed: %s" % (r["case"], e))
                rec["regime"] = "unknown"
        out_rows.append(rec)
    out_csv = out_csv or os.path.join(rundir, "sweep_results.csv")
    first = RESULT_COLUMNS
    cols = first + sorted({k for r in out_rows for k in r} - set(first))
    # the values as the summaries hold them (every digit: str of a float)
    csvio.write_csv(out_csv, cols, out_rows, units=units, strict=False,
                    formatter=lambda v: "" if v is None else (repr(v) if isinstance(v, float)
                                                              else v))
    return out_csv, out_rows

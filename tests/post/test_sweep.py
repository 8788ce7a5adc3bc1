"""Sweep runner: grid, parameter edits, status table, parallel runs, resume
after an interruption, failed points, --post collection.  Uses a fake
template case whose Allrun is a small shell script."""
import csv
import os
import signal
import stat
import subprocess
import time

from tests.post import _util
from granularpost import csvio

SWEEP = os.path.join(_util.TOOLS, "sweep.py")

FAKE_ALLRUN = r"""#!/bin/bash
# fake Allrun: logs start/end with a timestamp, sleeps, fails on request
name=$(basename "$PWD")
echo "$name $(date +%s.%N) start $$" >> "$SWEEP_TEST_LOG"
ugas=$(awk '$1=="Ugas"{gsub(";","",$2); print $2}' caseParameters)
sleep "${FAKE_SLEEP:-0.2}"
if [ -e "${FAKE_FAIL_FLAG:-/nonexistent}" ] && [ "$ugas" = "18" ]; then exit 3; fi
if [ -n "$FAKE_MAKE_CASE" ]; then /usr/bin/python3 make_case.py || exit 4; fi
echo "$name $(date +%s.%N) end $$" >> "$SWEEP_TEST_LOG"
"""

MAKE_CASE = r"""
import numpy as np
from granularpost import caseio, synthetic as S
p = caseio.read_case_parameters('.')
g = caseio.Geometry(p)
frames = []
rng = np.random.default_rng(int(p['nParticles']))
for k in range(60):
    xa, xt = S.random_uniform(int(p['nParticles']), g, seed=k)
    frames.append(S.make_frame(g, xa, xt, vaxial=0.5 * float(p['Ugas']) + rng.normal(0, 0.05),
                               step=k * 1000))
S.write_case('.', p, frames, dt=1e-5)
"""


def alive(pid):
    """True if pid is a live process (a zombie, dead but not reaped by an init
    that does not reap, counts as stopped)."""
    try:
        with open("/proc/%d/stat" % pid) as fh:
            return fh.read().rsplit(")", 1)[1].split()[0] != "Z"
    except FileNotFoundError:
        return False


class SweepTest(_util.TmpDirCase):
    def setUp(self):
        super().setUp()
        self.template = os.path.join(self.tmp, "template")
        os.makedirs(self.template)
        with open(os.path.join(self.template, "caseParameters"), "w") as fh:
            fh.write("// template\nnParticles 1000;\nUgas 14;\nfriction 0.3;\n"
                     "pipeAxis y;\nsettleTime 0.0;\n")
        allrun = os.path.join(self.template, "Allrun")
        with open(allrun, "w") as fh:
            fh.write(FAKE_ALLRUN)
        os.chmod(allrun, os.stat(allrun).st_mode | stat.S_IXUSR)
        with open(os.path.join(self.template, "make_case.py"), "w") as fh:
            fh.write(MAKE_CASE)
        self.rundir = os.path.join(self.tmp, "runs")
        self.log = os.path.join(self.tmp, "allrun.log")
        self.env = dict(os.environ, SWEEP_TEST_LOG=self.log, FAKE_SLEEP="0.2")
        self.env.pop("FAKE_FAIL_FLAG", None)

    def sweep(self, *extra, sets=("nParticles=500,1000", "Ugas=14,18"), env=None, jobs=2):
        cmd = [_util.PY, SWEEP, "--template", self.template, "--run-dir", self.rundir,
               "-j", str(jobs)]
        for s in sets:
            cmd += ["--set", s]
        cmd += list(extra)
        return subprocess.run(cmd, env=env or self.env, capture_output=True, text=True,
                              timeout=120)

    def status(self):
        path = os.path.join(self.rundir, "sweep_status.csv")
        # every column has its unit (the template has no schema: the
        # suite's table gives the swept keys' units)
        units = csvio.read_units(path)
        self.assertEqual(set(units), set(csvio.read_columns(path)))
        self.assertEqual((units["wall_time"], units["start"], units["status"]),
                         ("s", "UTC", "-"))
        return {r["case"]: r for r in csvio.read_rows(path, canonical=False)}

    def log_entries(self, kind="start"):
        if not os.path.exists(self.log):
            return []
        with open(self.log) as fh:
            return [l.split() for l in fh if l.split()[2] == kind]

    def test_grid_run_and_table(self):
        r = self.sweep("--list")
        self.assertEqual(r.stdout.split(), ["nParticles500_Ugas14", "nParticles500_Ugas18",
                                            "nParticles1000_Ugas14", "nParticles1000_Ugas18"])
        r = self.sweep()
        self.assertEqual(r.returncode, 0, r.stderr + r.stdout)
        st = self.status()
        self.assertEqual(len(st), 4)
        for name, row in st.items():
            self.assertEqual(row["status"], "done")
            self.assertEqual(row["returncode"], "0")
            self.assertGreaterEqual(float(row["wall_time"]), 0.2)
            self.assertTrue(os.path.exists(os.path.join(self.rundir, name, ".sweep_done")))
        with open(os.path.join(self.rundir, "nParticles500_Ugas18", "caseParameters")) as fh:
            txt = fh.read()
        self.assertIn("nParticles 500;", txt)
        self.assertIn("Ugas 18;", txt)
        self.assertIn("friction 0.3;", txt)  # untouched keys kept
        self.assertEqual(st["nParticles500_Ugas18"]["Ugas"], "18")
        self.assertEqual(len(self.log_entries("start")), 4)
        # a second run does nothing
        r = self.sweep()
        self.assertEqual(r.returncode, 0)
        self.assertIn("4 skipped", r.stdout)
        self.assertEqual(len(self.log_entries("start")), 4)

    def test_parallel_limit(self):
        env = dict(self.env, FAKE_SLEEP="1.0")
        r = self.sweep(env=env, jobs=2)
        self.assertEqual(r.returncode, 0, r.stderr)
        ev = []
        for kind, sign in (("start", 1), ("end", -1)):
            ev += [(float(e[1]), sign) for e in self.log_entries(kind)]
        ev.sort(key=lambda x: (x[0], x[1]))
        run = peak = 0
        for _, s in ev:
            run += s
            peak = max(peak, run)
        self.assertEqual(peak, 2)  # never more than -j cases at once, and 2 overlap

    def test_resume_reruns_unfinished_only(self):
        self.assertEqual(self.sweep().returncode, 0)
        # simulate a crash: one point left 'running' (killed without notice,
        # so no wall time recorded), another lost its marker
        path = os.path.join(self.rundir, "sweep_status.csv")
        rows = csvio.read_rows(path, canonical=False)
        cols = list(rows[0].keys())
        for r in rows:
            if r["case"] == "nParticles1000_Ugas14":
                r["status"] = "running"
                r["wall_time"] = ""
        with open(path, "w", newline="") as fh:
            w = csv.DictWriter(fh, fieldnames=cols)
            w.writeheader()
            w.writerows(rows)
        crashed = os.path.join(self.rundir, "nParticles1000_Ugas14")
        with open(os.path.join(crashed, "partial_output"), "w") as fh:
            fh.write("written before the crash\n")
        os.remove(os.path.join(self.rundir, "nParticles500_Ugas18", ".sweep_done"))
        r = self.sweep()
        self.assertEqual(r.returncode, 0, r.stderr)
        starts = [e[0] for e in self.log_entries("start")]
        self.assertEqual(len(starts), 6)
        self.assertEqual(sorted(starts[4:]), ["nParticles1000_Ugas14", "nParticles500_Ugas18"])
        st = self.status()
        self.assertTrue(all(v["status"] == "done" for v in st.values()))
        # the interrupted point continued in place: its output survives, it
        # ran in two segments, and the first one's wall time is counted
        self.assertTrue(os.path.exists(os.path.join(crashed, "partial_output")))
        self.assertFalse(os.path.exists(crashed + ".old1"))
        self.assertEqual(st["nParticles1000_Ugas14"]["segments"], "2")
        self.assertGreater(float(st["nParticles1000_Ugas14"]["wall_time"]),
                           float(st["nParticles500_Ugas14"]["wall_time"]))
        # a point whose marker is missing is re-run from a fresh copy, the old
        # directory kept aside
        self.assertTrue(os.path.isdir(os.path.join(self.rundir, "nParticles500_Ugas18.old1")))

    def test_collected_points_not_rerun(self):
        # a results table from an earlier run directory (another machine):
        # its done points are skipped, its failed or absent ones run
        table = os.path.join(self.tmp, "earlier_sweep.csv")
        with open(table, "w", newline="") as fh:
            w = csv.DictWriter(fh, fieldnames=["case", "status", "flowRate"])
            w.writeheader()
            w.writerow({"case": "nParticles500_Ugas14", "status": "done", "flowRate": "0.05"})
            w.writerow({"case": "nParticles500_Ugas18", "status": "failed", "flowRate": ""})
        r = self.sweep("--collected", table, "--collected", os.path.join(self.tmp, "none.csv"))
        self.assertEqual(r.returncode, 0, r.stderr + r.stdout)
        starts = sorted(e[0] for e in self.log_entries("start"))
        self.assertEqual(starts, ["nParticles1000_Ugas14", "nParticles1000_Ugas18",
                                  "nParticles500_Ugas18"])
        self.assertIn("1 collected earlier", r.stdout)
        self.assertNotIn("nParticles500_Ugas14", self.status())

    def test_fixed_edits_not_in_the_name(self):
        # a study pinned to settings other than the template's defaults:
        # the pins are written into every case (caseParameters and another
        # file), leave the names alone, and a --set of the same key wins
        os.makedirs(os.path.join(self.template, "constant"))
        with open(os.path.join(self.template, "constant", "couplingProperties"), "w") as fh:
            fh.write("voidFractionModel   divided;\n")
        r = self.sweep("--fixed", "friction=0.5", "--fixed", "Ugas=99",
                       "--fixed", "constant/couplingProperties:voidFractionModel=centre",
                       sets=("nParticles=500", "Ugas=14"), jobs=1)
        self.assertEqual(r.returncode, 0, r.stderr + r.stdout)
        self.assertEqual(list(self.status()), ["nParticles500_Ugas14"])
        case = os.path.join(self.rundir, "nParticles500_Ugas14")
        txt = open(os.path.join(case, "caseParameters")).read()
        self.assertIn("friction 0.5;", txt)
        self.assertIn("Ugas 14;", txt)
        self.assertNotIn("99", txt)
        self.assertIn("voidFractionModel centre;",
                      " ".join(open(os.path.join(case, "constant",
                                                 "couplingProperties")).read().split()))
        # a pin into a file the template lacks is refused before any run
        r = self.sweep("--fixed", "constant/nothing:x=1", sets=("nParticles=700",), jobs=1)
        self.assertEqual(r.returncode, 2)
        self.assertIn("constant/nothing not found", r.stderr)

    def test_failed_points(self):
        flag = os.path.join(self.tmp, "fail")
        open(flag, "w").close()
        env = dict(self.env, FAKE_FAIL_FLAG=flag)
        r = self.sweep(env=env)
        self.assertEqual(r.returncode, 1)
        st = self.status()
        self.assertEqual(st["nParticles500_Ugas18"]["status"], "failed")
        self.assertEqual(st["nParticles500_Ugas18"]["returncode"], "3")
        self.assertEqual(st["nParticles500_Ugas14"]["status"], "done")
        r = self.sweep("--skip-failed", env=env)
        self.assertEqual(len(self.log_entries("start")), 4)  # nothing re-run
        os.remove(flag)
        r = self.sweep("--clean")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(len(self.log_entries("start")), 6)  # the 2 failed re-run
        self.assertTrue(all(v["status"] == "done" for v in self.status().values()))
        self.assertFalse(os.path.exists(os.path.join(self.rundir, "nParticles500_Ugas18.old1")))

    def test_interrupt_and_resume(self):
        env = dict(self.env, FAKE_SLEEP="30")
        cmd = [_util.PY, SWEEP, "--template", self.template, "--run-dir", self.rundir,
               "-j", "2", "--set", "Ugas=14,15,16"]
        p = subprocess.Popen(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
        try:
            deadline = time.time() + 20
            while time.time() < deadline:
                if len(self.log_entries("start")) == 2:
                    break
                time.sleep(0.05)
            self.assertEqual(len(self.log_entries("start")), 2)
            p.send_signal(signal.SIGTERM)
            rc = p.wait(timeout=20)
        finally:
            if p.poll() is None:
                p.kill()
                p.wait()
        self.assertEqual(rc, 130)
        st = self.status()
        self.assertEqual(sorted(v["status"] for v in st.values()),
                         ["pending", "running", "running"])
        # the interrupted Allrun scripts were stopped (no end, pids gone)
        self.assertEqual(self.log_entries("end"), [])
        for e in self.log_entries("start"):
            deadline = time.time() + 5
            while alive(int(e[3])) and time.time() < deadline:
                time.sleep(0.05)
            self.assertFalse(alive(int(e[3])), "Allrun %s still running" % e[3])
        r = self.sweep(sets=("Ugas=14,15,16",))
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertTrue(all(v["status"] == "done" for v in self.status().values()))
        self.assertEqual(len(self.log_entries("start")), 5)  # 2 interrupted + 3
        self.assertEqual(len(self.log_entries("end")), 3)

    def test_post_collect_and_phase_diagram(self):
        env = dict(self.env, FAKE_SLEEP="0", FAKE_MAKE_CASE="1")
        r = self.sweep("--post", sets=("nParticles=100,200", "Ugas=10"), env=env)
        self.assertEqual(r.returncode, 0, r.stderr + r.stdout)
        res = os.path.join(self.rundir, "sweep_results.csv")
        rows = {x["case"]: x for x in csvio.read_rows(res, canonical=False)}
        self.assertEqual(csvio.read_columns(res, canonical=False)[:11], [
            "case", "alpha", "Ugas", "regime", "Q", "Q_se", "Qstar", "Qstar_se", "tSteady",
            "status", "wall_time"])
        units = csvio.read_units(res)
        self.assertEqual(set(units), set(csvio.read_columns(res)))
        self.assertEqual((units["Q"], units["Q_se"], units["Qstar"], units["Ugas"]),
                         ("kg/s", "kg/s", "-", "m/s"))
        self.assertNotIn("?", units.values())
        self.assertEqual(len(rows), 2)
        for n in (100, 200):
            row = rows["nParticles%d_Ugas10" % n]
            # particles move at half the gas velocity: Q* = 0.5 (noise 0.01)
            self.assertAlmostEqual(float(row["Qstar"]), 0.5, delta=0.01)
            self.assertGreater(float(row["Q_se"]), 0.0)
            # Q = Qstar N m Ugas / L (SPEC's particles, the 1 m pipe)
            from granularpost import caseio
            g = caseio.Geometry(caseio.DEFAULT_PARAMETERS)
            m = 1123.0 * 3.141592653589793 / 6 * g.d ** 3
            self.assertAlmostEqual(float(row["Q"]), float(row["Qstar"]) * n * m * 10.0 / g.L,
                                   delta=1e-3 * float(row["Q"]))
            self.assertEqual(row["regime"], "dispersed")
            self.assertAlmostEqual(float(row["alpha"]), 0.08 * n / 500.0, delta=2e-4)
            self.assertGreater(float(row["wall_time"]), 0.0)
        png = os.path.join(self.tmp, "phase.png")
        r = subprocess.run([_util.PY, os.path.join(_util.TOOLS, "phase_diagram.py"), res,
                            "-o", png], capture_output=True, text=True, timeout=60)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("2 points, regimes dispersed", r.stdout)
        self.assertGreater(os.path.getsize(png), 5000)


if __name__ == "__main__":
    import unittest
    unittest.main()

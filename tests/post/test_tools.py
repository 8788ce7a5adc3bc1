"""Command-line tools end to end on synthetic cases: --help of every
script, postprocess_case.py outputs and values, the single-step scripts,
hysteresis plot and sensitivity table."""
import csv
import json
import math
import os
import subprocess

import numpy as np

from tests.post import _util
from granularpost import caseio, csvio, synthetic as S

SCRIPTS = ["postprocess_case.py", "concentration_profile.py", "flow_rate.py",
           "pressure_profile.py", "classify_regime.py", "phase_diagram.py",
           "hysteresis_plot.py", "sensitivity_table.py", "sweep.py", "contact_sheet.py",
           "trade_study.py", "compare_tables.py"]


def run(script, *args):
    return subprocess.run([_util.PY, os.path.join(_util.TOOLS, script)] + [str(a) for a in args],
                          capture_output=True, text=True, timeout=120)


def make_vertical_case(case, n=300, v_steady=4.0, t_step=1.0, dt=1e-5, seed=0):
    """Vertical case: particles at rest until t_step, then at v_steady (+
    noise 0.1 m/s on the mean); dumps every 0.02 s for 4 s; fluid
    p = 200 (1 - y) Pa (kinematic) at t = 1, 2, 3, 4."""
    p = dict(caseio.DEFAULT_PARAMETERS, nParticles=n, Ugas=14.0, pipeAxis="y",
             settleTime=0.5, endTime=4.0, writeInterval=0.02)
    g = caseio.Geometry(p)
    rng = np.random.default_rng(seed)
    frames = []
    for k in range(201):
        t = 0.02 * k
        xa, xt = S.random_uniform(n, g, seed=seed * 1000 + k)
        v = (v_steady if t >= t_step - 1e-9 else 0.0) + rng.normal(0, 0.1)
        frames.append(S.make_frame(g, xa, xt, vaxial=v, step=int(round(t / dt))))
    S.write_case(case, p, frames, dt)
    S.write_fluid(case, g, [1, 2, 3, 4], lambda x, t: 200.0 * (1.0 - x))
    return p, g


class TestHelp(_util.TmpDirCase):
    def test_help_of_every_script(self):
        for s in SCRIPTS:
            r = run(s, "--help")
            self.assertEqual(r.returncode, 0, s + r.stderr)
            self.assertIn("usage", r.stdout.lower(), s)
        r = subprocess.run(["bash", os.path.join(_util.TOOLS, "render.sh"), "--help"],
                           capture_output=True, text=True)
        self.assertEqual(r.returncode, 0)
        self.assertIn("pvbatch", r.stdout)


class TestPostprocessCase(_util.TmpDirCase):
    def test_vertical_case(self):
        case = os.path.join(self.tmp, "vert")
        p, g = make_vertical_case(case)
        r = run("postprocess_case.py", case)
        self.assertEqual(r.returncode, 0, r.stderr)
        res = os.path.join(case, "results")
        for f in ("flow_rate.csv", "flow_rate.png", "steady_state.json",
                  "concentration_profile.csv", "concentration_profile.png",
                  "pressure_along_pipe.csv", "pressure_along_pipe.png", "regime.json",
                  "summary.json"):
            self.assertTrue(os.path.exists(os.path.join(res, f)), f)
        with open(os.path.join(res, "summary.json")) as fh:
            s = json.load(fh)
        st = s["steady_state"]
        # steady from the step at 1 s (never before; MSER within 0.3 s)
        self.assertGreaterEqual(st["t_steady"], 1.0 - 1e-9)
        self.assertLessEqual(st["t_steady"], 1.3)
        # Q = N m v / L; Q* = v / Ugas = 4/14 (noise 0.1 m/s on 0.02 s samples)
        m = 1123.0 * math.pi / 6 * 2.8e-3 ** 3
        self.assertAlmostEqual(st["mean"], 300 * m * 4.0 / 1.0, delta=300 * m * 0.03)
        self.assertAlmostEqual(st["mean_star"], 4.0 / 14.0, delta=0.03 / 14.0 * 4)
        self.assertLess(abs(st["mean"] - 300 * m * 4.0), 4 * st["se"] + 1e-12)
        self.assertEqual(s["regime"], "dispersed")
        # pressure drop over the cell centres: 200 (0.998 - 0.002) Pa
        self.assertAlmostEqual(s["pressure"]["dp_inlet_outlet"], 200 * 0.996, delta=1e-6)
        with open(os.path.join(res, "concentration_profile.csv")) as fh:
            rows = [r for r in csv.DictReader(l for l in fh if not l.startswith("#"))]
        self.assertEqual(len(rows), 20)
        phi = np.array([float(r["phi"]) for r in rows])
        vp = math.pi / 6 * g.d ** 3
        self.assertAlmostEqual(phi.mean(), 300 * vp / g.slab_volume, delta=1e-7 * phi.mean())  # CSV: 8 digits
        # steady particle velocity 4 m/s (+-0.1 noise of the mean), Ugas 14
        va = np.array([float(r["vaxial_over_Ugas"]) for r in rows])
        np.testing.assert_allclose(va, 4.0 / 14.0, atol=0.01)
        with open(os.path.join(res, "flow_rate.csv")) as fh:
            rows = [r for r in csv.DictReader(l for l in fh if not l.startswith("#"))]
        self.assertEqual(len(rows), 201)
        self.assertAlmostEqual(float(rows[-1]["Ugas"]), 14.0)
        # every per-case table gives every column's unit
        for f, want in (("flow_rate.csv", {"time": "s", "Q": "kg/s", "Qstar": "-",
                                           "Qref": "kg/s", "vmean": "m/s", "Ugas": "m/s"}),
                        ("concentration_profile.csv", {"x": "m", "phi": "-", "vaxial": "m/s"}),
                        ("pressure_along_pipe.csv", {"x": "m", "p_mean": "Pa", "p_t1": "Pa"})):
            units = csvio.read_units(os.path.join(res, f))
            self.assertEqual(set(units), set(csvio.read_columns(os.path.join(res, f))), f)
            self.assertNotIn("?", units.values(), f)
            for k, u in want.items():
                self.assertEqual(units[k], u, (f, k))

    def test_single_step_scripts(self):
        case = os.path.join(self.tmp, "vert")
        make_vertical_case(case, n=150, seed=3)
        out = os.path.join(self.tmp, "out")
        r = run("flow_rate.py", case, "--out", out, "--method", "band")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("steady from t =", r.stdout)
        with open(os.path.join(out, "steady_state.json")) as fh:
            self.assertEqual(json.load(fh)["method"], "band")
        r = run("concentration_profile.py", case, "--out", out, "--strips", "10",
                "--tstart", "2.0")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("averaged 101 frames from t = 2", r.stdout)
        r = run("pressure_profile.py", case, "--out", out, "--pa")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("250 axial positions", r.stdout)
        r = run("classify_regime.py", case, "--out", out, "--max-frames", "10")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("regime: dispersed", r.stdout)
        self.assertIn("largest_coverage", r.stdout)
        with open(os.path.join(out, "regime.json")) as fh:
            self.assertEqual(json.load(fh)["n_frames"], 10)

    def test_horizontal_stratified_case(self):
        case = os.path.join(self.tmp, "hor")
        p = dict(caseio.DEFAULT_PARAMETERS, pipeAxis="x", Ugas=10.0, settleTime=0.0)
        g = caseio.Geometry(p)
        xa, xt = S.hex_lattice(g, (0.0, g.L), (0.0, 0.008))
        frames = [S.make_frame(g, xa, xt, vaxial=2.0 + 0.01 * np.sin(k), step=k * 100)
                  for k in range(30)]
        S.write_case(case, p, frames, 1e-4)
        r = run("postprocess_case.py", case)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("pressure: skipped", r.stdout)
        with open(os.path.join(case, "results", "regime.json")) as fh:
            reg = json.load(fh)
        self.assertEqual(reg["regime"], "stratified")
        self.assertEqual(reg["label_shares"]["stratified"], 1.0)
        self.assertEqual(reg["orientation"], "horizontal")


class TestSweepTables(_util.TmpDirCase):
    def test_hysteresis_plot(self):
        # particles move at half the stepped gas velocity: every plateau mean
        # equals N m (U/2) / L exactly, on both paths
        case = os.path.join(self.tmp, "hyst")
        p = dict(caseio.DEFAULT_PARAMETERS, pipeAxis="y", Ugas=14.0, settleTime=0.5)
        g = caseio.Geometry(p)
        from granularpost import profiles
        uf, _ = profiles.step_schedule(14.0, 18.0, 0.5, 1.0, t0=1.0)
        xa, xt = S.random_uniform(100, g, seed=1)
        dt = 1e-4
        frames = [S.make_frame(g, xa, xt, vaxial=0.5 * uf(0.05 * k), step=500 * k)
                  for k in range(0, 361)]
        S.write_case(case, p, frames, dt)
        out = os.path.join(self.tmp, "h.png")
        r = run("hysteresis_plot.py", case, "--t0", 1.0, "-o", out)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertGreater(os.path.getsize(out), 10000)
        plateaus = os.path.join(self.tmp, "h_plateaus.csv")
        with open(plateaus) as fh:
            rows = [r for r in csv.DictReader(l for l in fh if not l.startswith("#"))]
        self.assertEqual(csvio.read_units(plateaus),
                         {"path": "-", "Ugas": "m/s", "Q": "kg/s", "Q_se": "kg/s", "n": "-",
                          "tau_int": "samples"})
        self.assertEqual([r["path"] for r in rows].count("up"), 9)
        self.assertEqual([r["path"] for r in rows].count("down"), 8)
        m = frames[0].mass()[0]
        for row in rows:
            q = 100 * m * 0.5 * float(row["Ugas"]) / g.L
            self.assertAlmostEqual(float(row["Q"]), q, delta=q * 1e-6)

    def test_hysteresis_two_runs(self):
        # SPEC 7 A: one run up from 14 m/s, one down from 18 m/s (rampEnd),
        # particles at half the gas velocity: each path's nine plateau means
        # equal N m (U/2) / L
        from granularpost import profiles
        cases = {}
        for name, u0, u1 in (("up", 14.0, 18.0), ("down", 18.0, 14.0)):
            case = os.path.join(self.tmp, name)
            p = dict(caseio.DEFAULT_PARAMETERS, pipeAxis="y", Ugas=u0, settleTime=0.5,
                     rampStart=1.0, rampEnd=u1)
            g = caseio.Geometry(p)
            uf, _ = profiles.step_schedule(u0, u1, 0.5, 1.0, t0=1.0, back=False)
            xa, xt = S.random_uniform(100, g, seed=1)
            frames = [S.make_frame(g, xa, xt, vaxial=0.5 * uf(0.05 * k), step=500 * k)
                      for k in range(0, 221)]
            S.write_case(case, p, frames, 1e-4)
            cases[name] = case
        out = os.path.join(self.tmp, "h2.png")
        r = run("hysteresis_plot.py", cases["up"], "--down-case", cases["down"], "-o", out)
        self.assertEqual(r.returncode, 0, r.stderr)
        rows = csvio.read_rows(os.path.join(self.tmp, "h2_plateaus.csv"), canonical=False)
        m = frames[0].mass()[0]
        for path, us in (("up", [14 + 0.5 * k for k in range(9)]),
                         ("down", [18 - 0.5 * k for k in range(9)])):
            got = [r for r in rows if r["path"] == path]
            self.assertEqual([float(r["Ugas"]) for r in got], us)
            for row in got:
                q = 100 * m * 0.5 * float(row["Ugas"]) / g.L
                self.assertAlmostEqual(float(row["Q"]), q, delta=q * 1e-6)
        # two up paths are refused
        r = run("hysteresis_plot.py", cases["up"], "--down-case", cases["up"], "-o", out)
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("a second up path", r.stderr)

    def test_sensitivity_table(self):
        # a table with the old column names (flowRate, ...): read under the
        # suite's names (Q, Q_se, Qstar)
        tab = os.path.join(self.tmp, "res.csv")
        with open(tab, "w") as fh:
            fh.write("case,friction,flowRate,flowRateSE,flowRateStar,regime,status\n"
                     "a,0.8,0.010,0.001,0.10,plug,done\n"
                     "b,0.3,0.030,0.002,0.30,dispersed,done\n"
                     "c,0.5,0.020,0.0015,0.20,transition,done\n")
        r = run("sensitivity_table.py", tab, "--param", "friction", "-o",
                os.path.join(self.tmp, "sens"))
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(os.path.join(self.tmp, "sens.md")) as fh:
            md = fh.read().strip().split("\n")
        self.assertEqual(len(md), 5)
        self.assertTrue(md[2].startswith("| 0.3 | 0.03 ± 0.002 | 0.3 | dispersed |"), md[2])
        self.assertIn("| 0.8 |", md[4])
        self.assertIn("plug", md[4])
        sens = os.path.join(self.tmp, "sens.csv")
        rows = csvio.read_rows(sens, canonical=False)
        self.assertEqual([r["friction"] for r in rows], ["0.3", "0.5", "0.8"])
        self.assertEqual([r["Q"] for r in rows], ["0.03", "0.02", "0.01"])
        self.assertEqual([r["Q_se"] for r in rows], ["0.002", "0.0015", "0.001"])
        self.assertEqual([r["Qstar"] for r in rows], ["0.3", "0.2", "0.1"])
        self.assertEqual(csvio.read_units(sens),
                         {"friction": "-", "Q": "kg/s", "Q_se": "kg/s", "Qstar": "-",
                          "regime": "-", "status": "-", "case": "-"})
        self.assertEqual(md[0], "| friction | Q (kg/s) | Qstar | regime |")
        self.assertTrue(os.path.exists(os.path.join(self.tmp, "sens.png")))

    def test_phase_diagram_from_nparticles(self):
        tab = os.path.join(self.tmp, "res.csv")
        with open(tab, "w") as fh:
            fh.write("nParticles,Ugas,regime,flowRate\n500,14,dispersed,0.01\n"
                     "1000,14,plug,0.02\n1000,18,transition,\n2000,18,,0.03\n")
        out = os.path.join(self.tmp, "pd.png")
        r = run("phase_diagram.py", tab, "-o", out)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("4 points, regimes dispersed, plug, transition, unknown", r.stdout)
        self.assertGreater(os.path.getsize(out), 5000)


if __name__ == "__main__":
    import unittest
    unittest.main()
